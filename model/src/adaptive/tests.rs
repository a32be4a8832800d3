//! The adaptive integrator against the fixed-step one and against itself:
//! convergence with the tolerance, output points hit exactly, the contact
//! as an event, a stiff damper, and what it costs.

use super::*;
use crate::{simulate, GaitTable, MrDamper, SwingConfig};
use crate::{Damper, ExtensionStop};

fn winter() -> (GaitTable, crate::SampledThigh) {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    (gait, thigh)
}

/// The largest knee-angle difference between two runs on the same grid.
fn worst(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| {
            assert_eq!(x.state.t, y.state.t);
            (x.loads.knee_angle - y.loads.knee_angle).abs()
        })
        .fold(0.0, f64::max)
}

fn adaptive(config: &SwingConfig, tolerance: f64, output: f64) -> (Trajectory, Work) {
    let (gait, thigh) = winter();
    simulate_adaptive(
        config,
        &thigh,
        gait.toe_off_state(),
        0.344,
        output,
        tolerance,
    )
    .unwrap()
}

fn fixed(config: &SwingConfig, substep: f64) -> Trajectory {
    let (gait, thigh) = winter();
    let config = SwingConfig {
        max_substep: substep,
        ..*config
    };
    simulate(&config, &thigh, gait.toe_off_state(), 0.344, 1e-3).unwrap()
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

#[test]
fn output_points_are_hit_and_do_not_change_the_answer() {
    let config = SwingConfig::default();
    let (coarse, _) = adaptive(&config, 1e-10, 1e-3);
    let (fine, _) = adaptive(&config, 1e-10, 1e-4);
    assert_eq!(fine.samples.len(), 3441);
    for (k, s) in coarse.samples.iter().enumerate() {
        let f = &fine.samples[10 * k];
        assert_eq!(s.state.t, (k as f64 * 1e-3).min(0.344));
        assert!((f.state.t - s.state.t).abs() < 1e-15);
        assert!(
            (f.loads.knee_angle - s.loads.knee_angle).abs() < 1e-8,
            "{k}"
        );
    }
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
    assert!(work.evaluations < 2752, "{work:?}");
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
    let config = SwingConfig {
        stop: ExtensionStop {
            enabled: false,
            ..ExtensionStop::DEFAULT
        },
        ..SwingConfig::default()
    };
    let (run, work) = adaptive(&config, 1e-9, 1e-3);
    assert_eq!(work.events, 0);
    assert!(worst(&run, &fixed(&config, 1e-5)) < 1e-8);
    let (gait, thigh) = winter();
    for bad in [0.0, 1e-13, 0.1, f64::NAN] {
        let e = simulate_adaptive(&config, &thigh, gait.toe_off_state(), 0.344, 1e-3, bad);
        assert!(e.unwrap_err().to_string().contains("tolerance"), "{bad}");
    }
}

/// The step and its dense output on the harmonic oscillator q'' = -q, whose
/// solution (cos, -sin) is known: the step is 5th order (error / h^6 about
/// constant as h halves), the interpolant at least 4th order in the middle
/// (error / h^5 not growing), and exact at both ends.
#[test]
fn the_step_and_its_dense_output_have_their_orders() {
    let f = |_: f64, y: State| [y[1], -y[0]];
    let mut ratios = Vec::new();
    for h in [0.2, 0.1, 0.05] {
        let (y1, k) = dp_step(f, 0.0, [1.0, 0.0], [0.0, -1.0], h);
        let step_error = (y1[0] - h.cos()).abs();
        let mid = dense([1.0, 0.0], y1, &k, h, 0.5);
        let dense_error = (mid[0] - (0.5 * h).cos()).abs();
        assert_eq!(dense([1.0, 0.0], y1, &k, h, 1.0), y1);
        assert_eq!(dense([1.0, 0.0], y1, &k, h, 0.0), [1.0, 0.0]);
        ratios.push((step_error / h.powi(6), dense_error / h.powi(5)));
    }
    println!("error / h^6 (step), error / h^5 (dense): {ratios:?}");
    for w in ratios.windows(2) {
        assert!(
            (w[1].0 / w[0].0 - 1.0).abs() < 0.1,
            "step order: {ratios:?}"
        );
        // At least 4th order (here 5th at the middle of the step).
        assert!(w[1].1 / w[0].1 < 1.1, "dense order: {ratios:?}");
    }
}

/// The thigh's spline knots are stepped onto, not across: without the
/// stop, on Winter's splined thigh, few steps are rejected.
#[test]
fn knots_cost_no_rejections() {
    let config = SwingConfig {
        stop: ExtensionStop {
            enabled: false,
            ..ExtensionStop::DEFAULT
        },
        ..SwingConfig::default()
    };
    for tolerance in [1e-4, 1e-7, 1e-10] {
        let (_, work) = adaptive(&config, tolerance, 1e-3);
        println!("no stop, tolerance {tolerance:e}: {work:?}");
        assert!(5 * work.rejected < work.steps, "{work:?}");
    }
}
