#!/usr/bin/env python3
"""Simulate SwingKnee.fmu with FMPy from a CSV of thigh motion (or the FMU's
built-in thigh sources) and write the outputs as CSV plus a PNG plot.

  .venv/bin/python scripts/fmpy_simulate.py                       # Winter's data through the inputs
  .venv/bin/python scripts/fmpy_simulate.py --builtin winter --param c_o=300
  .venv/bin/python scripts/fmpy_simulate.py --input my.csv --time-column t \\
        --angle-column thigh --angle-unit deg --out out/my

How the thigh motion reaches the FMU (thigh_source = 1, the inputs):
  --derivatives spline (default): the angle (and hip accelerations) are
      not-a-knot cubic splines through the file's samples (SciPy's CubicSpline
      default, done in numpy); the thigh's velocity and acceleration are the angle
      spline's derivatives, fed to thigh_angular_velocity/_acceleration with
      thigh_derivatives = 1.
  --derivatives estimate: the same angle spline's values only; the FMU estimates
      velocity and acceleration from thigh_angle (thigh_derivatives = 2).
      (Linear interpolation is not offered: with Winter's 14 ms samples its
      piecewise-constant slope makes the FMU's estimate about 1 deg off at the peak.)
Inputs are set at every communication point (before each doStep and before the
outputs are read, since the outputs depend on the thigh angle directly).
Hip accelerations default to 0 when the file has no such columns.

This file is also the helper module of fmpy_sweep.py and crosscheck.py.
"""

import argparse
import csv
import math
import sys
import tempfile
import zipfile
from ctypes import byref
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_FMU = ROOT / "target" / "fmu" / "SwingKnee.fmu"
WINTER_CSV = ROOT / "model" / "data" / "winter_swing.csv"
WINTER_COLUMNS = ("time_from_toe_off_s", "thigh_angle_rad", "hip_ax_m_s2", "hip_ay_m_s2")

OUTPUTS = [
    "knee_angle", "shank_angle", "shank_angular_velocity", "damper_length",
    "damper_velocity", "damper_force", "knee_torque", "stop_force",
]
INPUTS = [
    "thigh_angle", "thigh_angular_velocity", "thigh_angular_acceleration",
    "hip_acceleration_x", "hip_acceleration_y",
]
BUILTIN = {"winter": 2, "harmonic": 3}


class UsageError(Exception):
    """A bad argument or input file: reported as one line, exit code 2."""


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


# --------------------------------------------------------------------------- CSV input

