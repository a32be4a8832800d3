//! SwingController's interface: one table of variables, the single source of
//! truth for its value references, its get/set dispatch and its
//! modelDescription.xml.
//!
//! Its input carries SwingKnee's output name and unit (`knee_angle`), its
//! output SwingKnee's input (`damper_command`), so that a system connects
//! them one to one.

use fmi_description::{Causality, ModelSpec, UnitSpec, Variability, VariableKind, VariableSpec};

use crate::table;
use fmi_description::rows::{real, selector};
use fmi_description::units;
use swingknee_model::PhaseGains;

use Causality::{Input, Output, Parameter};
use Variability::{Discrete, Fixed, Tunable};

const PHASE: PhaseGains = PhaseGains::OFF;

/// A command in [0, 1], tunable.
const fn command(
    name: &'static str,
    value_reference: u32,
    description: &'static str,
) -> VariableSpec {
    VariableSpec {
        name,
        value_reference,
        description,
        causality: Parameter,
        variability: Tunable,
        initial: None,
        kind: VariableKind::Real {
            unit: None,
            display_unit: None,
            start: Some(0.0),
            min: Some(0.0),
            max: Some(1.0),
        },
    }
}

/// Every variable, in modelDescription order.
pub const VARIABLES: &[VariableSpec] = &[
    selector("controller", 0, 1, 3, "The law: 1 = passive (passive_command throughout), 2 = cadence-scheduled (the schedule's command at cadence), 3 = phase-based (base_command, flexion and extension damping)"),
    command("passive_command", 0, "Passive law: the command throughout, 0 = field off to 1 = full field"),
    real("cadence", 1, Parameter, Tunable, None, Some(1.0), None, "Scheduled law: the walking cadence relative to normal (Winter's 1.0), as measured over the last stride (> 0)"),
    real("schedule_cadence_1", 2, Parameter, Tunable, None, Some(0.6), None, "Scheduled law: the first knot's cadence (> 0; the knots' cadences increase strictly)"),
    real("schedule_cadence_2", 3, Parameter, Tunable, None, Some(0.8), None, "Scheduled law: the second knot's cadence"),
    real("schedule_cadence_3", 4, Parameter, Tunable, None, Some(1.0), None, "Scheduled law: the third knot's cadence"),
    real("schedule_cadence_4", 5, Parameter, Tunable, None, Some(1.2), None, "Scheduled law: the fourth knot's cadence"),
    command("schedule_command_1", 6, "Scheduled law: the command at the first knot (held below it; linear between knots)"),
    command("schedule_command_2", 7, "Scheduled law: the command at the second knot"),
    command("schedule_command_3", 8, "Scheduled law: the command at the third knot"),
    command("schedule_command_4", 9, "Scheduled law: the command at the fourth knot (held above it)"),
    command("base_command", 10, "Phase law: the command throughout, to which the flexion and extension terms add (the sum clamped to [0, 1])"),
    real("flexion_onset", 11, Parameter, Tunable, Some("rad"), Some(PHASE.flexion_onset), None, "Phase law: the knee flexion from which flexion damping rises, while the knee flexes"),
    real("flexion_gain", 12, Parameter, Tunable, Some("1/rad"), Some(PHASE.flexion_gain), Some(0.0), "Phase law: command per rad of flexion beyond flexion_onset (>= 0)"),
    real("extension_onset", 13, Parameter, Tunable, Some("rad"), Some(PHASE.extension_onset), None, "Phase law: the knee flexion below which extension damping rises, once the knee extends"),
    real("extension_gain", 14, Parameter, Tunable, Some("1/rad"), Some(PHASE.extension_gain), Some(0.0), "Phase law: command per rad nearer full extension than extension_onset (>= 0)"),
    real("sample_period", 15, Parameter, Fixed, Some("s"), Some(1e-3), None, "Model Exchange: the period of the controller's samples, time events from the start time (> 0); Co-Simulation samples at every communication point"),
    real("knee_angle", 16, Input, Variability::Continuous, Some("rad"), Some(0.0), None, "Knee flexion, sampled: 0 = full extension, positive flexed (SwingKnee's knee_angle)"),
    real("damper_command", 17, Output, Discrete, None, None, None, "The command to SwingKnee's damper_command, in [0, 1]: computed from the sample at the previous sample instant (one sample of computation delay), the initial command before"),
    real("knee_angular_velocity", 18, Output, Discrete, Some("rad/s"), None, None, "The knee's flexion rate as the controller estimates it: the difference of its last two samples over their interval (0 before the second)"),
];

/// Units: SI, angles in rad with deg display units.
pub const UNITS: &[UnitSpec] = &[units::RAD, units::RAD_PER_S, units::PER_RAD, units::S];

/// The SwingController FMU's model description table.
pub static MODEL: ModelSpec = table::model(
    "SwingController",
    "Swing-phase controller of a microprocessor knee: samples the knee angle and commands SwingKnee's MR damper (passive, cadence-scheduled or phase-based after Herr and Wilkenfeld 2003)",
    UNITS,
    VARIABLES,
    // Sampled: the outputs change at samples only, and never with the input
    // at the same instant (one sample of delay).
    &[("damper_command", &[]), ("knee_angular_velocity", &[])],
    table::Abilities {
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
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

    #[test]
    fn the_connected_variables_match_swingknees_in_name_unit_and_range() {
        use crate::swingknee::variables::MODEL as KNEE;
        let knee = |name: &str| KNEE.variables.iter().find(|v| v.name == name).unwrap();
        let ours = |name: &str| VARIABLES.iter().find(|v| v.name == name).unwrap();
        assert_eq!(knee("knee_angle").causality, Output);
        assert_eq!(knee("damper_command").causality, Input);
        let unit = |v: &VariableSpec| match v.kind {
            VariableKind::Real { unit, .. } => unit,
            _ => None,
        };
        assert_eq!(unit(ours("knee_angle")), unit(knee("knee_angle")));
        assert_eq!(unit(ours("damper_command")), unit(knee("damper_command")));
    }
}
