//! The driver: one ME instance, its reference model and saved states; each
//! call made through the C API and checked against the reference.

use std::ffi::CString;

use proptest::prelude::*;

use super::calls::{Arity, Call, Time};
use super::{allowed, set_real_expect, worst, Coverage, Expect, Model, Target, F, S::*};
use crate::common::{log_len, log_since, logger, Fmu};
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;

/// One instance under test.
pub struct Harness {
    pub(super) t: &'static Target,
    pub(super) fmu: Fmu,
    pub(super) model: Model,
    pub(super) slots: [(fmi2FMUstate, Option<Model>); 3],
    pub(super) logged: bool,
    pub(super) hostile: bool,
    /// The states changed since the event indicators were last read.
    pub(super) z_due: bool,
    pub coverage: Coverage,
}

impl Drop for Harness {
    fn drop(&mut self) {
        for (h, _) in self.slots.iter_mut() {
            // SAFETY: handles from this instance or null.
            unsafe { fmi2FreeFMUstate(self.fmu.0, h) };
        }
    }
}

/// The length a vector argument is given and whether it is refused
/// (wrong length, or null with elements).
pub(super) fn vector(a: Arity, n: usize) -> (usize, bool, bool) {
    let len = match a {
        Arity::Off(d) => (n as isize + d as isize).max(0) as usize,
        _ => n,
    };
    let null = a == Arity::Null && len > 0;
    (len, null, len != n || null)
}

