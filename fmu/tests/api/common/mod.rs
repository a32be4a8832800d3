//! Shared by the hardening tests: an in-process master with a logger that
//! records, per thread, the status and message of every log call.

use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};

use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::guid;
use swingknee_fmu::swingknee::variables::vr;

pub mod me;

thread_local! {
    /// (status, message) of every message logged on this thread.
    pub static LOG: RefCell<Vec<(i32, String)>> = const { RefCell::new(Vec::new()) };
}

/// The logger as a six-argument function (see c_api.rs beside this module: the FMU
/// always logs with "%s" and one string, which the x86-64 System V and
/// AArch64 ABIs pass where a sixth pointer parameter is read).
unsafe extern "C" fn fixed_logger(
    _env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings.
    let message = unsafe {
        assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
        CStr::from_ptr(message).to_string_lossy().into_owned()
    };
    LOG.with(|l| l.borrow_mut().push((status, message)));
}

/// The recording logger, typed as the FMI variadic callback.
pub fn logger() -> CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    // SAFETY: see fixed_logger.
    Some(unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(fixed_logger)
    })
}

/// Number of messages logged on this thread so far.
pub fn log_len() -> usize {
    LOG.with(|l| l.borrow().len())
}

/// Messages logged on this thread since index `from`, with their status.
pub fn log_since(from: usize) -> Vec<(i32, String)> {
    LOG.with(|l| l.borrow()[from..].to_vec())
}

/// Forgets this thread's messages.
pub fn log_clear() {
    LOG.with(|l| l.borrow_mut().clear());
}

/// An instance, freed on drop.
pub struct Fmu(pub fmi2Component);

// SAFETY: an instance may move between threads (FMI: one thread at a time).
unsafe impl Send for Fmu {}

impl Fmu {
    /// A SwingKnee Co-Simulation instance with the embedded gait data and
    /// the recording logger (`log` false: no logger at all).
    pub fn new(log: bool) -> Self {
        Self::of(guid(), log)
    }

    /// A SwingKnee Model Exchange instance, as [`Fmu::new`].
    pub fn exchange(log: bool) -> Self {
        Self::of_type(guid(), MODEL_EXCHANGE, log)
    }

    /// An instance of the model whose GUID is `guid`, as [`Fmu::new`].
    pub fn of(guid: &str, log: bool) -> Self {
        Self::of_type(guid, CO_SIMULATION, log)
    }

    /// An instance of the model whose GUID is `guid` for the interface
    /// `fmu_type`, as [`Fmu::new`].
    pub fn of_type(guid: &str, fmu_type: fmi2Type, log: bool) -> Self {
        let callbacks = CallbackFunctions {
            logger: if log { logger() } else { None },
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        let name = CString::new("hard").unwrap();
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        Fmu(c)
    }
    pub fn set_real(&self, name: &str, v: f64) -> fmi2Status {
        // SAFETY: one reference and one value.
        unsafe { fmi2SetReal(self.0, &vr(name), 1, &v) }
    }
    pub fn set_int(&self, name: &str, v: i32) -> fmi2Status {
        // SAFETY: as above.
        unsafe { fmi2SetInteger(self.0, &vr(name), 1, &v) }
    }
    pub fn get_real(&self, name: &str) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: as above.
        let s = unsafe { fmi2GetReal(self.0, &vr(name), 1, &mut v) };
        (s, v)
    }
    /// All twelve outputs (value references 27..=34 and 38..=41).
    pub fn outputs(&self) -> (fmi2Status, [f64; 12]) {
        let refs: Vec<u32> = (27..=34).chain(38..=41).collect();
        let mut v = [f64::NAN; 12];
        // SAFETY: twelve references and twelve values.
        let s = unsafe { fmi2GetReal(self.0, refs.as_ptr(), 12, v.as_mut_ptr()) };
        (s, v)
    }
    pub fn init(&self, stop: Option<f64>) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(
                    self.0,
                    0,
                    0.0,
                    0.0,
                    stop.is_some() as i32,
                    stop.unwrap_or(0.0)
                ),
                OK
            );
            assert_eq!(fmi2EnterInitializationMode(self.0), OK);
            assert_eq!(fmi2ExitInitializationMode(self.0), OK);
        }
    }
    /// The current FMU state, serialized (fmi2GetFMUstate, its size,
    /// fmi2SerializeFMUstate; the state freed).
    pub fn serialize_state(&self) -> Vec<c_char> {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0;
        // SAFETY: live instance, valid out-pointers, a buffer of `size` bytes.
        unsafe {
            assert_eq!(fmi2GetFMUstate(self.0, &mut state), OK);
            assert_eq!(fmi2SerializedFMUstateSize(self.0, state, &mut size), OK);
            let mut bytes = vec![0 as c_char; size];
            assert_eq!(
                fmi2SerializeFMUstate(self.0, state, bytes.as_mut_ptr(), size),
                OK
            );
            assert_eq!(fmi2FreeFMUstate(self.0, &mut state), OK);
            bytes
        }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.0, t, h, 1) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: instantiated by Fmu::new, freed once.
        unsafe { fmi2FreeInstance(self.0) }
    }
}

/// The model in-process on Winter's splined thigh from his toe-off frame:
/// what the FMU's built-in Winter source (thigh_source = 2) is checked against.
pub fn winter_model(
    config: &swingknee_model::SwingConfig,
    t_end: f64,
    output_step: f64,
) -> swingknee_model::Trajectory {
    let gait = swingknee_model::GaitTable::winter();
    swingknee_model::simulate(
        config,
        &gait.thigh().unwrap(),
        gait.toe_off_state(),
        t_end,
        output_step,
    )
    .unwrap()
}

/// The number of proptest cases: `PROPTEST_CASES` when set (a long run),
/// else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
