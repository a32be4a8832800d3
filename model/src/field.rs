//! The commanded MR damper: a normalised coil command `u` in [0, 1] raises
//! the Bingham damper's yield force and viscous coefficient through the
//! magnetic field, which follows the command with a first-order lag
//! (docs/model.md, "The commanded MR damper").
//!
//! * **The field level** `z` in [0, 1] obeys `tau z' = u - z`: the coil's
//!   inductance and the fluid's response make an MR damper's force follow a
//!   current step in about 10 ms ([`DEFAULT_TIME_CONSTANT`]).
//! * **The map** from `z` to the Bingham parameters adds, to the damper's
//!   field-off `c_o` and `f_c`, gains scaled by `s(z) = tanh(k z) / tanh(k)`:
//!   `s(0) = 0`, `s(1) = 1`, rising and concave, since the fluid's yield
//!   stress grows with the field and levels off as the particles' magnetisation
//!   saturates. `k` ([`MrField::saturation`]) sets how early: `k -> 0` is
//!   linear, `k = 2` ([`DEFAULT_SATURATION`]) gives 79 % of the gains at
//!   half command. The offset `f_o` (the accumulator) does not depend on the
//!   field. The shape is a smooth stand-in for a measured force-current curve;
//!   the gains are the damper's, and default to 0 (no field effect).
//! * **Within a communication step** the command is held (a sampled
//!   controller's zero-order hold) and the field level moves exactly along the
//!   lag's exponential. The damper acts during the step with the level's exact
//!   mean over the step ([`MrField::mean_level`]), a zero-order hold of the
//!   parameters that keeps the shank's equation free of the lag's state. Its
//!   error is second order in the step (`tests/model/field.rs`) and vanishes
//!   when the command is held: then `z = u` throughout and the damper is the
//!   plain Bingham damper [`MrField::damper`] gives, to the last bit.

use crate::damper::MrDamper;
use crate::params::{magnitude_up_to, non_negative, positive};
use crate::ModelError;
use crate::{Damper, SwingConfig};

/// Default time constant of the field's lag, s: MR dampers' force follows a
/// current step in about 10 ms.
pub const DEFAULT_TIME_CONSTANT: f64 = 0.01;

/// Default saturation `k` of the map `s(z) = tanh(k z) / tanh(k)`.
pub const DEFAULT_SATURATION: f64 = 2.0;

/// How the field changes the damper, and how fast it follows the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MrField {
    /// Viscous coefficient added to c_o at full field, N s/m (>= 0).
    pub c_o_gain: f64,
    /// Yield force added to f_c at full field, N (>= 0).
    pub f_c_gain: f64,
    /// Saturation `k` of the map (> 0, at most 50).
    pub saturation: f64,
    /// Time constant `tau` of the lag, s (>= 0; 0: the field follows at once).
    pub time_constant: f64,
}

impl Default for MrField {
    /// No field effect: both gains 0.
    fn default() -> Self {
        Self::OFF
    }
}

impl MrField {
    /// Gains 0 (the command changes nothing), the default shape and lag.
    pub const OFF: Self = Self {
        c_o_gain: 0.0,
        f_c_gain: 0.0,
        saturation: DEFAULT_SATURATION,
        time_constant: DEFAULT_TIME_CONSTANT,
    };

    /// Whether the field changes the damper at all (a gain is not 0): while
    /// it does not, the command is inert and a caller may skip the field.
    pub fn acts(&self) -> bool {
        self.c_o_gain != 0.0 || self.f_c_gain != 0.0
    }

    /// `s(z) = tanh(k z) / tanh(k)`, the share of the gains at field level
    /// `z` (in [0, 1]).
    pub fn shape(&self, z: f64) -> f64 {
        let k = self.saturation;
        (k * z).tanh() / k.tanh()
    }

    /// The Bingham damper at field level `z`: `base`'s c_o and f_c raised by
    /// the gains times `s(z)`, its f_o unchanged.
    pub fn damper(&self, base: MrDamper, z: f64) -> MrDamper {
        let s = self.shape(z);
        MrDamper {
            c_o: base.c_o + self.c_o_gain * s,
            f_c: base.f_c + self.f_c_gain * s,
            f_o: base.f_o,
        }
    }

