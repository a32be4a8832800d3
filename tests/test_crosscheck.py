"""scripts/crosscheck.py: the FMI Cross-Check files of the packaged FMU, accepted by
FMPy's cross-check validation (fmpy.cross_check.validate_vendor_repo), and
importable as a cross-check importer would (fmpy.simulate_fmu with _in.csv)."""

import filecmp
import subprocess
import sys

import fmpy
import numpy as np
import pytest
from fmpy.cross_check.validate_vendor_repo import validate_repo, validate_test_fmu
from fmpy.util import read_csv, read_ref_opt_file

from conftest import ROOT
from fmu_helpers import INPUTS, OUTPUTS


@pytest.fixture(scope="module")
def xc(tmp_path_factory, fmu_path):
    out = tmp_path_factory.mktemp("xc")
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "crosscheck.py"), str(out),
                           "--fmu", fmu_path], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    return out


def model_dir(xc, fmu_path):
    md = fmpy.read_model_description(fmu_path)
    return xc / "fmus" / "2.0" / "cs" / "linux64" / "SwingKnee" / md.version / "SwingKnee"


def test_layout(xc, fmu_path):
    d = model_dir(xc, fmu_path)
    assert sorted(p.name for p in d.iterdir()) == [
        "ReadMe.txt", "SwingKnee.fmu", "SwingKnee_in.csv", "SwingKnee_ref.csv",
        "SwingKnee_ref.opt"]
    assert filecmp.cmp(d / "SwingKnee.fmu", fmu_path, shallow=False)
    # CSV rules: quoted header with the model's names, time first
    assert (d / "SwingKnee_in.csv").read_text().splitlines()[0] == ",".join(
        f'"{n}"' for n in ["time", *INPUTS])
    assert (d / "SwingKnee_ref.csv").read_text().splitlines()[0] == ",".join(
        f'"{n}"' for n in ["time", *OUTPUTS])
    opt = read_ref_opt_file(str(d / "SwingKnee_ref.opt"))
    assert (opt["StartTime"], opt["StopTime"], opt["StepSize"]) == (0.0, 0.344, 0.001)
    ref = read_csv(str(d / "SwingKnee_ref.csv"))
    assert ref["time"][0] == opt["StartTime"] and ref["time"][-1] == pytest.approx(opt["StopTime"])


def test_fmpy_validation_accepts_it(xc, fmu_path):
    assert validate_test_fmu(str(model_dir(xc, fmu_path))) == []
    fmu_count, result_count, problems = validate_repo(str(xc))
    assert (fmu_count, result_count, problems) == (1, 0, [])


def test_import_reproduces_reference(xc, fmu_path):
    """What a cross-check importer does: default start values, _in.csv as input,
    the _ref.opt's times. FMPy samples the outputs after each doStep before it
    applies the next input, so outputs that depend directly on thigh_angle lag by
    one input step (0.2 deg in knee_angle); the states do not. The tolerance is 1%
    of each signal's range (cross-check bands are 10% of the range)."""
    d = model_dir(xc, fmu_path)
    opt = read_ref_opt_file(str(d / "SwingKnee_ref.opt"))
    ref = read_csv(str(d / "SwingKnee_ref.csv"))
    result = fmpy.simulate_fmu(str(d / "SwingKnee.fmu"), start_time=opt["StartTime"],
                               stop_time=opt["StopTime"], output_interval=opt["StepSize"],
                               input=read_csv(str(d / "SwingKnee_in.csv")), output=OUTPUTS)
    np.testing.assert_allclose(result["time"], ref["time"], atol=1e-12)
    for name in ("shank_angle", "shank_angular_velocity"):
        np.testing.assert_allclose(result[name], ref[name], rtol=1e-12, atol=1e-12, err_msg=name)
    for name in OUTPUTS:
        span = ref[name].max() - ref[name].min()
        assert np.abs(result[name] - ref[name]).max() <= 0.01 * span + 1e-12, name


# The reference file is the FMU's own run, so it is checked here against the model
# it wraps (the `trajectory` example: Winter's splines, evaluated continuously). The
# FMU sees the inputs only at the communication points and holds their accelerations
# over a step (tests/test_simulation.py, INPUTS_BOUND), which bounds the difference.
REFERENCE_BOUND = {"shank_angle": 3.2e-3, "knee_angle": 3.2e-3}  # rad, at 1 ms


def test_reference_is_the_models_swing(xc, fmu_path, reference):
    d = model_dir(xc, fmu_path)
    ref = read_csv(str(d / "SwingKnee_ref.csv"))
    model = reference("mr", "physical", "winter", 0.344, 0.001)
    assert len(ref) == len(model)
    np.testing.assert_allclose(ref["time"], model["time"], rtol=0, atol=1e-12)
    for name, bound in REFERENCE_BOUND.items():
        worst = float(np.abs(ref[name] - model[name]).max())
        print(f"cross-check reference vs model: max |{name}| difference {worst:.3e} rad")
        assert worst < bound, (name, worst)
