//! The two damper models and their force conventions (docs/model.md, note 4).
//!
//! Every damper reports the axial force it applies to its pins as a **tension**
//! `T` (positive pulls the pins together, so it flexes the knee), and the power
//! its dissipative part absorbs from the leg, `P = T_dissipative * x'`.
//!
//! * [`ForceConvention::Physical`] (default): Eq. (4) is the Bingham force the MR
//!   damper resists with, tension positive: `T = f_c sgn(x') + c_o x' + f_o`; so
//!   `f_o < 0` pushes the pins apart as an accumulator does. Eq. (5) is the force
//!   the hydraulic element exerts, compression positive: `-K (x - l_o) - C x'`,
//!   i.e. `T = K (x - l_o) + C x'`. In both, the dissipative power is never
//!   negative.
//! * [`ForceConvention::PaperLiteral`]: both formulas are fed into the paper's
//!   Eq. (3) as printed, where a positive F_d pushes the pins apart. For the
//!   hydraulic damper this is the physical reading; for the MR damper it flips the
//!   sign of the whole Bingham force, so its `c_o x'` and `f_c sgn(x')` terms feed
//!   energy into the swing (negative dissipated power). Kept so that the paper's
//!   Table 2 can be evaluated as published.
//!
//! `sgn(x')` is smoothed to `tanh(x' / v_f)` with the friction velocity scale
//! `v_f` (default [`DEFAULT_FRICTION_VELOCITY`]): the dynamics stay Lipschitz, so
//! the fixed-step integrator keeps its order away from reversal, and the swing
//! converges as `v_f -> 0` (tested in `tests/convergence.rs`).

use crate::params::{magnitude_up_to, non_negative, positive};
use crate::spencer::{DamperState, SpencerDamper};
use crate::ModelError;

/// Default friction velocity scale `v_f` of the smoothed `sgn`, m/s: 0.3 % of a
/// typical peak damper speed (0.3 m/s).
pub const DEFAULT_FRICTION_VELOCITY: f64 = 1e-3;

/// How the paper's damper formulas are turned into a force on the pins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ForceConvention {
    /// Damping always dissipates; MR `f_o < 0` pushes the pins apart.
    #[default]
    Physical,
    /// Both formulas enter the paper's Eq. (3) as printed.
    PaperLiteral,
}

/// Magnetorheological damper, Bingham model, Eq. (4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MrDamper {
    /// Viscous damping coefficient c_o, N s/m (>= 0).
    pub c_o: f64,
    /// Yield (friction) force f_c, N (>= 0).
    pub f_c: f64,
    /// Force offset f_o (accumulator), N, tension positive.
    pub f_o: f64,
}

impl MrDamper {
    /// The paper's Table 2 optimum: c_o = 169.845 N s/m, f_c = 2.124 N,
    /// f_o = -153.120 N.
    pub const TABLE_2: Self = Self {
        c_o: 169.845,
        f_c: 2.124,
        f_o: -153.120,
    };
}

/// Hydraulic damper, spring-damper model, Eq. (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydraulicDamper {
    /// Spring stiffness K, N/m (>= 0).
    pub k: f64,
    /// Spring free length l_o, m (>= 0).
    pub l_o: f64,
    /// Damping coefficient C, N s/m (>= 0).
    pub c: f64,
}

impl HydraulicDamper {
    /// The paper's Table 2 optimum: K = 816.508 N/m, l_o = 3.452e-5 m,
    /// C = 2.613e-3 N s/m.
    pub const TABLE_2: Self = Self {
        k: 816.508,
        l_o: 3.452e-5,
        c: 2.613e-3,
    };
}

/// The damper between the thigh and shank pins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damper {
    /// No damper (a free knee).
    None,
    /// MR damper.
    Mr(MrDamper),
    /// Hydraulic damper.
    Hydraulic(HydraulicDamper),
    /// MR damper, Spencer et al.'s modified Bouc-Wen model
    /// ([`crate::spencer`]): the one damper with an internal state.
    Spencer(SpencerDamper),
}

/// The damper's axial force and the power its dissipative part absorbs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperForce {
    /// Axial force on the pins, N, positive in tension (pulls them together).
    pub tension: f64,
    /// Power absorbed by the dissipative part (dashpot and friction), W.
    /// Never negative in the physical convention (the Spencer damper's
    /// hysteretic element gives a little back after a reversal).
    pub dissipated_power: f64,
    /// The damper's internal state's time derivative (0 but for Spencer's).
    pub state_rate: DamperState,
}

