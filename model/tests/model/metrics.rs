//! The swing metrics of Table 3 and Eq. (6) against closed forms: synthetic
//! trajectories whose knee and shank angles differ from Winter's normal gait
//! by straight lines in time, sampled on an uneven grid, so that every
//! integral over a window has an exact value.

use swingknee_model::metrics::{normal_metrics, swing_metrics, Window, SHANK_VELOCITY_TIME};
use swingknee_model::simulate::{Observed, Trajectory};
use swingknee_model::{GaitTable, NormalGait, SwingConfig};

/// One output point of a synthetic swing (SI units).
#[derive(Debug, Clone, Copy)]
struct Point {
    t: f64,
    knee: f64,
    shank: f64,
    shank_velocity: f64,
}

impl Observed for Point {
    fn t(&self) -> f64 {
        self.t
    }
    fn knee_angle(&self) -> f64 {
        self.knee
    }
    fn shank_angle(&self) -> f64 {
        self.shank
    }
    fn shank_angular_velocity(&self) -> f64 {
        self.shank_velocity
    }
    fn stop_force(&self) -> f64 {
        0.0
    }
    fn knee_rate(&self) -> Option<f64> {
        None
    }
}

/// The knee's difference from normal, rad: 0.02 + 0.1 t (positive).
const KNEE_ERROR: (f64, f64) = (0.02, 0.1);
/// The shank's, rad: -0.01 + 0.05 t (changes sign at 0.2 s).
const SHANK_ERROR: (f64, f64) = (-0.01, 0.05);

fn line((c, d): (f64, f64), t: f64) -> f64 {
    c + d * t
}

/// The integral of (c + d t)^2 over [a, b].
fn integral_of_square((c, d): (f64, f64), a: f64, b: f64) -> f64 {
    ((c + d * b).powi(3) - (c + d * a).powi(3)) / (3.0 * d)
}

fn normal() -> NormalGait {
    GaitTable::winter().normal().unwrap()
}

/// The synthetic swing at `times`; its shank turns at -2 + 3 t rad/s.
fn synthetic(normal: &NormalGait, times: &[f64]) -> Trajectory<Point> {
    let points = times
        .iter()
        .map(|&t| Point {
            t,
            knee: normal.knee(t)[0] + line(KNEE_ERROR, t),
            shank: normal.shank(t)[0] + line(SHANK_ERROR, t),
            shank_velocity: -2.0 + 3.0 * t,
        })
        .collect();
    Trajectory::from_samples(points)
}

/// 0 to 0.36 s, denser at the start, 0.3 s between two points.
fn uneven_grid() -> Vec<f64> {
    let n = 400;
    (0..=n)
        .map(|i| 0.36 * (i as f64 / n as f64).powf(1.2))
        .collect()
}

#[test]
fn the_errors_are_the_window_s_integrals() {
    let normal = normal();
    let grid = uneven_grid();
    assert!(!grid.contains(&SHANK_VELOCITY_TIME));
    let swing = synthetic(&normal, &grid);
    // Ends between output points.
    let (a, b) = (0.0131, 0.344);
    assert!(!grid.contains(&a) && !grid.contains(&b));
    let m = swing_metrics(&swing, &normal, Window { start: a, end: b }).unwrap();
    // |e| is linear, so the trapezoidal rule is exact.
    let mean_abs = line(KNEE_ERROR, 0.5 * (a + b));
    assert!(
        (m.mean_abs_error - mean_abs).abs() < 1e-14,
        "{} vs {mean_abs}",
        m.mean_abs_error
    );
    // (c + d t)^2 is quadratic: the rule's error is at most
    // (b - a) h^2 (2 d^2) / 12 with h the widest interval (1.1 ms here),
    // 1.3e-6 of the knee's integral, and half that of its square root.
    let h = grid.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let rule_error = |(_, d): (f64, f64)| (b - a) * h * h * 2.0 * d * d / 12.0;
    let square = integral_of_square(KNEE_ERROR, a, b);
    let rms = (square / (b - a)).sqrt();
    let rms_bound = rule_error(KNEE_ERROR) / (b - a) / (2.0 * rms);
    assert!(
        (m.rms_error - rms).abs() <= rms_bound,
        "{} vs {rms}",
        m.rms_error
    );
    assert!(
        rms_bound < 1e-6 * rms,
        "the bound is tight enough to matter"
    );
    let objective = integral_of_square(SHANK_ERROR, a, b);
    assert!(
        (m.objective - objective).abs() <= rule_error(SHANK_ERROR),
        "{} vs {objective}",
        m.objective
    );
    assert!(rule_error(SHANK_ERROR) < 1e-4 * objective);
    // The shank's velocity is linear: interpolation is exact.
    let v = m.shank_velocity_at_0_3_s.unwrap();
    assert!((v - (-2.0 + 3.0 * 0.3)).abs() < 1e-14, "{v}");
}

