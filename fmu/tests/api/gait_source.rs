//! GaitSource through the C API: the second model served by the same
//! library, chosen by its GUID. Its outputs are checked against the model
//! crate's own motions, and its bad calls against the same rules as
//! SwingKnee's.

use crate::common;

use common::{log_since, Fmu};
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::gaitsource::{self, variables::vr};
use swingknee_model::{winter_harmonic, GaitTable, Scaled, ThighMotion};

const OUTPUTS: [&str; 5] = [
    "thigh_angle",
    "thigh_angular_velocity",
    "thigh_angular_acceleration",
    "hip_acceleration_x",
    "hip_acceleration_y",
];

fn outputs(fmu: &Fmu) -> (fmi2Status, [f64; 5]) {
    let refs = OUTPUTS.map(vr);
    let mut v = [f64::NAN; 5];
    // SAFETY: five references and five values.
    let s = unsafe { fmi2GetReal(fmu.0, refs.as_ptr(), 5, v.as_mut_ptr()) };
    (s, v)
}

fn set_real(fmu: &Fmu, name: &str, v: f64) -> fmi2Status {
    // SAFETY: one reference and one value.
    unsafe { fmi2SetReal(fmu.0, &vr(name), 1, &v) }
}

fn expected(m: &impl ThighMotion, t: f64) -> [f64; 5] {
    let u = m.at(t);
    [
        u.angle,
        u.angular_velocity,
        u.angular_acceleration,
        u.hip_acceleration_x,
        u.hip_acceleration_y,
    ]
}

#[test]
fn outputs_are_the_models_motion_at_each_communication_point() {
    let gait = GaitTable::winter();
    let winter = Scaled::new(gait.thigh().unwrap(), 1.1, 0.95).unwrap();
    let harmonic = Scaled::new(winter_harmonic(&gait).unwrap(), 1.0, 1.0).unwrap();
    for (source, motion) in [(1, &winter as &dyn ThighMotion), (2, &harmonic)] {
        let fmu = Fmu::of(gaitsource::guid(), true);
        if source == 1 {
            assert_eq!(set_real(&fmu, "amplitude_scale", 1.1), OK);
            assert_eq!(set_real(&fmu, "frequency_scale", 0.95), OK);
        }
        // SAFETY: one reference and one value.
        assert_eq!(
            unsafe { fmi2SetInteger(fmu.0, &vr("source"), 1, &source) },
            OK
        );
        fmu.init(Some(0.344));
        let h = 0.004;
        for k in 0..=86 {
            let t = k as f64 * h;
            let (status, got) = outputs(&fmu);
            assert_eq!(status, OK);
            let want = expected(&DynMotion(motion), t);
            for i in 0..5 {
                assert!(
                    (got[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1.0),
                    "source {source}, {} at t = {t}: {} vs {}",
                    OUTPUTS[i],
                    got[i],
                    want[i]
                );
            }
            if k < 86 {
                assert_eq!(fmu.step(t, h), OK);
            }
        }
    }
}

struct DynMotion<'a>(&'a dyn ThighMotion);

impl ThighMotion for DynMotion<'_> {
    fn at(&self, t: f64) -> swingknee_model::ThighInputs {
        self.0.at(t)
    }
}

