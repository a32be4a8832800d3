"""Generate the SciPy reference data for the Rust model crate's tests.

Usage (from anywhere):
    python scripts/reference/generate.py [--data PATH/TO/winter_swing.csv]

Writes into model/tests/data/:
    scipy_spline.csv, reference_{none,mr_physical,mr_literal,hydraulic}.csv,
    harmonic_fit.csv, normal_metrics.csv
and prints the consistency checks (EOM derivation, tolerance check, pendulum).
Deterministic: no randomness except a fixed-seed spot check of the EOM.
"""

import argparse
import csv
import hashlib
import math
import sys
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.special import ellipk

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
OUT = REPO / "model" / "tests" / "data"
DEFAULT_DATA = REPO / "model" / "data" / "winter_swing.csv"

# ---- parameters (from the brief) --------------------------------------------
G = 9.81
L1 = 0.314
A2, M2, I2 = 0.2576, 3.46, 0.108
I_K = I2 + M2 * A2 ** 2
S_PIN, B_PIN = 0.05, 0.202
MR = dict(c_o=169.845, f_c=2.124, f_o=-153.120, v_eps=1e-3)
HYD = dict(K=816.508, l_o=3.452e-5, C=2.613e-3)
STOP = dict(r=0.05, k=2e6, c=1.5e4)
THETA_S0, OMEGA_S0 = -0.876155, -2.41
CASES = ("none", "mr_physical", "mr_literal", "hydraulic")
SPLINE_T = [-0.01, 0, 0.005, 0.0143, 0.05, 0.1234, 0.2, 0.3, 0.344, 0.3861, 0.40]
SPLINE_SERIES = ("thigh_angle_rad", "hip_ax_m_s2", "hip_ay_m_s2", "knee_flex_rad", "shank_angle_rad")
T_STRIDE = 69 * 0.0143