    /// `config` (its MR damper the field-off one) with the MR damper at
    /// field level `z`; `config` itself for another damper, or while the
    /// field does not act (no tanh on every call then).
    pub fn config_at(&self, config: &SwingConfig, z: f64) -> SwingConfig {
        match config.damper {
            Damper::Mr(base) if self.acts() => SwingConfig {
                damper: Damper::Mr(self.damper(base, z)),
                ..*config
            },
            _ => *config,
        }
    }

    /// The field level `h` s after it was `z0`, under the command `u` held:
    /// `u + (z0 - u) exp(-h / tau)`, the lag's exact solution.
    pub fn level_after(&self, z0: f64, u: f64, h: f64) -> f64 {
        // (Settled, or no lag: exactly u, without an exponential per step.)
        if z0 == u || self.time_constant == 0.0 {
            return u;
        }
        u + (z0 - u) * (-h / self.time_constant).exp()
    }

    /// The field level's mean over the `h` s after it was `z0`, under the
    /// command `u` held: `u + (z0 - u) (1 - exp(-h / tau)) tau / h` (`z0` for
    /// `h = 0`, `u` for `tau = 0`).
    pub fn mean_level(&self, z0: f64, u: f64, h: f64) -> f64 {
        if z0 == u || self.time_constant == 0.0 {
            return u;
        }
        let x = h / self.time_constant;
        // (1 - e^-x) / x, accurate for small x through exp_m1.
        let share = if x == 0.0 { 1.0 } else { -(-x).exp_m1() / x };
        u + (z0 - u) * share
    }

    /// Rejects negative or non-finite gains, a saturation outside (0, 50] and
    /// a negative or non-finite time constant.
    pub fn validate(&self) -> Result<(), ModelError> {
        use crate::damper::ceilings::*;
        non_negative("field_c_o", self.c_o_gain)?;
        non_negative("field_f_c", self.f_c_gain)?;
        magnitude_up_to("field_c_o", self.c_o_gain, DAMPING, DAMPING_RULE)?;
        magnitude_up_to("field_f_c", self.f_c_gain, FORCE, FORCE_RULE)?;
        positive("field_saturation", self.saturation)?;
        magnitude_up_to(
            "field_saturation",
            self.saturation,
            50.0,
            "must be at most 50 (beyond it the map is a step)",
        )?;
        non_negative("field_time_constant", self.time_constant)
    }
}

