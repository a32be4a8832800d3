//! The FMI 3.0 C API from the outside: an in-process FMI 3.0 importer against
//! the FMI 2.0 functions of the same binary (the expected values), the refusals
//! the model description declares, and every function's wrong-state and
//! bad-argument cases.

use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

use fmi_description::fmi3::TIME;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::{ERROR, OK};
use swingknee_fmu::ffi3::*;
use swingknee_fmu::gaitsource::variables as gait;
use swingknee_fmu::swingknee::variables::{vr, MODEL};

use crate::common::Fmu;

thread_local! {
    /// (status, category, message) of every FMI 3.0 message on this thread.
    static LOG3: RefCell<Vec<(i32, String, String)>> = const { RefCell::new(Vec::new()) };
}

unsafe extern "C" fn record(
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
fn messages() -> Vec<(i32, String, String)> {
    LOG3.with(|l| l.borrow_mut().drain(..).collect())
}

/// The last message, which must be an error's naming `function`.
fn last_error(function: &str) -> String {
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
struct Fmu3(fmi3Instance);

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { fmi3FreeInstance(self.0) }
    }
}

fn token(spec: &fmi_description::ModelSpec) -> CString {
    CString::new(fmi_description::instantiation_token(spec)).unwrap()
}

impl Fmu3 {
    /// A SwingKnee instance of FMI 3.0 Co-Simulation (true) or Model
    /// Exchange, with the built-in data.
    fn new(co_simulation: bool) -> Self {
        Self::of(&MODEL, co_simulation)
    }

    fn of(spec: &fmi_description::ModelSpec, co_simulation: bool) -> Self {
        let c = instantiate(spec, co_simulation, "i3");
        assert!(!c.is_null(), "{:?}", messages());
        messages();
        Self(c)
    }

    fn init(&self) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(fmi3EnterInitializationMode(self.0, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi3ExitInitializationMode(self.0), OK);
        }
    }

    fn get(&self, refs: &[u32]) -> (i32, Vec<f64>) {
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

    fn set_int(&self, vr3: u32, value: i32) -> i32 {
        // SAFETY: one reference, one value.
        unsafe { fmi3SetInt32(self.0, &vr3, 1, &value, 1) }
    }

    fn step(&self, t: f64, h: f64) -> (i32, [bool; 3], f64) {
        let (mut flags, mut last) = ([true; 3], f64::NAN);
        let [a, b, c] = &mut flags;
        // SAFETY: valid out-pointers.
        let s = unsafe { fmi3DoStep(self.0, t, h, 0, a, b, c, &mut last) };
        (s, flags, last)
    }
}

fn instantiate(spec: &fmi_description::ModelSpec, co_simulation: bool, name: &str) -> fmi3Instance {
    let (name, token) = (CString::new(name).unwrap(), token(spec));
    // SAFETY: valid strings and callback.
    unsafe {
        if co_simulation {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                0,
                0,
                null(),
                0,
                null_mut(),
                Some(record),
                None,
            )
        } else {
            fmi3InstantiateModelExchange(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                null_mut(),
                Some(record),
            )
        }
    }
}

#[test]
fn co_simulation_gives_the_fmi2_functions_values_bit_for_bit() {
    let outputs = [
        "knee_angle",
        "shank_angle",
        "damper_force",
        "knee_force_x",
        "hip_torque",
    ];
    let refs: Vec<u32> = outputs.iter().map(|n| vr(n)).collect();
    for damper in [1, 2] {
        let fmu2 = Fmu::new(false);
        let fmu3 = Fmu3::new(true);
        assert_eq!(fmu2.set_int("damper", damper), OK);
        assert_eq!(fmu3.set_int(1000 + vr("damper"), damper), OK);
        fmu2.init(None);
        fmu3.init();
        for k in 0..344 {
            let t = k as f64 * 1e-3;
            assert_eq!(fmu2.step(t, 1e-3), OK);
            let (s, flags, last) = fmu3.step(t, 1e-3);
            assert_eq!((s, flags), (OK, [false; 3]));
            assert_eq!(last, t + 1e-3);
            let (s, v3) = fmu3.get(&refs);
            assert_eq!(s, OK);
            for (name, v) in outputs.iter().zip(v3) {
                assert_eq!(
                    v.to_bits(),
                    fmu2.get_real(name).1.to_bits(),
                    "{name} at step {k}"
                );
            }
        }
        let (s, time) = fmu3.get(&[TIME]);
        assert_eq!((s, time[0]), (OK, 343.0 * 1e-3 + 1e-3));
    }
}

