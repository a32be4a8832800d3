"""The FMI 3.0 FMUs (target/fmu/fmi3/): fmpy validates them and simulates both
interfaces of both models; SwingKnee's knee angle is the FMI 2.0 FMU's (the same
binary: bit for bit in Co-Simulation at the same steps, within the solver's
tolerance as Model Exchange), GaitSource's motion likewise; rust-fmi's fmi-sim
runs them too."""

import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT, _packaged
from test_fmi_sim import fmi_sim
from test_model_exchange import STOP, before_extension

FMI3 = ROOT / "target" / "fmu" / "fmi3"
MODELS = ["SwingKnee", "GaitSource", "SwingController"]


def fmi3_fmu(model):
    return _packaged(FMI3 / f"{model}.fmu")


def fmi2_fmu(model):
    return _packaged(ROOT / "target" / "fmu" / f"{model}.fmu")


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validates_the_fmi3_fmu(model):
    problems = validate_fmu(fmi3_fmu(model))
    for p in problems:
        print("validate_fmu:", p)
    assert problems == []
    md = read_model_description(fmi3_fmu(model))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is not None
    time = [v for v in md.modelVariables if v.causality == "independent"]
    assert [(v.name, v.valueReference) for v in time] == [("time", 4000)]


@pytest.mark.parametrize("model", MODELS)
def test_value_references_follow_the_fmi2_table(model):
    """Float64 keep FMI 2.0's value references, the other types are offset."""
    offsets = {"Float64": 0, "Int32": 1000, "Boolean": 2000, "String": 3000}
    fmi2 = {v.name: v for v in read_model_description(fmi2_fmu(model)).modelVariables}
    fmi3 = [v for v in read_model_description(fmi3_fmu(model)).modelVariables if v.name != "time"]
    assert sorted(v.name for v in fmi3) == sorted(fmi2)
    for v in fmi3:
        assert v.valueReference == fmi2[v.name].valueReference + offsets[v.type], v.name
        assert (v.causality, v.variability) == (fmi2[v.name].causality, fmi2[v.name].variability)


SWINGKNEE_OUTPUTS = ["knee_angle", "shank_angle", "damper_force", "knee_force_x", "hip_torque"]


@pytest.mark.parametrize("damper", [1, 2])
def test_co_simulation_is_the_fmi2_fmus_bit_for_bit(damper):
    runs = [
        simulate_fmu(
            path, fmi_type="CoSimulation", stop_time=0.344, output_interval=1e-3,
            start_values={"thigh_source": 2, "damper": damper}, output=SWINGKNEE_OUTPUTS,
        )
        for path in (fmi2_fmu("SwingKnee"), fmi3_fmu("SwingKnee"))
    ]
    assert len(runs[0]) == len(runs[1]) == 345
    for name in ["time"] + SWINGKNEE_OUTPUTS:
        worst = np.max(np.abs(runs[0][name] - runs[1][name]))
        print(f"damper {damper}: max |{name} FMI 3.0 - FMI 2.0| = {worst:.1e}")
        assert worst == 0.0, name


def test_model_exchange_agrees_with_co_simulation():
    """fmpy's CVode on the FMI 3.0 ME interface against Co-Simulation at tolerance
    1e-10, before the first full extension: the bound of the FMI 2.0 FMU's ME test
    (test_model_exchange.py, where the figures are 1.7e-6 to 2.6e-6 deg)."""
    me = simulate_fmu(
        fmi3_fmu("SwingKnee"), fmi_type="ModelExchange", solver="CVode",
        relative_tolerance=1e-9, stop_time=STOP, output_interval=1e-4, record_events=True,
        start_values={"thigh_source": 2}, output=["knee_angle"],
    )
    # FMI 3.0 passes the tolerance with fmi3EnterInitializationMode, after the
    # start values of Instantiated: fmpy's relative_tolerance is what counts.
    cs = simulate_fmu(
        fmi3_fmu("SwingKnee"), fmi_type="CoSimulation", relative_tolerance=1e-10, stop_time=STOP,
        output_interval=1e-4, start_values={"thigh_source": 2}, output=["knee_angle"],
    )
    worst = before_extension(cs, me["time"], me["knee_angle"])
    print(f"FMI 3.0 ME (CVode 1e-9) vs CS (1e-10) before the first full extension: {worst:.2e} deg")
    assert worst < 1e-5


