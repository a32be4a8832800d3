//! Model Exchange through the C API, as an importer calls it: the
//! derivatives are the Co-Simulation model's right-hand side (an RK4
//! importer on the same grid reproduces the CS swing), the Jacobian matches
//! central differences of the derivatives and outputs the FMU gives, the
//! stop's phase changes only at events, a knee resting on the stop raises no
//! more events, and what ME cannot do is refused with one clear message.

use crate::common;

use common::me::{Me, NX};
use common::*;
use proptest::prelude::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_fmu::swingknee::variables::vr;
use swingknee_model::{simulate, GaitTable, SwingConfig};

/// Before the first full extension an RK4 importer on the CS grid (the
/// default 0.5 ms substep) reproduces the Co-Simulation swing under fixed
/// RK4 (integrator = 2) and the model
/// run in-process: the derivatives are the model's right-hand side,
/// evaluated at the times and states the importer sets.
#[test]
fn an_rk4_importer_on_the_cs_grid_reproduces_the_cs_swing() {
    let cs = Fmu::new(true);
    assert_eq!(cs.set_int("thigh_source", 2), OK);
    assert_eq!(cs.set_int("integrator", 2), OK);
    cs.init(None);
    let gait = GaitTable::winter();
    let model = simulate(
        &SwingConfig {
            integrator: swingknee_model::Integrator::FixedRk4,
            ..SwingConfig::default()
        },
        &gait.thigh().unwrap(),
        gait.toe_off_state(),
        0.4,
        1e-3,
    )
    .unwrap();
    let me = Me::start(|f| assert_eq!(f.set_int("thigh_source", 2), OK));
    let (h, mut worst, mut steps) = (5e-4, 0.0f64, 0);
    let mut worst_model = 0.0f64;
    for k in 0..400 {
        let t = k as f64 * 1e-3;
        let first = me.rk4(t, h);
        let crossed = me.rk4(t + h, h) || first;
        assert_eq!(cs.step(t, 1e-3), OK);
        // The step that crossed the stop unlocated asks for an event.
        assert_eq!(crossed, me.indicator() <= 0.0);
        if crossed {
            break;
        }
        let knee = me.0.get_real("knee_angle").1;
        worst = worst.max((knee - cs.get_real("knee_angle").1).abs());
        worst_model = worst_model.max((knee - model.samples[k + 1].loads.knee_angle).abs());
        steps += 1;
    }
    println!("RK4 importer at 0.5 ms, {steps} ms to full extension: max |knee_angle difference| = {worst:e} rad from CS, {worst_model:e} rad from the model in-process");
    assert!(steps > 250, "full extension after only {steps} ms");
    assert!(worst <= 1e-12, "ME and CS differ by {worst} rad");
    assert!(
        worst_model <= 1e-12,
        "ME and the model differ by {worst_model} rad"
    );
}

/// The stop's phase is held between events: stepping the states into the
/// stop changes nothing until the event, after which the pad pushes.
#[test]
fn the_stop_acts_from_the_event_on() {
    let me = Me::start(|f| {
        assert_eq!(f.set_real("thigh_angle", 0.1), OK);
        assert_eq!(f.set_real("shank_angle_start", 0.05), OK);
        assert_eq!(f.set_real("shank_angular_velocity_start", 3.0), OK);
    });
    assert!(me.indicator() > 0.0);
    let free = me.derivatives();
    // 1 mrad past full extension, still in the free phase.
    me.set_shank(0.101, 3.0);
    assert!(me.indicator() < 0.0);
    assert_eq!(me.0.get_real("stop_force").1, 0.0);
    let before = me.derivatives();
    me.event();
    let pushed = me.0.get_real("stop_force").1;
    let after = me.derivatives();
    assert!(pushed > 0.0, "no pad force after the event");
    // The jump in the shank's acceleration is the pad's torque over I_K.
    assert!(after[1] < before[1] - 1.0, "{before:?} -> {after:?}");
    assert!((free[1] - before[1]).abs() < 0.1 * (before[1] - after[1]).abs());
}