#[test]
fn model_exchange_gives_the_fmi2_functions_derivatives_and_indicators() {
    let fmu2 = Fmu::exchange(false);
    let fmu3 = Fmu3::new(false);
    fmu2.init(None);
    fmu3.init();
    let (mut n_x, mut n_z) = (0, 0);
    // SAFETY: live instances, buffers of the lengths given.
    unsafe {
        assert_eq!(fmi3GetNumberOfContinuousStates(fmu3.0, &mut n_x), OK);
        assert_eq!(fmi3GetNumberOfEventIndicators(fmu3.0, &mut n_z), OK);
        assert_eq!(
            (n_x, n_z),
            (MODEL.states.len(), MODEL.event_indicators.len())
        );
        let mut flags = [true; 5];
        let mut next = f64::NAN;
        let [a, b, c, d, e] = &mut flags;
        assert_eq!(
            fmi3UpdateDiscreteStates(fmu3.0, a, b, c, d, e, &mut next),
            OK
        );
        assert_eq!(flags, [false; 5]);
        assert_eq!(fmi3EnterContinuousTimeMode(fmu3.0), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(fmu2.0), OK);
        for t in [0.0, 0.05, 0.1] {
            assert_eq!(fmi3SetTime(fmu3.0, t), OK);
            assert_eq!(fmi2SetTime(fmu2.0, t), OK);
            let x = [-0.8 + t, -2.0 + t];
            assert_eq!(fmi3SetContinuousStates(fmu3.0, x.as_ptr(), 2), OK);
            assert_eq!(fmi2SetContinuousStates(fmu2.0, x.as_ptr(), 2), OK);
            let (mut d3, mut d2, mut z3, mut z2) = ([0.0; 2], [1.0; 2], [0.0], [1.0]);
            assert_eq!(
                fmi3GetContinuousStateDerivatives(fmu3.0, d3.as_mut_ptr(), 2),
                OK
            );
            assert_eq!(fmi2GetDerivatives(fmu2.0, d2.as_mut_ptr(), 2), OK);
            assert_eq!(fmi3GetEventIndicators(fmu3.0, z3.as_mut_ptr(), 1), OK);
            assert_eq!(fmi2GetEventIndicators(fmu2.0, z2.as_mut_ptr(), 1), OK);
            assert_eq!((d3, z3), (d2, z2));
            // The event indicator is the knee angle, as ModelStructure says.
            assert_eq!(fmu3.get(&[vr("knee_angle")]).1[0], z3[0]);
            let (mut enter, mut stop) = (true, true);
            assert_eq!(
                fmi3CompletedIntegratorStep(fmu3.0, 1, &mut enter, &mut stop),
                OK
            );
            assert!(!enter && !stop);
        }
        // A directional derivative through FMI 3.0 is FMI 2.0's.
        let (unknown, known, seed) = (
            [vr("der(shank_angular_velocity)")],
            [vr("shank_angle")],
            [1.0],
        );
        let (mut s3, mut s2) = ([0.0], [1.0]);
        assert_eq!(
            fmi3GetDirectionalDerivative(
                fmu3.0,
                unknown.as_ptr(),
                1,
                known.as_ptr(),
                1,
                seed.as_ptr(),
                1,
                s3.as_mut_ptr(),
                1
            ),
            OK
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(
                fmu2.0,
                unknown.as_ptr(),
                1,
                known.as_ptr(),
                1,
                seed.as_ptr(),
                s2.as_mut_ptr()
            ),
            OK
        );
        assert_eq!(s3, s2);
        assert!(s3[0].is_finite() && s3[0] != 0.0);
    }
}

