//! How the C functions see an instance, whatever its model: the object-safe
//! [`Slave`] trait (implemented once, by [`crate::instance::Instance`]),
//! the outcome of a call, and saved FMU states. No FFI types here.

use std::any::Any;

use crate::lifecycle::Experiment;
use crate::model::{EventUpdate, StepEnd, StepNote};

/// A failed call: the status to return and the message to log. Messages
/// name no C function: `exports` prefixes the one that failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// fmi2Discard: the step could not be completed; the instance is
    /// unchanged and may be restored or stepped differently.
    Discard(String),
    /// fmi2Error: the call was refused; nothing was changed by it.
    Error(String),
}

/// Result of an instance operation.
pub type Outcome<T = ()> = Result<T, Failure>;

/// An fmi2Error outcome with `message`.
pub fn error<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}

/// A saved FMU state: a copy of an instance's data, behind `Any` so that the
/// C layer need not know its model.
pub struct Saved(Box<dyn Any + Send>);

impl Saved {
    /// A copy of `data`.
    pub fn of<T: Clone + Send + 'static>(data: &T) -> Self {
        Saved(Box::new(data.clone()))
    }

    /// The saved data as the model's type, or an error if `self` was saved
    /// by an instance of another model.
    pub fn get<T: 'static>(&self) -> Outcome<&T> {
        self.0.downcast_ref::<T>().ok_or_else(|| {
            Failure::Error("the FMUstate was saved by an instance of another model".into())
        })
    }
}

/// The sizes of a model's Model Exchange vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// The continuous states.
    pub continuous_states: usize,
    /// The event indicators.
    pub event_indicators: usize,
}

/// One instance, as the C functions see it. Every method leaves the
/// instance unchanged when it fails (all-or-nothing), so that the master
/// loses nothing through a bad call.
pub trait Slave: Send {
    /// The state machine and the times (the C layer runs the state machine).
    fn experiment(&mut self) -> &mut Experiment;
    /// fmi2SetupExperiment's tolerance: the value of the model's Real
    /// parameter `tolerance`, set as fmi2SetReal would (checked the same
    /// way), if the model has one; ignored otherwise.
    fn set_tolerance(&mut self, tolerance: f64) -> Outcome;
    /// fmi2ExitInitializationMode: the simulation starts from the values set
    /// and the instance is ready to step.
    fn exit_initialization(&mut self) -> Outcome;
    /// fmi2Reset: back to the values after fmi2Instantiate.
    fn reset(&mut self);
    /// fmi2GetReal: writes the values of `refs` into `out` (same length).
    fn get_reals(&self, refs: &[u32], out: &mut [f64]) -> Outcome;
    /// fmi2GetInteger.
    fn get_integers(&self, refs: &[u32], out: &mut [i32]) -> Outcome;
    /// fmi2GetBoolean (as fmi2Boolean: 1 or 0).
    fn get_booleans(&self, refs: &[u32], out: &mut [i32]) -> Outcome;
    /// fmi2SetReal: `values[i]` to `refs[i]` (same length), all or nothing.
    fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Outcome;
    /// fmi2SetInteger.
    fn set_integers(&mut self, refs: &[u32], values: &[i32]) -> Outcome;
    /// fmi2SetBoolean.
    fn set_booleans(&mut self, refs: &[u32], values: &[bool]) -> Outcome;
    /// fmi2GetString: the values of `refs`, all or none.
    fn get_strings(&self, refs: &[u32]) -> Outcome<Vec<String>>;
    /// fmi2SetString.
    fn set_strings(&mut self, refs: &[u32], values: &[String]) -> Outcome;
    /// fmi2SetRealInputDerivatives: (value reference, order, value).
    fn set_input_derivatives(&mut self, changes: &[(u32, i32, f64)]) -> Outcome;
    /// fmi2GetRealOutputDerivatives: the `orders[i]`-th time derivative of
    /// output `refs[i]` into `out[i]` (all three of one length).
    fn get_output_derivatives(&self, refs: &[u32], orders: &[i32], out: &mut [f64]) -> Outcome;
    /// fmi2DoStep from `t` by `h`; what to log about it (usually nothing).
    fn do_step(&mut self, t: f64, h: f64) -> Outcome<Vec<StepNote>>;
    /// The model's next event strictly inside a step from `t` by `h`
    /// ([`crate::model::Model::next_event`]; one within the communication
    /// points' tolerance of either end is the step's own), where FMI 3.0's
    /// fmi3DoStep may return early. Changes nothing.
    fn event_within(&self, t: f64, h: f64) -> Outcome<Option<f64>>;
    /// fmi2GetFMUstate.
    fn save(&self) -> Saved;
    /// fmi2SetFMUstate.
    fn restore(&mut self, saved: &Saved) -> Outcome;
    /// fmi2SerializeFMUstate's bytes of a saved state.
    fn serialize(&self, saved: &Saved) -> Outcome<Vec<u8>>;
    /// fmi2DeSerializeFMUstate.
    fn deserialize(&self, bytes: &[u8]) -> Outcome<Saved>;
    /// The interface, FMI state and times a saved state holds.
    fn saved_experiment(&self, saved: &Saved) -> Outcome<Experiment>;
    /// fmi2GetDirectionalDerivative: `out = J seed` for the Real unknowns
    /// `unknowns` and knowns `knowns` (`seed` as long as `knowns`, `out` as
    /// `unknowns`).
    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome;

    // Model Exchange (refused on a Co-Simulation instance).

    /// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators.
    fn counts(&self) -> Counts;
    /// fmi2SetTime.
    fn set_time(&mut self, t: f64) -> Outcome;
    /// fmi2SetContinuousStates.
    fn set_continuous_states(&mut self, x: &[f64]) -> Outcome;
    /// fmi2GetContinuousStates.
    fn get_continuous_states(&self, x: &mut [f64]) -> Outcome;
    /// fmi2GetNominalsOfContinuousStates.
    fn get_nominals(&self, x: &mut [f64]) -> Outcome;
    /// fmi2GetDerivatives (fmi2Discard when they are not finite).
    fn get_derivatives(&self, dx: &mut [f64]) -> Outcome;
    /// fmi2GetEventIndicators (fmi2Discard when they are not finite).
    fn get_event_indicators(&self, z: &mut [f64]) -> Outcome;
    /// fmi2EnterEventMode.
    fn enter_event_mode(&mut self) -> Outcome;
    /// fmi2NewDiscreteStates.
    fn new_discrete_states(&mut self) -> Outcome<EventUpdate>;
    /// fmi2EnterContinuousTimeMode.
    fn enter_continuous_time_mode(&mut self) -> Outcome;
    /// fmi2CompletedIntegratorStep: what to log, and a step event.
    fn completed_integrator_step(&mut self) -> Outcome<StepEnd>;
}
