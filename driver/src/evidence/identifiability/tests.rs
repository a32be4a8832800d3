//! Profiles, correlation and map window on analytic bowls.

use super::*;

/// A quadratic bowl with correlated x0, x1 and a flat x2: RMS in "deg"
/// is sqrt(R).
fn bowl(points: &[[f64; 3]]) -> Vec<Option<(f64, f64)>> {
    points
        .iter()
        .map(|p| {
            let (a, b) = (p[0] - 0.3, p[1] - 0.6);
            let r = a * a + b * b + 1.6 * a * b;
            Some((r, r.sqrt()))
        })
        .collect()
}

#[test]
fn the_bowl_is_profiled_and_its_correlation_found() {
    let bounds = [(0.0, 1.0); 3];
    let id = analyse(&bowl, &bounds, [0.3, 0.6, 0.5], 0.0, 21);
    // x2 changes nothing: its range is the whole of its bounds.
    assert_eq!(id.profiles[2].open, (true, true));
    // Profile of x0 (x1 re-fitted): R = (1 - 0.64) a^2, so RMS = 0.6 |a|
    // reaches 0.1 at |a| = 1/6.
    let (lo, hi) = id.profiles[0].range;
    assert!((lo - (0.3 - 1.0 / 6.0)).abs() < 0.01, "{lo}");
    assert!((hi - (0.3 + 1.0 / 6.0)).abs() < 0.01, "{hi}");
    // The Hessian is singular along x2: no covariance.
    assert!(id.correlation.is_none());
}

#[test]
fn the_map_window_is_the_box_of_the_quadratic_region() {
    // The region d' H2 d <= 2 rise, traced ray by ray: along a unit
    // direction u it reaches t = sqrt(2 rise / u' H2 u).
    let hess = [[2.0, 1.6, 0.3], [1.6, 2.0, 0.0], [0.3, 0.0, 5.0]];
    let rise = 0.02;
    let half = ellipse_half_widths(&hess, (0, 1), rise).unwrap();
    let (mut max_x, mut max_y) = (0.0f64, 0.0f64);
    for k in 0..36_000 {
        let (s, c) = (k as f64 * std::f64::consts::TAU / 36_000.0).sin_cos();
        let q = hess[0][0] * c * c + 2.0 * hess[0][1] * c * s + hess[1][1] * s * s;
        let t = (2.0 * rise / q).sqrt();
        max_x = max_x.max(t * c);
        max_y = max_y.max(t * s);
    }
    assert!((half[0] - max_x).abs() < 1e-6 * max_x, "{half:?} {max_x}");
    assert!((half[1] - max_y).abs() < 1e-6 * max_y, "{half:?} {max_y}");
    // An indefinite block, or no rise, gives no window.
    let saddle = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(ellipse_half_widths(&saddle, (0, 1), rise).is_none());
    assert!(ellipse_half_widths(&hess, (0, 1), 0.0).is_none());
}

#[test]
fn correlation_of_a_definite_bowl() {
    let score = |points: &[[f64; 3]]| -> Vec<Option<(f64, f64)>> {
        points
            .iter()
            .map(|p| {
                let (a, b, c) = (p[0] - 0.5, p[1] - 0.5, p[2] - 0.5);
                let r = a * a + b * b + c * c + 1.6 * a * b;
                Some((r, r.sqrt()))
            })
            .collect()
    };
    let c = correlation(&hessian(&score, &[(0.0, 1.0); 3], [0.5; 3])).unwrap();
    // Covariance of [[1, .8], [.8, 1]]^-1: correlation -0.8.
    assert!((c[0][1] + 0.8).abs() < 1e-6, "{c:?}");
    assert!(c[0][2].abs() < 1e-6);
    assert_eq!(most_correlated(Some(&c)), (0, 1));
}