def read_columns(path, columns, what="file"):
    """The named columns of a CSV file as float arrays, checked: the file exists,
    has the columns, every value is a finite number. Raises UsageError."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"{what} {path} does not exist (give an existing CSV file)")
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise UsageError(f"cannot read {path}: {e}") from None
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise UsageError(f"{path} is empty (it needs a header line and data rows)")
    header = [h.strip().strip('"') for h in rows[0]]
    missing = [c for c in columns if c not in header]
    if missing:
        raise UsageError(
            f"{path} has no column {', '.join(repr(m) for m in missing)} "
            f"(columns: {', '.join(header)}; name the right ones with the --*-column options)")
    if len(rows) < 3:
        raise UsageError(f"{path} has {len(rows) - 1} data rows; at least 2 are needed")
    out = {}
    for c in columns:
        j = header.index(c)
        values = []
        for i, r in enumerate(rows[1:], start=2):
            text = r[j].strip() if j < len(r) else ""
            try:
                v = float(text)
            except ValueError:
                raise UsageError(
                    f"{path} line {i}, column {c!r}: {text!r} is not a number "
                    "(every value must be numeric)") from None
            if not math.isfinite(v):
                raise UsageError(
                    f"{path} line {i}, column {c!r}: {text!r} is not finite "
                    "(remove or fill NaN/inf values)")
            values.append(v)
        out[c] = np.array(values)
    return out


def check_time(path, t):
    bad = np.nonzero(np.diff(t) <= 0)[0]
    if bad.size:
        i = bad[0]
        raise UsageError(
            f"{path}: time is not strictly increasing at line {i + 3} "
            f"({t[i]!r} then {t[i + 1]!r}; sort the rows by time and drop duplicates)")


class ThighTable:
    """Thigh motion from a CSV file: time (s), thigh angle (rad), hip accelerations."""

    def __init__(self, path, time_col, angle_col, unit="rad", hip_x_col=None, hip_y_col=None):
        cols = [time_col, angle_col] + [c for c in (hip_x_col, hip_y_col) if c]
        data = read_columns(path, cols, "thigh motion file")
        self.path = Path(path)
        self.t = data[time_col]
        check_time(path, self.t)
        self.angle = data[angle_col] * (math.pi / 180.0 if unit == "deg" else 1.0)
        zeros = np.zeros_like(self.t)
        self.hip_x = data[hip_x_col] if hip_x_col else zeros
        self.hip_y = data[hip_y_col] if hip_y_col else zeros

    @classmethod
    def winter(cls, path=WINTER_CSV):
        return cls(path, *WINTER_COLUMNS[:2], "rad", *WINTER_COLUMNS[2:])

    def input_function(self, derivatives="spline"):
        """(thigh_derivatives value, f(t) -> dict of the input values). The angle and
        hip accelerations are not-a-knot cubic splines through the file's rows (a
        straight line through 2 rows, a parabola through 3); with "spline" the
        thigh's velocity and acceleration are the angle spline's derivatives, with
        "estimate" the FMU estimates them from thigh_angle alone."""
        angle = NotAKnotSpline(self.t, self.angle)
        hx, hy = NotAKnotSpline(self.t, self.hip_x), NotAKnotSpline(self.t, self.hip_y)

        def f(t):
            values = {"thigh_angle": angle(t, 0),
                      "hip_acceleration_x": hx(t), "hip_acceleration_y": hy(t)}
            if derivatives == "spline":
                values["thigh_angular_velocity"] = angle(t, 1)
                values["thigh_angular_acceleration"] = angle(t, 2)
            return values
        return (1 if derivatives == "spline" else 2), f


class NotAKnotSpline:
    """Cubic spline with not-a-knot end conditions (SciPy's CubicSpline default),
    in numpy; evaluated (and extrapolated with its end cubics) like SciPy's."""

    def __init__(self, x, y):
        x, y = np.asarray(x, float), np.asarray(y, float)
        n = x.size
        h = np.diff(x)
        # Unknowns: second derivatives M_0..M_{n-1}.
        a = np.zeros((n, n))
        r = np.zeros(n)
        d = np.diff(y) / h
        for i in range(1, n - 1):
            a[i, i - 1], a[i, i], a[i, i + 1] = h[i - 1], 2 * (h[i - 1] + h[i]), h[i]
            r[i] = 6 * (d[i] - d[i - 1])
        if n == 2:
            a[0, 0] = a[1, 1] = 1.0  # straight line
        elif n == 3:
            # not-a-knot with 3 points: the single parabola through them
            a[0, :] = [1, -1, 0]
            a[2, :] = [0, 1, -1]
        else:
            # third derivative continuous at x_1 and x_{n-2}
            a[0, 0], a[0, 1], a[0, 2] = h[1], -(h[0] + h[1]), h[0]
            a[-1, -3], a[-1, -2], a[-1, -1] = h[-1], -(h[-2] + h[-1]), h[-2]
        m = np.linalg.solve(a, r)
        self.x = x
        self.c0 = y[:-1]
        self.c1 = d - h * (2 * m[:-1] + m[1:]) / 6
        self.c2 = m[:-1] / 2
        self.c3 = (m[1:] - m[:-1]) / (6 * h)

    def __call__(self, t, nu=0):
        t = np.asarray(t, float)
        i = np.clip(np.searchsorted(self.x, t, side="right") - 1, 0, self.x.size - 2)
        u = t - self.x[i]
        c0, c1, c2, c3 = self.c0[i], self.c1[i], self.c2[i], self.c3[i]
        if nu == 0:
            v = c0 + u * (c1 + u * (c2 + u * c3))
        elif nu == 1:
            v = c1 + u * (2 * c2 + 3 * u * c3)
        else:
            v = 2 * c2 + 6 * u * c3
        return float(v) if v.ndim == 0 else v


# --------------------------------------------------------------------------- the FMU

def parse_assignments(items, flag="--param"):
    """["name=value", ...] -> {name: text}."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise UsageError(f"{flag} {item!r} must be NAME=VALUE, e.g. {flag} c_o=300")
        out[name.strip()] = value.strip()
    return out


class SwingKneeFmu:
    """One FMU instance (fmpy.fmi2.FMU2Slave), reset between runs."""

    def __init__(self, fmu_path=DEFAULT_FMU):
        import fmpy
        from fmpy import calloc, free
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                               fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE)
        from fmpy.logging import addLoggerProxy

        fmu_path = Path(fmu_path)
        if not fmu_path.is_file():
            raise UsageError(f"FMU {fmu_path} does not exist (build it with `bash scripts/build-fmu` "
                             "or give --fmu PATH)")
        try:
            self.md = fmpy.read_model_description(str(fmu_path))
        except Exception as e:  # noqa: BLE001
            raise UsageError(f"{fmu_path} is not a readable FMU: {e}") from None
        self.path = fmu_path
        self.variables = {v.name: v for v in self.md.modelVariables}
        self._tmp = tempfile.TemporaryDirectory(prefix="swingknee-fmu-")
        with zipfile.ZipFile(fmu_path) as zf:
            zf.extractall(self._tmp.name)
        self.log = []
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(self._logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(callbacks))
        self._callbacks = callbacks
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self._tmp.name,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName="swingknee")
        self.fmu.instantiate(callbacks=callbacks, loggingOn=False)
        self._fresh = True
        self.out_vrs = [self.variables[n].valueReference for n in OUTPUTS]

    def _logger(self, _env, _name, _status, _category, message):
        self.log.append(message.decode(errors="replace"))

    def close(self):
        try:
            self.fmu.terminate()
        except Exception:  # noqa: BLE001
            pass
        self.fmu.freeInstance()
        self._tmp.cleanup()

    def convert(self, values):
        """{name: text or number} -> {name: typed value}; unknown or read-only
        names and bad values raise UsageError."""
        out = {}
        for name, text in values.items():
            var = self.variables.get(name)
            if var is None or var.causality not in ("parameter", "input"):
                settable = sorted(n for n, v in self.variables.items() if v.causality == "parameter")
                raise UsageError(f"unknown parameter {name!r} (parameters of {self.path.name}: "
                                 f"{', '.join(settable)})")
            try:
                if var.type == "Real":
                    v = float(text)
                    if not math.isfinite(v):
                        raise ValueError
                elif var.type in ("Integer", "Enumeration"):
                    v = int(str(text))
                elif var.type == "Boolean":
                    s = str(text).lower()
                    if s not in ("1", "0", "true", "false"):
                        raise ValueError
                    v = s in ("1", "true")
                else:
                    raise ValueError
            except ValueError:
                raise UsageError(f"parameter {name}={text!r}: not a valid {var.type} "
                                 "(give a finite number" + (", true or false" if var.type == "Boolean" else "")
                                 + ")") from None
            out[name] = v
        return out

    def _set(self, values):
        for name, value in values.items():
            var = self.variables[name]
            vr = [var.valueReference]
            if var.type == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif var.type == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                self.fmu.setInteger(vr, [int(value)])

    def _call(self, what, fn, *args):
        n = len(self.log)
        try:
            return fn(*args)
        except Exception as e:  # noqa: BLE001
            msgs = "; ".join(m.strip() for m in self.log[n:]) or str(e)
            raise UsageError(f"the FMU refused {what}: {msgs}") from None

    def run(self, params, start, stop, step, inputs=None):
        """Simulates from `start` to `stop` (s) with communication step `step`;
        `params` are set in initialization mode, `inputs(t)` (dict) before each
        step and before reading the outputs at t. Returns an (n, 1 + 8) array:
        time and OUTPUTS, from `start` (after initialization) to `stop`."""
        if not self._fresh:
            self._call("fmi2Reset", self.fmu.reset)
        self._fresh = False
        self._call("fmi2SetupExperiment", lambda: self.fmu.setupExperiment(startTime=start, stopTime=stop))
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)
        self._call("the parameters " + ", ".join(f"{k}={v}" for k, v in params.items()), self._set, params)
        if inputs is not None:
            self._call("the inputs", self._set, inputs(start))
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)
        n = int(math.ceil((stop - start) / step * (1 - 1e-12)))
        rows = [[start, *self.fmu.getReal(self.out_vrs)]]
        t = start
        for i in range(1, n + 1):
            nxt = min(start + i * step, stop)
            self._call(f"fmi2DoStep at t = {t:g} s", self.fmu.doStep, t, nxt - t)
            t = nxt
            if inputs is not None:
                self._call("the inputs", self._set, inputs(t))
            rows.append([t, *self.fmu.getReal(self.out_vrs)])
        return np.array(rows)


def write_csv(path, names, rows, quote_header=False):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        head = [f'"{n}"' for n in names] if quote_header else list(names)
        f.write(",".join(head) + "\n")
        for r in rows:
            f.write(",".join("" if (isinstance(v, float) and math.isnan(v)) else repr(float(v))
                             for v in r) + "\n")


# --------------------------------------------------------------------------- command line

def add_common_arguments(p):
    p.add_argument("--fmu", default=str(DEFAULT_FMU), help="the FMU (default: %(default)s)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="set a parameter of the FMU by its name (repeatable), e.g. --param c_o=300 "
                        "--param damper=2")
    p.add_argument("--builtin", choices=sorted(BUILTIN),
                   help="use the FMU's own thigh source (winter: thigh_source = 2, harmonic: 3) "
                        "instead of an input file")
    p.add_argument("--input", default=None, metavar="CSV",
                   help=f"thigh motion CSV (default: Winter's data, {WINTER_CSV.relative_to(ROOT)})")
    p.add_argument("--time-column", default=None, help="time column, s (default for Winter's file: "
                   "time_from_toe_off_s; else 'time')")
    p.add_argument("--angle-column", default=None, help="thigh angle column (default for Winter's "
                   "file: thigh_angle_rad; else 'thigh_angle')")
    p.add_argument("--angle-unit", choices=["rad", "deg"], default=None,
                   help="unit of the angle column (default rad)")
    p.add_argument("--hip-ax-column", default=None,
                   help="hip horizontal acceleration column, m/s2 (default: Winter's hip_ax_m_s2; "
                        "none for other files, i.e. 0)")
    p.add_argument("--hip-ay-column", default=None,
                   help="hip vertical acceleration column, m/s2 (like --hip-ax-column)")
    p.add_argument("--derivatives", choices=["spline", "estimate"], default="spline",
                   help="the angle is a not-a-knot cubic spline through the file's rows; spline: its "
                        "derivatives are the thigh velocity/acceleration inputs (thigh_derivatives = "
                        "1); estimate: the FMU estimates them from the angle (thigh_derivatives = "
                        "2). Default %(default)s")
    p.add_argument("--start-time", type=float, default=None,
                   help="start time, s (default: the file's first time, or 0 for --builtin)")
    p.add_argument("--stop-time", type=float, default=None,
                   help="stop time, s (default: the file's last time, or the FMU's default "
                        "experiment stop time for --builtin)")
    p.add_argument("--step", type=float, default=1e-3, help="communication step, s (default %(default)s)")


def setup(args, default_builtin_stop=None):
    """Opens the FMU and works out the run: (fmu, params, start, stop, step, inputs, label)."""
    if args.builtin and args.input:
        raise UsageError("give either --builtin or --input, not both")
    if not (args.step > 0 and math.isfinite(args.step)):
        raise UsageError(f"--step {args.step} must be a positive number of seconds")
    fmu = SwingKneeFmu(args.fmu)
    user = fmu.convert(parse_assignments(args.param))
    if args.builtin:
        params = {"thigh_source": BUILTIN[args.builtin]}
        inputs = None
        start = 0.0 if args.start_time is None else args.start_time
        de = fmu.md.defaultExperiment
        stop = args.stop_time
        if stop is None:
            stop = default_builtin_stop or (float(de.stopTime) if de and de.stopTime else 0.344)
        label = f"built-in {args.builtin} thigh"
    else:
        winter = args.input is None
        path = WINTER_CSV if winter else Path(args.input)
        cols = dict(
            time_col=args.time_column or (WINTER_COLUMNS[0] if winter else "time"),
            angle_col=args.angle_column or (WINTER_COLUMNS[1] if winter else "thigh_angle"),
            unit=args.angle_unit or "rad",
            hip_x_col=args.hip_ax_column or (WINTER_COLUMNS[2] if winter else None),
            hip_y_col=args.hip_ay_column or (WINTER_COLUMNS[3] if winter else None),
        )
        table = ThighTable(path, **cols)
        derivatives, inputs = table.input_function(args.derivatives)
        params = {"thigh_source": 1, "thigh_derivatives": derivatives}
        start = float(table.t[0]) if args.start_time is None else args.start_time
        stop = float(table.t[-1]) if args.stop_time is None else args.stop_time
        label = f"thigh from {path.name} ({args.derivatives})"
    if not stop > start:
        raise UsageError(f"stop time {stop} must be after start time {start} (check --start-time/--stop-time)")
    params.update(user)
    return fmu, params, start, stop, args.step, inputs, label


def plot(path, data, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = data[:, 0]
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    axes[0].plot(t, np.degrees(data[:, 1]), label="knee_angle")
    axes[0].plot(t, np.degrees(data[:, 2]), label="shank_angle")
    axes[0].set_ylabel("angle (deg)")
    axes[1].plot(t, data[:, 3], label="shank_angular_velocity")
    axes[1].set_ylabel("rad/s")
    axes[2].plot(t, data[:, 6], label="damper_force")
    axes[2].plot(t, data[:, 8], label="stop_force")
    axes[2].set_ylabel("force (N)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(
        description="Simulate SwingKnee.fmu with FMPy from a CSV of thigh motion (default: Winter's "
                    "swing data through the FMU's inputs) or a built-in thigh source; writes "
                    "OUT.csv (time and the 8 outputs, SI units) and OUT.png.",
        epilog="Example: fmpy_simulate.py --input gait.csv --time-column t --angle-column thigh "
               "--angle-unit deg --param damper=2 --out out/gait")
    add_common_arguments(p)
    p.add_argument("--out", default="out/fmpy_simulate",
                   help="output path prefix: writes PREFIX.csv and PREFIX.png (default %(default)s)")
    p.add_argument("--no-plot", action="store_true", help="write the CSV only")
    args = p.parse_args(argv)
    try:
        fmu, params, start, stop, step, inputs, label = setup(args)
        try:
            data = fmu.run(params, start, stop, step, inputs)
        finally:
            fmu.close()
    except UsageError as e:
        fail(str(e))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_csv(Path(f"{out}.csv"), ["time", *OUTPUTS], data)
    written = [str(Path(f"{out}.csv"))]
    if not args.no_plot:
        plot(Path(f"{out}.png"), data, f"SwingKnee, {label}")
        written.append(str(Path(f"{out}.png")))
    peak = np.degrees(data[:, 1].max())
    print(f"simulated {start:g} to {stop:g} s ({len(data) - 1} steps of {step:g} s), "
          f"peak knee flexion {peak:.3f} deg; wrote {', '.join(written)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
