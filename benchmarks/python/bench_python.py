"""The Python side of scripts/bench: the MR fit the way a user would do it
without SwingKnee's driver, with the same budget rule (population 30, tol 0,
no polish), the same Table 1 bounds and the same objective (Eq. (6) on the
1 ms samples, toe-off to heel contact, window 0 to 0.344 s):

* scipy.optimize.differential_evolution over the NumPy/SciPy model
  (swing_numpy.py), one process;
* the same DE over an fmpy-driven loop stepping SwingKnee.fmu
  (fmpy.fmi2.FMU2Slave, one instance, fmi2Reset per candidate, the same seven
  outputs read per step as the Rust driver).

Prints one JSON object per line: {"name", "median_s", "runs", "swings", ...}.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import differential_evolution

sys.path.insert(0, str(Path(__file__).resolve().parent))
import swing_numpy as sn  # noqa: E402

BOUNDS = [(0.0, 1000.0), (0.0, 200.0), (-300.0, 250.0)]  # Table 1, MR
HEEL_CONTACT = 0.3861
OUTPUTS = ["knee_angle", "shank_angle", "shank_angular_velocity", "damper_length",
           "damper_velocity", "damper_force", "stop_force"]


def emit(name, runs, **extra):
    print(json.dumps({"name": name, "median_s": statistics.median(runs),
                      "runs": sorted(runs), **extra}), flush=True)


class FmpyLoop:
    """One FMU instance stepped from Python; reset per candidate."""

    def __init__(self, fmu_path: str, t_end: float = HEEL_CONTACT, step: float = 1e-3):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        md = read_model_description(fmu_path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        unzip = extract(fmu_path)
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName="bench")
        self.fmu.instantiate()
        self.out_refs = [self.vr[n] for n in OUTPUTS]
        self.par_refs = [self.vr[n] for n in ("c_o", "f_c", "f_o")]
        self.int_refs = [self.vr[n] for n in ("damper", "force_convention", "thigh_source",
                                                "thigh_derivatives")]
        gait = sn.load_winter()
        self.initial = [float(gait["shank_angle_rad"][0]), float(gait["shank_omega_rad_s"][0])]
        self.init_refs = [self.vr[n] for n in ("amplitude_scale", "frequency_scale",
                                                 "shank_angle_start",
                                                 "shank_angular_velocity_start")]
        n = int(np.ceil(t_end / step * (1 - 1e-12)))
        self.times = [min(i * step, t_end) for i in range(n + 1)]
        normal = sn.CubicSpline(gait["time_from_toe_off_s"], gait["shank_angle_rad"])
        self.normal = normal(np.array(self.times)).tolist()

    def run(self, p) -> list[float]:
        f = self.fmu
        f.reset()
        f.setInteger(self.int_refs, [1, 1, 2, 1])
        f.setReal(self.init_refs, [1.0, 1.0] + self.initial)
        f.setReal(self.par_refs, list(p))
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        shank = [f.getReal(self.out_refs)[1]]
        t = 0.0
        for nxt in self.times[1:]:
            f.doStep(currentCommunicationPoint=t, communicationStepSize=nxt - t)
            t = nxt
            shank.append(f.getReal(self.out_refs)[1])
        return shank

    def objective(self, p) -> float:
        try:
            shank = self.run(p)
        except Exception:  # a discarded step: the worst value, as the driver
            return float("inf")
        return sn.integrate_window(self.times, [(a - b) ** 2 for a, b in zip(shank, self.normal)])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def de_fit(objective, generations: int, popsize: int = 10):
    counter = [0]

    def f(x):
        counter[0] += 1
        return objective(x)
    t = time.perf_counter()
    r = differential_evolution(f, BOUNDS, popsize=popsize, maxiter=generations, tol=0.0,
                               atol=0.0, seed=1, polish=False, init="latinhypercube")
    return time.perf_counter() - t, counter[0], float(r.fun)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", required=True)
    ap.add_argument("--generations", type=int, default=9,
                    help="DE generations after the initial population (population 30)")
    ap.add_argument("--popsize", type=int, default=10,
                    help="scipy popsize (population = popsize x 3); 10 is the Rust fit's 30")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--swing-repeats", type=int, default=5)
    a = ap.parse_args()

    model = sn.Swing(t_end=HEEL_CONTACT)
    one = sn.Swing(t_end=0.344)
    runs = []
    for _ in range(a.swing_repeats):
        t = time.perf_counter()
        one.run(sn.MR_TABLE_2)
        runs.append(time.perf_counter() - t)
    emit("py_swing_numpy", runs, steps=len(one.steps))

    loop = FmpyLoop(a.fmu, t_end=0.344)
    runs = []
    for _ in range(a.swing_repeats):
        t = time.perf_counter()
        loop.run(sn.MR_TABLE_2)
        runs.append(time.perf_counter() - t)
    emit("py_swing_fmpy", runs, steps=len(loop.times) - 1)
    loop.close()

    for name, make in [
        ("py_fit_scipy_numpy", lambda: (lambda p: model.objective(model.run(p)), None)),
        ("py_fit_scipy_fmpy", lambda: (lambda l: (l.objective, l))(FmpyLoop(a.fmu))),
    ]:
        objective, closer = make()
        runs, swings, best = [], 0, 0.0
        for _ in range(a.repeats):
            s, swings, best = de_fit(objective, a.generations, a.popsize)
            runs.append(s)
        if closer is not None:
            closer.close()
        emit(name, runs, swings=swings, population=3 * a.popsize, generations=a.generations,
             objective=best, per_swing_s=statistics.median(runs) / swings)


if __name__ == "__main__":
    main()
