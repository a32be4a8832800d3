//! The analytic gradient of the shank's angular acceleration (the right-hand
//! side of [`crate::dynamics`]) with respect to the shank's state and the
//! thigh's inputs: the Jacobian an implicit integrator or a Model Exchange
//! importer needs, exact where finite differences are only approximate and
//! about as cheap as one evaluation of the loads.
//!
//! With theta_k = theta_t - theta_s, k' = theta_t' - theta_s', the damper
//! tension T(x, x'), x' = -r k', its torque tau = T r and the stop's force F:
//!
//! ```text
//! d tau / d theta_k = (dT/dx (-r) + dT/dx' (-r' k')) r + T r'      r' = dr/dtheta_k
//! d tau / d k'      = -dT/dx' r^2
//! Q = tau + F L                 (the flexion torque, L the stop's lever arm)
//! I_K theta_s'' = G - Q,  G = -m2 a2 [(g + a_Ky) sin theta_s + a_Kx cos theta_s]
//! ```
//!
//! and G's partials follow from the knee's acceleration (a_Kx, a_Ky) in
//! [`crate::dynamics`]. Units: rad/s^2 per unit of each argument (per rad,
//! per rad/s, per rad/s^2, per m/s^2). Where the stop or the friction has a
//! kink the gradient is the one-sided one of the branch the point is on.

use crate::damper::{Damper, DamperForce};
use crate::geometry::{arm_slope, length_and_arm};
use crate::spencer::DamperState;
use crate::stop::StopPhase;
use crate::thigh::ThighInputs;
use crate::SwingConfig;

/// The partial derivatives of theta_s'' at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerationGradient {
    /// d theta_s'' / d theta_s, 1/s^2.
    pub shank_angle: f64,
    /// d theta_s'' / d theta_s', 1/s.
    pub shank_angular_velocity: f64,
    /// d theta_s'' / d (each thigh input), field by field: per rad, per
    /// rad/s, per rad/s^2, and per m/s^2 for the hip's accelerations.
    pub thigh: ThighInputs,
    /// d theta_s'' / d (the damper's deflection, its hysteretic variable),
    /// 1/(m s^2): 0 but for the Spencer damper.
    pub damper_state: [f64; 2],
}

