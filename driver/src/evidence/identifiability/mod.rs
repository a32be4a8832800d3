//! Identifiability around an optimum: what the data determine.
//!
//! * A **profile** of each parameter: it is held at each of a row of values
//!   across its bounds while the other two are re-fitted (pattern search from
//!   the neighbouring point), giving the best R and its RMS knee-angle error
//!   there. The range over which that RMS stays within [`RMS_MARGIN_DEG`] of
//!   the optimum's is what the data allow for the parameter; a range that
//!   reaches a bound means the data do not bound it there.
//! * The **correlation** of the parameters, from the inverse of the Hessian
//!   of R (central differences in coordinates scaled to the bounds), and a
//!   map of RMS over the two most correlated ones with the third at the
//!   optimum.
//!
//! The scoring is a callback (`Score`), so this module needs no FMU.

use crate::fitting::de::{self, Bounds};

/// How much worse than the optimum an RMS error may be and still count as
/// fitting the data as well, deg.
pub const RMS_MARGIN_DEG: f64 = 0.1;

/// Largest number of swings per re-fit of a profile point.
const PROFILE_EVALUATIONS: usize = 60;

/// Finite-difference step of the Hessian, as a fraction of each range.
const HESSIAN_STEP: f64 = 0.01;

/// Grid points per side of the map: fine enough for its contours to be
/// smooth, 1,681 swings (under a second on 2 cores).
pub const MAP_POINTS: usize = 41;

/// Half-width of the map around the optimum, in half-widths of the
/// quadratic model's +[`RMS_MARGIN_DEG`] region.
pub const MAP_SPAN: f64 = 3.0;

/// The objective R (rad^2 s) and RMS error (deg) of each parameter vector;
/// `None` where the swing failed.
pub type Score<'a> = &'a dyn Fn(&[[f64; 3]]) -> Vec<Option<(f64, f64)>>;

/// One point of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// All three parameters (the profiled one fixed, the others re-fitted), SI.
    pub parameters: [f64; 3],
    /// R, rad^2 s.
    pub objective: f64,
    /// RMS knee-angle error, deg.
    pub rms_deg: f64,
}

/// The profile of one parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Which parameter (index in name order).
    pub index: usize,
    /// Points in increasing value of the parameter (the optimum among them).
    pub points: Vec<ProfilePoint>,
    /// The range of the parameter whose RMS is within the margin, SI
    /// (interpolated linearly at each end).
    pub range: (f64, f64),
    /// Whether that range reaches the lower and the upper bound (the data
    /// do not bound the parameter on that side).
    pub open: (bool, bool),
}

/// A map of RMS over two parameters, the third at the optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    /// The two parameters (indices in name order): x, y.
    pub pair: (usize, usize),
    /// Grid values of the first parameter of the pair (columns), SI.
    pub x: Vec<f64>,
    /// Grid values of the second (rows), SI.
    pub y: Vec<f64>,
    /// RMS, deg, `rms[row (y)][column (x)]`.
    pub rms_deg: Vec<Vec<Option<f64>>>,
    /// The optimum's values of the pair, SI.
    pub optimum: (f64, f64),
}

