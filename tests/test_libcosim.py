"""The FMU under another master: OSP libcosim (through libcosimpy), one slave."""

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


def test_libcosim_sees_every_variable(fmu_path, env):
    """libcosim ignores FMI 2.0 Enumeration variables, which is why the
    selectors are Integers: every variable must be visible to it."""
    log_output_level(CosimLogLevel.WARNING)
    assert libcosim_variables(fmu_path) == set(env.vr)


def test_libcosim_runs_the_winter_mr_swing_like_the_model(fmu_path, env, reference):
    execution = CosimExecution.from_step_size(step_size=STEP_NS)
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu_path, instance_name="knee"))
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
