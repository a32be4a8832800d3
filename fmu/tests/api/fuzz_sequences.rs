//! Call-sequence fuzzing of the C API, in-process: random sequences of FMI
//! calls with random (often hostile) arguments, in every state, checked after
//! every call against a reference model of the FMI 2.0 Co-Simulation state
//! machine written here from the standard's state table (section 4.2.4), not
//! from fmu/src/state.rs. Checked after every call: the status is the one the
//! standard (and, where it leaves the choice to the FMU, the documented
//! behaviour) prescribes for that state and those arguments; a Discard or
//! Error comes with a logged message; outputs read with fmi2OK are finite;
//! nothing panics (fmi2Fatal is never returned, the test process never aborts).
//!
//! `PROPTEST_CASES=20000 cargo test --release -p swingknee-fmu --test api fuzz_sequences`
//! for a long run; the default is a few seconds.

use crate::common;

use std::ffi::{c_char, CString};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRunner};

use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::guid;

// ---------------------------------------------------------------- the reference model

/// SwingKnee's number of Real variables (value references 0 to 64; 42, 43,
/// 63 and 64 are the state derivatives, computed like outputs).
const REALS: u32 = 65;

/// The largest value of each Integer selector (all start at 1).
const SELECTOR_MAX: [i32; 5] = [3, 2, 3, 2, 2];

/// The FMI 2.0 Co-Simulation states an instance of this FMU can be in
/// (stepInProgress and stepCanceled need asynchronous steps; the standard's
/// `error` state is entered on fmi2Error and allows the same calls as
/// `terminated` apart from fmi2Get*Status, which this FMU also accepts there:
/// the model folds them, see docs/reliability.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
}
use S::*;

/// The FMI functions, by their row in the standard's state table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    DirectionalDerivative,
    SetInputDerivatives,
    GetOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

/// Whether the standard allows `f` in `s` (a transcription of the table).
fn allowed(f: F, s: S) -> bool {
    match f {
        F::SetDebugLogging | F::Reset | F::FmuState => true,
        F::SetupExperiment | F::EnterInit => s == Instantiated,
        F::ExitInit => s == Init,
        F::Terminate => matches!(s, StepComplete | StepFailed),
        F::Get | F::DirectionalDerivative => s != Instantiated,
        F::Set | F::SetInputDerivatives => matches!(s, Instantiated | Init | StepComplete),
        F::GetOutputDerivatives | F::GetStatus => {
            matches!(s, StepComplete | StepFailed | Terminated)
        }
        F::DoStep => s == StepComplete,
        F::CancelStep => false, // stepInProgress only
    }
}

/// What the reference model knows about an instance (and a saved state).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Model {
    s: S,
    start: f64,
    time: f64,
    stop: Option<f64>,
    /// Every value set since fmi2Instantiate or fmi2Reset was plausible (a
    /// start value scaled by 0.5 .. 2, an input in its range of a swing): a
    /// plausible step must then succeed, and the outputs must be readable.
    sane: bool,
    /// stop_enabled: without the extension stop nothing stiff bounds the
    /// adaptive steps, and a step of 1e6 s is a long but legitimate run.
    stop_enabled: bool,
    /// The Integer selectors (damper, force_convention, thigh_source,
    /// thigh_derivatives, integrator).
    selectors: [i32; 5],
    /// thigh_angle was set since fmi2Instantiate or fmi2Reset.
    angle_set: bool,
}

impl Model {
    fn initial() -> Self {
        Model {
            s: Instantiated,
            start: 0.0,
            time: 0.0,
            stop: None,
            sane: true,
            stop_enabled: true,
            selectors: [1; 5],
            angle_set: false,
        }
    }

    /// Whether the FMU owes plausible calls fmi2OK: sane values, and a time
    /// near a swing's (the built-in motions are extrapolated cubics outside
    /// Winter's 0.386 s, finite but growing as t^3).
    ///
    /// Not when the thigh's velocity and acceleration are estimated from
    /// thigh_angle (thigh_source = 1, thigh_derivatives = 2) and the angle
    /// was set: a plausible angle jumps by up to 1.5 rad between samples a
    /// step apart, implying accelerations (1e9 rad/s2 and more a microsecond
    /// apart) that the integrator may not cross within the steps a step may
    /// take (the documented Discard).
    fn owes_ok(&self) -> bool {
        self.sane && self.time.abs() <= 2.0 && !(self.estimated() && self.angle_set)
    }

    /// thigh_source = 1 (the inputs) with thigh_derivatives = 2 (estimated).
    fn estimated(&self) -> bool {
        self.selectors[2] == 1 && self.selectors[3] == 2
    }
}

/// The statuses a call may return.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    Exactly(fmi2Status),
    /// fmi2OK, or fmi2Error for a value the FMU may judge out of range.
    OkOrError,
    /// fmi2OK, or fmi2Discard when the step cannot be done numerically.
    OkOrDiscard,
    /// fmi2GetReal: fmi2OK, or fmi2Error saying an output is not finite
    /// (finite inputs far out of range can overflow the loads).
    OkOrNotFinite,
}

fn worst(a: Expect, b: Expect) -> Expect {
    use Expect::*;
    match (a, b) {
        (Exactly(ERROR), _) | (_, Exactly(ERROR)) => Exactly(ERROR),
        (OkOrError, _) | (_, OkOrError) => OkOrError,
        (x, _) => x,
    }
}

// ---------------------------------------------------------------- the calls

/// A Real value, tagged with whether the FMU must accept it for a parameter.
#[derive(Debug, Clone, Copy)]
enum Value {
    /// The start value scaled by 0.5 .. 2 (a plausible setting).
    Plausible(f64),
    /// Finite but maybe out of physical range: -1, 0, 1e300, MAX, MIN_POSITIVE...
    Odd(f64),
    NonFinite(f64),
}

