#!/usr/bin/env python3
"""Parameter sweep of SwingKnee.fmu with FMPy: one process, one FMU instance
(fmpy.fmi2.FMU2Slave) reset with fmi2Reset between runs; writes a CSV table of
the swing metrics per parameter value.

  .venv/bin/python scripts/fmpy_sweep.py --builtin winter --param-range c_o=100:1000:10
  .venv/bin/python scripts/fmpy_sweep.py --builtin winter --param-range c_o=169.845   # one run
  .venv/bin/python scripts/fmpy_sweep.py --param damper=2 --param-range K=200,400,800

--param-range NAME=LOW:HIGH:STEP (LOW, LOW+STEP, ... up to HIGH inclusive, the
driver's range convention) or NAME=V1,V2,... ; several --param-range options make
a full grid. The thigh motion options are those of fmpy_simulate.py (default:
Winter's data through the inputs, or --builtin winter|harmonic).

Metrics (as the driver `swingknee evaluate` computes them from the FMU's samples):
  max_flexion_deg         largest sampled knee_angle
  time_to_extension_s     first fall of knee_angle through 0 (> 0 to <= 0),
                          linearly interpolated; empty if it never happens
  shank_velocity_0_3_rad_s  shank_angular_velocity at 0.3 s, linearly interpolated
  rms_error_deg, mean_abs_error_deg
                          knee_angle minus the normal knee angle over the window
                          (default 0 to 0.344 s), trapezoidal integrals on the
                          output samples divided by the window's length
  objective_rad2_s        R = integral over the window of (normal shank - shank)^2 dt
The normal knee angle is a not-a-knot cubic spline (as SciPy's CubicSpline and the
driver) of thigh_angle_rad - shank_angle_rad of Winter's 28 samples, the normal
shank angle one of shank_angle_rad; both evaluated exactly at the sample times.
"""

import argparse
import itertools
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fmpy_simulate import (  # noqa: E402
    WINTER_CSV, NotAKnotSpline, UsageError, add_common_arguments, fail, read_columns,
    setup, write_csv)

METRICS = ["max_flexion_deg", "time_to_extension_s", "shank_velocity_0_3_rad_s",
           "rms_error_deg", "mean_abs_error_deg", "objective_rad2_s", "peak_stop_force_N"]
SHANK_VELOCITY_TIME = 0.3


def parse_range(item):
    name, sep, spec = item.partition("=")
    name, spec = name.strip(), spec.strip()
    bad = UsageError(f"--param-range {item!r} must be NAME=LOW:HIGH:STEP (e.g. c_o=100:1000:10) "
                     "or NAME=V1,V2,...")
    if not sep or not name or not spec:
        raise bad
    try:
        if ":" in spec:
            parts = [float(p) for p in spec.split(":")]
            if len(parts) != 3:
                raise bad
            lo, hi, step = parts
            if not all(map(math.isfinite, parts)) or step <= 0 or hi < lo:
                raise UsageError(f"--param-range {item!r}: need LOW <= HIGH and STEP > 0")
            n = int(math.floor((hi - lo) / step * (1 + 1e-12) + 1e-9)) + 1
            if n > 100000:
                raise UsageError(f"--param-range {item!r} gives {n} values; use a larger STEP")
            values = [lo + i * step for i in range(n)]
        else:
            values = [p.strip() for p in spec.split(",")]
            for v in values:
                float(v)
    except ValueError:
        raise bad from None
    return name, values


class NormalGait:
    """Winter's normal knee and shank angles as not-a-knot splines."""

    def __init__(self, path=WINTER_CSV):
        d = read_columns(path, ["time_from_toe_off_s", "thigh_angle_rad", "shank_angle_rad"],
                         "Winter data file")
        t = d["time_from_toe_off_s"]
        self.knee = NotAKnotSpline(t, d["thigh_angle_rad"] - d["shank_angle_rad"])
        self.shank = NotAKnotSpline(t, d["shank_angle_rad"])


def integrate(t, y, lo, hi):
    """Trapezoidal integral of samples (t, y) over [lo, hi], ends interpolated linearly."""
    total = 0.0
    for i in range(len(t) - 1):
        a, b = max(t[i], lo), min(t[i + 1], hi)
        if b <= a:
            continue
        ya = y[i] + (y[i + 1] - y[i]) * (a - t[i]) / (t[i + 1] - t[i])
        yb = y[i] + (y[i + 1] - y[i]) * (b - t[i]) / (t[i + 1] - t[i])
        total += 0.5 * (ya + yb) * (b - a)
    return total


