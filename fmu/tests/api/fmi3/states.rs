//! FMU states through FMI 3.0, and GaitSource under its own token.

use std::ptr::null_mut;

use fmi_description::fmi3::TIME;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::{ERROR, OK};
use swingknee_fmu::ffi3::*;
use swingknee_fmu::gaitsource::variables as gait;
use swingknee_fmu::swingknee::variables::vr;

use super::*;

#[test]
fn gait_source_answers_under_its_own_token() {
    let fmu = Fmu3::of(&gait::MODEL, true);
    fmu.init();
    let (s, ..) = fmu.step(0.0, 0.01);
    assert_eq!(s, OK);
    let (s, v) = fmu.get(&[gait::vr("thigh_angle"), TIME]);
    assert_eq!((s, v[1]), (OK, 0.01));
    assert!(v[0].is_finite());
    // Its output derivatives (maxOutputDerivativeOrder 2) are the values of
    // the velocity and acceleration outputs, as through FMI 2.0.
    let angle = gait::vr("thigh_angle");
    let (refs, orders) = ([angle, angle], [1, 2]);
    let mut d = [f64::NAN; 2];
    // SAFETY: a live instance, arrays of the lengths given.
    let s = unsafe {
        fmi3GetOutputDerivatives(fmu.0, refs.as_ptr(), 2, orders.as_ptr(), d.as_mut_ptr(), 2)
    };
    assert_eq!(s, OK);
    let (_, rates) = fmu.get(&[
        gait::vr("thigh_angular_velocity"),
        gait::vr("thigh_angular_acceleration"),
    ]);
    assert_eq!(d.to_vec(), rates);
    // Order 3 is beyond maxOutputDerivativeOrder.
    // SAFETY: as above.
    let s = unsafe { fmi3GetOutputDerivatives(fmu.0, &angle, 1, &3, d.as_mut_ptr(), 1) };
    assert_eq!(s, ERROR);
    last_error("fmi3GetOutputDerivatives");
}

#[test]
fn a_state_serialized_through_fmi3_continues_bit_for_bit() {
    let fmu = Fmu3::new(true);
    fmu.init();
    for k in 0..100 {
        assert_eq!(fmu.step(k as f64 * 1e-3, 1e-3).0, OK);
    }
    let other = Fmu3::new(true);
    let (mut state, mut bytes) = fmu.saved_and_serialized();
    let size = bytes.len();
    assert_eq!(other.deserialize_and_set(&bytes), (OK, OK));
    // SAFETY: a live instance; a buffer of `size` bytes; each state freed by
    // the instance that made it.
    unsafe {
        assert_eq!(fmi3FreeFMUState(fmu.0, &mut state), OK);
        // A buffer of the wrong size is refused.
        let mut again: fmi3FMUState = null_mut();
        assert_eq!(fmi3GetFMUState(fmu.0, &mut again), OK);
        assert_eq!(
            fmi3SerializeFMUState(fmu.0, again, bytes.as_mut_ptr(), size - 1),
            ERROR
        );
        last_error("fmi3SerializeFMUState");
        assert_eq!(fmi3FreeFMUState(fmu.0, &mut again), OK);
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
