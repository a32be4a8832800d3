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
mod tests {
    use super::*;

    #[test]
    fn the_asymptote_of_a_matched_damper_is_the_bingham_damper_it_matches() {
        let bingham = crate::MrDamper {
            c_o: 923.4,
            f_c: 42.97,
            f_o: -97.04,
        };
        let d = SpencerDamper::matching(&SpencerDamper::SPENCER_1997, &bingham, 0.21);
        let a = d.asymptote(0.21);
        assert!((a.c_o - 923.4).abs() < 1e-9 && (a.f_c - 42.97).abs() < 1e-9);
        assert!((a.f_o + 97.04).abs() < 1e-9, "{a:?}");
        assert_eq!((d.gamma, d.beta, d.a, d.n), (3.63e6, 3.63e6, 301.0, 2.0));
        assert!((d.c1 / d.c0 - 283.0 / 21.0).abs() < 1e-12);
        let x_full = crate::geometry::damper_length(&crate::LegParams::PAPER, 0.0);
        let knee = SpencerDamper::matching(
            &SpencerDamper::SPENCER_1997,
            &crate::MrDamper::TABLE_2,
            x_full,
        );
        for (a, b) in [
            (knee.c0, SpencerDamper::KNEE.c0),
            (knee.k0, SpencerDamper::KNEE.k0),
            (knee.c1, SpencerDamper::KNEE.c1),
            (knee.k1, SpencerDamper::KNEE.k1),
            (knee.x0, SpencerDamper::KNEE.x0),
            (knee.alpha, SpencerDamper::KNEE.alpha),
        ] {
            assert!((a - b).abs() <= 1e-13 * b.abs(), "{a} against {b}");
        }
        // Without an offset the accumulator is relaxed at the length, also
        // with no accumulator spring at all.
        for k1 in [SpencerDamper::SPENCER_1997.k1, 0.0] {
            let shape = SpencerDamper {
                k1,
                ..SpencerDamper::SPENCER_1997
            };
            let none = crate::MrDamper {
                f_o: 0.0,
                ..bingham
            };
            let d = SpencerDamper::matching(&shape, &none, 0.21);
            assert_eq!(d.asymptote(0.21).f_o, 0.0, "k1 = {k1}");
            assert!(d.validate().is_ok());
        }
        // Spencer's own damper: z_max = sqrt(301 / 7.26e6 m^-2) = 6.44 mm.
        assert!((SpencerDamper::SPENCER_1997.z_max() - 6.4390e-3).abs() < 1e-6);
    }

    #[test]
    fn the_force_tends_to_the_asymptote_at_steady_stroke_rates() {
        // Held at a steady rate, d' and z settle: z at z_max, y' = x' - d'.
        let d = SpencerDamper::SPENCER_1997;
        let (v, x) = (0.1, 0.2);
        let mut s = DamperState::RELAXED;
        // k0 = 0 so that the branch's spring does not keep loading.
        let d = SpencerDamper { k0: 0.0, ..d };
        for _ in 0..200_000 {
            let r = d.force(x, v, s).rate;
            s.deflection += 1e-6 * r.deflection;
            s.hysteresis += 1e-6 * r.hysteresis;
        }
        let a = d.asymptote(x);
        let bingham = a.c_o * v + a.f_c + a.f_o;
        assert!((d.force(x, v, s).tension - bingham).abs() < 1e-6 * bingham.abs());
    }

    /// z' for exponents other than Spencer's 2 (which takes a shortcut),
    /// against Bouc-Wen's law written out: at a reversal-free point (d' > 0,
    /// z > 0) and one after a reversal (d' < 0, z > 0).
    #[test]
    fn the_hysteresis_rate_follows_bouc_wen_s_law_for_any_exponent() {
        for n in [1.0, 1.5, 3.0] {
            let d = SpencerDamper {
                n,
                ..SpencerDamper::SPENCER_1997
            };
            for (x_dot, z) in [(0.1, 2e-3), (-0.1, 2e-3), (0.05, -4e-3)] {
                let s = DamperState {
                    deflection: 1e-3,
                    hysteresis: z,
                };
                let f = d.force(0.2, x_dot, s);
                let v = f.rate.deflection;
                let expected = -d.gamma * v.abs() * z * z.abs().powf(n - 1.0)
                    - d.beta * v * z.abs().powf(n)
                    + d.a * v;
                assert!(
                    (f.rate.hysteresis - expected).abs() <= 1e-12 * expected.abs(),
                    "n = {n}, x' = {x_dot}, z = {z}: {} against {expected}",
                    f.rate.hysteresis
                );
                // d' = x' - y', y' = (alpha z + c0 x' + k0 d) / (c0 + c1).
                let y_dot = (d.alpha * z + d.c0 * x_dot + d.k0 * 1e-3) / (d.c0 + d.c1);
                assert!((v - (x_dot - y_dot)).abs() < 1e-15);
            }
        }
    }

