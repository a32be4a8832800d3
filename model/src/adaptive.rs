//! An error-controlled integrator for the swing: Dormand and Prince's
//! embedded 5(4) Runge-Kutta pair (the method of MATLAB's ode45 and SciPy's
//! RK45), its step size chosen from the local error estimate, with the
//! extension stop's contact located as an event.
//!
//! Why this pair: the right-hand side is smooth and non-stiff for every
//! physical damper between the rare places where it is not, and those are
//! where the knee reaches or leaves the stop. There the stop's damping makes
//! the force jump, so the contact is an event: between events the stop's
//! phase is held ([`StopPhase`], as under Model Exchange), each accepted step
//! is checked for a sign change of the knee angle, the crossing is found on
//! the step's cubic Hermite interpolant of the shank angle (exact in its
//! derivative, which is the integrated velocity), and the step is redone to
//! the crossing before the phase changes. Away from the stop the steps grow
//! to what the tolerance allows, which is where the fixed RK4 grid of
//! [`crate::swing`] spends most of its work; they land on the thigh
//! splines' knots (where the thigh's jerk jumps) instead of stepping across.
//!
//! The error of a step is measured against `tolerance` on the states'
//! nominal scales: `|e_i| <= tolerance (n_i + |y_i|)`, n = (1 rad, 5 rad/s),
//! in the root mean square over the two states. Output points come from the
//! steps' dense output (Shampine's 4th-order continuous extension), so the
//! steps do not shrink to the output grid and the answer does not depend on
//! the output step. Convergence and the
//! cost against the fixed-step scheme are in this module's tests and in
//! `cargo run --release -p swingknee-model --example work_precision`.

use crate::dynamics::knee_loads_in;
use crate::simulate::{Sample, Trajectory};
use crate::stop::StopPhase;
use crate::swing::ShankState;
use crate::thigh::ThighMotion;
use crate::{ModelError, SwingConfig};

/// The nominal scales of the shank's angle (rad) and velocity (rad/s).
const NOMINAL: [f64; 2] = [1.0, 5.0];

/// The most steps (accepted and rejected) one run may take.
const MAX_STEPS: u64 = 10_000_000;

/// What a run cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Work {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Evaluations of the right-hand side (the shank's acceleration).
    pub evaluations: u64,
    /// Contacts made or left (events located).
    pub events: u64,
}

/// Dormand-Prince 5(4): nodes, coefficients, the 5th-order weights (the
/// last stage is the next step's first, FSAL) and the error weights
/// (5th minus 4th order).
const C: [f64; 6] = [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 6] = [
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Shampine's dense-output weights for Dormand-Prince 5(4) (the
/// continuous extension of Hairer and Wanner's DOPRI5, 4th order).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The shank's angle and velocity.
pub(crate) type State = [f64; 2];

/// One Dormand-Prince step of length `h` from `(t, y)` of `y' = f(t, y)`,
/// `k1 = f(t, y)`: the 5th-order solution and the seven stages (the last
/// is `f` at the solution, the next step's first).
pub(crate) fn dp_step(
    mut f: impl FnMut(f64, State) -> State,
    t: f64,
    y: State,
    k1: State,
    h: f64,
) -> (State, [State; 7]) {
    let mut k = [k1; 7];
    let mut z = y;
    for s in 0..6 {
        z = y;
        for (j, kj) in k.iter().enumerate().take(s + 1) {
            z[0] += h * A[s][j] * kj[0];
            z[1] += h * A[s][j] * kj[1];
        }
        k[s + 1] = f(t + C[s] * h, z);
    }
    (z, k)
}

/// The state at `theta` in `[0, 1]` of the step from `y0` to `y1` of length
/// `h` with stages `k` (4th order, exact at both ends).
pub(crate) fn dense(y0: State, y1: State, k: &[State; 7], h: f64, theta: f64) -> State {
    let mut out = [0.0; 2];
    for i in 0..2 {
        let r2 = y1[i] - y0[i];
        let r3 = h * k[0][i] - r2;
        let r4 = r2 - h * k[6][i] - r3;
        let r5 = h * (0..7).map(|j| D[j] * k[j][i]).sum::<f64>();
        let s1 = 1.0 - theta;
        out[i] = y0[i] + theta * (r2 + s1 * (r3 + theta * (r4 + s1 * r5)));
    }
    out
}

/// One run's integrator: the configuration, the thigh, the held phase.
struct Stepper<'a, M> {
    config: &'a SwingConfig,
    thigh: &'a M,
    phase: StopPhase,
    tolerance: f64,
    work: Work,
}

