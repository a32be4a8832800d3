"""The SwingKnee swing model in NumPy/SciPy: what a user would write instead of
using the FMU. Same equations as model/ (docs/model.md): the shank's moment
balance about the moving knee, the MR (Bingham, tanh-smoothed) and hydraulic
damper laws in both force conventions, the extension stop with contact located
inside the substep (Illinois regula falsi, as model/src/swing.rs), classical
RK4 with ceil(dt / 0.5 ms) equal substeps per output step, and scipy
CubicSpline (not-a-knot) of Winter's thigh angle and hip accelerations.

The thigh motion is prescribed, so everything that depends on time alone (the
thigh angle and rate, the knee's acceleration terms) is evaluated with the
splines once, vectorised, on the fixed RK4 grid and reused by every candidate;
the per-candidate loop is plain Python floats (faster than NumPy scalars).
That is the honest fast way to write it in Python, not a straw man.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

ROOT = Path(__file__).resolve().parents[2]
WINTER_CSV = ROOT / "model" / "data" / "winter_swing.csv"

# LegParams::PAPER
L1, M2, A2, I2, S, B, G = 0.314, 3.46, 0.2576, 0.108, 0.05, 0.202, 9.81
IK = I2 + M2 * A2 * A2
# ExtensionStop::DEFAULT
STOP_K, STOP_C, STOP_R = 2.0e6, 1.5e4, 0.05
FRICTION_VELOCITY = 1e-3
MAX_SUBSTEP = 5e-4
WINDOW = (0.0, 0.344)
MR_TABLE_2 = (169.845, 2.124, -153.120)
HYDRAULIC_TABLE_2 = (816.508, 3.452e-5, 2.613e-3)


def load_winter(path: Path = WINTER_CSV) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = ["time_from_toe_off_s", "thigh_angle_rad", "hip_ax_m_s2", "hip_ay_m_s2",
            "shank_angle_rad", "shank_omega_rad_s"]
    return {c: np.array([float(r[c]) for r in rows]) for c in cols}


def substep_count(dt: float, max_substep: float) -> int:
    return max(1, math.ceil((dt / max_substep) * (1.0 - 1e-12)))


class Swing:
    """One configuration of the leg over a fixed output grid; `run(params)`
    simulates a swing for one damper parameter set."""

    def __init__(self, t_end: float = 0.3861, output_step: float = 1e-3,
                 damper: str = "mr", convention: str = "physical",
                 stop: bool = True, data: dict | None = None):
        d = load_winter() if data is None else data
        t = d["time_from_toe_off_s"]
        self.angle = CubicSpline(t, d["thigh_angle_rad"])
        self.hip_x = CubicSpline(t, d["hip_ax_m_s2"])
        self.hip_y = CubicSpline(t, d["hip_ay_m_s2"])
        self.normal_shank = CubicSpline(t, d["shank_angle_rad"])
        self.q0 = float(d["shank_angle_rad"][0])
        self.w0 = float(d["shank_omega_rad_s"][0])
        self.damper, self.stop = damper, stop
        self.sign = 1.0 if convention == "physical" else -1.0

        # The output grid and the RK4 substeps exactly as simulate()/Swing::step.
        n = math.ceil((t_end - 0.0) / output_step * (1.0 - 1e-12))
        self.sample_times = [0.0]
        sub = []  # (t, h) of every substep, with t the substep's start
        state_t = 0.0
        for i in range(1, n + 1):
            target = min(0.0 + i * output_step, t_end)
            dt = target - state_t
            k = substep_count(dt, MAX_SUBSTEP)
            h = dt / k
            t0 = state_t
            starts = []
            for j in range(k):
                starts.append(state_t)
                state_t = t0 + (j + 1) * h
            sub.append([(s, h) for s in starts])
            self.sample_times.append(state_t)
        self.steps = sub
        # Time-only terms at every stage time (t, t + h/2, t + h).
        times = np.array([[s, s + 0.5 * h, s + h] for step in sub for (s, h) in step])
        flat = self._thigh_terms(times.ravel())
        self.stage_terms = [tuple(map(tuple, flat[3 * i:3 * i + 3]))
                            for i in range(len(times))]
        st = np.array(self.sample_times)
        self.sample_thigh = self.angle(st).tolist()
        self.sample_normal_shank = self.normal_shank(st).tolist()

    def _thigh_terms(self, t: np.ndarray) -> np.ndarray:
        """(theta_t, theta_t', g + a_Ky, a_Kx) at times t, shape (len(t), 4)."""
        th, w, al = self.angle(t), self.angle(t, 1), self.angle(t, 2)
        st, ct = np.sin(th), np.cos(th)
        akx = self.hip_x(t) + L1 * (al * ct - w * w * st)
        aky = self.hip_y(t) + L1 * (al * st + w * w * ct)
        return np.stack([th, w, G + aky, akx], axis=1)

    def _terms_at(self, t: float):
        return tuple(self._thigh_terms(np.array([t]))[0])

    def _accel(self, terms, q, w, p, stop):
        th, thw, gy, ax = terms
        knee = th - q
        rate = thw - w
        x = math.sqrt(S * S + B * B - 2.0 * S * B * math.sin(knee))
        arm = S * B * math.cos(knee) / x
        xdot = -arm * rate
        if self.damper == "mr":
            c_o, f_c, f_o = p
            tension = self.sign * (f_c * math.tanh(xdot / FRICTION_VELOCITY) + c_o * xdot + f_o)
        else:
            k, l_o, c = p
            tension = k * (x - l_o) + c * xdot
        flexion = tension * arm
        if stop and knee <= 0.0:
            f = STOP_K * (-STOP_R * knee) + STOP_C * (-STOP_R * rate)
            if f > 0.0:
                flexion += f * STOP_R
        return (-M2 * A2 * (gy * math.sin(q) + ax * math.cos(q)) - flexion) / IK

    def _rk4(self, terms, q, w, h, p, stop):
        f = self._accel
        a1 = f(terms[0], q, w, p, stop)
        q2, w2 = q + 0.5 * h * w, w + 0.5 * h * a1
        a2 = f(terms[1], q2, w2, p, stop)
        q3, w3 = q + 0.5 * h * w2, w + 0.5 * h * a2
        a3 = f(terms[1], q3, w3, p, stop)
        q4, w4 = q + h * w3, w + h * a3
        a4 = f(terms[2], q4, w4, p, stop)
        return (q + h / 6.0 * (w + 2.0 * w2 + 2.0 * w3 + w4),
                w + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4))

    def _rk4_at(self, t, q, w, h, p, stop):
        terms = (self._terms_at(t), self._terms_at(t + 0.5 * h), self._terms_at(t + h))
        return self._rk4(terms, q, w, h, p, stop)

    def _contact(self, t, q, w, h, p, k0):
        """The substep from (t, q, w) that crosses into the stop, in two pieces."""
        def knee_after(tau):
            qn, wn = self._rk4_at(t, q, w, tau, p, False)
            return self._terms_at(t + tau)[0] - qn, (qn, wn)
        g, free = knee_after(h)
        lo, hi = (0.0, k0), (h, g)
        if hi[1] > 0.0:
            return None
        side = 0
        for _ in range(50):
            if hi[0] - lo[0] <= 1e-13 * max(h, 1e-3):
                break
            tau = min(max(hi[0] - hi[1] * (hi[0] - lo[0]) / (hi[1] - lo[1]), lo[0]), hi[0])
            g, _ = knee_after(tau)
            if g > 0.0:
                lo = (tau, g)
                if side == 1:
                    hi = (hi[0], hi[1] * 0.5)
                side = 1
            else:
                hi = (tau, g)
                if side == -1:
                    lo = (lo[0], lo[1] * 0.5)
                side = -1
        qc, wc = self._rk4_at(t, q, w, hi[0], p, False)
        if hi[0] >= h:
            return qc, wc
        return self._rk4_at(t + hi[0], qc, wc, h - hi[0], p, True)

    def run(self, p) -> list[float]:
        """Shank angles at the sample times for damper parameters p."""
        q, w = self.q0, self.w0
        out = [q]
        terms = iter(self.stage_terms)
        stop = self.stop
        for step in self.steps:
            for (t, h) in step:
                tm = next(terms)
                qn, wn = self._rk4(tm, q, w, h, p, stop)
                if stop:
                    k0 = tm[0][0] - q
                    if k0 > 0.0 and tm[2][0] - qn <= 0.0:
                        c = self._contact(t, q, w, h, p, k0)
                        if c is not None:
                            qn, wn = c
                q, w = qn, wn
                if not (math.isfinite(q) and math.isfinite(w)):
                    return None
            out.append(q)
        return out

    def knee(self, shank: list[float]) -> np.ndarray:
        return np.array(self.sample_thigh) - np.array(shank)

    def objective(self, shank: list[float] | None) -> float:
        """Eq. (6): integral of (shank - normal shank)^2 over the window,
        trapezoids on the samples, as model/src/metrics.rs."""
        if shank is None:
            return math.inf
        return integrate_window(self.sample_times,
                                [(a - b) ** 2 for a, b in zip(shank, self.sample_normal_shank)])


def integrate_window(ts, fs, window=WINDOW) -> float:
    total = 0.0
    for i in range(len(ts) - 1):
        ta, tb, fa, fb = ts[i], ts[i + 1], fs[i], fs[i + 1]
        lo, hi = max(ta, window[0]), min(tb, window[1])
        if hi <= lo:
            continue
        at_lo = fa + (fb - fa) * (lo - ta) / (tb - ta)
        at_hi = fa + (fb - fa) * (hi - ta) / (tb - ta)
        total += 0.5 * (at_lo + at_hi) * (hi - lo)
    return total
