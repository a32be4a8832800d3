"""FMU state: fmi2GetFMUstate/SetFMUstate, serialization, and fmi2Reset
(through fmpy's low-level FMU2Slave)."""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from fmu_helpers import Slave, winter_run

H = 1e-3
SAVE_AT = 100  # steps: t = 0.1 s
AFTER = 100  # steps: on to t = 0.2 s


@pytest.fixture
def slave(env):
    s = Slave(env)
    s.instantiate()
    yield s
    s.close()


def to_save_point(slave, values=None):
    slave.initialize({"thigh_source": 2, **(values or {})})
    slave.run(SAVE_AT, H)


def test_restoring_a_saved_state_repeats_the_run_exactly(slave):
    to_save_point(slave)
    state = slave.fmu.getFMUstate()
    first = slave.run(AFTER, H)
    slave.fmu.setFMUstate(state)
    slave.steps = SAVE_AT
    second = slave.run(AFTER, H)
    slave.fmu.freeFMUstate(state)
    assert np.array_equal(first, second)
    # And it is the continuation of the uninterrupted run.
    assert np.array_equal(first, winter_run(slave.env, n=SAVE_AT + AFTER)[SAVE_AT:])


def test_a_serialized_state_continues_in_another_instance(env, slave):
    to_save_point(slave)
    state = slave.fmu.getFMUstate()
    blob = slave.fmu.serializeFMUstate(state)
    slave.fmu.freeFMUstate(state)
    first = slave.run(AFTER, H)
    print(f"serialized FMU state: {len(blob)} bytes")

    other = Slave(env, "other")
    other.instantiate()
    try:
        restored = other.fmu.deSerializeFMUstate(blob)
        other.fmu.setFMUstate(restored)
        other.fmu.freeFMUstate(restored)
        other.start, other.steps = 0.0, SAVE_AT
        second = other.run(AFTER, H)
    finally:
        other.close()
    assert np.array_equal(first, second)


def test_reset_gives_a_fresh_instance(env, slave):
    # A different configuration and half a swing first.
    slave.initialize({"thigh_source": 3, "damper": 2, "c_o": 50.0})
    slave.run(150, H)
    slave.fmu.reset()
    slave.initialize({"thigh_source": 2})
    after_reset = slave.run(SAVE_AT + AFTER, H)
    assert np.array_equal(after_reset, winter_run(env, n=SAVE_AT + AFTER))


@pytest.mark.parametrize(
    "corrupt",
    [
        pytest.param(lambda b: b[:10] + bytes([b[10] ^ 0x40]) + b[11:], id="flipped-header-byte"),
        pytest.param(lambda b: b[:-40] + bytes([b[-40] ^ 0x01]) + b[-39:], id="flipped-payload-bit"),
        pytest.param(lambda b: b[: len(b) // 2], id="truncated-half"),
        pytest.param(lambda b: b[:-1], id="truncated-one-byte"),
        pytest.param(lambda b: b"", id="empty"),
    ],
)
def test_corrupt_serialized_states_are_refused(slave, corrupt):
    to_save_point(slave)
    state = slave.fmu.getFMUstate()
    blob = slave.fmu.serializeFMUstate(state)
    slave.fmu.freeFMUstate(state)
    bad = corrupt(blob)
    assert bad != blob
    with pytest.raises(FMICallException) as raised:
        slave.fmu.deSerializeFMUstate(bad)
    assert raised.value.status == fmi2Error
    print("refused with:", slave.messages())
    assert "fmi2DeSerializeFMUstate" in slave.messages()