impl<M: ThighMotion> Stepper<'_, M> {
    /// The states' time derivative at `t`, in the held phase.
    fn f(&mut self, t: f64, y: State) -> State {
        self.work.evaluations += 1;
        let u = self.thigh.at(t);
        let a = knee_loads_in(self.config, self.phase, &u, y[0], y[1]).shank_angular_acceleration;
        [y[1], a]
    }

    /// One step and its error norm (accept at <= 1).
    fn attempt(&mut self, t: f64, y: State, k1: State, h: f64) -> (State, [State; 7], f64) {
        let (z, k) = dp_step(|t, y| self.f(t, y), t, y, k1, h);
        let mut sum = 0.0;
        for i in 0..2 {
            let e: f64 = (0..7).map(|j| E[j] * k[j][i]).sum::<f64>() * h;
            let scale = self.tolerance * (NOMINAL[i] + y[i].abs().max(z[i].abs()));
            sum += (e / scale).powi(2);
        }
        (z, k, (0.5 * sum).sqrt())
    }

    /// The knee angle at `t` with the shank at `q`.
    fn knee(&self, t: f64, q: f64) -> f64 {
        self.thigh.at(t).angle - q
    }

    /// The phase the stop should be in at `(t, q)`.
    fn phase_at(&self, t: f64, q: f64) -> StopPhase {
        self.config.stop.phase(self.knee(t, q))
    }

    /// Where in `(0, 1]` of the accepted step the stop's phase changes:
    /// Illinois on the dense output's knee angle.
    fn crossing(&self, t: f64, h: f64, y0: State, y1: State, k: &[State; 7]) -> f64 {
        let g = |s: f64| self.knee(t + s * h, dense(y0, y1, k, h, s)[0]);
        let contact = |v: f64| v <= 0.0;
        let (mut lo, mut hi) = ((0.0, g(0.0)), (1.0, g(1.0)));
        let mut side = 0i8;
        for _ in 0..60 {
            if hi.0 - lo.0 <= 1e-13 {
                break;
            }
            let secant = hi.0 - hi.1 * (hi.0 - lo.0) / (hi.1 - lo.1);
            let s = if secant.is_finite() {
                secant.clamp(lo.0, hi.0)
            } else {
                0.5 * (lo.0 + hi.0)
            };
            let v = g(s);
            if contact(v) == contact(lo.1) {
                lo = (s, v);
                if side == 1 {
                    hi.1 *= 0.5;
                }
                side = 1;
            } else {
                hi = (s, v);
                if side == -1 {
                    lo.1 *= 0.5;
                }
                side = -1;
            }
        }
        hi.0
    }
}