/// Everything about one optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Identifiability {
    /// The optimum's RMS, deg.
    pub rms_deg: f64,
    /// The profiles, in name order.
    pub profiles: Vec<Profile>,
    /// Correlation matrix of the parameters (`None`: the Hessian is not
    /// positive definite, so no covariance follows from it).
    pub correlation: Option<[[f64; 3]; 3]>,
    /// The map over the most correlated pair.
    pub map: Map,
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The others re-fitted with parameter `i` at `value`, from `start`.
fn refit(
    score: Score,
    bounds: &[(f64, f64); 3],
    i: usize,
    value: f64,
    start: [f64; 3],
) -> Option<ProfilePoint> {
    let others: Vec<usize> = (0..3).filter(|&j| j != i).collect();
    let full = |p: &[f64]| {
        let mut x = start;
        x[i] = value;
        for (k, &j) in others.iter().enumerate() {
            x[j] = p[k];
        }
        x
    };
    let evaluate = |candidates: &[Vec<f64>]| -> Vec<f64> {
        let points: Vec<[f64; 3]> = candidates.iter().map(|c| full(c)).collect();
        score(&points)
            .into_iter()
            .map(|r| r.map_or(f64::INFINITY, |(o, _)| o))
            .collect()
    };
    let sub = Bounds(others.iter().map(|&j| bounds[j]).collect());
    let from: Vec<f64> = others.iter().map(|&j| start[j]).collect();
    let first = evaluate(std::slice::from_ref(&from))[0];
    let best = de::polish(&sub, &from, first, 1e-4, PROFILE_EVALUATIONS, evaluate)
        .map(|r| r.best)
        .unwrap_or(from);
    let x = full(&best);
    let (objective, rms_deg) = score(&[x])[0]?;
    Some(ProfilePoint {
        parameters: x,
        objective,
        rms_deg,
    })
}

/// The profile of parameter `i` over `n` values across its bounds.
pub fn profile(
    score: Score,
    bounds: &[(f64, f64); 3],
    optimum: [f64; 3],
    rms_deg: f64,
    i: usize,
    n: usize,
) -> Profile {
    let (lo, hi) = bounds[i];
    let values = linspace(lo, hi, n.max(3));
    let split = values.partition_point(|v| *v < optimum[i]);
    let mut up = Vec::new();
    let mut start = optimum;
    for &v in &values[split..] {
        if let Some(p) = refit(score, bounds, i, v, start) {
            start = p.parameters;
            up.push(p);
        }
    }
    let mut down = Vec::new();
    start = optimum;
    for &v in values[..split].iter().rev() {
        if let Some(p) = refit(score, bounds, i, v, start) {
            start = p.parameters;
            down.push(p);
        }
    }
    let centre = score(&[optimum])[0].map(|(objective, rms)| ProfilePoint {
        parameters: optimum,
        objective,
        rms_deg: rms,
    });
    let limit = rms_deg + RMS_MARGIN_DEG;
    // Walk outward from the optimum to the first point above the limit.
    let edge = |side: &[ProfilePoint], bound: f64| -> (f64, bool) {
        let mut last = (optimum[i], rms_deg);
        for p in side {
            let (v, r) = (p.parameters[i], p.rms_deg);
            if r > limit {
                let t = if r > last.1 {
                    (limit - last.1) / (r - last.1)
                } else {
                    0.0
                };
                return (last.0 + t * (v - last.0), false);
            }
            last = (v, r);
        }
        (bound, true)
    };
    let (low, open_low) = edge(&down, lo);
    let (high, open_high) = edge(&up, hi);
    let mut points: Vec<ProfilePoint> = down.into_iter().rev().collect();
    points.extend(centre);
    points.extend(up);
    points.sort_by(|a, b| a.parameters[i].total_cmp(&b.parameters[i]));
    Profile {
        index: i,
        points,
        range: (low, high),
        open: (open_low, open_high),
    }
}

/// The correlation matrix from a Hessian of R, or `None` when the Hessian
/// is not positive definite.
pub fn correlation(hess: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cov = invert(*hess)?;
    if (0..3).any(|i| cov[i][i].is_nan() || cov[i][i] <= 0.0) {
        return None;
    }
    let mut corr = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            corr[i][j] = cov[i][j] / (cov[i][i] * cov[j][j]).sqrt();
        }
    }
    Some(corr)
}

