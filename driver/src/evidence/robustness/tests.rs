//! The acceptance rule branch by branch, and failed or missing simulations in a grid.

use std::sync::Arc;

use swingknee_model::{CadenceSchedule, MrField, PhaseGains, DEFAULT_WINDOW};

use crate::simulation::sample::SwingTrajectory;

use super::*;
use crate::simulation::case::DamperKind;
use crate::simulation::runner::ModelRunner;

/// Winter's heel contact, s (model/data/winter_swing.csv ends there).
const WINTER_HEEL_CONTACT: f64 = 0.3861;

/// A swing with the three metrics the rule reads; the rest are zero, as
/// the rule must not look at them.
fn swing(flexion_rad: f64, duration: Option<f64>, impact: Option<f64>) -> SwingMetrics {
    SwingMetrics {
        max_flexion: flexion_rad,
        time_of_max_flexion: 0.0,
        swing_duration: duration,
        shank_velocity_at_0_3_s: None,
        shank_velocity_at_extension: impact,
        peak_stop_force: 0.0,
        rms_error: 0.0,
        mean_abs_error: 0.0,
        objective: 0.0,
    }
}

/// The next float up (positive `x`): the smallest step past a limit.
fn up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// The next float down (positive `x`).
fn down(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}

/// A flexion in rad that the rule reads as exactly `deg` degrees (the
/// rule converts, so a boundary test must start from a value whose
/// conversion lands on the limit, not near it).
fn exactly(deg: f64) -> f64 {
    let mut r = down(down(down(deg.to_radians())));
    for _ in 0..7 {
        if r.to_degrees() == deg {
            return r;
        }
        r = up(r);
    }
    panic!("no radian value converts to exactly {deg} deg");
}

/// A normal-looking swing: 60.6 deg peak, extension at 0.33 s, 3 rad/s.
fn normal() -> SwingMetrics {
    swing(60.6_f64.to_radians(), Some(0.33), Some(-3.0))
}

fn judge(m: &SwingMetrics) -> Result<(), String> {
    Acceptance::default().judge(m, WINTER_HEEL_CONTACT)
}

fn err(text: &str) -> Result<(), String> {
    Err(text.to_string())
}

#[test]
fn the_default_thresholds_are_the_documented_ones() {
    let a = Acceptance::default();
    assert_eq!(a.flexion_band, (45.0, 75.0));
    assert_eq!(a.max_impact_velocity, 6.0);
    assert_eq!(a.heel_contact_margin, 0.0);
}

#[test]
fn a_normal_swing_is_acceptable() {
    assert_eq!(judge(&normal()), Ok(()));
    // Positive impact velocity (extension seen from the other side) too.
    assert_eq!(judge(&swing(1.0, Some(0.2), Some(5.9))), Ok(()));
}

#[test]
fn no_return_to_full_extension_is_refused_with_the_heel_contact() {
    let none = swing(1.0, None, None);
    assert_eq!(
        judge(&none),
        err("no full extension by heel contact (0.386 s)")
    );
    // The stretched heel contact of a slower gait is the one named.
    assert_eq!(
        Acceptance::default().judge(&none, WINTER_HEEL_CONTACT / 0.8),
        err("no full extension by heel contact (0.483 s)")
    );
    // One half of the extension event without the other is no extension.
    for m in [swing(1.0, Some(0.3), None), swing(1.0, None, Some(-3.0))] {
        assert_eq!(
            judge(&m),
            err("no full extension by heel contact (0.386 s)")
        );
    }
}

#[test]
fn full_extension_after_heel_contact_is_refused_at_the_first_float_past_it() {
    let at = |t: f64| swing(1.0, Some(t), Some(-3.0));
    assert_eq!(
        judge(&at(0.4)),
        err("full extension at 0.400 s, after heel contact")
    );
    // 0.375 is exact in binary: at heel contact is still in time.
    let rule = Acceptance::default();
    assert_eq!(rule.judge(&at(0.375), 0.375), Ok(()));
    assert_eq!(
        rule.judge(&at(up(0.375)), 0.375),
        err("full extension at 0.375 s, after heel contact")
    );
}

