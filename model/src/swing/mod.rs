//! The stepping API: a shank state advanced step by step, by the integrator
//! the configuration names ([`crate::Integrator`]): error-controlled
//! Dormand-Prince 5(4) that runs ahead of the communication points
//! ([`adaptive`], the default), or classical Runge-Kutta (RK4) on fixed
//! substeps (here).
//!
//! Why RK4 with fixed substeps is kept: a fixed grid makes the answer depend
//! only on the substep, not on who calls `step` or with which communication
//! step, bit for bit, and its error is easy to bound (fourth order on
//! smooth input, tested in `tests/convergence.rs`). A step `dt` is cut
//! into `ceil(dt / h)` equal substeps, h = `SwingConfig::effective_substep`
//! (`max_substep` unless a stiff damper needs less for stability).

mod adaptive;
mod rk4;

pub use adaptive::{AcceptedStep, Continuation};

use crate::dopri::State;
use crate::dynamics::{knee_loads, KneeLoads};
use crate::integrator::{Integrator, Work};
use crate::spencer::DamperState;
use crate::thigh::{ThighInputs, ThighMotion};
use crate::{ModelError, SwingConfig};

/// The shank's state: time from toe-off (s), angle (rad, from the downward
/// vertical, positive forward), angular velocity (rad/s), and the damper's
/// internal state (0 but for the Spencer damper).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShankState {
    /// Time, s.
    pub t: f64,
    /// Shank angle theta_s, rad.
    pub shank_angle: f64,
    /// Shank angular velocity, rad/s.
    pub shank_angular_velocity: f64,
    /// The damper's internal state.
    pub damper: DamperState,
}

impl ShankState {
    /// The integrated states: angle, velocity, the damper's deflection and
    /// hysteretic variable.
    pub(crate) fn vector(&self) -> State {
        [
            self.shank_angle,
            self.shank_angular_velocity,
            self.damper.deflection,
            self.damper.hysteresis,
        ]
    }

    /// The state at time `t` with the integrated states `y`.
    pub(crate) fn from_vector(t: f64, y: &State) -> Self {
        Self {
            t,
            shank_angle: y[0],
            shank_angular_velocity: y[1],
            damper: DamperState {
                deflection: y[2],
                hysteresis: y[3],
            },
        }
    }
}

/// What happened so far in the swing: at substep resolution under fixed
/// RK4; located on the dense output under the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwingEvents {
    /// Largest knee flexion so far, rad, and when, s.
    pub max_flexion: (f64, f64),
    /// The first return to full extension (knee angle falls through 0).
    pub full_extension: Option<FullExtension>,
    /// Largest extension-stop force so far, N.
    pub peak_stop_force: f64,
}

/// The knee's first return to full extension (fixed RK4: linear interpolation
/// within the substep where theta_k changes sign; adaptive: the located
/// crossing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullExtension {
    /// Time from toe-off, s.
    pub t: f64,
    /// Shank angular velocity at impact, rad/s.
    pub shank_angular_velocity: f64,
    /// Knee flexion rate at impact, rad/s (negative: extending).
    pub knee_rate: f64,
}

/// The most RK4 substeps (or adaptive steps tried) one [`Swing::step`] may
/// take: about a second of work (a 1 s step at the default 0.5 ms substep
/// takes 2000), so that a finite but huge step, or a tiny `max_substep`, is
/// refused instead of looping for up to `u64::MAX` substeps.
pub const MAX_SUBSTEPS_PER_STEP: u64 = 10_000_000;

/// What one [`Swing::step`] produced: the end state, the thigh there and
/// the substeps used; the end loads on request ([`StepReport::loads`]), so
/// that a caller who needs other loads (the FMU's limb loads) does not pay
/// for them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The shank's state at the end of the step.
    pub state: ShankState,
    /// The thigh motion at the end of the step.
    pub thigh: ThighInputs,
    /// How many RK4 substeps, or adaptive steps, the step took (adaptive:
    /// 0 when it ended inside a step already taken).
    pub substeps: u64,
}

