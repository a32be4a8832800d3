//! `<ModelVariables>`: the scalar variables and their type elements.

use serde::{Deserialize, Serialize};

use crate::attributes::{Causality, Initial, Variability};
use crate::xsd::opt_double;

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    /// The `<ScalarVariable>` elements; the first has index 1.
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>`. Exactly one of the type elements is present in a valid file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `valueReference`.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `causality` (default `local`).
    #[serde(
        rename = "@causality",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub causality: Option<Causality>,
    /// `variability` (default `continuous`).
    #[serde(
        rename = "@variability",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variability: Option<Variability>,
    /// `initial` (default derived from causality and variability).
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant` (Model Exchange inputs only).
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// `<Real>`.
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<RealVariable>,
    /// `<Integer>`.
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<IntegerVariable>,
    /// `<Boolean>`.
    #[serde(rename = "Boolean", default, skip_serializing_if = "Option::is_none")]
    pub boolean: Option<BooleanVariable>,
    /// `<String>`.
    #[serde(rename = "String", default, skip_serializing_if = "Option::is_none")]
    pub string: Option<StringVariable>,
    /// `<Enumeration>`.
    #[serde(
        rename = "Enumeration",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub enumeration: Option<EnumerationVariable>,
}

/// `<Real>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RealVariable {
    /// `declaredType`: name of a `<SimpleType>` providing defaults.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `quantity`.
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
    /// `start`: "Value before initialization, if initial=exact or approx."
    #[serde(
        rename = "@start",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub start: Option<f64>,
    /// `derivative`: index of the variable this one is the derivative of.
    #[serde(
        rename = "@derivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivative: Option<u32>,
    /// `reinit` (Model Exchange states only).
    #[serde(rename = "@reinit", default, skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

/// `<Integer>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct IntegerVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<Boolean>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BooleanVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// `<String>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StringVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// `<Enumeration>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnumerationVariable {
    /// `declaredType` (required): the enumeration type.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`: the value of an item.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}
