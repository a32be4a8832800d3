"""scripts/fmpy_simulate.py and scripts/fmpy_sweep.py, run as a user would
(subprocess, the packaged FMU), checked against the driver `swingknee evaluate`.

Tolerances: with --builtin winter the sweep drives the same FMU on the same 1 ms
grid to the same end time (Winter's heel contact, 0.3861 s) as the driver, and
computes the metrics the same way (not-a-knot cubic splines of the normal curves,
evaluated exactly; trapezoidal integrals over 0-0.344 s; linear interpolation of
the extension crossing and of the velocity at 0.3 s), so the figures agree to
rounding: 1e-9 relative. Feeding Winter's thigh through the inputs instead holds
the thigh's angular acceleration and the hip accelerations over each 1 ms step
(documented in the FMU), an error proportional to the step: at 1 ms the peak
flexion moves 0.075 deg (0.015 deg at 0.2 ms), so those checks allow 0.2 deg.
"""

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

PY = sys.executable
SIMULATE = str(ROOT / "scripts" / "fmpy_simulate.py")
SWEEP = str(ROOT / "scripts" / "fmpy_sweep.py")
WINTER = ROOT / "model" / "data" / "winter_swing.csv"
TIGHT = dict(rel=1e-9, abs=1e-9)


def run(*args, check=True):
    done = subprocess.run([PY, *map(str, args)], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    if check and done.returncode != 0:
        raise AssertionError(f"{args} failed ({done.returncode}):\n{done.stderr}")
    return done


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: (float(v) if v != "" else math.nan) for k, v in r.items()} for r in rows]


@pytest.fixture(scope="module")
def driver(tmp_path_factory, fmu_path):
    """`swingknee evaluate --json` (Table 2, built-in Winter thigh): {damper: metrics}."""
    out = tmp_path_factory.mktemp("driver")

    def evaluate(*extra):
        command = ["cargo", "run", "--release", "-q", "-p", "swingknee-driver", "--",
                   "evaluate", "--json", "--fmu", fmu_path, "--out", str(out), *extra]
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=1800)
        assert done.returncode == 0, f"{' '.join(command)}:\n{done.stderr}"
        return {e["damper"]: e["metrics"] for e in json.loads(done.stdout)["evaluations"]}

    return evaluate


def assert_matches_driver(row, m):
    assert row["max_flexion_deg"] == pytest.approx(m["max_flexion_deg"], **TIGHT)
    assert row["rms_error_deg"] == pytest.approx(m["rms_error_deg"], **TIGHT)
    assert row["mean_abs_error_deg"] == pytest.approx(m["mean_abs_error_deg"], **TIGHT)
    assert row["objective_rad2_s"] == pytest.approx(m["objective"], **TIGHT)
    assert row["shank_velocity_0_3_rad_s"] == pytest.approx(m["shank_velocity_at_0_3_s_rad_s"], **TIGHT)
    assert row["peak_stop_force_N"] == pytest.approx(m["peak_stop_force_n"], **TIGHT)
    if m["swing_duration_s"] is None:
        assert math.isnan(row["time_to_extension_s"])
    else:
        assert row["time_to_extension_s"] == pytest.approx(m["swing_duration_s"], **TIGHT)


def test_help():
    for script in (SIMULATE, SWEEP):
        done = run(script, "--help")
        assert "usage:" in done.stdout and "--param" in done.stdout


def test_sweep_builtin_winter_matches_driver_mr(driver, tmp_path, fmu_path):
    table2 = driver("--damper", "mr")["mr"]
    other = driver("--damper", "mr", "--mr", "c_o=300,f_c=2.124,f_o=-153.12")["mr"]
    out = tmp_path / "sweep.csv"
    run(SWEEP, "--fmu", fmu_path, "--builtin", "winter", "--param-range", "c_o=169.845,300",
        "--out", out)
    rows = read_table(out)
    assert [r["c_o"] for r in rows] == [169.845, 300.0]
    assert_matches_driver(rows[0], table2)
    assert_matches_driver(rows[1], other)
    # the one instance is reset between runs: a repeated value repeats exactly
    out2 = tmp_path / "again.csv"
    run(SWEEP, "--fmu", fmu_path, "--builtin", "winter", "--param-range", "c_o=300,169.845,300",
        "--out", out2)
    again = read_table(out2)
    assert again[0] == again[2] == rows[1] and again[1] == rows[0]