impl StepReport {
    /// The loads at the end of the step, under `config` (the swing's).
    pub fn loads(&self, config: &SwingConfig) -> KneeLoads {
        knee_loads(
            config,
            &self.thigh,
            self.state.shank_angle,
            self.state.shank_angular_velocity,
            self.state.damper,
        )
    }
}

/// A swing in progress: configuration, state and events, and the adaptive
/// integrator's continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    config: SwingConfig,
    state: ShankState,
    events: SwingEvents,
    continuation: Continuation,
    work: Work,
}

impl Swing {
    /// Starts a swing at `initial` after validating `config`.
    pub fn new(config: SwingConfig, initial: ShankState) -> Result<Self, ModelError> {
        config.validate()?;
        for (name, v) in [
            ("t", initial.t),
            ("shank_angle_start", initial.shank_angle),
            (
                "shank_angular_velocity_start",
                initial.shank_angular_velocity,
            ),
        ] {
            crate::params::finite(name, v)?;
        }
        initial.damper.validate()?;
        Ok(Self {
            config,
            state: initial,
            events: SwingEvents {
                max_flexion: (f64::NEG_INFINITY, initial.t),
                ..SwingEvents::default()
            },
            continuation: Continuation::default(),
            work: Work::default(),
        })
    }

    /// The current state.
    pub fn state(&self) -> ShankState {
        self.state
    }

    /// The events so far.
    pub fn events(&self) -> SwingEvents {
        self.events
    }

    /// The configuration.
    pub fn config(&self) -> &SwingConfig {
        &self.config
    }

    /// The adaptive integrator's state between steps (an FMU state saves it).
    pub fn continuation(&self) -> Continuation {
        self.continuation
    }

    /// What the integration cost so far.
    pub fn work(&self) -> Work {
        self.work
    }

    /// Changes the configuration mid-swing (a tunable parameter changed between
    /// steps); the state carries on, and the adaptive integrator starts
    /// afresh from it (keeping its step size) if the configuration differs.
    /// On error nothing changes.
    pub fn reconfigure(&mut self, config: SwingConfig) -> Result<(), ModelError> {
        config.validate()?;
        if config != self.config {
            self.config = config;
            self.restart();
        }
        Ok(())
    }

    /// Replaces state, events, the adaptive integrator's continuation and
    /// the work counted (restoring a saved swing).
    pub fn restore(
        &mut self,
        state: ShankState,
        events: SwingEvents,
        continuation: Continuation,
        work: Work,
    ) {
        self.state = state;
        self.events = events;
        self.continuation = continuation;
        self.work = work;
    }

    /// Model Exchange: the importer's integrator puts the shank at `state`.
    /// The events are not updated until [`Swing::record`] accepts it.
    pub fn set_state(&mut self, state: ShankState) {
        self.state = state;
        self.restart();
    }

    /// Forgets the adaptive integrator's step (it starts again from the
    /// state), keeping its step size.
    fn restart(&mut self) {
        self.continuation = Continuation {
            next_h: self.continuation.next_h,
            ..Continuation::default()
        };
    }

    /// Model Exchange: the importer accepted its step (or an event) from
    /// `from`, where the thigh was `thigh_from`, to the current state, where
    /// it is `thigh_now`: the events are updated as at the end of a substep
    /// (the full extension interpolated between the two points).
    pub fn record(&mut self, from: &ShankState, thigh_from: &ThighInputs, thigh_now: &ThighInputs) {
        let before = EventPoint::at(&self.config, thigh_from, from);
        let now = EventPoint::at(&self.config, thigh_now, &self.state);
        self.events.record(&before, None);
        self.events.record(&now, Some(&before));
    }

    /// The loads at the current state for the thigh motion `thigh`.
    pub fn loads(&self, thigh: &impl ThighMotion) -> KneeLoads {
        let s = self.state;
        knee_loads(
            &self.config,
            &thigh.at(s.t),
            s.shank_angle,
            s.shank_angular_velocity,
            s.damper,
        )
    }

