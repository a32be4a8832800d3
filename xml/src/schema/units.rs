//! `<UnitDefinitions>`: units, their SI base-unit exponents and display units.

use serde::{Deserialize, Serialize};

use crate::xsd::opt_double;

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitDefinitions {
    /// The `<Unit>` elements (at least one).
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// `<Unit>`: "Unit definition (with respect to SI base units) and default display units".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    /// `name`, unique among the units.
    #[serde(rename = "@name")]
    pub name: String,
    /// `<BaseUnit>`.
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    /// The `<DisplayUnit>` elements.
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: "BaseUnit_value = factor*Unit_value + offset". Absent exponents are 0,
/// an absent factor is 1 and an absent offset 0.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BaseUnit {
    /// Exponent of "kg".
    #[serde(rename = "@kg", default, skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    /// Exponent of "m".
    #[serde(rename = "@m", default, skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    /// Exponent of "s".
    #[serde(rename = "@s", default, skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    /// Exponent of "A".
    #[serde(rename = "@A", default, skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    /// Exponent of "K".
    #[serde(rename = "@K", default, skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    /// Exponent of "mol".
    #[serde(rename = "@mol", default, skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    /// Exponent of "cd".
    #[serde(rename = "@cd", default, skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    /// Exponent of "rad".
    #[serde(rename = "@rad", default, skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    /// `factor`.
    #[serde(
        rename = "@factor",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub factor: Option<f64>,
    /// `offset`.
    #[serde(
        rename = "@offset",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub offset: Option<f64>,
}

/// `<DisplayUnit>`: "DisplayUnit_value = factor*Unit_value + offset".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DisplayUnit {
    /// `name`, unique among the display units of the same unit.
    #[serde(rename = "@name")]
    pub name: String,
    /// `factor` (default 1).
    #[serde(
        rename = "@factor",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub factor: Option<f64>,
    /// `offset` (default 0).
    #[serde(
        rename = "@offset",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "opt_double"
    )]
    pub offset: Option<f64>,
}