#[test]
fn the_heel_contact_margin_is_inclusive_and_named_in_ms() {
    let at = |t: f64| swing(1.0, Some(t), Some(-3.0));
    // 0.5 - 0.125 = 0.375 exactly.
    let rule = Acceptance {
        heel_contact_margin: 0.125,
        ..Acceptance::default()
    };
    assert_eq!(rule.judge(&at(0.375), 0.5), Ok(()));
    assert_eq!(
        rule.judge(&at(up(0.375)), 0.5),
        err("full extension at 0.375 s, less than 125 ms before heel contact")
    );
    // A setting of thresholds::settings: 20 ms before 0.3861 is 0.3661.
    let rule = Acceptance {
        heel_contact_margin: 0.02,
        ..Acceptance::default()
    };
    assert_eq!(rule.judge(&at(0.366), WINTER_HEEL_CONTACT), Ok(()));
    assert_eq!(
        rule.judge(&at(0.37), WINTER_HEEL_CONTACT),
        err("full extension at 0.370 s, less than 20 ms before heel contact")
    );
    // Accepted without the margin: the margin is what refused it.
    assert_eq!(judge(&at(0.37)), Ok(()));
}

#[test]
fn peak_flexion_outside_the_band_is_refused_and_the_band_is_inclusive() {
    let peak = |rad: f64| swing(rad, Some(0.3), Some(-3.0));
    assert_eq!(
        judge(&peak(44.0_f64.to_radians())),
        err("peak flexion 44.0 deg outside 45-75 deg")
    );
    assert_eq!(
        judge(&peak(80.0_f64.to_radians())),
        err("peak flexion 80.0 deg outside 45-75 deg")
    );
    for (limit, outside) in [(45.0, down(exactly(45.0))), (75.0, up(exactly(75.0)))] {
        assert_eq!(judge(&peak(exactly(limit))), Ok(()), "{limit} deg");
        let verdict = judge(&peak(outside));
        assert!(
            verdict
                .as_ref()
                .is_err_and(|r| r.starts_with("peak flexion ")),
            "one float past {limit} deg: {verdict:?}"
        );
    }
    // A narrower band of thresholds::settings refuses what the default takes.
    let narrow = Acceptance {
        flexion_band: (50.0, 70.0),
        ..Acceptance::default()
    };
    assert_eq!(judge(&peak(48.0_f64.to_radians())), Ok(()));
    assert_eq!(
        narrow.judge(&peak(48.0_f64.to_radians()), WINTER_HEEL_CONTACT),
        err("peak flexion 48.0 deg outside 50-70 deg")
    );
}

#[test]
fn a_hard_impact_is_refused_in_either_direction_and_the_limit_is_inclusive() {
    let impact = |v: f64| swing(1.0, Some(0.3), Some(v));
    assert_eq!(
        judge(&impact(-8.61)),
        err("impact at 8.61 rad/s > 6.0 rad/s")
    );
    assert_eq!(judge(&impact(6.5)), err("impact at 6.50 rad/s > 6.0 rad/s"));
    for v in [6.0, -6.0] {
        assert_eq!(judge(&impact(v)), Ok(()), "{v} rad/s");
    }
    for v in [up(6.0), -up(6.0)] {
        assert!(
            judge(&impact(v)).is_err_and(|r| r.starts_with("impact at ")),
            "{v} rad/s"
        );
    }
    let strict = Acceptance {
        max_impact_velocity: 4.0,
        ..Acceptance::default()
    };
    assert_eq!(
        strict.judge(&impact(-5.0), WINTER_HEEL_CONTACT),
        err("impact at 5.00 rad/s > 4.0 rad/s")
    );
}

#[test]
fn the_first_failing_rule_is_the_reason() {
    let flexion_too_high = 80.0_f64.to_radians();
    // Late, too much flexion and a hard impact: the timing is named.
    assert_eq!(
        judge(&swing(flexion_too_high, Some(0.4), Some(-9.0))),
        err("full extension at 0.400 s, after heel contact")
    );
    // In time, too much flexion and a hard impact: the flexion is named.
    assert_eq!(
        judge(&swing(flexion_too_high, Some(0.3), Some(-9.0))),
        err("peak flexion 80.0 deg outside 45-75 deg")
    );
}

#[test]
fn a_nan_metric_is_refused_by_its_own_rule() {
    let n = normal();
    let nan = f64::NAN;
    assert_eq!(
        judge(&SwingMetrics {
            swing_duration: Some(nan),
            ..n
        }),
        err("full extension at NaN s, after heel contact")
    );
    assert_eq!(
        judge(&SwingMetrics {
            max_flexion: nan,
            ..n
        }),
        err("peak flexion NaN deg outside 45-75 deg")
    );
    assert_eq!(
        judge(&SwingMetrics {
            shank_velocity_at_extension: Some(nan),
            ..n
        }),
        err("impact at NaN rad/s > 6.0 rad/s")
    );
}