/// The full extension is logged under logEvents in ME as in CS, at the
/// same time and shank velocity to the resolution of the importer's steps.
#[test]
fn full_extension_is_logged_in_both_interfaces() {
    let on = |fmu: &Fmu| {
        let category = c"logEvents".as_ptr();
        // SAFETY: one category name.
        assert_eq!(unsafe { fmi2SetDebugLogging(fmu.0, 1, 1, &category) }, OK);
    };
    let extension = |from: usize| -> (f64, f64) {
        let log = log_since(from);
        let m = log
            .iter()
            .find_map(|(_, m)| m.strip_prefix("full extension at t = "))
            .unwrap_or_else(|| panic!("no full extension logged: {log:?}"));
        let (t, rest) = m.split_once(" s, shank angular velocity ").unwrap();
        (
            t.parse().unwrap(),
            rest.trim_end_matches(" rad/s").parse().unwrap(),
        )
    };
    let cs = Fmu::new(true);
    on(&cs);
    assert_eq!(cs.set_int("thigh_source", 2), OK);
    cs.init(None);
    let from = log_len();
    for k in 0..300 {
        assert_eq!(cs.step(k as f64 * 1e-3, 1e-3), OK);
    }
    let (t_cs, v_cs) = extension(from);
    let said = |from: usize| {
        log_since(from)
            .iter()
            .filter(|(_, m)| m.starts_with("full extension at t = "))
            .count()
    };
    assert_eq!(said(from), 1, "said once, at the step that reaches it");
    let me = Me::start(|f| {
        on(f);
        assert_eq!(f.set_int("thigh_source", 2), OK);
    });
    let from = log_len();
    let h = 5e-4;
    for k in 0..600 {
        if me.rk4(k as f64 * h, h) {
            me.event();
            break;
        }
    }
    let (t_me, v_me) = extension(from);
    println!("full extension: CS t = {t_cs} s, {v_cs} rad/s; ME t = {t_me} s, {v_me} rad/s");
    assert!(
        (t_me - t_cs).abs() < 1e-4 && (v_me - v_cs).abs() < 0.05,
        "{t_me} {v_me} vs {t_cs} {v_cs}"
    );
}

/// An importer may go to Event Mode at the crossing with no completed
/// integrator step there: fmi2NewDiscreteStates accepts the point, and the
/// full extension is logged there, once.
#[test]
fn an_event_iteration_alone_logs_the_full_extension() {
    let me = Me::start(|f| {
        let category = c"logEvents".as_ptr();
        // SAFETY: one category name.
        assert_eq!(unsafe { fmi2SetDebugLogging(f.0, 1, 1, &category) }, OK);
        assert_eq!(f.set_int("thigh_source", 2), OK);
    });
    // Just past Winter's full extension, the knee 0.01 rad beyond it.
    me.set_time(0.29);
    let thigh = me.0.get_real("knee_angle").1 + me.0.get_real("shank_angle").1;
    me.set_shank(thigh + 0.01, -3.0);
    let from = log_len();
    me.event();
    let notes: Vec<String> = log_since(from)
        .into_iter()
        .map(|(_, m)| m)
        .filter(|m| m.starts_with("full extension at t = "))
        .collect();
    assert_eq!(notes.len(), 1, "{notes:?}");
}

/// A knee that starts inside the stop starts in contact: the pad pushes
/// from fmi2ExitInitializationMode on, before the first event iteration.
#[test]
fn a_knee_starting_inside_the_stop_starts_in_contact() {
    let fmu = Fmu::exchange(true);
    assert_eq!(fmu.set_real("thigh_angle", 0.2), OK);
    assert_eq!(fmu.set_real("shank_angle_start", 0.25), OK);
    assert_eq!(fmu.set_real("shank_angular_velocity_start", 0.0), OK);
    fmu.init(None);
    // In Event Mode, before fmi2NewDiscreteStates: theta_k = -0.05 rad, so
    // the pad pushes k r_b theta_k: 2e6 N/m x 0.05 m x 0.05 rad.
    let force = fmu.get_real("stop_force").1;
    assert!((force - 2e6 * 0.05 * 0.05).abs() < 1e-6 * force, "{force}");
}

/// An importer that ignores the event indicator (forward Euler, no root
/// finding) is asked for a step event by fmi2CompletedIntegratorStep at
/// the step that carries the knee past full extension, and the pad pushes
/// from that event on: the knee does not pass through the stop.
#[test]
fn an_importer_that_ignores_the_indicator_gets_a_step_event() {
    let me = Me::start(|f| assert_eq!(f.set_int("thigh_source", 2), OK));
    let h = 1e-4;
    let mut events = Vec::new();
    let mut deepest = 0.0f64;
    for k in 0..3500 {
        let t = k as f64 * h;
        let (x, dx) = (me.states(), me.derivatives());
        me.set_time(t + h);
        me.set_states(std::array::from_fn(|i| x[i] + h * dx[i]));
        if me.completed() {
            events.push(t + h);
            me.event();
        }
        deepest = deepest.min(me.indicator());
    }
    // Co-Simulation's deepest knee angle over the same swing.
    let cs = Fmu::new(true);
    assert_eq!(cs.set_int("thigh_source", 2), OK);
    cs.init(None);
    let cs_deepest = (0..350)
        .map(|k| {
            assert_eq!(cs.step(k as f64 * 1e-3, 1e-3), OK);
            cs.get_real("knee_angle").1
        })
        .fold(0.0f64, f64::min);
    println!("forward Euler at 0.1 ms, no indicator handling: step events at {events:?} s, deepest knee angle {deepest:e} rad (CS {cs_deepest:e} rad)");
    assert!(
        !events.is_empty() && events[0] > 0.28 && events[0] < 0.29,
        "{events:?}"
    );
    // The pad stops the knee as in Co-Simulation, not unopposed.
    assert!(
        (deepest - cs_deepest).abs() < 0.2 * cs_deepest.abs(),
        "{deepest} vs {cs_deepest}"
    );
}

