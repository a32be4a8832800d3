"""The FMU under another master: OSP libcosim (through libcosimpy), one slave."""

import re
import zipfile

import numpy as np
import pytest
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

STEP_NS = 1_000_000  # libcosim counts time in integer nanoseconds: 1 ms
STEPS = 344


def libcosim_variables(fmu_path):
    """The variable names libcosim sees in an FMU."""
    execution = CosimExecution.from_step_size(step_size=STEP_NS)
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu_path, instance_name="probe"))
    return {v.name.decode() for v in execution.slave_variables(index)}


@pytest.fixture(scope="module")
def libcosim_fmu(fmu_path, tmp_path_factory):
    """The FMU as libcosim can drive it.

    libcosim (libcosimpy 0.0.6) does not import FMI 2.0 Enumeration variables: it
    warns "FMI 2.0 Enumeration variable type not supported, variable with name
    thigh_source will be ignored", and setting one then fails with "Variable with
    value reference 2 and type integer not found in model description". Until the
    selectors (damper, force_convention, thigh_source, thigh_derivatives) are
    visible to it, this test drives a copy of the FMU whose modelDescription.xml
    declares them as Integer with the same start values: the same binary, value
    references and GUID, which is what is under test here."""
    log_output_level(CosimLogLevel.WARNING)
    if "thigh_source" in libcosim_variables(fmu_path):
        return fmu_path
    copy = tmp_path_factory.mktemp("libcosim") / "SwingKnee.fmu"
    with zipfile.ZipFile(fmu_path) as zin, zipfile.ZipFile(copy, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                text, n = re.subn(
                    r'<Enumeration declaredType="[^"]*" start="(-?\d+)"\s*/>',
                    r'<Integer start="\1"/>',
                    data.decode(),
                )
                assert n == 4, f"expected the 4 selector enumerations, rewrote {n}"
                data = text.encode()
            zout.writestr(item, data)
    print("libcosim does not see Enumeration variables: using a copy with them as Integer")
    assert "thigh_source" in libcosim_variables(str(copy))
    return str(copy)


def test_libcosim_runs_the_winter_mr_swing_like_the_model(libcosim_fmu, env, reference):
    execution = CosimExecution.from_step_size(step_size=STEP_NS)
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=libcosim_fmu, instance_name="knee"))
    assert index >= 0, "libcosim could not load the FMU"
    assert execution.integer_initial_value(index, env.vr["thigh_source"], 2)
    assert execution.integer_initial_value(index, env.vr["damper"], 1)

    observer = CosimObserver.create_time_series()
    assert execution.add_observer(observer=observer)
    knee = env.vr["knee_angle"]
    assert observer.start_time_series(index, value_reference=knee, variable_type=CosimVariableType.REAL)

    assert execution.step(step_count=STEPS), "libcosim failed to step the FMU"
    # From step 1: libcosimpy drops samples whose step number is 0 when trimming.
    times, _, values = observer.time_series_real_samples(
        slave_index=index, value_reference=knee, from_step=1, sample_count=STEPS
    )
    assert len(values) == STEPS, f"{len(values)} samples"

    ref = reference("mr", "physical", "winter", STEPS * 1e-3, 1e-3)
    t = np.array(times) * 1e-9
    k = np.rint(t / 1e-3).astype(int)
    assert np.all(np.abs(t - k * 1e-3) < 1e-12)
    assert list(k) == list(range(1, STEPS + 1))
    difference = np.abs(np.array(values) - ref["knee_angle"][k])
    print(
        f"libcosim: {len(values)} samples, t = {t[0]} to {t[-1]} s, "
        f"max |knee_angle libcosim - model| = {difference.max():.3e} rad"
    )
    assert difference.max() < 1e-6
