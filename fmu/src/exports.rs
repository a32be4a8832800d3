//! The 34 functions of the FMI 2.0 Co-Simulation API, over whichever model
//! [`crate::models`] gave the instance.
//!
//! Every function goes through `guard`: a null-instance check, the state
//! mask of FMI 2.0 section 4.2.4 ("illegal call sequence" otherwise),
//! `catch_unwind` so that no panic crosses the C boundary, and the mapping of
//! the outcome to a status with a message through the logger. fmi2Error
//! leaves the instance Terminated (only get, reset, FMU state and free
//! remain), fmi2Discard from fmi2DoStep leaves it StepFailed, a panic leaves it Fatal.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use swingknee_model::GaitTable;
use swingknee_xml::BaseType;

use crate::ffi::*;
use crate::logger::Logger;
use crate::slave::{Failure, Outcome, Saved, Slave, StepNote};
use crate::state::{self, Mask, State};

/// What an fmi2Component points to.
struct Instance {
    /// Logging to the master.
    logger: Logger,
    /// The model.
    slave: Box<dyn Slave>,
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
                "{function}: illegal call sequence (the instance is in state {state:?})"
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
            instance.logger.status(ERROR, &message);
            if instance.slave.experiment().state != State::Fatal {
                instance.slave.experiment().state = State::Terminated;
            }
            ERROR
        }
        Ok(Err(Failure::Discard(message))) => {
            instance.logger.status(DISCARD, &message);
            // Only a discarded step enters stepFailed (FMI 2.0 section 4.2.4);
            // fmi2Get*Status also answer fmi2Discard ("status not
            // available"), which leaves the state as it was.
            if function == "fmi2DoStep" {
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

fn unsupported(function: &str, why: &str) -> Outcome<fmi2Status> {
    Err(Failure::Error(format!(
        "{function} is not supported: {why}"
    )))
}

/// Platform of the binary types.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// FMI version.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Creates an instance; null (with a logged reason) on any problem.
///
/// # Safety
/// Strings must be null or NUL-terminated; `functions` null or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, and the master passes a valid callback struct.
    let callbacks = unsafe { *functions };
    // SAFETY: the strings are null or NUL-terminated per the contract.
    let (name, given_guid, location) = unsafe {
        (
            string(instance_name),
            string(fmu_guid),
            string(fmu_resource_location),
        )
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let model = given_guid.as_deref().and_then(crate::models::by_guid);
        let logger = Logger::new(
            callbacks.logger,
            callbacks.component_environment,
            name.as_deref()
                .unwrap_or(model.map_or("FMU", |m| m.spec.model_identifier)),
            model.map_or(&[], |m| m.spec.log_categories),
            logging_on != 0,
        );
        let refuse = |message: String| {
            logger.status(ERROR, &format!("fmi2Instantiate: {message}"));
            None
        };
        let Some(_) = name.as_deref().filter(|n| !n.is_empty()) else {
            return refuse("instanceName must be a non-empty string".into());
        };
        if fmu_type != CO_SIMULATION {
            return refuse(format!(
                "fmuType = {fmu_type}: this FMU supports Co-Simulation (1) only"
            ));
        }
        let Some(model) = model else {
            let known: Vec<String> = crate::models::MODELS
                .iter()
                .map(|m| format!("{} {}", m.spec.model_identifier, (m.guid)()))
                .collect();
            return refuse(format!(
                "GUID {:?} is none of this binary's ({}): modelDescription.xml and binary from different builds?",
                given_guid.as_deref().unwrap_or("(null)"),
                known.join(", ")
            ));
        };
        let gait = match location.as_deref() {
            None | Some("") => {
                logger.status(
                    WARNING,
                    "fmi2Instantiate: no fmuResourceLocation given; using the Winter data built into the binary",
                );
                GaitTable::winter()
            }
            Some(url) => match crate::resources::gait_table(url) {
                Ok(gait) => gait,
                Err(e) => return refuse(e),
            },
        };
        match (model.instantiate)(&gait) {
            Ok(slave) => Some(Box::new(Instance { logger, slave })),
            Err(e) => refuse(e),
        }
    }));
    match result {
        Ok(Some(instance)) => Box::into_raw(instance) as fmi2Component,
        _ => std::ptr::null_mut(),
    }
}

