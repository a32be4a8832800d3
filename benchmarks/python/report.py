"""Turns the JSON lines of scripts/bench's measurements into one table (stdout)
and docs/performance.md (with the machine and the date)."""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
from pathlib import Path

# The performance issue's goals: FMU / direct at 1 ms, one swing through the
# FMU (us), the MR fit's rate on 2 threads (swings/s), and the ratios.
GOALS = {"overhead": 1.05, "swing_fmu_us": 40.0, "fit_2_rate": 25000.0, "vs_numpy": 500.0,
         "vs_fmpy": 100.0}


def load(path):
    return [json.loads(line) for line in Path(path).read_text().splitlines()
            if line.startswith("{")]


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def version(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def us(s):
    return f"{s * 1e6:.1f} µs"


def secs(s):
    return f"{s:.3f} s" if s < 10 else f"{s:.1f} s"


def ok(met: bool) -> str:
    return "met" if met else "**missed**"


def build(rust, python, smoke):
    def one(name, **kw):
        for r in rust + python:
            if r["name"] == name and all(r.get(k) == v for k, v in kw.items()):
                return r
        raise KeyError(f"{name} {kw}")

    direct = one("swing_direct", step=1e-3)
    fmu = one("swing_fmu", step=1e-3)
    fmu01 = one("swing_fmu", step=1e-4)
    fit1, fit2 = one("fit_mr", threads=1), one("fit_mr", threads=2)
    swings = fit1["swings"]
    npy, fpy = one("py_fit_scipy_numpy"), one("py_fit_scipy_fmpy")
    npy_scaled = npy["per_swing_s"] * swings
    fpy_scaled = fpy["per_swing_s"] * swings
    overhead = fmu["median_s"] / direct["median_s"]
    budget = f"population {fit1['population']}, {fit1['generations']} generations + initial, {swings} swings"

    bare = one("bare_rk4_loop")
    # The absolute goals were set on a host where the bare loop took 75 us.
    speed = bare["median_s"] * 1e6 / 75.0
    lines = []
    add = lines.append
    add(f"MR fit budget: {budget}; Table 1 bounds; physical convention; no polish; seed 1.")
    add("")
    add(f"The host's yardstick, the performance issue's bare RK4 loop (a knee-like two-state ODE with "
        f"sin, cos and sqrt, 344 steps of 1 ms): {us(bare['median_s'])} here against about 75 µs on the "
        f"host the goals were set on, so this host is {speed:.2f}x as slow; the absolute goals are "
        f"read at that scale (40 µs there is {40 * speed:.0f} µs here; 25,000 swings/s there is "
        f"{25000 / speed:,.0f} here).")
    add("")
    add("| Measurement | Time (median) | Rate | Ratio | Goal |")
    add("|---|---|---|---|---|")
    add(f"| One swing, 0-0.344 s at 1 ms ({direct['steps']} steps), model/ direct | "
        f"{us(direct['median_s'])} | | 1 | |")
    fmu_us = fmu["median_s"] * 1e6
    add(f"| Same swing through the FMU (driver FMI layer, one instance, state restored) | "
        f"{us(fmu['median_s'])} | | FMU / direct = {overhead:.3f} | <= {GOALS['overhead']:.2f}: {ok(overhead <= GOALS['overhead'])}; "
        f"<= {GOALS['swing_fmu_us']:.0f} us there ({GOALS['swing_fmu_us'] * speed:.0f} µs here): "
        f"{ok(fmu_us <= GOALS['swing_fmu_us'] * speed)} |")
    add(f"| fmi2DoStep + fmi2GetReal per communication step, 1 ms | "
        f"{us(fmu['median_s'] / fmu['steps'])} | | | |")
    add(f"| fmi2DoStep + fmi2GetReal per communication step, 0.1 ms | "
        f"{us(fmu01['median_s'] / fmu01['steps'])} | | | |")
    for f in (fit1, fit2):
        rate = f["swings"] / f["median_s"]
        goal = (f">= {GOALS['fit_2_rate']:,.0f} swings/s there ({GOALS['fit_2_rate'] / speed:,.0f} here): "
                f"{ok(rate >= GOALS['fit_2_rate'] / speed)}" if f is fit2 else "")
        add(f"| MR fit through the FMU (SwingKnee driver), {f['threads']} thread{'s' if f['threads'] > 1 else ''} | "
            f"{secs(f['median_s'])} | {f['swings'] / f['median_s']:,.0f} swings/s | | {goal} |")
    for label, r, scaled, key in [
        ("scipy differential_evolution + NumPy/SciPy model, 1 process", npy, npy_scaled, "vs_numpy"),
        ("scipy differential_evolution + fmpy-driven FMU loop, 1 process", fpy, fpy_scaled, "vs_fmpy"),
    ]:
        r1, r2 = scaled / fit1["median_s"], scaled / fit2["median_s"]
        add(f"| {label} (measured on {r['swings']} swings, scaled to {swings}) | "
            f"{secs(scaled)} | {1 / r['per_swing_s']:,.0f} swings/s | "
            f"SwingKnee {r1:,.0f}x faster on 1 thread, {r2:,.0f}x on 2 | "
            f">= {GOALS[key]:.0f}x: {ok(r2 >= GOALS[key])} |")
    sw_np, sw_fp = one("py_swing_numpy"), one("py_swing_fmpy")
    add(f"| One swing (0.344 s, 1 ms) in the NumPy/SciPy model | {us(sw_np['median_s'])} | | "
        f"{sw_np['median_s'] / direct['median_s']:,.0f}x model/ direct | |")
    add(f"| One swing (0.344 s, 1 ms) stepped with fmpy | {us(sw_fp['median_s'])} | | "
        f"{sw_fp['median_s'] / fmu['median_s']:,.0f}x driver FMI layer | |")
    main = "\n".join(lines)

    lines = ["| Communication step | Steps | model/ direct | Through the FMU | FMU / direct | FMU per step |",
             "|---|---|---|---|---|---|"]
    for d in sorted((r for r in rust if r["name"] == "swing_direct"), key=lambda r: r["steps"]):
        f = one("swing_fmu", step=d["step"])
        lines.append(f"| {d['step'] * 1e3:g} ms | {d['steps']} | {us(d['median_s'])} | {us(f['median_s'])} | "
                     f"{f['median_s'] / d['median_s']:.3f} | {us(f['median_s'] / f['steps'])} |")
    steps = "\n".join(lines)

    lines = ["| Generations (+ initial) | Swings | Fit time, 2 threads | Swings/s | Time per swing |",
             "|---|---|---|---|---|"]
    for b in sorted((r for r in rust if r["name"] == "fit_budget"), key=lambda r: r["swings"]):
        lines.append(f"| {b['generations']} | {b['swings']} | {secs(b['median_s'])} | "
                     f"{b['swings'] / b['median_s']:,.0f} | {us(b['median_s'] / b['swings'])} |")
    budgets = "\n".join(lines)

    # Where one swing's time goes: the evaluations at the measured cost of
    # one, and the rest per communication point.
    evaluation = one("rhs_evaluation")["median_s"]
    integration = direct["evaluations"] * evaluation
    per_point = (direct["median_s"] - integration) / direct["steps"]
    layer = (fmu["median_s"] - direct["median_s"]) / direct["steps"]
    split = "\n".join([
        "| Part | Per swing | Share of the FMU swing |",
        "|---|---|---|",
        f"| Integration: {direct['evaluations']} right-hand side evaluations at "
        f"{evaluation * 1e9:.0f} ns each | {us(integration)} | {integration / fmu['median_s']:.0%} |",
        f"| model/'s work per communication point (dense output, events, the output's loads, "
        f"the step's bookkeeping): {per_point * 1e9:.0f} ns x {direct['steps']} | "
        f"{us(per_point * direct['steps'])} | {per_point * direct['steps'] / fmu['median_s']:.0%} |",
        f"| The FMI layer (fmi2DoStep, fmi2GetReal of 7 outputs, the limb loads, the checks): "
        f"{layer * 1e9:.0f} ns x {direct['steps']} | {us(layer * direct['steps'])} | "
        f"{layer * direct['steps'] / fmu['median_s']:.0%} |",
        f"| Total through the FMU | {us(fmu['median_s'])} | 100% |",
    ])
    # What the 40 us goal would take, read against the split (at this
    # host's scale of the goal).
    goal = GOALS["swing_fmu_us"] * 1e-6 * speed
    if integration >= goal:
        split += (f"\n\nThe integration alone ({us(integration)}) is above the {us(goal)} goal "
                  f"(at this host's scale): at the default tolerance the goal needs fewer "
                  f"evaluations than the tolerance takes, or a right-hand side about "
                  f"{integration / goal:.1f}x cheaper, before any work per point.")
    else:
        split += (f"\n\nThe integration alone ({us(integration)}) is within the {us(goal)} goal "
                  f"(at this host's scale); the rest is the work per point, "
                  f"{us((fmu['median_s'] - integration) / direct['steps'])} per communication step "
                  f"in all.")

    lines = ["| F_s | Swing | Communication steps | Evaluations | model/ direct | Through the FMU | "
             "FMU per ms of swing |",
             "|---|---|---|---|---|---|---|"]
    for d in sorted((r for r in rust if r["name"] == "duration_direct"), key=lambda r: r["t_end"]):
        f = one("duration_fmu", frequency=d["frequency"])
        lines.append(f"| {d['frequency']:g} | {d['t_end']:.3f} s | {d['steps']} | {d['evaluations']} | "
                     f"{us(d['median_s'])} | {us(f['median_s'])} | "
                     f"{us(f['median_s'] / (d['t_end'] * 1e3))} |")
    durations = "\n".join(lines)

    lines = ["| Damper | Parameter | Evaluations | Steps (rejected) | model/ direct | Against Table 2 |",
             "|---|---|---|---|---|---|"]
    rows = [r for r in rust if r["name"] == "stiffness_direct"]
    for kind in ("mr", "hydraulic"):
        of_kind = sorted((r for r in rows if r["damper"] == kind), key=lambda r: r["value"])
        for r in of_kind:
            lines.append(f"| {'MR' if kind == 'mr' else 'hydraulic'} | {r['parameter']} = {r['value']:.4g} | "
                         f"{r['evaluations']:,} | {r['steps']:,} ({r['rejected']:,}) | {us(r['median_s'])} | "
                         f"{r['median_s'] / of_kind[0]['median_s']:,.1f}x |")
    stiffness = "\n".join(lines)

    controlled_direct, controlled_fmu = one("controlled_direct"), one("controlled_fmu")
    passive_fmu = one("passive_fmu")
    lines = ["| Swing (Winter's thigh, 1 ms) | Time | Against model/'s closed loop |",
             "|---|---|---|",
             f"| model/ closed loop (`closed_loop`, the phase law) | {us(controlled_direct['median_s'])} | 1.00x |",
             f"| SwingKnee + SwingController through the `fmi` crate (`run_controlled`) | "
             f"{us(controlled_fmu['median_s'])} | {controlled_fmu['median_s'] / controlled_direct['median_s']:.2f}x |",
             f"| SwingKnee alone, the same damper held passive (c_o = 923.4 N s/m) | "
             f"{us(passive_fmu['median_s'])} | {passive_fmu['median_s'] / controlled_direct['median_s']:.2f}x |"]
    lines.append("")
    lines.append(
        f"The closed loop costs {controlled_direct['median_s'] / direct['median_s']:.1f}x the passive swing "
        f"in model/ ({us(direct['median_s'])} above): the damper changes at every communication step, "
        "so the adaptive integrator restarts there and integrates each 1 ms step afresh, where the "
        "passive swing takes longer steps and answers the communication points from its dense output.")
    controlled = "\n".join(lines)

    spencer_rows = [r for r in rust if r["name"] in ("spencer_direct", "spencer_fmu")]
    lines = ["| Damper (Winter's thigh, 1 ms) | Model | Evaluations | Steps (rejected) | model/ | Through the FMU | Against the Bingham damper in model/ |",
             "|---|---|---|---|---|---|---|"]
    names = {"table2": "Table 2's MR damper (the FMU's Spencer defaults)", "yield40": "c_o = 923.4 N s/m, f_c = 40 N, f_o = -97.04 N"}
    for label in ("table2", "yield40"):
        of = {(r["name"], r["model"]): r for r in spencer_rows if r["set"] == label}
        if ("spencer_direct", "bingham") not in of:
            continue
        base = of[("spencer_direct", "bingham")]["median_s"]
        for model in ("bingham", "spencer"):
            d, f = of[("spencer_direct", model)], of[("spencer_fmu", model)]
            lines.append(f"| {names[label]} | {'Bingham' if model == 'bingham' else 'Spencer'} | {d['evaluations']:,} | "
                         f"{d['steps']:,} ({d['rejected']:,}) | {us(d['median_s'])} | {us(f['median_s'])} | {d['median_s'] / base:.1f}x |")
    lines.append("")
    lines.append("The Spencer damper is the Bingham damper at speed (its asymptote, docs/model.md), with Spencer et al.'s "
                 "hysteresis and roll-off below: its hysteretic variable relaxes at some 10^4 /s, so the adaptive "
                 "integrator's explicit steps are bounded by stability there rather than by accuracy.")
    spencer = "\n".join(lines)
    return main, steps, budgets, split, durations, stiffness, controlled, spencer


WORK_PRECISION_INTRO = """\
![Work-precision diagram](work-precision.png)

The largest knee-angle error over Winter's swing (0 to 0.344 s, 1 ms points)
against the time of one swing, per method and setting
(`benchmarks/python/work_precision.py`): model/'s fixed RK4 at substeps
1 ms to 62.5 us and its adaptive Dormand-Prince 5(4) at tolerances 1e-4 to
1e-10 (timed in Rust, `model/examples/work_precision.rs`, in-process like
"model/ direct" above); SciPy's `solve_ivp` (RK45, DOP853, LSODA) at rtol
1e-3 to 1e-10 on the independent, sympy-checked equations of
`scripts/reference/generate.py` (the stop's contact as an event, restarted
at the splines' knots); fmpy's CVode on SwingKnee.fmu as Model Exchange at
relative tolerances 1e-4 to 1e-10 (a whole `simulate_fmu` call, what a user of
fmpy pays). Errors are against model/'s adaptive integrator at 1e-12 (which
agrees with SciPy at rtol 1e-12 to 6e-9 rad). The dashed line is 0.01 deg,
what the default tolerance must keep (docs/model.md). Every method runs on
every parameter set (the paper's Table 2 dampers, the study's fitted optima
and a stiff MR damper: the first table), a panel each.
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rust", required=True)
    ap.add_argument("--python", required=True)
    ap.add_argument("--out")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--work-precision", help="the markdown table of work_precision.py")
    a = ap.parse_args()
    main_table, steps, budgets, split, durations, stiffness, controlled, spencer = build(
        load(a.rust), load(a.python), a.smoke)
    work_precision = WORK_PRECISION_INTRO
    if a.work_precision:
        work_precision += "\n" + Path(a.work_precision).read_text(encoding="utf-8")
    print(("SMOKE RUN (tiny budgets, single runs: not measurements)\n\n" if a.smoke else "")
          + "\n\n".join([main_table, split, steps, durations, stiffness, controlled, spencer, budgets]))
    if not a.out:
        return
    import numpy
    import scipy
    import fmpy
    machine = (f"{os.cpu_count()} logical cores ({len(os.sched_getaffinity(0))} available), "
               f"{cpu_model()}; {platform.system()} {platform.release()}")
    now = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    text = f"""# Performance

Generated by `bash scripts/bench` on {now}; do not edit by hand.

* Machine: {machine}
* Toolchain: {version(["rustc", "--version"])}; Python {platform.python_version()}, NumPy {numpy.__version__}, SciPy {scipy.__version__}, fmpy {fmpy.__version__}
* Every time is the median of several runs in this one session (one swing:
  7 runs of 200 swings each; Rust fits: 5 runs; Python fits: 3 runs; budget
  sweep: 3 runs).

## SwingKnee against the alternatives

{main_table}

How the alternatives are set up (`benchmarks/python/`):

* **scipy + NumPy**: `swing_numpy.py` is the same model written in Python
  (shank equation, damper laws, extension stop with contact location, RK4
  with the 0.5 ms substep, scipy `CubicSpline` of Winter's data); its knee
  trajectory matches model/ within 1e-6 rad (`test_swing_numpy.py`, run by
  `scripts/bench`). The time-only thigh terms are evaluated once, vectorised,
  on the fixed RK4 grid and the per-candidate loop uses plain Python floats:
  the fast way to write it in Python, not a straw man.
  `scipy.optimize.differential_evolution(popsize=10, tol=0, atol=0,
  polish=False, seed=1)` over 3 parameters is the same population of 30.
* **scipy + fmpy**: the same DE over `fmpy.fmi2.FMU2Slave` stepping
  `SwingKnee.fmu` (one instance, `fmi2Reset` and initialisation per
  candidate, the same seven outputs read per step as the Rust driver).
* The Python fits run a smaller budget (see the row) and are scaled per swing
  to the Rust budget; each Python swing costs the same whatever the
  parameters, so the scaling is linear (see the budget table below for the
  Rust side). The Python fits run in one process; SwingKnee's ratio is given
  for both 1 thread (like for like) and 2 threads (what the user gets).
* SwingKnee's fit is `swingknee_driver::fit::fit` through the FMU with the
  rayon evaluator, one FMU instance per thread, its state saved after
  initialisation and restored per candidate.

## Where one swing's time goes

The swing of the first table (Table 2 MR damper, 0.344 s, 1 ms steps, the
default tolerance) split by measurements of this run: the right-hand side
evaluated alone (the thigh's splines and the knee's loads, over the swing's
times) times the evaluations the swing took; model/'s remaining time per
communication point; and what the FMU adds per step (its time less
model/'s).

{split}

## Error against cost: the work-precision diagram

{work_precision}

## Cost against the number of communication steps

One swing, toe-off to 0.344 s, Table 2 MR damper, the default adaptive
integrator. Its steps do not depend on the communication step (they run ahead
of the communication points, which come from the steps' dense output), so the
integration work is the same at every communication step; what grows with the
step count is the work per point (the dense output, the events' bookkeeping,
the outputs and, through the FMU, the calls).

{steps}

## Cost against the swing's duration

The same swing with the gait replayed slower or faster (the frequency scale
F_s of the robustness study: the swing lasts 0.344 s / F_s), Table 2 MR
damper, 1 ms communication steps, the default tolerance. The evaluations
grow more slowly than the duration (a faster swing's thigh turns faster and
needs shorter steps), so the cost follows the number of communication
points.

{durations}

## Cost against the damper's stiffness

model/ direct, 0.344 s at 1 ms, the default tolerance, with the MR damper's
viscous coefficient c_o or the hydraulic damper's spring K raised to the stiff
cases of docs/reliability.md (the other parameters those of Table 2). An
explicit integrator's stable step falls as the damping or the stiffness
rises: once the damper, not the accuracy, sets the step, the evaluations
grow with c_o and K (the stable step bounds a step's cost, never its
answer: the stiff cases stay stable, docs/reliability.md).

{stiffness}

## The controlled swing

The commanded MR damper (field off c_o = 0, the field adding up to 1000 N s/m)
under the phase law (base 0.05, flexion onset 0.7 rad at 5 per rad, extension
onset 0.5 rad at 2 per rad), sampling every 1 ms: the model's closed loop, the
two FMUs coupled by the driver (both reset and initialised per swing: a
controlled case restores no saved state, since the field's start level is in
it), and SwingKnee alone with the passive fit's damper (a saved state
restored per swing).

{controlled}

## The Spencer damper's cost

One swing on Winter's thigh at 1 ms, the default adaptive integrator: each
Bingham damper beside the Spencer damper whose large-rate asymptote it is
(Spencer et al.'s shape, docs/model.md "The Spencer damper"), in model/ and
through SwingKnee.fmu (`damper = 3`, a saved state restored per swing), with
the integrator's work in model/.

{spencer}

## Fit time against the budget

MR fit through the FMU, population 30, 2 threads.

{budgets}

## Reproducing

```sh
bash scripts/bench              # this page
bash scripts/bench --smoke      # seconds: every measurement once, tiny budgets
bash scripts/bench --criterion  # also the criterion benches
cargo bench -p swingknee-model --bench swing    # criterion: one swing direct
cargo bench -p swingknee-driver --bench fmu     # criterion: one swing via FMU, one DE generation
```
"""
    Path(a.out).write_text(text)
    print(f"\nwrote {a.out}")


if __name__ == "__main__":
    main()
