"""The gait pipeline's zero-lag Butterworth against scipy's: `swingknee gait`
on Winter's raw markers (Table A.1) writes the raw and filtered sagittal
coordinates (gait_markers.csv); scipy's `butter(2, fc / (fs / 2))` with
`filtfilt` on the same raw coordinates must give the same filtered values.
Both pad by odd reflection of 9 samples at each end, so the comparison holds
up to the record's ends; the limit is rounding: 4.4e-15 m reached on coordinates of ~1 m."""

import numpy as np
import pytest
from scipy.signal import butter, filtfilt

from gait_helpers import RAW, ROLES, gait, rate, raw_markers


@pytest.mark.parametrize("cutoff", [4.0, 6.0, 10.0])
def test_filtered_markers_equal_scipy_filtfilt(tmp_path, cutoff):
    summary = gait(RAW, tmp_path, "--cutoff", cutoff)
    assert summary["cutoff_hz"] == cutoff
    fs = rate()
    assert summary["rate_hz"] == pytest.approx(fs, rel=1e-12)
    ours = np.genfromtxt(tmp_path / "gait_markers.csv", delimiter=",", names=True)
    _, raw = raw_markers()
    b, a = butter(2, cutoff / (fs / 2))
    worst = 0.0
    for role in ROLES:
        for axis, name in [(0, "forward"), (1, "up")]:
            # The raw columns are Table A.1 in metres, unchanged.
            np.testing.assert_allclose(ours[f"{role}_{name}_raw_m"], raw[role][:, axis], rtol=0, atol=1e-15)
            expected = filtfilt(b, a, raw[role][:, axis])
            worst = max(worst, np.max(np.abs(ours[f"{role}_{name}_filtered_m"] - expected)))
    print(f"{cutoff} Hz: largest difference from scipy {worst:.2e} m")
    assert worst < 2e-14
