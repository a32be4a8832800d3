//! Call-sequence fuzzing of the FMI 3.0 functions, in-process and state-aware:
//! each sequence is a list of random numbers that a reference model of the FMI
//! 3.0 state machines (Co-Simulation without Event Mode, section 4.2; Model
//! Exchange, section 3.2; written here from the standard's diagrams, not from
//! fmu/src/state.rs) turns into calls as it goes: most drawn from those the
//! standard allows in the current state, with plausible arguments (which the
//! FMU owes fmi3OK), a tenth hostile (a call the state forbids, a NaN, an
//! unknown or mistyped value reference, a wrong `nValues`, a null pointer, a
//! refused function), checked against the status the model expects. Checked
//! after every call: that status; a message logged for every fmi3Error; every
//! value read with fmi3OK finite; never fmi3Fatal, no panic, no abort. Coverage
//! floors keep it from going vacuous: most calls in Step Mode (CS) or
//! Continuous-Time Mode (ME), and many successful steps.
//!
//! `PROPTEST_CASES=12000 cargo test --release -p swingknee-fmu --test api fmi3::fuzz -- --nocapture`
//! makes about 10^6 calls; the default is a few hundred sequences.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRunner};
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::{ERROR, FATAL, OK};
use swingknee_fmu::ffi3::*;
use swingknee_fmu::swingknee::variables::{vr, MODEL};

use super::fuzz_model::*;
use super::*;
use crate::common::cases;

/// One sequence's harness: the instance, its model, what it counted.
struct Harness {
    fmu: Fmu3,
    m: Model,
    calls: usize,
    in_main_mode: usize,
    steps: usize,
    hostile: usize,
    /// What acts on the next step: the field's gain set, a command above 0,
    /// the MR damper chosen (the FMU's start values: none, none, MR).
    field: (bool, bool, bool),
    /// Successful steps with the commanded damper acting.
    commanded_steps: usize,
}

impl Harness {
    fn new(co_simulation: bool, event_mode: bool) -> Self {
        let fmu = if event_mode {
            let (name, token) = (CString::new("fuzz").unwrap(), token(&MODEL));
            // SAFETY: valid strings.
            Fmu3(unsafe { cs(&name, &token, 1, 1, 1, &[]) })
        } else {
            Fmu3::new(co_simulation)
        };
        // Winter's thigh: the swing a master would step.
        assert_eq!(fmu.set_int(1000 + vr("thigh_source"), 2), OK);
        Harness {
            fmu,
            m: Model {
                co_simulation,
                event_mode,
                s: Instantiated,
                time: 0.0,
                x: [-0.876155, -2.41, 0.0, 0.0],
            },
            calls: 0,
            in_main_mode: 0,
            steps: 0,
            hostile: 0,
            field: (false, false, true),
            commanded_steps: 0,
        }
    }

