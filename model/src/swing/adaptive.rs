//! [`Swing::step`] under [`Integrator::Adaptive`](crate::Integrator): error-
//! controlled Dormand-Prince 5(4) steps ([`crate::dopri`]) that run ahead of
//! the communication points, which are served from the steps' dense output.
//!
//! Why this way: away from the stop the swing is smooth, and at the default
//! tolerance a step spans several milliseconds; cutting every step at each
//! 1 ms communication point would cost a step per point whatever the
//! tolerance. So the integrator keeps the step it is in ([`AcceptedStep`])
//! and the swing's state at a communication point is the step's dense
//! output there (4th order, within the tolerance): the answer does not
//! depend on the communication step beyond that. A motion that the caller
//! rebuilds every step (an FMI master's inputs, [`ThighMotion::looks_ahead`]
//! false) is integrated to the step's end exactly and nothing is kept.
//!
//! Where the stop's damping makes the force jump, the contact is an event:
//! between events the stop's phase is held ([`StopPhase`], as under Model
//! Exchange); a step across a change of phase is redone to the crossing,
//! found on the step's dense output (Illinois), and the phase changes there.
//! The events of the swing are located on the dense output too: full
//! extension at the crossing (exactly, where the stop is on), peak flexion
//! where the knee's rate changes sign. Steps land on the thigh's spline knots
//! ([`ThighMotion::next_knot`]) instead of stepping across them.

use super::{EventPoint, FullExtension, ShankState, StepReport, Swing, MAX_SUBSTEPS_PER_STEP};
use crate::dopri::{self, State};
use crate::dynamics::knee_loads_in;
use crate::integrator::Work;
use crate::spencer::DamperState;
use crate::stop::StopPhase;
use crate::thigh::ThighMotion;
use crate::{ModelError, SwingConfig, SwingEvents};

/// The nominal scales of the shank's angle (rad) and velocity (rad/s), and
/// of the Spencer damper's deflection and hysteretic variable (m: some
/// millimetres, the hysteretic variable's saturation).
const NOMINAL: State = [1.0, 5.0, 1e-2, 1e-2];

/// The first step tried, s (the controller grows or shrinks it from there).
const FIRST_STEP: f64 = 1e-3;

/// One accepted Dormand-Prince step: what interpolating inside it and
/// continuing after it need, bit for bit (an FMU state saves it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcceptedStep {
    /// Start time, s.
    pub t0: f64,
    /// End time, s (`t0 + h`, or the knot or crossing it landed on exactly).
    pub t1: f64,
    /// The step's length in the formulas, s (`t1 - t0` up to rounding).
    pub h: f64,
    /// Shank angle (rad), angular velocity (rad/s), the damper's
    /// deflection and hysteretic variable (m) at `t0`.
    pub y0: [f64; 4],
    /// The same at `t1`.
    pub y1: [f64; 4],
    /// The seven stages: the states' time derivatives (rad/s, rad/s^2,
    /// m/s, m/s).
    pub k: [[f64; 4]; 7],
    /// The stop's phase during the step.
    pub phase: StopPhase,
    /// Whether the phase changes at the step's end (a contact made or left).
    pub ends_at_event: bool,
}

impl AcceptedStep {
    /// The states at `t` in `[t0, t1]` (dense output).
    pub fn at(&self, t: f64) -> [f64; 4] {
        let theta = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        dopri::dense(self.y0, self.y1, &self.k, self.h, theta)
    }

    /// The stop's phase after the step.
    pub fn phase_after(&self) -> StopPhase {
        match (self.ends_at_event, self.phase) {
            (false, p) => p,
            (true, StopPhase::Free) => StopPhase::Contact,
            (true, StopPhase::Contact) => StopPhase::Free,
        }
    }
}

/// The adaptive integrator's state between two [`Swing::step`]s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Continuation {
    /// The accepted step the swing's time lies in, if the integrator is
    /// ahead of the swing (at the step's end).
    pub step: Option<AcceptedStep>,
    /// The step size to try next, s (0: the first step, [`FIRST_STEP`]).
    pub next_h: f64,
    /// Without a step: the stop's phase at the swing's state, if held (None:
    /// the knee angle's there).
    pub phase: Option<StopPhase>,
}

/// One [`Swing::step`]'s integrator.
struct Run<'a, M> {
    config: &'a SwingConfig,
    thigh: &'a M,
    tolerance: f64,
    /// The states the error is controlled on (2, or 4 with the damper's).
    active: usize,
    continuation: Continuation,
    work: Work,
    /// Steps tried so far in this [`Swing::step`], and how many it may try.
    attempts: u64,
    max_attempts: u64,
}