/// A knee resting on the stop: an event-locating importer (RK4 at 1 ms,
/// bisection on the indicator's sign change, an event iteration at each
/// root) sees the contact and the bounces, then no event for the rest of
/// the run, and the knee at rest inside the pad.
#[test]
fn a_knee_resting_on_the_stop_raises_no_more_events() {
    let me = Me::start(|f| {
        assert_eq!(f.set_real("thigh_angle", -0.3), OK);
        assert_eq!(f.set_real("shank_angle_start", -0.6), OK);
        assert_eq!(f.set_real("shank_angular_velocity_start", 0.0), OK);
    });
    let (h, end) = (1e-3, 3.0);
    let mut t = 0.0;
    let mut events = Vec::new();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    while t < end {
        let z0 = me.indicator();
        // SAFETY: live instance, state freed below.
        unsafe { assert_eq!(fmi2GetFMUstate(me.c(), &mut state), OK) };
        me.rk4(t, h);
        if (z0 > 0.0) != (me.indicator() > 0.0) {
            // Bisect the step length to the crossing.
            let (mut lo, mut hi) = (0.0, h);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                // SAFETY: the state saved above.
                unsafe { assert_eq!(fmi2SetFMUstate(me.c(), state), OK) };
                me.rk4(t, mid);
                if (me.indicator() > 0.0) == (z0 > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            // SAFETY: as above.
            unsafe { assert_eq!(fmi2SetFMUstate(me.c(), state), OK) };
            me.rk4(t, hi);
            me.event();
            t += hi;
            events.push(t);
        } else {
            t += h;
        }
        // SAFETY: the state saved above, freed once.
        unsafe { assert_eq!(fmi2FreeFMUstate(me.c(), &mut state), OK) };
    }
    println!("resting on the stop: events at {events:?} s");
    // Contact, one bounce off the pad and back, then rest.
    assert_eq!(events.len(), 3, "events at {events:?}");
    assert!(*events.last().unwrap() < 1.0, "events at {events:?}");
    let x = me.states();
    assert!(
        me.indicator() < 0.0 && x[1].abs() < 1e-6,
        "not at rest: {x:?}"
    );
    assert!(me.0.get_real("stop_force").1 > 0.0);
}

/// Inputs and states of the Jacobian's knowns, in the order used here.
const KNOWNS: [&str; 7] = [
    "shank_angle",
    "shank_angular_velocity",
    "thigh_angle",
    "thigh_angular_velocity",
    "thigh_angular_acceleration",
    "hip_acceleration_x",
    "hip_acceleration_y",
];
/// The unknowns checked: both derivatives and every output.
const UNKNOWNS: [&str; 14] = [
    "der(shank_angle)",
    "der(shank_angular_velocity)",
    "knee_angle",
    "shank_angle",
    "shank_angular_velocity",
    "damper_length",
    "damper_velocity",
    "damper_force",
    "knee_torque",
    "stop_force",
    "knee_force_x",
    "knee_force_y",
    "knee_moment_on_thigh",
    "hip_torque",
];

/// The unknowns at the point `p` (the knowns' values), in the held phase.
fn unknowns_at(me: &Me, p: &[f64; 7]) -> [f64; 14] {
    me.set_shank(p[0], p[1]);
    for (name, v) in KNOWNS[2..].iter().zip(&p[2..]) {
        assert_eq!(me.0.set_real(name, *v), OK);
    }
    let dx = me.derivatives();
    let mut out = [0.0; 14];
    out[..2].copy_from_slice(&dx[..2]);
    for (slot, name) in out[2..].iter_mut().zip(&UNKNOWNS[2..]) {
        *slot = me.0.get_real(name).1;
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(150), ..ProptestConfig::default() })]

    /// Every column of the Jacobian (unit seeds) against central
    /// differences of what the FMU gives, in free flight and inside the
    /// stop (the phase set by an event there), away from the pad's release
    /// and the friction's curvature.
    #[test]
    fn the_jacobian_matches_central_differences(
        shank in -1.2f64..0.4,
        shank_velocity in -8.0f64..8.0,
        knee in -0.02f64..1.0,
        thigh_velocity in -5.0f64..5.0,
        alpha in -40.0f64..40.0,
        ax in -6.0f64..6.0,
        ay in -6.0f64..6.0,
    ) {
        let p = [shank, shank_velocity, shank + knee, thigh_velocity, alpha, ax, ay];
        let rate = thigh_velocity - shank_velocity;
        // The pad's push k delta + c delta' (default stop) away from 0, the
        // damper's velocity away from the friction's tanh.
        let push = 2.0e6 * -knee + 1.5e4 * -rate;
        prop_assume!(knee > 0.0 || push.abs() > 50.0);
        prop_assume!(rate.abs() > 0.05);
        let me = Me::start(|_| {});
        unknowns_at(&me, &p);
        me.event();
        for j in 0..7 {
            let mut seed = [0.0; 7];
            seed[j] = 1.0;
            let analytic = me.jacobian_times(&UNKNOWNS, &KNOWNS, &seed);
            let step = 1e-6 * p[j].abs().max(1.0);
            let (mut up, mut down) = (p, p);
            up[j] += step;
            down[j] -= step;
            let (fu, fd) = (unknowns_at(&me, &up), unknowns_at(&me, &down));
            unknowns_at(&me, &p);
            for i in 0..UNKNOWNS.len() {
                let difference = (fu[i] - fd[i]) / (2.0 * step);
                let scale = difference.abs().max(analytic[i].abs()).max(1.0);
                prop_assert!(
                    (analytic[i] - difference).abs() <= 2e-5 * scale,
                    "d {} / d {}: {} vs difference {} at {:?}",
                    UNKNOWNS[i], KNOWNS[j], analytic[i], difference, p
                );
            }
        }
    }
}

