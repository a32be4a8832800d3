//! The calls with vector arguments (the continuous states, their
//! derivatives and nominals, the event indicators) and the serialized FMU
//! state, checked as in `run`.

use std::ffi::c_char;

use proptest::prelude::*;

use super::calls::{Arity, Call, States};
use super::run::{vector, Harness};
use super::{allowed, Expect, F, S};
use crate::common::log_len;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;

use Expect::Exactly;

impl Harness {
    /// fmi2SetContinuousStates; an Euler step first reads the states and
    /// the derivatives (two more checked calls).
    pub(super) fn set_states(
        &mut self,
        x: States,
        a: Arity,
        what: &str,
    ) -> Result<(), TestCaseError> {
        let (i, nx, m) = (self.fmu.0, self.t.nx, self.model);
        let (len, null, bad) = vector(a, nx);
        let (values, plausible) = match x {
            States::Euler(h) if !bad && nx > 0 && allowed(F::SetContinuousStates, m.s) => {
                let (mut x, mut dx) = (vec![f64::NAN; nx], vec![f64::NAN; nx]);
                let from = log_len();
                // SAFETY: nx writable elements.
                let st = unsafe { fmi2GetContinuousStates(i, x.as_mut_ptr(), nx) };
                if self.check(
                    F::GetStates,
                    Exactly(OK),
                    "the states of an Euler step",
                    st,
                    from,
                )? != OK
                {
                    return Ok(());
                }
                prop_assert!(x.iter().all(|v| v.is_finite()), "states {:?}", x);
                let from = log_len();
                // SAFETY: as above.
                let st = unsafe { fmi2GetDerivatives(i, dx.as_mut_ptr(), nx) };
                let e = if m.owes_ok() {
                    Exactly(OK)
                } else {
                    Expect::OkOrDiscard
                };
                if self.check(
                    F::GetDerivatives,
                    e,
                    "the derivatives of an Euler step",
                    st,
                    from,
                )? != OK
                {
                    return Ok(());
                }
                prop_assert!(dx.iter().all(|v| v.is_finite()), "derivatives {:?}", dx);
                self.coverage.derivatives += 1;
                let next = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
                let plausible = (0.0..=1e-3).contains(&h) && (self.t.euler_plausible)(&m.selectors);
                (next, plausible)
            }
            States::Euler(_) => (vec![0.0; len], nx == 0),
            States::Raw(v) => (vec![v; len], nx == 0),
        };
        let finite = values.iter().all(|v| v.is_finite());
        let p = if null {
            std::ptr::null()
        } else {
            values.as_ptr()
        };
        let from = log_len();
        // SAFETY: null or `len` elements.
        let st = unsafe { fmi2SetContinuousStates(i, p, len) };
        let e = Exactly(if bad || !finite { ERROR } else { OK });
        if self.check(
            F::SetContinuousStates,
            e,
            &format!("{what} = {values:?}"),
            st,
            from,
        )? == OK
        {
            self.model.sane &= plausible;
            self.coverage.states_set += 1;
            self.z_due = true;
            let mut set = [0.0; 4];
            set[..nx].copy_from_slice(&values);
            self.model.x = Some(set);
        }
        Ok(())
    }

    /// fmi2GetContinuousStates, fmi2GetEventIndicators, fmi2GetDerivatives,
    /// fmi2GetNominalsOfContinuousStates.
    pub(super) fn get_vector(
        &mut self,
        c: &Call,
        a: Arity,
        what: &str,
    ) -> Result<(), TestCaseError> {
        let (i, t, m) = (self.fmu.0, self.t, self.model);
        let (f, n) = match c {
            Call::GetStates(_) => (F::GetStates, t.nx),
            Call::GetIndicators(_) => (F::GetStates, t.ni),
            Call::GetDerivatives(_) => (F::GetDerivatives, t.nx),
            _ => (F::GetNominals, t.nx),
        };
        let (len, null, bad) = vector(a, n);
        let mut out = vec![f64::NAN; len];
        let p = if null {
            std::ptr::null_mut()
        } else {
            out.as_mut_ptr()
        };
        let from = log_len();
        // SAFETY: null or `len` writable elements.
        let st = unsafe {
            match c {
                Call::GetStates(_) => fmi2GetContinuousStates(i, p, len),
                Call::GetIndicators(_) => fmi2GetEventIndicators(i, p, len),
                Call::GetDerivatives(_) => fmi2GetDerivatives(i, p, len),
                _ => fmi2GetNominalsOfContinuousStates(i, p, len),
            }
        };
        let computed = matches!(c, Call::GetIndicators(_) | Call::GetDerivatives(_));
        let e = if bad {
            Exactly(ERROR)
        } else if computed && !m.owes_ok() {
            Expect::OkOrDiscard
        } else {
            Exactly(OK)
        };
        if self.check(f, e, what, st, from)? != OK {
            return Ok(());
        }
        prop_assert!(
            out.iter().all(|v| v.is_finite()),
            "{} gave {:?} with fmi2OK",
            what,
            out
        );
        match c {
            // What fmi2SetContinuousStates set, read back exactly.
            Call::GetStates(_) if m.x.is_some() => {
                prop_assert_eq!(&out[..], &m.x.unwrap()[..n], "{}", what)
            }
            Call::GetDerivatives(_) => self.coverage.derivatives += 1,
            Call::GetNominals(_) => prop_assert!(out.iter().all(|&v| v > 0.0), "{:?}", out),
            Call::GetIndicators(_) if m.s == S::Continuous && n > 0 => {
                // A sign change since the last reading: a state event, which
                // the legal path handles in Event Mode.
                if m.last_z.is_some_and(|z| (z > 0.0) != (out[0] > 0.0)) {
                    self.model.pending_event = true;
                }
                self.model.last_z = Some(out[0]);
                self.z_due = false;
            }
            _ => {}
        }
        Ok(())
    }

    /// fmi2SerializedFMUstateSize, fmi2SerializeFMUstate and
    /// fmi2DeSerializeFMUstate of slot `slot`, maybe with a byte flipped,
    /// into slot `into`.
    pub(super) fn serialize(
        &mut self,
        slot: usize,
        flip: Option<(usize, u8)>,
        into: usize,
        what: &str,
    ) -> Result<(), TestCaseError> {
        let i = self.fmu.0;
        let (h, saved) = self.slots[slot];
        let mut size = 0usize;
        let from = log_len();
        // SAFETY: `h` null or from this instance; `size` writable.
        let st = unsafe { fmi2SerializedFMUstateSize(i, h, &mut size) };
        if self.check(
            F::FmuState,
            Exactly(if h.is_null() { ERROR } else { OK }),
            what,
            st,
            from,
        )? != OK
        {
            return Ok(());
        }
        let mut bytes = vec![0 as c_char; size.max(1)];
        let from = log_len();
        // SAFETY: `size` writable bytes.
        let st = unsafe { fmi2SerializeFMUstate(i, h, bytes.as_mut_ptr(), size) };
        if self.check(F::FmuState, Exactly(OK), what, st, from)? != OK {
            return Ok(());
        }
        if let Some((at, x)) = flip {
            bytes[at % size] ^= x as c_char;
        }
        let from = log_len();
        // SAFETY: `size` readable bytes; the slot is null or a handle.
        let st =
            unsafe { fmi2DeSerializeFMUstate(i, bytes.as_ptr(), size, &mut self.slots[into].0) };
        let e = Exactly(if flip.is_some() { ERROR } else { OK });
        if self.check(F::FmuState, e, what, st, from)? == OK {
            self.slots[into].1 = saved;
        }
        Ok(())
    }
}
