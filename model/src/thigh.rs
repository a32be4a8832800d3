//! The prescribed thigh motion and the sources it can come from.
//!
//! Angles are measured from the downward vertical, positive forward (knee
//! anterior of the hip: counter-clockwise seen from the subject's right with +x
//! forward and +y up), in rad; hip accelerations in the world frame, m/s^2, y up.

use crate::spline::CubicSpline;
use crate::ModelError;

/// What the shank's equation of motion needs from the thigh at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThighInputs {
    /// Thigh angle theta_t, rad.
    pub angle: f64,
    /// Thigh angular velocity, rad/s.
    pub angular_velocity: f64,
    /// Thigh angular acceleration, rad/s^2.
    pub angular_acceleration: f64,
    /// Hip (greater trochanter) horizontal acceleration, m/s^2, forward positive.
    pub hip_acceleration_x: f64,
    /// Hip vertical acceleration, m/s^2, up positive.
    pub hip_acceleration_y: f64,
}

impl ThighInputs {
    /// The first field that is not finite, by its FMU variable name.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("thigh_angle", self.angle),
            ("thigh_angular_velocity", self.angular_velocity),
            ("thigh_angular_acceleration", self.angular_acceleration),
            ("hip_acceleration_x", self.hip_acceleration_x),
            ("hip_acceleration_y", self.hip_acceleration_y),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

/// A thigh motion known at any time t (s, from toe-off).
pub trait ThighMotion {
    /// The thigh's state and the hip's acceleration at time `t`.
    fn at(&self, t: f64) -> ThighInputs;
    /// The first time after `t` (s) where the motion is less smooth than
    /// elsewhere (a spline's knot, where the thigh's jerk and the hip's
    /// acceleration rate jump), if any: an error-controlled integrator steps
    /// onto it instead of across ([`crate::adaptive`]). None by default (a
    /// smooth motion).
    fn next_knot(&self, t: f64) -> Option<f64> {
        let _ = t;
        None
    }
    /// Whether an integrator may keep work done beyond the end of a step
    /// for the next one: true (the default) for a motion fixed in advance
    /// (data, a formula), which the caller passes unchanged at every step;
    /// false for one the caller builds anew for each step (an FMI master's
    /// inputs, [`ExtrapolatedInputs`]), which is then integrated to each
    /// step's end exactly.
    fn looks_ahead(&self) -> bool {
        true
    }
}

impl<M: ThighMotion + ?Sized> ThighMotion for &M {
    fn at(&self, t: f64) -> ThighInputs {
        (**self).at(t)
    }
    fn next_knot(&self, t: f64) -> Option<f64> {
        (**self).next_knot(t)
    }
    fn looks_ahead(&self) -> bool {
        (**self).looks_ahead()
    }
}

/// A thigh motion whose fields' time derivatives are known exactly: what a
/// gait model can give a master that passes input derivatives (FMI 2.0's
/// fmi2GetRealOutputDerivatives to fmi2SetRealInputDerivatives).
pub trait ThighRates: ThighMotion {
    /// The first and second time derivatives of each field of
    /// [`ThighMotion::at`] at `t` (the angle's are the angular velocity and
    /// acceleration; units per s and per s^2).
    fn rates(&self, t: f64) -> [ThighInputs; 2];
}

impl<M: ThighRates + ?Sized> ThighRates for &M {
    fn rates(&self, t: f64) -> [ThighInputs; 2] {
        (**self).rates(t)
    }
}

/// Thigh angle and hip accelerations interpolated from samples with not-a-knot
/// cubic splines (scipy's `CubicSpline` default). The angular velocity and
/// acceleration are the angle spline's derivatives; beyond the samples the end
/// cubics are extended, as scipy does.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledThigh {
    angle: CubicSpline,
    hip_x: CubicSpline,
    hip_y: CubicSpline,
}

impl SampledThigh {
    /// Splines the samples (times in s, strictly increasing; angle in rad; hip
    /// accelerations in m/s^2).
    pub fn new(
        time: &[f64],
        angle: &[f64],
        hip_acceleration_x: &[f64],
        hip_acceleration_y: &[f64],
    ) -> Result<Self, ModelError> {
        Ok(Self {
            angle: CubicSpline::not_a_knot(time, angle)?,
            hip_x: CubicSpline::not_a_knot(time, hip_acceleration_x)?,
            hip_y: CubicSpline::not_a_knot(time, hip_acceleration_y)?,
        })
    }