impl Harness {
    pub fn new(t: &'static Target, log: bool) -> Self {
        let callbacks = CallbackFunctions {
            logger: if log { logger() } else { None },
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        let (name, guid) = (
            CString::new("me").unwrap(),
            CString::new((t.guid)()).unwrap(),
        );
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                MODEL_EXCHANGE,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        Harness {
            t,
            fmu: Fmu(c),
            model: Model::initial(),
            slots: [(std::ptr::null_mut(), None); 3],
            logged: log,
            hostile: false,
            z_due: false,
            coverage: Coverage::default(),
        }
    }

    /// Checks a status against `expect` (Error where `f` is not allowed),
    /// its message, and applies fmi2Error's transition.
    pub(super) fn check(
        &mut self,
        f: F,
        expect: Expect,
        what: &str,
        status: i32,
        from: usize,
    ) -> Result<i32, TestCaseError> {
        self.coverage.checked += 1;
        let s = self.model.s;
        let expect = if allowed(f, s) {
            expect
        } else {
            Expect::Exactly(ERROR)
        };
        prop_assert_ne!(status, FATAL, "{} returned fmi2Fatal in {:?}", what, s);
        let log = log_since(from);
        let ok = match expect {
            Expect::Exactly(x) => status == x,
            Expect::OkOrError => status == OK || status == ERROR,
            Expect::OkOrDiscard => status == OK || status == DISCARD,
            Expect::OkOrNotFinite => {
                status == OK
                    || (status == ERROR
                        && (!self.logged || log.iter().any(|(_, m)| m.contains("is not finite"))))
            }
        };
        prop_assert!(
            ok,
            "{}: status {} in {:?}, expected {:?}; log {:?}",
            what,
            status,
            s,
            expect,
            log
        );
        if status != OK && self.logged {
            let said = log.iter().any(|(st, m)| *st == status && !m.is_empty());
            prop_assert!(said, "{}: status {} without a message", what, status);
        }
        if status == ERROR {
            self.model.s = Terminated;
            self.coverage.hostile_errors += self.hostile as usize;
        }
        Ok(status)
    }

    /// Makes one call, counting the state it is made in.
    pub fn play(&mut self, c: &Call, hostile: bool) -> Result<(), TestCaseError> {
        self.coverage.per_state[self.model.s as usize] += 1;
        self.hostile = hostile;
        self.run(c)?;
        // Whatever happened, the outputs readable in this state are finite.
        if allowed(F::Get, self.model.s) {
            let refs = self.t.outputs;
            let mut v = vec![f64::NAN; refs.len()];
            let from = log_len();
            // SAFETY: as many references as values.
            let st = unsafe { fmi2GetReal(self.fmu.0, refs.as_ptr(), refs.len(), v.as_mut_ptr()) };
            let e = if self.model.owes_ok() {
                Expect::Exactly(OK)
            } else {
                Expect::OkOrNotFinite
            };
            if self.check(F::Get, e, "outputs after the call", st, from)? == OK {
                prop_assert!(
                    v.iter().all(|x| x.is_finite()),
                    "outputs {:?} after {:?}",
                    v,
                    c
                );
            }
        }
        Ok(())
    }

    /// The call a legal `c` becomes in the current state: `c` when an
    /// importer on the legal path would make it here, else the call that
    /// moves the instance on towards Continuous-Time Mode.
    pub fn resolve(&self, c: &Call) -> Call {
        let m = self.model;
        let advance = match m.s {
            Instantiated => Call::EnterInit,
            Init => Call::ExitInit,
            Event if m.iterated => Call::EnterContinuousTimeMode,
            Event => Call::NewDiscreteStates { null: false },
            Continuous if m.pending_event => return Call::EnterEventMode,
            // An integrator reads the indicators where it starts and after
            // every step.
            Continuous if (m.last_z.is_none() || self.z_due) && self.t.ni > 0 => {
                return Call::GetIndicators(Arity::Right)
            }
            Continuous => Call::SetTime(Time::Advance(1e-3)),
            Terminated => Call::Reset,
        };
        let ok = match c {
            Call::SetTime(_)
            | Call::SetStates(..)
            | Call::Completed { .. }
            | Call::EnterEventMode => m.s == Continuous,
            Call::GetDerivatives(_) => allowed(F::GetDerivatives, m.s),
            Call::GetIndicators(_) | Call::GetStates(_) => allowed(F::GetStates, m.s),
            Call::GetNominals(_) => allowed(F::GetNominals, m.s),
            Call::NewDiscreteStates { .. } => m.s == Event,
            Call::SetReal { changes, .. } => {
                if changes
                    .iter()
                    .all(|&(r, v)| set_real_expect(self.t, m.s, r, v) == Expect::Exactly(OK))
                {
                    true
                } else if m.s == Continuous {
                    // A tunable parameter: at an event.
                    return Call::EnterEventMode;
                } else {
                    false
                }
            }
            Call::GetReal { .. } | Call::DirectionalDerivative => allowed(F::Get, m.s),
            Call::SetFmuState { slot } | Call::Serialize { slot, .. }
                if self.slots[*slot].0.is_null() =>
            {
                return Call::GetFmuState {
                    slot: *slot,
                    null: false,
                };
            }
            _ => true,
        };
        if ok {
            c.clone()
        } else {
            advance
        }
    }

    fn run(&mut self, c: &Call) -> Result<(), TestCaseError> {
        let (i, t) = (self.fmu.0, self.t);
        let what = format!("{c:?}");
        let m = self.model;
        let from = log_len();
        use Expect::Exactly;
        // SAFETY (all calls below): `i` is live; every pointer is null or
        // points to as many elements as the count passed with it.
        unsafe {
            match c {
                Call::SetDebugLogging { on, bogus } => {
                    let cats = [c"logEvents", if *bogus { c"bogus" } else { c"logCalls" }];
                    let ptrs = cats.map(|s| s.as_ptr());
                    let st = fmi2SetDebugLogging(i, *on as i32, 2, ptrs.as_ptr());
                    self.check(
                        F::SetDebugLogging,
                        Exactly(if *bogus { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )?;
                }
                Call::SetupExperiment { start, stop } => {
                    let st = fmi2SetupExperiment(
                        i,
                        0,
                        0.0,
                        *start,
                        stop.is_some() as i32,
                        stop.unwrap_or(0.0),
                    );
                    let bad =
                        !start.is_finite() || stop.is_some_and(|s| !(s.is_finite() && s >= *start));
                    if self.check(
                        F::SetupExperiment,
                        Exactly(if bad { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        (self.model.start, self.model.time) = (*start, *start);
                    }
                }
                Call::EnterInit => {
                    if self.check(
                        F::EnterInit,
                        Exactly(OK),
                        &what,
                        fmi2EnterInitializationMode(i),
                        from,
                    )? == OK
                    {
                        self.model.s = Init;
                    }
                }
                Call::ExitInit => {
                    let e = Exactly(if (t.refuses)(&m.selectors) { ERROR } else { OK });
                    if self.check(F::ExitInit, e, &what, fmi2ExitInitializationMode(i), from)? == OK
                    {
                        self.model = Model {
                            s: Event,
                            time: m.start,
                            iterated: false,
                            last_z: None,
                            x: None,
                            ..m
                        };
                    }
                }
                Call::Terminate => {
                    if self.check(F::Terminate, Exactly(OK), &what, fmi2Terminate(i), from)? == OK {
                        self.model.s = Terminated;
                    }
                }
                Call::Reset => {
                    if self.check(F::Reset, Exactly(OK), &what, fmi2Reset(i), from)? == OK {
                        self.model = Model::initial();
                    }
                }
                Call::SetReal { changes, null } => {
                    let refs: Vec<u32> = changes.iter().map(|c| c.0).collect();
                    let vals: Vec<f64> = changes.iter().map(|&(r, v)| v.get(t, r)).collect();
                    let bad = *null && !refs.is_empty();
                    let pv = if *null {
                        std::ptr::null()
                    } else {
                        vals.as_ptr()
                    };
                    let mut e = Exactly(if bad { ERROR } else { OK });
                    for &(r, v) in changes {
                        e = worst(e, set_real_expect(t, m.s, r, v));
                    }
                    if self.check(
                        F::SetReal,
                        e,
                        &what,
                        fmi2SetReal(i, refs.as_ptr(), refs.len(), pv),
                        from,
                    )? == OK
                    {
                        self.model.sane &= changes.iter().all(|(_, v)| v.plausible());
                    }
                }
                Call::SetInteger { changes } => {
                    let refs: Vec<u32> = changes.iter().map(|c| c.0).collect();
                    let vals: Vec<i32> = changes.iter().map(|c| c.1).collect();
                    let fine = changes.iter().all(|&(r, v)| {
                        (r as usize) < t.selectors.len()
                            && (1..=t.selectors[r as usize]).contains(&v)
                            && matches!(m.s, Instantiated | Init)
                    });
                    let st = fmi2SetInteger(i, refs.as_ptr(), refs.len(), vals.as_ptr());
                    if self.check(
                        F::SetDiscrete,
                        Exactly(if fine { OK } else { ERROR }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        for &(r, v) in changes {
                            self.model.selectors[r as usize] = v;
                        }
                    }
                }
                Call::SetBoolean { changes } => {
                    let refs: Vec<u32> = changes.iter().map(|c| c.0).collect();
                    let vals: Vec<i32> = changes.iter().map(|c| c.1).collect();
                    let fine = changes
                        .iter()
                        .all(|&(r, _)| r < t.booleans && matches!(m.s, Instantiated | Init));
                    let st = fmi2SetBoolean(i, refs.as_ptr(), refs.len(), vals.as_ptr());
                    self.check(
                        F::SetDiscrete,
                        Exactly(if fine { OK } else { ERROR }),
                        &what,
                        st,
                        from,
                    )?;
                }
                Call::SetString { n } => {
                    // gait_file naming a file that cannot exist.
                    let (refs, vals) = ([0u32], [c"/nonexistent/gait.csv".as_ptr()]);
                    let st = fmi2SetString(i, refs.as_ptr(), *n, vals.as_ptr());
                    self.check(
                        F::SetDiscrete,
                        Exactly(if *n == 0 { OK } else { ERROR }),
                        &what,
                        st,
                        from,
                    )?;
                }
                Call::GetReal { refs, null } => {
                    let mut out = vec![f64::NAN; refs.len()];
                    let pv = if *null {
                        std::ptr::null_mut()
                    } else {
                        out.as_mut_ptr()
                    };
                    let bad = (*null && !refs.is_empty()) || refs.iter().any(|&r| r >= t.reals);
                    let e = if bad {
                        Exactly(ERROR)
                    } else if m.owes_ok() {
                        Exactly(OK)
                    } else {
                        Expect::OkOrNotFinite
                    };
                    if self.check(
                        F::Get,
                        e,
                        &what,
                        fmi2GetReal(i, refs.as_ptr(), refs.len(), pv),
                        from,
                    )? == OK
                    {
                        prop_assert!(
                            out.iter().all(|v| v.is_finite()),
                            "{} gave {:?} in {:?}",
                            what,
                            out,
                            m.s
                        );
                    }
                }
                Call::GetInteger { refs } => {
                    let mut out = vec![0; refs.len()];
                    let bad = refs.iter().any(|&r| r as usize >= t.selectors.len());
                    let st = fmi2GetInteger(i, refs.as_ptr(), refs.len(), out.as_mut_ptr());
                    if self.check(
                        F::Get,
                        Exactly(if bad { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )? == OK
                    {
                        for (&r, &v) in refs.iter().zip(&out) {
                            prop_assert_eq!(v, m.selectors[r as usize], "{}", what);
                        }
                    }
                }
                Call::GetBoolean { n } => {
                    let (refs, mut out) = (vec![0u32; *n], vec![0; *n]);
                    let bad = *n > 0 && t.booleans == 0;
                    let st = fmi2GetBoolean(i, refs.as_ptr(), *n, out.as_mut_ptr());
                    self.check(
                        F::Get,
                        Exactly(if bad { ERROR } else { OK }),
                        &what,
                        st,
                        from,
                    )?;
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
                        Exactly(if *null { ERROR } else { OK }),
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
                        Exactly(if h.is_null() { ERROR } else { OK }),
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
                    if self.check(F::FmuState, Exactly(OK), &what, st, from)? == OK {
                        prop_assert!(self.slots[*slot].0.is_null());
                        self.slots[*slot].1 = None;
                    }
                }
                Call::Serialize { slot, flip, into } => {
                    self.serialize(*slot, *flip, *into, &what)?
                }
                Call::DirectionalDerivative
                | Call::SetTime(_)
                | Call::EnterEventMode
                | Call::NewDiscreteStates { .. }
                | Call::EnterContinuousTimeMode
                | Call::Completed { .. }
                | Call::CoSimulation(_) => self.mode_call(c, &what)?,
                Call::SetStates(x, a) => self.set_states(*x, *a, &what)?,
                Call::GetStates(a)
                | Call::GetIndicators(a)
                | Call::GetDerivatives(a)
                | Call::GetNominals(a) => self.get_vector(c, *a, &what)?,
            }
        }
        Ok(())
    }
}