impl Value {
    fn get(self, vr: u32) -> f64 {
        match self {
            // Inputs start at 0: a plausible input spans a swing's range,
            // k = 0.5 .. 2 mapped to -0.75 .. 0.75 times the scale.
            Value::Plausible(k) if (22..27).contains(&vr) => {
                let scale = [1.0, 6.0, 60.0, 10.0, 10.0][vr as usize - 22];
                (k - 1.25) * scale
            }
            // damper_command spans [0, 1]; the field's gains, 0 by
            // default, a commanded damper's (up to 400 N s/m and 40 N).
            Value::Plausible(k) if vr == 45 => (k - 0.5) / 1.5,
            Value::Plausible(k) if vr == 46 || vr == 47 => [200.0, 20.0][vr as usize - 46] * k,
            Value::Plausible(k) => start(vr) * k,
            Value::Odd(v) | Value::NonFinite(v) => v,
        }
    }
}

fn start(vr: u32) -> f64 {
    swingknee_fmu::swingknee::variables::real_starts()
        .get(vr as usize)
        .copied()
        .unwrap_or(1.0)
}

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        6 => (0.5f64..2.0).prop_map(Value::Plausible),
        2 => prop_oneof![
            Just(-1.0), Just(0.0), Just(1e300), Just(-1e300), Just(f64::MAX),
            Just(f64::MIN_POSITIVE), Just(1e-300), Just(1e6), Just(-1e4),
        ].prop_map(Value::Odd),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
            .prop_map(Value::NonFinite),
    ]
}

/// Value references: mostly valid, sometimes unknown.
fn real_vr() -> impl Strategy<Value = u32> {
    prop_oneof![10 => 0u32..REALS, 1 => REALS..REALS + 5, 1 => Just(u32::MAX)]
}

/// How a step's currentCommunicationPoint relates to the FMU's time.
#[derive(Debug, Clone, Copy)]
enum Point {
    Right,
    Off(f64),
}

