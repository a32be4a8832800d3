//! The adaptive integrator at the extension stop: the step into the stop ends
//! at the crossing, a graze changes the phase at a step's end, and no damper
//! of the fits' ranges (a grazing one included) makes the steps collapse.

use super::tests::{fixed, run_on, winter, KnotEvery};
use super::{Continuation, Run};
use crate::simulate::simulate_with_work;
use crate::{Damper, MrDamper, SwingConfig, ThighMotion, Work};

/// A grazing contact (a hydraulic spring holding the knee near full
/// extension, found by the study's fit): the knee touches the stop and
/// leaves it within the crossing's rounding. Redoing each step to a new
/// crossing once made ever shorter steps (10^7 in one communication step);
/// now the swing takes a few hundred steps, the same as its neighbours.
#[test]
fn a_grazing_contact_costs_no_more_than_a_swing() {
    let config = SwingConfig {
        damper: Damper::Hydraulic(crate::HydraulicDamper {
            k: 3244.4311854038233,
            l_o: 0.3559173920896792,
            c: 22.182547121781106,
        }),
        ..SwingConfig::default()
    };
    let (gait, thigh) = winter();
    let (run, work) =
        simulate_with_work(&config, &thigh, gait.toe_off_state(), 0.3861, 1e-3).unwrap();
    println!("{work:?}");
    assert!(work.evaluations < 3000, "{work:?}");
    let d = run.max_knee_difference(&fixed(&config, 1e-5));
    println!("vs RK4 at 10 us: {d:e} rad");
    assert!(d.to_degrees() < 0.01, "{d}");
}

/// No parameter set near the grazing regime costs more than a stiff swing:
/// a grid over the hydraulic dampers the study's fits explore (K 1 to 5 kN/m,
/// l_o 0.15 to 0.40 m, C 0 to 1 kN s/m) and the MR dampers of Table 1's
/// corners, each within a bound on its evaluations.
#[test]
fn no_damper_of_the_fits_ranges_makes_the_steps_collapse() {
    let (gait, thigh) = winter();
    let mut dampers = Vec::new();
    for k in [1000.0, 2000.0, 3000.0, 4000.0, 5000.0] {
        for l_o in [0.15, 0.2, 0.25, 0.3, 0.35, 0.4] {
            for c in [0.0, 20.0, 100.0, 500.0, 1000.0] {
                dampers.push(Damper::Hydraulic(crate::HydraulicDamper { k, l_o, c }));
            }
        }
    }
    for c_o in [0.0, 1000.0] {
        for f_c in [0.0, 200.0] {
            for f_o in [-250.0, 250.0] {
                dampers.push(Damper::Mr(MrDamper { c_o, f_c, f_o }));
            }
        }
    }
    let mut most = (0, None);
    for damper in dampers {
        let config = SwingConfig {
            damper,
            ..SwingConfig::default()
        };
        let (_, work) =
            simulate_with_work(&config, &thigh, gait.toe_off_state(), 0.3861, 1e-3).unwrap();
        if work.evaluations > most.0 {
            most = (work.evaluations, Some(damper));
        }
    }
    println!("most evaluations: {most:?}");
    assert!(most.0 < 5000, "{most:?}");
}

/// The step that carries the knee into the stop ends at the crossing: the
/// knee angle at its end is 0 to within the dense output's error (the
/// crossing is found on the step's interpolant, then the step redone to
/// it), not somewhere inside the pad (a millisecond's travel at the
/// impact's 9 rad/s is 1e-2 rad).
#[test]
fn the_step_into_the_stop_ends_at_the_crossing() {
    let (gait, thigh) = winter();
    let config = SwingConfig::default();
    let mut run = Run {
        config: &config,
        thigh: &thigh,
        tolerance: 1e-7,
        active: 2,
        continuation: Continuation::default(),
        work: Work::default(),
        attempts: 0,
        max_attempts: 10_000,
    };
    let s = gait.toe_off_state();
    let (mut t, mut y) = (s.t, s.vector());
    let mut contacts = 0;
    while t < 0.344 {
        let step = *run.take(t, y, f64::INFINITY).unwrap();
        if step.ends_at_event && step.phase == crate::StopPhase::Free {
            let knee = thigh.at(step.t1).angle - step.y1[0];
            assert!(
                knee.abs() < 1e-8,
                "knee angle {knee:e} rad at the step's end"
            );
            contacts += 1;
        }
        (t, y) = (step.t1, step.y1);
    }
    assert_eq!(contacts, 1, "one contact in Winter's swing");
}

/// A knee already inside the pad while the held phase says free (a graze:
/// the knee within the crossing's rounding of the stop) keeps the step
/// whole and changes the phase at its end, so that the pad acts from there.
#[test]
fn a_graze_changes_the_phase_at_the_step_s_end() {
    let (_, thigh) = winter();
    let config = SwingConfig::default();
    let t = 0.2864;
    let motion = KnotEvery {
        thigh,
        spacing: 1.0,
    };
    let mut run = run_on(&config, &motion, 10);
    run.continuation.phase = Some(crate::StopPhase::Free);
    // 1e-9 rad inside the pad and extending at 9 rad/s, the shank ahead
    // of the thigh.
    let u = motion.at(t);
    let step = *run
        .take(
            t,
            [u.angle + 1e-9, u.angular_velocity + 9.0, 0.0, 0.0],
            t + 1e-4,
        )
        .unwrap();
    assert!(step.ends_at_event, "{step:?}");
    assert_eq!(step.phase_after(), crate::StopPhase::Contact);
}
