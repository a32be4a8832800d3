"""SciPy reference data for the Spencer (modified Bouc-Wen) MR damper.

Usage (from anywhere):
    python scripts/reference/spencer.py [--data PATH/TO/winter_swing.csv]

Writes into model/tests/data/:
    spencer_loop.csv   the damper alone under a sinusoidal stroke
    reference_spencer.csv   the knee's swing on Winter's thigh with a knee-sized Spencer damper

Written from Spencer, Dyke, Sain and Carlson (1997)'s equations in their own
form, with the internal displacement y as the state (the Rust model uses the
deflection d = x - y instead), and integrated by solve_ivp's Radau (an
implicit method, the stiff hysteresis needs one) at rtol 1e-11.  The leg's
equation of motion, splines and stop law are generate.py's.  Deterministic.
"""

import argparse
import math

import numpy as np
from scipy.integrate import solve_ivp

import generate as g

# Spencer et al. 1997's identified damper at 0 V, SI (their Table 1 at u = 0).
SPENCER_1997 = dict(c0=2100.0, k0=4690.0, c1=28300.0, k1=500.0, x0=0.143,
                    alpha=14000.0, gamma=3.63e6, beta=3.63e6, A=301.0, n=2.0)

# The loop: Spencer's test shape, a 2.5 Hz sinusoid of 1.5 cm amplitude
# about x = 0, two cycles sampled every 1 ms.
LOOP = dict(amplitude=0.015, frequency=2.5, cycles=2.0, dt=1e-3)


def knee_damper():
    """Spencer's shape with the Bingham asymptote c_o = 300 N s/m, f_c =
    40 N, f_o = -120 N at x = 0.2 m (the arithmetic of SpencerDamper::matching,
    redone here): c0 c1 / (c0 + c1) = c_o, alpha z_max c1 / (c0 + c1) = f_c,
    k1 (x - x0) = f_o, ratios c1 / c0, k0 / c0 and k1 / c0 as Spencer's."""
    s = SPENCER_1997
    share = s["c1"] / (s["c0"] + s["c1"])
    c0 = 300.0 / share
    scale = c0 / s["c0"]
    k1 = s["k1"] * scale
    z_max = (s["A"] / (s["gamma"] + s["beta"])) ** (1.0 / s["n"])
    return dict(s, c0=c0, k0=s["k0"] * scale, c1=s["c1"] * scale, k1=k1,
                x0=0.2 + 120.0 / k1, alpha=40.0 / share / z_max)


def spencer_rates(p, x, xdot, y, z):
    """y' and z' of Spencer's model, and the force F = c1 y' + k1 (x - x0)."""
    ydot = (p["alpha"] * z + p["c0"] * xdot + p["k0"] * (x - y)) / (p["c0"] + p["c1"])
    v = xdot - ydot
    n = p["n"]
    zdot = (-p["gamma"] * abs(v) * z * abs(z) ** (n - 1.0)
            - p["beta"] * v * abs(z) ** n + p["A"] * v)
    return ydot, zdot, p["c1"] * ydot + p["k1"] * (x - p["x0"])


def damper_loop():
    p, L = SPENCER_1997, LOOP
    w = 2.0 * math.pi * L["frequency"]
    stroke = lambda t: (L["amplitude"] * math.sin(w * t), L["amplitude"] * w * math.cos(w * t))

    def rhs(t, s):
        x, xdot = stroke(t)
        ydot, zdot, _ = spencer_rates(p, x, xdot, s[0], s[1])
        return [ydot, zdot]

    t_end = L["cycles"] / L["frequency"]
    t_out = np.arange(0, round(t_end / L["dt"]) + 1) * L["dt"]
    runs = [solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], method="Radau", rtol=rtol, atol=atol,
                      t_eval=t_out, max_step=1e-3)
            for rtol, atol in ((1e-11, 1e-14), (1e-9, 1e-12))]
    for r in runs:
        assert r.success, r.message
    rows = []
    for t, y, z in zip(t_out, *runs[0].y):
        x, xdot = stroke(t)
        rows.append([t, x, xdot, y, z, spencer_rates(p, x, xdot, y, z)[2]])
    forces = lambda r: np.array([spencer_rates(p, *stroke(t), y, z)[2] for t, y, z in zip(t_out, *r.y)])
    spread = np.max(np.abs(forces(runs[0]) - forces(runs[1])))
    f = np.array([row[5] for row in rows])
    print(f"loop: force from {f.min():.2f} to {f.max():.2f} N; rtol 1e-9 vs 1e-11: {spread:.2e} N")
    assert spread < 1e-4
    g.write_csv(g.OUT / "spencer_loop.csv",
                ["t", "x_m", "x_dot_m_s", "y_m", "z_m", "force_N"], rows)