/// fmi2GetRealOutputDerivatives gives the motion's exact first and second
/// time derivatives (checked against the model's, and against central
/// differences of the outputs themselves).
#[test]
fn output_derivatives_are_the_motions() {
    let gait = GaitTable::winter();
    let motion = Scaled::new(gait.thigh().unwrap(), 1.1, 0.9).unwrap();
    let fmu = Fmu::of(gaitsource::guid(), true);
    assert_eq!(set_real(&fmu, "amplitude_scale", 1.1), OK);
    assert_eq!(set_real(&fmu, "frequency_scale", 0.9), OK);
    fmu.init(None);
    let h = 0.0125;
    for k in 0..8 {
        assert_eq!(fmu.step(k as f64 * h, h), OK);
    }
    let t = 8.0 * h;
    let refs: Vec<u32> = OUTPUTS.iter().flat_map(|&n| [vr(n), vr(n)]).collect();
    let orders: Vec<i32> = (0..5).flat_map(|_| [1, 2]).collect();
    let mut got = [f64::NAN; 10];
    // SAFETY: ten references, orders and values.
    let status = unsafe {
        fmi2GetRealOutputDerivatives(fmu.0, refs.as_ptr(), 10, orders.as_ptr(), got.as_mut_ptr())
    };
    assert_eq!(status, OK);
    let [r1, r2] = swingknee_model::ThighRates::rates(&motion, t);
    let (first, second) = (expected(&Const(r1), 0.0), expected(&Const(r2), 0.0));
    let (d, before, after) = (
        1e-6,
        expected(&motion, t - 1e-6),
        expected(&motion, t + 1e-6),
    );
    for i in 0..5 {
        // (The FMU's time is the sum of the steps, 8 h to rounding.)
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(got[2 * i], first[i]), "{} order 1", OUTPUTS[i]);
        assert!(close(got[2 * i + 1], second[i]), "{} order 2", OUTPUTS[i]);
        let difference = (after[i] - before[i]) / (2.0 * d);
        assert!(
            (difference - first[i]).abs() <= 1e-5 * first[i].abs().max(1.0),
            "{}: {difference} vs {}",
            OUTPUTS[i],
            first[i]
        );
    }
    // Order 3, an input-less model's parameter, and SwingKnee: refused.
    let from = common::log_len();
    let mut v = 0.0;
    // SAFETY: one reference, order and value.
    unsafe {
        let angle = vr("thigh_angle");
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.0, &angle, 1, &3, &mut v),
            ERROR
        );
        assert_eq!(fmi2Reset(fmu.0), OK);
        fmu.init(None);
        let scale = vr("amplitude_scale");
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.0, &scale, 1, &1, &mut v),
            ERROR
        );
        let knee = Fmu::new(true);
        knee.init(None);
        assert_eq!(
            fmi2GetRealOutputDerivatives(knee.0, &27, 1, &1, &mut v),
            ERROR
        );
    }
    let log = log_since(from);
    assert!(log
        .iter()
        .any(|(_, m)| m.contains("order 3 of thigh_angle is not available")));
    assert!(log.iter().any(|(_, m)| m.contains("is not a Real output")));
    assert!(log
        .iter()
        .any(|(_, m)| m.contains("maxOutputDerivativeOrder is 0")));
}

/// A constant motion: `expected` on a rates vector.
struct Const(swingknee_model::ThighInputs);

impl ThighMotion for Const {
    fn at(&self, _: f64) -> swingknee_model::ThighInputs {
        self.0
    }
}

#[test]
fn bad_calls_are_refused_with_a_message() {
    let fmu = Fmu::of(gaitsource::guid(), true);
    let from = common::log_len();
    assert_eq!(set_real(&fmu, "frequency_scale", f64::NAN), ERROR);
    assert!(log_since(from)
        .iter()
        .any(|(s, m)| *s == ERROR && m.contains("frequency_scale = NaN is not finite")));
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    assert_eq!(set_real(&fmu, "amplitude_scale", 0.0), ERROR);
    assert!(log_since(from)
        .iter()
        .any(|(_, m)| m.contains("amplitude_scale = 0 is invalid")));
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    assert_eq!(set_real(&fmu, "thigh_angle", 0.1), ERROR, "an output");
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.0) }, OK);
    fmu.init(None);
    assert_eq!(fmu.step(0.0, -1e-3), ERROR);
    let mut b = 0;
    // SAFETY: live instance, one reference.
    assert_eq!(unsafe { fmi2GetBoolean(fmu.0, &0, 1, &mut b) }, ERROR);
    assert!(log_since(from)
        .iter()
        .any(|(_, m)| m.contains("fmi2GetBoolean: unknown value reference 0")));
}

#[test]
fn overflowing_parameters_give_no_infinite_outputs() {
    let fmu = Fmu::of(gaitsource::guid(), true);
    assert_eq!(set_real(&fmu, "amplitude_scale", 1e300), OK);
    assert_eq!(set_real(&fmu, "frequency_scale", 1e200), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.0), OK);
        let from = common::log_len();
        assert_eq!(fmi2ExitInitializationMode(fmu.0), ERROR);
        assert!(log_since(from)
            .iter()
            .any(|(_, m)| m.contains("would be") && m.contains("parameters out of range")));
    }
    let (status, _) = outputs(&fmu);
    assert_eq!(status, ERROR, "non-finite outputs are refused");

    // Finite at the start but not later: the step is discarded, the time kept.
    let fmu = Fmu::of(gaitsource::guid(), true);
    assert_eq!(set_real(&fmu, "frequency_scale", 1e100), OK);
    fmu.init(None);
    assert_eq!(fmu.step(0.0, 1.0), DISCARD);
    let mut time = f64::NAN;
    // SAFETY: live instance, one value.
    assert_eq!(
        unsafe { fmi2GetRealStatus(fmu.0, LAST_SUCCESSFUL_TIME, &mut time) },
        OK
    );
    assert_eq!(time, 0.0);
}

