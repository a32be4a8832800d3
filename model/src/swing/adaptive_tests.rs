//! The adaptive integrator against the fixed-step one and against itself:
//! convergence with the tolerance, communication points that do not change
//! the answer, the contact and the swing's events located, a stiff damper,
//! a motion rebuilt every step, and what it costs.

use super::{Continuation, Run};
use crate::simulate::simulate_with_work;
use crate::{
    simulate, Damper, ExtensionStop, ExtrapolatedInputs, GaitTable, Integrator, ModelError,
    MrDamper, SampledThigh, ShankState, Swing, SwingConfig, ThighInputs, ThighMotion, Trajectory,
    Work,
};

pub(super) fn winter() -> (GaitTable, SampledThigh) {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    (gait, thigh)
}

/// The largest knee-angle difference between two runs on the same grid.
fn worst(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.state.t, y.state.t);
    }
    a.max_knee_difference(b)
}

fn with_tolerance(config: &SwingConfig, tolerance: f64) -> SwingConfig {
    SwingConfig {
        integrator: Integrator::Adaptive { tolerance },
        ..*config
    }
}

fn adaptive(config: &SwingConfig, tolerance: f64, output: f64) -> (Trajectory, Work) {
    let (gait, thigh) = winter();
    let config = with_tolerance(config, tolerance);
    simulate_with_work(&config, &thigh, gait.toe_off_state(), 0.344, output).unwrap()
}

pub(super) fn fixed(config: &SwingConfig, substep: f64) -> Trajectory {
    let (gait, thigh) = winter();
    let config = SwingConfig {
        max_substep: substep,
        integrator: Integrator::FixedRk4,
        ..*config
    };
    simulate(&config, &thigh, gait.toe_off_state(), 0.344, 1e-3).unwrap()
}

fn no_stop() -> SwingConfig {
    SwingConfig {
        stop: ExtensionStop {
            enabled: false,
            ..ExtensionStop::DEFAULT
        },
        ..SwingConfig::default()
    }
}

#[test]
fn it_agrees_with_the_fixed_step_scheme_at_a_fine_substep() {
    let config = SwingConfig::default();
    let (ours, work) = adaptive(&config, 1e-11, 1e-3);
    let d = worst(&ours, &fixed(&config, 1e-5));
    println!("tolerance 1e-11 vs RK4 at 10 us: {d:e} rad, {work:?}");
    assert!(d < 1e-8, "{d}");
    assert!(work.events >= 1, "the contact was not an event");
}

#[test]
fn the_error_falls_with_the_tolerance() {
    let config = SwingConfig::default();
    let reference = adaptive(&config, 1e-12, 1e-3).0;
    let mut previous = f64::INFINITY;
    for tolerance in [1e-4, 1e-6, 1e-8, 1e-10] {
        let (run, work) = adaptive(&config, tolerance, 1e-3);
        let e = worst(&run, &reference);
        println!(
            "tolerance {tolerance:e}: max |knee error| {e:e} rad, {} evaluations",
            work.evaluations
        );
        assert!(e < previous, "{tolerance}: {e} >= {previous}");
        assert!(e < 1e3 * tolerance, "{tolerance}: {e}");
        previous = e;
    }
}

/// The communication step changes the answer only within the tolerance:
/// the steps are the same whatever it is, the points between come from
/// their dense output.
#[test]
fn communication_points_are_hit_and_do_not_change_the_answer() {
    let config = SwingConfig::default();
    let (coarse, cw) = adaptive(&config, 1e-6, 1e-3);
    let (fine, fw) = adaptive(&config, 1e-6, 1e-4);
    let (long, lw) = adaptive(&config, 1e-6, 0.05);
    assert_eq!(fine.samples.len(), 3441);
    for (k, s) in coarse.samples.iter().enumerate() {
        let f = &fine.samples[10 * k];
        assert_eq!(s.state.t, (k as f64 * 1e-3).min(0.344));
        assert!((f.state.t - s.state.t).abs() < 1e-15);
        assert!(
            (f.loads.knee_angle - s.loads.knee_angle).abs() < 1e-6,
            "{k}"
        );
    }
    for s in &long.samples {
        let c = &coarse.samples[(s.state.t * 1e3).round() as usize];
        assert!((c.loads.knee_angle - s.loads.knee_angle).abs() < 1e-6);
    }
    // The same steps: the work does not depend on the communication step.
    println!("work at 1 ms, 0.1 ms, 50 ms: {cw:?} {fw:?} {lw:?}");
    assert_eq!(cw.steps, fw.steps);
    assert_eq!(cw.steps, lw.steps);
    // Events located on the dense output, not at the communication points.
    let (c, l) = (coarse.events, long.events);
    let (fc, fl) = (c.full_extension.unwrap(), l.full_extension.unwrap());
    assert!((fc.t - fl.t).abs() < 1e-9, "{fc:?} {fl:?}");
    assert!((fc.shank_angular_velocity - fl.shank_angular_velocity).abs() < 1e-7);
    assert!((c.max_flexion.0 - l.max_flexion.0).abs() < 1e-9);
    assert!((c.max_flexion.1 - l.max_flexion.1).abs() < 1e-6);
}

