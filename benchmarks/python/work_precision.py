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
SciPy at rtol 1e-12 to 6e-9 rad). Every method runs on every parameter set of the
Rust example (`--sets`: the paper's Table 2 dampers, the study's fitted optima, a
stiff MR damper); with --smoke, SciPy and CVode run on the Table 2 MR damper only.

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
# Plot titles of the Rust example's parameter sets.
TITLES = {"mr_table2": "MR, Table 2", "hydraulic_table2": "hydraulic, Table 2",
          "mr_fitted": "MR, fitted", "hydraulic_fitted": "hydraulic, fitted",
          "mr_stiff": "MR, stiff"}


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


def parameter_sets() -> dict[str, tuple[str, list[float]]]:
    """The sets the Rust example runs: name -> (damper, [p1, p2, p3])."""
    return {r["set"]: (r["damper"], [float(r[k]) for k in ("p1", "p2", "p3")])
            for r in cargo_example("--sets")}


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


def scipy_points(sets, reference, repeats, smoke):
    g = load_generator()
    data = g.load_data(g.DEFAULT_DATA)
    inputs = g.make_inputs(g.make_splines(data))
    knots = [float(v) for v in data["time_from_toe_off_s"][1:-1]]
    thigh = np.array([inputs(t)[0] for t in TIMES])
    rtols = [1e-3, 1e-6] if smoke else [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    rows = []
    table_2 = dict(mr=dict(g.MR), hydraulic=dict(g.HYD))
    for key, (damper, p) in sets.items():
        # The generator's laws read its module-level Table 2 parameters.
        if damper == "mr":
            g.MR = dict(table_2["mr"], c_o=p[0], f_c=p[1], f_o=p[2])
            law = "mr_physical"
        else:
            g.HYD = dict(table_2["hydraulic"], K=p[0], l_o=p[1], C=p[2])
            law = "hydraulic"
        for method in ["RK45", "DOP853", "LSODA"]:
            for rtol in rtols:
                def run():
                    return g.simulate(inputs, law, TIMES, rtol, rtol * 1e-2, knots, method=method)[0]
                seconds, states = median_time(run, repeats)
                error = float(np.max(np.abs(thigh - states[:, 0] - reference[key])))
                rows.append(dict(set=key, method=f"scipy {method}", setting=rtol,
                                 error=error, us=seconds * 1e6))
    g.MR, g.HYD = table_2["mr"], table_2["hydraulic"]
    return rows


def cvode_points(fmu, sets, reference, repeats, smoke):
    from fmpy import simulate_fmu

    rtols = [1e-4, 1e-7] if smoke else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
    rows = []
    names = dict(mr=(1, ("c_o", "f_c", "f_o")), hydraulic=(2, ("K", "l_o", "C")))
    for key, (damper, p) in sets.items():
        selector, variables = names[damper]
        start = {"thigh_source": 2, "damper": selector, **dict(zip(variables, p))}
        for rtol in rtols:
            def run():
                return simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode",
                                    relative_tolerance=rtol, output_interval=STEP,
                                    stop_time=T_END, output=["knee_angle"],
                                    start_values=start)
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

    keys = list(dict.fromkeys(r["set"] for r in rows))
    columns = min(3, len(keys))
    lines = math.ceil(len(keys) / columns)
    fig, axes = plt.subplots(lines, columns, figsize=(5.5 * columns, 4.5 * lines),
                             sharey=True, squeeze=False)
    axes = axes.ravel()
    for ax in axes[len(keys):]:
        ax.axis("off")
    for ax, key in zip(axes, keys):
        title = TITLES.get(key, key)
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
    for ax in axes[::columns]:
        ax.set_ylabel("max |knee angle error| (deg)")
    handles, labels = axes[0].get_legend_handles_labels()
    if len(keys) < len(axes):
        axes[-1].legend(handles, labels, loc="center", fontsize=10)
    else:
        axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def sets_markdown(sets) -> str:
    units = dict(mr=("c_o", "N s/m", "f_c", "N", "f_o", "N"),
                 hydraulic=("K", "N/m", "l_o", "m", "C", "N s/m"))
    lines = ["| Set | Damper | Parameters |", "|---|---|---|"]
    for key, (damper, p) in sets.items():
        u = units[damper]
        text = ", ".join(f"{u[2 * i]} = {v:.6g} {u[2 * i + 1]}" for i, v in enumerate(p))
        lines.append(f"| {key} | {damper} | {text} |")
    return "\n".join(lines)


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
    sets = parameter_sets()
    rows = rust_points(1 if a.smoke else 5)
    python_sets = {k: v for k, v in sets.items() if k == "mr_table2"} if a.smoke else sets
    rows += scipy_points(python_sets, reference, 1 if a.smoke else a.repeats, a.smoke)
    rows += cvode_points(a.fmu, python_sets, reference, 1 if a.smoke else a.repeats, a.smoke)
    text = sets_markdown(sets) + "\n\n" + markdown(rows)
    print(text)
    if a.markdown:
        Path(a.markdown).write_text(text + "\n", encoding="utf-8")
    if a.png:
        plot(rows, a.png)


if __name__ == "__main__":
    main()