impl<M: ThighMotion> Run<'_, M> {
    /// The states' time derivative at `t` in the phase `phase`.
    fn f(&mut self, phase: StopPhase, t: f64, y: State) -> State {
        self.work.evaluations += 1;
        let u = self.thigh.at(t);
        let damper = DamperState {
            deflection: y[2],
            hysteresis: y[3],
        };
        let l = knee_loads_in(self.config, phase, &u, y[0], y[1], damper);
        [
            y[1],
            l.shank_angular_acceleration,
            l.damper_state_rate.deflection,
            l.damper_state_rate.hysteresis,
        ]
    }

    /// The knee angle at `t` with the shank at angle `q`, rad.
    fn knee(&self, t: f64, q: f64) -> f64 {
        self.thigh.at(t).angle - q
    }

    /// The next accepted step from where the integrator is (the end of its
    /// step, or the swing's `(t, y)` when it has none), ending at `limit` at
    /// the latest; kept as the continuation's step, and returned from there.
    fn take(&mut self, t: f64, y: State, limit: f64) -> Result<&AcceptedStep, ModelError> {
        let c = self.continuation;
        let (t, y, k1, phase) = match c.step {
            Some(s) => (
                s.t1,
                s.y1,
                (!s.ends_at_event).then_some(s.k[6]),
                s.phase_after(),
            ),
            None => {
                let phase = c
                    .phase
                    .unwrap_or_else(|| self.config.stop.phase(self.knee(t, y[0])));
                (t, y, None, phase)
            }
        };
        // (A knot at or before `t`, by rounding of a scaled time, is passed.)
        let stop = self
            .thigh
            .next_knot(t)
            .filter(|&k| k > t)
            .map_or(limit, |k| k.min(limit));
        let mut h = if c.next_h > 0.0 { c.next_h } else { FIRST_STEP };
        let smallest = 16.0 * f64::EPSILON * t.abs().max(1.0);
        let k1v = match k1 {
            Some(k) => k,
            None => self.f(phase, t, y),
        };
        loop {
            self.attempts += 1;
            if self.attempts > self.max_attempts {
                return Err(ModelError::TooManySteps {
                    t,
                    steps: self.attempts,
                });
            }
            // Step onto the knot or the limit rather than just short of it.
            let cut = stop - t <= 1.01 * h;
            let step = if cut { stop - t } else { h };
            let active = self.active;
            let (z, k) = dopri::dp_step(|s, v| self.f(phase, s, v), t, y, k1v, step, active);
            let err = dopri::error_norm(y, z, &k, step, self.tolerance, NOMINAL, self.active);
            if !(err <= 1.0 && z.iter().all(|v| v.is_finite())) {
                // Too large an error, or a blow-up of too long a step.
                self.work.rejected += 1;
                h = step
                    * if err.is_finite() {
                        dopri::step_factor(err)
                    } else {
                        0.2
                    };
                if h < smallest || h.is_nan() {
                    return Err(ModelError::StepSizeUnderflow {
                        t,
                        tolerance: self.tolerance,
                    });
                }
                continue;
            }
            let end = if cut { stop } else { t + step };
            let next = dopri::step_factor(err) * step;
            // A change of the stop's phase within the step: redo the step to
            // the crossing; the phase changes there.
            let whole = AcceptedStep {
                t0: t,
                t1: end,
                h: step,
                y0: y,
                y1: z,
                k,
                phase,
                ends_at_event: false,
            };
            let accepted = if self.config.stop.phase(self.knee(end, z[0])) != phase {
                // g > 0 on the side of the step's start.
                let sign = if phase == StopPhase::Free { 1.0 } else { -1.0 };
                let g = |s: f64| sign * self.knee(t + s * step, dopri::dense(y, z, &k, step, s)[0]);
                let g0 = g(0.0);
                let crossing =
                    (g0 > 0.0).then(|| dopri::illinois(g, (0.0, g0), (1.0, g(1.0)), 1e-13, 60));
                self.work.events += 1;
                if let Some(s) = crossing {
                    let (zc, kc) =
                        dopri::dp_step(|s, v| self.f(phase, s, v), t, y, k1v, s * step, active);
                    AcceptedStep {
                        t1: t + s * step,
                        h: s * step,
                        y1: zc,
                        k: kc,
                        ends_at_event: true,
                        ..whole
                    }
                } else {
                    // The phase held already disagrees with the knee angle at
                    // the step's start: a grazing contact, the knee within
                    // the crossing's rounding of the stop and leaving it
                    // again. Redoing the step to a crossing there would make
                    // ever shorter steps (each a new crossing); the step is
                    // kept whole and the phase changes at its end, where the
                    // stop's force, at a graze, is all but zero.
                    AcceptedStep {
                        ends_at_event: true,
                        ..whole
                    }
                }
            } else {
                whole
            };
            self.work.steps += 1;
            self.continuation.next_h = next;
            self.continuation.phase = None;
            return Ok(self.continuation.step.insert(accepted));
        }
    }
}

