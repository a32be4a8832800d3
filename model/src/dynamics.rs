//! The shank's equation of motion about the moving knee (derivation in
//! docs/model.md).
//!
//! With x forward, y up, angles from the downward vertical and positive
//! counter-clockwise (forward), the knee K = H + l1 (sin theta_t, -cos theta_t)
//! accelerates with
//!
//! ```text
//! a_Kx = x_h'' + l1 (theta_t'' cos theta_t - theta_t'^2 sin theta_t)
//! a_Ky = y_h'' + l1 (theta_t'' sin theta_t + theta_t'^2 cos theta_t)
//! ```
//!
//! and the moment balance of the shank about K (Euler's equation about a moving
//! point, I_K = I2 + m2 a2^2) is
//!
//! ```text
//! I_K theta_s'' = -m2 a2 [ (g + a_Ky) sin theta_s + a_Kx cos theta_s ] - Q_k
//! ```
//!
//! where `Q_k` is the flexion torque of the damper and the stop on the knee
//! (theta_k = theta_t - theta_s, so a flexion torque turns the shank backward).

use crate::damper::DamperForce;
use crate::geometry::length_and_arm;
use crate::spencer::DamperState;
use crate::stop::StopPhase;
use crate::thigh::ThighInputs;
use crate::SwingConfig;

/// Everything the leg does at one instant. SI units; torques about the knee
/// axis positive in the flexion direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeLoads {
    /// Knee flexion theta_k = theta_t - theta_s, rad.
    pub knee_angle: f64,
    /// Knee flexion rate, rad/s.
    pub knee_rate: f64,
    /// Damper length x, m.
    pub damper_length: f64,
    /// Damper lengthening rate x', m/s.
    pub damper_velocity: f64,
    /// Damper axial force, N, positive in tension (pins pulled together).
    pub damper_force: f64,
    /// The damper's torque on the knee, N m, flexion positive.
    pub knee_torque: f64,
    /// Extension-stop force, N (>= 0).
    pub stop_force: f64,
    /// Power absorbed by the damper's dissipative part, W.
    pub dissipated_power: f64,
    /// Shank angular acceleration theta_s'', rad/s^2.
    pub shank_angular_acceleration: f64,
    /// The damper's internal state's rate (0 but for the Spencer damper).
    pub damper_state_rate: DamperState,
}

/// Evaluates the loads and the shank's acceleration for a shank at
/// `shank_angle` (rad) turning at `shank_velocity` (rad/s), the damper's
/// internal state `damper` ([`DamperState::RELAXED`] for a damper without one).
#[inline]
pub fn knee_loads(
    config: &SwingConfig,
    thigh: &ThighInputs,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> KneeLoads {
    let phase = config.stop.phase(thigh.angle - shank_angle);
    knee_loads_in(config, phase, thigh, shank_angle, shank_velocity, damper)
}

/// [`knee_loads`] with the extension stop in the phase `phase` whatever the
/// knee angle (Model Exchange between events, [`StopPhase`]).
#[inline]
pub fn knee_loads_in(
    config: &SwingConfig,
    phase: StopPhase,
    thigh: &ThighInputs,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> KneeLoads {
    let trig = SegmentTrig::of(thigh.angle, shank_angle);
    knee_loads_with(
        config,
        phase,
        thigh,
        &trig,
        shank_angle,
        shank_velocity,
        damper,
    )
}

/// The sines and cosines of the thigh and shank angles, which the knee's
/// and the limb's loads share (computed once for both, [`crate::loads`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SegmentTrig {
    pub(crate) sin_t: f64,
    pub(crate) cos_t: f64,
    pub(crate) sin_s: f64,
    pub(crate) cos_s: f64,
}

impl SegmentTrig {
    /// Of the thigh angle `thigh` and the shank angle `shank`, rad.
    #[inline]
    pub(crate) fn of(thigh: f64, shank: f64) -> Self {
        let (sin_t, cos_t) = thigh.sin_cos();
        let (sin_s, cos_s) = shank.sin_cos();
        Self {
            sin_t,
            cos_t,
            sin_s,
            cos_s,
        }
    }
}

/// [`knee_loads_in`] with the segments' sines and cosines given.
#[inline]
pub(crate) fn knee_loads_with(
    config: &SwingConfig,
    phase: StopPhase,
    thigh: &ThighInputs,
    trig: &SegmentTrig,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> KneeLoads {
    let leg = &config.leg;
    let knee_angle = thigh.angle - shank_angle;
    let knee_rate = thigh.angular_velocity - shank_velocity;
    let SegmentTrig {
        sin_t,
        cos_t,
        sin_s,
        cos_s,
    } = *trig;
    // sin and cos of theta_k = theta_t - theta_s from those of the segments.
    let (x, arm) = length_and_arm(
        leg,
        sin_t * cos_s - cos_t * sin_s,
        cos_t * cos_s + sin_t * sin_s,
    );
    let x_dot = -arm * knee_rate;
    let DamperForce {
        tension,
        dissipated_power,
        state_rate,
    } = config.damper.force(
        config.convention,
        config.friction_velocity,
        x,
        x_dot,
        damper,
    );
    let knee_torque = tension * arm;
    let stop_force = config.stop.force_in(phase, knee_angle, knee_rate);
    let flexion_torque = knee_torque + stop_force * config.stop.lever_arm;

    let w2 = thigh.angular_velocity * thigh.angular_velocity;
    let alpha = thigh.angular_acceleration;
    let a_kx = thigh.hip_acceleration_x + leg.l1 * (alpha * cos_t - w2 * sin_t);
    let a_ky = thigh.hip_acceleration_y + leg.l1 * (alpha * sin_t + w2 * cos_t);
    let gravity_and_knee = -leg.m2 * leg.a2 * ((leg.g + a_ky) * sin_s + a_kx * cos_s);
    KneeLoads {
        knee_angle,
        knee_rate,
        damper_length: x,
        damper_velocity: x_dot,
        damper_force: tension,
        knee_torque,
        stop_force,
        dissipated_power,
        shank_angular_acceleration: (gravity_and_knee - flexion_torque) / leg.inertia_about_knee(),
        damper_state_rate: state_rate,
    }
}
