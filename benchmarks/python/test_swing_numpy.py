"""The NumPy/SciPy benchmark model gives the same knee trajectory as model/'s
fixed-step RK4, the scheme it reimplements (within 1e-6 rad), so that timing it
against SwingKnee compares like with like.

The model's trajectory comes from model/examples/trajectory.rs (built with
cargo, or read from $SWINGKNEE_CARGO_TARGET_DIR's example binary when given).
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import swing_numpy as sn  # noqa: E402

TOLERANCE = 1e-6  # rad


def model_trajectory(damper: str, convention: str, t_end: float) -> np.ndarray:
    cmd = ["cargo", "run", "--release", "-q", "-p", "swingknee-model", "--example",
           "trajectory", "--", damper, convention, "winter", repr(t_end), "0.001", "--rk4"]
    text = subprocess.run(cmd, cwd=sn.ROOT, check=True, capture_output=True, text=True,
                          env=os.environ).stdout
    return np.genfromtxt(io.StringIO(text), delimiter=",", names=True)


@pytest.mark.parametrize("damper,convention", [("mr", "physical"), ("mr", "literal"),
                                               ("hydraulic", "physical")])
@pytest.mark.parametrize("t_end", [0.344, 0.3861])
def test_knee_trajectory_matches_the_model(damper, convention, t_end):
    ref = model_trajectory(damper, convention, t_end)
    swing = sn.Swing(t_end=t_end, damper=damper, convention=convention)
    params = sn.MR_TABLE_2 if damper == "mr" else sn.HYDRAULIC_TABLE_2
    shank = swing.run(params)
    assert len(shank) == len(ref)
    assert np.max(np.abs(np.array(swing.sample_times) - ref["time"])) < 1e-15
    err = np.max(np.abs(swing.knee(shank) - ref["knee_angle"]))
    assert err < TOLERANCE, f"knee differs by {err:.3e} rad"


def test_objective_matches_the_table_2_value():
    """Eq. (6) of the Table 2 MR damper, the scoring the scipy fit minimises,
    against a second computation: the model's own shank trajectory (the Rust
    `trajectory` example) against the same normal shank, integrated with scipy's
    trapezoid rule over the window (0 .. 0.344 s, on the 1 ms grid): measured
    equal to 9.2e-16 relative (R = 1.893454439e-3)."""
    from scipy.integrate import trapezoid

    swing = sn.Swing()
    value = swing.objective(swing.run(sn.MR_TABLE_2))
    ref = model_trajectory("mr", "physical", 0.344)
    n = len(ref)
    t = np.array(swing.sample_times)[:n]
    assert sn.WINDOW == (0.0, 0.344) and abs(t[-1] - 0.344) < 1e-12
    assert np.max(np.abs(t - ref["time"])) < 1e-15
    normal = np.array(swing.sample_normal_shank)[:n]
    independent = trapezoid((ref["shank_angle"] - normal) ** 2, ref["time"])
    print(f"R = {value:.9e} (numpy model), {independent:.9e} (Rust model, scipy trapezoid), "
          f"relative difference {abs(value - independent) / independent:.1e}")
    assert abs(value - independent) <= 1e-14 * independent
