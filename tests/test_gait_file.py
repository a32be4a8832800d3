"""The FMUs' `gait_file` parameter under fmpy: a user's swing CSV in place of the
built-in Winter data. Winter's own file gives the built-in results exactly; a
swing that `swingknee gait` cut from Winter's raw markers drives GaitSource's
outputs as SciPy's not-a-knot spline of the file's samples (an independent
implementation), and SwingKnee in both interfaces; a missing file is refused."""

import shutil

import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.interpolate import CubicSpline

from gait_helpers import RAW, gait

THIGH = ["thigh_angle", "thigh_angular_velocity", "thigh_angular_acceleration"]


@pytest.fixture(scope="module")
def raw_swing(tmp_path_factory):
    """Swing 2 of Winter's raw markers, as `swingknee gait` writes it."""
    out = tmp_path_factory.mktemp("gait")
    gait(RAW, out)
    return out / "gait_swing_2.csv"


def test_winters_own_file_gives_the_built_in_results(fmu_path, gait_source_path, root, tmp_path):
    copy = tmp_path / "winter.csv"
    shutil.copy(root / "model" / "data" / "winter_swing.csv", copy)
    for path, start, outputs in [(fmu_path, {"thigh_source": 2}, ["knee_angle", "damper_force"]),
                                 (gait_source_path, {}, THIGH)]:
        ours = simulate_fmu(path, start_values={**start, "gait_file": str(copy)},
                            output=outputs, output_interval=1e-3)
        built_in = simulate_fmu(path, start_values=start, output=outputs, output_interval=1e-3)
        for name in outputs:
            assert np.array_equal(ours[name], built_in[name]), (path, name)


def test_a_swing_cut_from_raw_markers_drives_both_fmus(fmu_path, gait_source_path, raw_swing):
    d = np.genfromtxt(raw_swing, delimiter=",", names=True)
    t, theta = d["time_from_toe_off_s"], d["thigh_angle_rad"]
    spline = CubicSpline(t, theta)  # not-a-knot, SciPy's default
    g = simulate_fmu(gait_source_path, start_values={"gait_file": str(raw_swing)},
                     stop_time=float(t[-1]), output=THIGH, output_interval=1e-3)
    for name, k in zip(THIGH, range(3)):
        expected = spline(g["time"], k)
        worst = np.max(np.abs(g[name] - expected))
        print(f"GaitSource on the raw-marker swing: max |{name} - SciPy| = {worst:.2e}")
        assert worst <= 1e-9 * max(1.0, np.max(np.abs(expected))), name
    start = {"thigh_source": 2, "gait_file": str(raw_swing),
             "shank_angle_start": float(d["shank_angle_rad"][0]),
             "shank_angular_velocity_start": float(d["shank_omega_rad_s"][0])}
    cs = simulate_fmu(fmu_path, start_values=start, stop_time=0.3, output=["knee_angle"],
                      output_interval=1e-3)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", start_values=start, stop_time=0.3,
                      relative_tolerance=1e-9, output=["knee_angle"], output_interval=1e-3)
    winter = simulate_fmu(fmu_path, start_values={"thigh_source": 2}, stop_time=0.3,
                          output=["knee_angle"], output_interval=1e-3)
    # (ME's result has extra rows at events: compare at CS's times.)
    me_knee = np.interp(cs["time"], me["time"], me["knee_angle"])
    assert np.degrees(np.max(np.abs(me_knee - cs["knee_angle"]))) < 0.01
    assert np.max(np.abs(cs["knee_angle"] - winter["knee_angle"])) > 1e-3


def _text(message):
    return message.decode() if isinstance(message, bytes) else str(message)


def test_a_missing_file_is_refused_naming_it(fmu_path, tmp_path):
    missing = tmp_path / "no_such_swing.csv"
    messages = []
    with pytest.raises(Exception, match="status 3"):
        simulate_fmu(fmu_path, start_values={"gait_file": str(missing)},
                     logger=lambda *args: messages.append(_text(args[-1])))
    assert any(f'gait_file = "{missing}": cannot read {missing}' in m for m in messages), messages
