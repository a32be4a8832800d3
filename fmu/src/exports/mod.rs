//! The 44 functions of the FMI 2.0 API (the common ones, Co-Simulation's and
//! Model Exchange's) and FMI 3.0's ([`fmi3`]), over whichever model
//! [`crate::registry`] gave the instance. An `fmi3Instance` is an
//! `fmi2Component` (both `void*`) and `fmi3Status` is `fmi2Status` (the same
//! codes), so one guard and one macro serve both standards.
//!
//! Every function goes through `guard`: a null-instance check, the state
//! mask of FMI 2.0 section 4.2.4 ("illegal call sequence" otherwise),
//! `catch_unwind` so that no panic crosses the C boundary, and the mapping of
//! the outcome to a status with a message through the logger, prefixed with
//! the function's name (so that nothing below this layer writes one). fmi2Error
//! leaves the instance Terminated (only get, reset, FMU state and free
//! remain), fmi2Discard from fmi2DoStep leaves it StepFailed, a panic leaves it Fatal.
//!
//! The functions that take an instance are written with `fmi_function!`, which
//! writes the C signature, the SAFETY argument and the call to `guard` with
//! the function's own name; they live in `lifecycle`, `values`, `fmu_state`
//! and `stepping`.

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use swingknee_model::GaitTable;

use crate::ffi::*;
use crate::lifecycle::Interface;
use crate::logger::Logger;
use crate::model::StepNote;
use crate::slave::{Failure, Outcome, Saved, Slave};
use crate::state::{self, Mask, State};

/// What an fmi2Component or fmi3Instance points to.
struct Instance {
    /// Logging to the master.
    logger: Logger,
    /// The model.
    slave: Box<dyn Slave>,
    /// The texts fmi2GetString last handed out (valid until the next call).
    strings: Vec<std::ffi::CString>,
    /// FMI 3.0 Co-Simulation: the importer allows fmi3DoStep to return early
    /// (earlyReturnAllowed at instantiation; false in FMI 2.0).
    early_return: bool,
    /// FMI 3.0 Co-Simulation: the importer uses Event Mode (eventModeUsed).
    event_mode: bool,
    /// FMI 3.0 Co-Simulation: the importer's intermediateUpdate callback and
    /// its instance environment, if it gave one.
    intermediate_update: Option<(
        crate::ffi3::IntermediateUpdate,
        crate::ffi3::fmi3InstanceEnvironment,
    )>,
}

/// Runs `body` on the instance behind `c` if its state allows `function`.
///
/// # Safety
/// `c` must be null or a pointer returned by [`fmi2Instantiate`] and not yet
/// freed, used by one thread at a time (the FMI standard's rule for masters),
/// and not re-entered from the logger callback during the call (that would
/// make a second `&mut` to the instance).
unsafe fn guard(
    c: fmi2Component,
    function: &'static str,
    allowed: Mask,
    body: impl FnOnce(&mut Instance) -> Outcome<fmi2Status>,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: per this function's contract, `c` is a live instance that no
    // other thread is using.
    let instance = unsafe { &mut *(c as *mut Instance) };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let state = instance.slave.experiment().state;
        if !allowed.allows(state) {
            return Err(Failure::Error(format!(
                "illegal call sequence (the instance is in state {state:?})"
            )));
        }
        instance.logger.debug("logCalls", function);
        body(instance)
    }));
    // SAFETY: as above; the borrow inside the closure has ended.
    let instance = unsafe { &mut *(c as *mut Instance) };
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(Failure::Error(message))) => {
            instance
                .logger
                .status(ERROR, &format!("{function}: {message}"));
            if instance.slave.experiment().state != State::Fatal {
                instance.slave.experiment().state = State::Terminated;
            }
            ERROR
        }
        Ok(Err(Failure::Discard(message))) => {
            instance
                .logger
                .status(DISCARD, &format!("{function}: {message}"));
            // Only a discarded step enters stepFailed (FMI 2.0 section 4.2.4);
            // fmi2Get*Status also answer fmi2Discard ("status not
            // available"), which leaves the state as it was.
            if matches!(function, "fmi2DoStep" | "fmi3DoStep") {
                instance.slave.experiment().state = State::StepFailed;
            }
            DISCARD
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.slave.experiment().state = State::Fatal;
            instance
                .logger
                .status(FATAL, &format!("{function}: internal error: {what}"));
            FATAL
        }
    }
}

/// One exported FMI function whose whole body runs under [`guard`] with the
/// state mask given after `under`: the C signature, the SAFETY argument and
/// the function's name (for `guard`'s messages) are written once, here.
macro_rules! fmi_function {
    (
        $(#[$meta:meta])*
        fn $name:ident($c:ident $(, $arg:ident: $ty:ty)* $(,)?)
            under $mask:expr => |$i:pat_param| $body:block
    ) => {
        $(#[$meta])*
        #[no_mangle]
        pub unsafe extern "C" fn $name($c: fmi2Component $(, $arg: $ty)*) -> fmi2Status {
            // SAFETY: the function's `# Safety` contract is `guard`'s (a null
            // or live instance used by one thread), and the pointer arguments
            // the body reads are valid for the lengths it gives them.
            unsafe { guard($c, stringify!($name), $mask, |$i| $body) }
        }
    };
}

/// `n` elements at `ptr` (an empty slice when `n` is 0, whatever `ptr`).
///
/// # Safety
/// When `n > 0` and `ptr` is not null, `ptr` must point to `n` valid elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Failure::Error(format!("{what} is a null pointer")));
    }
    // SAFETY: per the contract, `ptr` points to `n` elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// As [`slice`], for writable elements.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Failure::Error(format!("{what} is a null pointer")));
    }
    // SAFETY: per the contract, `ptr` points to `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A C string argument, or None for null.
///
/// # Safety
/// `s` must be null or NUL-terminated.
unsafe fn string(s: fmi2String) -> Option<String> {
    // SAFETY: per the contract.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// Logs what a call has to say: events under logEvents, warnings always
/// (the call still returns fmi2OK).
fn log_note(i: &mut Instance, function: &str, note: StepNote) {
    match note {
        StepNote::Event(event) => i.logger.debug("logEvents", &event),
        StepNote::Warning(warning) => i.logger.status(WARNING, &format!("{function}: {warning}")),
    }
}

/// Refuses a Co-Simulation function on a Model Exchange instance in the
/// states the two machines share.
fn co_simulation_only(i: &mut Instance) -> Outcome {
    i.slave
        .experiment()
        .require(Interface::CoSimulation)
        .map_err(Failure::Error)
}

mod exchange;
mod fmi3;
mod fmu_state;
mod lifecycle;
mod stepping;
mod values;

pub use exchange::*;
pub use fmi3::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use stepping::*;
pub use values::*;
