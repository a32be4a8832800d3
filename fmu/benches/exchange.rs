//! Criterion bench of Model Exchange's calls through the C API, in-process:
//! what one evaluation of the derivatives costs an importer, against one
//! directional derivative (a column of the state Jacobian, analytic) and one
//! with a load among the unknowns (central differences of the loads). Each
//! call follows fmi2SetContinuousStates, so nothing is served from a cache.
//! `cargo bench -p swingknee-fmu --bench exchange`.
// criterion_group! defines an undocumented public function.
#![allow(missing_docs)]

use std::ffi::CString;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::guid;
use swingknee_fmu::swingknee::variables::vr;

/// A SwingKnee ME instance on Winter's thigh in Continuous-Time Mode at
/// t = 0.1 s.
fn instance() -> fmi2Component {
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let (name, guid) = (
        CString::new("bench").unwrap(),
        CString::new(guid()).unwrap(),
    );
    let mut info = fmi2EventInfo::default();
    // SAFETY: valid strings, callbacks and out-pointers.
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            MODEL_EXCHANGE,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetInteger(c, &vr("thigh_source"), 1, &2), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        assert_eq!(fmi2SetTime(c, 0.1), OK);
        c
    }
}

fn exchange(c: &mut Criterion) {
    let i = instance();
    let x = [-0.6, 1.0];
    let mut dx = [0.0; 2];
    let derivatives = [vr("der(shank_angle)"), vr("der(shank_angular_velocity)")];
    let with_load = [vr("der(shank_angular_velocity)"), vr("damper_force")];
    let known = [vr("shank_angle")];
    let mut out = [0.0; 2];
    // SAFETY (all three): a live instance, arrays of the lengths given.
    c.bench_function("me_get_derivatives", |b| {
        b.iter(|| unsafe {
            fmi2SetContinuousStates(i, black_box(x.as_ptr()), 2);
            fmi2GetDerivatives(i, dx.as_mut_ptr(), 2)
        })
    });
    c.bench_function("me_directional_derivative_state_column", |b| {
        b.iter(|| unsafe {
            fmi2SetContinuousStates(i, black_box(x.as_ptr()), 2);
            fmi2GetDirectionalDerivative(
                i,
                derivatives.as_ptr(),
                2,
                known.as_ptr(),
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        })
    });
    c.bench_function("me_directional_derivative_with_a_load", |b| {
        b.iter(|| unsafe {
            fmi2SetContinuousStates(i, black_box(x.as_ptr()), 2);
            fmi2GetDirectionalDerivative(
                i,
                with_load.as_ptr(),
                2,
                known.as_ptr(),
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        })
    });
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(i) };
}

criterion_group!(benches, exchange);
criterion_main!(benches);
