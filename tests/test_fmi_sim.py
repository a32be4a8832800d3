"""A third importer: rust-fmi's `fmi-sim` runs the packaged FMUs from the command
line; SwingKnee's knee trajectory and GaitSource's motion are the model's."""

import os
import shutil
import subprocess

import numpy as np
import pytest

INSTALL = "cargo install fmi-sim --version 0.7.0 --locked"


def fmi_sim():
    path = os.environ.get("FMI_SIM") or shutil.which("fmi-sim")
    if not path:
        pytest.fail(f"fmi-sim is not installed; the test command installs it with `{INSTALL}`")
    return path


@pytest.mark.parametrize("damper, source", [(1, 2), (2, 2), (1, 3)])
def test_fmi_sim_runs_the_fmu_like_the_model(fmu_path, reference, tmp_path, damper, source):
    out = tmp_path / "out.csv"
    done = subprocess.run(
        [fmi_sim(), "--model", fmu_path, "-o", str(out), "-q", "co-simulation",
         "--init-values", f"thigh_source={source}", "--init-values", f"damper={damper}",
         "--step", "0.001", "-n", "0"],
        capture_output=True, text=True, timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    got = np.genfromtxt(out, delimiter=",", names=True)
    name = {1: "mr", 2: "hydraulic"}[damper]
    model = reference(name, "physical", {2: "winter", 3: "harmonic"}[source], 0.344, 1e-3)
    assert len(got) == len(model)
    assert np.allclose(got["time"], model["time"], atol=1e-12)
    worst = np.max(np.abs(got["knee_angle"] - model["knee_angle"]))
    print(f"fmi-sim, damper {damper}, thigh_source {source}: max |knee_angle - model| = {worst:.2e} rad")
    assert worst < 1e-9


def test_fmi_sim_runs_gait_source_like_the_model(gait_source_path, reference, tmp_path):
    """The second FMU under the third importer: GaitSource's Winter thigh and hip
    motion is the model's spline (the inputs of the model's own trajectory)."""
    out = tmp_path / "gait.csv"
    done = subprocess.run(
        [fmi_sim(), "--model", gait_source_path, "-o", str(out), "-q", "co-simulation",
         "--step", "0.001", "-n", "0"],
        capture_output=True, text=True, timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    got = np.genfromtxt(out, delimiter=",", names=True)
    model = reference("mr", "physical", "winter", 0.344, 1e-3, with_inputs=True)
    assert len(got) == len(model)
    for name in ["thigh_angle", "thigh_angular_velocity", "thigh_angular_acceleration",
                 "hip_acceleration_x", "hip_acceleration_y"]:
        worst = np.max(np.abs(got[name] - model[name]))
        print(f"fmi-sim GaitSource: max |{name} - model| = {worst:.2e}")
        assert worst <= 1e-9 * max(1.0, np.max(np.abs(model[name]))), name