    /// The time span of the samples, s.
    pub fn domain(&self) -> (f64, f64) {
        self.angle.domain()
    }
}

impl ThighMotion for SampledThigh {
    #[inline]
    fn at(&self, t: f64) -> ThighInputs {
        // The three splines share their knots (one time column): one search.
        let i = self.angle.interval(t);
        let [angle, angular_velocity, angular_acceleration] = self.angle.evaluate_piece(i, t);
        ThighInputs {
            angle,
            angular_velocity,
            angular_acceleration,
            hip_acceleration_x: self.hip_x.value_piece(i, t),
            hip_acceleration_y: self.hip_y.value_piece(i, t),
        }
    }
    /// The splines' next interior knot (they share one time column; the
    /// end cubics extend past the ends, so those are not knots).
    fn next_knot(&self, t: f64) -> Option<f64> {
        self.angle.next_interior_knot(t)
    }
}

impl ThighRates for SampledThigh {
    /// Within a piece the splines are cubics: exact derivatives, the fourth
    /// of the angle 0 (at a knot the third jumps; this is the right-hand one).
    fn rates(&self, t: f64) -> [ThighInputs; 2] {
        let i = self.angle.interval(t);
        let [_, velocity, acceleration] = self.angle.evaluate_piece(i, t);
        let jerk = self.angle.third_derivative_piece(i);
        let [_, hx1, hx2] = self.hip_x.evaluate_piece(i, t);
        let [_, hy1, hy2] = self.hip_y.evaluate_piece(i, t);
        [
            ThighInputs {
                angle: velocity,
                angular_velocity: acceleration,
                angular_acceleration: jerk,
                hip_acceleration_x: hx1,
                hip_acceleration_y: hy1,
            },
            ThighInputs {
                angle: acceleration,
                angular_velocity: jerk,
                angular_acceleration: 0.0,
                hip_acceleration_x: hx2,
                hip_acceleration_y: hy2,
            },
        ]
    }
}

/// The paper's Eq. (7) one-harmonic thigh angle,
/// `theta_t(t) = p1 + p2 sin(w t) + p3 cos(w t)`, with its exact derivatives,
/// and the hip accelerations of another source (the measured ones).
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicThigh<H> {
    /// The fitted coefficients.
    pub fit: crate::HarmonicFit,
    /// Where the hip accelerations come from.
    pub hip: H,
}

impl<H: ThighMotion> ThighMotion for HarmonicThigh<H> {
    fn at(&self, t: f64) -> ThighInputs {
        let [angle, angular_velocity, angular_acceleration] = self.fit.evaluate(t);
        let hip = self.hip.at(t);
        ThighInputs {
            angle,
            angular_velocity,
            angular_acceleration,
            ..hip
        }
    }
    fn next_knot(&self, t: f64) -> Option<f64> {
        self.hip.next_knot(t)
    }
    fn looks_ahead(&self) -> bool {
        self.hip.looks_ahead()
    }
}

impl<H: ThighRates> ThighRates for HarmonicThigh<H> {
    fn rates(&self, t: f64) -> [ThighInputs; 2] {
        let [_, velocity, acceleration] = self.fit.evaluate(t);
        let [jerk, snap] = self.fit.higher_derivatives(t);
        let [hip1, hip2] = self.hip.rates(t);
        [
            ThighInputs {
                angle: velocity,
                angular_velocity: acceleration,
                angular_acceleration: jerk,
                ..hip1
            },
            ThighInputs {
                angle: acceleration,
                angular_velocity: jerk,
                angular_acceleration: snap,
                ..hip2
            },
        ]
    }
}

/// Deviated thigh motion (the paper's robustness study): amplitude scale A_s and
/// frequency scale F_s applied as `theta_t(t) = A_s theta(F_s t)`, consistently
/// to its derivatives (`A_s F_s theta'`, `A_s F_s^2 theta''`). The hip
/// accelerations are time-scaled the same way, `F_s^2 a_h(F_s t)`, as if the
/// whole gait were replayed at F_s times the speed; amplitude scaling leaves
/// them as measured. For Eq. (7) this is exactly the paper's
/// `A_s (p1 + p2 sin(F_s w t) + p3 cos(F_s w t))`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaled<M> {
    /// The undeviated motion.
    pub inner: M,
    /// A_s (dimensionless, > 0).
    pub amplitude: f64,
    /// F_s (dimensionless, > 0).
    pub frequency: f64,
}

