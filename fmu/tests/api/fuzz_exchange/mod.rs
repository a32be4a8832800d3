//! Call-sequence fuzzing of the Model Exchange interface, in-process: random
//! sequences of FMI calls on ME instances, mostly along a legal path (setup,
//! initialization, event iteration, then an integrator's loop of fmi2SetTime,
//! fmi2SetContinuousStates with explicit Euler steps, derivatives, event
//! indicators and fmi2CompletedIntegratorStep, with state events handled in
//! Event Mode), mixed with hostile calls (wrong state, non-finite times and
//! states, wrong vector lengths, null pointers, Co-Simulation functions,
//! parameters set where they cannot be). Every call is checked against a
//! reference model of the FMI 2.0 ME state machine written here from the
//! standard's state table (section 3.2.3), not from fmu/src/state.rs: the
//! exact status, a logged message for every Discard and Error, finite values
//! read with fmi2OK, never fmi2Fatal (the test process never aborts).
//!
//! It found one disagreement with the table, since fixed: an empty
//! fmi2SetInteger/Boolean/String in Continuous-Time Mode returned fmi2OK (the
//! four setters shared one state mask); the table says fmi2Error.
//!
//! `PROPTEST_CASES=3000 cargo test --release -p swingknee-fmu --test api fuzz_exchange -- --nocapture`
//! for a long run; the default is a few seconds.

use crate::common::cases;
use proptest::test_runner::{Config, RngAlgorithm, TestRunner};

use crate::common::log_clear;
use swingknee_fmu::ffi::{ERROR, OK};

mod calls;
mod modes;
mod run;
mod vectors;

use calls::{sequence, Value};
use run::Harness;

// ---------------------------------------------------------------- the reference model

/// The FMI 2.0 Model Exchange states (the standard's `error` state allows
/// the same calls as `terminated` and is folded into it, as the FMU does).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum S {
    Instantiated,
    Init,
    Event,
    Continuous,
    Terminated,
}
use S::*;

/// The FMI functions an ME importer calls, by their row in the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    /// fmi2Get{Real,Integer,Boolean,String}.
    Get,
    SetReal,
    /// fmi2Set{Integer,Boolean,String}: discrete, not in Continuous-Time Mode.
    SetDiscrete,
    /// fmi2{Get,Set,Free}FMUstate, fmi2{Serialized..,Serialize,DeSerialize}FMUstate.
    FmuState,
    DirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// fmi2GetEventIndicators and fmi2GetContinuousStates (one row each, the
    /// same states).
    GetStates,
    GetDerivatives,
    GetNominals,
    /// fmi2DoStep, fmi2CancelStep, fmi2SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives, fmi2Get*Status: not ME functions.
    CoSimulationOnly,
}

/// Whether the standard allows `f` in `s` (a transcription of the ME table).
pub fn allowed(f: F, s: S) -> bool {
    match f {
        F::SetDebugLogging | F::Reset | F::FmuState => true,
        F::SetupExperiment | F::EnterInit => s == Instantiated,
        F::ExitInit => s == Init,
        F::Terminate => matches!(s, Event | Continuous),
        F::Get | F::DirectionalDerivative => s != Instantiated,
        F::SetReal => s != Terminated,
        // Discrete variables change at events only: not in Continuous-Time
        // Mode, even with no variable at all (the table is about calls).
        F::SetDiscrete => matches!(s, Instantiated | Init | Event),
        F::EnterEventMode | F::SetTime => matches!(s, Event | Continuous),
        F::NewDiscreteStates | F::EnterContinuousTimeMode => s == Event,
        F::CompletedIntegratorStep | F::SetContinuousStates => s == Continuous,
        F::GetStates => s != Instantiated,
        F::GetDerivatives => matches!(s, Event | Continuous | Terminated),
        F::GetNominals => s != Init,
        F::CoSimulationOnly => false,
    }
}

/// What a Real variable is, for fmi2SetReal (footnotes of the table: inputs
/// everywhere but Terminated, tunable parameters also in Event Mode, fixed
/// parameters before the end of initialization, nothing else ever).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Tunable,
    Fixed,
    Input,
    /// An input with a declared range (SwingKnee's damper_command, in
    /// [0, 1]): a plausible value is its start value scaled.
    BoundedInput,
    Other,
}

/// The model under test.
pub struct Target {
    pub guid: fn() -> &'static str,
    /// Number of Real variables (value references 0 .. reals).
    pub reals: u32,
    pub kind: fn(u32) -> Kind,
    pub start: fn(u32) -> f64,
    /// The largest value of each Integer selector (all start at 1).
    pub selectors: &'static [i32],
    pub booleans: u32,
    pub nx: usize,
    pub ni: usize,
    /// The Reals read after every call.
    pub outputs: &'static [u32],
    /// Whether fmi2ExitInitializationMode refuses these selectors.
    pub refuses: fn(&[i32; 5]) -> bool,
    /// Whether explicit Euler steps of up to 1 ms are a plausible
    /// importer's integrator under these selectors (the FMU then owes
    /// fmi2OK along them).
    pub euler_plausible: fn(&[i32; 5]) -> bool,
    pub directional: bool,
}

