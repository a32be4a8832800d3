//! What a model is to the FMI layer: its variable table and its equations,
//! behind one trait. The layer ([`crate::instance`]) owns everything models
//! share (the lifecycle state and times, the typed value store with its
//! reference, causality, finiteness and range checks, the all-or-nothing
//! rule, the FMU state and its serialized frame, the messages' function
//! names), so a model says only what its values mean and how it moves.
//!
//! Messages a model returns name no C function: the layer's caller prefixes
//! the function that failed. No FFI types here, so that a second interface
//! (FMI 2.0 Model Exchange, FMI 3.0) serves the same models.

use fmi_description::fmi3::TerminalSpec;
use fmi_description::{ModelSpec, VariableSpec};
use swingknee_model::GaitTable;

use crate::lifecycle::Experiment;
use crate::snapshot::{Reader, Writer};
use crate::values::Values;

/// Something a successful step has to say.
#[derive(Debug, Clone, PartialEq)]
pub enum StepNote {
    /// A model event (category logEvents, when switched on).
    Event(String),
    /// A warning, always logged; the step still returns OK.
    Warning(String),
}

/// What fmi2NewDiscreteStates has to say (Model Exchange); the event
/// iteration ends after one call unless a model asks for more.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EventUpdate {
    /// The continuous states were changed (the importer re-reads them).
    pub continuous_states_changed: bool,
    /// The next time event, s, if any.
    pub next_event_time: Option<f64>,
    /// What to log.
    pub notes: Vec<StepNote>,
}

/// fmi2GetDirectionalDerivative's question, checked by the layer: the
/// unknowns (outputs or state derivatives), the knowns (inputs or continuous
/// states) and the seed, one value per known.
#[derive(Debug, Clone, Copy)]
pub struct Direction<'a> {
    /// The unknowns, one per element of the answer.
    pub unknowns: &'a [&'static VariableSpec],
    /// The knowns.
    pub knowns: &'a [&'static VariableSpec],
    /// The seed, as long as `knowns`.
    pub seed: &'a [f64],
}

/// What fmi2CompletedIntegratorStep has to say (Model Exchange).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepEnd {
    /// What to log.
    pub notes: Vec<StepNote>,
    /// A step event: the importer should enter Event Mode now.
    pub enter_event_mode: bool,
}