#[derive(Debug, Clone)]
enum Call {
    SetDebugLogging {
        on: bool,
        categories: Vec<Option<&'static str>>,
        null_array: bool,
    },
    SetupExperiment {
        start: f64,
        stop: Option<f64>,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    SetReal {
        changes: Vec<(u32, Value)>,
        null: u8,
    },
    SetInteger {
        changes: Vec<(u32, i32)>,
    },
    SetBoolean {
        changes: Vec<(u32, i32)>,
    },
    SetString {
        n: usize,
    },
    GetReal {
        refs: Vec<u32>,
        null: u8,
    },
    GetInteger {
        refs: Vec<u32>,
    },
    GetBoolean {
        refs: Vec<u32>,
    },
    GetString {
        n: usize,
    },
    DoStep {
        point: Point,
        h: f64,
    },
    CancelStep,
    GetStatus {
        which: u8,
        kind: i32,
        null: bool,
    },
    GetFmuState {
        slot: usize,
        null: bool,
    },
    SetFmuState {
        slot: usize,
    },
    FreeFmuState {
        slot: usize,
    },
    Serialize {
        slot: usize,
        size_delta: i8,
        blob: Blob,
        into: usize,
        null_size: bool,
    },
    SetInputDerivatives {
        vr: u32,
        order: i32,
        value: f64,
        null: bool,
    },
    DirectionalDerivative,
    GetOutputDerivatives,
}

/// What happens to a serialized blob before it is read back.
#[derive(Debug, Clone)]
enum Blob {
    Intact,
    Truncated(usize),
    Flipped(usize, u8),
    Random(Vec<u8>),
}

fn call() -> impl Strategy<Value = Call> {
    let categories = prop::collection::vec(
        prop_oneof![
            Just(Some("logEvents")),
            Just(Some("logCalls")),
            Just(Some("logAll")),
            Just(Some("logStatusError")),
            Just(Some("bogus")),
            Just(None),
        ],
        0..3,
    );
    let time = prop_oneof![
        Just(0.0),
        Just(0.1),
        -1.0f64..1.0,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(1e300),
    ];
    let h = prop_oneof![
        8 => Just(1e-3), 2 => Just(5e-4), 2 => Just(1e-9), 1 => Just(1.0), 2 => 1e-6f64..0.02,
        1 => Just(0.0), 1 => Just(-1e-3), 1 => Just(f64::NAN), 1 => Just(f64::INFINITY),
        1 => Just(1e300), 1 => Just(f64::MIN_POSITIVE),
    ];
    let point = prop_oneof![
        8 => Just(Point::Right),
        1 => prop_oneof![Just(1e-3), Just(-0.5), Just(f64::NAN), Just(f64::INFINITY)].prop_map(Point::Off),
    ];
    let int_vr = prop_oneof![8 => 0u32..4, 1 => 4u32..6, 1 => Just(u32::MAX)];
    let int_val = prop_oneof![8 => 1i32..4, 1 => Just(0), 1 => Just(-7), 1 => Just(i32::MAX), 1 => Just(i32::MIN)];
    let blob = prop_oneof![
        4 => Just(Blob::Intact),
        1 => (0usize..2000).prop_map(Blob::Truncated),
        2 => (0usize..2000, 1u8..=255).prop_map(|(i, x)| Blob::Flipped(i, x)),
        1 => prop::collection::vec(any::<u8>(), 0..600).prop_map(Blob::Random),
    ];
    prop_oneof![
        1 => (any::<bool>(), categories, prop::bool::weighted(0.1))
            .prop_map(|(on, categories, null_array)| Call::SetDebugLogging { on, categories, null_array }),
        3 => (time.clone(), prop::option::weighted(0.6, prop_oneof![Just(0.344), Just(1.0), Just(0.05), time]))
            .prop_map(|(start, stop)| Call::SetupExperiment { start, stop }),
        4 => Just(Call::EnterInit),
        4 => Just(Call::ExitInit),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        6 => (prop::collection::vec((real_vr(), value()), 0..4), prop_oneof![8 => Just(0u8), 1 => Just(1u8), 1 => Just(2u8)])
            .prop_map(|(changes, null)| Call::SetReal { changes, null }),
        3 => prop::collection::vec((int_vr.clone(), int_val.clone()), 0..3).prop_map(|changes| Call::SetInteger { changes }),
        1 => prop::collection::vec((0u32..3, any::<i32>()), 0..2).prop_map(|changes| Call::SetBoolean { changes }),
        1 => (0usize..2).prop_map(|n| Call::SetString { n }),
        6 => (prop::collection::vec(real_vr(), 0..10), prop_oneof![8 => Just(0u8), 1 => Just(1u8), 1 => Just(2u8)])
            .prop_map(|(refs, null)| Call::GetReal { refs, null }),
        1 => prop::collection::vec(int_vr, 0..3).prop_map(|refs| Call::GetInteger { refs }),
        1 => prop::collection::vec(0u32..3, 0..3).prop_map(|refs| Call::GetBoolean { refs }),
        1 => (0usize..2).prop_map(|n| Call::GetString { n }),
        14 => (point, h).prop_map(|(point, h)| Call::DoStep { point, h }),
        1 => Just(Call::CancelStep),
        2 => (0u8..5, -1i32..5, prop::bool::weighted(0.1)).prop_map(|(which, kind, null)| Call::GetStatus { which, kind, null }),
        2 => (0usize..3, prop::bool::weighted(0.1)).prop_map(|(slot, null)| Call::GetFmuState { slot, null }),
        2 => (0usize..3).prop_map(|slot| Call::SetFmuState { slot }),
        1 => (0usize..3).prop_map(|slot| Call::FreeFmuState { slot }),
        2 => (0usize..3, prop_oneof![8 => Just(0i8), 1 => Just(-1i8), 1 => Just(1i8)], blob, 0usize..3, prop::bool::weighted(0.05))
            .prop_map(|(slot, size_delta, blob, into, null_size)| Call::Serialize { slot, size_delta, blob, into, null_size }),
        2 => (prop_oneof![8 => 22u32..27, 1 => 0u32..22, 1 => 27u32..40], prop_oneof![8 => 1i32..3, 1 => Just(0), 1 => Just(3)],
              prop_oneof![8 => -10.0f64..10.0, 1 => Just(f64::NAN), 1 => Just(1e300)], prop::bool::weighted(0.05))
            .prop_map(|(vr, order, value, null)| Call::SetInputDerivatives { vr, order, value, null }),
        1 => Just(Call::DirectionalDerivative),
        1 => Just(Call::GetOutputDerivatives),
    ]
}

// ---------------------------------------------------------------- the driver

/// One instance under test, its reference model and its saved states.
struct Harness {
    fmu: Fmu,
    model: Model,
    slots: [(fmi2FMUstate, Option<Model>); 3],
    calls: usize,
    /// Whether the instance has a logger (else messages are not checked).
    logged: bool,
    /// The calls of the sequence made in each state (before the call), in
    /// the order of `S`.
    per_state: [usize; 5],
    /// fmi2DoStep calls that returned fmi2OK.
    steps: usize,
}

impl Drop for Harness {
    fn drop(&mut self) {
        for (h, _) in self.slots.iter_mut() {
            // SAFETY: handles from this instance or null.
            unsafe { fmi2FreeFMUstate(self.fmu.0, h) };
        }
    }
}

impl Harness {
    /// Checks one C call's status against `expect` (or Error when `f` is
    /// not allowed in the current state), its message, and applies the
    /// reference model's transition for an Error. Returns the status.
    fn check(
        &mut self,
        f: F,
        expect: Expect,
        what: &str,
        status: fmi2Status,
        log_from: usize,
    ) -> Result<fmi2Status, TestCaseError> {
        self.calls += 1;
        let expect = if allowed(f, self.model.s) {
            expect
        } else {
            Expect::Exactly(ERROR)
        };
        prop_assert_ne!(
            status,
            FATAL,
            "{} returned fmi2Fatal in {:?}",
            what,
            self.model.s
        );
        let ok = match expect {
            Expect::Exactly(x) => status == x,
            Expect::OkOrError => status == OK || status == ERROR,
            Expect::OkOrDiscard => status == OK || status == DISCARD,
            Expect::OkOrNotFinite => {
                status == OK
                    || (status == ERROR
                        && (!self.logged
                            || log_since(log_from)
                                .iter()
                                .any(|(_, m)| m.contains("is not finite"))))
            }
        };
        prop_assert!(
            ok,
            "{}: status {} in {:?}, expected {:?}; log {:?}",
            what,
            status,
            self.model.s,
            expect,
            log_since(log_from)
        );
        if status != OK && self.logged {
            let said = log_since(log_from)
                .iter()
                .any(|(s, m)| *s == status && !m.is_empty());
            prop_assert!(said, "{}: status {} without a message", what, status);
        }
        if status == ERROR {
            self.model.s = Terminated;
        }
        Ok(status)
    }