def metrics(data, normal, window):
    """The metrics (dict, SI but degrees where named) of one run's output array."""
    t, knee, shank, omega, stop = data[:, 0], data[:, 1], data[:, 2], data[:, 3], data[:, 8]
    lo, hi = window
    if not (t[0] <= lo and t[-1] >= hi * (1 - 1e-12)):
        raise UsageError(f"the window {lo:g} to {hi:g} s must lie inside the simulated time "
                         f"{t[0]:g} to {t[-1]:g} s (adjust --window or --stop-time)")
    ext = math.nan
    for i in range(1, len(t)):
        if knee[i - 1] > 0 and knee[i] <= 0:
            f = knee[i - 1] / (knee[i - 1] - knee[i])
            ext = t[i - 1] + f * (t[i] - t[i - 1])
            break
    w = SHANK_VELOCITY_TIME
    v03 = float(np.interp(w, t, omega)) if t[0] <= w <= t[-1] else math.nan
    knee_err = knee - normal.knee(t)
    shank_err = shank - normal.shank(t)
    length = hi - lo
    return {
        "max_flexion_deg": math.degrees(knee.max()),
        "time_to_extension_s": ext,
        "shank_velocity_0_3_rad_s": v03,
        "rms_error_deg": math.degrees(math.sqrt(integrate(t, knee_err ** 2, lo, hi) / length)),
        "mean_abs_error_deg": math.degrees(integrate(t, np.abs(knee_err), lo, hi) / length),
        "objective_rad2_s": integrate(t, shank_err ** 2, lo, hi),
        "peak_stop_force_N": float(stop.max()),
    }


def parse_window(text):
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise UsageError(f"--window {text!r} must be START:END in seconds, e.g. 0:0.344") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise UsageError(f"--window {text!r}: need START < END")
    return lo, hi


def main(argv=None):
    p = argparse.ArgumentParser(
        description="Sweep parameters of SwingKnee.fmu (one FMPy FMU2Slave instance, fmi2Reset "
                    "between runs) and write a CSV of swing metrics per value.",
        epilog="Example: fmpy_sweep.py --builtin winter --param damper=1 "
               "--param-range c_o=100:1000:10 --out out/sweep_c_o.csv")
    add_common_arguments(p)
    p.add_argument("--param-range", action="append", default=[], metavar="NAME=LOW:HIGH:STEP",
                   help="the swept parameter: NAME=LOW:HIGH:STEP (HIGH included) or NAME=V1,V2,...; "
                        "repeat for a grid")
    p.add_argument("--window", default="0:0.344",
                   help="error window START:END, s (default %(default)s, the paper's)")
    p.add_argument("--out", default="out/fmpy_sweep.csv", help="output CSV (default %(default)s)")
    args = p.parse_args(argv)
    try:
        if not args.param_range:
            raise UsageError("give at least one --param-range NAME=LOW:HIGH:STEP "
                             "(or NAME=VALUE for a single run)")
        window = parse_window(args.window)
        ranges = [parse_range(r) for r in args.param_range]
        names = [n for n, _ in ranges]
        if len(set(names)) != len(names):
            raise UsageError("a parameter is given to --param-range twice")
        # Winter's heel contact by default, so that a late return to extension is seen.
        heel = float(read_columns(WINTER_CSV, ["time_from_toe_off_s"])["time_from_toe_off_s"][-1])
        fmu, params, start, stop, step, inputs, label = setup(args, default_builtin_stop=heel)
        normal = NormalGait()
        rows = []
        try:
            grid = [fmu.convert(dict(zip(names, combo)))
                    for combo in itertools.product(*[v for _, v in ranges])]
            for values in grid:
                data = fmu.run({**params, **values}, start, stop, step, inputs)
                m = metrics(data, normal, window)
                rows.append([*values.values(), *(m[k] for k in METRICS)])
        finally:
            fmu.close()
    except UsageError as e:
        fail(str(e))
    write_csv(args.out, [*names, *METRICS], rows)
    print(f"{len(rows)} runs ({label}, {start:g} to {stop:g} s, step {step:g} s); wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