@pytest.mark.parametrize("event_mode", [False, True])
def test_fmpy_sees_the_early_return_at_full_extension(event_mode):
    """With early return allowed and 10 ms steps, fmpy's master gets a row at the
    knee's first full extension (where the knee angle is 0), which it has not
    without: at the contact time of the FMI 2.0 FMU's swing (its knee angle at
    0.1 ms, tolerance 1e-10, through 0, interpolated linearly: 1e-8 s). With
    Event Mode fmpy records the event's instant before and after it (two rows
    at one time), with the stop's force acting."""
    common = dict(fmi_type="CoSimulation", stop_time=0.344, output_interval=0.01,
                  start_values={"thigh_source": 2}, output=["knee_angle", "stop_force"])
    early = simulate_fmu(fmi3_fmu("SwingKnee"), early_return_allowed=True,
                         use_event_mode=event_mode, **common)
    plain = simulate_fmu(fmi3_fmu("SwingKnee"), **common)

    def off_grid(run):
        """The rows neither on the 10 ms grid nor at the stop time."""
        return [(t, k, f) for t, k, f in zip(run["time"], run["knee_angle"], run["stop_force"])
                if abs(t - round(t / 0.01) * 0.01) > 1e-9 and abs(t - 0.344) > 1e-12]

    assert off_grid(plain) == []
    rows = off_grid(early)
    print(f"rows off the 10 ms grid with early return (event mode {event_mode}): {rows}")
    assert len({t for t, _, _ in rows}) == 1
    assert len(rows) == (2 if event_mode else 1)
    t_contact, knee, stop_force = rows[0]
    assert abs(knee) < 1e-6
    assert stop_force > 0.0
    fine = simulate_fmu(fmi2_fmu("SwingKnee"), fmi_type="CoSimulation", stop_time=0.344,
                        output_interval=1e-4, start_values={"thigh_source": 2, "tolerance": 1e-10},
                        output=["knee_angle"])
    k = int(np.argmax(fine["knee_angle"] <= 0.0))
    t0, t1, k0, k1 = fine["time"][k - 1], fine["time"][k], fine["knee_angle"][k - 1], fine["knee_angle"][k]
    crossing = t0 + (t1 - t0) * k0 / (k0 - k1)
    print(f"early return at {t_contact:.9f} s, FMI 2.0 crossing {crossing:.9f} s")
    assert abs(t_contact - crossing) < 1e-6


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_gait_source_is_the_fmi2_fmus(fmi_type):
    outputs = ["thigh_angle", "thigh_angular_velocity", "hip_acceleration_x"]
    runs = [
        simulate_fmu(path, fmi_type=fmi_type, stop_time=0.344, output_interval=1e-3, output=outputs)
        for path in (fmi2_fmu("GaitSource"), fmi3_fmu("GaitSource"))
    ]
    for name in outputs:
        worst = np.max(np.abs(runs[0][name] - runs[1][name]))
        print(f"GaitSource {fmi_type}: max |{name} FMI 3.0 - FMI 2.0| = {worst:.1e}")
        assert worst == 0.0, name


