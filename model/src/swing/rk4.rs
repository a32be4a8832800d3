//! [`Swing::step`] under [`Integrator::FixedRk4`](crate::Integrator):
//! classical RK4 on equal substeps, the extension stop's contact located
//! within the substep that reaches it (see the parent module for why the
//! fixed grid is kept).

use super::{substep_count, EventPoint, ShankState, StepReport, Swing, MAX_SUBSTEPS_PER_STEP};
use crate::dopri::State;
use crate::dynamics::knee_loads;
use crate::spencer::DamperState;
use crate::thigh::{ThighInputs, ThighMotion};
use crate::{ExtensionStop, ModelError, SwingConfig};

impl Swing {
    /// [`Swing::step`] with fixed RK4 substeps.
    pub(super) fn step_rk4(
        &mut self,
        dt: f64,
        thigh: &impl ThighMotion,
    ) -> Result<StepReport, ModelError> {
        let substep = self.config.effective_substep();
        let substeps = substep_count(dt, substep);
        if substeps > MAX_SUBSTEPS_PER_STEP {
            return Err(ModelError::TooManySubsteps {
                dt,
                substep,
                substeps,
                limit: MAX_SUBSTEPS_PER_STEP,
            });
        }
        let h = dt / substeps as f64;
        let (mut state, mut events) = (self.state, self.events);
        let t0 = state.t;
        // The thigh at the current state's time, shared by the event tracking,
        // the first RK4 stage and the stop check (one evaluation, not three).
        let mut u = thigh.at(state.t);
        let mut before = EventPoint::at(&self.config, &u, &state);
        events.record(&before, None);
        for i in 0..substeps {
            let previous = state;
            let (next, (t_end, u_end)) = self.substep(&state, h, &u, thigh);
            state = next;
            // Time from the start of the step, so that n substeps land on t0 + dt.
            state.t = t0 + (i + 1) as f64 * h;
            if !state.vector().iter().all(|v| v.is_finite()) {
                return Err(ModelError::NotFinite {
                    t: previous.t,
                    what: "shank angle or velocity",
                });
            }
            // Reuse the last stage's thigh when it was taken at this very time.
            u = if t_end == state.t {
                u_end
            } else {
                thigh.at(state.t)
            };
            let after = EventPoint::at(&self.config, &u, &state);
            events.record(&after, Some(&before));
            before = after;
        }
        self.state = state;
        self.events = events;
        self.work.steps += substeps;
        self.work.evaluations += 4 * substeps;
        Ok(StepReport {
            state,
            thigh: u,
            substeps,
        })
    }

    /// One RK4 substep. When it carries the knee into the extension stop, the
    /// moment of contact is located (regula falsi on the knee angle of a
    /// stop-free RK4 step, which is smooth up to contact) and the substep is
    /// redone in two pieces, so that the force jump of the stop's damping at
    /// contact falls on a piece boundary instead of inside an RK4 step, where it
    /// would cost the method its order (tests/reference.rs measures the result).
    ///
    /// `u0` is the thigh at `s.t`; returned with the new state is the thigh at
    /// the time it was last evaluated (the new state's time unless contact
    /// was located).
    fn substep(
        &self,
        s: &ShankState,
        h: f64,
        u0: &ThighInputs,
        thigh: &impl ThighMotion,
    ) -> (ShankState, (f64, ThighInputs)) {
        let (next, u1) = self.rk4_from(&self.config, s, h, u0, thigh);
        let end = (next.t, u1);
        if !self.config.stop.enabled {
            return (next, end);
        }
        let knee = |q: &ShankState| thigh.at(q.t).angle - q.shank_angle;
        // u0 and u1 are the thigh at s.t and next.t.
        let k0 = u0.angle - s.shank_angle;
        if !(k0 > 0.0 && u1.angle - next.shank_angle <= 0.0) {
            return (next, end);
        }
        let free = SwingConfig {
            stop: ExtensionStop {
                enabled: false,
                ..self.config.stop
            },
            ..self.config
        };
        let free_step = |tau: f64| self.rk4(&free, s, tau, thigh);
        // Bracket [lo, hi] with knee(lo) > 0 >= knee(hi).
        let hi = (h, knee(&free_step(h)));
        if hi.1 > 0.0 {
            return (next, end);
        }
        let tau = crate::dopri::illinois(
            |tau| knee(&free_step(tau)),
            (0.0, k0),
            hi,
            1e-13 * h.max(1e-3),
            50,
        );
        let contact = free_step(tau);
        let last = if tau >= h {
            contact
        } else {
            self.rk4(&self.config, &contact, h - tau, thigh)
        };
        (last, (last.t, thigh.at(last.t)))
    }

    fn rk4(
        &self,
        config: &SwingConfig,
        s: &ShankState,
        h: f64,
        thigh: &impl ThighMotion,
    ) -> ShankState {
        self.rk4_from(config, s, h, &thigh.at(s.t), thigh).0
    }

    /// One RK4 step from `s`, with `u0` the thigh at `s.t`; also returns the
    /// thigh at `s.t + h` (the last stage's). The two middle stages share the
    /// thigh at `s.t + h / 2`: the motion is evaluated three times, not four.
    #[inline]
    fn rk4_from(
        &self,
        config: &SwingConfig,
        s: &ShankState,
        h: f64,
        u0: &ThighInputs,
        thigh: &impl ThighMotion,
    ) -> (ShankState, ThighInputs) {
        // The states' rates: (angle, velocity, the damper's state).
        let f = |u: &ThighInputs, y: &State| {
            let damper = DamperState {
                deflection: y[2],
                hysteresis: y[3],
            };
            let l = knee_loads(config, u, y[0], y[1], damper);
            [
                y[1],
                l.shank_angular_acceleration,
                l.damper_state_rate.deflection,
                l.damper_state_rate.hysteresis,
            ]
        };
        let along =
            |y: &State, k: &State, c: f64| -> State { std::array::from_fn(|i| y[i] + c * k[i]) };
        let t = s.t;
        let y = s.vector();
        let um = thigh.at(t + 0.5 * h);
        let u1 = thigh.at(t + h);
        let k1 = f(u0, &y);
        let k2 = f(&um, &along(&y, &k1, 0.5 * h));
        let k3 = f(&um, &along(&y, &k2, 0.5 * h));
        let k4 = f(&u1, &along(&y, &k3, h));
        let end: State =
            std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        (ShankState::from_vector(t + h, &end), u1)
    }
}
