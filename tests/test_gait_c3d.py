"""C3D input, written by a second C3D implementation: ezc3d (C++, from PyPI)
writes Winter's raw markers (Table A.1) as a lab would, in millimetres with Z
up and the right-side labels of common marker sets (RGT, RKNE, RANK, RHEE,
RTOE); `swingknee gait` (c3dio) must read back the same coordinates, find the
same events and swings as from the CSV, and refuse a C3D that lacks a marker
or has a gap in one, in one line."""

import json

import ezc3d
import numpy as np
import pytest

from gait_helpers import MARKERS, RAW, ROLES, gait, rate, raw_markers, swingknee

# Table A.1 names -> the labels the C3D gets (defaults of --markers cover them).
LABELS = {"hip": "RGT", "knee": "RKNE", "ankle": "RANK", "heel": "RHEE", "toe": "RTOE"}


def write_c3d(path, drop=(), gap=None):
    """Winter's markers as a C3D: x forward, y lateral (0), z up, mm, Y_SCREEN +Z.
    `drop`: Table A.1 names left out; `gap`: (name, first, last) frames (1-based) set NaN."""
    _, raw = raw_markers()
    names = [m for m in MARKERS if m not in drop]
    n = len(raw["hip"])
    points = np.ones((4, len(names), n))
    for j, m in enumerate(names):
        points[0, j] = raw[m][:, 0] * 1000.0
        points[1, j] = 0.0
        points[2, j] = raw[m][:, 1] * 1000.0
    if gap:
        name, first, last = gap
        points[:3, names.index(name), first - 1 : last] = np.nan
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [rate()]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(LABELS.get(m, m) for m in names)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c3d.add_parameter("POINT", "Y_SCREEN", ["+Z"])
    c3d["data"]["points"] = points
    c3d.write(str(path))
    return path


def test_c3d_reads_back_the_coordinates_and_gives_the_csv_swings(tmp_path):
    c3d = write_c3d(tmp_path / "winter.c3d")
    out = tmp_path / "c3d"
    summary = gait(c3d, out)
    assert summary["up_axis"] == "+z" and summary["forward_axis"] == "+x"
    assert summary["markers"] == {r: LABELS[r] for r in ROLES}
    assert summary["toe_off_frames"] == [1, 70] and summary["heel_contact_frames"] == [28, 97]
    # Coordinates: Table A.1 in m, to the float32 storage of C3D (half an ulp
    # of 2881 mm is 1.2e-4 mm).
    ours = np.genfromtxt(out / "gait_markers.csv", delimiter=",", names=True)
    _, raw = raw_markers()
    for role in ROLES:
        np.testing.assert_allclose(ours[f"{role}_forward_raw_m"], raw[role][:, 0], rtol=0, atol=2e-7)
        np.testing.assert_allclose(ours[f"{role}_up_raw_m"], raw[role][:, 1], rtol=0, atol=2e-7)

    # The same float32 values as a 3-D marker CSV (mm, no time column: the
    # C3D's float32 rate given with --rate): the swing files must be identical.
    back = ezc3d.c3d(str(c3d))
    labels = back["parameters"]["POINT"]["LABELS"]["value"]
    p = back["data"]["points"]
    fs = float(np.float32(rate()))
    header = ["frame"] + [f"{l}_{a}_mm" for l in labels for a in "xyz"]
    rows = [
        [str(i + 1)] + [repr(float(p[a, j, i])) for j in range(len(labels)) for a in range(3)]
        for i in range(p.shape[2])
    ]
    csv = tmp_path / "winter_3d.csv"
    csv.write_text("\n".join(",".join(r) for r in [header] + rows) + "\n")
    out_csv = tmp_path / "csv"
    from_csv = gait(csv, out_csv, "--rate", repr(fs))
    assert from_csv["rate_hz"] == summary["rate_hz"]
    assert from_csv["cutoff_hz"] == summary["cutoff_hz"]
    for n in (1, 2):
        name = f"gait_swing_{n}.csv"
        assert (out_csv / name).read_text() == (out / name).read_text(), name
    # And the C3D goes straight into --data.
    evaluated = swingknee("--json", "--out", tmp_path / "eval", "--data", c3d, "--swing", "2",
                          "evaluate", "--damper", "mr")
    assert json.loads(evaluated.stdout)["evaluations"][0]["metrics"]["rms_error_deg"] > 0


@pytest.mark.parametrize(
    "edit, expect",
    [
        ({"drop": ("toe",)}, "marker toe (toe or RTOE"),
        ({"gap": ("knee", 40, 42)}, "marker knee (RKNE) has a gap of 3 frame(s) from frame 40 to 42"),
    ],
)
def test_unusable_c3d_is_refused_in_one_line(tmp_path, edit, expect):
    c3d = write_c3d(tmp_path / "bad.c3d", **edit)
    proc = swingknee("--out", tmp_path, "gait", c3d, check=False)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and expect in lines[0], proc.stderr
