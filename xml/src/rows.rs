//! One `const fn` per kind of variable-table row, so that a table reads as
//! one row per line with the columns as arguments.

use crate::{Causality, Variability, VariableKind, VariableSpec};

/// A Real variable: one table row per call keeps the tables readable (the
/// arguments are the columns); angle units get their deg display unit.
#[allow(clippy::too_many_arguments)]
pub const fn real(
    name: &'static str,
    value_reference: u32,
    causality: Causality,
    variability: Variability,
    unit: Option<&'static str>,
    start: Option<f64>,
    min: Option<f64>,
    description: &'static str,
) -> VariableSpec {
    let display_unit = match unit {
        Some(u) => crate::units::display_unit(u),
        None => None,
    };
    VariableSpec {
        name,
        value_reference,
        description,
        causality,
        variability,
        initial: None,
        kind: VariableKind::Real {
            unit,
            display_unit,
            start,
            min,
            max: None,
        },
    }
}

/// A selector parameter. Declared as an Integer with min/max rather than an
/// Enumeration: OSP's libcosim (libcosimpy 0.0.6) ignores FMI 2.0
/// Enumeration variables, so an enumeration could not be set there. The
/// values and their meaning are in the description.
pub const fn selector(
    name: &'static str,
    value_reference: u32,
    start: i32,
    max: i32,
    description: &'static str,
) -> VariableSpec {
    VariableSpec {
        name,
        value_reference,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::Integer {
            start: Some(start),
            min: Some(1),
            max: Some(max),
        },
    }
}

/// A fixed String parameter (a file name, say) whose start value is `start`.
pub const fn text_parameter(
    name: &'static str,
    value_reference: u32,
    start: &'static str,
    description: &'static str,
) -> VariableSpec {
    VariableSpec {
        name,
        value_reference,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::String { start: Some(start) },
    }
}
