//! The FMI 2.0 state machines of Co-Simulation (section 4.2.4) and Model
//! Exchange (section 3.2.3), as bit flags of one set of states, and the set
//! of states each function may be called in; FMI 3.0's where they differ (at
//! the end). The two machines share
//! `instantiated`, `initializationMode` and `terminated`; their other states
//! are disjoint, so one mask per function serves both, and the functions of
//! one interface check that an instance of the other does not call them in
//! the shared states ([`crate::lifecycle::Interface`]).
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
    /// Co-Simulation: ready for fmi2DoStep.
    StepComplete = 4,
    /// Co-Simulation: after fmi2DoStep returned fmi2Discard.
    StepFailed = 8,
    /// After fmi2Terminate, or after any fmi2Error.
    Terminated = 16,
    /// After fmi2Fatal: only fmi2FreeInstance is allowed.
    Fatal = 32,
    /// Model Exchange: at an event (after fmi2ExitInitializationMode or
    /// fmi2EnterEventMode), where the discrete states are updated; FMI 3.0
    /// Co-Simulation with eventModeUsed too.
    EventMode = 64,
    /// Model Exchange: the importer's integrator moves time and the
    /// continuous states.
    ContinuousTimeMode = 128,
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
            Self::EventMode,
            Self::ContinuousTimeMode,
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

use State::{
    ContinuousTimeMode, EventMode, InitializationMode, Instantiated, StepComplete, StepFailed,
    Terminated,
};

/// Every state but Fatal.
pub const ANY_BUT_FATAL: Mask = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi2SetupExperiment, fmi2EnterInitializationMode.
pub const BEFORE_INITIALIZATION: Mask = mask(&[Instantiated]);
/// fmi2ExitInitializationMode.
pub const INITIALIZATION: Mask = mask(&[InitializationMode]);
/// fmi2Terminate.
pub const TERMINATE: Mask = mask(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode]);
/// fmi2Get{Real,Integer,Boolean,String}, fmi2GetDirectionalDerivative.
pub const GET: Mask = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi2SetReal (which variables, the value store says per state).
pub const SET: Mask = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi2Set{Integer,Boolean,String}: as fmi2SetReal but not in
/// Continuous-Time Mode, where only continuous (Real) inputs may change.
pub const SET_DISCRETE: Mask = mask(&[Instantiated, InitializationMode, StepComplete, EventMode]);
/// fmi2SetRealInputDerivatives (Co-Simulation).
pub const SET_INPUT_DERIVATIVES: Mask = mask(&[Instantiated, InitializationMode, StepComplete]);
/// fmi2DoStep.
pub const DO_STEP: Mask = mask(&[StepComplete]);
/// fmi2CancelStep: only while a step is in progress, which never happens.
pub const CANCEL_STEP: Mask = mask(&[]);
/// fmi2Get*Status, fmi2GetRealOutputDerivatives.
pub const AFTER_STEP: Mask = mask(&[StepComplete, StepFailed, Terminated]);
/// fmi2EnterEventMode.
pub const ENTER_EVENT_MODE: Mask = mask(&[EventMode, ContinuousTimeMode]);
/// fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode.
pub const EVENT: Mask = mask(&[EventMode]);
/// fmi2CompletedIntegratorStep, fmi2SetContinuousStates.
pub const CONTINUOUS_TIME: Mask = mask(&[ContinuousTimeMode]);
/// fmi2SetTime.
pub const SET_TIME: Mask = mask(&[EventMode, ContinuousTimeMode]);
/// fmi2GetEventIndicators, fmi2GetContinuousStates.
pub const GET_STATES: Mask = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);
/// fmi2GetDerivatives.
pub const GET_DERIVATIVES: Mask = mask(&[EventMode, ContinuousTimeMode, Terminated]);
/// fmi2GetNominalsOfContinuousStates.
pub const GET_NOMINALS: Mask = mask(&[Instantiated, EventMode, ContinuousTimeMode, Terminated]);

// FMI 3.0, where its machines differ from FMI 2.0's (the other fmi3 functions
// use the masks above: the states they are allowed in are the same).

/// fmi3Get{Float64,Int32,Boolean,String}: also in Instantiated, where FMI 3.0
/// lets an importer read start values.
pub const GET3: Mask = Mask(GET.0 | Instantiated as u8);
/// fmi3GetContinuousStateDerivatives and fmi3GetNominalsOfContinuousStates:
/// from Initialization Mode on (FMI 2.0 allows the nominals in Instantiated
/// and the derivatives not in Initialization Mode).
pub const GET_STATE_VECTORS3: Mask = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);
/// fmi3EnterEventMode: Model Exchange from Continuous-Time Mode, Co-Simulation
/// (with eventModeUsed) from Step Mode.
pub const ENTER_EVENT_MODE3: Mask = mask(&[ContinuousTimeMode, StepComplete]);