/// Full extension at the located contact, peak flexion at the knee rate's
/// zero: against fixed RK4 at 1 us without the stop (the same motion up
/// to the contact, the knee then passing through 0 smoothly, where the
/// linear interpolation within a substep is exact to about 1e-10; with the
/// stop it interpolates across the pad's force and is biased low).
#[test]
fn the_swing_s_events_are_located_exactly() {
    let config = SwingConfig::default();
    let (ours, _) = adaptive(&config, 1e-10, 1e-3);
    let reference = fixed(&config, 1e-6);
    let free = fixed(&no_stop(), 1e-6);
    let (a, b) = (ours.events, reference.events);
    let (fa, fb) = (
        a.full_extension.unwrap(),
        free.events.full_extension.unwrap(),
    );
    println!("adaptive {a:?}\nRK4 1 us {b:?}");
    assert!((fa.t - fb.t).abs() < 1e-8, "{fa:?} {fb:?}");
    // Without the stop no step ends at the crossing: it is found on the
    // dense output, not interpolated between points a step apart.
    let free_ours = adaptive(&no_stop(), 1e-10, 1e-3)
        .0
        .events
        .full_extension
        .unwrap();
    assert!((free_ours.t - fb.t).abs() < 1e-8, "{free_ours:?} {fb:?}");
    // At the default tolerance and 0.1 ms communication steps, several
    // within the step into the stop, the contact is where that step ends,
    // not a communication point before it.
    let at_default = adaptive(&config, crate::DEFAULT_TOLERANCE, 1e-4).0;
    let d = at_default.events.full_extension.unwrap();
    assert!((d.t - fb.t).abs() < 1e-6, "{d:?} {fb:?}");
    assert!((fa.shank_angular_velocity - fb.shank_angular_velocity).abs() < 1e-5);
    assert!((fa.knee_rate - fb.knee_rate).abs() < 1e-5);
    assert!((a.max_flexion.0 - b.max_flexion.0).abs() < 1e-9);
    assert!((a.max_flexion.1 - b.max_flexion.1).abs() < 1e-5);
    assert!((a.peak_stop_force - b.peak_stop_force).abs() < 1e-3 * b.peak_stop_force);
}

#[test]
fn at_the_default_scheme_s_accuracy_it_needs_fewer_evaluations() {
    // The fixed scheme at its 0.5 ms default: 4 evaluations a substep, 688
    // substeps; its error against the reference.
    let config = SwingConfig::default();
    let reference = adaptive(&config, 1e-12, 1e-3).0;
    let default_error = worst(&fixed(&config, 5e-4), &reference);
    let (run, work) = adaptive(&config, 1e-7, 1e-3);
    let e = worst(&run, &reference);
    println!("fixed RK4 at 0.5 ms: {default_error:e} rad, 2752 evaluations; tolerance 1e-7: {e:e} rad, {work:?}");
    assert!(e < default_error, "{e} vs {default_error}");
    assert!(work.evaluations < 2752 / 4, "{work:?}");
}

#[test]
fn a_stiff_damper_is_integrated_stably() {
    let config = SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 1e6,
            ..MrDamper::TABLE_2
        }),
        ..SwingConfig::default()
    };
    let (run, work) = adaptive(&config, 1e-8, 1e-3);
    let d = worst(&run, &fixed(&config, 1e-5));
    println!("c_o = 1e6: {d:e} rad from RK4 at 10 us, {work:?}");
    assert!(d < 1e-6, "{d}");
}

