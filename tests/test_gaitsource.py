"""GaitSource.fmu, the gait model stand-in, checked through fmpy against
independent implementations: SciPy's not-a-knot CubicSpline of Winter's
samples, and a NumPy least-squares fit of the paper's Eq. (7)."""

import csv

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu
from scipy.interpolate import CubicSpline

OUTPUTS = [
    "thigh_angle",
    "thigh_angular_velocity",
    "thigh_angular_acceleration",
    "hip_acceleration_x",
    "hip_acceleration_y",
]
STRIDE_PERIOD = 0.9867  # s, Winter's stride (docs/model.md, note 7): w = 2 pi / T in Eq. (7)


def winter(root):
    with open(root / "model" / "data" / "winter_swing.csv") as f:
        rows = list(csv.DictReader(f))
    column = lambda name: np.array([float(r[name]) for r in rows])
    return (
        column("time_from_toe_off_s"),
        column("thigh_angle_rad"),
        column("hip_ax_m_s2"),
        column("hip_ay_m_s2"),
    )


def simulate(path, **start_values):
    return fmpy.simulate_fmu(
        path, start_values=start_values, output=OUTPUTS, output_interval=0.002
    )


def test_fmpy_finds_no_problem(gait_source_path):
    assert validate_fmu(gait_source_path) == []
    md = fmpy.read_model_description(gait_source_path)
    assert md.coSimulation.modelIdentifier == "GaitSource"
    outputs = {v.name: v.unit for v in md.modelVariables if v.causality == "output"}
    assert outputs == {
        "thigh_angle": "rad",
        "thigh_angular_velocity": "rad/s",
        "thigh_angular_acceleration": "rad/s2",
        "hip_acceleration_x": "m/s2",
        "hip_acceleration_y": "m/s2",
    }


@pytest.mark.parametrize("amplitude, frequency", [(1.0, 1.0), (1.15, 0.85)])
def test_winter_source_is_scipys_spline_scaled(root, gait_source_path, amplitude, frequency):
    t0, angle, hip_x, hip_y = winter(root)
    theta = CubicSpline(t0, angle)  # not-a-knot, as the model's spline
    ax, ay = CubicSpline(t0, hip_x), CubicSpline(t0, hip_y)
    r = simulate(
        gait_source_path, source=1, amplitude_scale=amplitude, frequency_scale=frequency
    )
    s = frequency * r["time"]
    a, f = amplitude, frequency
    expected = {
        "thigh_angle": a * theta(s),
        "thigh_angular_velocity": a * f * theta(s, 1),
        "thigh_angular_acceleration": a * f * f * theta(s, 2),
        "hip_acceleration_x": f * f * ax(s),
        "hip_acceleration_y": f * f * ay(s),
    }
    for name, want in expected.items():
        error = np.max(np.abs(r[name] - want))
        print(f"A_s = {a}, F_s = {f}: max |{name} - SciPy| = {error:.2e}")
        assert error < 1e-9 * max(1.0, np.max(np.abs(want))), name


def test_harmonic_source_is_numpys_least_squares_fit(root, gait_source_path):
    t0, angle, _, _ = winter(root)
    w = 2 * np.pi / STRIDE_PERIOD
    basis = lambda t: np.column_stack([np.ones_like(t), np.sin(w * t), np.cos(w * t)])
    p, *_ = np.linalg.lstsq(basis(t0), angle, rcond=None)
    r = simulate(gait_source_path, source=2)
    t = r["time"]
    expected = {
        "thigh_angle": basis(t) @ p,
        "thigh_angular_velocity": w * (p[1] * np.cos(w * t) - p[2] * np.sin(w * t)),
        "thigh_angular_acceleration": -w * w * (p[1] * np.sin(w * t) + p[2] * np.cos(w * t)),
    }
    for name, want in expected.items():
        error = np.max(np.abs(r[name] - want))
        print(f"Eq. (7): max |{name} - NumPy lstsq| = {error:.2e}")
        assert error < 1e-9 * max(1.0, np.max(np.abs(want))), name


def test_bad_parameters_are_refused_with_a_message(gait_source_path):
    messages = []

    def logger(component, instance, status, category, message):
        messages.append(message.decode())

    with pytest.raises(Exception):
        fmpy.simulate_fmu(
            gait_source_path, start_values={"frequency_scale": -1.0}, logger=logger
        )
    assert any("frequency_scale = -1 is invalid" in m for m in messages), messages