/// The gradient of `knee_loads(config, thigh, shank_angle,
/// shank_velocity, damper).shank_angular_acceleration`.
pub fn acceleration_gradient(
    config: &SwingConfig,
    thigh: &ThighInputs,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> AccelerationGradient {
    let phase = config.stop.phase(thigh.angle - shank_angle);
    acceleration_gradient_in(config, phase, thigh, shank_angle, shank_velocity, damper)
}

/// The gradient of [`crate::knee_loads_in`]'s acceleration: the stop held in
/// `phase` (the Jacobian of the right-hand side a Model Exchange importer
/// integrates between events).
pub fn acceleration_gradient_in(
    config: &SwingConfig,
    phase: StopPhase,
    thigh: &ThighInputs,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> AccelerationGradient {
    let leg = &config.leg;
    let knee_angle = thigh.angle - shank_angle;
    let knee_rate = thigh.angular_velocity - shank_velocity;
    let (sin_t, cos_t) = thigh.angle.sin_cos();
    let (sin_s, cos_s) = shank_angle.sin_cos();
    let sin_k = sin_t * cos_s - cos_t * sin_s;
    let cos_k = cos_t * cos_s + sin_t * sin_s;
    let (x, arm) = length_and_arm(leg, sin_k, cos_k);
    let slope = arm_slope(leg, sin_k, x, arm);
    let x_dot = -arm * knee_rate;
    let DamperForce { tension, .. } = config.damper.force(
        config.convention,
        config.friction_velocity,
        x,
        x_dot,
        damper,
    );
    let (dt_dx, dt_dxdot) =
        config
            .damper
            .tension_gradient(config.convention, config.friction_velocity, x_dot);
    let (df_dk, df_drate) = config.stop.force_gradient_in(phase, knee_angle, knee_rate);
    let lever = config.stop.lever_arm;
    // The flexion torque Q's partials in theta_k and k'.
    let dq_dk =
        (dt_dx * -arm + dt_dxdot * -slope * knee_rate) * arm + tension * slope + lever * df_dk;
    let dq_drate = -dt_dxdot * arm * arm + lever * df_drate;

    let (w, alpha) = (thigh.angular_velocity, thigh.angular_acceleration);
    let a_kx = thigh.hip_acceleration_x + leg.l1 * (alpha * cos_t - w * w * sin_t);
    let a_ky = thigh.hip_acceleration_y + leg.l1 * (alpha * sin_t + w * w * cos_t);
    let m = -leg.m2 * leg.a2;
    // G = m [(g + a_Ky) sin theta_s + a_Kx cos theta_s] and its partials.
    let dg_ds = m * ((leg.g + a_ky) * cos_s - a_kx * sin_s);
    let dg_dkx = m * cos_s;
    let dg_dky = m * sin_s;
    let dkx_dt = leg.l1 * (-alpha * sin_t - w * w * cos_t);
    let dky_dt = leg.l1 * (alpha * cos_t - w * w * sin_t);
    let dg_dt = dg_dkx * dkx_dt + dg_dky * dky_dt;
    let dg_dw = dg_dkx * (-2.0 * w * leg.l1 * sin_t) + dg_dky * (2.0 * w * leg.l1 * cos_t);
    let dg_dalpha = dg_dkx * leg.l1 * cos_t + dg_dky * leg.l1 * sin_t;

    let inertia = leg.inertia_about_knee();
    let damper_state = match config.damper {
        Damper::Spencer(d) => {
            let g = d.tension_gradient();
            [-arm * g[2] / inertia, -arm * g[3] / inertia]
        }
        _ => [0.0, 0.0],
    };
    AccelerationGradient {
        damper_state,
        shank_angle: (dg_ds + dq_dk) / inertia,
        shank_angular_velocity: dq_drate / inertia,
        thigh: ThighInputs {
            angle: (dg_dt - dq_dk) / inertia,
            angular_velocity: (dg_dw - dq_drate) / inertia,
            angular_acceleration: dg_dalpha / inertia,
            hip_acceleration_x: dg_dkx / inertia,
            hip_acceleration_y: dg_dky / inertia,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{knee_loads, Damper, ForceConvention, HydraulicDamper, MrDamper};
    use proptest::prelude::*;

    /// The dampers and conventions the gradient must handle, with the stop on.
    fn config(which: u8) -> SwingConfig {
        let (damper, convention) = match which {
            0 => (Damper::Mr(MrDamper::TABLE_2), ForceConvention::Physical),
            1 => (Damper::Mr(MrDamper::TABLE_2), ForceConvention::PaperLiteral),
            // Stronger friction, so that the tanh's curvature matters.
            2 => (
                Damper::Mr(MrDamper {
                    c_o: 900.0,
                    f_c: 40.0,
                    f_o: -97.0,
                }),
                ForceConvention::Physical,
            ),
            3 => (
                Damper::Hydraulic(HydraulicDamper {
                    k: 4630.5,
                    l_o: 0.188,
                    c: 773.2,
                }),
                ForceConvention::Physical,
            ),
            _ => (Damper::None, ForceConvention::Physical),
        };
        SwingConfig {
            damper,
            convention,
            ..SwingConfig::default()
        }
    }

    /// theta_s'' with the seven arguments in one array (shank angle and
    /// velocity, then the thigh inputs in field order).
    fn acceleration(config: &SwingConfig, p: &[f64; 7]) -> f64 {
        let thigh = ThighInputs {
            angle: p[2],
            angular_velocity: p[3],
            angular_acceleration: p[4],
            hip_acceleration_x: p[5],
            hip_acceleration_y: p[6],
        };
        knee_loads(config, &thigh, p[0], p[1], DamperState::RELAXED).shank_angular_acceleration
    }

    /// Whether a central difference of width 2h about `p` crosses a kink of
    /// the stop (contact at theta_k = 0, the pad starting to pull) or of
    /// the friction's smoothed sgn (not a kink, but curved on the scale of
    /// the friction velocity).
    fn near_a_kink(config: &SwingConfig, p: &[f64; 7], h: f64) -> bool {
        let (knee, rate) = (p[2] - p[0], p[3] - p[1]);
        let stop = &config.stop;
        let push = stop.stiffness * -knee + stop.damping * -rate;
        let reach = 4.0 * h * (1.0 + p.iter().map(|v| v.abs()).fold(0.0, f64::max));
        knee.abs() < reach
            || push.abs() < reach * (stop.stiffness + stop.damping)
            || (rate.abs() * 0.1) < 20.0 * config.friction_velocity
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

        #[test]
        fn matches_central_differences(
            which in 0u8..5,
            shank in -1.6f64..0.6,
            shank_velocity in -12.0f64..12.0,
            knee in -0.05f64..1.3,
            thigh_velocity in -6.0f64..6.0,
            alpha in -60.0f64..60.0,
            ax in -8.0f64..8.0,
            ay in -8.0f64..8.0,
        ) {
            let c = config(which);
            let p = [shank, shank_velocity, shank + knee, thigh_velocity, alpha, ax, ay];
            let h = 1e-6;
            prop_assume!(!near_a_kink(&c, &p, h));
            let thigh = ThighInputs {
                angle: p[2],
                angular_velocity: p[3],
                angular_acceleration: p[4],
                hip_acceleration_x: p[5],
                hip_acceleration_y: p[6],
            };
            let g = acceleration_gradient(&c, &thigh, p[0], p[1], DamperState::RELAXED);
            let analytic = [
                g.shank_angle,
                g.shank_angular_velocity,
                g.thigh.angle,
                g.thigh.angular_velocity,
                g.thigh.angular_acceleration,
                g.thigh.hip_acceleration_x,
                g.thigh.hip_acceleration_y,
            ];
            for i in 0..7 {
                let step = h * p[i].abs().max(1.0);
                let (mut up, mut down) = (p, p);
                up[i] += step;
                down[i] -= step;
                let fd = (acceleration(&c, &up) - acceleration(&c, &down)) / (2.0 * step);
                let scale = fd.abs().max(analytic[i].abs()).max(1.0);
                prop_assert!(
                    (analytic[i] - fd).abs() <= 1e-5 * scale,
                    "argument {i}: analytic {} vs difference {fd} at {p:?}, damper {which}",
                    analytic[i]
                );
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

        /// With the phase held (Model Exchange between events) the gradient is
        /// that of the held right-hand side, on both sides of theta_k = 0: in
        /// contact past it, free before it.
        #[test]
        fn held_phases_match_central_differences(
            which in 0u8..5,
            contact in any::<bool>(),
            shank in -1.6f64..0.6,
            shank_velocity in -12.0f64..12.0,
            knee in -0.02f64..0.02,
            thigh_velocity in -6.0f64..6.0,
        ) {
            let c = config(which);
            let phase = if contact { StopPhase::Contact } else { StopPhase::Free };
            let p = [shank, shank_velocity, shank + knee, thigh_velocity, 3.0, 0.5, -1.0];
            let h = 1e-6;
            let stop = &c.stop;
            let push = stop.stiffness * -knee + stop.damping * -(p[3] - p[1]);
            prop_assume!(push.abs() > 1e-3 * (stop.stiffness + stop.damping));
            prop_assume!(((p[3] - p[1]).abs() * 0.1) >= 20.0 * c.friction_velocity);
            let thigh = |p: &[f64; 7]| ThighInputs {
                angle: p[2],
                angular_velocity: p[3],
                angular_acceleration: p[4],
                hip_acceleration_x: p[5],
                hip_acceleration_y: p[6],
            };
            let f = |p: &[f64; 7]| {
                crate::knee_loads_in(&c, phase, &thigh(p), p[0], p[1], DamperState::RELAXED).shank_angular_acceleration
            };
            let g = acceleration_gradient_in(&c, phase, &thigh(&p), p[0], p[1], DamperState::RELAXED);
            let analytic = [g.shank_angle, g.shank_angular_velocity, g.thigh.angle, g.thigh.angular_velocity];
            for i in 0..4 {
                let step = h * p[i].abs().max(1.0);
                let (mut up, mut down) = (p, p);
                up[i] += step;
                down[i] -= step;
                let fd = (f(&up) - f(&down)) / (2.0 * step);
                let scale = fd.abs().max(analytic[i].abs()).max(1.0);
                prop_assert!(
                    (analytic[i] - fd).abs() <= 1e-5 * scale,
                    "argument {i}: analytic {} vs difference {fd} at {p:?}, {phase:?}",
                    analytic[i]
                );
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        /// With Spencer's damper the shank's acceleration also depends on the
        /// damper's two states, linearly (through the tension): the
        /// gradient's partials in them are central differences of the
        /// acceleration; the other dampers have none (0).
        #[test]
        fn the_damper_state_partials_match_central_differences(
            shank in -1.6f64..0.6,
            shank_velocity in -12.0f64..12.0,
            knee in 0.05f64..1.3,
            deflection in -0.01f64..0.01,
            hysteresis in -0.01f64..0.01,
        ) {
            let thigh = ThighInputs {
                angle: shank + knee,
                angular_velocity: 1.0,
                angular_acceleration: 3.0,
                hip_acceleration_x: 0.5,
                hip_acceleration_y: -1.0,
            };
            let spencer = SwingConfig {
                damper: Damper::Spencer(crate::SpencerDamper::KNEE),
                ..SwingConfig::default()
            };
            let state = DamperState { deflection, hysteresis };
            let f = |s: DamperState| {
                knee_loads(&spencer, &thigh, shank, shank_velocity, s).shank_angular_acceleration
            };
            let g = acceleration_gradient(&spencer, &thigh, shank, shank_velocity, state);
            let h = 1e-6;
            let by_deflection = (f(DamperState { deflection: deflection + h, ..state })
                - f(DamperState { deflection: deflection - h, ..state }))
                / (2.0 * h);
            let by_hysteresis = (f(DamperState { hysteresis: hysteresis + h, ..state })
                - f(DamperState { hysteresis: hysteresis - h, ..state }))
                / (2.0 * h);
            for (i, fd) in [by_deflection, by_hysteresis].into_iter().enumerate() {
                let analytic = g.damper_state[i];
                prop_assert!(fd.abs() > 1.0, "state {i}: the acceleration depends on it ({fd})");
                prop_assert!(
                    (analytic - fd).abs() <= 1e-6 * fd.abs(),
                    "state {i}: analytic {analytic} vs difference {fd}"
                );
            }
            for which in 0u8..5 {
                let g = acceleration_gradient(&config(which), &thigh, shank, shank_velocity, state);
                prop_assert_eq!(g.damper_state, [0.0, 0.0]);
            }
        }
    }

    #[test]
    fn a_held_phase_continues_the_force_across_contact() {
        let stop = crate::ExtensionStop::default();
        // Just before contact, extending: held in contact, the pad already
        // pushes (its damping); free, nothing. Past contact, free: nothing.
        assert!(stop.force_in(StopPhase::Contact, 1e-4, -3.0) > 0.0);
        assert_eq!(stop.force(1e-4, -3.0), 0.0);
        assert_eq!(stop.force_in(StopPhase::Free, -1e-3, -3.0), 0.0);
        assert_eq!(
            stop.force(-1e-3, -3.0),
            stop.force_in(StopPhase::Contact, -1e-3, -3.0)
        );
        assert_eq!(stop.phase(0.0), StopPhase::Contact);
        assert_eq!(stop.phase(1e-300), StopPhase::Free);
    }

    #[test]
    fn inside_the_stop_the_pad_stiffens_the_shank() {
        let c = config(3);
        let thigh = ThighInputs {
            angle: 0.2,
            ..ThighInputs::default()
        };
        // theta_k = -0.01 rad, the shank turning forward: the pad pushes.
        let (q, w) = (0.21, 1.0);
        assert!(knee_loads(&c, &thigh, q, w, DamperState::RELAXED).stop_force > 0.0);
        let inside = acceleration_gradient(&c, &thigh, q, w, DamperState::RELAXED);
        let free = SwingConfig {
            stop: crate::ExtensionStop {
                enabled: false,
                ..c.stop
            },
            ..c
        };
        let outside = acceleration_gradient(&free, &thigh, q, w, DamperState::RELAXED);
        let inertia = c.leg.inertia_about_knee();
        let lever = c.stop.lever_arm;
        let expected = c.stop.stiffness * lever * lever / inertia;
        assert!(
            ((outside.shank_angle - inside.shank_angle) - expected).abs() <= 1e-9 * expected,
            "{} vs {expected}",
            outside.shank_angle - inside.shank_angle
        );
    }
}