/// The in-process model, except that it refuses the swings at one
/// amplitude, and answers only the first `answered` cases (the grid's
/// cases go row by row: amplitude, then frequency).
struct Flaky {
    model: ModelRunner,
    refuse_amplitude: f64,
    answered: usize,
}

impl Runner for Flaky {
    fn run_all(&self, cases: &[SwingCase]) -> Vec<Result<SwingTrajectory, DriverError>> {
        let mut all = self.model.run_all(cases);
        for (result, case) in all.iter_mut().zip(cases) {
            if matches!(case.thigh, ThighChoice::Harmonic { amplitude, .. } if amplitude == self.refuse_amplitude)
            {
                *result = Err(DriverError::Usage("refused by the test".into()));
            }
        }
        all.truncate(self.answered);
        all
    }
}

#[test]
fn a_failed_or_missing_simulation_is_never_acceptable() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let runner = Flaky {
        model: ModelRunner {
            gait: Arc::clone(&study.gait),
        },
        refuse_amplitude: 0.9,
        answered: 3,
    };
    // A rule nothing that reaches full extension can fail: only the
    // missing simulations are left to refuse.
    let lax = Acceptance {
        flexion_band: (f64::NEG_INFINITY, f64::INFINITY),
        max_impact_velocity: f64::INFINITY,
        heel_contact_margin: f64::NEG_INFINITY,
    };
    // The fit of docs/study.md.
    let damper = DamperParams::new(DamperKind::Mr, [923.42164, 0.0, -97.043426]);
    let g = grid(
        &study,
        &runner,
        damper,
        ForceConvention::Physical,
        &[0.9, 1.0],
        &[0.8, 1.0],
        &lax,
    );
    let cell = |a, f| g.at(a, f).unwrap();
    for f in [0.8, 1.0] {
        let refused = cell(0.9, f);
        assert!(refused.scored.is_none());
        assert_eq!(refused.verdict, err("refused by the test"));
    }
    let simulated = cell(1.0, 0.8);
    assert!(simulated.scored.is_some());
    assert_eq!(simulated.verdict, Ok(()));
    assert!((simulated.heel_contact - WINTER_HEEL_CONTACT / 0.8).abs() < 1e-12);
    let unanswered = cell(1.0, 1.0);
    assert!(unanswered.scored.is_none());
    assert_eq!(unanswered.verdict, err("not simulated"));
    assert_eq!(crate::evidence::thresholds::count(&g, &lax), 1);
    assert_eq!(g.acceptable(), 1);
    let all = Grid {
        cells: vec![vec![simulated.clone(); 2]; 3],
        ..g.clone()
    };
    assert_eq!(all.acceptable(), 6);
}

/// An empty grid of `damper` with `control` and `spencer`.
fn empty(damper: DamperParams, control: Option<Controller>, spencer: bool) -> Grid {
    Grid {
        damper,
        control: control.map(|law| Control {
            field: MrField::default(),
            law,
        }),
        spencer: spencer.then_some(SpencerDamper::SPENCER_1997),
        amplitudes: Vec::new(),
        frequencies: Vec::new(),
        cells: Vec::new(),
    }
}

/// A grid whose verdicts are `ok(amplitude, frequency)` (no swings).
fn judged(amplitudes: &[f64], frequencies: &[f64], ok: impl Fn(f64, f64) -> bool) -> Grid {
    let mr = DamperParams::new(DamperKind::Mr, [923.0, 0.0, -97.0]);
    let cells = amplitudes
        .iter()
        .map(|&a| {
            frequencies
                .iter()
                .map(|&f| Cell {
                    amplitude: a,
                    frequency: f,
                    heel_contact: WINTER_HEEL_CONTACT / f,
                    scored: None,
                    verdict: if ok(a, f) { Ok(()) } else { err("refused") },
                })
                .collect()
        })
        .collect();
    Grid {
        amplitudes: amplitudes.to_vec(),
        frequencies: frequencies.to_vec(),
        cells,
        ..empty(mr, None, false)
    }
}

