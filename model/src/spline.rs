//! Not-a-knot cubic spline interpolation, matching `scipy.interpolate.CubicSpline`
//! with its default `bc_type="not-a-knot"` and `extrapolate=True`.
//!
//! Written by hand because the interpolation crates on crates.io (`splines`,
//! `bspline`, `enterpolation`) offer natural or Catmull-Rom end conditions but not
//! not-a-knot, and the knee trajectory is sensitive to the end condition at toe-off
//! (docs/model.md): a Python user must be able to reproduce our inputs exactly.

use crate::ModelError;

/// A C2 piecewise cubic through `(x_i, y_i)`, with the not-a-knot end conditions
/// (the third derivative is continuous at the second and the second-to-last knot).
/// Outside the knots it extends the first or last cubic piece, as scipy does.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    /// Per interval: `[a, b, c, d]` of `a + b u + c u^2 + d u^3`, `u = x - x_i`.
    coefficients: Vec<[f64; 4]>,
    /// Pieces per unit of x on average (1/s for times): the piece covering
    /// `x` is guessed from it and then checked against the knots, so that
    /// on (nearly) uniform samples, such as a motion capture's frames, the
    /// search is a multiplication instead of a bisection.
    pieces_per_unit: f64,
}

impl CubicSpline {
    /// Fits the not-a-knot spline. Needs at least 4 strictly increasing, finite
    /// knots and finite values.
    pub fn not_a_knot(x: &[f64], y: &[f64]) -> Result<Self, ModelError> {
        let n = x.len();
        if n != y.len() {
            return Err(ModelError::BadSamples(format!(
                "{} times but {} values",
                n,
                y.len()
            )));
        }
        if n < 4 {
            return Err(ModelError::BadSamples(format!(
                "a not-a-knot spline needs at least 4 samples, got {n}"
            )));
        }
        if let Some(i) = (0..n).find(|&i| !x[i].is_finite() || !y[i].is_finite()) {
            return Err(ModelError::BadSamples(format!(
                "sample {i} is not finite (t = {}, value = {})",
                x[i], y[i]
            )));
        }
        if let Some(i) = (1..n).find(|&i| x[i] <= x[i - 1]) {
            return Err(ModelError::BadSamples(format!(
                "times must increase strictly: t[{}] = {} follows t[{}] = {}",
                i,
                x[i],
                i - 1,
                x[i - 1]
            )));
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();

        // Second derivatives M_i. Interior rows (i = 1..n-2):
        //   h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope[i] - slope[i-1]).
        // Not-a-knot eliminates M[0] and M[n-1]:
        //   M[0]   = ((h0 + h1) M1 - h0 M2) / h1,
        //   M[n-1] = ((h[n-3] + h[n-2]) M[n-2] - h[n-2] M[n-3]) / h[n-3],
        // which leaves a tridiagonal system in M[1..n-1].
        let m = n - 2;
        let mut sub = vec![0.0; m];
        let mut diag = vec![0.0; m];
        let mut sup = vec![0.0; m];
        let mut rhs = vec![0.0; m];
        for row in 0..m {
            let i = row + 1;
            sub[row] = h[i - 1];
            diag[row] = 2.0 * (h[i - 1] + h[i]);
            sup[row] = h[i];
            rhs[row] = 6.0 * (slope[i] - slope[i - 1]);
        }
        let (h0, h1) = (h[0], h[1]);
        diag[0] += h0 * (h0 + h1) / h1;
        sup[0] -= h0 * h0 / h1;
        let (ha, hb) = (h[n - 3], h[n - 2]);
        diag[m - 1] += hb * (ha + hb) / ha;
        sub[m - 1] -= hb * hb / ha;
        let inner = solve_tridiagonal(&sub, &diag, &sup, &rhs);
        let mut second = Vec::with_capacity(n);
        second.push(((h0 + h1) * inner[0] - h0 * inner[1]) / h1);
        second.extend_from_slice(&inner);
        second.push(((ha + hb) * inner[m - 1] - hb * inner[m - 2]) / ha);

        let coefficients = (0..n - 1)
            .map(|i| {
                let (mi, mj) = (second[i], second[i + 1]);
                [
                    y[i],
                    slope[i] - h[i] * (2.0 * mi + mj) / 6.0,
                    mi / 2.0,
                    (mj - mi) / (6.0 * h[i]),
                ]
            })
            .collect();
        Ok(Self {
            knots: x.to_vec(),
            coefficients,
            pieces_per_unit: (n - 1) as f64 / (x[n - 1] - x[0]),
        })
    }

    /// Value, first and second derivative at `x`.
    pub fn evaluate(&self, x: f64) -> [f64; 3] {
        self.evaluate_piece(self.interval(x), x)
    }

    /// The first interior knot after `x`, if any.
    pub fn next_interior_knot(&self, x: f64) -> Option<f64> {
        let interior = &self.knots[1..self.knots.len() - 1];
        let i = interior.partition_point(|&k| k <= x);
        interior.get(i).copied()
    }

    /// The index of the piece that covers `x` (the first or last piece
    /// outside the knots). Splines on the same knots share it, so that a
    /// caller evaluating several of them at one `x` searches once.
    #[inline]
    pub fn interval(&self, x: f64) -> usize {
        let last = self.coefficients.len() - 1;
        // The guess (a float-to-int cast saturates: below the knots or NaN
        // gives 0), kept when it is the piece the search would find.
        let guess = (((x - self.knots[0]) * self.pieces_per_unit) as usize).min(last);
        let from_left = guess == 0 || self.knots[guess] <= x;
        if from_left && (guess == last || x < self.knots[guess + 1]) {
            return guess;
        }
        self.knots.partition_point(|&k| k <= x).clamp(1, last + 1) - 1
    }

    /// [`Self::evaluate`] on piece `i` (from [`Self::interval`] of this
    /// spline or of one with the same knots).
    #[inline]
    pub fn evaluate_piece(&self, i: usize, x: f64) -> [f64; 3] {
        let u = x - self.knots[i];
        let [a, b, c, d] = self.coefficients[i];
        [
            a + u * (b + u * (c + u * d)),
            b + u * (2.0 * c + 3.0 * d * u),
            2.0 * c + 6.0 * d * u,
        ]
    }

    /// The third derivative on piece `i` (constant on a piece; the fourth is 0).
    #[inline]
    pub fn third_derivative_piece(&self, i: usize) -> f64 {
        6.0 * self.coefficients[i][3]
    }

    /// Only the value at `x` on piece `i` (the first entry of
    /// [`Self::evaluate_piece`], same arithmetic).
    #[inline]
    pub fn value_piece(&self, i: usize, x: f64) -> f64 {
        let u = x - self.knots[i];
        let [a, b, c, d] = self.coefficients[i];
        a + u * (b + u * (c + u * d))
    }

    /// The first and last knot.
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }
}

