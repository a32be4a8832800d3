//! SwingController through the C API: the third model of the library,
//! chosen by its GUID. Its commands are checked against the model crate's
//! controller (one sample late), its bad calls against the same rules as the
//! other models', and random call sequences, mostly legal for the state
//! reached, against an oracle of the FMI state machine, the variables'
//! rules and the law.

use crate::common;

use common::{log_since, Fmu};
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingcontroller::{self, variables::vr};
use swingknee_model::{CadenceSchedule, Controller, ControllerState, PhaseGains};

fn set_real(fmu: &Fmu, name: &str, v: f64) -> fmi2Status {
    // SAFETY: one reference and one value.
    unsafe { fmi2SetReal(fmu.0, &vr(name), 1, &v) }
}

fn command(fmu: &Fmu) -> (fmi2Status, f64) {
    let mut v = f64::NAN;
    // SAFETY: one reference and one value.
    let s = unsafe { fmi2GetReal(fmu.0, &vr("damper_command"), 1, &mut v) };
    (s, v)
}

fn instance() -> Fmu {
    Fmu::of(swingcontroller::guid(), true)
}

fn set_law(fmu: &Fmu, v: i32) -> fmi2Status {
    // SAFETY: one reference and one value.
    unsafe { fmi2SetInteger(fmu.0, &swingcontroller::variables::vr("controller"), 1, &v) }
}

/// Initialization: setup (start 0, no stop), enter and exit.
fn init(fmu: &Fmu) {
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.0), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.0), OK);
    }
}

#[test]
fn bad_calls_are_refused_with_a_message_and_change_nothing() {
    let fmu = instance();
    let from = common::log_len();
    for (name, value, says) in [
        ("passive_command", 1.5, "passive_command = 1.5 is invalid"),
        ("flexion_gain", -2.0, "flexion_gain = -2 is invalid"),
        ("base_command", f64::NAN, "base_command = NaN is not finite"),
        ("sample_period", 0.0, "sample_period = 0 is invalid"),
        ("cadence", 0.0, "cadence = 0 is invalid"),
    ] {
        assert_eq!(set_real(&fmu, name, value), ERROR, "{name}");
        assert!(
            log_since(from)
                .iter()
                .any(|(s, m)| *s == ERROR && m.contains(says)),
            "{name}: {:?}",
            log_since(from)
        );
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    }
    // Knots out of order, in one call.
    let refs = ["schedule_cadence_2", "schedule_cadence_3"].map(vr);
    // SAFETY: two references and two values.
    assert_eq!(
        unsafe { fmi2SetReal(fmu.0, refs.as_ptr(), 2, [1.0, 0.9].as_ptr()) },
        ERROR
    );
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    assert_eq!(set_law(&fmu, 4), ERROR);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    assert_eq!(set_real(&fmu, "damper_command", 0.1), ERROR, "an output");
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    init(&fmu);
    assert_eq!(command(&fmu), (OK, 0.0), "the start values stand");
    assert_eq!(
        set_real(&fmu, "sample_period", 2e-3),
        ERROR,
        "fixed after initialization"
    );
}

#[test]
fn commands_follow_the_law_one_sample_late_through_the_c_api() {
    let fmu = instance();
    let gains = PhaseGains {
        base: 0.1,
        flexion_onset: 0.8,
        flexion_gain: 4.0,
        extension_onset: 0.4,
        extension_gain: 3.0,
    };
    assert_eq!(set_law(&fmu, 3), OK);
    for (name, v) in [
        ("base_command", gains.base),
        ("flexion_onset", gains.flexion_onset),
        ("flexion_gain", gains.flexion_gain),
        ("extension_onset", gains.extension_onset),
        ("extension_gain", gains.extension_gain),
    ] {
        assert_eq!(set_real(&fmu, name, v), OK, "{name}");
    }
    init(&fmu);
    let law = Controller::Phase(gains);
    let mut memory = ControllerState::default();
    let mut expected = law.initial_command();
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        let angle = 1.1 * (std::f64::consts::PI * k as f64 / 180.0).sin();
        assert_eq!(command(&fmu), (OK, expected), "sample {k}");
        assert_eq!(set_real(&fmu, "knee_angle", angle), OK);
        assert_eq!(fmu.step(t, 1e-3), OK);
        expected = memory.sample(&law, t, angle);
    }
    assert!(memory.extending, "the sweep went through both phases");
}