/// The Co-Simulation interface answers too: between steps the outputs'
/// partials with respect to the inputs.
#[test]
fn co_simulation_gives_the_outputs_partials_in_the_inputs() {
    let cs = Fmu::new(true);
    cs.init(None);
    assert_eq!(cs.step(0.0, 1e-3), OK);
    let at = |theta: f64| {
        assert_eq!(cs.set_real("thigh_angle", theta), OK);
        cs.get_real("knee_torque").1
    };
    let theta = cs.get_real("thigh_angle").1;
    let difference = (at(theta + 1e-6) - at(theta - 1e-6)) / 2e-6;
    at(theta);
    let (u, k) = ([vr("knee_torque")], [vr("thigh_angle")]);
    let mut out = f64::NAN;
    // SAFETY: one unknown, one known.
    let s =
        unsafe { fmi2GetDirectionalDerivative(cs.0, u.as_ptr(), 1, k.as_ptr(), 1, &1.0, &mut out) };
    assert_eq!(s, OK);
    assert!(
        (out - difference).abs() <= 1e-5 * difference.abs().max(1.0),
        "{out} vs {difference}"
    );
}

/// With the thigh's velocity and acceleration estimated from past angles
/// (CS, thigh_derivatives = 2), thigh_angle moves them too: the partials
/// follow the estimator, against central differences of the outputs.
#[test]
fn estimated_thigh_derivatives_enter_the_partials() {
    let cs = Fmu::new(true);
    assert_eq!(cs.set_int("thigh_derivatives", 2), OK);
    cs.init(None);
    for k in 0..3 {
        assert_eq!(cs.set_real("thigh_angle", -0.1 + 0.004 * k as f64), OK);
        assert_eq!(cs.step(k as f64 * 1e-3, 1e-3), OK);
    }
    let theta = cs.get_real("thigh_angle").1;
    for output in ["knee_torque", "hip_torque", "damper_velocity"] {
        let at = |v: f64| {
            assert_eq!(cs.set_real("thigh_angle", v), OK);
            cs.get_real(output).1
        };
        let difference = (at(theta + 1e-7) - at(theta - 1e-7)) / 2e-7;
        at(theta);
        let (u, k) = ([vr(output)], [vr("thigh_angle")]);
        let mut out = f64::NAN;
        // SAFETY: one unknown, one known.
        let s = unsafe {
            fmi2GetDirectionalDerivative(cs.0, u.as_ptr(), 1, k.as_ptr(), 1, &1.0, &mut out)
        };
        assert_eq!(s, OK);
        assert!(
            (out - difference).abs() <= 1e-5 * difference.abs().max(1.0),
            "{output}: {out} vs {difference}"
        );
    }
}

