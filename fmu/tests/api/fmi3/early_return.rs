//! FMI 3.0 Co-Simulation's early return at the knee's first full extension.

use fmi_description::fmi3::TIME;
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

/// [`early_returning`] with thigh_source `source`, initialised at `start`
/// (s). With 2, Winter's thigh (from 0); with 1, the thigh held at its
/// inputs' start values (vertical, still), the shank released from
/// Winter's toe-off state.
fn early_returning_on(source: i32, start: f64) -> Fmu3 {
    let fmu = early_returning();
    assert_eq!(fmu.set_int(1000 + vr("thigh_source"), source), OK);
    fmu.init_at(start);
    fmu
}

/// The first full extension as an early-returning instance with
/// thigh_source `source` from `start` finds it in steps of `h` (s).
fn early_return_time(source: i32, start: f64, h: f64) -> f64 {
    let fmu = early_returning_on(source, start);
    let mut t = start;
    loop {
        let (s, [_, _, returned], last) = fmu.step(t, h);
        assert_eq!(s, OK);
        if returned {
            return last;
        }
        assert!(t < start + 1.0, "no full extension in a second");
        t = last;
    }
}

/// As [`early_return_time`]'s instance: the step from `start` to `first`,
/// which must run whole, then the next 10 ms step's status, flags and end.
fn step_after(source: i32, start: f64, first: f64) -> (i32, [bool; 3], f64) {
    let fmu = early_returning_on(source, start);
    let (s, flags, last) = fmu.step(start, first - start);
    assert_eq!((s, flags, last), (OK, [false; 3], first), "to {first}");
    fmu.step(first, 0.01)
}

/// An event within a nanosecond (1e-9 max(|t|, 1) s) of a step's start or
/// end is taken as at that point, not as an early return: a step that ends
/// on the event, and one that starts a tenth of the margin before it, run
/// whole (the knee then crosses in the first, or at the start of the second).
#[test]
fn an_event_at_a_step_s_end_or_start_is_no_early_return() {
    let at = early_return_time(2, 0.0, 0.01);
    let after = |first: f64| step_after(2, 0.0, first);
    // Ends on the event: the step runs whole; the next finds no other.
    assert_eq!(after(at), (OK, [false; 3], at + 0.01));
    // Starts 1e-10 s before it: the event counts as at the start.
    assert_eq!(after(at - 1e-10), (OK, [false; 3], at - 1e-10 + 0.01));
    // Starts 1e-6 s before it: an early return at the event.
    let (s, [handling, terminate, returned], last) = after(at - 1e-6);
    assert_eq!((s, handling, terminate, returned), (OK, false, false, true));
    assert!((last - at).abs() < 1e-9, "{last} vs {at}");
}

/// Past 1 s the margin grows with the time, 1e-9 |t|: from a start at
/// 1e5 s (the thigh held, so the swing does not depend on the clock), a
/// step that starts a third of the margin (33 us) before the event runs
/// whole and one that starts three margins before it returns at it. (The
/// event's time comes from one step from the start, as each case's first
/// step does: where the integrator finds the event depends, within its
/// tolerance, on the steps that led there.)
#[test]
fn past_a_second_the_margin_grows_with_the_time() {
    let start = 1e5;
    let at = early_return_time(1, start, 1.0);
    let margin = 1e-9 * at;
    let first = at - margin / 3.0;
    assert_eq!(step_after(1, start, first), (OK, [false; 3], first + 0.01));
    let (s, [_, _, returned], last) = step_after(1, start, at - 3.0 * margin);
    assert_eq!((s, returned), (OK, true));
    assert!((last - at).abs() < margin / 10.0, "{last} vs {at}");
}

/// A Co-Simulation instance with Event Mode and early return, on Winter's
/// thigh, initialised (so in Event Mode).
fn with_event_mode() -> Fmu3 {
    let (name, token) = (CString::new("events").unwrap(), token(&MODEL));
    // SAFETY: valid strings.
    let fmu = Fmu3(unsafe { cs(&name, &token, 1, 1, 1, &[]) });
    assert!(!fmu.0.is_null());
    assert_eq!(fmu.set_int(1000 + vr("thigh_source"), 2), OK);
    fmu.init();
    fmu
}

/// fmi3UpdateDiscreteStates' status and its five flags.
fn update(fmu: &Fmu3) -> (i32, [bool; 5]) {
    let mut f = [true; 5];
    let mut next = f64::NAN;
    let [a, b, c, d, e] = &mut f;
    // SAFETY: a live instance, valid out-pointers.
    let s = unsafe { fmi3UpdateDiscreteStates(fmu.0, a, b, c, d, e, &mut next) };
    (s, f)
}