    /// Makes `call` and checks it against `want`.
    fn play(&mut self, call: Call, want: Expected, seed: u32) -> Result<(), TestCaseError> {
        let c = self.fmu.0;
        let m = self.m;
        self.calls += 1;
        if matches!(m.s, Step | Continuous) {
            self.in_main_mode += 1;
        }
        let mut read = Vec::new();
        // SAFETY: a live instance; every buffer is as long as its count, or
        // the null / wrong count the hostile calls are about.
        let status = unsafe {
            match call {
                EnterInit => fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                ExitInit => fmi3ExitInitializationMode(c),
                Terminate => fmi3Terminate(c),
                Reset => fmi3Reset(c),
                // In Co-Simulation half the parameters set are the field's
                // c_o gain, so that the commanded damper acts (Model
                // Exchange refuses an acting field, docs/model.md).
                SetParameter => {
                    let value = 100.0 + f64::from(seed % 400);
                    let field = m.co_simulation && (seed / 7) % 2 == 0;
                    let name = if field { "field_c_o" } else { "c_o" };
                    let s = fmi3SetFloat64(c, &vr(name), 1, &value, 1);
                    self.field.0 |= field && s == OK;
                    s
                }
                // Half the inputs set are the damper's command.
                SetInput => {
                    let command = (seed / 7) % 2 == 1;
                    let (name, value) = if command {
                        ("damper_command", f64::from(seed % 101) / 100.0)
                    } else {
                        ("thigh_angle", f64::from(seed % 100) / 100.0 - 0.5)
                    };
                    let s = fmi3SetFloat64(c, &vr(name), 1, &value, 1);
                    if command && s == OK {
                        self.field.1 = value > 0.0;
                    }
                    s
                }
                SetSelector => {
                    let damper = 1 + (seed % 2) as i32;
                    let s = fmi3SetInt32(c, &(1000 + vr("damper")), 1, &damper, 1);
                    if s == OK {
                        self.field.2 = damper == 1;
                    }
                    s
                }
                Get => {
                    let refs = [
                        vr("knee_angle"),
                        vr("damper_force"),
                        vr("hip_torque"),
                        fmi_description::fmi3::TIME,
                    ];
                    read = vec![f64::NAN; 4];
                    fmi3GetFloat64(c, refs.as_ptr(), 4, read.as_mut_ptr(), 4)
                }
                DoStep => {
                    let h = [1e-3, 5e-4, 2e-3, 1e-2][seed as usize % 4];
                    let (mut a, mut b, mut e, mut last) = (true, true, true, f64::NAN);
                    let s = fmi3DoStep(c, m.time, h, 0, &mut a, &mut b, &mut e, &mut last);
                    if s == OK {
                        self.steps += 1;
                        self.m.time = last;
                        self.commanded_steps += (self.field == (true, true, true)) as usize;
                    }
                    s
                }
                UpdateDiscreteStates => {
                    let mut f = [false; 5];
                    let mut next = 0.0;
                    let [a, b, d, e, g] = &mut f;
                    fmi3UpdateDiscreteStates(c, a, b, d, e, g, &mut next)
                }
                EnterContinuousTime => fmi3EnterContinuousTimeMode(c),
                EnterEventMode => fmi3EnterEventMode(c),
                EnterStepMode => fmi3EnterStepMode(c),
                SetTime => {
                    self.m.time += 1e-4 * f64::from(1 + seed % 10);
                    fmi3SetTime(c, self.m.time)
                }
                SetStates => {
                    // An explicit Euler step of 0.1 ms from the model's states.
                    let mut dx = [0.0; 4];
                    let s = fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), 4);
                    if s == OK {
                        let x = self.m.x;
                        self.m.x = std::array::from_fn(|i| x[i] + 1e-4 * dx[i]);
                    }
                    fmi3SetContinuousStates(c, self.m.x.as_ptr(), 4)
                }
                Derivatives => {
                    read = vec![f64::NAN; 4];
                    fmi3GetContinuousStateDerivatives(c, read.as_mut_ptr(), 4)
                }
                Indicators => {
                    read = vec![f64::NAN; 1];
                    fmi3GetEventIndicators(c, read.as_mut_ptr(), 1)
                }
                CompletedStep => {
                    let (mut enter, mut stop) = (false, false);
                    let s = fmi3CompletedIntegratorStep(c, 1, &mut enter, &mut stop);
                    if s == OK {
                        self.steps += 1;
                    }
                    s
                }
                SaveRestore => {
                    let mut state: fmi3FMUState = null_mut();
                    let mut s = fmi3GetFMUState(c, &mut state);
                    if s == OK {
                        s = fmi3SetFMUState(c, state);
                        fmi3FreeFMUState(c, &mut state);
                    }
                    s
                }
                NanParameter => fmi3SetFloat64(c, &vr("c_o"), 1, &f64::NAN, 1),
                WrongType => fmi3SetInt32(c, &vr("c_o"), 1, &1, 1),
                WrongCount => fmi3SetFloat64(c, &vr("c_o"), 1, &1.0, 2),
                NullValues => fmi3SetFloat64(c, &vr("c_o"), 1, null(), 1),
                Refused => match seed % 4 {
                    0 => fmi3EvaluateDiscreteStates(c),
                    1 => fmi3EnterConfigurationMode(c),
                    2 => {
                        fmi3GetAdjointDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
                    }
                    _ => fmi3GetClock(c, &0, 1, null_mut()),
                },
            }
        };
        let log = messages();
        prop_assert_ne!(status, FATAL, "{:?} in {:?}", call, m.s);
        prop_assert_eq!(status, want.status, "{:?} in {:?}: {:?}", call, m.s, log);
        if status == ERROR {
            prop_assert!(
                log.iter()
                    .any(|(s, _, message)| *s == ERROR && !message.is_empty()),
                "{:?}: an error without a message",
                call
            );
        }
        if status == OK {
            prop_assert!(
                read.iter().all(|v| v.is_finite()),
                "{:?} read {:?}",
                call,
                read
            );
        }
        self.m.s = want.next;
        if want.next == Instantiated {
            self.m.time = 0.0;
            self.m.x = [-0.876155, -2.41, 0.0, 0.0];
            self.field = (false, false, true);
        }
        Ok(())
    }
}

