//! The FMI 3.0 C types this FMU exports its `fmi3*` functions with, as declared in
//! fmi3PlatformTypes.h and fmi3FunctionTypes.h (declared here for the reason
//! [`crate::ffi`] gives). The status codes are FMI 2.0's, so [`crate::ffi`]'s
//! constants serve both.
#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_int, c_void};

/// An instance handle.
pub type fmi3Instance = *mut c_void;
/// The importer's opaque environment pointer, passed back to the callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// A saved FMU state handle.
pub type fmi3FMUState = *mut c_void;
/// A value reference.
pub type fmi3ValueReference = u32;
/// Float64.
pub type fmi3Float64 = f64;
/// Int32.
pub type fmi3Int32 = i32;
/// Boolean: C99 `bool`, one byte.
pub type fmi3Boolean = bool;
/// A NUL-terminated string.
pub type fmi3String = *const c_char;
/// A byte of a serialized state or a binary value.
pub type fmi3Byte = u8;
/// A function's status (fmi3OK .. fmi3Fatal).
pub type fmi3Status = c_int;
/// A variable dependency's kind (fmi3GetVariableDependencies).
pub type fmi3DependencyKind = c_int;
/// An interval qualifier (fmi3GetIntervalDecimal and friends).
pub type fmi3IntervalQualifier = c_int;

/// `fmi3LogMessageCallback`: no format string, the message as it is.
pub type LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;

/// `fmi3IntermediateUpdateCallback`'s function: the environment, the
/// intermediate update's time, whether the importer may set intermediate
/// variables, may get them, whether an internal step finished there, whether
/// the FMU can return early; out: whether the importer wants it to, and when.
pub type IntermediateUpdate = unsafe extern "C" fn(
    fmi3InstanceEnvironment,
    fmi3Float64,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
);

/// `fmi3IntermediateUpdateCallback` (null: none given).
pub type IntermediateUpdateCallback = Option<IntermediateUpdate>;

/// `fmi3ClockUpdateCallback` (Scheduled Execution, unsupported).
pub type ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;

/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback` (Scheduled
/// Execution, unsupported).
pub type PreemptionCallback = Option<unsafe extern "C" fn()>;

/// A pointer the FMI 3.0 API passes but this FMU never dereferences.
pub type Opaque = *mut c_void;
