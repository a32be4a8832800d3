//! What SwingKnee's outputs are made of: the limb loads at a communication
//! point (computed from the shank's state, the thigh and the stop's phase),
//! cached until something they depend on changes, and which output each of
//! their fields is.

use std::cell::OnceCell;

use swingknee_model::loads::{limb_loads_in, LimbLoads};
use swingknee_model::{ShankState, StopPhase, ThighInputs};

use crate::sources::Sources;
use crate::values::Values;

use super::{
    inputs, SwingKnee, DAMPER_FORCE, DAMPER_LENGTH, DAMPER_VELOCITY, DER_DAMPER_DEFLECTION,
    DER_DAMPER_HYSTERESIS, DER_SHANK_ANGULAR_VELOCITY, HIP_TORQUE, KNEE_ANGLE, KNEE_FORCE_X,
    KNEE_FORCE_Y, KNEE_MOMENT_ON_THIGH, KNEE_TORQUE, STOP_FORCE,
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

impl SwingKnee {
    /// The loads at the communication point `t` with the thigh inputs `v`:
    /// a function of the shank's state, the inputs, the input derivatives
    /// and the estimator's history only, so that every output is consistent
    /// with the inputs read back (knee_angle = thigh_angle - shank_angle) and
    /// depends on no input that ModelStructure does not declare.
    pub(super) fn loads_at(&self, sources: &Sources, v: &[f64; 5], t: f64) -> LimbLoads {
        // (Only the angle and velocity matter: the loads do not depend on t.)
        self.loads_with(&self.thigh_at(sources, v, t))
    }

    /// The loads at the shank's state under the thigh motion `thigh`, the
    /// damper at the field's level now.
    pub(super) fn loads_with(&self, thigh: &ThighInputs) -> LimbLoads {
        let state = self.shank();
        limb_loads_in(
            &self.settings.config_at(self.field_level),
            self.phase(thigh, &state),
            &self.settings.thigh,
            thigh,
            state.shank_angle,
            state.shank_angular_velocity,
            state.damper,
        )
    }

    /// The stop's phase: held between events in Model Exchange, else the
    /// knee angle's.
    pub(super) fn phase(&self, thigh: &ThighInputs, state: &ShankState) -> StopPhase {
        match &self.exchange {
            Some(x) => x.phase,
            None => self
                .settings
                .config
                .stop
                .phase(thigh.angle - state.shank_angle),
        }
    }

    /// The loads at the current communication point, from the cache when it
    /// holds them.
    pub(super) fn loads(&self, sources: &Sources, values: &Values, t: f64) -> &LimbLoads {
        self.loads
            .0
            .get_or_init(|| self.loads_at(sources, &inputs(values), t))
    }
}
