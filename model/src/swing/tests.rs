//! The stepping API's own checks: substep counts, the step's report,
//! the substep limit, the caller's clock and blow-ups into the stop.

use super::*;
use crate::Integrator;

#[test]
fn substep_count_forgives_rounding() {
    assert_eq!(substep_count(0.001, 0.00025), 4);
    assert_eq!(substep_count(0.1 * 0.01, 0.00025), 4);
    assert_eq!(substep_count(0.0010001, 0.00025), 5);
    assert_eq!(substep_count(1e-9, 0.00025), 1);
}

/// The thigh held at an angle, rad.
struct Held(f64);
impl ThighMotion for Held {
    fn at(&self, _t: f64) -> ThighInputs {
        ThighInputs {
            angle: self.0,
            ..ThighInputs::default()
        }
    }
}

/// The thigh held at 0.3 rad.
const STILL: Held = Held(0.3);

fn swing_with(integrator: Integrator) -> Swing {
    let initial = ShankState {
        t: 0.0,
        shank_angle: -0.2,
        shank_angular_velocity: 1.0,
        damper: Default::default(),
    };
    let config = SwingConfig {
        integrator,
        ..SwingConfig::default()
    };
    Swing::new(config, initial).unwrap()
}

/// The swing under fixed RK4 (whose substeps these tests count).
fn swing() -> Swing {
    swing_with(Integrator::FixedRk4)
}

#[test]
fn a_step_reports_its_substeps_and_the_loads_it_ends_with() {
    let mut s = swing();
    let report = s.step(1e-3, &STILL).unwrap();
    let substeps = substep_count(1e-3, SwingConfig::default().effective_substep());
    assert_eq!(report.substeps, substeps);
    assert!(substeps >= 1);
    assert_eq!(report.thigh, STILL.at(1e-3));
    assert_eq!(report.loads(s.config()), s.loads(&STILL));
    assert_eq!(report.state, s.state());
}

#[test]
fn a_step_over_the_substep_limit_is_refused_and_changes_nothing() {
    let mut s = swing();
    let before = s.clone();
    let dt = 1.01 * MAX_SUBSTEPS_PER_STEP as f64 * s.config().effective_substep();
    let e = s.step(dt, &STILL).unwrap_err();
    assert!(
        matches!(e, ModelError::TooManySubsteps { substeps, limit, .. } if substeps > limit),
        "{e}"
    );
    assert_eq!(s, before);
}

#[test]
fn a_blow_up_into_the_stop_is_an_error_not_a_panic() {
    // A finite but absurd start: the knee rushes into the stop and its
    // angles overflow. (The long call-sequence fuzz found a panic in the
    // contact search this way with f_o = 1.797e308, which the damper's
    // ceilings now refuse; the search's guard against non-finite knee angles
    // stays.)
    // Under the adaptive integrator the steps shrink until they fall to
    // rounding.
    for integrator in [Integrator::FixedRk4, Integrator::default()] {
        let config = SwingConfig {
            integrator,
            ..SwingConfig::default()
        };
        let initial = ShankState {
            t: 0.0,
            shank_angle: -0.25,
            shank_angular_velocity: 1e307,
            damper: Default::default(),
        };
        let mut s = Swing::new(config, initial).unwrap();
        let result = std::panic::catch_unwind(move || s.step(1e-3, &STILL).map(|_| s));
        let e = result.expect("no panic").unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::NotFinite { .. } | ModelError::StepSizeUnderflow { .. }
            ),
            "{e}"
        );
    }
}

/// A long step under the adaptive integrator: the knee comes to rest on
/// the stop and the steps grow; the state is finite and at rest.
#[test]
fn a_long_adaptive_step_settles_on_the_stop() {
    let mut s = swing_with(Integrator::default());
    let report = s.step(100.0, &STILL).unwrap();
    println!("{report:?} {:?}", s.work());
    assert_eq!(report.state.t, 100.0);
    assert!(report.state.shank_angular_velocity.abs() < 1e-4);
    let knee = STILL.at(100.0).angle - report.state.shank_angle;
    assert!(knee.abs() < 0.01, "{knee}");
}

#[test]
fn step_from_takes_the_callers_clock_and_keeps_its_own_on_error() {
    for integrator in [Integrator::FixedRk4, Integrator::default()] {
        let mut s = swing_with(integrator);
        s.step(1e-3, &STILL).unwrap();
        let clock = 1e-3 * (1.0 + 1e-12);
        s.step_from(clock, 1e-3, &STILL).unwrap();
        assert_eq!(s.state().t, clock + 1e-3);
        let before = s.clone();
        assert!(s.step_from(0.5, f64::NAN, &STILL).is_err());
        assert_eq!(s, before);
    }
}

#[test]
fn a_step_of_zero_or_negative_length_is_refused() {
    for integrator in [Integrator::FixedRk4, Integrator::default()] {
        let mut s = swing_with(integrator);
        let before = s.clone();
        for dt in [0.0, -1e-3] {
            assert!(matches!(s.step(dt, &STILL), Err(ModelError::InvalidStep(v)) if v == dt));
        }
        assert_eq!(s, before);
    }
}