impl<M> Scaled<M> {
    /// Checks that both factors are positive and finite.
    pub fn new(inner: M, amplitude: f64, frequency: f64) -> Result<Self, ModelError> {
        crate::params::positive("amplitude_scale", amplitude)?;
        crate::params::positive("frequency_scale", frequency)?;
        Ok(Self {
            inner,
            amplitude,
            frequency,
        })
    }
}

impl<M: ThighMotion> ThighMotion for Scaled<M> {
    fn at(&self, t: f64) -> ThighInputs {
        let (a, f) = (self.amplitude, self.frequency);
        let u = self.inner.at(f * t);
        ThighInputs {
            angle: a * u.angle,
            angular_velocity: a * f * u.angular_velocity,
            angular_acceleration: a * f * f * u.angular_acceleration,
            hip_acceleration_x: f * f * u.hip_acceleration_x,
            hip_acceleration_y: f * f * u.hip_acceleration_y,
        }
    }
    fn next_knot(&self, t: f64) -> Option<f64> {
        let f = self.frequency;
        self.inner.next_knot(f * t).map(|k| k / f)
    }
    fn looks_ahead(&self) -> bool {
        self.inner.looks_ahead()
    }
}

impl<M: ThighRates> ThighRates for Scaled<M> {
    /// The chain rule on `A_s theta(F_s t)`: the n-th rate of a field that
    /// carries `F_s^k` gains `F_s^n`.
    fn rates(&self, t: f64) -> [ThighInputs; 2] {
        let (a, f) = (self.amplitude, self.frequency);
        let scale = |u: ThighInputs, n: i32| ThighInputs {
            angle: a * f.powi(n) * u.angle,
            angular_velocity: a * f.powi(n + 1) * u.angular_velocity,
            angular_acceleration: a * f.powi(n + 2) * u.angular_acceleration,
            hip_acceleration_x: f.powi(n + 2) * u.hip_acceleration_x,
            hip_acceleration_y: f.powi(n + 2) * u.hip_acceleration_y,
        };
        let [r1, r2] = self.inner.rates(f * t);
        [scale(r1, 1), scale(r2, 2)]
    }
}

/// Inputs given at one instant `t0` with their time derivatives, extrapolated
/// as polynomials within a step: what an FMI master provides through
/// fmi2SetReal and fmi2SetRealInputDerivatives. The angle is
/// `angle + angle_rate (t - t0) + angle_rate2 (t - t0)^2 / 2`; the other inputs
/// take their first derivative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExtrapolatedInputs {
    /// The values at `t0`.
    pub at_t0: ThighInputs,
    /// First time derivatives of each input at `t0`.
    pub rate: ThighInputs,
    /// Second time derivative of each input at `t0`.
    pub rate2: ThighInputs,
    /// The time the values refer to, s.
    pub t0: f64,
}

impl ThighMotion for ExtrapolatedInputs {
    /// An expansion about one communication point, valid for that step only.
    fn looks_ahead(&self) -> bool {
        false
    }
    fn at(&self, t: f64) -> ThighInputs {
        let dt = t - self.t0;
        let e = |v: f64, r: f64, r2: f64| v + dt * (r + 0.5 * dt * r2);
        let (v, r, r2) = (&self.at_t0, &self.rate, &self.rate2);
        ThighInputs {
            angle: e(v.angle, r.angle, r2.angle),
            angular_velocity: e(v.angular_velocity, r.angular_velocity, r2.angular_velocity),
            angular_acceleration: e(
                v.angular_acceleration,
                r.angular_acceleration,
                r2.angular_acceleration,
            ),
            hip_acceleration_x: e(
                v.hip_acceleration_x,
                r.hip_acceleration_x,
                r2.hip_acceleration_x,
            ),
            hip_acceleration_y: e(
                v.hip_acceleration_y,
                r.hip_acceleration_y,
                r2.hip_acceleration_y,
            ),
        }
    }
}

#[cfg(test)]
mod tests;