/// The swing's events within `[before.t, after.t]` of `step`, located
/// on its dense output: full extension (at the crossing, where the step
/// ends at the stop), peak flexion (where the knee's rate changes sign).
fn locate<M: ThighMotion>(
    config: &SwingConfig,
    thigh: &M,
    events: &mut SwingEvents,
    step: &AcceptedStep,
    before: &EventPoint,
    after: &EventPoint,
) {
    let theta = |t: f64| ((t - step.t0) / step.h).clamp(0.0, 1.0);
    let (a, b) = (theta(before.t), theta(after.t));
    let point = |s: f64| {
        let t = step.t0 + s * step.h;
        let y = dopri::dense(step.y0, step.y1, &step.k, step.h, s);
        let state = ShankState::from_vector(t, &y);
        EventPoint::at(config, &thigh.at(t), &state)
    };
    // Where a field of the event point falls through 0 between the two.
    let zero = |field: fn(&EventPoint) -> f64| {
        let s = dopri::illinois(
            |s| field(&point(s)),
            (a, field(before)),
            (b, field(after)),
            1e-13,
            60,
        );
        point(s)
    };
    if events.full_extension.is_none() && before.knee_angle > 0.0 {
        let at_contact = step.ends_at_event && step.phase == StopPhase::Free && b == 1.0;
        let found = if at_contact {
            Some(*after)
        } else if after.knee_angle <= 0.0 {
            Some(zero(|p| p.knee_angle))
        } else {
            None
        };
        events.full_extension = found.map(|p| FullExtension {
            t: p.t,
            shank_angular_velocity: p.shank_angular_velocity,
            knee_rate: p.knee_rate,
        });
    }
    if before.knee_rate > 0.0 && after.knee_rate <= 0.0 {
        events.record(&zero(|p| p.knee_rate), None);
    }
}

impl Swing {
    /// [`Swing::step`] with the adaptive integrator at `tolerance`.
    pub(super) fn step_adaptive(
        &mut self,
        dt: f64,
        thigh: &impl ThighMotion,
        tolerance: f64,
    ) -> Result<StepReport, ModelError> {
        let start = self.state;
        let target = start.t + dt;
        let ahead = thigh.looks_ahead();
        let config = &self.config;
        let mut run = Run {
            config,
            thigh,
            tolerance,
            active: if config.damper.has_state() { 4 } else { 2 },
            continuation: self.continuation,
            work: self.work,
            attempts: 0,
            max_attempts: MAX_SUBSTEPS_PER_STEP,
        };
        // A kept step the swing's time is not in (the time was moved) is
        // not continued. One that ended within rounding of the last target
        // is: the swing took its end state there (below).
        let close = 4.0 * f64::EPSILON * target.abs().max(1.0);
        if let Some(s) = run.continuation.step {
            if !(s.t0 <= start.t && start.t <= s.t1 + close) {
                run.continuation.step = None;
                run.continuation.phase = (start.t >= s.t1).then(|| s.phase_after());
            }
        }
        let limit = if ahead { f64::INFINITY } else { target };
        let mut events = self.events;
        let (mut t, mut y) = (start.t, start.vector());
        let mut before = EventPoint::at(&self.config, &thigh.at(t), &start);
        events.record(&before, None);
        let mut taken = 0;
        let (state, end_thigh) = loop {
            // (Borrowed, not copied: a step is some 200 bytes.)
            let step = match run.continuation.step.as_ref().filter(|s| s.t1 > t) {
                Some(s) => s,
                None => {
                    taken += 1;
                    run.take(t, y, limit)?
                }
            };
            // The step ends before the target, at it (within rounding), or after.
            let (end, y_end, done) = if step.t1 < target - close {
                (step.t1, step.y1, false)
            } else if step.t1 <= target + close {
                (target, step.y1, true)
            } else {
                (target, step.at(target), true)
            };
            let state = ShankState::from_vector(end, &y_end);
            if !y_end.iter().all(|v| v.is_finite()) {
                return Err(ModelError::NotFinite {
                    t,
                    what: "shank angle or velocity",
                });
            }
            let u = thigh.at(end);
            let after = EventPoint::at(&self.config, &u, &state);
            locate(config, thigh, &mut events, step, &before, &after);
            events.record(&after, Some(&before));
            before = after;
            (t, y) = (end, y_end);
            if done {
                break (state, u);
            }
        };
        if !ahead {
            // The caller's next motion is another: nothing ahead is kept.
            if let Some(s) = run.continuation.step.take() {
                run.continuation.phase = Some(s.phase_after());
            }
        }
        self.state = state;
        self.events = events;
        self.continuation = run.continuation;
        self.work = run.work;
        Ok(StepReport {
            state,
            thigh: end_thigh,
            substeps: taken,
        })
    }
}

#[cfg(test)]
#[path = "adaptive_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "adaptive_contact_tests.rs"]
mod contact_tests;