# ---- data and splines --------------------------------------------------------
def load_data(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {k: np.array([float(r[k]) for r in rows]) for k in
            ("time_from_toe_off_s",) + SPLINE_SERIES}
    return cols


def make_splines(data):
    t = data["time_from_toe_off_s"]
    return {k: CubicSpline(t, data[k]) for k in SPLINE_SERIES}  # default bc 'not-a-knot'


def make_inputs(spl):
    th, ax, ay = spl["thigh_angle_rad"], spl["hip_ax_m_s2"], spl["hip_ay_m_s2"]

    def inputs(t):
        return float(th(t)), float(th(t, 1)), float(th(t, 2)), float(ax(t)), float(ay(t))
    return inputs


def zero_inputs(t):
    return 0.0, 0.0, 0.0, 0.0, 0.0


# ---- physics -----------------------------------------------------------------
def damper_kinematics(th_k, om_k):
    x = math.sqrt(S_PIN ** 2 + B_PIN ** 2 - 2 * S_PIN * B_PIN * math.sin(th_k))
    xdot = -S_PIN * B_PIN * math.cos(th_k) * om_k / x
    return x, xdot


def damper_tension(law, x, xdot):
    if law == "none":
        return 0.0
    if law in ("mr_physical", "mr_literal"):
        T = MR["f_c"] * math.tanh(xdot / MR["v_eps"]) + MR["c_o"] * xdot + MR["f_o"]
        return T if law == "mr_physical" else -T
    if law == "hydraulic":
        return HYD["K"] * (x - HYD["l_o"]) + HYD["C"] * xdot
    raise ValueError(law)


def stop_linear(th_k, om_k):
    """k*delta + c*delta' with delta = -r*theta_k (no max, no theta_k test)."""
    return -STOP["r"] * (STOP["k"] * th_k + STOP["c"] * om_k)


def stop_force(th_k, om_k):
    """Exact stop law: F = max(0, k delta + c delta') if theta_k < 0 else 0."""
    return max(0.0, stop_linear(th_k, om_k)) if th_k < 0 else 0.0


def shank_acc(th_s, om_s, th_t, om_t, al_t, ax, ay, T, F):
    """Closed-form EOM (derived and checked in derive_eom.py)."""
    th_k = th_t - th_s
    x = math.sqrt(S_PIN ** 2 + B_PIN ** 2 - 2 * S_PIN * B_PIN * math.sin(th_k))
    tau_in = -M2 * A2 * ((G + ay) * math.sin(th_s) + ax * math.cos(th_s)
                         + L1 * (al_t * math.cos(th_k) - om_t ** 2 * math.sin(th_k)))
    tau_damper = -T * S_PIN * B_PIN * math.cos(th_k) / x
    tau_stop = -F * STOP["r"]
    return (tau_in + tau_damper + tau_stop) / I_K


def make_rhs(inputs, law, stop):
    """stop: 'off' | 'max' (exact law, kinks inside) | 'free' | 'contact' (smooth modes)."""
    def rhs(t, y):
        th_s, om_s = y
        th_t, om_t, al_t, ax, ay = inputs(t)
        th_k, om_k = th_t - th_s, om_t - om_s
        x, xdot = damper_kinematics(th_k, om_k)
        T = damper_tension(law, x, xdot)
        if stop == "max":
            F = stop_force(th_k, om_k)
        elif stop == "contact":
            F = stop_linear(th_k, om_k)
        else:
            F = 0.0
        return [om_s, shank_acc(th_s, om_s, th_t, om_t, al_t, ax, ay, T, F)]
    return rhs


def contact_indicator(inputs):
    """h = min(-theta_k, k delta + c delta'); the stop force is active iff h > 0."""
    def h(t, y):
        th_t, om_t = inputs(t)[:2]
        th_k, om_k = th_t - y[0], om_t - y[1]
        return min(-th_k, stop_linear(th_k, om_k))
    return h


def simulate(inputs, law, t_out, rtol, atol, breaks=(), method="DOP853", use_events=True):
    """Integrate from t_out[0] to t_out[-1]; return states at t_out and the stop switches.

    The integrator is restarted at every time in `breaks` (the spline knots:
    the thigh acceleration is only C0 there) so that each piece has a smooth
    right-hand side in t.  With use_events the contact region
    {theta_k < 0 and k delta + c delta' > 0} is tracked by a terminal event on
    h = min(-theta_k, k delta + c delta') and the integrator is also restarted
    at each contact switch; otherwise the exact max() law is integrated directly.
    """
    t_first, t_last = float(t_out[0]), float(t_out[-1])
    edges = [t_first] + [b for b in breaks if t_first < b < t_last] + [t_last]
    y = np.array([THETA_S0, OMEGA_S0])
    out = np.full((len(t_out), 2), np.nan)
    h = contact_indicator(inputs)
    mode = "contact" if h(t_first, y) > 0 else "free"
    switches = []
    for t0, t1 in zip(edges[:-1], edges[1:]):
        while True:
            if use_events:
                ev = lambda t, yy: h(t, yy)
                ev.terminal = True
                ev.direction = 1 if mode == "free" else -1
                kw = dict(events=ev)
                rhs = make_rhs(inputs, law, mode)
            else:
                kw = {}
                rhs = make_rhs(inputs, law, "max")
            sol = solve_ivp(rhs, (t0, t1), y, method=method, rtol=rtol, atol=atol,
                            dense_output=True, **kw)
            assert sol.success, sol.message
            t_end = sol.t[-1]
            sel = (t_out >= t0) & (t_out <= t_end)
            out[sel] = sol.sol(t_out[sel]).T
            if sol.status != 1:          # reached t1
                y = sol.y[:, -1]
                break
            assert t_end > t0, "event at segment start"
            switches.append((float(t_end), mode))
            t0, y = t_end, sol.y_events[0][0]
            mode = "contact" if mode == "free" else "free"
            assert len(switches) < 1000
    assert not np.isnan(out).any()
    return out, len(switches), switches


def derived_columns(inputs, law, t_out, states):
    rows = []
    for t, (th_s, om_s) in zip(t_out, states):
        th_t, om_t = inputs(t)[:2]
        th_k, om_k = th_t - th_s, om_t - om_s
        x, xdot = damper_kinematics(th_k, om_k)
        rows.append([t, th_s, om_s, th_k, x, xdot, damper_tension(law, x, xdot),
                     stop_force(th_k, om_k)])
    return rows


# ---- output helpers ----------------------------------------------------------
def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([repr(float(v)) for v in r])
    print(f"wrote {path.relative_to(REPO)} ({len(rows)} rows)")


def output_times(t_end):
    n = int(round(t_end * 1000))            # 386 -> 0, 0.001, ..., 0.386
    t = [i / 1000.0 for i in range(n + 1)]
    if t_end > t[-1]:
        t.append(t_end)
    return np.array(t)


# ---- individual products -----------------------------------------------------
def spline_table(spl):
    header, rows = ["t"], []
    for k in SPLINE_SERIES:
        header += [k, k + "_d1", k + "_d2"]
    for t in SPLINE_T:
        row = [t]
        for k in SPLINE_SERIES:
            row += [float(spl[k](t)), float(spl[k](t, 1)), float(spl[k](t, 2))]
        rows.append(row)
    write_csv(OUT / "scipy_spline.csv", header, rows)


def harmonic_fit(data):
    t, y = data["time_from_toe_off_s"], data["thigh_angle_rad"]
    w = 2 * math.pi / T_STRIDE
    A = np.column_stack([np.ones_like(t), np.sin(w * t), np.cos(w * t)])
    p, *_ = np.linalg.lstsq(A, y, rcond=None)
    rms = float(np.sqrt(np.mean((A @ p - y) ** 2)))
    write_csv(OUT / "harmonic_fit.csv", ["w", "p1", "p2", "p3", "rms_rad"], [[w, *p, rms]])
    return w, p, rms


def normal_metrics(spl, t_end):
    kf = spl["knee_flex_rad"]
    cand = [0.0, t_end] + [r for r in kf.derivative().roots(extrapolate=False) if 0 <= r <= t_end]
    t_max = max(cand, key=lambda tt: float(kf(tt)))
    roots = [r for r in kf.roots(extrapolate=False) if r > t_max]
    t_ext = float(min(roots))
    vals = [math.degrees(float(kf(t_max))), t_max, t_ext, float(spl["shank_angle_rad"](0.3, 1))]
    write_csv(OUT / "normal_metrics.csv",
              ["max_flexion_deg", "t_max_flexion_s", "t_full_extension_s", "shank_velocity_at_0_3_s"],
              [vals])
    return vals


def check_eom_against_sympy():
    sys.path.insert(0, str(HERE))
    from derive_eom import derive
    res = derive()
    for k in ("lagrange_equals_newton", "closed_form_equals_lagrange",
              "damper_length_formula_ok", "damper_generalised_force_ok"):
        assert res[k], k
    rng = np.random.default_rng(12345)
    worst = 0.0
    for _ in range(200):
        v = rng.uniform(-2, 2, 7)
        T, F = rng.uniform(-300, 300), rng.uniform(0, 1e4)
        mine = shank_acc(*v, T, F)
        consts = (M2, I2, A2, L1, G, S_PIN, B_PIN, STOP["r"])
        for f in (res["acc_lagrange_func"], res["acc_newton_func"]):
            worst = max(worst, abs(f(*v, T, F, *consts) - mine) / max(1.0, abs(mine)))
    print(f"EOM: Lagrange == Newton-Euler == closed form (symbolic); "
          f"numeric spot check max rel. diff {worst:.3e}")
    assert worst < 1e-12


def pendulum_check():
    """Thigh fixed at 0, hip fixed, no damper/stop: small oscillation and energy."""
    th0 = 0.01
    T_lin = 2 * math.pi * math.sqrt(I_K / (M2 * G * A2))
    T_exact = 4 * math.sqrt(I_K / (M2 * G * A2)) * ellipk(math.sin(th0 / 2) ** 2)
    rhs = make_rhs(zero_inputs, "none", "off")
    up = lambda t, y: y[0]
    up.direction = 1
    n_per = 10
    sol = solve_ivp(rhs, (0, (n_per + 0.5) * T_lin), [th0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-14, events=up, dense_output=True)
    tc = sol.t_events[0]
    T_num = float((tc[-1] - tc[0]) / (len(tc) - 1))
    tt = np.linspace(0, sol.t[-1], 5001)
    th, om = sol.sol(tt)
    E = 0.5 * I_K * om ** 2 + M2 * G * A2 * (1 - np.cos(th))
    drift = float(np.max(np.abs(E - E[0])) / E[0])
    print(f"pendulum: T_num={T_num:.12f} s, 2pi*sqrt(I_K/(m g a2))={T_lin:.12f} s "
          f"(rel {T_num / T_lin - 1:.3e}), exact large-amplitude T={T_exact:.12f} s "
          f"(rel {T_num / T_exact - 1:.3e}); max |E-E0|/E0={drift:.3e}")
    return T_num, T_lin, T_exact, drift


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=str(DEFAULT_DATA))
    args = ap.parse_args()
    print(f"numpy {np.__version__}, scipy {scipy.__version__}, python {sys.version.split()[0]}")
    print(f"data {args.data} sha256 {hashlib.sha256(Path(args.data).read_bytes()).hexdigest()}")
    OUT.mkdir(parents=True, exist_ok=True)

    check_eom_against_sympy()
    data = load_data(args.data)
    spl = make_splines(data)
    t_end = float(data["time_from_toe_off_s"][-1])
    spline_table(spl)
    w, p, rms = harmonic_fit(data)
    print(f"harmonic fit: w={w:.12g} p1={p[0]:.12g} p2={p[1]:.12g} p3={p[2]:.12g} rms={rms:.6g} rad")
    nm = normal_metrics(spl, t_end)
    print(f"normal metrics: max flexion {nm[0]:.6f} deg at {nm[1]:.6f} s, "
          f"back to 0 at {nm[2]:.6f} s, shank omega(0.3 s) {nm[3]:.6f} rad/s")

    inputs = make_inputs(spl)
    t_out = output_times(t_end)
    knots = [float(v) for v in data["time_from_toe_off_s"][1:-1]]
    header = ["t", "shank_angle_rad", "shank_velocity_rad_s", "knee_angle_rad", "damper_length_m",
              "damper_velocity_m_s", "damper_tension_N", "stop_force_N"]
    for law in CASES:
        y12, nsw, sw = simulate(inputs, law, t_out, 1e-12, 1e-12, knots)
        y10, _, _ = simulate(inputs, law, t_out, 1e-10, 1e-10, knots)
        ynoev, _, _ = simulate(inputs, law, t_out, 1e-12, 1e-12, knots, use_events=False)
        yrad, _, _ = simulate(inputs, law, t_out, 1e-12, 1e-12, knots, method="Radau")
        ynok, _, _ = simulate(inputs, law, t_out, 1e-12, 1e-12)
        d_tol = np.max(np.abs(y12[:, 0] - y10[:, 0]))
        d_ev = np.max(np.abs(y12[:, 0] - ynoev[:, 0]))
        d_rad = np.max(np.abs(y12[:, 0] - yrad[:, 0]))
        d_nok = np.max(np.abs(y12[:, 0] - ynok[:, 0]))
        print(f"{law}: {nsw} stop switches {[(round(a, 6), m) for a, m in sw]}; max|dtheta_s| "
              f"rtol1e-10 vs 1e-12: {d_tol:.3e} rad; no-events vs events: {d_ev:.3e}; "
              f"Radau vs DOP853: {d_rad:.3e}; no knot restarts: {d_nok:.3e}")
        assert d_tol < 1e-9
        write_csv(OUT / f"reference_{law}.csv", header, derived_columns(inputs, law, t_out, y12))
    pendulum_check()


if __name__ == "__main__":
    main()
