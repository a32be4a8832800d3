"""Shared by the gait tests: Winter's raw markers (Table A.1) and the
`swingknee` command (release build, as the other Python tests run it)."""

import json
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RAW = ROOT / "gait" / "data" / "winter_raw_markers.csv"
MARKERS = ["rib", "hip", "knee", "fibula", "ankle", "heel", "mt5", "toe"]
ROLES = ["hip", "knee", "ankle", "heel", "toe"]


def raw_markers():
    """(time s, {name: (n, 2) array of x forward, y up in m})."""
    d = np.genfromtxt(RAW, delimiter=",", names=True)
    return d["time_s"], {m: np.column_stack([d[f"{m}_x_cm"], d[f"{m}_y_cm"]]) / 100.0 for m in MARKERS}


def rate():
    """The rate the pipeline infers from the time column: 105 intervals over 1.501 s."""
    t, _ = raw_markers()
    return (len(t) - 1) / (t[-1] - t[0])


def swingknee(*args, check=True):
    """Runs the driver; returns the CompletedProcess."""
    command = ["cargo", "run", "--release", "-q", "-p", "swingknee-driver", "--", *map(str, args)]
    proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed: {proc.stderr}")
    return proc


def gait(path, out, *flags):
    """`swingknee --json --out OUT [flags] gait PATH`: the JSON summary."""
    return json.loads(swingknee("--json", "--out", out, *flags, "gait", path).stdout)