#[test]
fn with_event_mode_the_importer_reads_the_impact_in_event_mode_and_steps_on() {
    // Event Mode after initialisation: no step before fmi3EnterStepMode.
    let fmu = with_event_mode();
    assert_eq!(fmu.step(0.0, 0.01).0, ERROR);
    last_error("fmi3DoStep");
    let fmu = with_event_mode();
    assert_eq!(update(&fmu), (OK, [false; 5]));
    // SAFETY: a live instance.
    unsafe { assert_eq!(fmi3EnterStepMode(fmu.0), OK) };
    let (mut t, mut events) = (0.0, Vec::new());
    while t < 0.344 - 1e-12 {
        let h = (0.01f64).min(0.344 - t);
        let (s, [handling, terminate, early], last) = fmu.step(t, h);
        assert_eq!((s, terminate), (OK, false));
        assert_eq!(handling, early, "an early return asks for Event Mode");
        if handling {
            // SAFETY: a live instance.
            unsafe { assert_eq!(fmi3EnterEventMode(fmu.0), OK) };
            events.push(fmu.get(&[vr("knee_angle"), vr("stop_force"), TIME]).1);
            assert_eq!(update(&fmu), (OK, [false; 5]));
            // SAFETY: a live instance.
            unsafe { assert_eq!(fmi3EnterStepMode(fmu.0), OK) };
        }
        t = last;
    }
    assert_eq!(events.len(), 1, "one event: the first full extension");
    let model = crate::common::winter_model(&swingknee_model::SwingConfig::default(), 0.344, 1e-3);
    let contact = model.events.full_extension.unwrap().t;
    let [knee, stop_force, at] = events[0][..] else {
        unreachable!("three values read")
    };
    println!("Event Mode at {at:.9} s: knee angle {knee:.2e} rad, stop force {stop_force:.3e} N");
    assert_eq!(at, contact);
    assert!(knee.abs() < 1e-6 && stop_force > 0.0);
    // The swing goes on as without Event Mode: the knee at 0.344 s agrees
    // with a plain run's on the 10 ms grid to the tolerance's scale.
    let plain = Fmu3::new(true);
    assert_eq!(plain.set_int(1000 + vr("thigh_source"), 2), OK);
    plain.init();
    for k in 0..34 {
        assert_eq!(plain.step(k as f64 * 0.01, 0.01).0, OK);
    }
    assert_eq!(plain.step(0.34, 0.344 - 0.34).0, OK);
    let (a, b) = (
        fmu.get(&[vr("knee_angle")]).1[0],
        plain.get(&[vr("knee_angle")]).1[0],
    );
    println!(
        "knee angle at 0.344 s: {a} with Event Mode, {b} without ({:.1e} rad)",
        (a - b).abs()
    );
    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    // Event Mode functions on an instance without it are refused.
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi3EnterEventMode(plain.0), ERROR);
        assert!(last_error("fmi3EnterEventMode").contains("eventModeUsed"));
    }
}

#[test]
fn a_state_saved_in_event_mode_restores_only_where_event_mode_is_used() {
    // To the first full extension, then into Event Mode.
    let fmu = with_event_mode();
    assert_eq!(update(&fmu), (OK, [false; 5]));
    // SAFETY: a live instance.
    unsafe { assert_eq!(fmi3EnterStepMode(fmu.0), OK) };
    let mut t = 0.0;
    loop {
        assert!(t < 1.0, "no full extension in a second");
        let (s, [handling, ..], last) = fmu.step(t, 0.01);
        assert_eq!(s, OK);
        t = last;
        if handling {
            break;
        }
    }
    // SAFETY: a live instance.
    unsafe { assert_eq!(fmi3EnterEventMode(fmu.0), OK) };
    let (mut state, bytes) = fmu.saved_and_serialized();
    // Into another instance with Event Mode: it is at the impact, in Event
    // Mode, and goes on as the original, bit for bit.
    let copy = with_event_mode();
    assert_eq!(copy.deserialize_and_set(&bytes), (OK, OK));
    for f in [&fmu, &copy] {
        assert_eq!(update(f), (OK, [false; 5]));
        // SAFETY: a live instance.
        unsafe { assert_eq!(fmi3EnterStepMode(f.0), OK) };
    }
    for k in 0..5 {
        let at = t + k as f64 * 1e-3;
        assert_eq!(fmu.step(at, 1e-3).0, OK);
        assert_eq!(copy.step(at, 1e-3).0, OK);
        let (a, b) = (
            fmu.get(&[vr("knee_angle"), TIME]).1,
            copy.get(&[vr("knee_angle"), TIME]).1,
        );
        assert_eq!(a, b, "step {k} after the impact");
    }
    // An FMI 3.0 instance without Event Mode refuses it, serialized or not.
    let plain = Fmu3::new(true);
    plain.init();
    assert_eq!(plain.deserialize_and_set(&bytes).0, ERROR);
    assert!(last_error("fmi3DeserializeFMUState").contains("eventModeUsed false"));
    // SAFETY: a live instance; `state` is `fmu`'s, freed by it.
    unsafe {
        assert_eq!(fmi3SetFMUState(plain.0, state), ERROR);
        assert!(last_error("fmi3SetFMUState").contains("Event Mode"));
        assert_eq!(fmi3FreeFMUState(fmu.0, &mut state), OK);
    }
    // So does an FMI 2.0 instance (the same model, the same bytes).
    let fmi2 = crate::common::Fmu::new(true);
    // SAFETY: a live instance; `bytes` readable.
    unsafe {
        let mut state: swingknee_fmu::ffi::fmi2FMUstate = std::ptr::null_mut();
        let s = fmi2DeSerializeFMUstate(fmi2.0, bytes.as_ptr().cast(), bytes.len(), &mut state);
        assert_eq!(s, ERROR);
    }
}

