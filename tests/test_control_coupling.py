"""GaitSource, SwingKnee and SwingController: the controlled knee's system
structures in systems/control/ (OSP-IS for libcosim, SSP 1.0), the packaged
ControlledCoupling.ssp, and its runs under libcosim, an SSD-driven fmpy master
and fmpy's own `simulate_ssp`. The controller closes a loop through the knee
(knee_angle in, damper_command out); neither FMU's output depends on its input
at the same instant, so there is no algebraic loop and the masters agree."""

import io
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from libcosimpy.CosimExecution import CosimExecution

from ssp_master import ssd_master
from test_coupling import (
    CONNECTED, NS, T_END, libcosim_run, osp_schema, osp_system, parse, schema_errors,
    ssd_system, ssp_schema, steps_in, typed_child,
)
from test_coupling import quiet_libcosim  # noqa: F401 (an autouse fixture)

ROOT = Path(__file__).resolve().parent.parent
SYSTEM = ROOT / "systems" / "control"
OSP_PATH = SYSTEM / "OspSystemStructure.xml"
SSD_PATH = SYSTEM / "SystemStructure.ssd"
FMU_DIR = ROOT / "target" / "fmu"
SSP_PATH = FMU_DIR / "ControlledCoupling.ssp"
BUILD = "build it with `bash scripts/build-fmu` (from the repository root)"
FMUS = {"gait": "GaitSource.fmu", "knee": "SwingKnee.fmu", "controller": "SwingController.fmu"}
H = 1e-3  # s: the SSD's step, the controller's sample period
OBSERVED = {"knee": ["knee_angle", "shank_angle", "field_level"], "controller": ["damper_command"]}
OBSERVE = [(c, name) for c, names in OBSERVED.items() for name in names]
LOOP = [("knee", "knee_angle", "controller", "knee_angle"), ("controller", "damper_command", "knee", "damper_command")]


def package():
    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} does not exist: {BUILD}", pytrace=False)
    return SSP_PATH


def as_rows(values):
    """libcosim's {(instance, variable): array} as rows in the order of OBSERVE."""
    return np.column_stack([values[key] for key in OBSERVE])


def test_both_files_validate_and_describe_the_same_system():
    for schema, path in [(ssp_schema(), SSD_PATH), (osp_schema(), OSP_PATH)]:
        errors = schema_errors(schema, parse(path))
        assert errors == [], f"{path}:\n" + "\n".join(errors)
    osp, ssd = osp_system(parse(OSP_PATH)), ssd_system(parse(SSD_PATH))
    assert osp[0] == ssd[0] == FMUS
    assert osp[1] == ssd[1]
    assert osp[1][("controller", "controller")] == ("Integer", "3"), "the phase law"
    expected = [("gait", name, "knee", name) for name in CONNECTED] + LOOP
    assert sorted(osp[2]) == sorted(ssd[2]) == sorted(expected)
    assert osp[3] == ssd[3] == H
    for s in parse(OSP_PATH).getroot().iterfind("osp:Simulators/osp:Simulator", NS):
        assert (SYSTEM / s.get("source")).resolve() == FMU_DIR / Path(s.get("source")).name


@pytest.mark.parametrize("component", list(FMUS))
def test_connectors_and_parameters_exist_in_the_fmus(component):
    variables = {v.name: v for v in fmpy.read_model_description(str(FMU_DIR / FMUS[component])).modelVariables}
    (element,) = parse(SSD_PATH).getroot().iterfind(f".//ssd:Component[@name='{component}']", NS)
    for connector in element.iterfind("ssd:Connectors/ssd:Connector", NS):
        v = variables[connector.get("name")]
        typed = typed_child(connector)
        assert v.causality == connector.get("kind"), v.name
        assert v.type == typed.tag.split("}")[1], v.name
        assert typed.get("unit") in (None, v.unit), v.name
    for (sim, name), (kind, _) in osp_system(parse(OSP_PATH))[1].items():
        if sim == component:
            assert variables[name].causality == "parameter" and variables[name].type == kind, name


def test_the_package_holds_the_ssd_and_the_three_fmus():
    with zipfile.ZipFile(package()) as z:
        assert sorted(n for n in z.namelist() if not n.endswith("/")) == sorted(
            ["SystemStructure.ssd"] + [f"resources/{f}" for f in FMUS.values()]
        )
        assert z.read("SystemStructure.ssd") == SSD_PATH.read_bytes(), f"rebuild: {BUILD}"
        for name in FMUS.values():
            assert z.read(f"resources/{name}") == (FMU_DIR / name).read_bytes(), f"{name}: rebuild, {BUILD}"


