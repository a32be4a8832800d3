"""The work-precision diagram of docs/performance.md: the largest knee-angle error
over Winter's swing (0 to 0.344 s, 1 ms points) against the time of one swing, per
method and setting, log-log.

- model/'s integrators (fixed RK4 at several substeps, adaptive Dormand-Prince 5(4)
  at several tolerances), timed in Rust: `model/examples/work_precision.rs`.
- SciPy's solve_ivp (RK45, DOP853, LSODA) at several rtol on the independent
  equations of scripts/reference/generate.py (sympy-checked, the stop's contact as
  an event, restarted at the splines' knots), timed here.
- fmpy's CVode on SwingKnee.fmu as Model Exchange at several relative tolerances,
  timed here (a whole simulate_fmu call: what a user of fmpy pays).

Errors are against model/'s adaptive integrator at tolerance 1e-12 (which agrees with
SciPy at rtol 1e-12 to 6e-9 rad). SciPy and CVode run on the two Table 2 dampers
only (their Python cost makes the full set slow); model/ on every set.

    python benchmarks/python/work_precision.py --fmu target/fmu/SwingKnee.fmu \
        --png docs/work-precision.png --markdown out.md [--repeats 3] [--smoke]
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import io
import math
import subprocess
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
T_END, STEP = 0.344, 1e-3
TIMES = np.round(np.arange(0, round(T_END / STEP) + 1) * STEP, 12)
SETS = {"mr_table2": ("MR, Table 2", "mr_physical", 1),
        "hydraulic_table2": ("hydraulic, Table 2", "hydraulic", 2)}


def cargo_example(*args: str) -> list[dict]:
    cmd = ["cargo", "run", "--release", "-q", "-p", "swingknee-model", "--example",
           "work_precision", "--", *args]
    text = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO(text)))


def reference_knees() -> dict[str, np.ndarray]:
    out: dict[str, list[float]] = {}
    for row in cargo_example("--reference"):
        out.setdefault(row["set"], []).append(float(row["knee_angle"]))
    return {k: np.array(v) for k, v in out.items()}


def load_generator():
    path = ROOT / "scripts" / "reference" / "generate.py"
    spec = importlib.util.spec_from_file_location("reference_generate", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def median_time(run, repeats: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return sorted(times)[len(times) // 2], result


def scipy_points(reference, repeats, smoke):
    g = load_generator()
    data = g.load_data(g.DEFAULT_DATA)
    inputs = g.make_inputs(g.make_splines(data))
    knots = [float(v) for v in data["time_from_toe_off_s"][1:-1]]
    thigh = np.array([inputs(t)[0] for t in TIMES])
    rtols = [1e-3, 1e-6] if smoke else [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    rows = []
    for key, (_, law, _) in SETS.items():
        for method in ["RK45", "DOP853", "LSODA"]:
            for rtol in rtols:
                def run():
                    return g.simulate(inputs, law, TIMES, rtol, rtol * 1e-2, knots, method=method)[0]
                seconds, states = median_time(run, repeats)
                error = float(np.max(np.abs(thigh - states[:, 0] - reference[key])))
                rows.append(dict(set=key, method=f"scipy {method}", setting=rtol,
                                 error=error, us=seconds * 1e6))
    return rows


def cvode_points(fmu, reference, repeats, smoke):
    from fmpy import simulate_fmu

    rtols = [1e-4, 1e-7] if smoke else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    rows = []
    for key, (_, _, damper) in SETS.items():
        for rtol in rtols:
            def run():
                return simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode",
                                    relative_tolerance=rtol, output_interval=STEP,
                                    stop_time=T_END, output=["knee_angle"],
                                    start_values={"thigh_source": 2, "damper": damper})
            seconds, result = median_time(run, repeats)
            # Event rows repeat a time: keep the last row at each grid time.
            knee = np.interp(TIMES, result["time"], result["knee_angle"])
            error = float(np.max(np.abs(knee - reference[key])))
            rows.append(dict(set=key, method="fmpy CVode (ME FMU)", setting=rtol,
                             error=error, us=seconds * 1e6))
    return rows


def rust_points(repeats):
    return [dict(set=r["set"], method={"rk4": "model/ fixed RK4",
                                       "dopri5": "model/ adaptive DP5(4)"}[r["method"]],
                 setting=float(r["setting"]), error=float(r["max_knee_error_rad"]),
                 us=float(r["us_per_swing"]), evaluations=int(r["evaluations"]))
            for r in cargo_example(str(repeats))]


def plot(rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for ax, (key, (title, _, _)) in zip(axes, SETS.items()):
        methods = sorted({r["method"] for r in rows if r["set"] == key})
        for m in methods:
            # In the order of the setting, loosest first (a noisy time can
            # then make a line turn back, which shows the noise).
            pts = sorted((r for r in rows if r["set"] == key and r["method"] == m),
                         key=lambda r: -r["setting"])
            err = [max(math.degrees(r["error"]), 1e-12) for r in pts]
            ax.loglog([r["us"] for r in pts], err, "o-", label=m)
        ax.axhline(0.01, color="grey", ls="--", lw=1)
        ax.text(ax.get_xlim()[0], 0.012, " 0.01 deg", color="grey", va="bottom")
        ax.set_title(f"Winter's swing, {title}")
        ax.set_xlabel("time per swing (us)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("max |knee angle error| (deg)")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def markdown(rows) -> str:
    lines = ["| Set | Method | Setting | Max knee error (deg) | Time per swing | Evaluations |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        ev = r.get("evaluations", "")
        lines.append(f"| {r['set']} | {r['method']} | {r['setting']:.3g} | "
                     f"{math.degrees(r['error']):.2e} | {r['us']:,.1f} us | {ev} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", required=True)
    ap.add_argument("--png")
    ap.add_argument("--markdown")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--smoke", action="store_true")
    a = ap.parse_args()
    reference = reference_knees()
    rows = rust_points(1 if a.smoke else 5)
    rows += scipy_points(reference, 1 if a.smoke else a.repeats, a.smoke)
    rows += cvode_points(a.fmu, reference, 1 if a.smoke else a.repeats, a.smoke)
    text = markdown(rows)
    print(text)
    if a.markdown:
        Path(a.markdown).write_text(text + "\n", encoding="utf-8")
    if a.png:
        plot(rows, a.png)


if __name__ == "__main__":
    main()