#[test]
fn the_window_lies_inside_the_simulated_time() {
    let normal = normal();
    let swing = synthetic(&normal, &uneven_grid());
    let metrics = |start, end| swing_metrics(&swing, &normal, Window { start, end });
    for (start, end) in [
        (-0.01, 0.3),
        (0.0, 0.37),
        (0.2, 0.2),
        (0.3, 0.2),
        (0.0, 0.3601),
    ] {
        let err = metrics(start, end).unwrap_err().to_string();
        assert!(
            err.contains("inside the simulated time"),
            "[{start}, {end}]: {err}"
        );
    }
    // The whole span is a window, and so is an end a rounding past it.
    let whole = metrics(0.0, 0.36).unwrap();
    let rms = (integral_of_square(KNEE_ERROR, 0.0, 0.36) / 0.36).sqrt();
    assert!((whole.rms_error - rms).abs() < 1e-6 * rms);
    assert!(metrics(0.0, 0.36 * (1.0 + 1e-13)).is_ok());
}

/// The shank's velocity at 0.3 s: a point's own value when one is there
/// (also the last), none before the first point or after the last.
#[test]
fn the_velocity_at_0_3_s_is_a_point_s_or_interpolated() {
    let normal = normal();
    let at = |times: &[f64], velocities: &[f64]| {
        let mut swing = synthetic(&normal, times);
        for (p, &v) in swing.samples.iter_mut().zip(velocities) {
            p.shank_velocity = v;
        }
        let window = Window {
            start: times[0],
            end: times[times.len() - 1],
        };
        swing_metrics(&swing, &normal, window)
            .unwrap()
            .shank_velocity_at_0_3_s
    };
    // On a point after another: its value exactly (interpolating from the
    // point before would give 0.30000000000000004).
    assert_eq!(at(&[0.2, 0.3, 0.32], &[-1.1, 0.3, 0.9]), Some(0.3));
    // On the last point.
    assert_eq!(at(&[0.2, 0.25, 0.3], &[-1.1, 0.5, 0.3]), Some(0.3));
    // Between two points: on the line through them.
    let between = at(&[0.2, 0.28, 0.32], &[0.0, -1.0, 1.0]).unwrap();
    assert!(between.abs() < 1e-14, "{between}");
    // Not simulated.
    assert_eq!(at(&[0.1, 0.2, 0.29], &[1.0, 2.0, 3.0]), None);
    assert_eq!(at(&[0.31, 0.32, 0.34], &[1.0, 2.0, 3.0]), None);
}