    /// Advances by `dt` seconds and reports what the step produced. On error
    /// the swing is left as it was. Fixed RK4: a step that would take more
    /// than [`MAX_SUBSTEPS_PER_STEP`] substeps is refused before any work.
    /// Adaptive: `thigh` must be the motion of the previous step unless it
    /// does not [look ahead](ThighMotion::looks_ahead) or the swing was
    /// reconfigured since.
    pub fn step(&mut self, dt: f64, thigh: &impl ThighMotion) -> Result<StepReport, ModelError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ModelError::InvalidStep(dt));
        }
        match self.config.integrator {
            Integrator::Adaptive { tolerance } => {
                // Refused up front when the stiff parts, should they act
                // throughout, would need more steps than a step may take.
                let stable = self.config.stable_step();
                let bound = substep_count(dt, stable);
                if stable.is_finite() && bound > MAX_SUBSTEPS_PER_STEP {
                    return Err(ModelError::TooManySubsteps {
                        dt,
                        substep: stable,
                        substeps: bound,
                        limit: MAX_SUBSTEPS_PER_STEP,
                    });
                }
                self.step_adaptive(dt, thigh, tolerance)
            }
            Integrator::FixedRk4 => self.step_rk4(dt, thigh),
        }
    }

    /// [`Swing::step`] from the caller's clock `t` (s): an FMU's
    /// communication point, which agrees with the state's time only to
    /// rounding, is taken as the state's time first, so that the step ends
    /// exactly at `t + dt`. On error nothing changes, the time included.
    pub fn step_from(
        &mut self,
        t: f64,
        dt: f64,
        thigh: &impl ThighMotion,
    ) -> Result<StepReport, ModelError> {
        let clock = self.state.t;
        self.state.t = t;
        let report = self.step(dt, thigh);
        if report.is_err() {
            self.state.t = clock;
        }
        report
    }
}

/// `ceil(dt / max_substep)`, forgiving the rounding of `dt` (1e-12 relative) so
/// that, say, 1 ms at a 0.25 ms substep is 4 substeps and not 5.
pub fn substep_count(dt: f64, max_substep: f64) -> u64 {
    ((dt / max_substep) * (1.0 - 1e-12)).ceil().max(1.0) as u64
}

/// One instant as the event tracking sees it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct EventPoint {
    pub(crate) t: f64,
    pub(crate) knee_angle: f64,
    pub(crate) knee_rate: f64,
    pub(crate) shank_angular_velocity: f64,
    pub(crate) stop_force: f64,
}

impl EventPoint {
    /// At state `s` under the thigh `thigh` (a few subtractions, not the
    /// full loads).
    fn at(config: &SwingConfig, thigh: &ThighInputs, s: &ShankState) -> Self {
        let knee_angle = thigh.angle - s.shank_angle;
        let knee_rate = thigh.angular_velocity - s.shank_angular_velocity;
        Self {
            t: s.t,
            knee_angle,
            knee_rate,
            shank_angular_velocity: s.shank_angular_velocity,
            stop_force: config.stop.force(knee_angle, knee_rate),
        }
    }
}

impl SwingEvents {
    /// Updates the events with `now`, `previous` being the instant before it.
    pub(crate) fn record(&mut self, now: &EventPoint, previous: Option<&EventPoint>) {
        if now.knee_angle > self.max_flexion.0 {
            self.max_flexion = (now.knee_angle, now.t);
        }
        self.peak_stop_force = self.peak_stop_force.max(now.stop_force);
        if let (None, Some(p)) = (self.full_extension, previous) {
            if p.knee_angle > 0.0 && now.knee_angle <= 0.0 {
                let f = p.knee_angle / (p.knee_angle - now.knee_angle);
                let lerp = |a: f64, b: f64| a + f * (b - a);
                self.full_extension = Some(FullExtension {
                    t: lerp(p.t, now.t),
                    shank_angular_velocity: lerp(
                        p.shank_angular_velocity,
                        now.shank_angular_velocity,
                    ),
                    knee_rate: lerp(p.knee_rate, now.knee_rate),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests;
