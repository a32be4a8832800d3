//! The FMI 3.0 C API (Model Exchange and Co-Simulation), over the same instances,
//! state machine and guard as FMI 2.0's functions: the `fmi3*` symbols sit beside
//! the `fmi2*` ones in the one binary, and the FMI 3.0 model description
//! ([`fmi_description::fmi3`]) points importers to them.
//!
//! An FMI 3.0 instance is the FMI 2.0 [`Instance`] made by fmi3Instantiate*: the
//! standards' state machines agree where this FMU uses them (Step Mode is
//! stepComplete, a discarded step stepFailed; Model Exchange's modes are the
//! same), so every function runs under [`guard`] with FMI 2.0's masks, or FMI
//! 3.0's where its rules differ (`state::GET3` and friends). What FMI
//! 3.0 adds is translated here: its value references ([`fmi_description::fmi3`]:
//! the table's plus an offset per type, and `time`), one-byte Booleans, the
//! `nValues` of every getter and setter (scalars only: it must equal the number of
//! value references), the out-arguments of fmi3DoStep and fmi3UpdateDiscreteStates.
//!
//! Early return: an instance made with `earlyReturnAllowed` ends fmi3DoStep at
//! the model's next event inside the step ([`crate::model::Model::next_event`];
//! SwingKnee: the knee's first full extension), with `earlyReturn` and
//! `lastSuccessfulTime` there, so that the importer reads the outputs at the
//! impact. With `eventModeUsed` too (models with events: hasEventMode), the
//! instance leaves Initialization Mode into Event Mode, an early return sets
//! `eventHandlingNeeded`, and fmi3EnterEventMode, fmi3UpdateDiscreteStates
//! (nothing discrete to update) and fmi3EnterStepMode move it between the modes.
//!
//! Intermediate update: an importer that gives an intermediateUpdate callback
//! is told of the event inside a step (its time; an internal step finished
//! there) and returns early or not as it asks; no variable can be read or set
//! during the callback (none has `intermediateUpdate`), so the importer cannot
//! re-enter the instance from it.
//!
//! Refused with fmi3Error and a message, as the model description declares:
//! Event Mode for a model without events, required intermediate variables, Scheduled Execution (not declared), clocks, configuration mode (no
//! structural parameters), adjoint derivatives, per-element dependencies,
//! fmi3EvaluateDiscreteStates; and every getter and setter of a type the FMU has no
//! variable of (Float32, the 8-, 16- and 64-bit integers, UInt32, Binary, Clock),
//! which accept only an empty list.

use std::borrow::Cow;

use fmi_description::fmi3::{table_reference, TIME};
use fmi_description::BaseType;

use super::*;
use crate::ffi3::*;

mod exchange;
mod fmu_state;
mod lifecycle;
mod refused;
mod stepping;
mod values;

pub use exchange::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use refused::*;
pub use stepping::*;
pub use values::*;

/// An FMI 3.0 Boolean argument as a `bool`: read as its byte, so that a value other
/// than 0 or 1 from C is true rather than undefined behaviour.
fn boolean(b: u8) -> bool {
    b != 0
}

/// Checks FMI 3.0's `nValues` against the number of value references: every
/// variable of this FMU is a scalar.
fn scalars(n_refs: usize, n_values: usize) -> Outcome {
    if n_refs == n_values {
        Ok(())
    } else {
        Err(Failure::Error(format!(
            "nValues = {n_values} but nValueReferences = {n_refs}: every variable of this FMU is a scalar"
        )))
    }
}

/// The table's value references of the FMI 3.0 value references `refs`, each of
/// which must be a variable of base type `base` (`what` names the type in the
/// message). Float64 references are the table's own, so those are checked and
/// lent back rather than copied (fmi3Get/SetFloat64 are on every step's path).
fn table_refs<'a>(refs: &'a [u32], base: BaseType, what: &str) -> Outcome<Cow<'a, [u32]>> {
    let table = |r: u32| {
        match table_reference(r) {
        Some((b, vr)) if b == base => Ok(vr),
        _ if r == TIME && base == BaseType::Real => Err(Failure::Error(
            "time (value reference 4000) is the independent variable: read it with fmi3GetFloat64, set it with fmi3SetTime (Model Exchange) or fmi3DoStep".into(),
        )),
        _ => Err(Failure::Error(format!(
            "value reference {r} is not a {what} variable"
        ))),
    }
    };
    if base == BaseType::Real {
        refs.iter().try_for_each(|&r| table(r).map(|_| ()))?;
        Ok(Cow::Borrowed(refs))
    } else {
        refs.iter()
            .map(|&r| table(r))
            .collect::<Outcome<Vec<_>>>()
            .map(Cow::Owned)
    }
}

/// Refuses Co-Simulation's Event Mode functions on an instance made without
/// eventModeUsed (or on a model without events, which cannot have it).
fn event_mode_used(i: &mut Instance) -> Outcome {
    if i.event_mode {
        Ok(())
    } else {
        Err(Failure::Error(
            "not in Event Mode: the instance was made with eventModeUsed false".into(),
        ))
    }
}

/// Writes `value` through an out-pointer of FMI 3.0, refusing a null one.
///
/// # Safety
/// `ptr` is null or valid for a write.
unsafe fn put<T>(ptr: *mut T, value: T, what: &str) -> Outcome {
    if ptr.is_null() {
        return Err(Failure::Error(format!("{what} is a null pointer")));
    }
    // SAFETY: non-null, and valid for a write per the contract.
    unsafe { ptr.write(value) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_translated_or_refused_by_type() {
        let owned = |r: &[u32], base, what| table_refs(r, base, what).map(Cow::into_owned);
        assert_eq!(owned(&[0, 44], BaseType::Real, "Float64"), Ok(vec![0, 44]));
        assert_eq!(
            owned(&[1004, 1000], BaseType::Integer, "Int32"),
            Ok(vec![4, 0])
        );
        assert_eq!(owned(&[2000], BaseType::Boolean, "Boolean"), Ok(vec![0]));
        assert_eq!(owned(&[3000], BaseType::String, "String"), Ok(vec![0]));
        let refused = |r| table_refs(&[r], BaseType::Real, "Float64").unwrap_err();
        assert!(matches!(refused(1000), Failure::Error(m) if m.contains("not a Float64")));
        assert!(matches!(refused(TIME), Failure::Error(m) if m.contains("independent")));
        assert!(matches!(refused(9999), Failure::Error(m) if m.contains("9999")));
        assert!(scalars(2, 2).is_ok());
        assert!(scalars(2, 3).is_err());
        assert!(boolean(2) && boolean(1) && !boolean(0));
    }
}