impl Damper {
    /// Axial force at length `x` (m), lengthening rate `x_dot` (m/s) and
    /// internal state `state` (read by the Spencer damper only, which has
    /// no paper-literal reading: it is always physical).
    pub fn force(
        &self,
        convention: ForceConvention,
        friction_velocity: f64,
        x: f64,
        x_dot: f64,
        state: DamperState,
    ) -> DamperForce {
        match *self {
            Damper::None => DamperForce {
                tension: 0.0,
                dissipated_power: 0.0,
                state_rate: DamperState::RELAXED,
            },
            Damper::Mr(MrDamper { c_o, f_c, f_o }) => {
                let dissipative = f_c * (x_dot / friction_velocity).tanh() + c_o * x_dot;
                let sign = match convention {
                    ForceConvention::Physical => 1.0,
                    ForceConvention::PaperLiteral => -1.0,
                };
                DamperForce {
                    tension: sign * (dissipative + f_o),
                    dissipated_power: sign * dissipative * x_dot,
                    state_rate: DamperState::RELAXED,
                }
            }
            Damper::Hydraulic(HydraulicDamper { k, l_o, c }) => DamperForce {
                tension: k * (x - l_o) + c * x_dot,
                dissipated_power: c * x_dot * x_dot,
                state_rate: DamperState::RELAXED,
            },
            Damper::Spencer(d) => {
                let f = d.force(x, x_dot, state);
                DamperForce {
                    tension: f.tension,
                    dissipated_power: f.dissipated_power,
                    state_rate: f.rate,
                }
            }
        }
    }

    /// The partial derivatives of [`Damper::force`]'s tension with respect to
    /// the length x (N/m) and to the lengthening rate x' (N s/m), the
    /// internal state held ([`SpencerDamper::tension_gradient`] gives the
    /// Spencer damper's partials in its state too).
    pub fn tension_gradient(
        &self,
        convention: ForceConvention,
        friction_velocity: f64,
        x_dot: f64,
    ) -> (f64, f64) {
        match *self {
            Damper::None => (0.0, 0.0),
            Damper::Mr(MrDamper { c_o, f_c, .. }) => {
                let sign = match convention {
                    ForceConvention::Physical => 1.0,
                    ForceConvention::PaperLiteral => -1.0,
                };
                let tanh = (x_dot / friction_velocity).tanh();
                (
                    0.0,
                    sign * (f_c * (1.0 - tanh * tanh) / friction_velocity + c_o),
                )
            }
            Damper::Hydraulic(HydraulicDamper { k, c, .. }) => (k, c),
            Damper::Spencer(d) => {
                let g = d.tension_gradient();
                (g[0], g[1])
            }
        }
    }

    /// Whether the damper has an internal state (the Spencer damper): the
    /// swing's integrator then carries it.
    pub fn has_state(&self) -> bool {
        matches!(self, Damper::Spencer(_))
    }

    /// Rejects negative or non-finite coefficients (f_o may have either sign).
    pub fn validate(&self) -> Result<(), ModelError> {
        use ceilings::*;
        match *self {
            Damper::None => Ok(()),
            Damper::Mr(MrDamper { c_o, f_c, f_o }) => {
                non_negative("c_o", c_o)?;
                non_negative("f_c", f_c)?;
                magnitude_up_to("c_o", c_o, DAMPING, DAMPING_RULE)?;
                magnitude_up_to("f_c", f_c, FORCE, FORCE_RULE)?;
                magnitude_up_to("f_o", f_o, FORCE, FORCE_RULE)
            }
            Damper::Hydraulic(HydraulicDamper { k, l_o, c }) => {
                non_negative("K", k)?;
                non_negative("l_o", l_o)?;
                non_negative("C", c)?;
                magnitude_up_to("K", k, STIFFNESS, STIFFNESS_RULE)?;
                magnitude_up_to("l_o", l_o, FREE_LENGTH, FREE_LENGTH_RULE)?;
                magnitude_up_to("C", c, DAMPING, DAMPING_RULE)
            }
            Damper::Spencer(d) => d.validate(),
        }
    }
}

pub use crate::params::ceilings;

/// Spencer dampers and their Bingham asymptotes (here, beside the Bingham
/// damper they translate to and from, so that [`crate::spencer`] needs no
/// damper of this module).
impl SpencerDamper {
    /// The Bingham damper this one tends to at large stroke rates about the
    /// length `x` (m): viscous `c0 c1 / (c0 + c1)`, yield `alpha z_max c1 /
    /// (c0 + c1)`, offset `k1 (x - x0)`.
    pub fn asymptote(&self, x: f64) -> MrDamper {
        let share = self.c1 / (self.c0 + self.c1);
        MrDamper {
            c_o: self.c0 * share,
            f_c: self.alpha * self.z_max() * share,
            f_o: self.k1 * (x - self.x0),
        }
    }

    /// The damper with `shape`'s gamma, beta, A, n and its ratios c1 / c0,
    /// k0 / c0 and k1 / c0, whose Bingham asymptote about the length `x`
    /// (m) is `bingham` ([`SpencerDamper::asymptote`]): a Bingham fit given
    /// Spencer's low-velocity and hysteretic behaviour. `shape`'s c0, c1
    /// and alpha must be > 0 and its `k1` > 0 when `bingham.f_o` is not 0.
    pub fn matching(shape: &Self, bingham: &MrDamper, x: f64) -> Self {
        let ratio = shape.c1 / shape.c0;
        let c0 = bingham.c_o * (1.0 + ratio) / ratio;
        let scale = c0 / shape.c0;
        let k1 = shape.k1 * scale;
        let z_max = shape.z_max();
        Self {
            c0,
            k0: shape.k0 * scale,
            c1: shape.c1 * scale,
            k1,
            // (No offset: the accumulator relaxed at `x`, whatever k1.)
            x0: if bingham.f_o == 0.0 {
                x
            } else {
                x - bingham.f_o / k1
            },
            alpha: bingham.f_c * (1.0 + ratio) / ratio / z_max,
            ..*shape
        }
    }
}