#[test]
fn every_type_s_values_round_trip_with_offset_references() {
    let fmu = Fmu3::new(true);
    // SAFETY: live instance, buffers of the lengths given.
    unsafe {
        // Values are read from Initialization Mode on.
        assert_eq!(fmi3EnterInitializationMode(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK);
        // Int32: integrator (table 4) is 1004.
        assert_eq!(fmu.set_int(1004, 2), OK);
        let mut i = 0;
        assert_eq!(fmi3GetInt32(fmu.0, &1004, 1, &mut i, 1), OK);
        assert_eq!(i, 2);
        // Boolean: stop_enabled is 2000; any nonzero byte is true.
        assert_eq!(fmi3SetBoolean(fmu.0, &2000, 1, &7u8, 1), OK);
        let mut b = false;
        assert_eq!(fmi3GetBoolean(fmu.0, &2000, 1, &mut b, 1), OK);
        assert!(b);
        assert_eq!(fmi3SetBoolean(fmu.0, &2000, 1, &0u8, 1), OK);
        assert_eq!(fmi3GetBoolean(fmu.0, &2000, 1, &mut b, 1), OK);
        assert!(!b);
        // String: gait_file is 3000.
        let mut text: fmi3String = null();
        assert_eq!(fmi3GetString(fmu.0, &3000, 1, &mut text, 1), OK);
        assert_eq!(CStr::from_ptr(text).to_str().unwrap(), "");
        // Float64, with time among them.
        assert_eq!(fmi3SetFloat64(fmu.0, &vr("c_o"), 1, &321.0, 1), OK);
        let (s, v) = fmu.get(&[vr("c_o"), TIME, vr("f_c")]);
        assert_eq!((s, v[0], v[1]), (OK, 321.0, 0.0));
        assert_eq!(v[2], swingknee_model::MrDamper::TABLE_2.f_c);
    }
}

/// One call on an instance, returning its status.
type Call = fn(fmi3Instance) -> i32;

#[test]
fn bad_references_counts_and_pointers_are_refused_and_change_nothing() {
    // SAFETY (every closure): a live instance; the bad arguments are what the
    // FMU must refuse.
    let cases: Vec<(&str, Call)> = vec![
        ("fmi3SetInt32", |c| unsafe {
            fmi3SetInt32(c, &vr("c_o"), 1, &1, 1)
        }),
        ("fmi3SetFloat64", |c| unsafe {
            fmi3SetFloat64(c, &1004, 1, &1.0, 1)
        }),
        ("fmi3SetFloat64", |c| unsafe {
            fmi3SetFloat64(c, &TIME, 1, &1.0, 1)
        }),
        ("fmi3SetFloat64", |c| unsafe {
            fmi3SetFloat64(c, &0, 1, &f64::NAN, 1)
        }),
        ("fmi3SetFloat64", |c| unsafe {
            fmi3SetFloat64(c, &0, 1, &1.0, 2)
        }),
        ("fmi3SetFloat64", |c| unsafe {
            fmi3SetFloat64(c, &0, 1, null(), 1)
        }),
        ("fmi3GetFloat64", |c| unsafe {
            fmi3GetFloat64(c, &9999, 1, &mut 0.0, 1)
        }),
        ("fmi3SetInt32", |c| unsafe {
            fmi3SetInt32(c, &1000, 1, &99, 1)
        }),
        ("fmi3SetBoolean", |c| unsafe {
            fmi3SetBoolean(c, &2001, 1, &1, 1)
        }),
        ("fmi3SetString", |c| unsafe {
            fmi3SetString(c, &3000, 1, &null(), 1)
        }),
        ("fmi3GetFloat32", |c| unsafe {
            fmi3GetFloat32(c, &0, 1, &mut 0.0, 1)
        }),
        ("fmi3SetUInt64", |c| unsafe {
            fmi3SetUInt64(c, &0, 1, &0, 1)
        }),
        ("fmi3GetBinary", |c| unsafe {
            fmi3GetBinary(c, &0, 1, null_mut(), null_mut(), 1)
        }),
        ("fmi3GetClock", |c| unsafe {
            fmi3GetClock(c, &0, 1, null_mut())
        }),
        ("fmi3EnterConfigurationMode", |c| unsafe {
            fmi3EnterConfigurationMode(c)
        }),
        ("fmi3EnterStepMode", |c| unsafe { fmi3EnterStepMode(c) }),
        ("fmi3EvaluateDiscreteStates", |c| unsafe {
            fmi3EvaluateDiscreteStates(c)
        }),
        ("fmi3GetNumberOfVariableDependencies", |c| unsafe {
            fmi3GetNumberOfVariableDependencies(c, 0, &mut 0)
        }),
        ("fmi3SetDebugLogging", |c| unsafe {
            fmi3SetDebugLogging(c, 1, 1, &c"nope".as_ptr())
        }),
        ("fmi3GetNumberOfContinuousStates", |c| unsafe {
            fmi3GetNumberOfContinuousStates(c, &mut 0)
        }),
    ];
    for (function, call) in cases {
        // A fresh instance for each: an error ends an instance's simulation.
        // In Initialization Mode, where parameters may be read and set.
        let fmu = Fmu3::new(true);
        // SAFETY: a live instance.
        unsafe { assert_eq!(fmi3EnterInitializationMode(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK) };
        let before = fmu.parameters();
        assert_eq!(call(fmu.0), ERROR, "{function}");
        last_error(function);
        assert_eq!(fmu.parameters(), before, "{function} changed a value");
    }
    // An empty list of a type the FMU lacks asks for nothing.
    let fmu = Fmu3::new(true);
    // SAFETY: live instance, empty lists.
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi3GetInt8(fmu.0, null(), 0, null_mut(), 0), OK);
        assert_eq!(fmi3SetBinary(fmu.0, null(), 0, null(), null(), 0), OK);
    }
}