/// Winter's own Table 3 figures: the peak is where flexion stops rising (on
/// the 10 us search grid), the swing ends where the knee angle is 0 after
/// it, the first such time; and the same trial 50 ms later gives the same
/// figures 50 ms later (the search spans the samples, wherever they start).
#[test]
fn the_normal_gait_s_peak_and_return_to_extension() {
    let normal = normal();
    let m = normal_metrics(&normal);
    let [peak, rate] = normal.knee(m.time_of_max_flexion);
    assert_eq!(peak, m.max_flexion);
    // |knee''| < 200 rad/s^2 near the peak: within 10 us, |rate| < 2e-3.
    assert!(rate.abs() < 2e-3, "rate at the peak {rate}");
    let (t0, t1) = normal.domain();
    let fine = |i: usize| t0 + i as f64 * 1e-4;
    let highest = (0..)
        .map(fine)
        .take_while(|&t| t <= t1)
        .map(|t| normal.knee(t)[0])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(peak >= highest, "{peak} below a 0.1 ms grid's {highest}");
    let end = m.swing_duration.expect("Winter's knee extends");
    let [at_end, rate_at_end] = normal.knee(end);
    assert!(
        at_end.abs() < 1e-12 && rate_at_end < 0.0,
        "{at_end} {rate_at_end}"
    );
    let flexed = (0..)
        .map(fine)
        .take_while(|&t| t < end - 1e-4)
        .filter(|&t| t > m.time_of_max_flexion)
        .all(|t| normal.knee(t)[0] > 0.0);
    assert!(flexed, "an earlier return to extension");
    assert_eq!(m.shank_velocity_at_0_3_s, normal.shank(0.3)[1]);

    let mut later = GaitTable::winter();
    later.time.iter_mut().for_each(|t| *t += 0.05);
    let later_normal = later.normal().unwrap();
    let shifted = normal_metrics(&later_normal);
    assert!((shifted.max_flexion - m.max_flexion).abs() < 1e-12);
    assert!((shifted.time_of_max_flexion - (m.time_of_max_flexion + 0.05)).abs() < 1e-9);
    let shifted_end = shifted.swing_duration.unwrap();
    assert!(
        (shifted_end - (end + 0.05)).abs() < 1e-9,
        "{shifted_end} vs {end} + 0.05"
    );
    assert!(later_normal.knee(shifted_end)[0].abs() < 1e-12);
    assert_eq!(shifted.shank_velocity_at_0_3_s, later_normal.shank(0.3)[1]);
}

/// A simulated swing's metrics are those of the same points read through
/// another [`Observed`] (the fields by their meaning): the samples hand out
/// their knee angle, shank angle and shank velocity.
#[test]
fn a_simulated_swing_s_points_are_read_by_their_meaning() {
    let gait = GaitTable::winter();
    let normal = gait.normal().unwrap();
    let swing = crate::common::winter_swing(&SwingConfig::default());
    let points = Trajectory::from_samples(
        swing
            .samples
            .iter()
            .map(|s| Point {
                t: s.state.t,
                knee: s.loads.knee_angle,
                shank: s.state.shank_angle,
                shank_velocity: s.state.shank_angular_velocity,
            })
            .collect(),
    );
    let window = swingknee_model::metrics::DEFAULT_WINDOW;
    let (a, b) = (
        swing_metrics(&swing, &normal, window).unwrap(),
        swing_metrics(&points, &normal, window).unwrap(),
    );
    assert_eq!(
        (
            a.rms_error,
            a.mean_abs_error,
            a.objective,
            a.shank_velocity_at_0_3_s
        ),
        (
            b.rms_error,
            b.mean_abs_error,
            b.objective,
            b.shank_velocity_at_0_3_s
        )
    );
    assert!(a.objective > 0.0 && a.shank_velocity_at_0_3_s.unwrap() != 0.0);
}

/// The events read from points: the peak is where the flexion first
/// reaches its largest value; a knee that starts at full extension and
/// stays in the stop has not returned to it; one that falls from flexion
/// onto 0 has, at that point.
#[test]
fn events_from_points_take_the_first_peak_and_a_return_from_flexion() {
    let events = |knees: &[f64]| {
        let points = knees
            .iter()
            .enumerate()
            .map(|(i, &knee)| Point {
                t: 0.01 * i as f64,
                knee,
                shank: 0.0,
                shank_velocity: -1.0 - i as f64,
            })
            .collect();
        Trajectory::from_samples(points).events
    };
    assert_eq!(events(&[0.1, 0.5, 0.5, 0.2]).max_flexion, (0.5, 0.01));
    assert_eq!(events(&[0.0, -0.01, -0.02]).full_extension, None);
    let back = events(&[0.3, 0.0, -0.1]).full_extension.unwrap();
    assert_eq!((back.t, back.shank_angular_velocity), (0.01, -2.0));
}
