//! The thigh motion splined with *natural* end conditions (second derivative
//! zero at both ends) instead of the model's not-a-knot ones: one row of the
//! error budget, which asks how much the end condition of the thigh data
//! moves the fit. Written here because it is a dozen lines of a textbook
//! tridiagonal solve (Press et al., Numerical Recipes, sec. 3.3), and the
//! model's own spline offers only not-a-knot, by design.

use swingknee_model::{GaitTable, ThighInputs, ThighMotion};

use crate::DriverError;

/// A natural cubic spline through `(x_i, y_i)`.
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl NaturalSpline {
    /// Fits the spline (at least 3 strictly increasing knots).
    pub fn new(x: &[f64], y: &[f64]) -> Result<Self, DriverError> {
        let n = x.len();
        if n < 3 || y.len() != n || x.windows(2).any(|w| w[1].is_nan() || w[1] <= w[0]) {
            return Err(DriverError::Usage(
                "a natural spline needs at least 3 strictly increasing knots".into(),
            ));
        }
        // Thomas algorithm on the interior second derivatives.
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let mut diag = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        for i in 1..n - 1 {
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
        }
        for i in 2..n - 1 {
            let w = h[i - 1] / diag[i - 1];
            diag[i] -= w * h[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut m = vec![0.0; n];
        for i in (1..n - 1).rev() {
            m[i] = (rhs[i] - h[i] * m[i + 1]) / diag[i];
        }
        Ok(Self {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
        })
    }

    /// Value, first and second derivative at `t` (the end cubics extended).
    pub fn evaluate(&self, t: f64) -> [f64; 3] {
        let i = self
            .x
            .partition_point(|&k| k <= t)
            .clamp(1, self.x.len() - 1)
            - 1;
        let h = self.x[i + 1] - self.x[i];
        let a = (self.x[i + 1] - t) / h;
        let b = (t - self.x[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        [
            a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1,
            a * m0 + b * m1,
        ]
    }
}

/// A gait table's thigh angle and hip accelerations on natural splines.
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalThigh {
    angle: NaturalSpline,
    hip_x: NaturalSpline,
    hip_y: NaturalSpline,
}

impl NaturalThigh {
    /// The splines of `gait`'s columns.
    pub fn new(gait: &GaitTable) -> Result<Self, DriverError> {
        Ok(Self {
            angle: NaturalSpline::new(&gait.time, &gait.thigh_angle)?,
            hip_x: NaturalSpline::new(&gait.time, &gait.hip_acceleration_x)?,
            hip_y: NaturalSpline::new(&gait.time, &gait.hip_acceleration_y)?,
        })
    }
}

impl ThighMotion for NaturalThigh {
    fn at(&self, t: f64) -> ThighInputs {
        let [angle, angular_velocity, angular_acceleration] = self.angle.evaluate(t);
        ThighInputs {
            angle,
            angular_velocity,
            angular_acceleration,
            hip_acceleration_x: self.hip_x.evaluate(t)[0],
            hip_acceleration_y: self.hip_y.evaluate(t)[0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_with_zero_end_curvature_and_interpolates() {
        // y = x^3 - 3 x^2 on [0, 2] has y'' = 6x - 6: not natural. A linear
        // function is reproduced exactly, and every spline interpolates.
        let x = [0.0, 0.3, 0.9, 1.4, 2.0];
        let line: Vec<f64> = x.iter().map(|v| 2.0 * v - 1.0).collect();
        let s = NaturalSpline::new(&x, &line).unwrap();
        for t in [0.1, 0.75, 1.9] {
            let [v, d, dd] = s.evaluate(t);
            assert!((v - (2.0 * t - 1.0)).abs() < 1e-14);
            assert!((d - 2.0).abs() < 1e-13 && dd.abs() < 1e-12);
        }
        let cubic: Vec<f64> = x.iter().map(|v| v * v * v - 3.0 * v * v).collect();
        let s = NaturalSpline::new(&x, &cubic).unwrap();
        for (xi, yi) in x.iter().zip(&cubic) {
            assert!((s.evaluate(*xi)[0] - yi).abs() < 1e-13);
        }
        assert!(s.evaluate(0.0)[2].abs() < 1e-12 && s.evaluate(2.0)[2].abs() < 1e-12);
        // Continuity of the first derivative across an interior knot.
        let left = s.evaluate(0.9 - 1e-9)[1];
        let right = s.evaluate(0.9 + 1e-9)[1];
        assert!((left - right).abs() < 1e-7);
    }
}
