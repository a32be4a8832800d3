//! What SwingKnee's outputs are made of: the limb loads at a communication
//! point, cached until something they depend on changes, and which output
//! each of their fields is.

use std::cell::OnceCell;

use swingknee_model::loads::LimbLoads;

use super::{
    DAMPER_FORCE, DAMPER_LENGTH, DAMPER_VELOCITY, DER_DAMPER_DEFLECTION, DER_DAMPER_HYSTERESIS,
    DER_SHANK_ANGULAR_VELOCITY, HIP_TORQUE, KNEE_ANGLE, KNEE_FORCE_X, KNEE_FORCE_Y,
    KNEE_MOMENT_ON_THIGH, KNEE_TORQUE, STOP_FORCE,
};

/// The loads at the current communication point once computed, None until
/// then and again after anything they depend on changes: the one dirty flag
/// between the values and the outputs. A cache, not a state: it compares
/// equal whatever it holds, and is not serialized.
#[derive(Debug, Clone, Default)]
pub struct LoadsCache(pub(super) OnceCell<LimbLoads>);

impl PartialEq for LoadsCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The output with value reference `vr` that the limb loads `l` carry, if
/// it is one of them (every output but the shank's state).
pub(super) fn load_output(l: &LimbLoads, vr: usize) -> Option<f64> {
    Some(match vr {
        KNEE_ANGLE => l.knee.knee_angle,
        DAMPER_LENGTH => l.knee.damper_length,
        DAMPER_VELOCITY => l.knee.damper_velocity,
        DAMPER_FORCE => l.knee.damper_force,
        KNEE_TORQUE => l.knee.knee_torque,
        STOP_FORCE => l.knee.stop_force,
        KNEE_FORCE_X => l.knee_force_x,
        KNEE_FORCE_Y => l.knee_force_y,
        KNEE_MOMENT_ON_THIGH => l.knee_moment_on_thigh,
        HIP_TORQUE => l.hip_torque,
        DER_SHANK_ANGULAR_VELOCITY => l.knee.shank_angular_acceleration,
        DER_DAMPER_DEFLECTION => l.knee.damper_state_rate.deflection,
        DER_DAMPER_HYSTERESIS => l.knee.damper_state_rate.hysteresis,
        _ => return None,
    })
}
