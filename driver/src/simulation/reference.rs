//! The error budget's reference solution: the model's equation of motion
//! (the right-hand side `swingknee_model::knee_loads`, nothing else of the
//! model) integrated by an independent method, the Dormand-Prince 5(4)
//! embedded Runge-Kutta pair (Dormand and Prince 1980; Hairer, Norsett and
//! Wanner, Solving ODEs I, sec. II.4) with adaptive steps at relative and
//! absolute tolerance [`TOLERANCE`]. It shares no stepping code with the
//! model's fixed-step RK4, so their difference measures the RK4
//! discretisation error; the extension stop's force jump at contact is left
//! to the step control, which shrinks the steps there until the error
//! estimate passes.
//!
//! Written here, not taken from a crate: `ode_solvers` 0.6 (the maintained
//! Rust DOPRI5/DOP853) returned cos(1) of a harmonic oscillator with an error
//! of 1e-3 (DOPRI5) and 7e-5 (DOP853) at tolerance 1e-10 when tried for this
//! module, and the pair is twenty lines of coefficients.
//!
//! The integration lands on every output time exactly (the last step of each
//! interval is shortened), so the samples fall on `simulate`'s grid.

use swingknee_model::{knee_loads, Sample, ShankState, SwingConfig, ThighMotion, Trajectory};

use crate::DriverError;

/// Relative and absolute tolerance of the reference, per step (rad, rad/s).
pub const TOLERANCE: f64 = 1e-10;

/// Largest number of steps of one swing before giving up.
const MAX_STEPS: usize = 2_000_000;

/// Dormand-Prince nodes, stage coefficients and the two weight rows.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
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
/// Fifth-order weights (the last stage row; first same as last).
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Fourth-order weights of the embedded error estimate.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// The shank's state derivative: (angle rate, angular acceleration).
fn rhs(config: &SwingConfig, thigh: &impl ThighMotion, t: f64, y: [f64; 2]) -> [f64; 2] {
    let loads = knee_loads(config, &thigh.at(t), y[0], y[1]);
    [y[1], loads.shank_angular_acceleration]
}

/// One Dormand-Prince step of size `h` from (t, y): the fifth-order state
/// and the error estimate's norm relative to the tolerance.
fn step(
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    t: f64,
    y: [f64; 2],
    h: f64,
) -> ([f64; 2], f64) {
    let mut k = [[0.0; 2]; 7];
    for s in 0..7 {
        let mut ys = y;
        for (j, kj) in k.iter().enumerate().take(s) {
            for d in 0..2 {
                ys[d] += h * A[s][j] * kj[d];
            }
        }
        k[s] = rhs(config, thigh, t + C[s] * h, ys);
    }
    let mut high = y;
    let mut err: f64 = 0.0;
    for d in 0..2 {
        let (mut hi, mut lo) = (0.0, 0.0);
        for s in 0..7 {
            hi += B5[s] * k[s][d];
            lo += B4[s] * k[s][d];
        }
        high[d] += h * hi;
        let scale = TOLERANCE + TOLERANCE * y[d].abs().max(high[d].abs());
        err = err.max((h * (hi - lo) / scale).abs());
    }
    (high, err)
}

/// Integrates from (t0, y) to t1 with adaptive steps; `h` is the step to
/// try first and is updated for the next call.
fn advance(
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    t0: f64,
    t1: f64,
    mut y: [f64; 2],
    h: &mut f64,
    steps: &mut usize,
) -> Result<[f64; 2], DriverError> {
    let mut t = t0;
    while t < t1 {
        let last = t + *h >= t1;
        let try_h = if last { t1 - t } else { *h };
        let (next, err) = step(config, thigh, t, y, try_h);
        *steps += 1;
        if *steps > MAX_STEPS || !err.is_finite() && try_h < 1e-14 {
            return Err(DriverError::Usage(format!(
                "the reference integrator could not advance past {t} s"
            )));
        }
        if err <= 1.0 {
            t = if last { t1 } else { t + try_h };
            y = next;
        }
        // Standard controller: safety 0.9, growth within [0.2, 5].
        let factor = if err.is_finite() && err > 0.0 {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        } else if err.is_finite() {
            5.0
        } else {
            0.2
        };
        if !(last && err <= 1.0) {
            *h = try_h * factor;
        }
    }
    Ok(y)
}

fn sample(config: &SwingConfig, thigh: &impl ThighMotion, t: f64, y: &[f64; 2]) -> Sample {
    let u = thigh.at(t);
    Sample {
        state: ShankState {
            t,
            shank_angle: y[0],
            shank_angular_velocity: y[1],
        },
        thigh_angle: u.angle,
        loads: knee_loads(config, &u, y[0], y[1]),
    }
}

/// The swing from `initial` to `t_end` (s), sampled every `output_step` (s)
/// and at `t_end`, as `swingknee_model::simulate` samples it. Events are
/// found on the samples ([`Trajectory::from_samples`]).
pub fn solve(
    config: &SwingConfig,
    thigh: &impl ThighMotion,
    initial: ShankState,
    t_end: f64,
    output_step: f64,
) -> Result<Trajectory, DriverError> {
    config.validate()?;
    if !(output_step > 0.0 && t_end > initial.t && t_end.is_finite()) {
        return Err(DriverError::Usage(format!(
            "reference: output step {output_step} s and end {t_end} s must be positive and after the start"
        )));
    }
    let intervals = ((t_end - initial.t) / output_step * (1.0 - 1e-12)).ceil() as usize;
    let mut y = [initial.shank_angle, initial.shank_angular_velocity];
    let mut samples = vec![sample(config, thigh, initial.t, &y)];
    let (mut t, mut h, mut steps) = (initial.t, output_step / 10.0, 0);
    for i in 1..=intervals {
        let next = (initial.t + i as f64 * output_step).min(t_end);
        y = advance(config, thigh, t, next, y, &mut h, &mut steps)?;
        t = next;
        samples.push(sample(config, thigh, t, &y));
    }
    Ok(Trajectory::from_samples(samples))
}
