//! Damper geometry: its length and moment arm as functions of the knee angle.
//!
//! The thigh pin sits a distance `s` posterior of the knee, perpendicular to the
//! thigh; the shank pin a distance `b` below the knee on the shank line. The angle
//! between the two offsets at the knee is 90 deg - theta_k, so (law of cosines)
//!
//! ```text
//! x(theta_k) = sqrt(s^2 + b^2 - 2 s b sin(theta_k))
//! ```
//!
//! (the paper's Eq. (2) lacks the square on b/s; docs/model.md, note 1). Flexion
//! (theta_k > 0) shortens the damper. Its moment arm about the knee is
//! `r(theta_k) = -dx/dtheta_k = s b cos(theta_k) / x`, so a tension T (pins pulled
//! together) produces the flexion torque `T r`.

use crate::LegParams;

/// Damper length x, m, at knee flexion `knee_angle` (rad).
pub fn damper_length(leg: &LegParams, knee_angle: f64) -> f64 {
    length_and_arm(leg, knee_angle.sin(), knee_angle.cos()).0
}

/// Moment arm `-dx/dtheta_k`, m, at knee flexion `knee_angle` (rad).
pub fn moment_arm(leg: &LegParams, knee_angle: f64) -> f64 {
    length_and_arm(leg, knee_angle.sin(), knee_angle.cos()).1
}

/// Damper length x and moment arm, m, from the sine and cosine of the knee
/// angle (the dynamics has them from the segment angles without calling
/// sin and cos again).
#[inline]
pub fn length_and_arm(leg: &LegParams, sin_knee: f64, cos_knee: f64) -> (f64, f64) {
    let x = (leg.s * leg.s + leg.b * leg.b - 2.0 * leg.s * leg.b * sin_knee).sqrt();
    (x, leg.s * leg.b * cos_knee / x)
}

/// The derivative of the moment arm with respect to the knee angle, m/rad,
/// from the length `x` and arm `arm` at the knee angle whose sine is
/// `sin_knee`: `dr/dtheta_k = (r^2 - s b sin(theta_k)) / x`.
#[inline]
pub fn arm_slope(leg: &LegParams, sin_knee: f64, x: f64, arm: f64) -> f64 {
    (arm * arm - leg.s * leg.b * sin_knee) / x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_extension_length_is_the_papers() {
        let x0 = damper_length(&LegParams::default(), 0.0);
        assert!((x0 - 0.208).abs() < 1e-3, "x(0) = {x0}");
    }

    #[test]
    fn flexion_shortens_the_damper() {
        let leg = LegParams::default();
        assert!(damper_length(&leg, 1.0) < damper_length(&leg, 0.5));
    }

    #[test]
    fn moment_arm_is_minus_the_derivative_of_the_length() {
        let leg = LegParams::default();
        let h = 1e-6;
        for deg in [-5.0_f64, 0.0, 20.0, 45.0, 70.0, 100.0] {
            let q = deg.to_radians();
            let fd = (damper_length(&leg, q + h) - damper_length(&leg, q - h)) / (2.0 * h);
            assert!((moment_arm(&leg, q) + fd).abs() < 1e-9, "at {deg} deg");
        }
    }

    #[test]
    fn arm_slope_is_the_derivative_of_the_arm() {
        let leg = LegParams::default();
        let h = 1e-6;
        for deg in [-5.0_f64, 0.0, 20.0, 45.0, 70.0, 100.0] {
            let q = deg.to_radians();
            let (x, r) = length_and_arm(&leg, q.sin(), q.cos());
            let fd = (moment_arm(&leg, q + h) - moment_arm(&leg, q - h)) / (2.0 * h);
            assert!(
                (arm_slope(&leg, q.sin(), x, r) - fd).abs() < 1e-8,
                "at {deg} deg"
            );
        }
    }

    #[test]
    fn matches_the_pin_positions() {
        // Pins from the positions of the two offsets, thigh at 10 deg, shank at -40 deg.
        let leg = LegParams::default();
        let (tt, ts) = (10f64.to_radians(), (-40f64).to_radians());
        let p1 = (-leg.s * tt.cos(), -leg.s * tt.sin());
        let p2 = (leg.b * ts.sin(), -leg.b * ts.cos());
        let d = ((p2.0 - p1.0).powi(2) + (p2.1 - p1.1).powi(2)).sqrt();
        assert!((damper_length(&leg, tt - ts) - d).abs() < 1e-12);
    }
}