@pytest.fixture(scope="module")
def libcosim():
    """libcosim's run of the OSP system and of the package: rows of OBSERVE at t_1..t_n."""
    _, osp = libcosim_run(CosimExecution.from_osp_config_file(str(OSP_PATH)), H, OBSERVED)
    _, ssp = libcosim_run(CosimExecution.from_ssp_file(str(package())), H, OBSERVED)
    return as_rows(osp), as_rows(ssp)


def test_libcosim_runs_the_osp_system_and_the_package_alike(libcosim):
    osp, ssp = libcosim
    assert np.abs(osp - ssp).max() == 0.0
    knee, command = osp[:, 0], osp[:, 3]
    # A controlled swing: the command moves over its whole range, and the
    # knee flexes and comes back.
    print(f"command {command.min():.3f} to {command.max():.3f}; peak flexion {np.degrees(knee.max()):.2f} deg")
    assert command.min() <= 0.06 and command.max() == 1.0
    assert 0.9 < knee.max() < 1.2 and abs(knee[-1]) < 0.15


def test_an_ssd_driven_fmpy_master_runs_like_libcosim(libcosim, tmp_path):
    fmpy_rows = ssd_master(package(), H, steps_in(H), OBSERVE, tmp_path)
    d = np.abs(fmpy_rows - libcosim[0]).max(axis=0)
    print(dict(zip(OBSERVE, d)))
    assert d.max() <= 1e-12


def test_the_loop_is_one_sample_late(libcosim):
    """The knee takes at t_k the command the controller put out at t_k (its
    field follows), computed from the knee angle at t_(k-1)."""
    rows = libcosim[0]
    level, command = rows[:, 2], rows[:, 3]
    tau = 0.01  # field_time_constant's start value, s
    # The field level after the step from t_k under the command read at t_k.
    expected = command[:-1] + (level[:-1] - command[:-1]) * np.exp(-H / tau)
    assert np.abs(level[1:] - expected).max() < 1e-12


def test_fmpys_simulate_ssp_starts_its_connections_at_zero(libcosim):
    """fmpy's `simulate_ssp` (0.3.32) sets no connection in initialization mode
    (and applies the SSD's parameters only when they are passed as
    `parameter_set`): every input starts at 0 for the first step. The knee
    then steps on thigh_angle 0, so its knee_angle at t_1 is 0.12 rad off, and
    the controller's first sample is knee_angle 0. From those two samples the
    phase law sees the knee flex at 880 rad/s and then fall, takes the fall
    for the start of extension (its latch), and damps for extension while the
    knee still flexes: a different swing. Under this master a loop needs its
    initial values set by hand; libcosim and the SSD-driven master above
    transfer them."""
    ssd = read_ssd(str(package()))

    class ParameterSet:
        parameters = []

    for component in ssd.system.elements:
        for binding in component.parameterBindings:
            for values in binding.parameterValues:
                for p in values.parameters:
                    p.name = f"{component.name}.{p.name}"
                    ParameterSet.parameters.append(p)
    r = simulate_ssp(str(package()), stop_time=0.344, step_size=H, parameter_set=ParameterSet)
    # Row k holds the values after the step from t_k.
    knee, command = r["knee.knee_angle"][: steps_in(H)], r["controller.damper_command"][: steps_in(H)]
    cosim = libcosim[0]
    first = abs(knee[0] - cosim[0, 0])
    worst = np.abs(knee - cosim[:, 0]).max()
    print(f"simulate_ssp - libcosim: knee_angle at t_1 {first:.3e} rad, worst {worst:.3e} rad")
    assert first > 0.1, "the first step runs on thigh_angle 0"
    assert command[0] == 0.05, "the first sample is knee_angle 0: the base command"
    # The second sample flexes past the onset; the third is lower: latched.
    assert command[1] > 0.9 and np.all(command[2:60] == 0.05), command[:6]
    assert cosim[2:60, 3].min() > 0.3, "libcosim's controller damps the flexion"
    assert worst > 0.1