/// Rejects a friction velocity scale that is not positive and finite.
pub(crate) fn validate_friction_velocity(v: f64) -> Result<(), ModelError> {
    positive("friction_velocity", v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_past_their_physical_ceilings_are_refused_naming_them() {
        let up = |v: f64| f64::from_bits(v.to_bits() + 1);
        let mr = |c_o, f_c, f_o| Damper::Mr(MrDamper { c_o, f_c, f_o }).validate();
        let hy = |k, l_o, c| Damper::Hydraulic(HydraulicDamper { k, l_o, c }).validate();
        assert!(mr(ceilings::DAMPING, ceilings::FORCE, -ceilings::FORCE).is_ok());
        assert!(hy(
            ceilings::STIFFNESS,
            ceilings::FREE_LENGTH,
            ceilings::DAMPING
        )
        .is_ok());
        let refused = [
            (mr(up(ceilings::DAMPING), 0.0, 0.0), "c_o"),
            (mr(0.0, up(ceilings::FORCE), 0.0), "f_c"),
            (mr(0.0, 0.0, -up(ceilings::FORCE)), "f_o"),
            (mr(0.0, 0.0, f64::MAX), "f_o"),
            (hy(up(ceilings::STIFFNESS), 0.0, 0.0), "K"),
            (hy(0.0, up(ceilings::FREE_LENGTH), 0.0), "l_o"),
            (hy(0.0, 0.0, up(ceilings::DAMPING)), "C"),
        ];
        for (result, name) in refused {
            let message = result.expect_err(name).to_string();
            assert!(
                message.starts_with(name) && message.contains("a unit mistake?"),
                "{message}"
            );
        }
    }

    /// Only Spencer's damper has states of its own; for the others the
    /// adaptive integrator's error norm must cover the knee's two states
    /// alone (two constant zeros more would shrink it by sqrt 2).
    #[test]
    fn only_the_spencer_damper_has_a_state() {
        let stateless = [
            Damper::None,
            Damper::Mr(MrDamper::TABLE_2),
            Damper::Hydraulic(HydraulicDamper::TABLE_2),
        ];
        assert!(stateless.iter().all(|d| !d.has_state()));
        assert!(Damper::Spencer(crate::SpencerDamper::SPENCER_1997).has_state());
    }

    #[test]
    fn physical_mr_dissipates_and_literal_mr_injects() {
        let d = Damper::Mr(MrDamper::TABLE_2);
        for v in [-0.3, -0.01, 0.0, 0.002, 0.25] {
            let p = d.force(
                ForceConvention::Physical,
                1e-3,
                0.2,
                v,
                DamperState::RELAXED,
            );
            let l = d.force(
                ForceConvention::PaperLiteral,
                1e-3,
                0.2,
                v,
                DamperState::RELAXED,
            );
            assert!(p.dissipated_power >= 0.0);
            assert!(l.dissipated_power <= 0.0);
            assert_eq!(p.tension, -l.tension);
        }
        // At rest only the offset acts: f_o < 0 is a compression (pins pushed apart).
        let rest = d.force(
            ForceConvention::Physical,
            1e-3,
            0.2,
            0.0,
            DamperState::RELAXED,
        );
        assert_eq!(rest.tension, -153.120);
    }

    #[test]
    fn hydraulic_is_a_spring_and_a_dashpot_in_both_conventions() {
        let d = Damper::Hydraulic(HydraulicDamper {
            k: 1000.0,
            l_o: 0.25,
            c: 10.0,
        });
        // Shorter than its free length: the spring pushes the pins apart.
        let f = d.force(
            ForceConvention::Physical,
            1e-3,
            0.2,
            0.1,
            DamperState::RELAXED,
        );
        assert!((f.tension - (1000.0 * -0.05 + 1.0)).abs() < 1e-12);
        assert!((f.dissipated_power - 0.1).abs() < 1e-12);
        assert_eq!(
            f,
            d.force(
                ForceConvention::PaperLiteral,
                1e-3,
                0.2,
                0.1,
                DamperState::RELAXED
            )
        );
    }

    #[test]
    fn validation_names_the_parameter() {
        let bad = Damper::Mr(MrDamper {
            c_o: -1.0,
            ..MrDamper::TABLE_2
        });
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("c_o = -1"), "{msg}");
        let bad = Damper::Hydraulic(HydraulicDamper {
            k: f64::NAN,
            ..HydraulicDamper::TABLE_2
        });
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("K = NaN"));
    }
}
