//! The FMI 2.0 C types this FMU exports its functions with, as declared in
//! fmi2TypesPlatform.h and fmi2FunctionTypes.h.
//!
//! Declared here rather than taken from `fmi-sys`: that crate is made for
//! importers (a libloading binding struct, and a C logging shim that exports
//! its own `callback_log` symbol into every library linking it), and runs
//! bindgen at build time; an exporter needs only these few types.
#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// An instance handle.
pub type fmi2Component = *mut c_void;
/// The master's opaque environment pointer, passed back to the callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// A saved FMU state handle.
pub type fmi2FMUstate = *mut c_void;
/// A value reference.
pub type fmi2ValueReference = c_uint;
/// Real.
pub type fmi2Real = f64;
/// Integer.
pub type fmi2Integer = c_int;
/// Boolean (0 false, else true).
pub type fmi2Boolean = c_int;
/// A NUL-terminated string.
pub type fmi2String = *const c_char;
/// A byte of a serialized state.
pub type fmi2Byte = c_char;
/// A function's status (fmi2OK .. fmi2Pending).
pub type fmi2Status = c_int;
/// fmi2ModelExchange or fmi2CoSimulation.
pub type fmi2Type = c_int;
/// Which status fmi2Get*Status reports.
pub type fmi2StatusKind = c_int;

/// fmi2OK.
pub const OK: fmi2Status = 0;
/// fmi2Warning.
pub const WARNING: fmi2Status = 1;
/// fmi2Discard.
pub const DISCARD: fmi2Status = 2;
/// fmi2Error.
pub const ERROR: fmi2Status = 3;
/// fmi2Fatal.
pub const FATAL: fmi2Status = 4;
/// fmi2ModelExchange.
pub const MODEL_EXCHANGE: fmi2Type = 0;
/// fmi2CoSimulation.
pub const CO_SIMULATION: fmi2Type = 1;

/// `fmi2EventInfo`, filled by fmi2NewDiscreteStates.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct fmi2EventInfo {
    /// The event iteration must go on.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// The model asks the importer to stop.
    pub terminateSimulation: fmi2Boolean,
    /// fmi2GetNominalsOfContinuousStates would now give other values.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// The continuous states were changed (re-read them).
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// `nextEventTime` holds a time event.
    pub nextEventTimeDefined: fmi2Boolean,
    /// The next time event, s, if defined.
    pub nextEventTime: fmi2Real,
}
/// fmi2DoStepStatus.
pub const DO_STEP_STATUS: fmi2StatusKind = 0;
/// fmi2PendingStatus.
pub const PENDING_STATUS: fmi2StatusKind = 1;
/// fmi2LastSuccessfulTime.
pub const LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// fmi2Terminated.
pub const TERMINATED: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: C-variadic, printf-style message.
pub type CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// Logger.
    pub logger: CallbackLogger,
    /// calloc-like allocator (unused: canNotUseMemoryManagementFunctions).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// free-like (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step completion (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    /// Passed back as the logger's first argument.
    pub component_environment: fmi2ComponentEnvironment,
}
