//! `<TypeDefinitions>`: the simple types that variables refer to by `declaredType`.

use serde::{Deserialize, Serialize};

use crate::xsd::opt_double;

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinitions {
    /// The `<SimpleType>` elements (at least one).
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: a named set of defaults for variables with `declaredType`. Exactly one
/// of the type elements is present in a valid file; Boolean and String type definitions
/// carry no attributes in FMI 2.0 and are not modelled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    /// `name`: unique among the type definitions and different from all variable names.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `<Real>` type.
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<RealType>,
    /// `<Integer>` type.
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<IntegerType>,
    /// `<Enumeration>` type.
    #[serde(
        rename = "Enumeration",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub enumeration: Option<EnumerationType>,
}

/// `<Real>` of a `<SimpleType>` (fmi2RealAttributes).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RealType {
    /// `quantity`, e.g. "Angle".
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `unit`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `displayUnit`.
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub display_unit: Option<String>,
    /// `relativeQuantity`.
    #[serde(
        rename = "@relativeQuantity",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub relative_quantity: Option<bool>,
    /// `min`.
    #[serde(
        rename = "@min",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub min: Option<f64>,
    /// `max`.
    #[serde(
        rename = "@max",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub max: Option<f64>,
    /// `nominal`.
    #[serde(
        rename = "@nominal",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub nominal: Option<f64>,
    /// `unbounded`.
    #[serde(
        rename = "@unbounded",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unbounded: Option<bool>,
}

/// `<Integer>` of a `<SimpleType>` (fmi2IntegerAttributes).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct IntegerType {
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
}

/// `<Enumeration>` of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnumerationType {
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// The `<Item>` elements (at least one).
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// `<Item>` of an enumeration type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Item {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `value`: "Must be a unique number in the same enumeration".
    #[serde(rename = "@value")]
    pub value: i32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}