/// Past the end of Winter's samples (0.3861 s, sooner at a higher
/// frequency_scale) the motion is the splines' extension: the step that
/// crosses it says so, once, and still succeeds; SwingKnee's built-in
/// sources do the same.
#[test]
fn leaving_the_data_is_warned_once() {
    let warnings = |fmu: &Fmu, h: f64, n: usize| {
        let from = common::log_len();
        for k in 0..n {
            assert_eq!(fmu.step(k as f64 * h, h), OK);
        }
        log_since(from)
            .into_iter()
            .filter(|(s, m)| *s == WARNING && m.contains("past the end of the gait data"))
            .map(|(_, m)| m)
            .collect::<Vec<_>>()
    };
    let gait = Fmu::of(gaitsource::guid(), true);
    assert_eq!(set_real(&gait, "frequency_scale", 1.2), OK);
    gait.init(None);
    let said = warnings(&gait, 1e-3, 344);
    assert_eq!(said.len(), 1, "{said:?}");
    assert!(said[0].contains("t = 0.322"), "{}", said[0]);

    let knee = Fmu::new(true);
    assert_eq!(knee.set_int("thigh_source", 2), OK);
    knee.init(None);
    assert_eq!(warnings(&knee, 1e-3, 500).len(), 1);
    let inputs = Fmu::new(true);
    inputs.init(None);
    assert!(
        warnings(&inputs, 1e-3, 500).is_empty(),
        "no warning for the inputs"
    );
}

#[test]
fn a_state_saved_by_swingknee_is_refused_by_gaitsource() {
    let knee = Fmu::new(true);
    let gait = Fmu::of(gaitsource::guid(), true);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instances; the state is freed by the instance that made it.
    unsafe {
        assert_eq!(fmi2GetFMUstate(knee.0, &mut state), OK);
        let from = common::log_len();
        assert_eq!(fmi2SetFMUstate(gait.0, state), ERROR);
        assert!(log_since(from)
            .iter()
            .any(|(_, m)| m.contains("saved by an instance of another model")));
        assert_eq!(fmi2FreeFMUstate(knee.0, &mut state), OK);
    }
}

#[test]
fn serialized_states_continue_identically() {
    let fmu = Fmu::of(gaitsource::guid(), true);
    assert_eq!(set_real(&fmu, "frequency_scale", 1.2), OK);
    fmu.init(None);
    assert_eq!(fmu.step(0.0, 0.1), OK);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0;
    // SAFETY: live instance; buffers of the reported size.
    let bytes = unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.0, &mut state), OK);
        assert_eq!(fmi2SerializedFMUstateSize(fmu.0, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(fmu.0, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut state), OK);
        bytes
    };
    assert_eq!(fmu.step(0.1, 0.05), OK);
    let (_, after) = outputs(&fmu);
    let other = Fmu::of(gaitsource::guid(), true);
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(other.0, bytes.as_ptr(), size, &mut state),
            OK
        );
        assert_eq!(fmi2SetFMUstate(other.0, state), OK);
        assert_eq!(fmi2FreeFMUstate(other.0, &mut state), OK);
    }
    assert_eq!(other.step(0.1, 0.05), OK);
    assert_eq!(outputs(&other), (OK, after));
    // A SwingKnee blob is refused: another GUID.
    let blob = Fmu::new(true).serialize_state();
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(other.0, blob.as_ptr(), blob.len(), &mut state),
            ERROR
        );
    }
}

// ------------------------------------------------ random call sequences

use proptest::prelude::*;

/// A call of a random sequence.
#[derive(Debug, Clone, Copy)]
enum Call {
    SetReal(u32, f64),
    SetInteger(u32, i32),
    Initialize,
    Step(f64),
    Reset,
}

fn call() -> impl Strategy<Value = Call> {
    let real = prop_oneof![
        0.5f64..2.0,
        Just(0.0),
        Just(-1.0),
        Just(f64::NAN),
        Just(f64::INFINITY)
    ];
    prop_oneof![
        (0u32..9, real).prop_map(|(r, v)| Call::SetReal(r, v)),
        (0u32..2, -1i32..4).prop_map(|(r, v)| Call::SetInteger(r, v)),
        Just(Call::Initialize),
        prop_oneof![
            Just(1e-3),
            Just(0.01),
            Just(0.0),
            Just(-1e-3),
            Just(f64::NAN)
        ]
        .prop_map(Call::Step),
        Just(Call::Reset),
    ]
}

/// What the oracle knows: FMI state, parameters, time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Oracle {
    /// 0 instantiated, 1 stepComplete, 2 terminated (after an error).
    state: u8,
    amplitude: f64,
    frequency: f64,
    source: i32,
    time: f64,
}

const FRESH: Oracle = Oracle {
    state: 0,
    amplitude: 1.0,
    frequency: 1.0,
    source: 1,
    time: 0.0,
};