/// Thomas algorithm; `sub[0]` and `sup[last]` are ignored.
fn solve_tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Vec<f64> {
    let m = diag.len();
    let mut c = vec![0.0; m];
    let mut d = vec![0.0; m];
    c[0] = sup[0] / diag[0];
    d[0] = rhs[0] / diag[0];
    for i in 1..m {
        let denom = diag[i] - sub[i] * c[i - 1];
        c[i] = sup[i] / denom;
        d[i] = (rhs[i] - sub[i] * d[i - 1]) / denom;
    }
    let mut out = vec![0.0; m];
    out[m - 1] = d[m - 1];
    for i in (0..m - 1).rev() {
        out[i] = d[i] - c[i] * out[i + 1];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Not-a-knot reproduces any cubic exactly (it is the unique cubic through
    /// four points), including on a non-uniform grid and when extrapolating.
    #[test]
    fn reproduces_a_cubic_exactly() {
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.3 * x * x * x;
        let x = [0.0, 0.3, 0.35, 1.0, 1.7, 2.0];
        let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
        let s = CubicSpline::not_a_knot(&x, &y).unwrap();
        for &t in &[-0.5, 0.1, 0.33, 0.9, 1.99, 2.5] {
            let [v, d1, d2] = s.evaluate(t);
            assert!((v - f(t)).abs() < 1e-12, "value at {t}");
            assert!(
                (d1 - (-2.0 + t - 0.9 * t * t)).abs() < 1e-11,
                "slope at {t}"
            );
            assert!((d2 - (1.0 - 1.8 * t)).abs() < 1e-10, "curvature at {t}");
        }
    }

    #[test]
    fn four_points_give_the_interpolating_cubic() {
        let x = [0.0, 1.0, 2.0, 4.0];
        let y = [1.0, 3.0, 2.0, 5.0];
        let s = CubicSpline::not_a_knot(&x, &y).unwrap();
        for (xi, yi) in x.iter().zip(y) {
            assert!((s.evaluate(*xi)[0] - yi).abs() < 1e-12);
        }
        // A single cubic has a constant third derivative: the curvature is linear.
        let d2 = |t| s.evaluate(t)[1 + 1];
        assert!((d2(0.5) + d2(3.5) - 2.0 * d2(2.0)).abs() < 1e-10);
    }

    /// The guessed piece is the bisection's, on uniform and on very uneven
    /// knots, at the knots themselves, between them, outside them and for
    /// NaN and the infinities.
    #[test]
    fn the_interval_guess_is_the_search() {
        let uniform: Vec<f64> = (0..28).map(|i| f64::from(i) / 70.0).collect();
        let uneven = vec![0.0, 1e-3, 2e-3, 0.5, 0.51, 3.0, 3.2, 10.0];
        // Knots crowded at the end: the guess overshoots the piece.
        let late = vec![0.0, 7.0, 8.0, 9.0, 9.5, 9.9, 10.0];
        for x in [uniform, uneven, late] {
            let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
            let s = CubicSpline::not_a_knot(&x, &y).unwrap();
            let last = x.len() - 2;
            let search = |t: f64| x.partition_point(|&k| k <= t).clamp(1, last + 1) - 1;
            let (lo, hi) = (x[0], x[x.len() - 1]);
            let mut probes: Vec<f64> = x.clone();
            probes.extend(x.iter().map(|k| k - 1e-12));
            probes.extend(x.iter().map(|k| k + 1e-12));
            probes.extend((0..=1000).map(|i| lo - 1.0 + (hi - lo + 2.0) * f64::from(i) / 1000.0));
            probes.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e300, 1e300]);
            for t in probes {
                assert_eq!(s.interval(t), search(t), "x = {t}");
            }
        }
    }

    /// The interior knots after a time, the ends excluded.
    #[test]
    fn the_next_interior_knot_is_after_x_and_before_the_end() {
        let x = [0.0, 0.1, 0.25, 0.3, 0.5];
        let s = CubicSpline::not_a_knot(&x, &[0.0, 1.0, 0.5, 0.2, 0.0]).unwrap();
        for (at, next) in [
            (-1.0, Some(0.1)),
            (0.0, Some(0.1)),
            (0.1, Some(0.25)),
            (0.2, Some(0.25)),
            (0.29, Some(0.3)),
            (0.3, None),
            (0.4, None),
            (0.5, None),
            (2.0, None),
        ] {
            assert_eq!(s.next_interior_knot(at), next, "after {at}");
        }
    }

    #[test]
    fn rejects_bad_samples() {
        assert!(CubicSpline::not_a_knot(&[0.0, 1.0, 2.0], &[0.0; 3]).is_err());
        assert!(CubicSpline::not_a_knot(&[0.0, 1.0, 1.0, 2.0], &[0.0; 4]).is_err());
        assert!(
            CubicSpline::not_a_knot(&[0.0, 1.0, 2.0, 3.0], &[0.0, f64::NAN, 0.0, 0.0]).is_err()
        );
        assert!(CubicSpline::not_a_knot(&[0.0, 1.0, 2.0, 3.0], &[0.0; 5]).is_err());
    }
}
