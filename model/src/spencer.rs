//! The modified Bouc-Wen MR damper of Spencer, Dyke, Sain and Carlson
//! (1997, "Phenomenological model for magnetorheological dampers", J. Eng.
//! Mech. 123(3), 230-238; docs/model.md, "The Spencer damper").
//!
//! The damper is two branches in series with a dashpot `c1`, and an
//! accumulator spring `k1` across them all. The upper branch, between the
//! rod (stroke `x`) and an internal point (stroke `y`), is a Bouc-Wen
//! hysteretic element `alpha z` in parallel with a dashpot `c0` and a spring
//! `k0`. With the branch's deflection `d = x - y` (m) and the hysteretic
//! variable `z` (m) as the damper's internal state ([`DamperState`], both 0
//! for a damper at rest):
//!
//! ```text
//! y' = (alpha z + c0 x' + k0 d) / (c0 + c1)          (internal velocity)
//! d' = x' - y'
//! z' = -gamma |d'| z |z|^(n-1) - beta d' |z|^n + A d'
//! F  = c1 y' + k1 (x - x0)                           (tension positive)
//! ```
//!
//! which is Spencer's model written for `d` instead of `y` (so that the
//! state is small whatever the damper's length). At large stroke rates it
//! is a Bingham damper: `z` saturates at `z_max = (A / (gamma + beta))^(1/n)`
//! and the force tends to `c_inf x' + f_y sgn(x') + k1 (x - x0)` with
//! `c_inf = c0 c1 / (c0 + c1)` and `f_y = alpha z_max c1 / (c0 + c1)`
//! ([`SpencerDamper::matching`], beside the Bingham damper in
//! [`crate::damper`], builds the damper with a given Bingham asymptote). At small rates the large `c1` takes over: the roll-off of the
//! force near zero velocity and the hysteresis loop the Bingham law lacks.
//!
//! The power the leg puts into the damper, `F x'`, is the rate of change of
//! the springs' energy `k0 d^2 / 2 + k1 (x - x0)^2 / 2` plus
//! [`SpencerForce::dissipated_power`] `= c0 d'^2 + c1 y'^2 + alpha z d'`, the
//! dashpots' loss and the power into the hysteretic element (which gives a
//! little of it back after each reversal, while `z` relaxes).
//!
//! The equations are stiff: `z` relaxes at a rate near
//! `n (gamma + beta) |d'| z_max^(n-1)` (some 10^4 /s at the knee's stroke
//! rates for Spencer's shape), far faster than the swing. The adaptive
//! integrator's error control keeps its explicit steps inside their
//! stability region there; what it costs is measured in docs/performance.md.
//! The field's dependence (Spencer's `alpha`, `c0`, `c1` linear in the coil
//! voltage) is not modelled: the parameters are the damper's at one field.

use crate::params::{finite, magnitude_up_to, non_negative, positive};
use crate::ModelError;

/// A damper's internal state: 0 for dampers without one. SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DamperState {
    /// Spencer: the deflection `d = x - y` of the Bouc-Wen branch, m.
    pub deflection: f64,
    /// Spencer: the hysteretic variable `z`, m.
    pub hysteresis: f64,
}

impl DamperState {
    /// A damper at rest (both 0).
    pub const RELAXED: Self = Self {
        deflection: 0.0,
        hysteresis: 0.0,
    };

    /// Rejects a state that is not finite, naming the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        finite("damper_deflection", self.deflection)?;
        finite("damper_hysteresis", self.hysteresis)
    }
}

/// Spencer et al.'s modified Bouc-Wen damper at one field. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpencerDamper {
    /// Dashpot of the Bouc-Wen branch c0, N s/m (> 0).
    pub c0: f64,
    /// Spring of the Bouc-Wen branch k0, N/m (>= 0).
    pub k0: f64,
    /// Series dashpot c1 (the low-velocity roll-off), N s/m (> 0).
    pub c1: f64,
    /// Accumulator stiffness k1, N/m (>= 0).
    pub k1: f64,
    /// Accumulator's free length x0, m (the force is `k1 (x - x0)`).
    pub x0: f64,
    /// Hysteretic force per metre of z, alpha, N/m (>= 0).
    pub alpha: f64,
    /// Shape gamma, m^-n (>= 0).
    pub gamma: f64,
    /// Shape beta, m^-n (>= 0).
    pub beta: f64,
    /// Shape A (dimensionless, >= 0).
    pub a: f64,
    /// Sharpness exponent n (from 1 to 10).
    pub n: f64,
}