def test_sweep_builtin_winter_matches_driver_hydraulic(driver, tmp_path, fmu_path):
    m = driver("--damper", "hydraulic")["hydraulic"]
    out = tmp_path / "sweep.csv"
    run(SWEEP, "--fmu", fmu_path, "--builtin", "winter", "--param", "damper=2",
        "--param-range", "K=816.508", "--out", out)
    (row,) = read_table(out)
    assert_matches_driver(row, m)


def test_sweep_range(tmp_path, fmu_path):
    out = tmp_path / "sweep.csv"
    run(SWEEP, "--fmu", fmu_path, "--builtin", "winter", "--param-range", "c_o=100:1000:100",
        "--out", out)
    rows = read_table(out)
    assert [r["c_o"] for r in rows] == pytest.approx(np.arange(100, 1001, 100))
    peaks = [r["max_flexion_deg"] for r in rows]
    assert all(a > b for a, b in zip(peaks, peaks[1:])), "more damping, less flexion"


def test_sweep_inputs_close_to_builtin(tmp_path, fmu_path):
    rows = {}
    for mode in ("builtin", "spline", "estimate"):
        out = tmp_path / f"{mode}.csv"
        extra = ["--builtin", "winter"] if mode == "builtin" else ["--derivatives", mode]
        run(SWEEP, "--fmu", fmu_path, *extra, "--param-range", "c_o=169.845", "--out", out)
        (rows[mode],) = read_table(out)
    for mode in ("spline", "estimate"):
        assert rows[mode]["max_flexion_deg"] == pytest.approx(rows["builtin"]["max_flexion_deg"], abs=0.2)
        assert rows[mode]["time_to_extension_s"] == pytest.approx(rows["builtin"]["time_to_extension_s"], abs=2e-3)
        assert rows[mode]["rms_error_deg"] == pytest.approx(rows["builtin"]["rms_error_deg"], abs=0.1)


