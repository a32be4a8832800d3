//! FMI 3.0 against the FMI 2.0 functions of the same binary: values, derivatives,
//! indicators and the Jacobian equal; every type's values under its offset reference.

use std::ffi::CStr;
use std::ptr::null;

use fmi_description::fmi3::TIME;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::OK;
use swingknee_fmu::ffi3::*;
use swingknee_fmu::swingknee::variables::{vr, MODEL};

use super::*;
use crate::common::Fmu;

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
            let x = [-0.8 + t, -2.0 + t, 0.0, 0.0];
            assert_eq!(fmi3SetContinuousStates(fmu3.0, x.as_ptr(), 4), OK);
            assert_eq!(fmi2SetContinuousStates(fmu2.0, x.as_ptr(), 4), OK);
            let (mut d3, mut d2, mut z3, mut z2) = ([0.0; 4], [1.0; 4], [0.0], [1.0]);
            assert_eq!(
                fmi3GetContinuousStateDerivatives(fmu3.0, d3.as_mut_ptr(), 4),
                OK
            );
            assert_eq!(fmi2GetDerivatives(fmu2.0, d2.as_mut_ptr(), 4), OK);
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
        // FMI 3.0 reads start values in Instantiated already.
        let (s, c_o) = fmu.get(&[vr("c_o")]);
        assert_eq!((s, c_o[0]), (OK, swingknee_model::MrDamper::TABLE_2.c_o));
        assert_eq!(fmi3EnterInitializationMode(fmu.0, 0, 0.0, 0.0, 0, 0.0), OK);
        // Int32: integrator (table 4) is 1004.
        assert_eq!(fmu.set_int(1004, 2), OK);
        let mut i = 0;
        assert_eq!(fmi3GetInt32(fmu.0, &1004, 1, &mut i, 1), OK);
        assert_eq!(i, 2);
        // Boolean: stop_enabled is 2000; any nonzero byte is true.
        assert_eq!(fmi3SetBoolean(fmu.0, &2000, 1, &7u8, 1), OK);
        // Read back as the byte 1 or 0, whatever the buffer held.
        let mut b = 0xAAu8;
        assert_eq!(fmi3GetBoolean(fmu.0, &2000, 1, &mut b, 1), OK);
        assert_eq!(b, 1);
        assert_eq!(fmi3SetBoolean(fmu.0, &2000, 1, &0u8, 1), OK);
        assert_eq!(fmi3GetBoolean(fmu.0, &2000, 1, &mut b, 1), OK);
        assert_eq!(b, 0);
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
