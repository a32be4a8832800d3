//! The calls of the ME machine's own transitions and time (fmi2SetTime,
//! fmi2EnterEventMode, fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode,
//! fmi2CompletedIntegratorStep), the directional derivative, and the
//! Co-Simulation functions an ME instance must refuse; checked as in `run`.

use std::ffi::c_char;

use proptest::prelude::*;

use super::calls::{Call, Time};
use super::run::Harness;
use super::{Expect, Model, F, S::*};
use crate::common::log_len;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;

use Expect::Exactly;

impl Harness {
    pub(super) fn mode_call(&mut self, c: &Call, what: &str) -> Result<(), TestCaseError> {
        let (i, t, m) = (self.fmu.0, self.t, self.model);
        let from = log_len();
        // SAFETY (all calls below): `i` is live; every pointer is null or
        // points to a value of its type.
        unsafe {
            match c {
                Call::DirectionalDerivative if t.directional => {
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
                    let e = if m.owes_ok() {
                        Exactly(OK)
                    } else {
                        Expect::OkOrNotFinite
                    };
                    if self.check(F::DirectionalDerivative, e, what, st, from)? == OK {
                        // d knee_angle = d thigh_angle - d shank_angle: 0.5
                        // with the thigh from the inputs, -0.5 built in.
                        prop_assert!(out[0] == 0.5 || out[0] == -0.5, "{} {:?}", what, out);
                        prop_assert!(out[1].is_finite(), "{} {:?}", what, out);
                    }
                }
                Call::DirectionalDerivative => {}
                Call::SetTime(time) => {
                    let to = match *time {
                        Time::Advance(h) => m.time + h,
                        Time::BeforeStart => m.start - 1.0,
                        Time::Raw(v) => v,
                    };
                    let bad = !(to.is_finite() && to >= m.start);
                    if self.check(
                        F::SetTime,
                        Exactly(if bad { ERROR } else { OK }),
                        what,
                        fmi2SetTime(i, to),
                        from,
                    )? == OK
                    {
                        self.model.time = to;
                        self.model.sane &= to.abs() <= 2.0;
                        self.coverage.times_set += 1;
                    }
                }
                Call::EnterEventMode => {
                    if self.check(
                        F::EnterEventMode,
                        Exactly(OK),
                        what,
                        fmi2EnterEventMode(i),
                        from,
                    )? == OK
                    {
                        self.model = Model {
                            s: Event,
                            iterated: false,
                            from_ct: m.s == Continuous,
                            by_indicator: m.pending_event,
                            pending_event: false,
                            last_z: None,
                            ..m
                        };
                    }
                }
                Call::NewDiscreteStates { null } => {
                    let mut info = fmi2EventInfo::default();
                    let p = if *null {
                        std::ptr::null_mut()
                    } else {
                        &mut info as *mut _
                    };
                    let st = fmi2NewDiscreteStates(i, p);
                    if self.check(
                        F::NewDiscreteStates,
                        Exactly(if *null { ERROR } else { OK }),
                        what,
                        st,
                        from,
                    )? == OK
                    {
                        // SwingKnee's phase is a function of the states: the
                        // iteration ends at once, and the model never stops.
                        prop_assert_eq!(info.newDiscreteStatesNeeded, 0, "{:?}", info);
                        prop_assert_eq!(info.terminateSimulation, 0, "{:?}", info);
                        prop_assert!(
                            matches!(info.valuesOfContinuousStatesChanged, 0 | 1),
                            "{:?}",
                            info
                        );
                        prop_assert!(
                            info.nextEventTimeDefined == 0 || info.nextEventTime.is_finite(),
                            "{:?}",
                            info
                        );
                        if !m.iterated && m.from_ct {
                            self.coverage.events += 1;
                            self.coverage.state_events += m.by_indicator as usize;
                        }
                        self.model.iterated = true;
                        if info.valuesOfContinuousStatesChanged == 1 {
                            self.model.x = None;
                        }
                    }
                }
                Call::EnterContinuousTimeMode => {
                    let st = fmi2EnterContinuousTimeMode(i);
                    if self.check(F::EnterContinuousTimeMode, Exactly(OK), what, st, from)? == OK {
                        self.model.s = Continuous;
                    }
                }
                Call::Completed { null } => {
                    let (mut event, mut terminate) = (-1, -1);
                    let pe = if *null == 1 {
                        std::ptr::null_mut()
                    } else {
                        &mut event as *mut _
                    };
                    let pt = if *null == 2 {
                        std::ptr::null_mut()
                    } else {
                        &mut terminate as *mut _
                    };
                    let st = fmi2CompletedIntegratorStep(i, 1, pe, pt);
                    let e = Exactly(if *null != 0 { ERROR } else { OK });
                    if self.check(F::CompletedIntegratorStep, e, what, st, from)? == OK {
                        prop_assert!(
                            matches!(event, 0 | 1) && terminate == 0,
                            "{} {} {}",
                            what,
                            event,
                            terminate
                        );
                        self.model.pending_event |= event == 1;
                        self.coverage.completed += 1;
                    }
                }
                Call::CoSimulation(k) => {
                    let (vr, order, mut v) = (22u32, 1i32, 0.0);
                    let (mut int, mut s) = (0, std::ptr::null::<c_char>());
                    let st = match k {
                        0 => fmi2DoStep(i, m.time, 1e-3, 1),
                        1 => fmi2CancelStep(i),
                        2 => fmi2SetRealInputDerivatives(i, &vr, 1, &order, &v),
                        3 => fmi2GetRealOutputDerivatives(i, &27, 1, &order, &mut v),
                        4 => fmi2GetStatus(i, DO_STEP_STATUS, &mut int),
                        5 => fmi2GetRealStatus(i, LAST_SUCCESSFUL_TIME, &mut v),
                        6 => fmi2GetIntegerStatus(i, DO_STEP_STATUS, &mut int),
                        7 => fmi2GetBooleanStatus(i, TERMINATED, &mut int),
                        _ => fmi2GetStringStatus(i, PENDING_STATUS, &mut s),
                    };
                    self.check(F::CoSimulationOnly, Exactly(ERROR), what, st, from)?;
                }
                _ => unreachable!("not a mode call: {c:?}"),
            }
        }
        Ok(())
    }
}