/// Frees an instance.
///
/// # Safety
/// `c` is null or a live instance, not used after this call.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed once.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    });
}

/// Switches log categories.
///
/// # Safety
/// `c` live; `categories` points to `n` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetDebugLogging", state::ANY_BUT_FATAL, |i| {
            let names = slice(categories, n, "categories")?;
            let mut list = Vec::with_capacity(n);
            for &p in names {
                list.push(string(p).ok_or_else(|| {
                    Failure::Error("fmi2SetDebugLogging: a category is a null pointer".into())
                })?);
            }
            i.logger
                .set_categories(logging_on != 0, &list)
                .map_err(|name| {
                    Failure::Error(format!(
                        "fmi2SetDebugLogging: unknown log category {name:?}"
                    ))
                })?;
            Ok(OK)
        })
    }
}

/// Start and stop time (tolerance is unused: both models step with fixed
/// substeps or not at all).
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(
            c,
            "fmi2SetupExperiment",
            state::BEFORE_INITIALIZATION,
            |i| {
                if !start_time.is_finite() {
                    return Err(Failure::Error(format!(
                        "fmi2SetupExperiment: startTime = {start_time} is not finite"
                    )));
                }
                let stop = (stop_time_defined != 0).then_some(stop_time);
                if let Some(stop) = stop {
                    if !(stop.is_finite() && stop >= start_time) {
                        return Err(Failure::Error(format!(
                        "fmi2SetupExperiment: stopTime = {stop} must be finite and >= startTime = {start_time}"
                    )));
                    }
                }
                let e = i.slave.experiment();
                e.start_time = start_time;
                e.time = start_time;
                e.stop_time = stop;
                Ok(OK)
            },
        )
    }
}

/// Enters initialization mode.
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(
            c,
            "fmi2EnterInitializationMode",
            state::BEFORE_INITIALIZATION,
            |i| {
                i.slave.experiment().state = State::InitializationMode;
                Ok(OK)
            },
        )
    }
}

/// Leaves initialization mode: the simulation starts from the values set
/// (SwingKnee: the swing starts from the start values).
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(
            c,
            "fmi2ExitInitializationMode",
            state::INITIALIZATION,
            |i| {
                i.slave.exit_initialization()?;
                i.slave.experiment().state = State::StepComplete;
                Ok(OK)
            },
        )
    }
}

/// Ends the simulation.
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2Terminate", state::TERMINATE, |i| {
            i.slave.experiment().state = State::Terminated;
            Ok(OK)
        })
    }
}

/// Back to the state after fmi2Instantiate (logging settings are kept).
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2Reset", state::ANY_BUT_FATAL, |i| {
            i.slave.reset();
            Ok(OK)
        })
    }
}

/// Reads Real variables.
///
/// # Safety
/// `c` live; `vr` and `value` point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetReal", state::GET, |i| {
            let refs = slice(vr, nvr, "fmi2GetReal: vr")?;
            let out = slice_mut(value, nvr, "fmi2GetReal: value")?;
            i.slave.get_reals(refs, out)?;
            Ok(OK)
        })
    }
}

/// Reads Integer and Enumeration variables.
///
/// # Safety
/// `c` live; `vr` and `value` point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetInteger", state::GET, |i| {
            let refs = slice(vr, nvr, "fmi2GetInteger: vr")?;
            let out = slice_mut(value, nvr, "fmi2GetInteger: value")?;
            let values = read(refs, "fmi2GetInteger", |r| i.slave.get_integer(r))?;
            out.copy_from_slice(&values);
            Ok(OK)
        })
    }
}

