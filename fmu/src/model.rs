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
    /// Some input changed (a hook for caches; cannot fail).
    fn inputs_changed(&mut self) {}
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

    /// Appends the model's part of a serialized FMU state.
    fn write(&self, w: &mut Writer);
    /// Reads what [`Model::write`] wrote, given the values and lifecycle
    /// read before it, checking every field.
    fn read(r: &mut Reader, values: &Values, experiment: &Experiment) -> Result<Self, String>;
}