/// The coverage of a run.
#[derive(Debug, Default)]
struct Coverage {
    sequences: usize,
    calls: usize,
    in_main_mode: usize,
    steps: usize,
    hostile: usize,
    commanded_steps: usize,
}

fn fuzz(co_simulation: bool, event_mode: bool, default: u32) -> Coverage {
    let mut runner = TestRunner::new(Config {
        cases: cases(default),
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::XorShift,
        ..Config::default()
    });
    let coverage = std::cell::RefCell::new(Coverage::default());
    runner
        .run(&prop::collection::vec(any::<u32>(), 20..120), |seeds| {
            messages();
            let mut h = Harness::new(co_simulation, event_mode);
            for (k, &seed) in seeds.iter().enumerate() {
                // A legal prefix (instantiated, initialised) for the first
                // calls; then a tenth hostile.
                let hostile = k >= 2 && seed % 10 == 0;
                let call = if hostile {
                    h.hostile += 1;
                    let pick = seed / 10;
                    match pick % 6 {
                        0 => NanParameter,
                        1 => WrongType,
                        2 => WrongCount,
                        3 => NullValues,
                        4 => Refused,
                        _ => forbidden(h.m.s, co_simulation, pick / 6).unwrap_or(Refused),
                    }
                } else if k == 0 {
                    EnterInit
                } else if k == 1 {
                    ExitInit
                } else {
                    let calls = legal(h.m.s, co_simulation, event_mode);
                    // The first calls of the list are likelier.
                    let r = (seed / 10) as usize % (calls.len() * 2);
                    calls[if r < calls.len() { 0 } else { r - calls.len() }]
                };
                let want = if matches!(
                    call,
                    NanParameter | WrongType | WrongCount | NullValues | Refused
                ) {
                    Expected {
                        status: ERROR,
                        next: Terminated,
                    }
                } else {
                    expected(&h.m, call)
                };
                h.play(call, want, seed)?;
            }
            let mut c = coverage.borrow_mut();
            c.sequences += 1;
            c.calls += h.calls;
            c.in_main_mode += h.in_main_mode;
            c.steps += h.steps;
            c.hostile += h.hostile;
            c.commanded_steps += h.commanded_steps;
            Ok(())
        })
        .unwrap();
    coverage.into_inner()
}

/// Prints a run's coverage and asserts its floors: more than 30 % of the
/// calls in the main mode (`mode`), more than `steps_per_sequence` successful
/// steps (`steps`) a sequence.
fn report(c: &Coverage, what: &str, mode: &str, steps: &str, steps_per_sequence: usize) {
    let share = c.in_main_mode as f64 / c.calls as f64;
    println!(
        "FMI 3.0 {what}: {} sequences, {} calls, {:.1} % in {mode}, {} successful {steps} ({} with the commanded damper acting), {} hostile calls",
        c.sequences,
        c.calls,
        100.0 * share,
        c.steps,
        c.commanded_steps,
        c.hostile
    );
    assert!(share > 0.3, "too few calls in {mode}: {share}");
    assert!(
        c.steps > steps_per_sequence * c.sequences,
        "too few {steps}: {}",
        c.steps
    );
}

#[test]
fn co_simulation_sequences_follow_the_fmi3_state_machine() {
    let c = fuzz(true, false, 150);
    report(&c, "CS", "Step Mode", "fmi3DoStep", 10);
    assert!(
        c.commanded_steps >= 20,
        "too few steps with the commanded damper acting: {}",
        c.commanded_steps
    );
}

#[test]
fn model_exchange_sequences_follow_the_fmi3_state_machine() {
    report(
        &fuzz(false, false, 150),
        "ME",
        "Continuous-Time Mode",
        "fmi3CompletedIntegratorStep",
        1,
    );
}

#[test]
fn co_simulation_with_event_mode_sequences_follow_the_fmi3_state_machine() {
    let c = fuzz(true, true, 150);
    report(&c, "CS with Event Mode", "Step Mode", "fmi3DoStep", 5);
    assert!(
        c.commanded_steps >= 20,
        "too few steps with the commanded damper acting: {}",
        c.commanded_steps
    );
}