def test_the_controller_acts_on_the_swing(tmp_path):
    """The same system with the passive law at the phase law's base command:
    the phase law's flexion damping lowers the peak flexion, its extension
    damping slows the shank at full extension."""
    tree = parse(SSD_PATH)
    root = tree.getroot()
    root.find(".//ssd:Component[@name='controller']//ssv:Parameter[@name='controller']/ssv:Integer", NS).set("value", "1")
    base = root.find(".//ssv:Parameter[@name='base_command']", NS)
    base.set("name", "passive_command")
    (root.find(".//ssd:Component[@name='controller']/ssd:Connectors/ssd:Connector[@name='base_command']", NS)
     .set("name", "passive_command"))
    folder = tmp_path / "passive"
    (folder / "resources").mkdir(parents=True)
    tree.write(str(folder / "SystemStructure.ssd"), xml_declaration=True, encoding="UTF-8")
    for name in FMUS.values():
        shutil.copy(FMU_DIR / name, folder / "resources" / name)
    observed = {"knee": ["knee_angle", "shank_angular_velocity"], "controller": ["damper_command"]}
    runs = {}
    for label, execution in [
        ("phase", CosimExecution.from_ssp_file(str(package()))),
        ("passive", CosimExecution.from_ssp_file(str(folder / "SystemStructure.ssd"))),
    ]:
        _, values = libcosim_run(execution, H, observed)
        runs[label] = values
    assert np.all(runs["passive"][("controller", "damper_command")] == 0.05)

    def extension(v):
        knee, shank = v[("knee", "knee_angle")], v[("knee", "shank_angular_velocity")]
        i = np.argmax(knee)
        j = i + np.argmax(knee[i:] <= 0.0)
        return np.degrees(knee[i]), abs(shank[j - 1])

    (peak_phase, impact_phase), (peak_passive, impact_passive) = extension(runs["phase"]), extension(runs["passive"])
    print(f"peak flexion {peak_passive:.2f} -> {peak_phase:.2f} deg; shank at extension {impact_passive:.2f} -> {impact_phase:.2f} rad/s")
    assert peak_phase < peak_passive - 1.0
    assert impact_phase < impact_passive - 0.5


def test_on_the_knees_own_thigh_the_system_is_the_models_closed_loop(tmp_path):
    """With knee.thigh_source = 2 (SwingKnee's built-in Winter thigh; GaitSource's
    outputs then drive nothing) the system under libcosim is the model's closed
    loop (`--controlled` of the model's trajectory example), which the driver's
    in-process coupling of the two FMUs equals to the last bit
    (driver/tests/cli/controlled.rs): libcosim, the model and the driver give
    one swing. With GaitSource's thigh the difference is the coupling error of
    the thigh's transfer (section "The coupling error" of systems/README.md)."""
    import subprocess
    import io

    tree = parse(SSD_PATH)
    root = tree.getroot()
    root.find(".//ssd:Component[@name='knee']//ssv:Parameter[@name='thigh_source']/ssv:Integer", NS).set("value", "2")
    folder = tmp_path / "own-thigh"
    (folder / "resources").mkdir(parents=True)
    tree.write(str(folder / "SystemStructure.ssd"), xml_declaration=True, encoding="UTF-8")
    for name in FMUS.values():
        shutil.copy(FMU_DIR / name, folder / "resources" / name)
    _, own = libcosim_run(CosimExecution.from_ssp_file(str(folder / "SystemStructure.ssd")), H,
                          {"knee": ["knee_angle"]})
    value = lambda component, name: float(
        root.find(f".//ssd:Component[@name='{component}']//ssv:Parameter[@name='{name}']/ssv:Real", NS).get("value"))
    numbers = [value("knee", n) for n in ("c_o", "f_c", "f_o", "field_c_o")] + [
        value("controller", n)
        for n in ("base_command", "flexion_onset", "flexion_gain", "extension_onset", "extension_gain")
    ]
    command = ["cargo", "run", "--release", "-q", "-p", "swingknee-model", "--example", "trajectory", "--",
               "mr", "physical", "winter", "0.344", "0.001",
               "--controlled=" + ",".join(repr(x) for x in numbers)]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    model = np.genfromtxt(io.StringIO(done.stdout), delimiter=",", names=True)
    n = steps_in(H)
    worst = np.abs(own[("knee", "knee_angle")] - model["knee_angle"][1 : n + 1]).max()
    _, coupled = libcosim_run(CosimExecution.from_ssp_file(str(package())), H, {"knee": ["knee_angle"]})
    thigh_error = np.abs(coupled[("knee", "knee_angle")] - model["knee_angle"][1 : n + 1]).max()
    print(f"libcosim on the knee's own thigh - the model's closed loop: {worst:.1e} rad; "
          f"with GaitSource's thigh: {thigh_error:.2e} rad")
    assert worst <= 1e-12
    assert 1e-4 < thigh_error < 2e-2


def test_the_driver_couples_the_three_fmus_as_libcosim_does(libcosim):
    """The driver's in-process coupling of the three FMUs (through the `fmi`
    crate: `FmuInstance::run_system`, run by `driver/examples/system.rs` with
    the system files' parameters) is libcosim's run of the OSP system."""
    proc = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "swingknee-driver", "--example", "system", "--",
         str(FMU_DIR), str(T_END)],
        cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    rows = np.loadtxt(io.StringIO(proc.stdout), delimiter=",", skiprows=1)
    cosim = libcosim[0]
    assert rows.shape == (cosim.shape[0], 3)
    assert np.abs(rows[:, 0] - H * np.arange(1, cosim.shape[0] + 1)).max() < 1e-12
    d = np.abs(rows[:, 1:] - cosim[:, :2]).max(axis=0)
    print(f"driver - libcosim: knee_angle {d[0]:.2e} rad, shank_angle {d[1]:.2e} rad")
    assert d.max() <= 1e-12