#[test]
fn without_the_stop_there_is_no_event_and_bad_tolerances_are_refused() {
    let config = no_stop();
    let (run, work) = adaptive(&config, 1e-9, 1e-3);
    assert_eq!(work.events, 0);
    assert!(worst(&run, &fixed(&config, 1e-5)) < 1e-8);
    let (gait, _) = winter();
    for bad in [0.0, 1e-13, 0.1, f64::NAN, f64::INFINITY] {
        let e = Swing::new(with_tolerance(&config, bad), gait.toe_off_state());
        assert!(e.unwrap_err().to_string().contains("tolerance"), "{bad}");
    }
}

/// The thigh's spline knots are stepped onto, not across: without the
/// stop, on Winter's splined thigh, few steps are rejected.
#[test]
fn knots_cost_no_rejections() {
    for tolerance in [1e-4, 1e-7, 1e-10] {
        let (_, work) = adaptive(&no_stop(), tolerance, 1e-3);
        println!("no stop, tolerance {tolerance:e}: {work:?}");
        assert!(5 * work.rejected < work.steps, "{work:?}");
    }
}

/// A motion rebuilt every step (an FMI master's inputs) is integrated to
/// each step's end, and nothing is kept: the Taylor expansion of Winter's
/// thigh about each 1 ms point, against the spline itself.
#[test]
fn a_motion_rebuilt_every_step_is_integrated_to_each_step_s_end() {
    let (gait, thigh) = winter();
    let config = SwingConfig::default();
    let mut swing = Swing::new(config, gait.toe_off_state()).unwrap();
    let mut worst_gap = 0.0f64;
    for i in 0..344 {
        let t0 = i as f64 * 1e-3;
        let [rate, rate2] = crate::ThighRates::rates(&thigh, t0);
        let motion = ExtrapolatedInputs {
            at_t0: thigh.at(t0),
            rate,
            rate2,
            t0,
        };
        assert!(!motion.looks_ahead());
        let report = swing.step(1e-3, &motion).unwrap();
        assert!(swing.continuation().step.is_none());
        assert!((report.state.t - (t0 + 1e-3)).abs() < 1e-15);
        assert!(report.substeps >= 1);
        let exact = thigh.at(t0 + 1e-3).angle - report.state.shank_angle;
        worst_gap = worst_gap.max((report.thigh.angle - swing.state().shank_angle - exact).abs());
    }
    let reference = adaptive(&config, 1e-8, 1e-3).0;
    let last = reference.samples.last().unwrap();
    let d = (last.state.shank_angle - swing.state().shank_angle).abs();
    println!("rebuilt motion vs the spline: {d:e} rad at the end; thigh gap {worst_gap:e} rad");
    // The expansion's own error (the thigh's jerk is dropped) dominates.
    assert!(d < 2e-3, "{d}");
}

/// A change of configuration starts the integrator afresh from the state;
/// the same configuration keeps its step; a state set from outside too.
#[test]
fn a_new_configuration_or_state_restarts_the_integrator() {
    let (gait, thigh) = winter();
    let config = SwingConfig::default();
    let mut swing = Swing::new(config, gait.toe_off_state()).unwrap();
    swing.step(5e-4, &thigh).unwrap();
    let kept = swing.continuation();
    let step = kept.step.unwrap();
    assert!(step.t1 > 5e-4, "the step runs ahead: {step:?}");
    swing.reconfigure(config).unwrap();
    assert_eq!(swing.continuation(), kept);
    let stiffer = SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 300.0,
            ..MrDamper::TABLE_2
        }),
        ..config
    };
    swing.reconfigure(stiffer).unwrap();
    assert!(swing.continuation().step.is_none());
    assert_eq!(swing.continuation().next_h, kept.next_h);
    swing.step(5e-4, &thigh).unwrap();
    assert_eq!(swing.continuation().step.unwrap().t0, 5e-4);
    swing.set_state(ShankState {
        t: 2e-3,
        shank_angle: -0.5,
        shank_angular_velocity: 0.0,
        damper: Default::default(),
    });
    assert!(swing.continuation().step.is_none());
}

/// On error (a blow-up: the thigh's angle turns NaN mid-swing) the swing
/// is left as it was.
#[test]
fn a_failed_step_changes_nothing() {
    struct Breaks(SampledThigh);
    impl ThighMotion for Breaks {
        fn at(&self, t: f64) -> ThighInputs {
            let u = self.0.at(t);
            if t > 0.05 {
                ThighInputs {
                    angle: f64::NAN,
                    ..u
                }
            } else {
                u
            }
        }
    }
    let (gait, thigh) = winter();
    let mut swing = Swing::new(SwingConfig::default(), gait.toe_off_state()).unwrap();
    let motion = Breaks(thigh);
    swing.step(0.01, &motion).unwrap();
    let before = swing.clone();
    let e = swing.step(0.1, &motion).unwrap_err();
    println!("{e}");
    assert_eq!(swing, before);
}

