"""SwingController.fmu under fmpy: it validates; its commands are those of a
second implementation of the three laws written here from docs/model.md
("Swing-phase controllers": the law at each sample, one sample late, the
knee's rate from the last two samples, extension latched at the first fall),
in Co-Simulation; Model Exchange gives the same commands after each time event."""

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT, _packaged

H = 1e-3  # s, the communication step and the sample period
T_END = 0.3


def controller_fmu():
    return _packaged(ROOT / "target" / "fmu" / "SwingController.fmu")


def knee_angle(t):
    """A swing-like knee angle: up from 0.75 rad past 1.05 rad and back to 0."""
    return 0.75 + 0.3 * np.sin(np.pi * t / 0.12) * (t < 0.12) - (t >= 0.12) * 0.75 * np.sin(
        np.pi * (t - 0.12) / 0.36
    )


def second_implementation(law, start, times, angles):
    """The command put out at each time of `times` (the first: the initial
    command), from the samples `angles` taken at `times`."""
    out, last, extending = [], None, False
    command = initial(law, start)
    for t, a in zip(times, angles):
        out.append(command)
        if last is not None and t > last[0]:
            extending |= (a - last[1]) / (t - last[0]) < 0
        last = (t, a)
        if law == 3:
            if extending:
                raise_ = start["extension_gain"] * max(0.0, start["extension_onset"] - a)
            else:
                raise_ = start["flexion_gain"] * max(0.0, a - start["flexion_onset"])
            command = min(1.0, max(0.0, start["base_command"] + raise_))
    return np.array(out)


def initial(law, start):
    if law == 1:
        return start["passive_command"]
    if law == 2:
        knots = [start[f"schedule_cadence_{i}"] for i in range(1, 5)]
        commands = [start[f"schedule_command_{i}"] for i in range(1, 5)]
        return float(np.interp(start["cadence"], knots, commands))
    return start["base_command"]


LAWS = {
    1: {"passive_command": 0.37},
    2: {
        "schedule_cadence_1": 0.5, "schedule_cadence_2": 0.75, "schedule_cadence_3": 1.0,
        "schedule_cadence_4": 1.2, "schedule_command_1": 0.2, "schedule_command_2": 0.3,
        "schedule_command_3": 0.35, "schedule_command_4": 0.4, "cadence": 0.9,
    },
    3: {
        "base_command": 0.05, "flexion_onset": 0.85, "flexion_gain": 6.0,
        "extension_onset": 0.4, "extension_gain": 3.0,
    },
}


def test_fmpy_finds_no_problem():
    assert validate_fmu(controller_fmu()) == []
    md = fmpy.read_model_description(controller_fmu())
    causality = {v.name: (v.causality, v.unit) for v in md.modelVariables}
    assert causality["knee_angle"] == ("input", "rad")
    assert causality["damper_command"] == ("output", None)
    (out,) = [u for u in md.outputs if u.variable.name == "damper_command"]
    assert out.dependencies == [], "no output depends on the input at the same instant"


def run(law, fmi_type):
    t = np.arange(0, T_END + H / 2, H)
    signal = np.array(list(zip(t, knee_angle(t))), dtype=[("time", float), ("knee_angle", float)])
    start = {"controller": law, **LAWS[law]}
    return fmpy.simulate_fmu(
        controller_fmu(), fmi_type=fmi_type, start_values=start, input=signal,
        output_interval=H, stop_time=T_END, output=["damper_command"],
    )


@pytest.mark.parametrize("law", [1, 2, 3])
def test_co_simulation_commands_are_the_second_implementations(law):
    r = run(law, "CoSimulation")
    expected = second_implementation(law, {**LAWS[law]}, r["time"], knee_angle(r["time"]))
    worst = np.abs(r["damper_command"] - expected).max()
    print(f"law {law}: max |FMU - second implementation| = {worst:.1e}; command {expected.min():.3f} to {expected.max():.3f}")
    assert worst <= 1e-12
    if law == 3:
        assert expected.max() == 1.0 and expected.min() == LAWS[3]["base_command"], "both phases act"


def test_model_exchange_gives_co_simulations_commands_after_each_event():
    """fmpy records an output at a time event before and after the event;
    the value after it is Co-Simulation's at that communication point."""
    cs, me = run(3, "CoSimulation"), run(3, "ModelExchange")
    after = {}
    for t, u in zip(me["time"], me["damper_command"]):
        after[round(t / H)] = u  # the last row at a time: after the event
    compared = 0
    for t, u in zip(cs["time"], cs["damper_command"]):
        k = round(t / H)
        if k in after:
            assert after[k] == pytest.approx(u, abs=1e-12), t
            compared += 1
    assert compared > 250