    fn run(&mut self, c: &Call) -> Result<(), TestCaseError> {
        let i = self.fmu.0;
        let from = log_len();
        let what = format!("{c:?}");
        let m = self.model;
        // SAFETY (all calls below): `i` is live; every pointer is null or
        // points to as many elements as the count passed with it.
        unsafe {
            match c {
                Call::SetDebugLogging {
                    on,
                    categories,
                    null_array,
                } => {
                    let owned: Vec<Option<CString>> = categories
                        .iter()
                        .map(|c| c.map(|s| CString::new(s).unwrap()))
                        .collect();
                    let ptrs: Vec<fmi2String> = owned
                        .iter()
                        .map(|c| c.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
                        .collect();
                    let bad = categories.iter().any(|c| matches!(c, None | Some("bogus")));
                    let null = *null_array && !ptrs.is_empty();
                    let p = if null {
                        std::ptr::null()
                    } else {
                        ptrs.as_ptr()
                    };
                    let st = fmi2SetDebugLogging(i, *on as i32, ptrs.len(), p);
                    let e = Expect::Exactly(if bad || null { ERROR } else { OK });
                    self.check(F::SetDebugLogging, e, &what, st, from)?;
                }
                Call::SetupExperiment { start, stop } => {
                    let st = fmi2SetupExperiment(
                        i,
                        0,
                        0.0,
                        *start,
                        stop.is_some() as i32,
                        stop.unwrap_or(f64::NAN),
                    );
                    let bad =
                        !start.is_finite() || stop.is_some_and(|s| !(s.is_finite() && s >= *start));
                    if self.check(
                        F::SetupExperiment,
                        Expect::Exactly(if bad { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        self.model = Model {
                            s: Instantiated,
                            start: *start,
                            time: *start,
                            stop: *stop,
                            ..m
                        };
                    }
                }
                Call::EnterInit => {
                    if self.check(
                        F::EnterInit,
                        Expect::Exactly(OK),
                        &what,
                        fmi2EnterInitializationMode(i),
                        from,
                    )? == OK
                    {
                        self.model.s = Init;
                    }
                }
                Call::ExitInit => {
                    if self.check(
                        F::ExitInit,
                        Expect::Exactly(OK),
                        &what,
                        fmi2ExitInitializationMode(i),
                        from,
                    )? == OK
                    {
                        self.model.s = StepComplete;
                        self.model.time = self.model.start;
                    }
                }
                Call::Terminate => {
                    if self.check(
                        F::Terminate,
                        Expect::Exactly(OK),
                        &what,
                        fmi2Terminate(i),
                        from,
                    )? == OK
                    {
                        self.model.s = Terminated;
                    }
                }
                Call::Reset => {
                    if self.check(F::Reset, Expect::Exactly(OK), &what, fmi2Reset(i), from)? == OK {
                        self.model = Model::initial();
                    }
                }
                Call::SetReal { changes, null } => {
                    let refs: Vec<u32> = changes.iter().map(|c| c.0).collect();
                    let vals: Vec<f64> = changes.iter().map(|&(r, v)| v.get(r)).collect();
                    let n = refs.len();
                    let (pr, pv) = (
                        if *null == 1 {
                            std::ptr::null()
                        } else {
                            refs.as_ptr()
                        },
                        if *null == 2 {
                            std::ptr::null()
                        } else {
                            vals.as_ptr()
                        },
                    );
                    let mut e = Expect::Exactly(OK);
                    if n > 0 && *null != 0 {
                        e = Expect::Exactly(ERROR);
                    }
                    for &(r, v) in changes {
                        e = worst(e, set_real_expect(m.s, r, v));
                    }
                    if self.check(F::Set, e, &what, fmi2SetReal(i, pr, n, pv), from)? == OK {
                        self.model.sane &= changes
                            .iter()
                            .all(|(_, v)| matches!(v, Value::Plausible(_)));
                        self.model.angle_set |= changes.iter().any(|&(r, _)| r == 22);
                    }
                }
                Call::SetInteger { changes } => {
                    let refs: Vec<u32> = changes.iter().map(|c| c.0).collect();
                    let vals: Vec<i32> = changes.iter().map(|c| c.1).collect();
                    let max = SELECTOR_MAX;
                    let mut e = Expect::Exactly(OK);
                    for &(r, v) in changes {
                        // All the selectors are fixed parameters.
                        let fine = (r as usize) < max.len()
                            && (1..=max[r as usize]).contains(&v)
                            && matches!(m.s, Instantiated | Init);
                        e = worst(e, Expect::Exactly(if fine { OK } else { ERROR }));
                    }
                    let st = fmi2SetInteger(i, refs.as_ptr(), refs.len(), vals.as_ptr());
                    if self.check(F::Set, e, &what, st, from)? == OK {
                        for &(r, v) in changes {
                            self.model.selectors[r as usize] = v;
                        }
                    }
                }
                Call::SetBoolean { changes } => {
                    let refs: Vec<u32> = changes.iter().map(|c| c.0).collect();
                    let vals: Vec<i32> = changes.iter().map(|c| c.1).collect();
                    let fine = changes.iter().all(|&(r, _)| r == 0)
                        && (changes.is_empty() || matches!(m.s, Instantiated | Init));
                    let e = Expect::Exactly(if fine { OK } else { ERROR });
                    let st = fmi2SetBoolean(i, refs.as_ptr(), refs.len(), vals.as_ptr());
                    if self.check(F::Set, e, &what, st, from)? == OK {
                        if let Some(&(_, v)) = changes.last() {
                            self.model.stop_enabled = v != 0;
                        }
                    }
                }
                Call::SetString { n } => {
                    // gait_file naming a file that cannot exist: refused
                    // wherever it may be set, and a fixed parameter elsewhere.
                    let refs = [0u32];
                    let vals = [c"/nonexistent/gait.csv".as_ptr()];
                    let e = Expect::Exactly(if *n == 0 { OK } else { ERROR });
                    self.check(
                        F::Set,
                        e,
                        &what,
                        fmi2SetString(i, refs.as_ptr(), *n, vals.as_ptr()),
                        from,
                    )?;
                }
                Call::GetReal { refs, null } => {
                    let n = refs.len();
                    let mut out = vec![f64::NAN; n];
                    let (pr, pv) = (
                        if *null == 1 {
                            std::ptr::null()
                        } else {
                            refs.as_ptr()
                        },
                        if *null == 2 {
                            std::ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        },
                    );
                    let bad = (n > 0 && *null != 0) || refs.iter().any(|&r| r >= REALS);
                    let st = fmi2GetReal(i, pr, n, pv);
                    let e = if bad {
                        Expect::Exactly(ERROR)
                    } else if m.owes_ok() {
                        Expect::Exactly(OK)
                    } else {
                        Expect::OkOrNotFinite
                    };
                    if self.check(F::Get, e, &what, st, from)? == OK {
                        for (r, v) in refs.iter().zip(&out) {
                            prop_assert!(
                                v.is_finite(),
                                "fmi2GetReal gave {} = {} with fmi2OK in {:?}",
                                r,
                                v,
                                m.s
                            );
                        }
                    }
                }
                Call::GetInteger { refs } => {
                    let mut out = vec![0; refs.len()];
                    let bad = refs.iter().any(|&r| r as usize >= SELECTOR_MAX.len());
                    let st = fmi2GetInteger(i, refs.as_ptr(), refs.len(), out.as_mut_ptr());
                    self.check(
                        F::Get,
                        Expect::Exactly(if bad { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )?;
                }
                Call::GetBoolean { refs } => {
                    let mut out = vec![0; refs.len()];
                    let bad = refs.iter().any(|&r| r >= 1);
                    let st = fmi2GetBoolean(i, refs.as_ptr(), refs.len(), out.as_mut_ptr());
                    self.check(
                        F::Get,
                        Expect::Exactly(if bad { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )?;
                }
                Call::GetString { n } => {
                    // gait_file, empty: no file was ever accepted.
                    let refs = [0u32];
                    let mut out = [std::ptr::null::<c_char>()];
                    let st = fmi2GetString(i, refs.as_ptr(), *n, out.as_mut_ptr());
                    if self.check(F::Get, Expect::Exactly(OK), &what, st, from)? == OK && *n == 1 {
                        prop_assert_eq!(std::ffi::CStr::from_ptr(out[0]).to_bytes(), b"");
                    }
                }
                Call::DoStep { point, h } => {
                    let t = match point {
                        Point::Right => m.time,
                        Point::Off(d) => m.time + d,
                    };
                    let bad_h = !(h.is_finite() && *h > 0.0);
                    // Not finite, or off by more than the standard's
                    // tolerance the FMU allows (1e-9 relative): far from 0 an
                    // offset can vanish in rounding (1e300 + 1e-3 == 1e300),
                    // and then the point is the right one.
                    let bad_t = !t.is_finite() || (t - m.time).abs() > 1e-9 * m.time.abs().max(1.0);
                    let past = m.stop.is_some_and(|s| t + h > s + 1e-9 * s.abs().max(1.0));
                    let plausible = (1e-6..=0.02).contains(h) && m.owes_ok();
                    let e = if bad_h || bad_t || past {
                        Expect::Exactly(ERROR)
                    } else if plausible {
                        Expect::Exactly(OK)
                    } else if m.sane && m.stop_enabled && *h >= 1e5 {
                        // The stop's stiffness bounds the steps (to under
                        // 0.1 s for sane values): more than
                        // MAX_SUBSTEPS_PER_STEP of them, refused up front.
                        Expect::Exactly(DISCARD)
                    } else {
                        Expect::OkOrDiscard
                    };
                    let st = self.check(F::DoStep, e, &what, fmi2DoStep(i, t, *h, 1), from)?;
                    if st == OK {
                        self.model.time = t + h;
                        self.steps += 1;
                    } else if st == DISCARD {
                        self.model.s = StepFailed;
                    }
                }
                Call::CancelStep => {
                    self.check(
                        F::CancelStep,
                        Expect::Exactly(ERROR),
                        &what,
                        fmi2CancelStep(i),
                        from,
                    )?;
                }
                Call::GetStatus { which, kind, null } => {
                    let (st, e) = match which {
                        0 => {
                            let mut v = -1;
                            let p = if *null {
                                std::ptr::null_mut()
                            } else {
                                &mut v as *mut _
                            };
                            let st = fmi2GetStatus(i, *kind, p);
                            let e = if *kind != DO_STEP_STATUS {
                                DISCARD
                            } else if *null {
                                ERROR
                            } else {
                                OK
                            };
                            if st == OK {
                                prop_assert_eq!(v, OK);
                            }
                            (st, e)
                        }
                        1 => {
                            let mut v = f64::NAN;
                            let p = if *null {
                                std::ptr::null_mut()
                            } else {
                                &mut v as *mut _
                            };
                            let st = fmi2GetRealStatus(i, *kind, p);
                            let e = if *kind != LAST_SUCCESSFUL_TIME {
                                DISCARD
                            } else if *null {
                                ERROR
                            } else {
                                OK
                            };
                            if st == OK {
                                prop_assert_eq!(v, m.time, "fmi2LastSuccessfulTime");
                            }
                            (st, e)
                        }
                        2 => {
                            let mut v = 0;
                            (fmi2GetIntegerStatus(i, *kind, &mut v), DISCARD)
                        }
                        3 => {
                            let mut v = -1;
                            let p = if *null {
                                std::ptr::null_mut()
                            } else {
                                &mut v as *mut _
                            };
                            let st = fmi2GetBooleanStatus(i, *kind, p);
                            let e = if *kind != TERMINATED {
                                DISCARD
                            } else if *null {
                                ERROR
                            } else {
                                OK
                            };
                            if st == OK {
                                prop_assert_eq!(v, 0);
                            }
                            (st, e)
                        }
                        _ => {
                            let mut v = std::ptr::null();
                            (fmi2GetStringStatus(i, *kind, &mut v), DISCARD)
                        }
                    };
                    self.check(F::GetStatus, Expect::Exactly(e), &what, st, from)?;
                }
                Call::GetFmuState { slot, null } => {
                    let p = if *null {
                        std::ptr::null_mut()
                    } else {
                        &mut self.slots[*slot].0 as *mut _
                    };
                    let st = fmi2GetFMUstate(i, p);
                    if self.check(
                        F::FmuState,
                        Expect::Exactly(if *null { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        self.slots[*slot].1 = Some(m);
                    }
                }
                Call::SetFmuState { slot } => {
                    let (h, saved) = self.slots[*slot];
                    let st = fmi2SetFMUstate(i, h);
                    if self.check(
                        F::FmuState,
                        Expect::Exactly(if h.is_null() { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        self.model = saved.expect("a live handle has a model");
                    }
                }
                Call::FreeFmuState { slot } => {
                    let st = fmi2FreeFMUstate(i, &mut self.slots[*slot].0);
                    if self.check(F::FmuState, Expect::Exactly(OK), &what, st, from)? == OK {
                        prop_assert!(self.slots[*slot].0.is_null());
                        self.slots[*slot].1 = None;
                    }
                }
                Call::Serialize {
                    slot,
                    size_delta,
                    blob,
                    into,
                    null_size,
                } => {
                    let (h, saved) = self.slots[*slot];
                    let mut size = 0usize;
                    let p = if *null_size {
                        std::ptr::null_mut()
                    } else {
                        &mut size as *mut _
                    };
                    let st = fmi2SerializedFMUstateSize(i, h, p);
                    let e = if h.is_null() || *null_size { ERROR } else { OK };
                    if self.check(F::FmuState, Expect::Exactly(e), &what, st, from)? != OK {
                        return Ok(());
                    }
                    let given = (size as isize + *size_delta as isize).max(0) as usize;
                    let mut bytes = vec![0 as c_char; given.max(1)];
                    let from = log_len();
                    let st = fmi2SerializeFMUstate(i, h, bytes.as_mut_ptr(), given);
                    let e = if *size_delta != 0 { ERROR } else { OK };
                    if self.check(F::FmuState, Expect::Exactly(e), &what, st, from)? != OK {
                        return Ok(());
                    }
                    let mut bytes: Vec<u8> = bytes.iter().map(|&b| b as u8).collect();
                    let intact = match blob {
                        Blob::Intact => true,
                        Blob::Truncated(n) => {
                            bytes.truncate(n % size);
                            false
                        }
                        Blob::Flipped(at, x) => {
                            bytes[at % size] ^= x;
                            false
                        }
                        Blob::Random(r) => {
                            bytes = r.clone();
                            false
                        }
                    };
                    let from = log_len();
                    let st = fmi2DeSerializeFMUstate(
                        i,
                        bytes.as_ptr() as *const c_char,
                        bytes.len(),
                        &mut self.slots[*into].0,
                    );
                    let e = if intact { OK } else { ERROR };
                    if self.check(F::FmuState, Expect::Exactly(e), &what, st, from)? == OK {
                        self.slots[*into].1 = saved;
                    }
                }
                Call::SetInputDerivatives {
                    vr,
                    order,
                    value,
                    null,
                } => {
                    let fine = (22..27).contains(vr)
                        && (1..=2).contains(order)
                        && value.is_finite()
                        && !null;
                    let p = if *null {
                        std::ptr::null()
                    } else {
                        value as *const f64
                    };
                    let st = fmi2SetRealInputDerivatives(i, vr, 1, order, p);
                    if self.check(
                        F::SetInputDerivatives,
                        Expect::Exactly(if fine { OK } else { ERROR }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        self.model.sane &= value.abs() <= 10.0;
                    }
                }
                Call::DirectionalDerivative => {
                    // knee_angle and the shank's acceleration against the
                    // thigh angle and the shank angle.
                    let (unknown, known, seed) = ([27u32, 43], [22u32, 28], [1.0, 0.5]);
                    let mut out = [f64::NAN; 2];
                    let st = fmi2GetDirectionalDerivative(
                        i,
                        unknown.as_ptr(),
                        2,
                        known.as_ptr(),
                        2,
                        seed.as_ptr(),
                        out.as_mut_ptr(),
                    );
                    if self.check(
                        F::DirectionalDerivative,
                        Expect::OkOrNotFinite,
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        // d knee_angle = d thigh_angle - d shank_angle, exactly:
                        // 0.5 with the thigh from the inputs, -0.5 with a
                        // built-in source (which ignores thigh_angle); to
                        // rounding with the estimator, whose change under a
                        // unit change of the angle is (angle + 1) - angle.
                        let slack = if m.estimated() {
                            4.0 * f64::EPSILON
                        } else {
                            0.0
                        };
                        prop_assert!(
                            (out[0] - 0.5).abs() <= slack || (out[0] + 0.5).abs() <= slack,
                            "{} {:?}",
                            what,
                            out
                        );
                        prop_assert!(out[1].is_finite(), "{}", what);
                    }
                }
                Call::GetOutputDerivatives => {
                    let st = fmi2GetRealOutputDerivatives(
                        i,
                        std::ptr::null(),
                        0,
                        std::ptr::null(),
                        std::ptr::null_mut(),
                    );
                    self.check(
                        F::GetOutputDerivatives,
                        Expect::Exactly(ERROR),
                        &what,
                        st,
                        from,
                    )?;
                }
            }
        }
        // Whatever happened, the outputs readable in this state are finite.
        if allowed(F::Get, self.model.s) {
            let from = log_len();
            let (st, v) = self.fmu.outputs();
            let e = if self.model.owes_ok() {
                Expect::Exactly(OK)
            } else {
                Expect::OkOrNotFinite
            };
            if self.check(F::Get, e, "outputs after the call", st, from)? == OK {
                prop_assert!(
                    v.iter().all(|x| x.is_finite()),
                    "outputs {:?} after {} in {:?}",
                    v,
                    what,
                    self.model.s
                );
            }
        }
        Ok(())
    }
}

/// The status fmi2SetReal owes for one (reference, value) in state `s`.
fn set_real_expect(s: S, r: u32, v: Value) -> Expect {
    use Expect::*;
    let settable = match r {
        0..=5 | 46..=49 | 51..=60 => matches!(s, Instantiated | Init | StepComplete), // tunable parameters
        6..=21 | 35..=37 | 44 => matches!(s, Instantiated | Init), // fixed parameters
        22..=26 | 45 => matches!(s, Instantiated | Init | StepComplete), // inputs
        _ => false,                                                // outputs, unknown
    };
    if !settable {
        return Exactly(ERROR);
    }
    match v {
        Value::NonFinite(_) => Exactly(ERROR),
        Value::Plausible(_) => Exactly(OK),
        // (damper_command, 45, has a range: an odd value may be outside.)
        Value::Odd(_) if (22..=26).contains(&r) => Exactly(OK),
        Value::Odd(_) => OkOrError,
    }
}

// ---------------------------------------------------------------- state-aware sequences

/// A call the standard allows somewhere, with plausible arguments: the
/// calls that make a run reach and stay in stepComplete.
fn legal_call() -> impl Strategy<Value = Call> {
    let plausible = (0.5f64..2.0).prop_map(Value::Plausible);
    let settable = prop_oneof![3 => 22u32..27, 2 => 0u32..6, 1 => 6u32..22, 1 => 35u32..38, 1 => 45u32..50, 1 => 51u32..61];
    let h = prop_oneof![6 => Just(1e-3), 2 => Just(5e-4), 2 => 1e-6f64..0.02];
    let selector =
        (0..SELECTOR_MAX.len() as u32).prop_flat_map(|r| (Just(r), 1..=SELECTOR_MAX[r as usize]));
    prop_oneof![
        24 => h.prop_map(|h| Call::DoStep { point: Point::Right, h }),
        // Too many substeps: the documented Discard (stepFailed's calls).
        1 => Just(Call::DoStep { point: Point::Right, h: 1e6 }),
        8 => prop::collection::vec((settable, plausible), 1..4)
            .prop_map(|changes| Call::SetReal { changes, null: 0 }),
        6 => prop::collection::vec(0u32..REALS, 1..12).prop_map(|refs| Call::GetReal { refs, null: 0 }),
        2 => prop::collection::vec(selector, 1..3).prop_map(|changes| Call::SetInteger { changes }),
        1 => (0u32..1, 0i32..2).prop_map(|c| Call::SetBoolean { changes: vec![c] }),
        1 => prop::collection::vec(0u32..4, 1..4).prop_map(|refs| Call::GetInteger { refs }),
        2 => (22u32..27, 1i32..3, -10.0f64..10.0)
            .prop_map(|(vr, order, value)| Call::SetInputDerivatives { vr, order, value, null: false }),
        2 => (0usize..3).prop_map(|slot| Call::GetFmuState { slot, null: false }),
        2 => (0usize..3).prop_map(|slot| Call::SetFmuState { slot }),
        2 => (0usize..3, 0usize..3).prop_map(|(slot, into)| Call::Serialize {
            slot, size_delta: 0, blob: Blob::Intact, into, null_size: false
        }),
        1 => Just(Call::GetStatus { which: 1, kind: LAST_SUCCESSFUL_TIME, null: false }),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
    ]
}

/// One position of a sequence: a legal call (made when the standard allows
/// it in the state reached, else the call that moves the instance on) or,
/// with `hostile`, any call at all.
#[derive(Debug, Clone)]
struct Step {
    hostile: bool,
    legal: Call,
    any: Call,
}

fn step() -> impl Strategy<Value = Step> {
    (prop::bool::weighted(0.1), legal_call(), call()).prop_map(|(hostile, legal, any)| Step {
        hostile,
        legal,
        any,
    })
}

/// A legal initialization: a setup, plausible parameters and inputs,
/// fmi2EnterInitializationMode and fmi2ExitInitializationMode.
fn prefix() -> impl Strategy<Value = Vec<Call>> {
    let stop = prop::option::weighted(0.5, prop_oneof![Just(0.344), Just(1.0), Just(2.0)]);
    let start = prop_oneof![3 => Just(0.0), 1 => Just(0.1), 1 => -0.5f64..0.5];
    let plausible = (0.5f64..2.0).prop_map(Value::Plausible);
    let sets = prop::collection::vec(
        prop::collection::vec(
            (prop_oneof![0u32..22, 22u32..27, 35u32..38], plausible),
            1..3,
        )
        .prop_map(|changes| Call::SetReal { changes, null: 0 }),
        0..3,
    );
    let selector =
        (0..SELECTOR_MAX.len() as u32).prop_flat_map(|r| (Just(r), 1..=SELECTOR_MAX[r as usize]));
    let selectors =
        prop::collection::vec(selector, 0..3).prop_map(|changes| Call::SetInteger { changes });
    (start, stop, sets, selectors).prop_map(|(start, stop, sets, selectors)| {
        let mut calls = vec![Call::SetupExperiment { start, stop }, selectors];
        calls.extend(sets);
        calls.extend([Call::EnterInit, Call::ExitInit]);
        calls
    })
}

/// A sequence: mostly with a legal initialization, then 10 to 80 calls.
fn sequence() -> impl Strategy<Value = (Vec<Call>, Vec<Step>)> {
    (
        prop_oneof![9 => prefix(), 1 => Just(Vec::new())],
        prop::collection::vec(step(), 10..80),
    )
}

impl Harness {
    fn new(log: bool) -> Self {
        Harness {
            fmu: Fmu::new(log),
            model: Model::initial(),
            slots: [(std::ptr::null_mut(), None); 3],
            calls: 0,
            logged: log,
            per_state: [0; 5],
            steps: 0,
        }
    }

    /// The call a legal `c` becomes in the current state: `c` itself when
    /// the standard allows it (a step shortened to the stop time), else the
    /// call that moves the instance on towards stepComplete.
    fn resolve(&self, c: &Call) -> Call {
        let m = self.model;
        let advance = match m.s {
            Instantiated => Call::EnterInit,
            Init => Call::ExitInit,
            StepComplete => Call::DoStep {
                point: Point::Right,
                h: 1e-3,
            },
            StepFailed | Terminated => Call::Reset,
        };
        let fixed_ok = matches!(m.s, Instantiated | Init);
        let ok = match c {
            Call::DoStep { h, .. } => {
                if m.s != StepComplete {
                    false
                } else if *h >= 1e5 && !m.stop_enabled {
                    // Not the documented Discard without the stop, but a
                    // run of seconds: an ordinary step instead.
                    return advance;
                } else if let Some(stop) = m.stop {
                    let left = stop - m.time;
                    return if left >= 1e-6 {
                        Call::DoStep {
                            point: Point::Right,
                            h: h.min(left),
                        }
                    } else {
                        Call::Terminate
                    };
                } else {
                    true
                }
            }
            Call::SetReal { changes, .. } => {
                allowed(F::Set, m.s)
                    && (fixed_ok
                        || changes
                            .iter()
                            .all(|(r, _)| matches!(r, 0..=5 | 22..=26 | 45..=49 | 51..=60)))
            }
            Call::SetInteger { .. } | Call::SetBoolean { .. } => fixed_ok,
            Call::GetReal { .. } | Call::GetInteger { .. } => allowed(F::Get, m.s),
            Call::SetInputDerivatives { .. } => allowed(F::SetInputDerivatives, m.s),
            Call::SetFmuState { slot } | Call::Serialize { slot, .. } => {
                if self.slots[*slot].0.is_null() {
                    return Call::GetFmuState {
                        slot: *slot,
                        null: false,
                    };
                }
                true
            }
            Call::GetStatus { .. } => allowed(F::GetStatus, m.s),
            Call::Terminate => allowed(F::Terminate, m.s),
            _ => true,
        };
        if ok {
            c.clone()
        } else {
            advance
        }
    }

    /// Makes one call of the sequence, counting the state it is made in.
    fn play(&mut self, c: &Call) -> Result<(), TestCaseError> {
        self.per_state[self.model.s as usize] += 1;
        self.run(c)
    }
}

/// What a fuzz run reached: calls per state, successful steps.
#[derive(Debug, Default)]
struct Coverage {
    sequences: usize,
    calls: usize,
    checked: usize,
    per_state: [usize; 5],
    steps: usize,
}

impl Coverage {
    fn add(&mut self, h: &Harness) {
        self.sequences += 1;
        self.checked += h.calls;
        for (a, b) in self.per_state.iter_mut().zip(h.per_state) {
            *a += b;
        }
        self.calls += h.per_state.iter().sum::<usize>();
        self.steps += h.steps;
    }

    fn share(&self, s: S) -> f64 {
        self.per_state[s as usize] as f64 / self.calls as f64
    }
}

#[test]
fn random_call_sequences_follow_the_state_machine() {
    let mut runner = TestRunner::new(Config {
        cases: cases(300),
        failure_persistence: None,
        // ChaCha, the default generator, is most of the run time in a debug
        // build; XorShift is ample for test inputs.
        rng_algorithm: RngAlgorithm::XorShift,
        ..Config::default()
    });
    let coverage = std::cell::RefCell::new(Coverage::default());
    runner
        .run(&(sequence(), any::<bool>()), |((prefix, steps), log)| {
            log_clear();
            let mut h = Harness::new(log);
            for c in &prefix {
                h.play(c)?;
            }
            for s in &steps {
                let c = if s.hostile {
                    s.any.clone()
                } else {
                    h.resolve(&s.legal)
                };
                h.play(&c)?;
            }
            coverage.borrow_mut().add(&h);
            Ok(())
        })
        .unwrap();
    let c = coverage.into_inner();
    let shares: Vec<String> = [Instantiated, Init, StepComplete, StepFailed, Terminated]
        .iter()
        .map(|&s| format!("{s:?} {:.1} %", 100.0 * c.share(s)))
        .collect();
    println!(
        "fuzzed {} sequences: {} calls ({}), {} checked calls, {} successful fmi2DoStep",
        c.sequences,
        c.calls,
        shares.join(", "),
        c.checked,
        c.steps
    );
    // Coverage floors, so that the fuzzer cannot become vacuous again (with
    // the default 300 sequences; measured figures in docs/reliability.md).
    assert!(c.share(StepComplete) >= 0.45, "{c:?}");
    assert!(c.share(Terminated) <= 0.15, "{c:?}");
    assert!(c.share(StepFailed) >= 0.002, "{c:?}");
    assert!(c.steps >= 10 * c.sequences, "{c:?}");
}

/// fmi2Instantiate with random arguments: an instance exactly when they are
/// valid, never a crash.
#[test]
fn random_instantiate_arguments() {
    let mut runner = TestRunner::new(Config {
        cases: cases(200),
        failure_persistence: None,
        ..Config::default()
    });
    let name = prop_oneof![Just(Some("a")), Just(Some("")), Just(None)];
    let guid_arg = prop_oneof![Just(0u8), Just(1u8), Just(2u8)];
    let location = prop_oneof![
        Just(None),
        Just(Some("")),
        Just(Some("file:///nonexistent/dir")),
        Just(Some("not a uri")),
        Just(Some("http://example.invalid/")),
        Just(Some("file:///tmp")),
    ];
    runner
        .run(
            &(
                name,
                -1i32..3,
                guid_arg,
                location,
                any::<bool>(),
                any::<bool>(),
            ),
            |(name, kind, g, location, null_callbacks, logging)| {
                let name_c = name.map(|s| CString::new(s).unwrap());
                let guid_c = match g {
                    0 => Some(CString::new(guid()).unwrap()),
                    1 => Some(CString::new("{bad}").unwrap()),
                    _ => None,
                };
                let loc_c = location.map(|s| CString::new(s).unwrap());
                let callbacks = CallbackFunctions {
                    logger: logger(),
                    allocate_memory: None,
                    free_memory: None,
                    step_finished: None,
                    component_environment: std::ptr::null_mut(),
                };
                let p = |c: &Option<CString>| c.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
                // SAFETY: strings null or NUL-terminated, callbacks null or valid.
                let c = unsafe {
                    fmi2Instantiate(
                        p(&name_c),
                        kind,
                        p(&guid_c),
                        p(&loc_c),
                        if null_callbacks {
                            std::ptr::null()
                        } else {
                            &callbacks
                        },
                        0,
                        logging as i32,
                    )
                };
                let valid = name == Some("a")
                    && (kind == CO_SIMULATION || kind == MODEL_EXCHANGE)
                    && g == 0
                    && !null_callbacks
                    && matches!(location, None | Some(""));
                prop_assert_eq!(
                    !c.is_null(),
                    valid,
                    "{:?} {} {} {:?}",
                    name,
                    kind,
                    g,
                    location
                );
                // SAFETY: null or live.
                unsafe { fmi2FreeInstance(c) };
                Ok(())
            },
        )
        .unwrap();
}