/// The paper's "acceptable at 70 % or more": the run of acceptable scales
/// down from 1 along each axis (the other at 1) ends at the first refusal;
/// an acceptable scale below that gap, and any scale above 1, do not count.
#[test]
fn acceptable_from_is_the_unbroken_run_down_from_normal_along_each_axis() {
    let amplitudes = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1];
    let frequencies = [0.8, 0.9, 1.0, 1.2];
    let g = judged(&amplitudes, &frequencies, |a, f| {
        let on_normal_frequency = (f - 1.0).abs() < 1e-9;
        let on_normal_amplitude = (a - 1.0).abs() < 1e-9;
        (on_normal_frequency && a != 0.6 && a != 1.1) || (on_normal_amplitude && f != 1.2)
    });
    assert_eq!(g.acceptable(), 5 + 2);
    assert_eq!(g.acceptable_from(), (Some(0.7), Some(0.8)));
    // Only normal gait acceptable: 1 on both axes.
    let g = judged(&amplitudes, &frequencies, |a, f| a == 1.0 && f == 1.0);
    assert_eq!(g.acceptable_from(), (Some(1.0), Some(1.0)));
    // Normal gait refused: no run at all, whatever else is acceptable.
    let g = judged(&amplitudes, &frequencies, |a, f| a != 1.0 || f != 1.0);
    assert_eq!(g.acceptable_from(), (None, None));
    // A grid without the normal scales: nothing to start from.
    let g = judged(&[0.8, 0.9], &[0.8, 0.9], |_, _| true);
    assert_eq!(g.acceptable_from(), (None, None));
}

#[test]
fn a_grid_is_labelled_by_its_damper_model_and_controller() {
    let mr = DamperParams::new(DamperKind::Mr, [923.0, 0.0, -97.0]);
    let hydraulic = DamperParams::new(DamperKind::Hydraulic, [500.0, 0.1, 10.0]);
    let schedule = Controller::Scheduled {
        schedule: CadenceSchedule {
            cadences: [0.8, 0.9, 1.1, 1.2],
            commands: [0.0; 4],
        },
        cadence: 1.0,
    };
    let labels = [
        (empty(mr, None, false), "MR"),
        (empty(hydraulic, None, false), "hydraulic"),
        (empty(mr, None, true), "MR, Spencer model"),
        (
            empty(mr, Some(Controller::Passive(0.5)), false),
            "MR, passive command",
        ),
        (empty(mr, Some(schedule), false), "MR, cadence-scheduled"),
        (
            empty(mr, Some(Controller::Phase(PhaseGains::OFF)), false),
            "MR, phase-controlled",
        ),
    ];
    for (grid, label) in labels {
        assert_eq!(grid.label(), label);
    }
}

#[test]
fn scales_include_both_ends() {
    let s = scales(0.5, 1.2, 0.05).unwrap();
    assert_eq!(s.len(), 15);
    assert_eq!(s[0], 0.5);
    assert_eq!(s[14], 1.2);
    assert!(scales(0.0, 1.0, 0.1).is_err());
    assert!(scales(1.0, 0.5, 0.1).is_err());
    assert_eq!(scales(0.7, 0.7, 0.1).unwrap(), [0.7]);
    for step in [0.0, -0.1, f64::NAN] {
        assert!(scales(0.5, 1.0, step).is_err(), "step {step}");
    }
}

/// A grid point's swing: Eq. (7) scaled by (a, f) from Winter's toe-off to
/// the heel contact 1/f as late (but at least to the metric window's end),
/// a scheduled law at cadence f, the Spencer damper passed on.
#[test]
fn a_grid_case_scales_the_swing_and_the_cadence() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let schedule = CadenceSchedule {
        cadences: [0.8, 0.9, 1.1, 1.2],
        commands: [0.9, 0.6, 0.3, 0.1],
    };
    let knee = Knee {
        damper: DamperParams::new(DamperKind::Mr, [923.0, 0.0, -97.0]),
        control: Some(Control {
            field: MrField::default(),
            law: Controller::Scheduled {
                schedule,
                cadence: 1.0,
            },
        }),
        spencer: Some(SpencerDamper::SPENCER_1997),
    };
    for (f, t_end) in [
        (0.8, WINTER_HEEL_CONTACT / 0.8),
        (1.0, WINTER_HEEL_CONTACT),
        // 0.3861 / 1.25 = 0.309 s is before the window's end, 0.344 s.
        (1.25, DEFAULT_WINDOW.end),
    ] {
        let case = grid_case(&study, knee, ForceConvention::Physical, 1.1, f);
        assert!(
            (case.t_end - t_end).abs() < 1e-12,
            "f = {f}: {}",
            case.t_end
        );
        assert!(matches!(
            case.thigh,
            ThighChoice::Harmonic { amplitude, frequency } if amplitude == 1.1 && frequency == f
        ));
        assert_eq!(case.initial, study.gait.toe_off_state());
        assert_eq!(case.step, STEP);
        assert_eq!(case.damper, knee.damper);
        assert_eq!(case.spencer, knee.spencer);
        let control = case.control.unwrap();
        assert_eq!(
            control.law,
            Controller::Scheduled {
                schedule,
                cadence: f
            }
        );
        assert_eq!(control.field, MrField::default());
    }
}
