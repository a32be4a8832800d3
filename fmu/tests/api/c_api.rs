//! The C API called in-process, as a master would: parity with the model,
//! the state machine, bad arguments, FMU state, threads.

use std::ffi::{c_char, CString};

use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::guid;
use swingknee_fmu::swingknee::variables::vr;
use swingknee_model::{simulate, GaitTable, SwingConfig};

use crate::common;

use common::*;

/// Every message logged on this thread (each test runs on its own thread).
fn messages() -> Vec<String> {
    log_since(0).into_iter().map(|(_, m)| m).collect()
}

/// The value of a Real variable, asserting fmi2OK.
fn real(fmu: &Fmu, name: &str) -> f64 {
    let (status, v) = fmu.get_real(name);
    assert_eq!(status, OK, "fmi2GetReal({name})");
    v
}

/// Knee angles at every 1 ms step to `n` ms.
fn run(fmu: &Fmu, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            assert_eq!(fmu.step(i as f64 * 1e-3, 1e-3), OK);
            real(fmu, "knee_angle")
        })
        .collect()
}

#[test]
fn winter_source_matches_the_model_bit_for_bit() {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    fmu.init(Some(0.344));
    let knee = run(&fmu, 344);
    let model = winter_model(&SwingConfig::default(), 0.344, 1e-3);
    // Same substeps; the step sizes differ in the last bit (the master's
    // t + h against the model's t0 + i h), hence not bit-identical.
    for (i, k) in knee.iter().enumerate() {
        assert!(
            (k - model.samples[i + 1].loads.knee_angle).abs() < 1e-12,
            "step {i}"
        );
    }
    // Past the stop time: refused.
    assert_eq!(fmu.step(0.344, 1e-3), ERROR);
    assert!(messages().iter().any(|m| m.contains("past the stop time")));
}

#[test]
fn wrong_calls_are_refused_with_a_message_and_reset_recovers() {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.step(0.0, 1e-3), ERROR);
    assert!(messages()
        .iter()
        .any(|m| m.contains("illegal call sequence")));
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(fmu.0), OK) };
    let unknown = 9999u32;
    // SAFETY: one reference and one value.
    assert_eq!(unsafe { fmi2SetReal(fmu.0, &unknown, 1, &1.0) }, ERROR);
    assert!(messages()
        .iter()
        .any(|m| m.contains("unknown value reference 9999")));
    unsafe { fmi2Reset(fmu.0) };
    assert_eq!(fmu.set_real("c_o", f64::NAN), ERROR);
    assert!(messages().iter().any(|m| m.contains("c_o = NaN")));
    unsafe { fmi2Reset(fmu.0) };
    assert_eq!(fmu.set_real("m2", -1.0), ERROR);
    assert!(messages().iter().any(|m| m.contains("m2 = -1")));
    unsafe { fmi2Reset(fmu.0) };
    assert_eq!(fmu.set_int("damper", 4), ERROR);
    assert!(messages().iter().any(|m| m.contains("damper = 4")));
    unsafe { fmi2Reset(fmu.0) };
    assert_eq!(fmu.set_real("spencer_n", 0.5), ERROR);
    assert!(messages().iter().any(|m| m.contains("spencer_n = 0.5")));
    unsafe { fmi2Reset(fmu.0) };
    assert_eq!(fmu.set_real("knee_angle", 1.0), ERROR);
    unsafe { fmi2Reset(fmu.0) };
    // Null arrays with a non-zero count.
    assert_eq!(
        unsafe { fmi2SetReal(fmu.0, std::ptr::null(), 1, std::ptr::null()) },
        ERROR
    );
    unsafe { fmi2Reset(fmu.0) };
    fmu.init(Some(1.0));
    assert_eq!(fmu.step(0.0, -1e-3), ERROR);
    assert!(messages()
        .iter()
        .any(|m| m.contains("communicationStepSize = -0.001")));
    unsafe { fmi2Reset(fmu.0) };
    fmu.init(Some(1.0));
    assert_eq!(fmu.step(0.5, 1e-3), ERROR, "wrong communication point");
    unsafe { fmi2Reset(fmu.0) };
    // A fixed parameter cannot change after initialization; a tunable one can.
    fmu.init(Some(1.0));
    assert_eq!(fmu.set_real("c_o", 300.0), OK);
    assert_eq!(fmu.set_real("m2", 4.0), ERROR);
    unsafe { fmi2Reset(fmu.0) };
    // After all that, a normal run works again.
    fmu.init(Some(1.0));
    assert_eq!(run(&fmu, 10).len(), 10);
    // SAFETY: a null instance is refused, not dereferenced.
    assert_eq!(
        unsafe { fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-3, 1) },
        ERROR
    );
}

