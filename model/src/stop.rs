//! The extension stop: a stiff, damped bumper that keeps the knee from
//! hyperextending.
//!
//! A pad at lever arm `r` from the knee axis is compressed by `delta = -r theta_k`
//! once the knee passes full extension (theta_k < 0), at the rate
//! `delta' = -r theta_k'`. It pushes with `F = max(0, k delta + c delta')`
//! (Kelvin-Voigt, never pulling), which is a flexion torque `F r` on the knee.
//! The defaults make a torsional stiffness k r^2 = 5000 N m/rad (about 1.4 deg of
//! penetration for a 3 rad/s impact of the paper's shank) and a damping ratio of
//! about 0.45 at contact.

use crate::params::{non_negative, positive};
use crate::ModelError;

/// Which side of contact the bumper's force is taken on. [`ExtensionStop::force`]
/// reads it from the knee angle; a Model Exchange importer holds it fixed between
/// events instead (the knee angle is the event indicator), so that the right-hand side
/// its integrator sees is smooth within each phase and the force's jump at contact
/// (the pad's damping acts at once) falls on an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopPhase {
    /// The pad is not touched: no force.
    Free,
    /// The pad is touched: the Kelvin-Voigt force, never pulling.
    Contact,
}

/// Bumper parameters. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtensionStop {
    /// Whether the bumper acts at all (off: the knee may hyperextend freely).
    pub enabled: bool,
    /// Pad stiffness k, N/m.
    pub stiffness: f64,
    /// Pad damping c, N s/m.
    pub damping: f64,
    /// Distance of the pad from the knee axis r, m.
    pub lever_arm: f64,
}

impl Default for ExtensionStop {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ExtensionStop {
    /// k = 2e6 N/m, c = 1.5e4 N s/m, r = 0.05 m, enabled.
    pub const DEFAULT: Self = Self {
        enabled: true,
        stiffness: 2.0e6,
        damping: 1.5e4,
        lever_arm: 0.05,
    };

    /// The phase at knee flexion `knee_angle` (rad): contact from theta_k = 0 on
    /// (included, so that a step starting exactly at the moment of contact sees the
    /// damping force at once), if the stop is enabled.
    pub fn phase(&self, knee_angle: f64) -> StopPhase {
        if self.enabled && knee_angle <= 0.0 {
            StopPhase::Contact
        } else {
            StopPhase::Free
        }
    }

    /// Bumper force, N (>= 0), at knee flexion `knee_angle` (rad) and flexion rate
    /// `knee_rate` (rad/s), in the phase the knee angle gives.
    pub fn force(&self, knee_angle: f64, knee_rate: f64) -> f64 {
        self.force_in(self.phase(knee_angle), knee_angle, knee_rate)
    }

    /// Bumper force, N (>= 0), in the phase `phase` whatever the knee angle: in
    /// contact the force continues smoothly past theta_k = 0 (it is then a pull
    /// clipped to 0 once the knee has left the pad), out of contact it is 0.
    pub fn force_in(&self, phase: StopPhase, knee_angle: f64, knee_rate: f64) -> f64 {
        if !self.enabled || phase == StopPhase::Free {
            return 0.0;
        }
        let delta = -self.lever_arm * knee_angle;
        let delta_rate = -self.lever_arm * knee_rate;
        (self.stiffness * delta + self.damping * delta_rate).max(0.0)
    }

    /// The partial derivatives of [`ExtensionStop::force_in`] in the phase
    /// `phase` with respect to the knee angle (N/rad) and the knee rate
    /// (N s/rad), on the side of the contact the arguments are on (0 off
    /// contact or while the pad would pull; the force has a kink where those
    /// begin). The caller gives the phase: the integrator's, which holds
    /// through a located contact.
    pub fn force_gradient_in(
        &self,
        phase: StopPhase,
        knee_angle: f64,
        knee_rate: f64,
    ) -> (f64, f64) {
        if self.force_in(phase, knee_angle, knee_rate) > 0.0 {
            (
                -self.stiffness * self.lever_arm,
                -self.damping * self.lever_arm,
            )
        } else {
            (0.0, 0.0)
        }
    }

    /// Rejects non-physical values.
    pub fn validate(&self) -> Result<(), ModelError> {
        non_negative("stop_stiffness", self.stiffness)?;
        non_negative("stop_damping", self.damping)?;
        positive("stop_lever_arm", self.lever_arm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acts_only_past_full_extension_and_never_pulls() {
        let stop = ExtensionStop::default();
        assert_eq!(stop.force(0.01, -3.0), 0.0);
        assert!(stop.force(-0.01, -3.0) > 0.0);
        // Separating fast: the damping would pull; the pad does not.
        assert_eq!(stop.force(-1e-4, 10.0), 0.0);
        let off = ExtensionStop {
            enabled: false,
            ..stop
        };
        assert_eq!(off.force(-0.1, -3.0), 0.0);
    }
}