/// Reads Boolean variables.
///
/// # Safety
/// `c` live; `vr` and `value` point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetBoolean", state::GET, |i| {
            let refs = slice(vr, nvr, "fmi2GetBoolean: vr")?;
            let out = slice_mut(value, nvr, "fmi2GetBoolean: value")?;
            let values = read(refs, "fmi2GetBoolean", |r| {
                i.slave.get_boolean(r).map(fmi2Boolean::from)
            })?;
            out.copy_from_slice(&values);
            Ok(OK)
        })
    }
}

/// The values of `refs`, all or none (an unknown reference is an error).
fn read<T>(
    refs: &[fmi2ValueReference],
    function: &str,
    get: impl Fn(u32) -> Option<T>,
) -> Outcome<Vec<T>> {
    refs.iter()
        .map(|&r| {
            get(r).ok_or_else(|| Failure::Error(format!("{function}: unknown value reference {r}")))
        })
        .collect()
}

/// There are no String variables: any reference is unknown.
///
/// # Safety
/// `c` live; `vr` points to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetString", state::GET, |_| {
            no_strings("fmi2GetString", vr, nvr)
        })
    }
}

/// # Safety
/// `vr` points to `nvr` elements.
unsafe fn no_strings(
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
) -> Outcome<fmi2Status> {
    // SAFETY: per the contract.
    match unsafe { slice(vr, nvr, "vr") }?.first() {
        None => Ok(OK),
        Some(r) => Err(Failure::Error(format!(
            "{function}: unknown value reference {r} (this FMU has no String variables)"
        ))),
    }
}

/// Sets Real inputs and parameters, all or nothing.
///
/// # Safety
/// `c` live; `vr` and `value` point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetReal", state::SET, |i| {
            let refs = slice(vr, nvr, "fmi2SetReal: vr")?;
            let values = slice(value, nvr, "fmi2SetReal: value")?;
            let changes: Vec<(u32, f64)> =
                refs.iter().copied().zip(values.iter().copied()).collect();
            i.slave
                .set_values("fmi2SetReal", BaseType::Real, &changes)?;
            Ok(OK)
        })
    }
}

/// Sets Integer and Enumeration parameters, all or nothing.
///
/// # Safety
/// `c` live; `vr` and `value` point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetInteger", state::SET, |i| {
            let refs = slice(vr, nvr, "fmi2SetInteger: vr")?;
            let values = slice(value, nvr, "fmi2SetInteger: value")?;
            let changes: Vec<(u32, f64)> = refs
                .iter()
                .zip(values)
                .map(|(&r, &v)| (r, v as f64))
                .collect();
            i.slave
                .set_values("fmi2SetInteger", BaseType::Integer, &changes)?;
            Ok(OK)
        })
    }
}

/// Sets Boolean parameters, all or nothing.
///
/// # Safety
/// `c` live; `vr` and `value` point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetBoolean", state::SET, |i| {
            let refs = slice(vr, nvr, "fmi2SetBoolean: vr")?;
            let values = slice(value, nvr, "fmi2SetBoolean: value")?;
            let changes: Vec<(u32, f64)> = refs
                .iter()
                .zip(values)
                .map(|(&r, &v)| (r, if v != 0 { 1.0 } else { 0.0 }))
                .collect();
            i.slave
                .set_values("fmi2SetBoolean", BaseType::Boolean, &changes)?;
            Ok(OK)
        })
    }
}

/// There are no String variables.
///
/// # Safety
/// `c` live; `vr` points to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetString", state::SET, |_| {
            no_strings("fmi2SetString", vr, nvr)
        })
    }
}

/// Saves the instance's state (into `*state`, reused if not null).
///
/// # Safety
/// `c` live; `state` valid; `*state` null or from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetFMUstate", state::ANY_BUT_FATAL, |i| {
            if state.is_null() {
                return Err(Failure::Error(
                    "fmi2GetFMUstate: FMUstate is a null pointer".into(),
                ));
            }
            store(state, i.slave.save());
            Ok(OK)
        })
    }
}