impl Fmu3 {
    /// The bits of every Real parameter's value.
    fn parameters(&self) -> Vec<u64> {
        let refs: Vec<u32> = MODEL
            .variables
            .iter()
            .filter(|v| v.causality == fmi_description::Causality::Parameter)
            .filter(|v| matches!(v.kind, fmi_description::VariableKind::Real { .. }))
            .map(|v| v.value_reference)
            .collect();
        let (s, values) = self.get(&refs);
        assert_eq!(s, OK, "{:?}", messages());
        values.iter().map(|v| v.to_bits()).collect()
    }
}

#[test]
fn calls_in_the_wrong_state_are_refused_by_name() {
    // SAFETY: live instances; the calls are out of sequence on purpose.
    unsafe {
        let fmu = Fmu3::new(true);
        let (s, ..) = fmu.step(0.0, 1e-3);
        assert_eq!(s, ERROR);
        assert!(last_error("fmi3DoStep").contains("illegal call sequence"));
        let fmu = Fmu3::new(true);
        assert_eq!(fmi3ExitInitializationMode(fmu.0), ERROR);
        assert!(last_error("fmi3ExitInitializationMode").contains("illegal call sequence"));
        let fmu = Fmu3::new(true);
        assert_eq!(fmi3Terminate(fmu.0), ERROR);
        last_error("fmi3Terminate");
        // Model Exchange functions on a Co-Simulation instance.
        let fmu = Fmu3::new(true);
        fmu.init();
        assert_eq!(fmi3SetTime(fmu.0, 0.1), ERROR);
        last_error("fmi3SetTime");
        // And the reverse.
        let fmu = Fmu3::new(false);
        fmu.init();
        let (s, ..) = fmu.step(0.0, 1e-3);
        assert_eq!(s, ERROR);
        last_error("fmi3DoStep");
        let fmu = Fmu3::new(false);
        fmu.init();
        assert_eq!(fmi3EnterEventMode(fmu.0), ERROR, "already in Event Mode");
        last_error("fmi3EnterEventMode");
        // A null instance.
        assert_eq!(fmi3Reset(null_mut()), ERROR);
    }
}