fn swingknee_kind(vr: u32) -> Kind {
    match vr {
        0..=5 | 46..=49 | 51..=60 => Kind::Tunable,
        6..=21 | 35..=37 | 44 => Kind::Fixed,
        22..=26 => Kind::Input,
        45 => Kind::BoundedInput,
        _ => Kind::Other,
    }
}

fn swingknee_start(vr: u32) -> f64 {
    swingknee_fmu::swingknee::variables::real_starts()
        .get(vr as usize)
        .copied()
        .unwrap_or(1.0)
}

pub static SWINGKNEE: Target = Target {
    guid: swingknee_fmu::swingknee::guid,
    reals: 65,
    kind: swingknee_kind,
    start: swingknee_start,
    selectors: &[3, 2, 3, 2, 2],
    booleans: 1,
    nx: 4,
    ni: 1,
    outputs: &[
        27, 28, 29, 30, 31, 32, 33, 34, 38, 39, 40, 41, 42, 43, 50, 61, 62, 63, 64,
    ],
    // thigh_source = inputs with estimated thigh derivatives has no
    // meaning in ME (documented in swingknee/exchange.rs).
    refuses: |s| s[2] == 1 && s[3] == 2,
    // Not with Spencer's damper (damper = 3): its Bouc-Wen variable is a
    // stiff, nonlinear mode that explicit Euler at 1 ms can blow up within
    // a few steps (a hysteresis rate of NaN after 7 steps with gamma at
    // half its default, found by a long run); the FMU then reports the
    // non-finite output, which is right, but owes no fmi2OK.
    euler_plausible: |s| s[0] != 3,
    directional: true,
};

pub static GAITSOURCE: Target = Target {
    guid: swingknee_fmu::gaitsource::guid,
    reals: 7,
    kind: |vr| if vr < 2 { Kind::Fixed } else { Kind::Other },
    start: |_| 1.0,
    selectors: &[2],
    booleans: 0,
    nx: 0,
    ni: 0,
    outputs: &[2, 3, 4, 5, 6],
    refuses: |_| false,
    euler_plausible: |_| true,
    directional: false,
};

/// What the reference model knows about an instance (and a saved state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    pub s: S,
    pub start: f64,
    pub time: f64,
    pub selectors: [i32; 5],
    /// Every value and state set since fmi2Instantiate or fmi2Reset was
    /// plausible (parameters scaled by 0.5 .. 2, inputs in a swing's range,
    /// states moved by Euler steps of at most 1 ms where the target finds
    /// them plausible): the FMU owes fmi2OK.
    pub sane: bool,
    /// Harness bookkeeping, not the standard's: the event iteration is
    /// done (fmi2NewDiscreteStates asked for no other), the last event
    /// indicator read in Continuous-Time Mode, a state event to handle.
    pub iterated: bool,
    pub last_z: Option<f64>,
    pub pending_event: bool,
    /// Event Mode was entered from Continuous-Time Mode, for a state event.
    pub from_ct: bool,
    pub by_indicator: bool,
    /// The continuous states last set (nx <= 4), until an event may change them.
    pub x: Option<[f64; 4]>,
}

impl Model {
    pub fn initial() -> Self {
        Model {
            s: Instantiated,
            start: 0.0,
            time: 0.0,
            selectors: [1; 5],
            sane: true,
            iterated: false,
            last_z: None,
            pending_event: false,
            from_ct: false,
            by_indicator: false,
            x: None,
        }
    }

    /// Sane values at a time near a swing's (the built-in motions are
    /// extrapolated cubics outside the data).
    pub fn owes_ok(&self) -> bool {
        self.sane && self.time.abs() <= 2.0
    }
}

/// The statuses a call may return.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Expect {
    Exactly(i32),
    /// fmi2OK, or fmi2Error for a value the FMU may judge out of range.
    OkOrError,
    /// fmi2OK, or fmi2Discard for a derivative or indicator not finite.
    OkOrDiscard,
    /// fmi2GetReal: fmi2OK, or fmi2Error saying an output is not finite.
    OkOrNotFinite,
}