/// The Hessian of R at `optimum` by central differences, rad^2 s, in
/// coordinates scaled to the bounds (each parameter's range is 1); a
/// stencil that would leave the bounds is moved inside by one step.
pub fn hessian(score: Score, bounds: &[(f64, f64); 3], optimum: [f64; 3]) -> [[f64; 3]; 3] {
    let h = HESSIAN_STEP;
    let width: Vec<f64> = bounds.iter().map(|(lo, hi)| hi - lo).collect();
    let mut centre = [0.0; 3];
    for j in 0..3 {
        let u = (optimum[j] - bounds[j].0) / width[j];
        centre[j] = u.clamp(h, 1.0 - h);
    }
    let point = |d: [f64; 3]| -> [f64; 3] {
        let mut x = [0.0; 3];
        for j in 0..3 {
            x[j] = bounds[j].0 + (centre[j] + d[j]) * width[j];
        }
        x
    };
    let mut stencil = vec![[0.0; 3]];
    for i in 0..3 {
        for s in [h, -h] {
            let mut d = [0.0; 3];
            d[i] = s;
            stencil.push(d);
        }
        for j in i + 1..3 {
            for (a, b) in [(h, h), (h, -h), (-h, h), (-h, -h)] {
                let mut d = [0.0; 3];
                d[i] = a;
                d[j] = b;
                stencil.push(d);
            }
        }
    }
    let points: Vec<[f64; 3]> = stencil.iter().map(|d| point(*d)).collect();
    let values: Vec<f64> = score(&points)
        .into_iter()
        .map(|r| r.map_or(f64::NAN, |(o, _)| o))
        .collect();
    let f = |d: [f64; 3]| -> f64 {
        let k = stencil.iter().position(|s| *s == d).unwrap_or(0);
        values[k]
    };
    let mut hess = [[0.0; 3]; 3];
    for i in 0..3 {
        let mut p = [0.0; 3];
        p[i] = h;
        let mut m = [0.0; 3];
        m[i] = -h;
        hess[i][i] = (f(p) - 2.0 * f([0.0; 3]) + f(m)) / (h * h);
        for j in i + 1..3 {
            let mut d = [[0.0; 3]; 4];
            for (k, (a, b)) in [(h, h), (h, -h), (-h, h), (-h, -h)].iter().enumerate() {
                d[k][i] = *a;
                d[k][j] = *b;
            }
            let v = (f(d[0]) - f(d[1]) - f(d[2]) + f(d[3])) / (4.0 * h * h);
            hess[i][j] = v;
            hess[j][i] = v;
        }
    }
    hess
}

/// The inverse of a symmetric positive-definite 3x3 matrix (Cholesky would
/// do as well; the adjugate is shorter), or `None` if it is not one.
fn invert(a: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let minor =
        |r0: usize, r1: usize, c0: usize, c1: usize| a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
    let det =
        a[0][0] * minor(1, 2, 1, 2) - a[0][1] * minor(1, 2, 0, 2) + a[0][2] * minor(1, 2, 0, 1);
    let positive = a[0][0] > 0.0 && minor(0, 1, 0, 1) > 0.0 && det > 0.0;
    if !(positive && det.is_finite()) {
        return None;
    }
    let mut inv = [[0.0; 3]; 3];
    for (i, row) in inv.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let (r0, r1) = match j {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            let (c0, c1) = match i {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
            *v = sign * minor(r0, r1, c0, c1) / det;
        }
    }
    Some(inv)
}

/// The most correlated pair (largest |correlation|; without a correlation,
/// the first two parameters).
pub fn most_correlated(correlation: Option<&[[f64; 3]; 3]>) -> (usize, usize) {
    let Some(c) = correlation else {
        return (0, 1);
    };
    [(0, 1), (0, 2), (1, 2)]
        .into_iter()
        .max_by(|a, b| c[a.0][a.1].abs().total_cmp(&c[b.0][b.1].abs()))
        .unwrap_or((0, 1))
}