/// Rejects a command outside [0, 1] (or not finite), naming it.
pub fn validate_command(name: &'static str, u: f64) -> Result<(), ModelError> {
    if (0.0..=1.0).contains(&u) {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value: u,
            reason: "must be within [0, 1] (a normalised coil command)",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIELD: MrField = MrField {
        c_o_gain: 400.0,
        f_c_gain: 60.0,
        saturation: 2.0,
        time_constant: 0.01,
    };

    #[test]
    fn the_map_rises_from_the_base_and_saturates() {
        assert_eq!(FIELD.shape(0.0), 0.0);
        assert!((FIELD.shape(1.0) - 1.0).abs() <= f64::EPSILON);
        println!(
            "s(0.5) = {:.3} of the gains at half command (k = 2)",
            FIELD.shape(0.5)
        );
        assert!((FIELD.shape(0.5) - 0.7616 / 0.9640).abs() < 1e-4);
        let s: Vec<f64> = (0..=20).map(|k| FIELD.shape(k as f64 / 20.0)).collect();
        for w in s.windows(3) {
            assert!(
                w[1] > w[0] && w[2] - w[1] < w[1] - w[0],
                "rising and concave: {w:?}"
            );
        }
        let at_zero = FIELD.damper(MrDamper::TABLE_2, 0.0);
        assert_eq!(at_zero, MrDamper::TABLE_2);
        let full = FIELD.damper(MrDamper::TABLE_2, 1.0);
        assert!((full.c_o - (169.845 + 400.0)).abs() < 1e-12);
        assert!((full.f_c - (2.124 + 60.0)).abs() < 1e-12);
        assert_eq!(full.f_o, MrDamper::TABLE_2.f_o);
        // No gains: the command changes nothing, to the bit.
        assert_eq!(
            MrField::OFF.damper(MrDamper::TABLE_2, 0.7),
            MrDamper::TABLE_2
        );
        assert!(!MrField::OFF.acts() && FIELD.acts());
        let one_gain = [
            MrField {
                c_o_gain: 0.0,
                ..FIELD
            },
            MrField {
                f_c_gain: 0.0,
                ..FIELD
            },
        ];
        assert!(one_gain.iter().all(MrField::acts));
    }

    #[test]
    fn a_configuration_gets_the_damper_at_the_level() {
        let config = crate::SwingConfig::default();
        let raised = FIELD.config_at(&config, 1.0);
        assert_eq!(
            raised.damper,
            Damper::Mr(FIELD.damper(MrDamper::TABLE_2, 1.0))
        );
        assert_eq!(
            SwingConfig {
                damper: config.damper,
                ..raised
            },
            config
        );
        assert_eq!(MrField::OFF.config_at(&config, 1.0), config);
        let hydraulic = SwingConfig {
            damper: Damper::Hydraulic(crate::HydraulicDamper::TABLE_2),
            ..config
        };
        assert_eq!(FIELD.config_at(&hydraulic, 1.0), hydraulic);
    }

    #[test]
    fn the_level_solves_the_lag_exactly() {
        let (z0, u) = (0.2, 0.9);
        // A semigroup: two steps are one.
        let two = FIELD.level_after(FIELD.level_after(z0, u, 0.003), u, 0.004);
        assert!((two - FIELD.level_after(z0, u, 0.007)).abs() < 1e-15);
        // tau z' = u - z, by central differences.
        let d = 1e-6;
        let rate =
            (FIELD.level_after(z0, u, 0.005 + d) - FIELD.level_after(z0, u, 0.005 - d)) / (2.0 * d);
        let z = FIELD.level_after(z0, u, 0.005);
        assert!(
            (FIELD.time_constant * rate - (u - z)).abs() < 1e-8,
            "{rate}"
        );
        // Held: exactly the command.
        assert_eq!(FIELD.level_after(u, u, 0.003), u);
        assert_eq!(FIELD.mean_level(u, u, 0.003), u);
        // tau = 0 follows at once.
        let instant = MrField {
            time_constant: 0.0,
            ..FIELD
        };
        // ... even over no time at all (not 0 / 0).
        for h in [1e-3, 0.0] {
            assert_eq!(
                (instant.level_after(z0, u, h), instant.mean_level(z0, u, h)),
                (u, u),
                "h = {h}"
            );
        }
        // With a lag, over no time: where it was (to rounding: u + (z0 - u)).
        for level in [FIELD.level_after(z0, u, 0.0), FIELD.mean_level(z0, u, 0.0)] {
            assert!((level - z0).abs() < 1e-15, "{level}");
        }
    }

    #[test]
    fn the_mean_level_is_the_levels_average_over_the_step() {
        let (z0, u) = (0.9, 0.1);
        for h in [1e-9, 1e-4, 1e-3, 0.02, 0.5] {
            // Simpson's rule on 20,000 panels.
            let n = 20_000;
            let f = |k: usize| FIELD.level_after(z0, u, h * k as f64 / n as f64);
            let sum: f64 = (0..=n)
                .map(|k| {
                    f(k) * if k == 0 || k == n {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
                })
                .sum();
            let simpson = sum / (3.0 * n as f64);
            let mean = FIELD.mean_level(z0, u, h);
            assert!(
                (mean - simpson).abs() < 1e-12,
                "h = {h}: {mean} vs {simpson}"
            );
        }
        assert_eq!(FIELD.mean_level(z0, u, 0.0), z0);
    }

    #[test]
    fn bad_values_are_refused_naming_them() {
        let bad = |f: MrField| f.validate().unwrap_err().to_string();
        assert!(bad(MrField {
            c_o_gain: -1.0,
            ..FIELD
        })
        .starts_with("field_c_o"));
        assert!(bad(MrField {
            f_c_gain: f64::NAN,
            ..FIELD
        })
        .starts_with("field_f_c"));
        assert!(bad(MrField {
            saturation: 0.0,
            ..FIELD
        })
        .starts_with("field_saturation"));
        assert!(bad(MrField {
            saturation: 51.0,
            ..FIELD
        })
        .starts_with("field_saturation"));
        assert!(bad(MrField {
            time_constant: -1e-3,
            ..FIELD
        })
        .starts_with("field_time_constant"));
        assert!(FIELD.validate().is_ok() && MrField::OFF.validate().is_ok());
        for u in [-0.01, 1.01, f64::NAN] {
            assert!(validate_command("damper_command", u).is_err(), "{u}");
        }
        assert!(validate_command("damper_command", 1.0).is_ok());
    }
}