/// The status fmi2SetReal owes for one (reference, value) in state `s`.
pub fn set_real_expect(t: &Target, s: S, r: u32, v: Value) -> Expect {
    let settable = r < t.reals
        && match (t.kind)(r) {
            Kind::Tunable => matches!(s, Instantiated | Init | Event),
            Kind::Fixed => matches!(s, Instantiated | Init),
            Kind::Input | Kind::BoundedInput => s != Terminated,
            Kind::Other => false,
        };
    match v {
        _ if !settable => Expect::Exactly(ERROR),
        Value::NonFinite(_) => Expect::Exactly(ERROR),
        Value::Odd(_) if (t.kind)(r) != Kind::Input => Expect::OkOrError,
        _ => Expect::Exactly(OK),
    }
}

pub fn worst(a: Expect, b: Expect) -> Expect {
    match (a, b) {
        (Expect::Exactly(ERROR), _) | (_, Expect::Exactly(ERROR)) => Expect::Exactly(ERROR),
        (Expect::OkOrError, _) | (_, Expect::OkOrError) => Expect::OkOrError,
        (x, _) => x,
    }
}

// ---------------------------------------------------------------- the runs

/// What a fuzz run reached.
#[derive(Debug, Default)]
pub struct Coverage {
    pub sequences: usize,
    pub checked: usize,
    pub per_state: [usize; 5],
    pub derivatives: usize,
    pub completed: usize,
    pub states_set: usize,
    pub times_set: usize,
    /// fmi2EnterEventMode from Continuous-Time Mode, then an fmi2OK
    /// fmi2NewDiscreteStates.
    pub events: usize,
    /// Of those, entered because an event indicator changed sign.
    pub state_events: usize,
    pub hostile_errors: usize,
}

impl Coverage {
    fn add(&mut self, c: &Coverage) {
        self.sequences += 1;
        self.checked += c.checked;
        for (a, b) in self.per_state.iter_mut().zip(c.per_state) {
            *a += b;
        }
        self.derivatives += c.derivatives;
        self.completed += c.completed;
        self.states_set += c.states_set;
        self.times_set += c.times_set;
        self.events += c.events;
        self.state_events += c.state_events;
        self.hostile_errors += c.hostile_errors;
    }

    fn calls(&self) -> usize {
        self.per_state.iter().sum()
    }

    fn share(&self, s: S) -> f64 {
        self.per_state[s as usize] as f64 / self.calls() as f64
    }
}

fn fuzz(target: &'static Target, name: &str, default: u32) -> Coverage {
    let mut runner = TestRunner::new(Config {
        cases: cases(default),
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::XorShift,
        ..Config::default()
    });
    let total = std::cell::RefCell::new(Coverage::default());
    runner
        .run(&sequence(target), |(prefix, steps, log)| {
            log_clear();
            let mut h = Harness::new(target, log);
            for c in &prefix {
                h.play(c, false)?;
            }
            for s in &steps {
                if s.hostile {
                    h.play(&s.any, true)?;
                } else {
                    let c = h.resolve(&s.legal);
                    h.play(&c, false)?;
                }
            }
            total.borrow_mut().add(&h.coverage);
            Ok(())
        })
        .unwrap();
    let c = total.into_inner();
    let shares: Vec<String> = [Instantiated, Init, Event, Continuous, Terminated]
        .iter()
        .map(|&s| format!("{s:?} {:.1} %", 100.0 * c.share(s)))
        .collect();
    println!(
        "{name} ME: fuzzed {} sequences: {} calls ({}), {} checked calls, {} OK fmi2GetDerivatives, \
         {} OK fmi2CompletedIntegratorStep, {} OK fmi2SetContinuousStates, {} OK fmi2SetTime, \
         {} events from Continuous-Time Mode ({} state events), {} hostile calls refused",
        c.sequences,
        c.calls(),
        shares.join(", "),
        c.checked,
        c.derivatives,
        c.completed,
        c.states_set,
        c.times_set,
        c.events,
        c.state_events,
        c.hostile_errors,
    );
    // Coverage floors, so that the harness cannot become vacuous.
    assert!(c.share(Continuous) >= 0.30, "{c:?}");
    assert!(c.share(Terminated) <= 0.15, "{c:?}");
    assert!(c.completed >= 3 * c.sequences, "{c:?}");
    assert!(c.times_set >= 3 * c.sequences, "{c:?}");
    assert!(c.events >= c.sequences / 3, "{c:?}");
    assert!(c.hostile_errors >= c.sequences, "{c:?}");
    c
}

#[test]
fn swingknee_model_exchange_sequences_follow_the_state_machine() {
    let c = fuzz(&SWINGKNEE, "SwingKnee", 250);
    assert!(c.derivatives >= 5 * c.sequences, "{c:?}");
    assert!(c.states_set >= 3 * c.sequences, "{c:?}");
    assert!(c.state_events >= c.sequences / 20, "{c:?}");
}

#[test]
fn gaitsource_model_exchange_sequences_follow_the_state_machine() {
    fuzz(&GAITSOURCE, "GaitSource", 80);
}
