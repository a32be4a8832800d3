//! The fuzzer's reference model of the FMI 3.0 state machines (Co-Simulation
//! without and with Event Mode, Model Exchange), written from the standard's
//! diagrams: the legal calls of each state, calls each state forbids, and the
//! status and next state a call is owed.

use swingknee_fmu::ffi::{ERROR, OK};

/// The FMI 3.0 states this FMU's instances can be in (the standard's error
/// state is folded into Terminated, where this FMU also allows reading values,
/// as docs/reliability.md says).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum S {
    Instantiated,
    Init,
    Step,
    Event,
    Continuous,
    Terminated,
}
pub(super) use S::*;

/// The reference model of one instance.
#[derive(Debug, Clone, Copy)]
pub(super) struct Model {
    pub(super) co_simulation: bool,
    /// Co-Simulation with eventModeUsed (and early return allowed).
    pub(super) event_mode: bool,
    pub(super) s: S,
    pub(super) time: f64,
    /// The ME states the importer set (shank angle, velocity).
    pub(super) x: [f64; 4],
}

/// What the model expects of a call: the status, and the state after it.
pub(super) struct Expected {
    pub(super) status: i32,
    pub(super) next: S,
}

/// The calls the fuzzer makes; `legal` ones come with plausible arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Call {
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    SetParameter,
    SetInput,
    SetSelector,
    Get,
    DoStep,
    UpdateDiscreteStates,
    EnterContinuousTime,
    EnterEventMode,
    EnterStepMode,
    SetTime,
    SetStates,
    Derivatives,
    Indicators,
    CompletedStep,
    SaveRestore,
    // Hostile: each returns fmi3Error wherever it is made.
    NanParameter,
    WrongType,
    WrongCount,
    NullValues,
    Refused,
}
pub(super) use Call::*;

/// The legal calls of state `s` (the standard's transitions and the getters
/// and setters each state allows), the first ones the likelier.
pub(super) fn legal(s: S, co_simulation: bool, event_mode: bool) -> &'static [Call] {
    match (s, co_simulation) {
        (Step, true) if event_mode => &[
            DoStep,
            DoStep,
            DoStep,
            EnterEventMode,
            Get,
            SetInput,
            SaveRestore,
            Terminate,
        ],
        (Event, true) => &[
            EnterStepMode,
            UpdateDiscreteStates,
            Get,
            SetInput,
            SetParameter,
        ],
        (Instantiated, _) => &[EnterInit, SetParameter, SetSelector, SetInput, Get, Reset],
        (Init, true) => &[
            ExitInit,
            SetParameter,
            SetSelector,
            SetInput,
            Get,
            SaveRestore,
        ],
        (Init, false) => &[
            ExitInit,
            SetParameter,
            SetInput,
            Get,
            Derivatives,
            Indicators,
            SaveRestore,
        ],
        (Step, true) => &[
            DoStep,
            DoStep,
            DoStep,
            Get,
            SetInput,
            SetParameter,
            SaveRestore,
            Terminate,
        ],
        (Event, false) => &[
            EnterContinuousTime,
            UpdateDiscreteStates,
            Get,
            SetInput,
            Indicators,
            Derivatives,
        ],
        (Continuous, false) => &[
            SetTime,
            SetStates,
            Derivatives,
            CompletedStep,
            SetTime,
            SetStates,
            Derivatives,
            CompletedStep,
            Indicators,
            Get,
            SetInput,
            EnterEventMode,
            SaveRestore,
            Terminate,
        ],
        (Terminated, _) => &[Reset, Get],
        _ => unreachable!("no such state for this interface"),
    }
}

/// A call the standard forbids in `s` (each is legal in some other state).
pub(super) fn forbidden(s: S, co_simulation: bool, pick: u32) -> Option<Call> {
    let candidates: &[Call] = match (s, co_simulation) {
        (Instantiated, true) => &[ExitInit, DoStep, Terminate],
        (Instantiated, false) => &[ExitInit, SetTime, SetStates, CompletedStep, Derivatives],
        (Init, true) => &[EnterInit, DoStep, Terminate],
        (Init, false) => &[EnterInit, SetStates, CompletedStep, EnterContinuousTime],
        (Step, true) => &[EnterInit, ExitInit, SetSelector],
        (Event, false) => &[
            EnterInit,
            ExitInit,
            SetStates,
            CompletedStep,
            EnterEventMode,
        ],
        (Continuous, false) => &[
            EnterInit,
            ExitInit,
            UpdateDiscreteStates,
            EnterContinuousTime,
        ],
        (Terminated, _) => &[EnterInit, ExitInit],
        _ => &[],
    };
    (!candidates.is_empty()).then(|| candidates[pick as usize % candidates.len()])
}

/// The status and next state the standard (and this FMU's documented choices)
/// give `call` in `m`'s state, with plausible arguments.
pub(super) fn expected(m: &Model, call: Call) -> Expected {
    let ok = |next| Expected { status: OK, next };
    let error = Expected {
        status: ERROR,
        next: Terminated,
    };
    let s = m.s;
    match call {
        EnterInit if s == Instantiated => ok(Init),
        ExitInit if s == Init => ok(if m.co_simulation && !m.event_mode {
            Step
        } else {
            Event
        }),
        // Co-Simulation's Event Mode (eventModeUsed).
        EnterEventMode if s == Step && m.event_mode => ok(Event),
        EnterStepMode if s == Event && m.event_mode => ok(Step),
        UpdateDiscreteStates if s == Event && m.co_simulation && m.event_mode => ok(Event),
        Terminate if matches!(s, Step | Event | Continuous) => ok(Terminated),
        Reset => ok(Instantiated),
        SetParameter | SetSelector if matches!(s, Instantiated | Init) => ok(s),
        // c_o is tunable: settable in Step and Event Mode too.
        SetParameter if matches!(s, Step | Event) => ok(s),
        SetInput if matches!(s, Instantiated | Init | Step | Event | Continuous) => ok(s),
        // FMI 3.0 reads values in every state but Configuration Mode (start
        // values in Instantiated; this FMU also after an error).
        Get => ok(s),
        DoStep if s == Step && m.co_simulation => ok(Step),
        UpdateDiscreteStates | EnterContinuousTime if s == Event => {
            ok(if call == EnterContinuousTime {
                Continuous
            } else {
                Event
            })
        }
        EnterEventMode if s == Continuous => ok(Event),
        SetTime if matches!(s, Event | Continuous) => ok(s),
        SetStates | CompletedStep if s == Continuous => ok(s),
        Derivatives | Indicators if matches!(s, Init | Event | Continuous) => ok(s),
        SaveRestore => ok(s),
        _ => error,
    }
}