/// The exponent n's range: n = 1 is the smoothest loop; past 10 the element
/// is an on-off switch the integrator would have to resolve as an event.
pub const EXPONENT_RANGE: (f64, f64) = (1.0, 10.0);

impl SpencerDamper {
    /// Spencer et al. (1997)'s identified damper at 0 V (their Table 1 at
    /// u = 0, converted to SI): c0 = 21.0 N s/cm, k0 = 46.9 N/cm,
    /// c1 = 283 N s/cm, k1 = 5.00 N/cm, x0 = 14.3 cm, alpha = 140 N/cm,
    /// gamma = beta = 363 cm^-2, A = 301, n = 2. A damper for seismic tests
    /// (some 1.5 kN), an order stiffer than a knee's: the knee's damper has
    /// these shape parameters with its own forces ([`SpencerDamper::matching`]).
    pub const SPENCER_1997: Self = Self {
        c0: 2100.0,
        k0: 4690.0,
        c1: 28300.0,
        k1: 500.0,
        x0: 0.143,
        alpha: 14000.0,
        gamma: 3.63e6,
        beta: 3.63e6,
        a: 301.0,
        n: 2.0,
    };

    /// The knee's Spencer damper: [`SpencerDamper::SPENCER_1997`]'s shape
    /// with the forces of the paper's Table 2 MR damper (c_o = 169.845
    /// N s/m, f_c = 2.124 N, f_o = -153.120 N) as its Bingham asymptote at
    /// full extension (x = 0.2081 m): [`SpencerDamper::matching`]'s
    /// numbers (a test checks them), the FMU's defaults.
    pub const KNEE: Self = Self {
        c0: 182.448_339_222_614_83,
        k0: 407.467_957_597_173_1,
        c1: 2_458.708_571_428_571_3,
        k1: 43.440_080_767_289_246,
        x0: 3.732_951_456_378_070_4,
        alpha: 354.345_337_816_701_8,
        ..Self::SPENCER_1997
    };

    /// The saturated hysteretic variable `z_max = (A / (gamma + beta))^(1/n)`,
    /// m (0 when A = 0; infinite when gamma + beta = 0).
    pub fn z_max(&self) -> f64 {
        (self.a / (self.gamma + self.beta)).powf(1.0 / self.n)
    }

    /// The force at length `x` (m), stroke rate `x_dot` (m/s) and internal
    /// state `s`, with the power dissipated and the state's rate.
    #[inline]
    pub fn force(&self, x: f64, x_dot: f64, s: DamperState) -> SpencerForce {
        let Self {
            c0,
            k0,
            c1,
            k1,
            x0,
            alpha,
            gamma,
            beta,
            a,
            n,
        } = *self;
        let (d, z) = (s.deflection, s.hysteresis);
        let y_dot = (alpha * z + c0 * x_dot + k0 * d) / (c0 + c1);
        let d_dot = x_dot - y_dot;
        let z_abs = z.abs();
        // |z|^(n-1) and |z|^n; n = 2 (Spencer's) without powf.
        let (pow_n1, pow_n) = if n == 2.0 {
            (z_abs, z_abs * z_abs)
        } else {
            let p = z_abs.powf(n - 1.0);
            (p, p * z_abs)
        };
        let z_dot = -gamma * d_dot.abs() * z * pow_n1 - beta * d_dot * pow_n + a * d_dot;
        SpencerForce {
            tension: c1 * y_dot + k1 * (x - x0),
            dissipated_power: c0 * d_dot * d_dot + c1 * y_dot * y_dot + alpha * z * d_dot,
            rate: DamperState {
                deflection: d_dot,
                hysteresis: z_dot,
            },
        }
    }

