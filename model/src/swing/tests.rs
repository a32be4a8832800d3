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

/// The thigh held at 0.3 rad.
struct Still;
impl ThighMotion for Still {
    fn at(&self, _t: f64) -> ThighInputs {
        ThighInputs {
            angle: 0.3,
            ..ThighInputs::default()
        }
    }
}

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
    let report = s.step(1e-3, &Still).unwrap();
    let substeps = substep_count(1e-3, SwingConfig::default().effective_substep());
    assert_eq!(report.substeps, substeps);
    assert!(substeps >= 1);
    assert_eq!(report.thigh, Still.at(1e-3));
    assert_eq!(report.loads(s.config()), s.loads(&Still));
    assert_eq!(report.state, s.state());
}

#[test]
fn a_step_over_the_substep_limit_is_refused_and_changes_nothing() {
    let mut s = swing();
    let before = s.clone();
    let dt = 1.01 * MAX_SUBSTEPS_PER_STEP as f64 * s.config().effective_substep();
    let e = s.step(dt, &Still).unwrap_err();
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
        let result = std::panic::catch_unwind(move || s.step(1e-3, &Still).map(|_| s));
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
    let report = s.step(100.0, &Still).unwrap();
    println!("{report:?} {:?}", s.work());
    assert_eq!(report.state.t, 100.0);
    assert!(report.state.shank_angular_velocity.abs() < 1e-4);
    let knee = Still.at(100.0).angle - report.state.shank_angle;
    assert!(knee.abs() < 0.01, "{knee}");
}

#[test]
fn step_from_takes_the_callers_clock_and_keeps_its_own_on_error() {
    for integrator in [Integrator::FixedRk4, Integrator::default()] {
        let mut s = swing_with(integrator);
        s.step(1e-3, &Still).unwrap();
        let clock = 1e-3 * (1.0 + 1e-12);
        s.step_from(clock, 1e-3, &Still).unwrap();
        assert_eq!(s.state().t, clock + 1e-3);
        let before = s.clone();
        assert!(s.step_from(0.5, f64::NAN, &Still).is_err());
        assert_eq!(s, before);
    }
}
