//! The FMI 2.0 Co-Simulation state machine, as bit flags, and the set of
//! states each function may be called in (FMI 2.0, section 4.2.4).
//!
//! Steps are synchronous, so `stepInProgress` and `stepCanceled` never occur.
//! The standard's `error` state is folded into `Terminated`: after fmi2Error
//! the same calls are allowed (get values, get/set FMU state, reset, free).

/// The state of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 2,
    /// Ready for fmi2DoStep.
    StepComplete = 4,
    /// After fmi2DoStep returned fmi2Discard.
    StepFailed = 8,
    /// After fmi2Terminate, or after any fmi2Error.
    Terminated = 16,
    /// After fmi2Fatal: only fmi2FreeInstance is allowed.
    Fatal = 32,
}

impl State {
    /// The state from its serialized code.
    pub fn from_code(code: u8) -> Option<Self> {
        [
            Self::Instantiated,
            Self::InitializationMode,
            Self::StepComplete,
            Self::StepFailed,
            Self::Terminated,
            Self::Fatal,
        ]
        .into_iter()
        .find(|s| *s as u8 == code)
    }
}

/// A set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask(u8);

impl Mask {
    /// Whether `state` is in the set.
    pub fn allows(self, state: State) -> bool {
        self.0 & state as u8 != 0
    }
}

const fn mask(states: &[State]) -> Mask {
    let mut bits = 0;
    let mut i = 0;
    while i < states.len() {
        bits |= states[i] as u8;
        i += 1;
    }
    Mask(bits)
}

use State::{InitializationMode, Instantiated, StepComplete, StepFailed, Terminated};

/// Every state but Fatal.
pub const ANY_BUT_FATAL: Mask = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
]);
/// fmi2SetupExperiment, fmi2EnterInitializationMode.
pub const BEFORE_INITIALIZATION: Mask = mask(&[Instantiated]);
/// fmi2ExitInitializationMode.
pub const INITIALIZATION: Mask = mask(&[InitializationMode]);
/// fmi2Terminate.
pub const TERMINATE: Mask = mask(&[StepComplete, StepFailed]);
/// fmi2Get{Real,Integer,Boolean,String}, fmi2GetDirectionalDerivative.
pub const GET: Mask = mask(&[InitializationMode, StepComplete, StepFailed, Terminated]);
/// fmi2Set{Real,Integer,Boolean,String}, fmi2SetRealInputDerivatives.
pub const SET: Mask = mask(&[Instantiated, InitializationMode, StepComplete]);
/// fmi2DoStep.
pub const DO_STEP: Mask = mask(&[StepComplete]);
/// fmi2CancelStep: only while a step is in progress, which never happens.
pub const CANCEL_STEP: Mask = mask(&[]);
/// fmi2Get*Status, fmi2GetRealOutputDerivatives.
pub const AFTER_STEP: Mask = mask(&[StepComplete, StepFailed, Terminated]);
