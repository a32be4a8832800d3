//! Segment angles, their rates and the hip's accelerations from filtered
//! sagittal markers: what the swing model takes as inputs.
//!
//! Angles are those of the model (`swingknee_model`): measured from the
//! downward vertical, positive forward, rad. Thigh = hip -> knee marker line,
//! shank = knee -> ankle marker line (Winter's Table A.3 segments); knee
//! flexion = thigh - shank, positive flexed. Rates are finite differences of
//! the angles of the filtered markers, as Winter computes his.

use crate::derivative::{first, second};
use crate::sagittal::Sagittal;

/// Indices of the roles in [`crate::markers::ROLES`].
const HIP: usize = 0;
const KNEE: usize = 1;
const ANKLE: usize = 2;

/// Per frame kinematics of the leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// Thigh angle, rad.
    pub thigh: Vec<f64>,
    /// Thigh angular velocity, rad/s.
    pub thigh_omega: Vec<f64>,
    /// Thigh angular acceleration, rad/s^2.
    pub thigh_alpha: Vec<f64>,
    /// Shank angle, rad.
    pub shank: Vec<f64>,
    /// Shank angular velocity, rad/s.
    pub shank_omega: Vec<f64>,
    /// Knee flexion, thigh - shank, rad.
    pub knee: Vec<f64>,
    /// Hip horizontal (forward) acceleration, m/s^2.
    pub hip_ax: Vec<f64>,
    /// Hip vertical (up) acceleration, m/s^2.
    pub hip_ay: Vec<f64>,
}

/// The angle from the downward vertical, positive forward, of the line from
/// `proximal` to `distal` ((forward, up) in m), rad.
pub fn segment_angle(proximal: (f64, f64), distal: (f64, f64)) -> f64 {
    (distal.0 - proximal.0).atan2(proximal.1 - distal.1)
}

/// The kinematics of filtered markers sampled at `rate` Hz.
pub fn kinematics(s: &Sagittal, rate: f64) -> Kinematics {
    let h = 1.0 / rate;
    let angle = |a: usize, b: usize| -> Vec<f64> {
        (0..s.forward[a].len())
            .map(|i| segment_angle((s.forward[a][i], s.up[a][i]), (s.forward[b][i], s.up[b][i])))
            .collect()
    };
    let thigh = angle(HIP, KNEE);
    let shank = angle(KNEE, ANKLE);
    Kinematics {
        thigh_omega: first(&thigh, h),
        thigh_alpha: second(&thigh, h),
        shank_omega: first(&shank, h),
        knee: thigh.iter().zip(&shank).map(|(t, s)| t - s).collect(),
        hip_ax: second(&s.forward[HIP], h),
        hip_ay: second(&s.up[HIP], h),
        thigh,
        shank,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_follow_the_model_convention() {
        // Knee straight below the hip: 0; knee forward of the hip: positive.
        assert_eq!(segment_angle((0.0, 1.0), (0.0, 0.5)), 0.0);
        let a = segment_angle((0.0, 1.0), (0.3, 0.6));
        assert!((a - 0.3f64.atan2(0.4)).abs() < 1e-15 && a > 0.0);
        assert!(segment_angle((0.0, 1.0), (-0.1, 0.6)) < 0.0);
    }
}