#[test]
fn a_state_of_another_model_is_refused() {
    let knee = Fmu::new(true);
    let blob = knee.serialize_state();
    let fmu = instance();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let from = common::log_len();
    // SAFETY: live instance, a buffer of its length.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(fmu.0, blob.as_ptr(), blob.len(), &mut state),
            ERROR
        );
    }
    assert!(!log_since(from).is_empty());
}

// ------------------------------------------------ random call sequences

use proptest::prelude::*;

/// A call of a random sequence. Reals by value reference: 0 passive, 10
/// base, 11 flexion onset, 12 flexion gain, 15 sample period, 16 knee angle,
/// 17 the command (an output).
#[derive(Debug, Clone, Copy)]
enum Call {
    SetReal(u32, f64),
    SetLaw(i32),
    Initialize,
    Step(f64),
    Reset,
}

const REALS: [u32; 7] = [0, 10, 11, 12, 15, 16, 17];

fn call() -> impl Strategy<Value = Call> {
    let real = prop_oneof![
        0.0f64..1.0,
        Just(1.5),
        Just(-1.0),
        Just(f64::NAN),
        Just(f64::INFINITY)
    ];
    prop_oneof![
        (0usize..7, real).prop_map(|(i, v)| Call::SetReal(REALS[i], v)),
        (-1i32..5).prop_map(Call::SetLaw),
        Just(Call::Initialize),
        prop_oneof![Just(1e-3), Just(0.0), Just(-1e-3), Just(f64::NAN)].prop_map(Call::Step),
        Just(Call::Reset),
    ]
}

/// What the oracle knows: the FMI state (0 instantiated, 1 stepComplete, 2
/// after an error), the law's constants, the input, the time and the
/// controller's memory and command.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Oracle {
    state: u8,
    law: i32,
    passive: f64,
    gains: PhaseGains,
    period: f64,
    angle: f64,
    time: f64,
    memory: ControllerState,
    command: f64,
}

const FRESH: Oracle = Oracle {
    state: 0,
    law: 1,
    passive: 0.0,
    gains: PhaseGains::OFF,
    period: 1e-3,
    angle: 0.0,
    time: 0.0,
    memory: ControllerState {
        last: None,
        knee_rate: 0.0,
        extending: false,
    },
    command: 0.0,
};

impl Oracle {
    fn law(&self) -> Controller {
        match self.law {
            1 => Controller::Passive(self.passive),
            // The start values: no call here sets the schedule.
            2 => Controller::Scheduled {
                schedule: CadenceSchedule {
                    cadences: [0.6, 0.8, 1.0, 1.2],
                    commands: [0.0; 4],
                },
                cadence: 1.0,
            },
            _ => Controller::Phase(self.gains),
        }
    }
}

/// The status the oracle expects, and the oracle after the call. (Before
/// the start the law may change; the command is the law's initial one at
/// initialization.)
fn expect(o: Oracle, c: Call) -> (fmi2Status, Oracle) {
    let refuse = || (ERROR, Oracle { state: 2, ..o });
    let settable = o.state < 2;
    let unit = |v: f64| (0.0..=1.0).contains(&v);
    let mut n = o;
    match c {
        Call::Reset => return (OK, FRESH),
        Call::SetReal(r, v) if settable && v.is_finite() => match r {
            0 if unit(v) => n.passive = v,
            10 if unit(v) => n.gains.base = v,
            11 => n.gains.flexion_onset = v,
            12 if v >= 0.0 => n.gains.flexion_gain = v,
            15 if o.state == 0 && v > 0.0 => n.period = v,
            16 => n.angle = v,
            _ => return refuse(),
        },
        Call::SetLaw(v) if o.state == 0 && (1..=3).contains(&v) => n.law = v,
        Call::Initialize if o.state == 0 => {
            n.state = 1;
            n.command = o.law().initial_command();
        }
        Call::Step(h) if o.state == 1 && h.is_finite() && h > 0.0 => {
            n.command = n.memory.sample(&o.law(), o.time, o.angle);
            n.time = o.time + h;
        }
        _ => return refuse(),
    }
    (OK, n)
}

