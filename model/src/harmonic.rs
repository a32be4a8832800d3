//! The paper's Eq. (7): a one-harmonic fit of the thigh angle,
//! `theta_t(t) = p1 + p2 sin(w t) + p3 cos(w t)`.
//!
//! Eq. (7) leaves p1, p2, p3 and w open. Over the swing window alone a free `w`
//! degenerates (the error keeps falling as w -> 0, where the harmonic mimics a
//! polynomial with huge coefficients: docs/model.md, note 7), so `w` is tied to the
//! gait, `w = 2 pi / stride period` (Winter's stride: 0.9867 s, w = 6.368 rad/s),
//! and p1, p2, p3 are fitted by linear least squares over the swing samples.

use nalgebra::{DMatrix, DVector};

use crate::ModelError;

/// Coefficients of Eq. (7). Angles in rad, w in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicFit {
    /// Mean p1, rad.
    pub p1: f64,
    /// Sine amplitude p2, rad.
    pub p2: f64,
    /// Cosine amplitude p3, rad.
    pub p3: f64,
    /// Angular frequency w, rad/s.
    pub w: f64,
    /// Root mean square residual of the fit over its samples, rad.
    pub rms_residual: f64,
}

impl HarmonicFit {
    /// Least-squares fit of p1, p2, p3 to `(time, angle)` at the fixed `w`.
    pub fn fit(time: &[f64], angle: &[f64], w: f64) -> Result<Self, ModelError> {
        crate::params::positive("w", w)?;
        if time.len() != angle.len() || time.len() < 3 {
            return Err(ModelError::BadSamples(format!(
                "a harmonic fit needs at least 3 (time, angle) pairs, got {} and {}",
                time.len(),
                angle.len()
            )));
        }
        let a = DMatrix::from_fn(time.len(), 3, |r, c| match c {
            0 => 1.0,
            1 => (w * time[r]).sin(),
            _ => (w * time[r]).cos(),
        });
        let y = DVector::from_column_slice(angle);
        let p = a
            .clone()
            .svd(true, true)
            .solve(&y, 1e-12)
            .map_err(|e| ModelError::BadSamples(format!("harmonic fit failed: {e}")))?;
        let residual = &a * &p - &y;
        Ok(Self {
            p1: p[0],
            p2: p[1],
            p3: p[2],
            w,
            rms_residual: (residual.norm_squared() / time.len() as f64).sqrt(),
        })
    }

    /// Angle (rad), angular velocity (rad/s) and acceleration (rad/s^2) at `t`.
    pub fn evaluate(&self, t: f64) -> [f64; 3] {
        let (s, c) = (self.w * t).sin_cos();
        let w = self.w;
        [
            self.p1 + self.p2 * s + self.p3 * c,
            w * (self.p2 * c - self.p3 * s),
            -w * w * (self.p2 * s + self.p3 * c),
        ]
    }

    /// The angle's third (rad/s^3) and fourth (rad/s^4) derivatives at `t`.
    pub fn higher_derivatives(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.w * t).sin_cos();
        let w2 = self.w * self.w;
        [
            -w2 * self.w * (self.p2 * c - self.p3 * s),
            w2 * w2 * (self.p2 * s + self.p3 * c),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exact_harmonic() {
        let w = 6.0;
        let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.02).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 0.1 - 0.3 * (w * t).sin() + 0.2 * (w * t).cos())
            .collect();
        let f = HarmonicFit::fit(&t, &y, w).unwrap();
        assert!(
            (f.p1 - 0.1).abs() < 1e-12 && (f.p2 + 0.3).abs() < 1e-12 && (f.p3 - 0.2).abs() < 1e-12
        );
        assert!(f.rms_residual < 1e-12);
        // Derivatives against central differences.
        let h = 1e-5;
        let d = (f.evaluate(0.1 + h)[0] - f.evaluate(0.1 - h)[0]) / (2.0 * h);
        assert!((d - f.evaluate(0.1)[1]).abs() < 1e-8);
        let dd = (f.evaluate(0.1 + h)[1] - f.evaluate(0.1 - h)[1]) / (2.0 * h);
        assert!((dd - f.evaluate(0.1)[2]).abs() < 1e-7);
    }

    /// Three samples determine the three coefficients; fewer, or times and
    /// angles of different lengths, are refused by name.
    #[test]
    fn three_samples_at_least_and_as_many_angles_as_times() {
        let w = 6.0f64;
        let t = [0.0, 0.1, 0.2, 0.3];
        let y: Vec<f64> = t.iter().map(|&t| 0.1 + 0.2 * (w * t).cos()).collect();
        let three = HarmonicFit::fit(&t[..3], &y[..3], w).unwrap();
        assert!((three.p1 - 0.1).abs() < 1e-12 && (three.p3 - 0.2).abs() < 1e-12);
        for (times, angles) in [(&t[..2], &y[..2]), (&t[..], &y[..3]), (&t[..3], &y[..])] {
            let err = HarmonicFit::fit(times, angles, w).unwrap_err().to_string();
            assert!(err.contains("at least 3 (time, angle) pairs"), "{err}");
        }
    }
}
