//! Thigh velocity and acceleration estimated from thigh-angle samples alone,
//! for FMI masters that connect only the angle.
//!
//! A quadratic through the last three (time, angle) samples gives the angle,
//! velocity and acceleration at the newest sample (exact for a quadratic;
//! error O(h) in the acceleration and O(h^2) in the velocity for a smooth
//! signal sampled every h). With two samples the velocity is their slope and
//! the acceleration 0; with one, both are 0.
//!
//! Samples closer in time than [`SAME_INSTANT`] count as one instant: a
//! difference over so short a time is rounding and the master's timing, not
//! the angle's rate (an angle change of 0.1 rad 1e-9 s apart would read as
//! 1e8 rad/s and, with a sample 1 ms earlier, 2e11 rad/s2).

/// Samples whose times differ by at most this, relative to max(|t|, 1 s),
/// are the same instant: ten times the 1e-9 to which the FMU matches a
/// master's communication points to its own time.
pub const SAME_INSTANT: f64 = 1e-8;

/// The last three distinct samples, oldest first.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AngleHistory {
    samples: [(f64, f64); 3],
    len: usize,
}

impl AngleHistory {
    /// Records `angle` (rad) at time `t` (s). A sample at the
    /// [same instant](SAME_INSTANT) as the newest replaces its angle; an older
    /// one is ignored.
    pub fn push(&mut self, t: f64, angle: f64) {
        if self.len > 0 {
            let newest = &mut self.samples[self.len - 1];
            if (t - newest.0).abs() <= SAME_INSTANT * t.abs().max(1.0) {
                newest.1 = angle;
                return;
            }
            if t < newest.0 {
                return;
            }
        }
        if self.len == 3 {
            self.samples.rotate_left(1);
            self.samples[2] = (t, angle);
        } else {
            self.samples[self.len] = (t, angle);
            self.len += 1;
        }
    }

    /// Forgets every sample.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// The samples, oldest first.
    pub fn samples(&self) -> &[(f64, f64)] {
        &self.samples[..self.len]
    }

    /// Restores from samples (oldest first, at most three).
    pub fn from_samples(samples: &[(f64, f64)]) -> Self {
        let mut h = Self::default();
        for &(t, a) in samples.iter().take(3) {
            h.push(t, a);
        }
        h
    }

    /// Angle, velocity and acceleration at the newest sample, as
    /// `(angle, angular_velocity, angular_acceleration)`; `None` when empty.
    pub fn estimate(&self) -> Option<(f64, f64, f64)> {
        match self.samples() {
            [] => None,
            [(_, a)] => Some((*a, 0.0, 0.0)),
            [(t0, a0), (t1, a1)] => Some((*a1, (a1 - a0) / (t1 - t0), 0.0)),
            [(t0, a0), (t1, a1), (t2, a2)] => {
                // Newton form of the interpolating quadratic, derivatives at t2.
                let d01 = (a1 - a0) / (t1 - t0);
                let d12 = (a2 - a1) / (t2 - t1);
                let curvature = 2.0 * (d12 - d01) / (t2 - t0);
                Some((*a2, d12 + 0.5 * curvature * (t2 - t1), curvature))
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_a_quadratic() {
        let f = |t: f64| 0.3 - 2.0 * t + 4.0 * t * t;
        let mut h = AngleHistory::default();
        for t in [0.0, 0.001, 0.0025, 0.004] {
            h.push(t, f(t));
        }
        let (a, v, acc) = h.estimate().unwrap();
        assert!((a - f(0.004)).abs() < 1e-15);
        assert!((v - (-2.0 + 8.0 * 0.004)).abs() < 1e-9);
        assert!((acc - 8.0).abs() < 1e-6);
    }

    #[test]
    fn second_order_velocity_on_a_sine() {
        let err = |h: f64| {
            let mut hist = AngleHistory::default();
            for i in 0..3 {
                let t = 0.1 + i as f64 * h;
                hist.push(t, (6.0 * t).sin());
            }
            let t = 0.1 + 2.0 * h;
            (hist.estimate().unwrap().1 - 6.0 * (6.0 * t).cos()).abs()
        };
        let order = (err(2e-3) / err(1e-3)).log2();
        assert!((1.8..2.2).contains(&order), "order {order}");
    }

    #[test]
    fn same_time_replaces_and_older_is_ignored() {
        let mut h = AngleHistory::default();
        h.push(0.0, 1.0);
        h.push(0.0, 2.0);
        h.push(-1.0, 5.0);
        assert_eq!(h.samples(), &[(0.0, 2.0)]);
    }

    #[test]
    fn one_or_two_samples_and_the_samples_round_trip() {
        let mut h = AngleHistory::default();
        assert_eq!(h.estimate(), None);
        h.push(0.01, 0.5);
        assert_eq!(h.estimate(), Some((0.5, 0.0, 0.0)));
        h.push(0.012, 0.54);
        let (a, v, acc) = h.estimate().unwrap();
        assert_eq!((a, acc), (0.54, 0.0));
        assert!((v - 20.0).abs() < 1e-9, "{v}");
        h.push(0.015, 0.6);
        let copy = AngleHistory::from_samples(h.samples());
        assert_eq!(copy, h);
        h.clear();
        assert_eq!((h.samples().len(), h.estimate()), (0, None));
    }

    #[test]
    fn samples_closer_than_an_instant_are_one() {
        // 1e-9 s after a sample at 0.002 s (the FMU's communication-point
        // tolerance): the same instant; 1e-7 s after: a new sample.
        let mut h = AngleHistory::default();
        h.push(0.001, 0.0);
        h.push(0.002, 0.1);
        h.push(0.002 + 1e-9, 0.3);
        assert_eq!(h.samples(), &[(0.001, 0.0), (0.002, 0.3)]);
        let (_, v, a) = h.estimate().unwrap();
        assert!((v - 300.0).abs() < 1e-9, "{v}");
        assert_eq!(a, 0.0);
        h.push(0.002 + 1e-7, 0.4);
        assert_eq!(h.samples().len(), 3);
        // At 1000 s the instant is 1e-5 s wide.
        let mut late = AngleHistory::default();
        late.push(1000.0, 0.0);
        late.push(1000.0 + 5e-6, 1.0);
        assert_eq!(late.samples(), &[(1000.0, 1.0)]);
    }
}
