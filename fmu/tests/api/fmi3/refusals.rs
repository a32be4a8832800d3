//! What FMI 3.0 calls the FMU refuses: bad references, counts and pointers, the
//! functions its model description declares unsupported, wrong states, and
//! instantiations it cannot serve; each with fmi3Error, a message naming the
//! function, and nothing changed.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_description::fmi3::TIME;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::{ERROR, OK};
use swingknee_fmu::ffi3::*;
use swingknee_fmu::gaitsource::variables as gait;
use swingknee_fmu::swingknee::variables::{vr, MODEL};

use super::*;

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
    /// Every parameter's value, of every type, as text (Reals by their bits).
    fn parameters(&self) -> Vec<String> {
        use fmi_description::fmi3::value_reference;
        use fmi_description::{BaseType, Causality};
        let mut out = Vec::new();
        for v in MODEL
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            let base = v.kind.base_type();
            let r = value_reference(base, v.value_reference);
            // SAFETY: a live instance; one reference, one value.
            let (s, text) = unsafe {
                match base {
                    BaseType::Real => {
                        let mut x = 0.0;
                        (
                            fmi3GetFloat64(self.0, &r, 1, &mut x, 1),
                            x.to_bits().to_string(),
                        )
                    }
                    BaseType::Integer => {
                        let mut x = 0;
                        (fmi3GetInt32(self.0, &r, 1, &mut x, 1), x.to_string())
                    }
                    BaseType::Boolean => {
                        let mut x = 7u8;
                        (fmi3GetBoolean(self.0, &r, 1, &mut x, 1), x.to_string())
                    }
                    BaseType::String => {
                        let mut x: fmi3String = null();
                        let s = fmi3GetString(self.0, &r, 1, &mut x, 1);
                        (s, CStr::from_ptr(x).to_string_lossy().into_owned())
                    }
                }
            };
            assert_eq!(s, OK, "{}: {:?}", v.name, messages());
            out.push(format!("{} = {text}", v.name));
        }
        out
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
fn a_discarded_step_reports_its_start_and_leaves_the_instance_as_it_was() {
    let fmu = Fmu3::new(true);
    fmu.init();
    let (s, flags, last) = fmu.step(0.0, 0.005);
    assert_eq!((s, flags, last), (OK, [false; 3], 0.005));
    let before = fmu.get(&[vr("knee_angle"), TIME]).1;
    // A step over the substep limit (docs/reliability.md section 4): Discard,
    // with the step's start as lastSuccessfulTime and nothing changed.
    let (s, flags, last) = fmu.step(0.005, 1e6);
    assert_eq!(
        (s, flags, last),
        (swingknee_fmu::ffi::DISCARD, [false; 3], 0.005)
    );
    let log = messages();
    assert!(
        log.iter()
            .any(|(s, _, m)| *s == swingknee_fmu::ffi::DISCARD && m.starts_with("fmi3DoStep")),
        "{log:?}"
    );
    assert_eq!(fmu.get(&[vr("knee_angle"), TIME]).1, before);
    // No further step (the standard's Discard: the importer restores a state
    // or terminates).
    let (s, ..) = fmu.step(0.005, 1e-3);
    assert_eq!(s, ERROR);
    last_error("fmi3DoStep");
    // A step past the stop time is an error, with the start reported too.
    let fmu = Fmu3::new(true);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(fmu.0, 0, 0.0, 0.0, 1, 0.01), OK);
        assert_eq!(fmi3ExitInitializationMode(fmu.0), OK);
    }
    let (s, _, last) = fmu.step(0.0, 1.0);
    assert_eq!((s, last), (ERROR, 0.0));
    last_error("fmi3DoStep");
}

#[test]
fn with_logging_off_nothing_is_sent_but_a_failed_instantiation_s_reason() {
    let (name, token) = (CString::new("quiet").unwrap(), token(&MODEL));
    // SAFETY: valid strings and callback; a live instance.
    unsafe {
        let c = me(&name, &token, None, 0);
        assert!(!c.is_null());
        messages();
        assert_eq!(fmi3ExitInitializationMode(c), ERROR);
        assert_eq!(fmi3SetFloat64(c, &0, 1, &f64::NAN, 1), ERROR);
        assert!(
            messages().is_empty(),
            "FMI 3.0: no message while logging is off"
        );
        // Switched on, the next error says why.
        assert_eq!(fmi3SetDebugLogging(c, 1, 0, null()), OK);
        assert_eq!(fmi3ExitInitializationMode(c), ERROR);
        last_error("fmi3ExitInitializationMode");
        fmi3FreeInstance(c);
        let c = me(c"", &token, None, 0);
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("instanceName"));
    }
}

#[test]
fn instantiation_refuses_what_the_fmu_does_not_offer() {
    let (name, knee) = (CString::new("x").unwrap(), token(&MODEL));
    let guid2 = CString::new(swingknee_fmu::swingknee::guid()).unwrap();
    // SAFETY: valid strings; null results are checked.
    unsafe {
        // An FMI 2.0 GUID is not an instantiation token.
        let c = me(&name, &guid2, None, 0);
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("instantiationToken"));
        // Event Mode for a model without events (GaitSource), required
        // intermediate variables.
        let c = cs(&name, &token(&gait::MODEL), 0, 1, 0, &[]);
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateCoSimulation").contains("no events"));
        let c = cs(&name, &knee, 0, 0, 1, &[0]);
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
        let c = me(c"", &knee, None, 0);
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("instanceName"));
        let c = me(&name, &knee, Some(c"/nonexistent/"), 0);
        assert!(c.is_null());
        assert!(last_error("fmi3InstantiateModelExchange").contains("cannot read"));
        // Early return allowed: accepted (early_return.rs has its steps).
        let c = cs(&name, &knee, 0, 0, 1, &[]);
        assert!(!c.is_null());
        fmi3FreeInstance(c);
        // The resources folder of the model's data, as a path.
        let dir = CString::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../model/data/")).unwrap();
        let c = me(&name, &knee, Some(&dir), 0);
        assert!(!c.is_null());
        fmi3FreeInstance(c);
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi3GetVersion()).to_str().unwrap(),
            "3.0"
        );
    }
}