/// Puts `saved` into `*state`, reusing a saved state there.
///
/// # Safety
/// `state` valid; `*state` null or a [`Saved`] from this FMU.
unsafe fn store(state: *mut fmi2FMUstate, saved: Saved) {
    // SAFETY: per the contract.
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
        } else {
            *(*state as *mut Saved) = saved;
        }
    }
}

/// Restores a saved state.
///
/// # Safety
/// `c` live; `state` null or from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetFMUstate", state::ANY_BUT_FATAL, |i| {
            if state.is_null() {
                return Err(Failure::Error(
                    "fmi2SetFMUstate: FMUstate is a null pointer".into(),
                ));
            }
            i.slave.restore(&*(state as *const Saved))?;
            Ok(OK)
        })
    }
}

/// Frees a saved state and nulls the handle.
///
/// # Safety
/// `c` live; `state` null or valid, `*state` null or a saved state.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2FreeFMUstate", state::ANY_BUT_FATAL, |_| {
            if !state.is_null() && !(*state).is_null() {
                drop(Box::from_raw(*state as *mut Saved));
                *state = std::ptr::null_mut();
            }
            Ok(OK)
        })
    }
}

/// # Safety
/// `state` null or a saved state.
unsafe fn saved<'a>(state: fmi2FMUstate, function: &str) -> Outcome<&'a Saved> {
    if state.is_null() {
        return Err(Failure::Error(format!(
            "{function}: FMUstate is a null pointer"
        )));
    }
    // SAFETY: per the contract.
    Ok(unsafe { &*(state as *const Saved) })
}

/// Size of a serialized state.
///
/// # Safety
/// `c` live; `state` a saved state; `size` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SerializedFMUstateSize", state::ANY_BUT_FATAL, |i| {
            let data = saved(state, "fmi2SerializedFMUstateSize")?;
            let out = slice_mut(size, 1, "fmi2SerializedFMUstateSize: size")?;
            out[0] = i.slave.serialize(data)?.len();
            Ok(OK)
        })
    }
}

/// Serializes a saved state into `size` bytes.
///
/// # Safety
/// `c` live; `state` a saved state; `bytes` points to `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SerializeFMUstate", state::ANY_BUT_FATAL, |i| {
            let blob = i.slave.serialize(saved(state, "fmi2SerializeFMUstate")?)?;
            if size != blob.len() {
                return Err(Failure::Error(format!(
                    "fmi2SerializeFMUstate: size = {size} but the state takes {} bytes (fmi2SerializedFMUstateSize)",
                    blob.len()
                )));
            }
            let out = slice_mut(
                bytes as *mut u8,
                size,
                "fmi2SerializeFMUstate: serializedState",
            )?;
            out.copy_from_slice(&blob);
            Ok(OK)
        })
    }
}

/// Reads a serialized state into `*state` (new or reused).
///
/// # Safety
/// `c` live; `bytes` points to `size` bytes; `state` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2DeSerializeFMUstate", state::ANY_BUT_FATAL, |i| {
            let blob = slice(
                bytes as *const u8,
                size,
                "fmi2DeSerializeFMUstate: serializedState",
            )?;
            if state.is_null() {
                return Err(Failure::Error(
                    "fmi2DeSerializeFMUstate: FMUstate is a null pointer".into(),
                ));
            }
            store(state, i.slave.deserialize(blob)?);
            Ok(OK)
        })
    }
}

/// Not provided (providesDirectionalDerivative = false).
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: usize,
    _known: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetDirectionalDerivative", state::GET, |_| {
            unsupported(
                "fmi2GetDirectionalDerivative",
                "providesDirectionalDerivative is false",
            )
        })
    }
}

