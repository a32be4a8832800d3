//! What every model description of this project shares: the log
//! categories, the default experiment, the author and version, and the
//! Co-Simulation capabilities of this FMU layer. The rows of a table are
//! written with `fmi_description::rows` and its units come from
//! `fmi_description::units`; the start values and the checks of a set are the
//! FMI layer's ([`crate::values::Values`]).
//!
//! A table's value references are contiguous from 0 per base type, so an
//! instance keeps its values in columns indexed by value reference (tested
//! for every model in `registry`).

use fmi_description::fmi3::TerminalSpec;
use fmi_description::{
    CoSimulationCapabilities, DefaultExperimentSpec, ModelExchangeCapabilities, ModelSpec,
    StateSpec, UnitSpec, VariableSpec,
};

/// Log categories of both models (FMI 2.0's recommended names plus
/// `logEvents` and `logCalls`).
const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Model events (SwingKnee: full extension; GaitSource has none)",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Calls that return fmi2Discard"),
    ("logStatusError", "Calls that return fmi2Error"),
    ("logStatusFatal", "Calls that return fmi2Fatal"),
    ("logCalls", "Every FMI function call"),
    ("logAll", "All of the above"),
];

/// Both models' default experiment: Winter's swing, toe-off (t = 0) to heel
/// contact, at 1 ms communication steps, with the model's tolerance.
const fn swing_experiment(tolerance: Option<f64>) -> DefaultExperimentSpec {
    DefaultExperimentSpec {
        start_time: Some(0.0),
        stop_time: Some(0.344),
        tolerance,
        step_size: Some(1e-3),
    }
}

/// A model's abilities that differ between the models.
#[derive(Debug, Clone, Copy)]
pub struct Abilities {
    /// Whether the model uses input derivatives (canInterpolateInputs).
    pub can_interpolate_inputs: bool,
    /// The highest order of fmi2GetRealOutputDerivatives (0: none).
    pub max_output_derivative_order: u32,
    /// Whether fmi2GetDirectionalDerivative works (providesDirectionalDerivative,
    /// for both interfaces).
    pub directional_derivatives: bool,
    /// The continuous states of Model Exchange, in state-vector order.
    pub states: &'static [StateSpec],
    /// The variables that are the event indicators, in order.
    pub event_indicators: &'static [&'static str],
    /// The default experiment's tolerance: the start value of the model's
    /// `tolerance` parameter, if it has one.
    pub tolerance: Option<f64>,
}

/// A model description table of this project: named `name` (its modelName and
/// modelIdentifier), with the shared log categories, default experiment and
/// capabilities, for Co-Simulation and Model Exchange from one binary.
pub const fn model(
    name: &'static str,
    description: &'static str,
    units: &'static [UnitSpec],
    variables: &'static [VariableSpec],
    output_dependencies: &'static [(&'static str, &'static [&'static str])],
    abilities: Abilities,
) -> ModelSpec {
    ModelSpec {
        model_name: name,
        model_identifier: name,
        description,
        author: "SwingKnee developers",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: concat!("swingknee-fmu ", env!("CARGO_PKG_VERSION")),
        units,
        enumeration_types: &[],
        log_categories: LOG_CATEGORIES,
        default_experiment: swing_experiment(abilities.tolerance),
        capabilities: co_simulation(abilities),
        model_exchange: Some(model_exchange(abilities)),
        states: abilities.states,
        event_indicators: abilities.event_indicators,
        variables,
        output_dependencies,
    }
}

/// What this FMU layer can do for any model in Co-Simulation: variable steps,
/// any number of instances, the FMU state saved and serialized; directional
/// derivatives, input and output derivatives as the model's `abilities` say.
const fn co_simulation(abilities: Abilities) -> CoSimulationCapabilities {
    CoSimulationCapabilities {
        needs_execution_tool: false,
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: abilities.can_interpolate_inputs,
        max_output_derivative_order: abilities.max_output_derivative_order,
        can_run_asynchronuously: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: abilities.directional_derivatives,
    }
}

/// What this FMU layer can do for any model in Model Exchange: as in
/// Co-Simulation; fmi2CompletedIntegratorStep is needed (it keeps the
/// model's record of the swing's events).
const fn model_exchange(abilities: Abilities) -> ModelExchangeCapabilities {
    ModelExchangeCapabilities {
        needs_execution_tool: false,
        completed_integrator_step_not_needed: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: abilities.directional_derivatives,
    }
}

/// The thigh motion's terminal: GaitSource's outputs, SwingKnee's inputs, the
/// same member names on both, so that a tool connects the two as one bus.
pub const THIGH_MOTION: TerminalSpec = TerminalSpec {
    name: "thighMotion",
    description: "Thigh angle (rad, from the downward vertical, forward positive), its angular velocity and acceleration, and the hip's accelerations (m/s2, world frame, y up)",
    members: &[
        ("thigh_angle", "angle"),
        ("thigh_angular_velocity", "angularVelocity"),
        ("thigh_angular_acceleration", "angularAcceleration"),
        ("hip_acceleration_x", "hipAccelerationX"),
        ("hip_acceleration_y", "hipAccelerationY"),
    ],
};