#[test]
fn a_discarded_step_reports_its_start_as_the_last_successful_time() {
    let fmu = Fmu3::new(true);
    // SAFETY: a live instance.
    unsafe {
        // A stop time, then a step past it: refused with fmi3Error.
        assert_eq!(fmi3EnterInitializationMode(fmu.0, 0, 0.0, 0.0, 1, 0.01), OK);
        assert_eq!(fmi3ExitInitializationMode(fmu.0), OK);
    }
    let (s, flags, last) = fmu.step(0.0, 0.005);
    assert_eq!((s, flags, last), (OK, [false; 3], 0.005));
    let (s, _, last) = fmu.step(0.005, 1.0);
    assert_eq!(s, ERROR);
    assert_eq!(last, 0.005, "lastSuccessfulTime is the step's start");
    last_error("fmi3DoStep");
}

#[test]
fn instantiation_refuses_what_the_fmu_does_not_offer() {
    let (name, knee) = (CString::new("x").unwrap(), token(&MODEL));
    let guid2 = CString::new(swingknee_fmu::swingknee::guid()).unwrap();
    // SAFETY: valid strings; null results are checked.
    unsafe {
        // An FMI 2.0 GUID is not an instantiation token.
        let c = fmi3InstantiateModelExchange(
            name.as_ptr(),
            guid2.as_ptr(),
            null(),
            0,
            0,
            null_mut(),
            Some(record),
        );
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("instantiationToken"));
        // Event mode in Co-Simulation, required intermediate variables.
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            knee.as_ptr(),
            null(),
            0,
            0,
            1,
            0,
            null(),
            0,
            null_mut(),
            Some(record),
            None,
        );
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateCoSimulation").contains("hasEventMode"));
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            knee.as_ptr(),
            null(),
            0,
            0,
            0,
            1,
            &0,
            1,
            null_mut(),
            Some(record),
            None,
        );
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateCoSimulation").contains("intermediate"));
        // Scheduled Execution.
        let c = fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            knee.as_ptr(),
            null(),
            0,
            0,
            null_mut(),
            Some(record),
            None,
            None,
            None,
        );
        assert!(c.is_null());
        last_error("fmi3InstantiateScheduledExecution");
        // An empty name; a resource path without the data.
        let c = fmi3InstantiateModelExchange(
            c"".as_ptr(),
            knee.as_ptr(),
            null(),
            0,
            0,
            null_mut(),
            Some(record),
        );
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("instanceName"));
        let c = fmi3InstantiateModelExchange(
            name.as_ptr(),
            knee.as_ptr(),
            c"/nonexistent/".as_ptr(),
            0,
            0,
            null_mut(),
            Some(record),
        );
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("cannot read"));
        // Early return allowed: accepted (the steps never return early).
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            knee.as_ptr(),
            null(),
            0,
            0,
            0,
            1,
            null(),
            0,
            null_mut(),
            Some(record),
            None,
        );
        assert!(!c.is_null());
        fmi3FreeInstance(c);
        // The resources folder of the model's data, as a path.
        let dir = CString::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../model/data/")).unwrap();
        let c = fmi3InstantiateModelExchange(
            name.as_ptr(),
            knee.as_ptr(),
            dir.as_ptr(),
            0,
            0,
            null_mut(),
            Some(record),
        );
        assert!(!c.is_null());
        fmi3FreeInstance(c);
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi3GetVersion()).to_str().unwrap(),
            "3.0"
        );
    }
}

#[test]
fn gait_source_answers_under_its_own_token() {
    let fmu = Fmu3::of(&gait::MODEL, true);
    fmu.init();
    let (s, ..) = fmu.step(0.0, 0.01);
    assert_eq!(s, OK);
    let (s, v) = fmu.get(&[gait::vr("thigh_angle"), TIME]);
    assert_eq!((s, v[1]), (OK, 0.01));
    assert!(v[0].is_finite());
}

