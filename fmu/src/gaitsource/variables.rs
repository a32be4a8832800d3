//! GaitSource's interface: one table of variables, the single source of truth
//! for its value references, its get/set dispatch and its modelDescription.xml
//! (written from this table by `scripts/package`).
//!
//! The outputs carry SwingKnee's input names, units and sign conventions, so
//! that a system connects them one to one.

use fmi_description::{Causality, ModelSpec, UnitSpec, Variability, VariableSpec};

use crate::table;
use fmi_description::rows::{real, selector, text_parameter};
use fmi_description::units;

use Causality::{Output, Parameter};
use Variability::{Continuous, Fixed};

/// Every variable, in modelDescription order.
pub const VARIABLES: &[VariableSpec] = &[
    text_parameter("gait_file", 0, "", "A swing CSV with the columns of resources/winter_swing.csv (as swingknee gait writes them), a path or a file: URI, read when set, in place of the built-in Winter data; empty (default): the built-in data"),
    real(
        "amplitude_scale",
        0,
        Parameter,
        Fixed,
        None,
        Some(1.0),
        None,
        "Amplitude scale A_s of the thigh angle (> 0)",
    ),
    real(
        "frequency_scale",
        1,
        Parameter,
        Fixed,
        None,
        Some(1.0),
        None,
        "Frequency scale F_s, theta(t) = A_s theta0(F_s t); hip accelerations F_s^2 a0(F_s t) (> 0)",
    ),
    real(
        "thigh_angle",
        2,
        Output,
        Continuous,
        Some("rad"),
        None,
        None,
        "Thigh angle from the downward vertical, positive forward (knee anterior of the hip)",
    ),
    real(
        "thigh_angular_velocity",
        3,
        Output,
        Continuous,
        Some("rad/s"),
        None,
        None,
        "Thigh angular velocity, positive forward",
    ),
    real(
        "thigh_angular_acceleration",
        4,
        Output,
        Continuous,
        Some("rad/s2"),
        None,
        None,
        "Thigh angular acceleration, positive forward",
    ),
    real(
        "hip_acceleration_x",
        5,
        Output,
        Continuous,
        Some("m/s2"),
        None,
        None,
        "Hip horizontal acceleration, forward positive",
    ),
    real(
        "hip_acceleration_y",
        6,
        Output,
        Continuous,
        Some("m/s2"),
        None,
        None,
        "Hip vertical acceleration, up positive",
    ),
    selector(
        "source",
        0,
        1,
        2,
        "Thigh motion: 1 = Winter's data (splined), 2 = the paper's Eq. (7) fitted to it (hip accelerations: Winter's in both)",
    ),
];

/// Units: SI, angles in rad with deg display units.
pub const UNITS: &[UnitSpec] = &[
    units::RAD,
    units::RAD_PER_S,
    units::RAD_PER_S2,
    units::M_PER_S2,
];

/// The GaitSource FMU's model description table.
pub static MODEL: ModelSpec = table::model(
    "GaitSource",
    "Thigh and hip motion of the swing phase (Winter's walking trial or the paper's Eq. 7), scaled in amplitude and frequency: the gait model SwingKnee couples with",
    UNITS,
    VARIABLES,
    &[
        ("thigh_angle", &[]),
        ("thigh_angular_velocity", &[]),
        ("thigh_angular_acceleration", &[]),
        ("hip_acceleration_x", &[]),
        ("hip_acceleration_y", &[]),
    ],
    // The outputs' first and second time derivatives are exact (the
    // splines' and Eq. (7)'s), for masters that pass them on as input
    // derivatives.
    table::Abilities {
        can_interpolate_inputs: false,
        max_output_derivative_order: 2,
        directional_derivatives: false,
        states: &[],
        tolerance: None,
        event_indicators: &[],
    },
);

fmi_description::lookups!();

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(v: &VariableSpec) -> Option<&'static str> {
        match v.kind {
            fmi_description::VariableKind::Real { unit, .. } => unit,
            _ => None,
        }
    }

    #[test]
    fn outputs_match_swingknees_inputs_in_name_and_unit() {
        use crate::swingknee::variables::MODEL as KNEE;
        let outputs: Vec<_> = VARIABLES.iter().filter(|v| v.causality == Output).collect();
        assert_eq!(outputs.len(), 5);
        for out in outputs {
            let input = KNEE
                .variables
                .iter()
                .find(|v| v.name == out.name)
                .unwrap_or_else(|| panic!("SwingKnee has no {}", out.name));
            assert_eq!(input.causality, Causality::Input, "{}", out.name);
            assert_eq!(unit(input), unit(out), "{}", out.name);
        }
    }
}