/// Estimating the thigh's derivatives from past angles is refused in ME at
/// the end of initialization, with the fix in the message; CS accepts it.
#[test]
fn estimated_thigh_derivatives_are_refused_in_model_exchange() {
    let me = Fmu::exchange(true);
    assert_eq!(me.set_int("thigh_derivatives", 2), OK);
    log_clear();
    // SAFETY: live instance.
    let s = unsafe {
        fmi2SetupExperiment(me.0, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(me.0);
        fmi2ExitInitializationMode(me.0)
    };
    assert_eq!(s, ERROR);
    let log = log_since(0);
    assert!(
        log.iter().any(|(_, m)| m.contains("thigh_derivatives = 2")
            && m.contains("Model Exchange")
            && m.contains("set thigh_derivatives = 1")),
        "{log:?}"
    );
    let cs = Fmu::new(true);
    assert_eq!(cs.set_int("thigh_derivatives", 2), OK);
    cs.init(None);
}

/// The two interfaces' functions do not mix, even in the states their
/// machines share, and FMU states do not cross between them.
#[test]
fn the_interfaces_do_not_mix() {
    let cs = Fmu::new(true);
    let me = Fmu::exchange(true);
    log_clear();
    let mut x = [0.0; NX];
    // SAFETY: live instances, valid pointers.
    unsafe {
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(cs.0, x.as_mut_ptr(), NX),
            ERROR
        );
        let (k, order, v) = (vr("thigh_angle"), 1, 0.0);
        assert_eq!(fmi2SetRealInputDerivatives(me.0, &k, 1, &order, &v), ERROR);
    }
    let log = log_since(0);
    assert!(
        log[0].1.contains(
            "a Model Exchange function, but this instance was instantiated for Co-Simulation"
        ),
        "{log:?}"
    );
    assert!(log[1].1.contains("a Co-Simulation function"), "{log:?}");
    // A CS state into an ME instance.
    let (cs, me) = (Fmu::new(true), Fmu::exchange(true));
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    log_clear();
    // SAFETY: live instances; the state is freed by its owner.
    unsafe {
        assert_eq!(fmi2GetFMUstate(cs.0, &mut state), OK);
        assert_eq!(fmi2SetFMUstate(me.0, state), ERROR);
        assert_eq!(fmi2FreeFMUstate(cs.0, &mut state), OK);
    }
    assert!(log_since(0)[0]
        .1
        .contains("saved by a Co-Simulation instance"));
}

/// Wrong vector lengths and non-finite states are errors that name the
/// problem; the instance keeps its states.
#[test]
fn bad_vectors_are_refused_and_change_nothing() {
    let (short, nan) = (Me::start(|_| {}), Me::start(|_| {}));
    let before = nan.states();
    log_clear();
    let bad = [f64::NAN, 0.0, 0.0, 0.0];
    let mut three = [0.0; 3];
    // SAFETY: pointers valid for the lengths given.
    unsafe {
        assert_eq!(fmi2GetDerivatives(short.c(), three.as_mut_ptr(), 3), ERROR);
        assert_eq!(fmi2SetContinuousStates(nan.c(), bad.as_ptr(), NX), ERROR);
    }
    let log = log_since(0);
    assert!(log[0].1.contains("nx = 3, but the model has 4"), "{log:?}");
    assert!(
        log[1].1.contains("x[0] (shank_angle) = NaN is not finite"),
        "{log:?}"
    );
    assert_eq!(nan.states(), before);
}

/// A saved ME state, serialized and read back into another ME instance,
/// continues with the same derivatives.
#[test]
fn a_serialized_exchange_state_continues_alike() {
    let me = Me::start(|f| assert_eq!(f.set_int("thigh_source", 2), OK));
    for k in 0..100 {
        me.rk4(k as f64 * 1e-3, 1e-3);
    }
    let other = Fmu::exchange(true);
    let bytes = me.0.serialize_state();
    let size = bytes.len();
    // SAFETY: live instance, a buffer of `size` bytes, the state freed once.
    unsafe {
        let mut copy: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(other.0, bytes.as_ptr(), size, &mut copy),
            OK
        );
        assert_eq!(fmi2SetFMUstate(other.0, copy), OK);
        assert_eq!(fmi2FreeFMUstate(other.0, &mut copy), OK);
    }
    let other = Me(other);
    assert_eq!(other.states(), me.states());
    assert_eq!(other.derivatives(), me.derivatives());
    me.rk4(0.1, 1e-3);
    other.rk4(0.1, 1e-3);
    assert_eq!(other.states(), me.states());
}
