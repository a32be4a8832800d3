//! The loads the prosthesis puts on the residual limb, for coupling with a
//! larger gait model: the knee joint's reaction force on the thigh, the
//! moment the shank side exerts on the thigh about the knee, and the hip
//! torque that moves the thigh as prescribed (the first row of the paper's
//! Eq. (1); its G has the erratum (m1 a1 + m2 l1): docs/model.md, note 2).
//!
//! From Newton-Euler on each segment (x forward, y up; moments positive
//! counter-clockwise seen from the subject's right, the sense in which the
//! angles grow, i.e. a positive moment turns a segment forward):
//!
//! ```text
//! shank:  m2 a_G = R + T e + (0, -m2 g)          (R: joint force of the thigh on the shank,
//!                                                 T e: damper tension at the shank pin, towards P1)
//! thigh:  I_H theta_t'' + m1 (r_HC1 x a_H) = T_hip + r_HC1 x (0, -m1 g)
//!                                 + r_HK x (-R) + r_HP1 x (-T e) + F_stop r_b
//! ```
//!
//! with I_H = I1 + m1 a1^2 (I1 about the thigh's centre of mass). The stop is
//! a couple between the segments (F_stop r_b on the thigh, its opposite on the
//! shank), so it puts no net force on the joint.

use crate::dynamics::{knee_loads_with, KneeLoads, SegmentTrig};
use crate::spencer::DamperState;
use crate::stop::StopPhase;
use crate::thigh::ThighInputs;
use crate::SwingConfig;

/// The thigh's mass properties (only the hip torque needs them). SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThighParams {
    /// Thigh mass m1, kg.
    pub m1: f64,
    /// Hip to thigh centre of mass a1, m.
    pub a1: f64,
    /// Thigh moment of inertia about its centre of mass I1, kg m^2.
    pub i1: f64,
}

impl ThighParams {
    /// The paper's values: m1 = 5.67 kg, a1 = 0.136 m, I1 = 0.058 kg m^2.
    pub const PAPER: Self = Self {
        m1: 5.67,
        a1: 0.136,
        i1: 0.058,
    };
}

/// The loads on the residual limb at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbLoads {
    /// Horizontal force of the knee joint on the thigh, N (forward positive).
    pub knee_force_x: f64,
    /// Vertical force of the knee joint on the thigh, N (up positive).
    pub knee_force_y: f64,
    /// Moment of the damper and the stop on the thigh about the knee, N m,
    /// counter-clockwise (thigh-forward) positive.
    pub knee_moment_on_thigh: f64,
    /// Torque the hip applies to the thigh, N m, counter-clockwise
    /// (hip flexion) positive.
    pub hip_torque: f64,
    /// The knee-level quantities they were computed with.
    pub knee: KneeLoads,
}

fn cross(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

/// The limb loads for a shank at `shank_angle` (rad) turning at
/// `shank_velocity` (rad/s) under the thigh motion `thigh`, the damper's
/// internal state `damper`.
pub fn limb_loads(
    config: &SwingConfig,
    thigh_params: &ThighParams,
    thigh: &ThighInputs,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> LimbLoads {
    let phase = config.stop.phase(thigh.angle - shank_angle);
    limb_loads_in(
        config,
        phase,
        thigh_params,
        thigh,
        shank_angle,
        shank_velocity,
        damper,
    )
}

/// [`limb_loads`] with the extension stop in the phase `phase`
/// ([`crate::knee_loads_in`]).
pub fn limb_loads_in(
    config: &SwingConfig,
    phase: StopPhase,
    thigh_params: &ThighParams,
    thigh: &ThighInputs,
    shank_angle: f64,
    shank_velocity: f64,
    damper: DamperState,
) -> LimbLoads {
    let leg = &config.leg;
    let trig = SegmentTrig::of(thigh.angle, shank_angle);
    let knee = knee_loads_with(
        config,
        phase,
        thigh,
        &trig,
        shank_angle,
        shank_velocity,
        damper,
    );
    let (st, ct, ss, cs) = (trig.sin_t, trig.cos_t, trig.sin_s, trig.cos_s);
    let (wt, at) = (thigh.angular_velocity, thigh.angular_acceleration);
    let (ws, as_) = (shank_velocity, knee.shank_angular_acceleration);
    let a_h = (thigh.hip_acceleration_x, thigh.hip_acceleration_y);
    let a_k = (
        a_h.0 + leg.l1 * (at * ct - wt * wt * st),
        a_h.1 + leg.l1 * (at * st + wt * wt * ct),
    );
    let a_g = (
        a_k.0 + leg.a2 * (as_ * cs - ws * ws * ss),
        a_k.1 + leg.a2 * (as_ * ss + ws * ws * cs),
    );
    // Pins relative to the knee, and the unit vector from the shank pin to
    // the thigh pin (the direction a tension pulls the shank pin).
    let p1 = (-leg.s * ct, -leg.s * st);
    let p2 = (leg.b * ss, -leg.b * cs);
    let d = (p1.0 - p2.0, p1.1 - p2.1);
    let length = (d.0 * d.0 + d.1 * d.1).sqrt();
    let tension = (
        knee.damper_force * d.0 / length,
        knee.damper_force * d.1 / length,
    );
    let m2 = leg.m2;
    let r = (m2 * a_g.0 - tension.0, m2 * a_g.1 - tension.1 + m2 * leg.g);
    let stop_couple = knee.stop_force * config.stop.lever_arm;
    let on_thigh = (-tension.0, -tension.1);
    let knee_moment_on_thigh = cross(p1, on_thigh) + stop_couple;

    let ThighParams { m1, a1, i1 } = *thigh_params;
    let u_t = (st, -ct);
    let r_hc1 = (a1 * u_t.0, a1 * u_t.1);
    let r_hk = (leg.l1 * u_t.0, leg.l1 * u_t.1);
    let r_hp1 = (r_hk.0 + p1.0, r_hk.1 + p1.1);
    let inertial = (i1 + m1 * a1 * a1) * at + m1 * cross(r_hc1, a_h);
    let hip_torque = inertial
        - cross(r_hc1, (0.0, -m1 * leg.g))
        - cross(r_hk, (-r.0, -r.1))
        - cross(r_hp1, on_thigh)
        - stop_couple;
    LimbLoads {
        knee_force_x: -r.0,
        knee_force_y: -r.1,
        knee_moment_on_thigh,
        hip_torque,
        knee,
    }
}
