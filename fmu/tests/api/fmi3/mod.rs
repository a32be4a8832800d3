//! The FMI 3.0 C API from the outside: an in-process FMI 3.0 importer (this
//! module) against the FMI 2.0 functions of the same binary (`agreement`), the
//! refusals the model description declares and the wrong-state and bad-argument
//! cases (`refusals`), FMU states and GaitSource (`states`), early return
//! (`early_return`).

mod agreement;
mod early_return;
mod fuzz;
mod fuzz_model;
mod refusals;
mod states;

use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::{ERROR, OK};
use swingknee_fmu::ffi3::*;
use swingknee_fmu::swingknee::variables::MODEL;

thread_local! {
    /// (status, category, message) of every FMI 3.0 message on this thread.
    static LOG3: RefCell<Vec<(i32, String, String)>> = const { RefCell::new(Vec::new()) };
}

pub unsafe extern "C" fn record(
    _env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: the FMU passes NUL-terminated strings.
    let (category, message) = unsafe {
        (
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    LOG3.with(|l| l.borrow_mut().push((status, category, message)));
}

/// The messages logged on this thread since the last call.
pub fn messages() -> Vec<(i32, String, String)> {
    LOG3.with(|l| l.borrow_mut().drain(..).collect())
}

/// The last message, which must be an error's naming `function`.
pub fn last_error(function: &str) -> String {
    let log = messages();
    let (status, category, message) = log.last().expect("a message").clone();
    assert_eq!(
        (status, category.as_str()),
        (ERROR, "logStatusError"),
        "{message}"
    );
    assert!(message.starts_with(function), "{message}");
    message
}

/// An FMI 3.0 instance, freed on drop.
pub struct Fmu3(pub fmi3Instance);

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { fmi3FreeInstance(self.0) }
    }
}

pub fn token(spec: &fmi_description::ModelSpec) -> CString {
    CString::new(fmi_description::instantiation_token(spec)).unwrap()
}

impl Fmu3 {
    /// A SwingKnee instance of FMI 3.0 Co-Simulation (true) or Model
    /// Exchange, with the built-in data.
    pub fn new(co_simulation: bool) -> Self {
        Self::of(&MODEL, co_simulation)
    }

    pub fn of(spec: &fmi_description::ModelSpec, co_simulation: bool) -> Self {
        let c = instantiate(spec, co_simulation, "i3");
        assert!(!c.is_null(), "{:?}", messages());
        messages();
        Self(c)
    }

    /// A state of this instance saved (the handle is the caller's to free)
    /// and serialized through FMI 3.0.
    pub fn saved_and_serialized(&self) -> (fmi3FMUState, Vec<u8>) {
        // SAFETY: a live instance; a buffer of the size asked for.
        unsafe {
            let mut state: fmi3FMUState = std::ptr::null_mut();
            assert_eq!(fmi3GetFMUState(self.0, &mut state), OK);
            let mut size = 0;
            assert_eq!(fmi3SerializedFMUStateSize(self.0, state, &mut size), OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                fmi3SerializeFMUState(self.0, state, bytes.as_mut_ptr(), size),
                OK
            );
            (state, bytes)
        }
    }

    /// Deserializes `bytes` into this instance and sets the state: both statuses.
    pub fn deserialize_and_set(&self, bytes: &[u8]) -> (i32, i32) {
        // SAFETY: a live instance; `bytes` readable; the state freed by this instance.
        unsafe {
            let mut state: fmi3FMUState = std::ptr::null_mut();
            let d = fmi3DeserializeFMUState(self.0, bytes.as_ptr(), bytes.len(), &mut state);
            if d != OK {
                return (d, ERROR);
            }
            let s = fmi3SetFMUState(self.0, state);
            assert_eq!(fmi3FreeFMUState(self.0, &mut state), OK);
            (d, s)
        }
    }

    pub fn init(&self) {
        self.init_at(0.0);
    }

    /// Initialises with the start time `start` (s).
    pub fn init_at(&self, start: f64) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.0, 0, 0.0, start, 0, 0.0),
                OK
            );
            assert_eq!(fmi3ExitInitializationMode(self.0), OK);
        }
    }

    pub fn get(&self, refs: &[u32]) -> (i32, Vec<f64>) {
        let mut out = vec![f64::NAN; refs.len()];
        // SAFETY: as long as the references.
        let s = unsafe {
            fmi3GetFloat64(
                self.0,
                refs.as_ptr(),
                refs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (s, out)
    }

    pub fn set_int(&self, vr3: u32, value: i32) -> i32 {
        // SAFETY: one reference, one value.
        unsafe { fmi3SetInt32(self.0, &vr3, 1, &value, 1) }
    }

    pub fn step(&self, t: f64, h: f64) -> (i32, [bool; 3], f64) {
        let (mut flags, mut last) = ([true; 3], f64::NAN);
        let [a, b, c] = &mut flags;
        // SAFETY: valid out-pointers.
        let s = unsafe { fmi3DoStep(self.0, t, h, 0, a, b, c, &mut last) };
        (s, flags, last)
    }
}

/// An instance of `spec` with logging on (FMI 3.0 sends no message at all
/// while it is off).
pub fn instantiate(
    spec: &fmi_description::ModelSpec,
    co_simulation: bool,
    name: &str,
) -> fmi3Instance {
    let (name, token) = (CString::new(name).unwrap(), token(spec));
    // SAFETY: valid strings.
    unsafe {
        if co_simulation {
            cs(&name, &token, 1, 0, 0, &[])
        } else {
            me(&name, &token, None, 1)
        }
    }
}

/// fmi3InstantiateModelExchange of `token` named `name`, with the resources
/// at `resources` (None: none given) and `logging` as loggingOn.
///
/// # Safety
/// None beyond the FMU's own contract (the strings are valid).
pub unsafe fn me(name: &CStr, token: &CStr, resources: Option<&CStr>, logging: u8) -> fmi3Instance {
    let resources = resources.map_or(null(), CStr::as_ptr);
    // SAFETY: valid strings and callback.
    unsafe {
        fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            resources,
            0,
            logging,
            null_mut(),
            Some(record),
        )
    }
}

/// fmi3InstantiateCoSimulation of `token` named `name` (no resources), with
/// `logging` as loggingOn, eventModeUsed `event_mode`, earlyReturnAllowed
/// `early` and the `required` intermediate variables.
///
/// # Safety
/// As [`me`].
pub unsafe fn cs(
    name: &CStr,
    token: &CStr,
    logging: u8,
    event_mode: u8,
    early: u8,
    required: &[u32],
) -> fmi3Instance {
    let list = if required.is_empty() {
        null()
    } else {
        required.as_ptr()
    };
    // SAFETY: valid strings, callback and list.
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            0,
            logging,
            event_mode,
            early,
            list,
            required.len(),
            null_mut(),
            Some(record),
            None,
        )
    }
}