/// Half-widths, in scaled coordinates, of the box around the region of the
/// `pair` plane (third parameter fixed) where R rises by at most `rise`,
/// from the quadratic model `R - R* = d' H d / 2`: the region is the ellipse
/// `d' H2 d <= 2 rise`, whose half-width along axis k is
/// `sqrt(2 rise (H2^-1)_kk)`. `None` unless the 2x2 block is positive
/// definite.
fn ellipse_half_widths(hess: &[[f64; 3]; 3], pair: (usize, usize), rise: f64) -> Option<[f64; 2]> {
    let (a, b, c) = (
        hess[pair.0][pair.0],
        hess[pair.0][pair.1],
        hess[pair.1][pair.1],
    );
    let det = a * c - b * b;
    if !(a > 0.0 && det > 0.0 && rise > 0.0) {
        return None;
    }
    let half = [(2.0 * rise * c / det).sqrt(), (2.0 * rise * a / det).sqrt()];
    half.iter()
        .all(|h| h.is_finite() && *h > 0.0)
        .then_some(half)
}

/// RMS over an `n` x `n` grid of `pair`, the third parameter at the
/// optimum. The grid spans [`MAP_SPAN`] times the box of the quadratic
/// model's +[`RMS_MARGIN_DEG`] region on each side of the optimum (within
/// the bounds), so the contour of that margin is resolved in the middle of
/// the map however narrow the valley; without a definite Hessian block, it
/// spans each profile's range widened by half on each side.
pub fn map(
    score: Score,
    bounds: &[(f64, f64); 3],
    optimum: [f64; 3],
    hess: &[[f64; 3]; 3],
    profiles: &[Profile],
    pair: (usize, usize),
    n: usize,
) -> Map {
    // R is the integral of the squared error over the window, so it scales
    // as RMS^2: the margin on RMS is a rise of R by the factor below.
    let centre = score(&[optimum])[0];
    let rise = centre.map_or(f64::NAN, |(r, rms)| {
        r * (((rms + RMS_MARGIN_DEG) / rms).powi(2) - 1.0)
    });
    let quadratic = ellipse_half_widths(hess, pair, rise);
    let span = |i: usize, k: usize| {
        let (lo, hi) = bounds[i];
        let (a, b) = match quadratic {
            Some(half) => {
                let d = MAP_SPAN * half[k] * (hi - lo);
                (optimum[i] - d, optimum[i] + d)
            }
            None => {
                let (a, b) = profiles[i].range;
                let pad = 0.5 * (b - a).max(1e-3 * (hi - lo));
                (a - pad, b + pad)
            }
        };
        linspace(a.max(lo), b.min(hi), n)
    };
    let (x, y) = (span(pair.0, 0), span(pair.1, 1));
    let mut points = Vec::with_capacity(n * n);
    for &vy in &y {
        for &vx in &x {
            let mut p = optimum;
            p[pair.0] = vx;
            p[pair.1] = vy;
            points.push(p);
        }
    }
    let scores = score(&points);
    let rms_deg = scores
        .chunks(n)
        .map(|row| row.iter().map(|r| r.map(|(_, rms)| rms)).collect())
        .collect();
    Map {
        pair,
        x,
        y,
        rms_deg,
        optimum: (optimum[pair.0], optimum[pair.1]),
    }
}

/// Profiles (`points` values each), correlation and map ([`MAP_POINTS`]
/// square) around `optimum`.
pub fn analyse(
    score: Score,
    bounds: &[(f64, f64); 3],
    optimum: [f64; 3],
    rms_deg: f64,
    points: usize,
) -> Identifiability {
    let profiles: Vec<Profile> = (0..3)
        .map(|i| profile(score, bounds, optimum, rms_deg, i, points))
        .collect();
    let hess = hessian(score, bounds, optimum);
    let correlation = correlation(&hess);
    let pair = most_correlated(correlation.as_ref());
    let map = map(score, bounds, optimum, &hess, &profiles, pair, MAP_POINTS);
    Identifiability {
        rms_deg,
        profiles,
        correlation,
        map,
    }
}

#[cfg(test)]
mod tests;
