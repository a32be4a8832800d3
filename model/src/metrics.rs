//! The paper's Table 3 metrics of a swing, and the objective of Eq. (6).
//!
//! Definitions (docs/model.md, note 5): maximum knee flexion; swing duration = time
//! from toe-off until the knee first returns to full extension; shank angular
//! velocity at t = 0.3 s (world frame, positive forward); the knee-angle error
//! against the normal trajectory over a window (default 0 to 0.344 s) as RMS,
//! `sqrt(1/T int e^2 dt)`, and mean absolute value, `1/T int |e| dt`; and Eq. (6),
//! `R = int (theta_s,normal - theta_s)^2 dt` over the same window (rad^2 s).
//! Integrals use the trapezoidal rule on the trajectory's output points, with the
//! window's ends interpolated linearly.

use crate::gait_data::NormalGait;
use crate::simulate::{Observed, Trajectory};
use crate::ModelError;

/// The time at which the paper reports the shank velocity, s.
pub const SHANK_VELOCITY_TIME: f64 = 0.3;

/// The paper's fitted window, s from toe-off.
pub const DEFAULT_WINDOW: Window = Window {
    start: 0.0,
    end: 0.344,
};

/// A time window, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start, s.
    pub start: f64,
    /// End, s.
    pub end: f64,
}

/// A swing's metrics. Angles in rad, times in s, velocities in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingMetrics {
    /// Largest knee flexion, rad.
    pub max_flexion: f64,
    /// When it happens, s.
    pub time_of_max_flexion: f64,
    /// Toe-off to the first return to full extension, s (`None`: not within the
    /// simulated time).
    pub swing_duration: Option<f64>,
    /// Shank angular velocity at t = 0.3 s, rad/s (`None`: not simulated).
    pub shank_velocity_at_0_3_s: Option<f64>,
    /// Shank angular velocity at full extension, rad/s.
    pub shank_velocity_at_extension: Option<f64>,
    /// Peak extension-stop force, N.
    pub peak_stop_force: f64,
    /// RMS knee-angle difference from normal over the window, rad.
    pub rms_error: f64,
    /// Mean absolute knee-angle difference from normal over the window, rad.
    pub mean_abs_error: f64,
    /// Eq. (6): integral of the squared shank-angle error, rad^2 s.
    pub objective: f64,
}

/// Metrics of a simulated swing against the normal gait over `window`.
pub fn swing_metrics<S: Observed>(
    trajectory: &Trajectory<S>,
    normal: &NormalGait,
    window: Window,
) -> Result<SwingMetrics, ModelError> {
    let s = &trajectory.samples;
    let (first, last) = (s[0].t(), s[s.len() - 1].t());
    if !(window.start >= first && window.end <= last * (1.0 + 1e-12) && window.end > window.start) {
        return Err(ModelError::InvalidParameter {
            name: "window end",
            value: window.end,
            reason: "the window must lie inside the simulated time",
        });
    }
    // The normal trajectory once per sample (not once per integral and end).
    let knee_err: Vec<f64> = s
        .iter()
        .map(|x| x.knee_angle() - normal.knee(x.t())[0])
        .collect();
    let shank_err: Vec<f64> = s
        .iter()
        .map(|x| x.shank_angle() - normal.shank(x.t())[0])
        .collect();
    let length = window.end - window.start;
    let square = integrate(s, window, |i| knee_err[i].powi(2));
    let abs = integrate(s, window, |i| knee_err[i].abs());
    let e = trajectory.events;
    Ok(SwingMetrics {
        max_flexion: e.max_flexion.0,
        time_of_max_flexion: e.max_flexion.1,
        swing_duration: e.full_extension.map(|f| f.t),
        shank_velocity_at_0_3_s: interpolate(s, SHANK_VELOCITY_TIME, |x| {
            x.shank_angular_velocity()
        }),
        shank_velocity_at_extension: e.full_extension.map(|f| f.shank_angular_velocity),
        peak_stop_force: e.peak_stop_force,
        rms_error: (square / length).sqrt(),
        mean_abs_error: abs / length,
        objective: integrate(s, window, |i| shank_err[i].powi(2)),
    })
}

/// Trapezoidal integral over the samples within `window` of `f(i)`, the
/// integrand at sample `i`.
fn integrate<S: Observed>(s: &[S], window: Window, f: impl Fn(usize) -> f64) -> f64 {
    let mut total = 0.0;
    for (i, pair) in s.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let (ta, tb) = (a.t(), b.t());
        let (lo, hi) = (ta.max(window.start), tb.min(window.end));
        if hi <= lo {
            continue;
        }
        let (fa, fb) = (f(i), f(i + 1));
        let at = |t: f64| fa + (fb - fa) * (t - ta) / (tb - ta);
        total += 0.5 * (at(lo) + at(hi)) * (hi - lo);
    }
    total
}

/// Linear interpolation of `f` at time `t` (`None` outside the samples).
fn interpolate<S: Observed>(s: &[S], t: f64, f: impl Fn(&S) -> f64) -> Option<f64> {
    let i = s.partition_point(|x| x.t() < t);
    if i == s.len() {
        return None;
    }
    if s[i].t() == t || i == 0 {
        return (s[i].t() == t).then(|| f(&s[i]));
    }
    let (a, b) = (&s[i - 1], &s[i]);
    Some(f(a) + (f(b) - f(a)) * (t - a.t()) / (b.t() - a.t()))
}

/// The normal gait's own Table 3 figures, from its splines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalMetrics {
    /// Largest knee flexion, rad.
    pub max_flexion: f64,
    /// When, s.
    pub time_of_max_flexion: f64,
    /// First return to full extension after the peak, s (`None`: not within the data).
    pub swing_duration: Option<f64>,
    /// Shank angular velocity at 0.3 s, rad/s.
    pub shank_velocity_at_0_3_s: f64,
}

/// Peak and return to extension found on a 10 us grid, refined by bisection.
pub fn normal_metrics(normal: &NormalGait) -> NormalMetrics {
    let (t0, t1) = normal.domain();
    let n = ((t1 - t0) / 1e-5).ceil() as usize;
    let knee = |t: f64| normal.knee(t)[0];
    let grid = |i: usize| (t0 + i as f64 * (t1 - t0) / n as f64).min(t1);
    let peak = (0..=n)
        .map(grid)
        .max_by(|a, b| knee(*a).total_cmp(&knee(*b)))
        .unwrap_or(t0);
    let crossing = (0..n)
        .map(grid)
        .find(|&t| t > peak && knee(t) > 0.0 && knee(t + (t1 - t0) / n as f64) <= 0.0);
    let swing_duration = crossing.map(|mut lo| {
        let mut hi = lo + (t1 - t0) / n as f64;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if knee(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    });
    NormalMetrics {
        max_flexion: knee(peak),
        time_of_max_flexion: peak,
        swing_duration,
        shank_velocity_at_0_3_s: normal.shank(SHANK_VELOCITY_TIME)[1],
    }
}