    /// The springs' energy `k0 d^2 / 2 + k1 (x - x0)^2 / 2`, J, at length
    /// `x` (m) and state `s`.
    pub fn stored_energy(&self, x: f64, s: DamperState) -> f64 {
        let e = x - self.x0;
        0.5 * (self.k0 * s.deflection * s.deflection + self.k1 * e * e)
    }

    /// The partials of the tension with respect to x (N/m), x' (N s/m),
    /// the deflection d (N/m) and z (N/m); the tension is linear in each.
    pub fn tension_gradient(&self) -> [f64; 4] {
        let share = self.c1 / (self.c0 + self.c1);
        [
            self.k1,
            self.c0 * share,
            self.k0 * share,
            self.alpha * share,
        ]
    }

    /// A bound on the internal modes' rate, 1/s, at stroke rates up to `v`
    /// (m/s): `z`'s relaxation `n (gamma + beta) v z_max^(n-1)` plus its
    /// linear rate `A alpha / (c0 + c1)` and the spring's `k0 / (c0 + c1)`.
    pub fn internal_rate(&self, v: f64) -> f64 {
        let z_max = self.z_max();
        let relax = if z_max.is_finite() {
            self.n * (self.gamma + self.beta) * v * z_max.powf(self.n - 1.0)
        } else {
            0.0
        };
        relax + (self.a * self.alpha + self.k0) / (self.c0 + self.c1)
    }

    /// Rejects coefficients out of their physical range, naming the first.
    pub fn validate(&self) -> Result<(), ModelError> {
        use crate::params::ceilings::*;
        positive("spencer_c0", self.c0)?;
        positive("spencer_c1", self.c1)?;
        magnitude_up_to("spencer_c0", self.c0, DAMPING, DAMPING_RULE)?;
        magnitude_up_to("spencer_c1", self.c1, DAMPING, DAMPING_RULE)?;
        for (name, v) in [("spencer_k0", self.k0), ("spencer_k1", self.k1)] {
            non_negative(name, v)?;
            magnitude_up_to(name, v, STIFFNESS, STIFFNESS_RULE)?;
        }
        magnitude_up_to("spencer_x0", self.x0, FREE_LENGTH, FREE_LENGTH_RULE)?;
        non_negative("spencer_alpha", self.alpha)?;
        magnitude_up_to("spencer_alpha", self.alpha, STIFFNESS, STIFFNESS_RULE)?;
        for (name, v) in [
            ("spencer_gamma", self.gamma),
            ("spencer_beta", self.beta),
            ("spencer_A", self.a),
        ] {
            non_negative(name, v)?;
            magnitude_up_to(name, v, SHAPE, SHAPE_RULE)?;
        }
        let (lo, hi) = EXPONENT_RANGE;
        if !(self.n.is_finite() && (lo..=hi).contains(&self.n)) {
            return Err(ModelError::InvalidParameter {
                name: "spencer_n",
                value: self.n,
                reason: "must be from 1 to 10",
            });
        }
        if self.gamma + self.beta == 0.0 && self.a > 0.0 {
            return Err(ModelError::InvalidParameter {
                name: "spencer_gamma",
                value: self.gamma,
                reason: "and spencer_beta must not both be 0 while spencer_A > 0 (z would grow without bound)",
            });
        }
        Ok(())
    }
}

/// The ceiling of gamma, beta and A: Spencer's are some 10^6 m^-2 and 300.
const SHAPE: f64 = 1e12;
const SHAPE_RULE: &str =
    "must be finite and at most 1e12 (Spencer's shape parameters are some 1e6 m^-2 and 300: a unit mistake?)";

/// What [`SpencerDamper::force`] gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpencerForce {
    /// Axial force, N, positive in tension.
    pub tension: f64,
    /// Power into the dashpots and the hysteretic element, W.
    pub dissipated_power: f64,
    /// The internal state's time derivative (m/s, m/s).
    pub rate: DamperState,
}

#[cfg(test)]
mod tests;