def test_simulate_builtin_and_files(tmp_path, fmu_path, driver):
    m = driver("--damper", "mr")["mr"]
    prefix = tmp_path / "builtin"
    run(SIMULATE, "--fmu", fmu_path, "--builtin", "winter", "--stop-time", "0.3861",
        "--out", prefix)
    data = np.genfromtxt(f"{prefix}.csv", delimiter=",", names=True)
    assert data.dtype.names == ("time", "knee_angle", "shank_angle", "shank_angular_velocity",
                                "damper_length", "damper_velocity", "damper_force",
                                "knee_torque", "stop_force")
    assert data["time"][0] == 0 and data["time"][-1] == pytest.approx(0.3861)
    assert np.degrees(data["knee_angle"].max()) == pytest.approx(m["max_flexion_deg"], **TIGHT)
    assert (tmp_path / "builtin.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    # Winter's file through the inputs (the default) and the same data as a user's
    # file (time column t, angle in degrees): the same run.
    run(SIMULATE, "--fmu", fmu_path, "--out", tmp_path / "winter", "--no-plot")
    w = np.genfromtxt(WINTER, delimiter=",", names=True)
    user = tmp_path / "user.csv"
    with open(user, "w") as f:
        f.write("t,thigh,ax,ay\n")
        for r in w:
            f.write(f"{float(r['time_from_toe_off_s'])!r},"
                    f"{math.degrees(r['thigh_angle_rad'])!r},"
                    f"{float(r['hip_ax_m_s2'])!r},{float(r['hip_ay_m_s2'])!r}\n")
    run(SIMULATE, "--fmu", fmu_path, "--input", user, "--time-column", "t", "--angle-column",
        "thigh", "--angle-unit", "deg", "--hip-ax-column", "ax", "--hip-ay-column", "ay",
        "--out", tmp_path / "user")
    a = np.genfromtxt(tmp_path / "winter.csv", delimiter=",", names=True)
    b = np.genfromtxt(tmp_path / "user.csv", delimiter=",", names=True)
    assert a.size == b.size == data.size
    for name in a.dtype.names:
        np.testing.assert_allclose(a[name], b[name], rtol=1e-9, atol=1e-9)
    # inputs versus the built-in source: the step-held accelerations (see above)
    assert np.degrees(np.abs(a["knee_angle"] - data["knee_angle"]).max()) < 0.2
    assert (tmp_path / "user.png").is_file()

    # parameters by name reach the FMU
    run(SIMULATE, "--fmu", fmu_path, "--builtin", "winter", "--param", "damper=2",
        "--param", "K=500", "--out", tmp_path / "hyd", "--no-plot")
    h = np.genfromtxt(tmp_path / "hyd.csv", delimiter=",", names=True)
    assert not np.allclose(h["knee_angle"], data["knee_angle"][: h.size])


BAD_FILES = {
    "missing": (None, "does not exist"),
    "no_column": ("time,angle\n0,1\n0.1,2\n", "no column 'thigh_angle'"),
    "text": ("time,thigh_angle\n0,0.1\n0.1,abc\n0.2,0.3\n", "is not a number"),
    "nan": ("time,thigh_angle\n0,0.1\n0.1,nan\n0.2,0.3\n", "not finite"),
    "unsorted": ("time,thigh_angle\n0,0.1\n0.2,0.2\n0.1,0.3\n0.3,0.1\n", "not strictly increasing"),
    "empty": ("", "is empty"),
}


@pytest.mark.parametrize("script", [SIMULATE, SWEEP], ids=["simulate", "sweep"])
@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_files(script, case, tmp_path, fmu_path):
    text, expected = BAD_FILES[case]
    path = tmp_path / f"{case}.csv"
    if text is not None:
        path.write_text(text)
    args = [script, "--fmu", fmu_path, "--input", path, "--out", tmp_path / "out"]
    if script == SWEEP:
        args += ["--param-range", "c_o=100"]
    done = run(*args, check=False)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and expected in lines[0], done.stderr
    assert not (tmp_path / "out.csv").exists()


@pytest.mark.parametrize("args, expected", [
    (["--param", "c_x=1"], "unknown parameter 'c_x'"),
    (["--param", "knee_angle=1"], "unknown parameter 'knee_angle'"),
    (["--param", "c_o"], "must be NAME=VALUE"),
    (["--param", "c_o=fast"], "not a valid Real"),
    (["--param", "damper=1.5"], "not a valid Integer"),
    (["--param", "c_o=-5"], "the FMU refused"),
    (["--param", "damper=7"], "the FMU refused"),
    (["--builtin", "winter", "--input", "x.csv"], "either --builtin or --input"),
    (["--angle-column", "thigh_angle_deg", "--angle-unit", "deg", "--time-column", "nope"],
     "no column 'nope'"),
])
def test_bad_arguments(args, expected, tmp_path, fmu_path):
    for script in (SIMULATE, SWEEP):
        extra = ["--param-range", "f_c=2.124"] if script == SWEEP else []
        done = run(script, "--fmu", fmu_path, *args, *extra, "--out", tmp_path / "o", check=False)
        assert done.returncode == 2, done.stderr
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], done.stderr


@pytest.mark.parametrize("spec, expected", [
    ("c_o", "must be NAME=LOW:HIGH:STEP"),
    ("c_o=1:2", "must be NAME=LOW:HIGH:STEP"),
    ("c_o=2:1:1", "LOW <= HIGH"),
    ("c_o=1:2:0", "STEP > 0"),
    ("c_z=1:2:1", "unknown parameter 'c_z'"),
])
def test_sweep_bad_ranges(spec, expected, tmp_path, fmu_path):
    done = run(SWEEP, "--fmu", fmu_path, "--builtin", "winter", "--param-range", spec,
               "--out", tmp_path / "o.csv", check=False)
    assert done.returncode == 2 and expected in done.stderr, done.stderr


def test_missing_fmu(tmp_path):
    done = run(SIMULATE, "--fmu", tmp_path / "none.fmu", check=False)
    assert done.returncode == 2 and "build it with `bash scripts/build-fmu`" in done.stderr
