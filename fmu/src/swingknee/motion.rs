//! The thigh motion a step or an instant of SwingKnee sees: with
//! thigh_source = inputs, a Taylor expansion of the inputs (and their
//! derivatives, given or estimated) about the communication point; else the
//! built-in motion (the resources' or the user's gait file's).

use swingknee_model::{AngleHistory, ExtrapolatedInputs, ThighInputs, ThighMotion};

use super::settings::{DerivativeMode, ThighSource};
use super::SwingKnee;
use crate::sources::{BuiltinMotion, Sources};

/// The thigh motion for one step or one instant.
pub(super) enum Motion<'a> {
    Inputs(ExtrapolatedInputs),
    Builtin(BuiltinMotion<'a>),
}

impl ThighMotion for Motion<'_> {
    fn at(&self, t: f64) -> ThighInputs {
        match self {
            Motion::Inputs(m) => m.at(t),
            Motion::Builtin(m) => m.at(t),
        }
    }
    fn next_knot(&self, t: f64) -> Option<f64> {
        match self {
            Motion::Inputs(m) => m.next_knot(t),
            Motion::Builtin(m) => m.next_knot(t),
        }
    }
    fn looks_ahead(&self) -> bool {
        match self {
            Motion::Inputs(m) => m.looks_ahead(),
            Motion::Builtin(m) => m.looks_ahead(),
        }
    }
}

impl SwingKnee {
    /// The motion implied by the settings, the thigh inputs `v` and their
    /// derivatives at the communication point `t0` (`history` includes its
    /// angle).
    pub(super) fn motion<'a>(
        &self,
        sources: &'a Sources,
        v: &[f64; 5],
        history: &AngleHistory,
        t0: f64,
    ) -> Motion<'a> {
        let s = &self.settings;
        match s.source {
            ThighSource::Builtin(which) => {
                Motion::Builtin(sources.motion(which, s.amplitude, s.frequency))
            }
            ThighSource::Inputs => {
                let der = &self.input_derivatives;
                let (angle, velocity, acceleration, jerk) = match s.derivatives {
                    DerivativeMode::Inputs => (v[0], v[1], v[2], der[2][0]),
                    DerivativeMode::Estimated if self.angle_derivatives_given => {
                        (v[0], der[0][0], der[0][1], 0.0)
                    }
                    DerivativeMode::Estimated => {
                        let (_, w, a) = history.estimate().unwrap_or((v[0], 0.0, 0.0));
                        (v[0], w, a, 0.0)
                    }
                };
                // A Taylor expansion about the communication point: the angle
                // moves with its velocity and acceleration, so that the inputs
                // stay consistent within the step.
                Motion::Inputs(ExtrapolatedInputs {
                    at_t0: ThighInputs {
                        angle,
                        angular_velocity: velocity,
                        angular_acceleration: acceleration,
                        hip_acceleration_x: v[3],
                        hip_acceleration_y: v[4],
                    },
                    rate: ThighInputs {
                        angle: velocity,
                        angular_velocity: acceleration,
                        angular_acceleration: jerk,
                        hip_acceleration_x: der[3][0],
                        hip_acceleration_y: der[4][0],
                    },
                    rate2: ThighInputs {
                        angle: acceleration,
                        angular_velocity: jerk,
                        angular_acceleration: der[2][1],
                        hip_acceleration_x: der[3][1],
                        hip_acceleration_y: der[4][1],
                    },
                    t0,
                })
            }
        }
    }

    /// The history with the thigh angle `angle` at `t` as its newest sample.
    pub(super) fn history_at(&self, t: f64, angle: f64) -> AngleHistory {
        let mut h = self.history;
        h.push(t, angle);
        h
    }

    /// The thigh at the communication point (or ME time) `t` with the thigh
    /// inputs `v`: an affine function of `v` (the inputs themselves, or the
    /// estimator's linear fit), or the built-in motion.
    pub(super) fn thigh_at(&self, sources: &Sources, v: &[f64; 5], t: f64) -> ThighInputs {
        self.motion(sources, v, &self.history_at(t, v[0]), t).at(t)
    }
}