@pytest.mark.parametrize("interface", ["co-simulation", "model-exchange"])
def test_fmi_sim_runs_the_fmi3_fmu(tmp_path, interface):
    """rust-fmi's fmi-sim (its FMI 3.0 importer) on SwingKnee up to 0.28 s (before
    the first full extension): its Co-Simulation run at 1 ms is the FMI 2.0 FMU's
    under fmpy to 1e-9 rad; its Model Exchange run (explicit Euler, 1e-5 s) within
    the error that solver gives the FMI 2.0 FMU (test_model_exchange.py: 6e-3 deg)."""
    out = tmp_path / "out.csv"
    steps = {"co-simulation": ["--step", "0.001"],
             "model-exchange": ["--step", "1e-5", "--output-interval", "1e-5"]}[interface]
    done = subprocess.run(
        [fmi_sim(), "--model", fmi3_fmu("SwingKnee"), "-o", str(out), "-q", interface,
         "--init-values", "thigh_source=2", *steps, "-n", "0", "-f", "0.28"],
        capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    got = np.genfromtxt(out, delimiter=",", names=True)
    ref = simulate_fmu(
        fmi2_fmu("SwingKnee"), fmi_type="CoSimulation", stop_time=0.28, output_interval=1e-3,
        start_values={"thigh_source": 2}, output=["knee_angle"],
    )
    ref_at = np.interp(got["time"], ref["time"], ref["knee_angle"])
    if interface == "co-simulation":
        assert np.allclose(got["time"], ref["time"], atol=1e-12)
        worst = np.max(np.abs(got["knee_angle"] - ref["knee_angle"]))
        print(f"fmi-sim FMI 3.0 CS: max |knee_angle - FMI 2.0 CS| = {worst:.2e} rad")
        assert worst < 1e-9
    else:
        worst = np.degrees(np.max(np.abs(got["knee_angle"] - ref_at)))
        print(f"fmi-sim FMI 3.0 ME (Euler 1e-5 s): max |knee_angle - FMI 2.0 CS| = {worst:.2e} deg")
        assert len(got) > 20000
        assert worst < 6e-3


@pytest.mark.parametrize("interface", ["co-simulation", "model-exchange"])
def test_fmi_sim_runs_the_fmi3_gait_source(tmp_path, interface):
    """fmi-sim's FMI 3.0 importer on GaitSource, both interfaces: its thigh and
    hip motion at 1 ms is the FMI 2.0 FMU's under fmpy (a function of time: the
    importers' clocks may differ in the last bit, hence 1e-12)."""
    out = tmp_path / "gait.csv"
    done = subprocess.run(
        [fmi_sim(), "--model", fmi3_fmu("GaitSource"), "-o", str(out), "-q", interface,
         "--step", "0.001", "--output-interval", "0.001", "-n", "0", "-f", "0.344"],
        capture_output=True, text=True, timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    got = np.genfromtxt(out, delimiter=",", names=True)
    outputs = ["thigh_angle", "thigh_angular_velocity", "hip_acceleration_y"]
    ref = simulate_fmu(fmi2_fmu("GaitSource"), fmi_type="CoSimulation", stop_time=0.344,
                       output_interval=1e-3, output=outputs)
    assert len(got) == len(ref) == 345
    assert np.allclose(got["time"], ref["time"], atol=1e-12)
    for name in outputs:
        worst = np.max(np.abs(got[name] - ref[name]))
        print(f"fmi-sim FMI 3.0 GaitSource {interface}: max |{name} - FMI 2.0| = {worst:.1e}")
        assert worst < 1e-12, name


def terminals(model):
    """The terminals of `model`'s FMI 3.0 FMU: {name: [(variable, member)]}, after
    validating the file against fmpy's copy of fmi3TerminalsAndIcons.xsd."""
    import zipfile
    from pathlib import Path

    import fmpy
    from lxml import etree

    with zipfile.ZipFile(fmi3_fmu(model)) as z:
        text = z.read("terminalsAndIcons/terminalsAndIcons.xml")
    schema = etree.XMLSchema(etree.parse(str(Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd")))
    root = etree.fromstring(text)
    schema.assertValid(root)
    return {t.get("name"): [(m.get("variableName"), m.get("memberName")) for m in t.iter("TerminalMemberVariable")]
            for t in root.iter("Terminal")}


def test_terminals_connect_the_gait_model_to_the_knee_by_meaning():
    """Both FMUs' thighMotion terminals have the same members, GaitSource's
    outputs and SwingKnee's inputs; SwingKnee's limbLoads are its outputs. Both
    files are valid against the standard's schema."""
    knee, gait = terminals("SwingKnee"), terminals("GaitSource")
    assert set(knee) == {"thighMotion", "limbLoads"} and set(gait) == {"thighMotion"}
    assert [m for _, m in knee["thighMotion"]] == [m for _, m in gait["thighMotion"]]
    causality = lambda model: {v.name: v.causality for v in read_model_description(fmi3_fmu(model)).modelVariables}
    k, g = causality("SwingKnee"), causality("GaitSource")
    assert all(k[v] == "input" for v, _ in knee["thighMotion"])
    assert all(g[v] == "output" for v, _ in gait["thighMotion"])
    assert all(k[v] == "output" for v, _ in knee["limbLoads"])


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_swing_controller_is_the_fmi2_fmus(fmi_type):
    """The phase law on a knee-angle ramp up and down: FMI 3.0 = FMI 2.0."""
    t = np.arange(0, 0.2001, 1e-3)
    angle = 0.75 + 0.3 * np.sin(np.pi * t / 0.1)
    signal = np.array(list(zip(t, angle)), dtype=[("time", float), ("knee_angle", float)])
    start = {"controller": 3, "base_command": 0.05, "flexion_onset": 0.85,
             "flexion_gain": 6.0, "extension_onset": 0.6, "extension_gain": 3.0}
    runs = [
        simulate_fmu(path, fmi_type=fmi_type, start_values=start, input=signal, stop_time=0.2,
                     output_interval=1e-3, output=["damper_command"])
        for path in (fmi2_fmu("SwingController"), fmi3_fmu("SwingController"))
    ]
    assert len(runs[0]) == len(runs[1])
    worst = np.max(np.abs(runs[0]["damper_command"] - runs[1]["damper_command"]))
    print(f"SwingController {fmi_type}: max |FMI 3.0 - FMI 2.0| = {worst:.1e}")
    assert worst == 0.0 and runs[0]["damper_command"].max() == 1.0