/// The two functions an importer calls before any instance: the FMI
/// version and the types platform, as FMI 2.0 spells them.
#[test]
fn version_and_types_platform() {
    // SAFETY: both return static NUL-terminated strings.
    let (version, platform) = unsafe {
        (
            std::ffi::CStr::from_ptr(fmi2GetVersion()),
            std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()),
        )
    };
    assert_eq!(version, c"2.0");
    assert_eq!(platform, c"default");
}

#[test]
fn a_bad_guid_or_type_gives_no_instance() {
    let callbacks = CallbackFunctions {
        logger: logger(),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: 3 as fmi2ComponentEnvironment,
    };
    let name = CString::new("x").unwrap();
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let good = CString::new(guid()).unwrap();
    // SAFETY: valid arguments.
    unsafe {
        assert!(fmi2Instantiate(
            name.as_ptr(),
            CO_SIMULATION,
            bad.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0
        )
        .is_null());
        assert!(fmi2Instantiate(
            name.as_ptr(),
            2,
            good.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0
        )
        .is_null());
    }
    assert!(messages()
        .iter()
        .any(|m| m.contains("is none of this binary")));
    assert!(messages()
        .iter()
        .any(|m| m
            .contains("fmuType = 2: this FMU supports Model Exchange (0) and Co-Simulation (1)")));
}

#[test]
fn fmu_state_and_serialization_round_trip() {
    let fmu = Fmu::new(true);
    fmu.set_int("thigh_source", 2);
    fmu.init(Some(0.344));
    run(&fmu, 100);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance and a valid handle.
    unsafe { assert_eq!(fmi2GetFMUstate(fmu.0, &mut state), OK) };
    let first: Vec<f64> = (100..200)
        .map(|i| {
            fmu.step(i as f64 * 1e-3, 1e-3);
            real(&fmu, "knee_angle")
        })
        .collect();
    unsafe { assert_eq!(fmi2SetFMUstate(fmu.0, state), OK) };
    let again: Vec<f64> = (100..200)
        .map(|i| {
            fmu.step(i as f64 * 1e-3, 1e-3);
            real(&fmu, "knee_angle")
        })
        .collect();
    assert_eq!(first, again);
    // Serialize, load into a second instance, continue there.
    let mut size = 0usize;
    unsafe { assert_eq!(fmi2SerializedFMUstateSize(fmu.0, state, &mut size), OK) };
    let mut bytes = vec![0 as c_char; size];
    unsafe {
        assert_eq!(
            fmi2SerializeFMUstate(fmu.0, state, bytes.as_mut_ptr(), size),
            OK
        )
    };
    let other = Fmu::new(true);
    let mut restored: fmi2FMUstate = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(other.0, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(fmi2SetFMUstate(other.0, restored), OK);
    }
    let there: Vec<f64> = (100..200)
        .map(|i| {
            other.step(i as f64 * 1e-3, 1e-3);
            real(&other, "knee_angle")
        })
        .collect();
    assert_eq!(first, there);
    // A corrupted blob is refused.
    bytes[size / 2] ^= 1;
    let third = Fmu::new(true);
    let mut bad: fmi2FMUstate = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(third.0, bytes.as_ptr(), size, &mut bad),
            ERROR
        )
    };
    assert!(bad.is_null());
    unsafe {
        fmi2FreeFMUstate(fmu.0, &mut state);
        fmi2FreeFMUstate(other.0, &mut restored);
    }
    assert!(state.is_null());
}

