"""Bad calls return fmi2Error with a logged reason; fmi2Reset recovers."""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from fmu_helpers import Slave, winter_run


def expect_error(slave, call, *words):
    """`call()` fails with fmi2Error and the FMU logs an error naming `words`."""
    slave.log.clear()
    with pytest.raises(FMICallException) as raised:
        call()
    assert raised.value.status == fmi2Error
    errors = [m for status, _, m in slave.log if status == fmi2Error]
    print("logged:", errors)
    assert errors, "fmi2Error without a log message"
    for w in words:
        assert any(w in m for m in errors), f"{w!r} not in {errors}"


def initialized(slave):
    slave.initialize({"thigh_source": 2})


BAD_CALLS = {
    # name: (setup, bad call, words the message must contain)
    "doStep before initialization": (
        lambda s: None,
        lambda s: s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3),
        ["fmi2DoStep"],
    ),
    "setReal unknown value reference": (
        initialized,
        lambda s: s.fmu.setReal([9999], [1.0]),
        ["fmi2SetReal", "9999"],
    ),
    "setReal NaN to c_o": (
        initialized,
        lambda s: s.fmu.setReal([s.env.vr["c_o"]], [float("nan")]),
        ["c_o", "NaN"],
    ),
    "negative step size": (
        initialized,
        lambda s: s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=-1e-3),
        ["fmi2DoStep", "-0.001"],
    ),
    "m2 = -1": (
        lambda s: None,
        lambda s: s.set({"m2": -1.0}),
        ["m2", "-1"],
    ),
}


@pytest.mark.parametrize("case", BAD_CALLS, ids=list(BAD_CALLS))
def test_bad_calls_fail_with_a_reason_and_reset_recovers(env, case):
    setup, bad, words = BAD_CALLS[case]
    slave = Slave(env)
    slave.instantiate()
    try:
        setup(slave)
        expect_error(slave, lambda: bad(slave), *words)
        slave.fmu.reset()
        slave.initialize({"thigh_source": 2})
        out = slave.run(50, 1e-3)
    finally:
        slave.close()
    assert np.array_equal(out, winter_run(env, n=50))