#[test]
fn a_state_serialized_through_fmi3_continues_bit_for_bit() {
    let fmu = Fmu3::new(true);
    fmu.init();
    for k in 0..100 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3).0, OK);
    }
    let other = Fmu3::new(true);
    // SAFETY: live instances; buffers of the sizes given; each state freed by
    // the instance that made it.
    unsafe {
        let mut state: fmi3FMUState = null_mut();
        assert_eq!(fmi3GetFMUState(fmu.0, &mut state), OK);
        let mut size = 0;
        assert_eq!(fmi3SerializedFMUStateSize(fmu.0, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(fmu.0, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!(fmi3FreeFMUState(fmu.0, &mut state), OK);
        let mut restored: fmi3FMUState = null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(other.0, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi3SetFMUState(other.0, restored), OK);
        assert_eq!(fmi3FreeFMUState(other.0, &mut restored), OK);
        // A buffer of the wrong size is refused.
        let mut again: fmi3FMUState = null_mut();
        assert_eq!(fmi3GetFMUState(fmu.0, &mut again), OK);
        assert_eq!(
            fmi3SerializeFMUState(fmu.0, again, bytes.as_mut_ptr(), size - 1),
            ERROR
        );
        last_error("fmi3SerializeFMUState");
    }
    let fmu = Fmu3::new(true);
    fmu.init();
    for k in 0..100 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3).0, OK);
    }
    for k in 100..200 {
        let t = k as f64 * 1e-3;
        assert_eq!(fmu.step(t, 1e-3).0, OK);
        assert_eq!(other.step(t, 1e-3).0, OK);
        let (a, b) = (
            fmu.get(&[vr("knee_angle")]).1,
            other.get(&[vr("knee_angle")]).1,
        );
        assert_eq!(a[0].to_bits(), b[0].to_bits(), "step {k}");
    }
}

/// A Co-Simulation instance whose steps may return early.
fn early_returning() -> Fmu3 {
    let (name, token) = (CString::new("early").unwrap(), token(&MODEL));
    // SAFETY: valid strings and callback.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            0,
            1,
            0,
            1,
            null(),
            0,
            null_mut(),
            Some(record),
            None,
        )
    };
    assert!(!c.is_null());
    messages();
    Fmu3(c)
}

#[test]
fn with_early_return_the_step_ends_at_the_first_full_extension() {
    // The in-process model's contact time, located on its dense output.
    let model = crate::common::winter_model(&swingknee_model::SwingConfig::default(), 0.344, 1e-3);
    let contact = model
        .events
        .full_extension
        .expect("Winter's swing extends")
        .t;
    let fmu = early_returning();
    assert_eq!(
        fmu.set_int(1000 + vr("thigh_source"), 2),
        OK,
        "Winter's thigh"
    );
    fmu.init();
    let (mut t, mut early) = (0.0, Vec::new());
    while t < 0.344 - 1e-12 {
        let h = (0.01f64).min(0.344 - t);
        let (s, [handling, terminate, returned], last) = fmu.step(t, h);
        assert_eq!((s, handling, terminate), (OK, false, false));
        if returned {
            assert!(last > t && last < t + h, "an early return inside the step");
            let knee = fmu.get(&[vr("knee_angle"), vr("stop_force")]).1;
            early.push((last, knee[0], knee[1], messages()));
        } else {
            assert_eq!(last, t + h);
        }
        t = last;
    }
    assert_eq!(
        early.len(),
        1,
        "one early return, at the first full extension"
    );
    let (at, knee, stop_force, log) = &early[0];
    println!(
        "early return at {at:.9} s, {:.1e} s from the model's contact, knee angle {knee:.2e} rad, stop force {stop_force:.3e} N",
        at - contact
    );
    assert!((at - contact).abs() < 1e-6, "{at} vs {contact}");
    assert!(knee.abs() < 1e-6, "the knee is at full extension: {knee}");
    assert!(
        log.iter()
            .any(|(_, c, m)| c == "logEvents" && m.contains("full extension")),
        "{log:?}"
    );
    // Without early return the same grid never stops inside a step.
    let fmu = Fmu3::new(true);
    assert_eq!(fmu.set_int(1000 + vr("thigh_source"), 2), OK);
    fmu.init();
    for k in 0..35 {
        let t = k as f64 * 0.01;
        let h = (0.01f64).min(0.344 - t);
        if h <= 0.0 {
            break;
        }
        let (s, flags, last) = fmu.step(t, h);
        assert_eq!((s, flags, last), (OK, [false; 3], t + h));
    }
}