/// The status the oracle expects (from FMI 2.0's state table and the
/// variables' declared ranges), and the oracle after the call.
fn expect(o: Oracle, c: Call) -> (fmi2Status, Oracle) {
    let refuse = || (ERROR, Oracle { state: 2, ..o });
    let ok = |o| (OK, o);
    match c {
        Call::Reset => ok(FRESH),
        Call::SetReal(r, v) => match r {
            0 | 1 if o.state == 0 && v.is_finite() && v > 0.0 => ok(if r == 0 {
                Oracle { amplitude: v, ..o }
            } else {
                Oracle { frequency: v, ..o }
            }),
            _ => refuse(),
        },
        Call::SetInteger(0, v) if o.state == 0 && (1..=2).contains(&v) => {
            ok(Oracle { source: v, ..o })
        }
        Call::SetInteger(..) => refuse(),
        Call::Initialize if o.state == 0 => ok(Oracle { state: 1, ..o }),
        Call::Initialize => refuse(),
        Call::Step(h) if o.state == 1 && h.is_finite() && h > 0.0 => ok(Oracle {
            time: o.time + h,
            ..o
        }),
        Call::Step(_) => refuse(),
    }
}

fn run(fmu: &Fmu, c: Call, time: f64) -> fmi2Status {
    // SAFETY: a live instance; one reference and one value per call.
    unsafe {
        match c {
            Call::SetReal(r, v) => fmi2SetReal(fmu.0, &r, 1, &v),
            Call::SetInteger(r, v) => fmi2SetInteger(fmu.0, &r, 1, &v),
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

/// A call that moves a GaitSource instance on from oracle state `state`,
/// with plausible arguments: `pick` chooses among them.
fn legal(state: u8, pick: u8, value: f64, h: f64) -> Call {
    match (state, pick % 8) {
        (0, 0) => Call::SetReal(0, value),
        (0, 1) => Call::SetReal(1, value),
        (0, 2) => Call::SetInteger(0, 1 + (pick / 8) as i32 % 2),
        (0, _) => Call::Initialize,
        (1, 0) if pick < 16 => Call::Reset,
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
        0.5f64..2.0,
        prop_oneof![Just(1e-3), Just(0.01), 1e-6f64..0.02],
    )
        .prop_map(|(hostile, any, pick, value, h)| Position {
            hostile,
            any,
            pick,
            value,
            h,
        })
}

/// Random calls, mostly legal for the state reached, some of any kind (many
/// of them bad): each status is the oracle's, a refused call comes with a
/// message and changes nothing, and once initialized the outputs are the
/// model's motion for the oracle's parameters at the oracle's time. Coverage
/// floors keep the run from drifting into the error state.
#[test]
fn random_call_sequences_match_the_oracle() {
    use proptest::test_runner::{Config, RngAlgorithm, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases: 200,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::XorShift,
        ..Config::default()
    });
    let gait = GaitTable::winter();
    // Calls made per oracle state (instantiated, stepComplete, terminated)
    // and fmi2DoStep calls that returned fmi2OK.
    let counts = std::cell::Cell::new(([0usize; 3], 0usize));
    runner
        .run(
            &proptest::collection::vec(position(), 10..60),
            |positions| {
                let fmu = Fmu::of(gaitsource::guid(), true);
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
                    prop_assert_eq!(got, want, "{:?} in {:?}", c, o);
                    if got == ERROR {
                        prop_assert!(!log_since(from).is_empty(), "{:?}: no message", c);
                    }
                    steps += matches!(c, Call::Step(_)) as usize * (got == OK) as usize;
                    counts.set((per_state, steps));
                    o = next;
                    if o.state == 0 {
                        continue;
                    }
                    let (status, values) = outputs(&fmu);
                    prop_assert_eq!(status, OK);
                    let motion = if o.source == 1 {
                        expected(
                            &Scaled::new(gait.thigh().unwrap(), o.amplitude, o.frequency).unwrap(),
                            o.time,
                        )
                    } else {
                        expected(
                            &Scaled::new(winter_harmonic(&gait).unwrap(), o.amplitude, o.frequency)
                                .unwrap(),
                            o.time,
                        )
                    };
                    for i in 0..5 {
                        prop_assert!(
                            (values[i] - motion[i]).abs() <= 1e-12 * motion[i].abs().max(1.0),
                            "{} = {} but the model gives {} ({:?})",
                            OUTPUTS[i],
                            values[i],
                            motion[i],
                            o
                        );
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
        "GaitSource: {calls} calls (instantiated {:.1} %, stepComplete {:.1} %, terminated {:.1} %), {steps} successful fmi2DoStep",
        100.0 * share(0),
        100.0 * share(1),
        100.0 * share(2)
    );
    assert!(share(1) >= 0.6 && share(2) <= 0.15, "{per_state:?}");
    assert!(steps >= 200 * 15, "{steps} steps");
}
