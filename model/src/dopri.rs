//! Dormand and Prince's embedded 5(4) Runge-Kutta pair (the method of
//! MATLAB's ode45 and SciPy's RK45) for the swing's four states: one step with its stages,
//! the local error estimate, and Shampine's dense output. Numerics only; the
//! swing's use of it (step-size control, the contact as an event, look-ahead
//! across communication points) is [`crate::swing`]'s. Written here rather
//! than taken from a crate because the swing needs the stages themselves
//! (dense output, the event search, saving and restoring a step bit for bit
//! in an FMU state), on a fixed four-element state without allocation.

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

/// The shank's angle and velocity, and the damper's deflection and
/// hysteretic variable (0 and constant for a damper without a state).
pub(crate) type State = [f64; 4];

/// How many states there are.
pub(crate) const STATES: usize = 4;

/// One Dormand-Prince step of length `h` from `(t, y)` of `y' = f(t, y)`,
/// `k1 = f(t, y)`: the 5th-order solution and the seven stages (the last
/// is `f` at the solution, the next step's first). Only the first `active`
/// states are advanced: the others (a damper without a state) have no rate
/// and keep their values.
pub(crate) fn dp_step(
    mut f: impl FnMut(f64, State) -> State,
    t: f64,
    y: State,
    k1: State,
    h: f64,
    active: usize,
) -> (State, [State; 7]) {
    let mut k = [k1; 7];
    let mut z = y;
    for s in 0..6 {
        z = y;
        for (j, kj) in k.iter().enumerate().take(s + 1) {
            for i in 0..active {
                z[i] += h * A[s][j] * kj[i];
            }
        }
        k[s + 1] = f(t + C[s] * h, z);
    }
    (z, k)
}

/// The state at `theta` in `[0, 1]` of the step from `y0` to `y1` of length
/// `h` with stages `k` (4th order, exact at both ends).
pub(crate) fn dense(y0: State, y1: State, k: &[State; 7], h: f64, theta: f64) -> State {
    let mut out = [0.0; STATES];
    for i in 0..STATES {
        let r2 = y1[i] - y0[i];
        let r3 = h * k[0][i] - r2;
        let r4 = r2 - h * k[6][i] - r3;
        let r5 = h * (0..7).map(|j| D[j] * k[j][i]).sum::<f64>();
        let s1 = 1.0 - theta;
        out[i] = y0[i] + theta * (r2 + s1 * (r3 + theta * (r4 + s1 * r5)));
    }
    out
}

/// The root-mean-square error norm of a step from `y` to `z` with stages
/// `k` over the first `active` states (2 for a damper without a state, whose
/// other two are constant): `|e_i| <= tolerance (nominal_i + max(|y_i|,
/// |z_i|))` in the mean. Accept at `<= 1`.
pub(crate) fn error_norm(
    y: State,
    z: State,
    k: &[State; 7],
    h: f64,
    tolerance: f64,
    nominal: State,
    active: usize,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..active {
        let e: f64 = (0..7).map(|j| E[j] * k[j][i]).sum::<f64>() * h;
        let scale = tolerance * (nominal[i] + y[i].abs().max(z[i].abs()));
        sum += (e / scale).powi(2);
    }
    // (Divided, not multiplied by 1 / active: for 2 states the same bits as
    // the halving of earlier versions.)
    (sum / active as f64).sqrt()
}

/// The step-size factor after a step with error norm `err`: the usual
/// `0.9 err^(-1/5)`, kept within [0.2, 5].
pub(crate) fn step_factor(err: f64) -> f64 {
    if err == 0.0 {
        5.0
    } else {
        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
    }
}

/// Where in `[lo.0, hi.0]` a function `g` turns from positive (at `lo`) to
/// at most zero (at `hi`): Illinois regula falsi, to a bracket narrower than
/// `width` or after `iterations`. Returns the point on the zero-or-below
/// side. The points are `(x, g(x))`; `g` is called only inside the bracket.
pub(crate) fn illinois(
    mut g: impl FnMut(f64) -> f64,
    mut lo: (f64, f64),
    mut hi: (f64, f64),
    width: f64,
    iterations: u32,
) -> f64 {
    let mut side = 0i8;
    for _ in 0..iterations {
        if hi.0 - lo.0 <= width {
            break;
        }
        // The secant point, or the midpoint when the values are not finite
        // numbers (a blow-up the caller then reports): `clamp` would panic
        // on a NaN bound.
        let secant = hi.0 - hi.1 * (hi.0 - lo.0) / (hi.1 - lo.1);
        let x = if secant.is_finite() {
            secant.clamp(lo.0, hi.0)
        } else {
            0.5 * (lo.0 + hi.0)
        };
        let v = g(x);
        if v > 0.0 {
            lo = (x, v);
            if side == 1 {
                hi.1 *= 0.5;
            }
            side = 1;
        } else {
            hi = (x, v);
            if side == -1 {
                lo.1 *= 0.5;
            }
            side = -1;
        }
    }
    hi.0
}

#[cfg(test)]
mod tests;