/// A model served by the FMI layer. `Self` is the model's part of an
/// instance's state: what fmi2GetFMUstate saves besides the values and the
/// lifecycle, and what fmi2Reset rebuilds from the start values. Every
/// fallible method leaves `self` (and the values it may change) as they were
/// when it fails.
pub trait Model: Clone + Send + PartialEq + std::fmt::Debug + 'static {
    /// What an instance builds once from the FMU's resources and never saves
    /// (the built-in thigh motions).
    type Fixed: Send;

    /// The variable table.
    const SPEC: &'static ModelSpec;
    /// The FMI 3.0 terminals (terminalsAndIcons.xml), by meaning: the thigh
    /// motion a gait model gives, the loads it takes back.
    const TERMINALS: &'static [TerminalSpec] = &[];
    /// The template of the FMU's documentation/index.html, if the model has
    /// its own page (`scripts/package` fills in the parts generated from the
    /// table; without one it writes a page of those parts alone).
    const DOCUMENTATION: Option<&'static str> = None;
    /// The GUID of the model's modelDescription.xml (a hash of its table).
    fn guid() -> &'static str;
    /// The Real variable with value reference `vr` (a compile-time row
    /// index, so that get and set do not search the table).
    fn real_variable(vr: u32) -> Option<&'static VariableSpec>;
    /// What the instance builds from the gait table of its resources.
    fn fixed(gait: &GaitTable) -> Result<Self::Fixed, String>;

    /// The model for the table's start values, right after instantiation.
    fn new(values: &Values) -> Self;
    /// Some parameter changed to `values`: check their physical ranges and
    /// take them, or say which is out of range.
    fn parameters_changed(
        &mut self,
        values: &Values,
        experiment: &Experiment,
    ) -> Result<(), String>;
    /// Something the outputs depend on changed: an input, the time or the
    /// continuous states (a hook for caches; cannot fail).
    fn invalidate(&mut self) {}
    /// fmi2ExitInitializationMode: the simulation starts at
    /// `experiment.start_time` from `values`.
    fn start(
        &mut self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
    ) -> Result<(), String>;
    /// The value of the Real output `spec` at the current communication
    /// point. May be non-finite: the layer refuses to hand that out.
    fn output(
        &self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
        spec: &VariableSpec,
    ) -> Result<f64, String>;
    /// fmi2SetRealInputDerivatives: the `order`-th time derivative of the
    /// Real input with value reference `vr` (finite; the layer checked that
    /// `vr` is a Real input). Models that do not interpolate inputs refuse.
    fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        let _ = value;
        Err(format!(
            "derivative {order} of value reference {vr}: this model does not interpolate inputs (canInterpolateInputs is false)"
        ))
    }
    /// fmi2GetRealOutputDerivatives: the `order`-th time derivative (1 to
    /// maxOutputDerivativeOrder, checked by the layer) of the Real output
    /// `spec`.
    fn output_derivative(
        &self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
        spec: &VariableSpec,
        order: i32,
    ) -> Result<f64, String> {
        let _ = (fixed, values, experiment);
        Err(format!(
            "derivative {order} of {}: maxOutputDerivativeOrder is 0",
            spec.name
        ))
    }
    /// fmi2DoStep from `experiment.time` (= `t`, checked) by `h` (> 0,
    /// finite, within the stop time): advances the model and may change the
    /// values (inputs a model extrapolates); on Err (a discarded step) both
    /// are unchanged.
    fn step(
        &mut self,
        fixed: &Self::Fixed,
        values: &mut Values,
        experiment: &Experiment,
        h: f64,
    ) -> Result<Vec<StepNote>, String>;

    /// FMI 3.0 early return: the time in (`experiment.time`, `experiment.time` +
    /// `h`) of the first event that a step by `h` would pass and that the
    /// importer should see at its instant, if any (SwingKnee: the knee's first
    /// full extension). Changes nothing. Models without such events say None.
    fn next_event(
        &self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
        h: f64,
    ) -> Result<Option<f64>, String> {
        let _ = (fixed, values, experiment, h);
        Ok(None)
    }

    /// Appends the model's part of a serialized FMU state.
    fn write(&self, w: &mut Writer);
    /// Reads what [`Model::write`] wrote, given the values and lifecycle
    /// read before it, checking every field.
    fn read(r: &mut Reader, values: &Values, experiment: &Experiment) -> Result<Self, String>;

    // Model Exchange. The defaults are those of a model without continuous
    // states, event indicators or discrete states; the layer has checked
    // the interface, the state and the lengths (those of `SPEC.states` and
    // `SPEC.event_indicators`).

    /// The continuous states, in the order of `SPEC.states`.
    fn continuous_states(&self, x: &mut [f64]) {
        let _ = x;
    }
    /// fmi2SetContinuousStates (finite, checked); on Err nothing changes.
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        let _ = x;
        Ok(())
    }
    /// fmi2GetNominalsOfContinuousStates: 1 unless a model knows better.
    fn nominals(x: &mut [f64]) {
        x.fill(1.0);
    }
    /// The states' time derivatives at `experiment.time`. May be
    /// non-finite: the layer refuses to hand that out.
    fn derivatives(
        &self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
        dx: &mut [f64],
    ) -> Result<(), String> {
        let _ = (fixed, values, experiment, dx);
        Ok(())
    }
    /// The event indicators at `experiment.time`: an event where one
    /// changes sign.
    fn event_indicators(
        &self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
        z: &mut [f64],
    ) -> Result<(), String> {
        let _ = (fixed, values, experiment, z);
        Ok(())
    }
    /// fmi2NewDiscreteStates at `experiment.time`: the discrete states
    /// updated to the continuous ones; on Err nothing changes.
    fn update_discrete_states(
        &mut self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
    ) -> Result<EventUpdate, String> {
        let _ = (fixed, values, experiment);
        Ok(EventUpdate::default())
    }
    /// fmi2CompletedIntegratorStep: the importer accepted its step to
    /// `experiment.time`; what to log, and whether that was a step event.
    fn completed_integrator_step(
        &mut self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
    ) -> StepEnd {
        let _ = (fixed, values, experiment);
        StepEnd::default()
    }
    /// fmi2GetDirectionalDerivative: `out = J seed`, J the partial
    /// derivatives of the unknowns with respect to the knowns of `direction`
    /// at the current point. Models with providesDirectionalDerivative =
    /// false refuse.
    fn directional_derivative(
        &self,
        fixed: &Self::Fixed,
        values: &Values,
        experiment: &Experiment,
        direction: &Direction,
        out: &mut [f64],
    ) -> Result<(), String> {
        let _ = (fixed, values, experiment, direction, out);
        Err("not supported: providesDirectionalDerivative is false".into())
    }
}