def knee_swing(data_path):
    p = knee_damper()
    data = g.load_data(data_path)
    spl = g.make_splines(data)
    inputs = g.make_inputs(spl)
    t_end = float(data["time_from_toe_off_s"][-1])
    # Up to the stop's first contact (the Spencer damper's comparison is the
    # free swing; the stop is generate.py's and tested there).
    t_out = g.output_times(t_end)

    def rhs(t, s):
        th_s, om_s, y, z = s
        th_t, om_t, al_t, ax, ay = inputs(t)
        th_k, om_k = th_t - th_s, om_t - om_s
        x, xdot = g.damper_kinematics(th_k, om_k)
        ydot, zdot, force = spencer_rates(p, x, xdot, y, z)
        acc = g.shank_acc(th_s, om_s, th_t, om_t, al_t, ax, ay, force, g.stop_force(th_k, om_k))
        return [om_s, acc, ydot, zdot]

    th_t0 = inputs(0.0)[0]
    x_start, _ = g.damper_kinematics(th_t0 - g.THETA_S0, 0.0)

    def contact(t, s):
        return inputs(t)[0] - s[0]
    contact.terminal = True
    contact.direction = -1
    knots = [float(v) for v in data["time_from_toe_off_s"][1:-1]]
    edges = [0.0] + [k for k in knots if 0.0 < k < t_end] + [t_end]

    def run(rtol, atol):
        state = np.array([g.THETA_S0, g.OMEGA_S0, x_start, 0.0])
        out = []
        for t0, t1 in zip(edges[:-1], edges[1:]):
            sel = t_out[(t_out >= t0) & (t_out <= t1)]
            sol = solve_ivp(rhs, (t0, t1), state, method="Radau", rtol=rtol, atol=atol,
                            dense_output=True, events=contact)
            assert sol.success, sol.message
            end = sol.t[-1]
            out += [(t, sol.sol(t)) for t in sel if t <= end and (not out or t > out[-1][0])]
            if sol.status == 1:
                return out
            state = sol.y[:, -1]
        return out

    fine, coarse = run(1e-11, 1e-13), run(1e-9, 1e-11)
    spread = max(abs(a[1][0] - b[1][0]) for a, b in zip(fine, coarse))
    print(f"swing: {len(fine)} samples to full extension (t = {fine[-1][0]:.3f} s); "
          f"rtol 1e-9 vs 1e-11: {spread:.2e} rad")
    assert spread < 1e-7
    rows = []
    for t, (th_s, om_s, y, z) in fine:
        th_t, om_t = inputs(t)[:2]
        th_k, om_k = th_t - th_s, om_t - om_s
        x, xdot = g.damper_kinematics(th_k, om_k)
        rows.append([t, th_s, om_s, th_k, x, xdot, x - y, z, spencer_rates(p, x, xdot, y, z)[2]])
    g.write_csv(g.OUT / "reference_spencer.csv",
                ["t", "shank_angle_rad", "shank_velocity_rad_s", "knee_angle_rad", "damper_length_m",
                 "damper_velocity_m_s", "damper_deflection_m", "damper_hysteresis_m",
                 "damper_tension_N"], rows)
    print("knee damper: " + ", ".join(f"{k} = {v!r}" for k, v in p.items()))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=str(g.DEFAULT_DATA))
    args = ap.parse_args()
    damper_loop()
    knee_swing(args.data)


if __name__ == "__main__":
    main()