fn run(fmu: &Fmu, c: Call, time: f64) -> fmi2Status {
    // SAFETY: a live instance; one reference and one value per call.
    unsafe {
        match c {
            Call::SetReal(r, v) => fmi2SetReal(fmu.0, &r, 1, &v),
            Call::SetLaw(v) => fmi2SetInteger(fmu.0, &0, 1, &v),
            Call::Initialize => {
                let s = fmi2EnterInitializationMode(fmu.0);
                if s != OK {
                    return s;
                }
                fmi2ExitInitializationMode(fmu.0)
            }
            Call::Step(h) => fmi2DoStep(fmu.0, time, h, 1),
            Call::Reset => fmi2Reset(fmu.0),
        }
    }
}

/// A call that moves an instance on from the oracle's state, with plausible
/// arguments: `pick` chooses among them.
fn legal(state: u8, pick: u8, value: f64, h: f64) -> Call {
    match (state, pick % 10) {
        (0, 0) => Call::SetLaw(1 + (pick / 10) as i32 % 3),
        (0, 1) => Call::SetReal(0, value),
        (0, 2) => Call::SetReal(10, value * 0.5),
        (0, 3) => Call::SetReal(11, 0.5 + value * 0.5),
        (0, 4) => Call::SetReal(12, value * 10.0),
        (0, 5) => Call::SetReal(16, value),
        (0, _) => Call::Initialize,
        (1, 0) if pick < 20 => Call::Reset,
        (1, 1 | 2) => Call::SetReal(16, 1.2 * value),
        (1, 3) => Call::SetReal(12, value * 10.0),
        (1, _) => Call::Step(h),
        _ => Call::Reset,
    }
}

/// One position of a sequence: with `hostile`, any call; else the legal
/// call for the state the oracle is in.
#[derive(Debug, Clone, Copy)]
struct Position {
    hostile: bool,
    any: Call,
    pick: u8,
    value: f64,
    h: f64,
}

fn position() -> impl Strategy<Value = Position> {
    (
        prop::bool::weighted(0.1),
        call(),
        any::<u8>(),
        0.0f64..1.0,
        prop_oneof![Just(1e-3), 1e-6f64..0.02],
    )
        .prop_map(|(hostile, any, pick, value, h)| Position {
            hostile,
            any,
            pick,
            value,
            h,
        })
}

/// Random calls, mostly legal for the state reached, some of any kind: each
/// status is the oracle's, a refused call comes with a message, and the
/// command read after every call is the oracle's, to the last bit. Coverage
/// floors keep the run from drifting into the error state.
#[test]
fn random_call_sequences_match_the_oracle() {
    use proptest::test_runner::{Config, RngAlgorithm, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases: 300,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::XorShift,
        ..Config::default()
    });
    let counts = std::cell::Cell::new(([0usize; 3], 0usize));
    runner
        .run(
            &proptest::collection::vec(position(), 10..80),
            |positions| {
                let fmu = instance();
                let mut o = FRESH;
                for p in positions {
                    let c = if p.hostile {
                        p.any
                    } else {
                        legal(o.state, p.pick, p.value, p.h)
                    };
                    let (mut per_state, mut steps) = counts.get();
                    per_state[o.state as usize] += 1;
                    let from = common::log_len();
                    let (want, next) = expect(o, c);
                    let got = run(&fmu, c, o.time);
                    prop_assert_eq!(got, want, "{:?} in {:?}: {:?}", c, o, log_since(from));
                    if got == ERROR {
                        prop_assert!(!log_since(from).is_empty(), "{:?}: no message", c);
                    }
                    steps += (matches!(c, Call::Step(_)) && got == OK) as usize;
                    counts.set((per_state, steps));
                    o = next;
                    // (An output is readable from initialization on.)
                    if o.state == 1 {
                        let (status, u) = command(&fmu);
                        prop_assert_eq!(status, OK);
                        prop_assert_eq!(u, o.command, "after {:?} ({:?})", c, o);
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    let (per_state, steps) = counts.get();
    let calls: usize = per_state.iter().sum();
    let share = |i: usize| per_state[i] as f64 / calls as f64;
    println!(
        "SwingController: {calls} calls (instantiated {:.1} %, stepComplete {:.1} %, after an error {:.1} %), {steps} successful fmi2DoStep",
        100.0 * share(0),
        100.0 * share(1),
        100.0 * share(2)
    );
    assert!(share(1) >= 0.5 && share(2) <= 0.15, "{per_state:?}");
    assert!(steps >= 300 * 10, "{steps} steps");
}