/// Under the adaptive integrator a step is refused up front when its
/// stiff parts, should they act throughout, would need more than
/// [`MAX_SUBSTEPS_PER_STEP`] stable steps; a step of exactly that many
/// runs. (A stop damped so hard that its stable step is under 1 ns: the
/// bound is under 10 ms, which the knee, 0.5 rad flexed, spends far from
/// the stop.)
#[test]
fn an_adaptive_step_past_the_stable_steps_bound_is_refused_up_front() {
    let base = swing_with(Integrator::default());
    let mut config = *base.config();
    config.stop.damping = 1e12;
    let mut s = Swing::new(config, base.state()).unwrap();
    let stable = s.config().stable_step();
    assert!(stable < 1e-9, "{stable}");
    let at_limit = MAX_SUBSTEPS_PER_STEP as f64 * stable;
    assert_eq!(substep_count(at_limit, stable), MAX_SUBSTEPS_PER_STEP);
    let before = s.clone();
    let past = (MAX_SUBSTEPS_PER_STEP + 1) as f64 * stable;
    let e = s.step(past, &STILL).unwrap_err();
    assert!(
        matches!(e, ModelError::TooManySubsteps { substeps, limit, .. } if substeps == limit + 1),
        "{e}"
    );
    assert_eq!(s, before);
    s.step(at_limit, &STILL).unwrap();
    assert_eq!(s.state().t, at_limit);
}

/// A swing given another's state, events, continuation and work goes on
/// as that one does, bit for bit (an FMU state restored).
#[test]
fn a_restored_swing_continues_bit_for_bit() {
    let mut a = swing_with(Integrator::default());
    a.step(0.05, &STILL).unwrap();
    assert!(a.continuation().step.is_some(), "a step to continue from");
    let mut b = swing_with(Integrator::default());
    b.restore(a.state(), a.events(), a.continuation(), a.work());
    assert_eq!(b, a);
    for _ in 0..3 {
        a.step(0.01, &STILL).unwrap();
        b.step(0.01, &STILL).unwrap();
    }
    assert_eq!(b, a);
}

/// Model Exchange: the importer's accepted step updates the events, the
/// full extension interpolated where the knee angle crossed 0.
#[test]
fn an_accepted_exchange_step_records_the_events() {
    let mut s = swing();
    let from = s.state();
    let knee_from = STILL.at(0.0).angle - from.shank_angle;
    // The importer's integrator puts the knee 10 mrad past full extension
    // 1 ms later, still extending at 2 rad/s.
    let now = ShankState {
        t: 1e-3,
        shank_angle: STILL.at(1e-3).angle + 0.01,
        shank_angular_velocity: 2.0,
        ..from
    };
    s.set_state(now);
    s.record(&from, &STILL.at(0.0), &STILL.at(1e-3));
    let e = s.events();
    assert_eq!(e.max_flexion, (knee_from, 0.0));
    let f = e.full_extension.expect("the knee crossed 0");
    let share = knee_from / (knee_from + 0.01);
    assert!((f.t - 1e-3 * share).abs() < 1e-18, "{}", f.t);
    let rate = |s: &ShankState| -s.shank_angular_velocity;
    let rate_at = rate(&from) + share * (rate(&now) - rate(&from));
    assert!((f.knee_rate - rate_at).abs() < 1e-12, "{}", f.knee_rate);
    let stop = s
        .config()
        .stop
        .force(STILL.at(1e-3).angle - now.shank_angle, -2.0);
    assert!(
        stop > 0.0 && e.peak_stop_force == stop,
        "{stop} {}",
        e.peak_stop_force
    );
}

/// A fixed-RK4 step counts one step and four evaluations per substep.
#[test]
fn fixed_rk4_counts_its_work() {
    let mut s = swing();
    let mut substeps = 0;
    for dt in [1e-3, 2.5e-3] {
        substeps += s.step(dt, &STILL).unwrap().substeps;
    }
    let work = s.work();
    assert_eq!((work.steps, work.evaluations), (substeps, 4 * substeps));
    assert!(substeps > 2);
}

/// A fixed-RK4 substep that carries the knee into the extension stop is
/// redone in two pieces at the located contact, so that the stop's force
/// jump falls between RK4 steps: 4 ms from the knee 5 mrad flexed and
/// extending at 2 rad/s (contact inside a substep) end 2.8e-10 rad from a
/// tight adaptive run (printed); with the contact left unlocated (the
/// knee angle in the search made a sum, applied by hand) 1.3e-5.
/// With the thigh held at 0.3 rad and at -0.3 rad (behind the vertical:
/// the knee angle, not the segments', says where the stop is).
#[test]
fn a_substep_into_the_stop_is_split_at_the_contact() {
    for thigh in [Held(0.3), Held(-0.3)] {
        let initial = ShankState {
            t: 0.0,
            shank_angle: thigh.0 - 0.005,
            shank_angular_velocity: 2.0,
            damper: Default::default(),
        };
        let run = |integrator| {
            let config = SwingConfig {
                integrator,
                ..SwingConfig::default()
            };
            let mut s = Swing::new(config, initial).unwrap();
            s.step(4e-3, &thigh).unwrap();
            assert!(s.events().full_extension.is_some());
            s.state()
        };
        let exact = run(Integrator::Adaptive { tolerance: 1e-12 });
        let rk4 = run(Integrator::FixedRk4);
        let error = (rk4.shank_angle - exact.shank_angle).abs();
        println!("thigh at {} rad: {error:e} rad from the tight run", thigh.0);
        assert!(error < 3e-9, "thigh at {} rad: {error:e} rad", thigh.0);
    }
}