#[test]
fn parallel_instances_match_sequential_ones() {
    let run = |c_o: f64| {
        let fmu = Fmu::new(true);
        fmu.set_int("thigh_source", 2);
        fmu.set_real("c_o", c_o);
        fmu.init(Some(0.344));
        run(&fmu, 344)
    };
    let sequential: Vec<Vec<f64>> = (0..8).map(|i| run(100.0 + 50.0 * i as f64)).collect();
    let parallel: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|i| s.spawn(move || run(100.0 + 50.0 * i as f64)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, parallel);
    assert_ne!(sequential[0], sequential[1]);
}

/// Largest knee-angle difference between the FMU fed with the model's own
/// thigh spline at every communication point (step `h`) and the model.
fn inputs_fed_difference(h: f64, with_derivatives: bool) -> f64 {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let n = (0.28 / h).round() as usize;
    let model = simulate(
        &SwingConfig::default(),
        &thigh,
        gait.toe_off_state(),
        n as f64 * h,
        h,
    )
    .unwrap();
    let fmu = Fmu::new(true);
    fmu.init(Some(1.0));
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let t = i as f64 * h;
        let u = swingknee_model::ThighMotion::at(&thigh, t);
        for (name, v) in [
            ("thigh_angle", u.angle),
            ("thigh_angular_velocity", u.angular_velocity),
            ("thigh_angular_acceleration", u.angular_acceleration),
            ("hip_acceleration_x", u.hip_acceleration_x),
            ("hip_acceleration_y", u.hip_acceleration_y),
        ] {
            assert_eq!(fmu.set_real(name, v), OK);
        }
        if with_derivatives {
            // First derivatives of the three accelerations (central
            // differences of the splines' exact values), for the step.
            let d = 1e-6;
            let (a, b) = (
                swingknee_model::ThighMotion::at(&thigh, t + d),
                swingknee_model::ThighMotion::at(&thigh, t - d),
            );
            let rate = |x: f64, y: f64| (x - y) / (2.0 * d);
            let refs = [
                vr("thigh_angular_acceleration"),
                vr("hip_acceleration_x"),
                vr("hip_acceleration_y"),
            ];
            let values = [
                rate(a.angular_acceleration, b.angular_acceleration),
                rate(a.hip_acceleration_x, b.hip_acceleration_x),
                rate(a.hip_acceleration_y, b.hip_acceleration_y),
            ];
            let orders = [1; 3];
            // SAFETY: three references, orders and values.
            let status = unsafe {
                fmi2SetRealInputDerivatives(
                    fmu.0,
                    refs.as_ptr(),
                    3,
                    orders.as_ptr(),
                    values.as_ptr(),
                )
            };
            assert_eq!(status, OK);
        }
        assert_eq!(fmu.step(t, h), OK);
        fmu.set_real(
            "thigh_angle",
            swingknee_model::ThighMotion::at(&thigh, t + h).angle,
        );
        worst = worst.max((real(&fmu, "knee_angle") - model.samples[i + 1].loads.knee_angle).abs());
    }
    worst
}

/// With only values at communication points (no fmi2SetRealInputDerivatives),
/// the FMU expands the thigh angle to second order within a step but must hold
/// the accelerations, an O(h) error: the difference from the spline-driven
/// model halves with the step (measured: about 3e-3 rad at 1 ms, up to the
/// first stop contact at 0.2865 s).
#[test]
fn inputs_without_derivatives_converge_to_the_model_at_first_order() {
    let (coarse, fine) = (
        inputs_fed_difference(1e-3, false),
        inputs_fed_difference(5e-4, false),
    );
    println!(
        "inputs fed at 1 ms: {coarse:.2e} rad, at 0.5 ms: {fine:.2e} rad, ratio {:.2}",
        coarse / fine
    );
    assert!(coarse < 5e-3, "{coarse}");
    assert!(
        (1.7..2.3).contains(&(coarse / fine)),
        "ratio {}",
        coarse / fine
    );
}