/// Every right-hand side evaluation is counted, and each accepted step
/// reuses its predecessor's last stage (first same as last): a swing costs
/// its first stage, six per step tried, and at each event at most a fresh
/// first stage and a step redone to the crossing.
#[test]
fn the_work_counts_every_evaluation() {
    let (_, work) = adaptive(&SwingConfig::default(), 1e-7, 1e-3);
    let tried = work.steps + work.rejected;
    let (least, most) = (1 + 6 * tried + work.events, 1 + 6 * tried + 7 * work.events);
    println!("{work:?}: between {least} and {most}");
    assert!(work.rejected > 0 && work.events > 0, "{work:?}");
    assert!(
        (least..=most).contains(&work.evaluations),
        "{work:?}: expected {least} to {most} evaluations"
    );
}

/// Winter's thigh with a knot every `spacing` s after any time, or at the
/// time itself (`spacing` 0, as a scaled time's rounding can give).
pub(super) struct KnotEvery {
    pub(super) thigh: SampledThigh,
    pub(super) spacing: f64,
}

impl ThighMotion for KnotEvery {
    fn at(&self, t: f64) -> ThighInputs {
        self.thigh.at(t)
    }
    fn next_knot(&self, t: f64) -> Option<f64> {
        Some(t + self.spacing)
    }
}

pub(super) fn run_on<'a>(
    config: &'a SwingConfig,
    thigh: &'a KnotEvery,
    max_attempts: u64,
) -> Run<'a, KnotEvery> {
    Run {
        config,
        thigh,
        tolerance: 1e-7,
        active: 2,
        continuation: Continuation::default(),
        work: Work::default(),
        attempts: 0,
        max_attempts,
    }
}

/// The steps one call may try are bounded: the last allowed succeeds, the
/// next is refused with the count.
#[test]
fn the_steps_a_call_may_try_are_bounded() {
    let (gait, thigh) = winter();
    let config = SwingConfig::default();
    let motion = KnotEvery {
        thigh,
        spacing: 1e-6,
    };
    let mut run = run_on(&config, &motion, 5);
    let s = gait.toe_off_state();
    let (mut t, mut y) = (s.t, s.vector());
    for _ in 0..5 {
        let step = run.take(t, y, f64::INFINITY).expect("within the bound");
        (t, y) = (step.t1, step.y1);
    }
    match run.take(t, y, f64::INFINITY) {
        Err(ModelError::TooManySteps { steps: 6, .. }) => {}
        other => panic!("expected the sixth step refused, got {other:?}"),
    }
}

/// A knot at the step's start (not after it) is passed: the step advances.
#[test]
fn a_knot_at_the_start_is_passed() {
    let (gait, thigh) = winter();
    let config = SwingConfig::default();
    let motion = KnotEvery {
        thigh,
        spacing: 0.0,
    };
    let mut run = run_on(&config, &motion, 10);
    let s = gait.toe_off_state();
    let step = run.take(s.t, s.vector(), 0.01).expect("a step");
    assert!(step.t1 > step.t0, "{} to {}", step.t0, step.t1);
}

/// A step from a time other than the swing's (its clock moved, as
/// `Swing::step_from` allows) integrates from the swing's state at that
/// time, not from the step the integrator kept for the old time.
#[test]
fn a_moved_clock_integrates_from_the_state_at_the_new_time() {
    let (gait, thigh) = winter();
    let config = SwingConfig::default();
    let mut moved = Swing::new(config, gait.toe_off_state()).unwrap();
    for _ in 0..200 {
        moved.step(1e-3, &thigh).unwrap();
    }
    let at = moved.state();
    let new_time = 0.1;
    let end = moved.step_from(new_time, 1e-3, &thigh).unwrap().state;
    let fresh = ShankState { t: new_time, ..at };
    let expected = Swing::new(config, fresh)
        .unwrap()
        .step(1e-3, &thigh)
        .unwrap()
        .state;
    assert_eq!(end.t, expected.t);
    let d = (end.shank_angle - expected.shank_angle).abs();
    assert!(d < 1e-9, "{d:e} rad from a fresh start there");
}