/// (time, canReturnEarly, intermediateStepFinished) of an intermediate update.
type Update = (f64, bool, bool);

thread_local! {
    /// Every intermediate update on this thread, and whether to ask for an
    /// early return.
    static UPDATES: std::cell::RefCell<(Vec<Update>, bool)> =
        const { std::cell::RefCell::new((Vec::new(), false)) };
}

unsafe extern "C" fn intermediate_update(
    _env: fmi3InstanceEnvironment,
    time: f64,
    set_requested: bool,
    get_allowed: bool,
    step_finished: bool,
    can_return_early: bool,
    early_return_requested: *mut bool,
    early_return_time: *mut f64,
) {
    assert!(!set_requested && !get_allowed, "no intermediate variables");
    UPDATES.with(|u| {
        let mut u = u.borrow_mut();
        u.0.push((time, can_return_early, step_finished));
        // SAFETY: the FMU passes valid out-pointers.
        unsafe {
            *early_return_requested = u.1;
            *early_return_time = time;
        }
    });
}

/// Winter's swing at 10 ms with an intermediateUpdate callback that asks for
/// an early return or not: the updates made, and the early returns' times.
fn run_with_updates(early_return_allowed: u8, ask: bool) -> (Vec<Update>, Vec<f64>) {
    UPDATES.with(|u| *u.borrow_mut() = (Vec::new(), ask));
    let (name, token) = (CString::new("updates").unwrap(), token(&MODEL));
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            1,
            0,
            early_return_allowed,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(record),
            Some(intermediate_update),
        )
    };
    assert!(!c.is_null());
    let fmu = Fmu3(c);
    assert_eq!(fmu.set_int(1000 + vr("thigh_source"), 2), OK);
    fmu.init();
    let (mut t, mut early) = (0.0, Vec::new());
    while t < 0.344 - 1e-12 {
        let h = (0.01f64).min(0.344 - t);
        let (s, [_, _, returned], last) = fmu.step(t, h);
        assert_eq!(s, OK);
        if returned {
            early.push(last);
        }
        t = last;
    }
    (UPDATES.with(|u| u.borrow().0.clone()), early)
}

#[test]
fn the_intermediate_update_reports_the_contact_and_the_importer_decides() {
    let model = crate::common::winter_model(&swingknee_model::SwingConfig::default(), 0.344, 1e-3);
    let contact = model.events.full_extension.unwrap().t;
    // Reported once, at the contact, an internal step finished there.
    for (allowed, ask) in [(1, true), (1, false), (0, true)] {
        let (updates, early) = run_with_updates(allowed, ask);
        assert_eq!(
            updates,
            [(contact, allowed == 1, true)],
            "allowed {allowed}, ask {ask}"
        );
        // The step ends there only when early return is allowed and asked for.
        let expected: &[f64] = if allowed == 1 && ask { &[contact] } else { &[] };
        assert_eq!(early, expected, "allowed {allowed}, ask {ask}");
    }
}

/// GaitSource and SwingController have no events a step could stop at: with
/// early return allowed, every step runs to its end, also steps across
/// t = -1, 0 and 1 s from a negative start time (the layer keeps only an
/// event strictly inside the step, so a model that named one of those
/// instants would end the step there).
#[test]
fn models_without_events_never_return_early() {
    use swingknee_fmu::{gaitsource, swingcontroller};
    for spec in [
        &gaitsource::variables::MODEL,
        &swingcontroller::variables::MODEL,
    ] {
        let (name, token) = (CString::new("eventless").unwrap(), token(spec));
        // SAFETY: valid strings and callback.
        let c = unsafe { cs(&name, &token, 1, 0, 1, &[]) };
        assert!(!c.is_null(), "{}: {:?}", spec.model_name, messages());
        let fmu = Fmu3(c);
        let start = -1.55;
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!(fmi3ExitInitializationMode(c), OK, "{:?}", messages());
        }
        let mut t = start;
        for _ in 0..10 {
            let (status, [handling, terminate, returned], last) = fmu.step(t, 0.3);
            assert_eq!(
                status,
                OK,
                "{} at t = {t}: {:?}",
                spec.model_name,
                messages()
            );
            assert!(
                !handling && !terminate && !returned,
                "{} at t = {t}",
                spec.model_name
            );
            assert_eq!(last, t + 0.3, "{}", spec.model_name);
            t += 0.3;
        }
        assert!(t > 1.2, "the steps passed t = 1 s");
    }
}
