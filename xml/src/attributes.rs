//! The attributes of an FMI 2.0 scalar variable, as the standard spells
//! them: causality, variability, initial and the base type. Their own module
//! because both the variable table and the standard's rules about them
//! (`rules`) use them.

use std::fmt;

use serde::{Deserialize, Serialize};

/// `Display` as the standard's spelling, for error messages.
macro_rules! display_as_str {
    ($($ty:ty),*) => {$(
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    )*};
}

display_as_str!(Causality, Variability, Initial, BaseType);

/// FMI 2.0 `causality` of a variable (section 2.2.7, "causality").
///
/// Written to and read from the XML with the spelling of the standard, see
/// [`Causality::as_str`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// "Independent parameter (a data value that is constant during the simulation and is
    /// provided by the environment and cannot be used in connections)."
    Parameter,
    /// "A data value that is constant during the simulation and is computed during
    /// initialization or when tunable parameters change."
    CalculatedParameter,
    /// "The variable value can be provided from another model or slave."
    Input,
    /// "The variable value can be used by another model or slave."
    Output,
    /// "Local variable that is calculated from other variables or is a continuous-time
    /// state." Not meant to be used in connections.
    Local,
    /// "The independent variable (usually time)." At most one per FMU.
    Independent,
}

impl Causality {
    /// The attribute value used in `modelDescription.xml`, e.g. `"calculatedParameter"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local",
            Self::Independent => "independent",
        }
    }
}

/// FMI 2.0 `variability`: the time instants at which a variable may change its value
/// (section 2.2.7, "variability").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    /// "The value of the variable never changes."
    Constant,
    /// "The value of the variable is fixed after initialization, in other words after
    /// fmi2ExitInitializationMode was called the variable value does not change anymore."
    Fixed,
    /// "The value of the variable is constant between external events (ModelExchange) and
    /// between Communication Points (Co-Simulation) due to changing variables with
    /// causality = parameter or input and variability = tunable."
    Tunable,
    /// Co-Simulation: "the variable is from a real sampled data system and its value is only
    /// changed at Communication Points (also inside the slave)."
    Discrete,
    /// "Only a variable of type = Real can be continuous." No restriction on value changes.
    Continuous,
}

impl Variability {
    /// The attribute value used in `modelDescription.xml`, e.g. `"tunable"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Constant => "constant",
            Self::Fixed => "fixed",
            Self::Tunable => "tunable",
            Self::Discrete => "discrete",
            Self::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial`: how the variable is initialized (section 2.2.7, "initial").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// "The variable is initialized with the start value."
    Exact,
    /// "The variable is an iteration variable of an algebraic loop and the iteration at
    /// initialization starts with the start value."
    Approx,
    /// "The variable is calculated from other variables during initialization. It is not
    /// allowed to provide a start value."
    Calculated,
}

impl Initial {
    /// The attribute value used in `modelDescription.xml`, e.g. `"approx"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Approx => "approx",
            Self::Calculated => "calculated",
        }
    }
}

/// The FMI 2.0 base type of a variable, i.e. which `fmi2Get*`/`fmi2Set*` family serves it.
///
/// Value references are only unique per base type (the value reference "is unique for a
/// particular base data type (Real, Integer/Enumeration, Boolean, String)", section
/// 2.2.7), so a value reference identifies a variable only together with its base type.
/// Enumerations are accessed with `fmi2GetInteger`/`fmi2SetInteger` and so share
/// [`BaseType::Integer`]. This table has no String variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `fmi2Real`: Real variables.
    Real,
    /// `fmi2Integer`: Integer and Enumeration variables.
    Integer,
    /// `fmi2Boolean`: Boolean variables.
    Boolean,
    /// `fmi2String`: String variables.
    String,
}

impl BaseType {
    /// The name of the base type as the standard spells it, e.g. `"Integer"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
        }
    }
}