/// Derivatives of the inputs for the next step (SwingKnee: orders 1 and 2;
/// GaitSource has no inputs).
///
/// # Safety
/// `c` live; the arrays point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2SetRealInputDerivatives", state::SET, |i| {
            let refs = slice(vr, nvr, "fmi2SetRealInputDerivatives: vr")?;
            let orders = slice(order, nvr, "fmi2SetRealInputDerivatives: order")?;
            let values = slice(value, nvr, "fmi2SetRealInputDerivatives: value")?;
            let changes: Vec<(u32, i32, f64)> =
                (0..nvr).map(|k| (refs[k], orders[k], values[k])).collect();
            i.slave.set_input_derivatives(&changes)?;
            Ok(OK)
        })
    }
}

/// Time derivatives of outputs at the current communication point
/// (GaitSource: orders 1 and 2; SwingKnee: none, maxOutputDerivativeOrder = 0).
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetRealOutputDerivatives", state::AFTER_STEP, |i| {
            let refs = slice(vr, nvr, "fmi2GetRealOutputDerivatives: vr")?;
            let orders = slice(order, nvr, "fmi2GetRealOutputDerivatives: order")?;
            let out = slice_mut(value, nvr, "fmi2GetRealOutputDerivatives: value")?;
            i.slave.get_output_derivatives(refs, orders, out)?;
            Ok(OK)
        })
    }
}

/// Advances from `t` by `h`.
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2DoStep", state::DO_STEP, |i| {
            for note in i.slave.do_step(t, h)? {
                match note {
                    StepNote::Event(event) => i.logger.debug("logEvents", &event),
                    StepNote::Warning(warning) => {
                        i.logger.status(WARNING, &format!("fmi2DoStep: {warning}"))
                    }
                }
            }
            Ok(OK)
        })
    }
}

/// Steps are synchronous: there is never a step to cancel.
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { guard(c, "fmi2CancelStep", state::CANCEL_STEP, |_| Ok(OK)) }
}

/// fmi2DoStepStatus: always fmi2OK (steps are synchronous).
///
/// # Safety
/// `c` live; `value` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetStatus", state::AFTER_STEP, |_| {
            if kind != DO_STEP_STATUS {
                return Err(Failure::Discard(format!(
                    "fmi2GetStatus: status kind {kind} is not available"
                )));
            }
            slice_mut(value, 1, "fmi2GetStatus: value")?[0] = OK;
            Ok(OK)
        })
    }
}

/// fmi2LastSuccessfulTime: the current communication point.
///
/// # Safety
/// `c` live; `value` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetRealStatus", state::AFTER_STEP, |i| {
            if kind != LAST_SUCCESSFUL_TIME {
                return Err(Failure::Discard(format!(
                    "fmi2GetRealStatus: status kind {kind} is not available"
                )));
            }
            slice_mut(value, 1, "fmi2GetRealStatus: value")?[0] = i.slave.experiment().time;
            Ok(OK)
        })
    }
}

/// No Integer status is defined.
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetIntegerStatus", state::AFTER_STEP, |_| {
            Err(Failure::Discard(format!(
                "fmi2GetIntegerStatus: status kind {kind} is not available"
            )))
        })
    }
}

/// fmi2Terminated: false (the FMU never asks to end the simulation).
///
/// # Safety
/// `c` live; `value` valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetBooleanStatus", state::AFTER_STEP, |_| {
            if kind != TERMINATED {
                return Err(Failure::Discard(format!(
                    "fmi2GetBooleanStatus: status kind {kind} is not available"
                )));
            }
            slice_mut(value, 1, "fmi2GetBooleanStatus: value")?[0] = 0;
            Ok(OK)
        })
    }
}

/// fmi2PendingStatus is never available (no asynchronous steps).
///
/// # Safety
/// `c` live.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        guard(c, "fmi2GetStringStatus", state::AFTER_STEP, |_| {
            let _ = PENDING_STATUS;
            Err(Failure::Discard(format!(
                "fmi2GetStringStatus: status kind {kind} is not available"
            )))
        })
    }
}