    /// The tension's partials against central differences of the tension
    /// (linear in each argument: exact to rounding), and the springs'
    /// energy at a point.
    #[test]
    fn the_tension_gradient_and_the_stored_energy_are_the_force_s() {
        let d = SpencerDamper::KNEE;
        let (x, v) = (0.19, 0.08);
        let s = DamperState {
            deflection: 2e-3,
            hysteresis: -1e-3,
        };
        let t = |x: f64, v: f64, dd: f64, z: f64| {
            d.force(
                x,
                v,
                DamperState {
                    deflection: dd,
                    hysteresis: z,
                },
            )
            .tension
        };
        let h = 1e-4;
        let (dd, z) = (s.deflection, s.hysteresis);
        let differences = [
            (t(x + h, v, dd, z) - t(x - h, v, dd, z)) / (2.0 * h),
            (t(x, v + h, dd, z) - t(x, v - h, dd, z)) / (2.0 * h),
            (t(x, v, dd + h, z) - t(x, v, dd - h, z)) / (2.0 * h),
            (t(x, v, dd, z + h) - t(x, v, dd, z - h)) / (2.0 * h),
        ];
        for (i, (g, diff)) in d.tension_gradient().iter().zip(differences).enumerate() {
            assert!(
                (g - diff).abs() <= 1e-7 * diff.abs().max(1.0),
                "{i}: {g} against {diff}"
            );
        }
        let e = x - d.x0;
        let expected = 0.5 * d.k0 * 4e-6 + 0.5 * d.k1 * e * e;
        assert!((d.stored_energy(x, s) - expected).abs() <= 1e-12 * expected);
    }

    /// The internal modes' rate bound, and the fixed-step RK4 substep it
    /// sets: 2.5 over the shank's damping rate plus the internal rate at
    /// the stroke rate of a 20 rad/s knee at the largest moment arm.
    #[test]
    fn the_internal_rate_bounds_the_rk4_substep() {
        let d = SpencerDamper::SPENCER_1997;
        let z_max = (301.0f64 / 7.26e6).sqrt();
        let by_hand = 2.0 * 7.26e6 * 0.1 * z_max + (301.0 * 14000.0 + 4690.0) / 30400.0;
        assert!((d.internal_rate(0.1) - by_hand).abs() <= 1e-9 * by_hand);
        let leg = crate::LegParams::PAPER;
        let config = crate::SwingConfig {
            damper: crate::Damper::Spencer(d),
            stop: crate::ExtensionStop {
                enabled: false,
                ..crate::ExtensionStop::DEFAULT
            },
            ..crate::SwingConfig::default()
        };
        let r = leg.s * leg.b / (leg.b - leg.s);
        let c_inf = d.c0 * d.c1 / (d.c0 + d.c1);
        let lambda = c_inf * r * r / leg.inertia_about_knee() + d.internal_rate(20.0 * r);
        let expected = 2.5 / lambda;
        let got = config.effective_substep();
        assert!(
            (got - expected).abs() <= 1e-12 * expected,
            "{got} against {expected}"
        );
    }

    #[test]
    fn a_state_that_is_not_finite_is_refused_by_name() {
        let bad = [
            (f64::NAN, 0.0, "damper_deflection"),
            (0.0, f64::INFINITY, "damper_hysteresis"),
        ];
        for (deflection, hysteresis, name) in bad {
            let start = crate::ShankState {
                damper: DamperState {
                    deflection,
                    hysteresis,
                },
                ..crate::GaitTable::winter().toe_off_state()
            };
            let config = crate::SwingConfig {
                damper: crate::Damper::Spencer(SpencerDamper::KNEE),
                ..crate::SwingConfig::default()
            };
            let message = crate::Swing::new(config, start).unwrap_err().to_string();
            assert!(message.starts_with(name), "{message}");
        }
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let good = SpencerDamper::SPENCER_1997;
        assert!(good.validate().is_ok());
        let cases = [
            (SpencerDamper { c0: 0.0, ..good }, "spencer_c0"),
            (SpencerDamper { c1: -1.0, ..good }, "spencer_c1"),
            (
                SpencerDamper {
                    k0: f64::NAN,
                    ..good
                },
                "spencer_k0",
            ),
            (
                SpencerDamper {
                    alpha: -1.0,
                    ..good
                },
                "spencer_alpha",
            ),
            (SpencerDamper { n: 0.5, ..good }, "spencer_n"),
            (SpencerDamper { n: 11.0, ..good }, "spencer_n"),
            (SpencerDamper { a: 1e13, ..good }, "spencer_A"),
            (
                SpencerDamper {
                    gamma: 0.0,
                    beta: 0.0,
                    ..good
                },
                "spencer_gamma",
            ),
            (SpencerDamper { x0: 1e3, ..good }, "spencer_x0"),
        ];
        for (d, name) in cases {
            let message = d.validate().expect_err(name).to_string();
            assert!(message.starts_with(name), "{message}");
        }
    }
}