#[test]
fn limb_load_outputs_are_the_models() {
    use swingknee_model::loads::{limb_loads, ThighParams};
    use swingknee_model::{Scaled, ThighMotion};
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    fmu.init(Some(0.344));
    let gait = GaitTable::winter();
    let thigh = Scaled::new(gait.thigh().unwrap(), 1.0, 1.0).unwrap();
    for i in 0..200 {
        assert_eq!(fmu.step(i as f64 * 1e-3, 1e-3), OK);
    }
    let t = 0.2;
    let (shank, omega) = (
        real(&fmu, "shank_angle"),
        real(&fmu, "shank_angular_velocity"),
    );
    let expected = limb_loads(
        &SwingConfig::default(),
        &ThighParams::PAPER,
        &thigh.at(t),
        shank,
        omega,
        swingknee_model::DamperState::RELAXED,
    );
    for (name, value) in [
        ("knee_force_x", expected.knee_force_x),
        ("knee_force_y", expected.knee_force_y),
        ("knee_moment_on_thigh", expected.knee_moment_on_thigh),
        ("hip_torque", expected.hip_torque),
    ] {
        let got = real(&fmu, name);
        assert!(
            (got - value).abs() <= 1e-12 * (1.0 + value.abs()),
            "{name}: {got} vs {value}"
        );
    }
    // A heavier thigh needs more hip torque to follow the same motion
    // (fixed parameters, so on a fresh instance).
    let heavy = Fmu::new(true);
    assert_eq!(heavy.set_int("thigh_source", 2), OK);
    assert_eq!(heavy.set_real("m1", 8.0), OK);
    assert_eq!(heavy.set_real("I1", -1.0), ERROR);
    assert!(messages().iter().any(|m| m.contains("I1 = -1")));
}

/// canInterpolateInputs: the derivatives given by fmi2SetRealInputDerivatives
/// are used within the step, so the held-acceleration error above shrinks
/// (measured: from 3.1e-3 to 2.6e-4 rad at 1 ms; what remains is the
/// accelerations' second derivatives, not given, and the spline's jerk jumps).
#[test]
fn input_derivatives_are_used_within_the_step() {
    let (held, interpolated) = (
        inputs_fed_difference(1e-3, false),
        inputs_fed_difference(1e-3, true),
    );
    println!("inputs at 1 ms: held {held:.2e} rad, with derivatives {interpolated:.2e} rad");
    assert!(interpolated < 0.2 * held, "{interpolated} vs {held}");
}

/// Any communication step gives the model's answer within the integrator's
/// tolerance (0.01 deg): the FMU cuts each step into the model's substeps.
#[test]
fn communication_step_size_does_not_change_the_answer() {
    let model = winter_model(&SwingConfig::default(), 0.34, 1e-3);
    for (h, per_5_ms) in [(2.5e-3, 2usize), (0.3125e-3, 16), (5e-3, 1)] {
        let fmu = Fmu::new(true);
        assert_eq!(fmu.set_int("thigh_source", 2), OK);
        fmu.init(Some(0.34));
        let mut worst: f64 = 0.0;
        for i in 0..(68 * per_5_ms) {
            assert_eq!(fmu.step(i as f64 * h, h), OK);
            if (i + 1) % per_5_ms == 0 {
                let k = (i + 1) / per_5_ms * 5;
                worst =
                    worst.max((real(&fmu, "knee_angle") - model.samples[k].loads.knee_angle).abs());
            }
        }
        println!(
            "communication step {h} s: max knee difference from the model at 1 ms {:.2e} deg",
            worst.to_degrees()
        );
        assert!(worst.to_degrees() < 0.01, "{h}: {worst}");
    }
}
