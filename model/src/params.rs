//! Physical parameters of the swing leg (the paper's Results section; docs/model.md).

use crate::ModelError;

/// Geometry and inertia of the leg and the damper mounting. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegParams {
    /// Thigh length, hip to knee, m.
    pub l1: f64,
    /// Shank (with foot) mass, kg.
    pub m2: f64,
    /// Knee to shank centre of mass, m.
    pub a2: f64,
    /// Shank moment of inertia about its centre of mass, kg m^2.
    pub i2: f64,
    /// Offset of the damper's thigh pin from the knee, perpendicular to the
    /// thigh, posterior, m.
    pub s: f64,
    /// Offset of the damper's shank pin from the knee along the shank, m.
    pub b: f64,
    /// Gravitational acceleration, m/s^2 (acts along -y).
    pub g: f64,
}

impl Default for LegParams {
    fn default() -> Self {
        Self::PAPER
    }
}

impl LegParams {
    /// The paper's values: l1 = 0.314 m, m2 = 3.46 kg, a2 = 0.2576 m,
    /// I2 = 0.108 kg m^2, s = 0.05 m, b = 0.202 m, g = 9.81 m/s^2.
    pub const PAPER: Self = Self {
        l1: 0.314,
        m2: 3.46,
        a2: 0.2576,
        i2: 0.108,
        s: 0.05,
        b: 0.202,
        g: 9.81,
    };

    /// Shank moment of inertia about the knee, I2 + m2 a2^2, kg m^2.
    pub fn inertia_about_knee(&self) -> f64 {
        self.i2 + self.m2 * self.a2 * self.a2
    }

    /// Rejects values that have no physical meaning: lengths, mass and inertia
    /// must be positive and finite, g finite and non-negative.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, value) in [
            ("l1", self.l1),
            ("m2", self.m2),
            ("a2", self.a2),
            ("I2", self.i2),
            ("s", self.s),
            ("b", self.b),
        ] {
            positive(name, value)?;
        }
        if !(self.g.is_finite() && self.g >= 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "g",
                value: self.g,
                reason: "must be finite and >= 0",
            });
        }
        Ok(())
    }
}

/// The damper parameters' physical ceilings: far beyond any damper that fits
/// a prosthetic knee (the study's widened bounds reach c_o = 1000 and C =
/// 1350 N s/m, K = 12,700 N/m and forces of 5 kN; the stiffest cases the
/// tests integrate are 1e6 N s/m and 1e6 N/m), so that a value past one is a
/// unit or typing mistake, refused when it is set instead of met as an
/// overflow in the middle of a swing.
pub mod ceilings {
    /// c_o and C, N s/m.
    pub const DAMPING: f64 = 1e8;
    /// f_c and |f_o|, N.
    pub const FORCE: f64 = 1e6;
    /// K, N/m.
    pub const STIFFNESS: f64 = 1e9;
    /// l_o, m.
    pub const FREE_LENGTH: f64 = 100.0;
    pub(crate) const DAMPING_RULE: &str =
        "must be finite and at most 1e8 N s/m (beyond any prosthetic damper: a unit mistake?)";
    pub(crate) const FORCE_RULE: &str =
        "must be finite and at most 1e6 N in magnitude (beyond any prosthetic damper: a unit mistake?)";
    pub(crate) const STIFFNESS_RULE: &str =
        "must be finite and at most 1e9 N/m (beyond any prosthetic damper: a unit mistake?)";
    pub(crate) const FREE_LENGTH_RULE: &str =
        "must be finite and at most 100 m (beyond any prosthetic damper: a unit mistake?)";
}

/// `Ok` when `value` is finite and > 0.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// `Ok` when `value` is finite and >= 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// `Ok` when `value` is finite and `|value| <= ceiling` (with `reason`
/// saying the ceiling and why).
pub(crate) fn magnitude_up_to(
    name: &'static str,
    value: f64,
    ceiling: f64,
    reason: &'static str,
) -> Result<(), ModelError> {
    if value.is_finite() && value.abs() <= ceiling {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

/// `Ok` when `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}