/// Simulates from `initial` to `t_end` (s), recording every `output_step`
/// (s) and at `t_end` from the steps' dense output, with the local error
/// kept within `tolerance` (see the module doc; 1e-12 to 1e-2). The events
/// are found on the samples ([`Trajectory::from_samples`]). Also returns
/// what the run cost.
pub fn simulate_adaptive(
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    initial: ShankState,
    t_end: f64,
    output_step: f64,
    tolerance: f64,
) -> Result<(Trajectory, Work), ModelError> {
    config.validate()?;
    if !(tolerance.is_finite() && (1e-12..=1e-2).contains(&tolerance)) {
        return Err(ModelError::InvalidParameter {
            name: "tolerance",
            value: tolerance,
            reason: "must be from 1e-12 to 1e-2",
        });
    }
    if !(output_step.is_finite() && output_step > 0.0) {
        return Err(ModelError::InvalidStep(output_step));
    }
    if !(t_end.is_finite() && t_end > initial.t) {
        return Err(ModelError::InvalidParameter {
            name: "stop time",
            value: t_end,
            reason: "must be finite and after the start time",
        });
    }
    let mut stepper = Stepper {
        config,
        thigh,
        phase: StopPhase::Free,
        tolerance,
        work: Work::default(),
    };
    let (mut t, mut y) = (
        initial.t,
        [initial.shank_angle, initial.shank_angular_velocity],
    );
    stepper.phase = stepper.phase_at(t, y[0]);
    let mut k1 = stepper.f(t, y);
    let mut h = output_step.min(1e-3);
    let intervals = ((t_end - initial.t) / output_step * (1.0 - 1e-12)).ceil() as usize;
    let output_time = |i: usize| (initial.t + i as f64 * output_step).min(t_end);
    let mut samples = Vec::with_capacity(intervals + 1);
    samples.push(sample(config, stepper.phase, thigh, t, y));
    let mut next = 1;
    while t < t_end {
        let w = &stepper.work;
        if w.steps + w.rejected > MAX_STEPS {
            return Err(ModelError::TooManySubsteps {
                dt: t_end - initial.t,
                substep: h,
                substeps: w.steps + w.rejected,
                limit: MAX_STEPS,
            });
        }
        // Step onto the end, or onto the thigh's next knot, rather than
        // across (where the thigh's jerk jumps, a step across is rejected
        // until it is tiny).
        let stop = thigh.next_knot(t).filter(|&k| k < t_end).unwrap_or(t_end);
        let last = stop - t <= 1.01 * h;
        let step = if last { stop - t } else { h };
        let (y1, k, err) = stepper.attempt(t, y, k1, step);
        if !(err.is_finite() && y1.iter().all(|v| v.is_finite())) {
            return Err(ModelError::NotFinite {
                t,
                what: "shank angle or velocity",
            });
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        if err > 1.0 {
            stepper.work.rejected += 1;
            h = step * factor;
            continue;
        }
        stepper.work.steps += 1;
        let end = if last { stop } else { t + step };
        // The contact made or left within the step: the step is redone to
        // the crossing (its dense output serves the outputs before it), and
        // the phase changes there.
        let (end, y_end, k, step, flip) = if stepper.phase_at(end, y1[0]) != stepper.phase {
            let s = stepper.crossing(t, step, y, y1, &k);
            let (yc, kc, _) = stepper.attempt(t, y, k1, s * step);
            stepper.work.events += 1;
            (t + s * step, yc, kc, s * step, true)
        } else {
            (end, y1, k, step, false)
        };
        while next <= intervals && output_time(next) <= end {
            let theta = ((output_time(next) - t) / step).clamp(0.0, 1.0);
            let at = output_time(next);
            let state = if at == end {
                y_end
            } else {
                dense(y, y_end, &k, step, theta)
            };
            samples.push(sample(config, stepper.phase, thigh, at, state));
            next += 1;
        }
        t = end;
        y = y_end;
        if flip {
            stepper.phase = match stepper.phase {
                StopPhase::Free => StopPhase::Contact,
                StopPhase::Contact => StopPhase::Free,
            };
            k1 = stepper.f(t, y);
        } else {
            k1 = k[6];
            h = step * factor;
        }
    }
    Ok((Trajectory::from_samples(samples), stepper.work))
}

/// An output point at `t` with the shank at `y` (the loads in `phase`).
fn sample(
    config: &SwingConfig,
    phase: StopPhase,
    thigh: &impl ThighMotion,
    t: f64,
    y: State,
) -> Sample {
    let loads = knee_loads_in(config, phase, &thigh.at(t), y[0], y[1]);
    Sample {
        state: ShankState {
            t,
            shank_angle: y[0],
            shank_angular_velocity: y[1],
        },
        thigh_angle: loads.knee_angle + y[0],
        loads,
    }
}

#[cfg(test)]
mod tests;
