//! SwingKnee under Model Exchange: the importer's integrator moves the
//! shank's angle and velocity and the Spencer damper's two states (the
//! continuous states, those two constant 0 for the other dampers); the FMU holds the
//! extension stop's phase between events and keeps the swing's record of
//! events from the points the importer accepts.
//!
//! Events. The knee angle is the one event indicator: at theta_k = 0 the
//! stop's force jumps (its damping acts at once), so the importer must stop
//! its integrator there rather than step across. Between events the stop's
//! phase is held ([`StopPhase`]), so the right-hand side is smooth within
//! each phase; fmi2NewDiscreteStates takes the phase from the knee angle,
//! which ends the event iteration at once (the phase is a function of the
//! continuous states, and changing it changes no state). Two other places
//! are not events, by choice:
//! - the MR damper's sgn(v) is smoothed (tanh(v / friction_velocity)), so it
//!   has no kink for an integrator to find, only curvature on the scale of
//!   friction_velocity;
//! - past the end of the built-in gait data the splines' end cubics are
//!   extended, which keeps the motion twice differentiable there: a warning
//!   says so (once, at the accepted step that crosses), as in Co-Simulation.
//!   Inside the data the splines' knots are kinks of the thigh's jerk only.
//!
//! The pad's release (its push falling to 0 while the knee is still past
//! theta_k = 0) is a kink of the force, not a jump, and has no indicator.

use swingknee_model::{DamperState, ShankState, StopPhase, ThighInputs};

use super::settings::{DerivativeMode, Settings, ThighSource};
use super::{inputs, SwingKnee};
use crate::lifecycle::Experiment;
use crate::model::{StepEnd, StepNote};
use crate::sources::Sources;
use crate::values::Values;

/// What Model Exchange keeps besides the swing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exchange {
    /// The stop's phase, held between events.
    pub phase: StopPhase,
    /// The last point the importer accepted (a completed integrator step or
    /// an event).
    pub accepted: ShankState,
    /// The thigh there.
    pub accepted_thigh: ThighInputs,
}

impl Exchange {
    /// At the start of the simulation, from `initial` under `thigh`.
    pub fn start(settings: &Settings, thigh: &ThighInputs, initial: ShankState) -> Self {
        Self {
            phase: settings
                .config
                .stop
                .phase(thigh.angle - initial.shank_angle),
            accepted: initial,
            accepted_thigh: *thigh,
        }
    }
}

/// Refuses what Model Exchange cannot do: estimating the thigh's velocity
/// and acceleration from past angles, which in ME are the trial points of
/// the importer's integrator, not a sampled history; and the commanded MR
/// damper's field, whose lag would be a fifth continuous state (not yet).
pub fn check_settings(settings: &Settings) -> Result<(), String> {
    if settings.source == ThighSource::Inputs && settings.derivatives == DerivativeMode::Estimated {
        return Err("thigh_derivatives = 2 (estimate the thigh's velocity and acceleration from past angles) has no meaning in Model Exchange, where thigh_angle is set at the integrator's trial points: set thigh_derivatives = 1 and give thigh_angular_velocity and thigh_angular_acceleration as inputs, or use a built-in source (thigh_source = 2 or 3)".into());
    }
    let f = &settings.field;
    if f.acts() {
        return Err(format!("field_c_o = {} and field_f_c = {}: the commanded MR damper's field lags the command, and Model Exchange does not have that lag as a state yet: use Co-Simulation, or set both gains to 0", f.c_o_gain, f.f_c_gain));
    }
    Ok(())
}

impl SwingKnee {
    /// fmi2SetContinuousStates: the shank's angle and velocity, the damper's
    /// deflection and hysteretic variable.
    pub(super) fn set_states(&mut self, x: &[f64]) -> Result<(), String> {
        let swing = self
            .swing
            .as_mut()
            .ok_or("the swing has not been initialized")?;
        swing.set_state(ShankState {
            shank_angle: x[0],
            shank_angular_velocity: x[1],
            damper: DamperState {
                deflection: x[2],
                hysteresis: x[3],
            },
            ..swing.state()
        });
        Ok(())
    }

    /// The importer accepted the current point (time `e.time`): the events
    /// are updated from the last accepted point, the data-end warning given
    /// once, and at an event (`event`) the stop's phase is taken from the
    /// knee angle. After a step (not `event`) whose end is on the other side
    /// of the stop than the held phase, a step event is asked for: an
    /// importer that does not act on event indicators would otherwise carry
    /// the knee through the stop without its force. A point before the last
    /// accepted one (an importer that went back) records nothing.
    pub(super) fn accept(
        &mut self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
        event: bool,
    ) -> StepEnd {
        let thigh = self.thigh_at(sources, &inputs(values), e.time);
        let (Some(swing), Some(x)) = (self.swing.as_mut(), self.exchange.as_mut()) else {
            return StepEnd::default();
        };
        let phase_here = self
            .settings
            .config
            .stop
            .phase(thigh.angle - swing.state().shank_angle);
        let enter_event_mode = !event && phase_here != x.phase;
        if e.time < x.accepted.t {
            return StepEnd {
                notes: Vec::new(),
                enter_event_mode,
            };
        }
        let now = ShankState {
            t: e.time,
            ..swing.state()
        };
        swing.set_state(now);
        let was_extended = swing.events().full_extension.is_some();
        swing.record(&x.accepted, &x.accepted_thigh, &thigh);
        let mut notes: Vec<StepNote> = super::extension_note(was_extended, swing)
            .into_iter()
            .collect();
        if let ThighSource::Builtin(_) = self.settings.source {
            let f = self.settings.frequency;
            notes.extend(
                sources
                    .leaves_the_data(f, x.accepted.t, now.t)
                    .map(StepNote::Warning),
            );
        }
        if event {
            x.phase = phase_here;
        }
        x.accepted = now;
        x.accepted_thigh = thigh;
        StepEnd {
            notes,
            enter_event_mode,
        }
    }
}
