//! The pair's orders on a problem with a known solution, and the root search.

use super::*;

/// The step and its dense output on the harmonic oscillator q'' = -q, whose
/// solution (cos, -sin) is known: the step is 5th order (error / h^6 about
/// constant as h halves), the interpolant at least 4th order in the middle
/// (error / h^5 not growing), and exact at both ends; the error estimate
/// falls as h^5.
#[test]
fn the_step_and_its_dense_output_have_their_orders() {
    let f = |_: f64, y: State| [y[1], -y[0], 0.0, 0.0];
    let mut ratios = Vec::new();
    for h in [0.2, 0.1, 0.05] {
        let (y1, k) = dp_step(f, 0.0, [1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], h, 2);
        let step_error = (y1[0] - h.cos()).abs();
        let mid = dense([1.0, 0.0, 0.0, 0.0], y1, &k, h, 0.5);
        let dense_error = (mid[0] - (0.5 * h).cos()).abs();
        assert_eq!(dense([1.0, 0.0, 0.0, 0.0], y1, &k, h, 1.0), y1);
        assert_eq!(
            dense([1.0, 0.0, 0.0, 0.0], y1, &k, h, 0.0),
            [1.0, 0.0, 0.0, 0.0]
        );
        let estimate = error_norm([1.0, 0.0, 0.0, 0.0], y1, &k, h, 1.0, [1.0; 4], 2);
        ratios.push((
            step_error / h.powi(6),
            dense_error / h.powi(5),
            estimate / h.powi(5),
        ));
    }
    println!("error / h^6 (step), error / h^5 (dense), estimate / h^5: {ratios:?}");
    for w in ratios.windows(2) {
        assert!(
            (w[1].0 / w[0].0 - 1.0).abs() < 0.1,
            "step order: {ratios:?}"
        );
        // At least 4th order (here 5th at the middle of the step).
        assert!(w[1].1 / w[0].1 < 1.1, "dense order: {ratios:?}");
        assert!(
            (w[1].2 / w[0].2 - 1.0).abs() < 0.2,
            "estimate order: {ratios:?}"
        );
    }
}

#[test]
fn the_factor_is_the_usual_one_within_its_bounds() {
    assert_eq!(step_factor(0.0), 5.0);
    assert_eq!(step_factor(1e-12), 5.0);
    assert_eq!(step_factor(1e12), 0.2);
    assert!((step_factor(1.0) - 0.9).abs() < 1e-15);
    assert!((step_factor(2.0f64.powi(5)) - 0.45).abs() < 1e-12);
}

#[test]
fn illinois_finds_the_sign_change_from_above() {
    // cos falls through 0 at pi / 2; the point returned is on the <= 0 side.
    let x = illinois(f64::cos, (0.0, 1.0), (3.0, 3f64.cos()), 1e-14, 60);
    assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-13, "{x}");
    assert!(x.cos() <= 0.0);
    // A bracket already narrow enough is returned as is.
    assert_eq!(
        illinois(|_| panic!("not called"), (1.0, 1.0), (1.0, -1.0), 1e-3, 60),
        1.0
    );
    // Non-finite values fall back to bisection and stay in the bracket.
    let x = illinois(|_| f64::NAN, (0.0, f64::NAN), (1.0, f64::NAN), 1e-6, 60);
    assert!((0.0..=1.0).contains(&x));
}

/// On a strongly convex function plain regula falsi keeps one end of the
/// bracket and crawls; Illinois' halving of the kept end's value converges
/// in a few iterations: 1/(1 + x)^10 - 0.1 on [0, 10] to 1e-12 in 30.
#[test]
fn illinois_does_not_stall_on_a_convex_function() {
    let g = |x: f64| (1.0 + x).powi(-10) - 0.1;
    let root = 0.1f64.powf(-0.1) - 1.0;
    let x = illinois(g, (0.0, g(0.0)), (10.0, g(10.0)), 1e-12, 30);
    assert!((x - root).abs() < 1e-11, "{x} vs {root}");
    assert!(g(x) <= 0.0);
}

/// Values that are not numbers bisect the bracket, and `g` is never asked
/// outside it: NaN counts as the zero-or-below side, so the bracket closes
/// on its lower end.
#[test]
fn illinois_bisects_inside_the_bracket_on_nan() {
    let mut calls = 0;
    let x = illinois(
        |x| {
            calls += 1;
            assert!((0.0..=1.0).contains(&x), "asked at {x}");
            f64::NAN
        },
        (0.0, 1.0),
        (1.0, f64::NAN),
        1e-6,
        60,
    );
    assert!((0.0..=1e-6).contains(&x), "{x}");
    assert_eq!(calls, 20, "bisection halves 1 to below 1e-6 in 20 steps");
}

/// The error norm is the root mean square over the active states of the
/// embedded error estimate `h sum_j E_j k_j` scaled by
/// `tolerance (nominal + max(|y|, |z|))`; the inactive states do not count.
#[test]
fn the_error_norm_is_the_scaled_rms_of_the_active_states() {
    let mut k = [[0.0; 4]; 7];
    k[0] = [2.0, -3.0, 5.0, 7.0];
    let (h, tolerance) = (1e-3, 1e-6);
    let (y, z) = ([0.5, -2.0, 0.0, 0.0], [0.7, -1.0, 0.0, 0.0]);
    let nominal = [1.0, 0.1, 1.0, 1.0];
    let scaled = |i: usize, size: f64| E[0] * k[0][i] * h / (tolerance * (nominal[i] + size));
    let (a, b) = (scaled(0, 0.7), scaled(1, 2.0));
    let expected = ((a * a + b * b) / 2.0).sqrt();
    let norm = error_norm(y, z, &k, h, tolerance, nominal, 2);
    assert!(
        (norm - expected).abs() <= 1e-14 * expected,
        "{norm} vs {expected}"
    );
    assert!(expected > 0.1, "{expected}");
}
