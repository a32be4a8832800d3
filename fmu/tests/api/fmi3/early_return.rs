//! FMI 3.0 Co-Simulation's early return at the knee's first full extension.

use std::ffi::CString;

use swingknee_fmu::ffi::OK;
use swingknee_fmu::swingknee::variables::{vr, MODEL};

use super::*;

/// A Co-Simulation instance whose steps may return early.
fn early_returning() -> Fmu3 {
    let (name, token) = (CString::new("early").unwrap(), token(&MODEL));
    // SAFETY: valid strings and callback.
    let c = unsafe { cs(&name, &token, 1, 0, 1, &[]) };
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
