"""GaitSource.fmu drives SwingKnee.fmu: the system structures in systems/ (OSP-IS
for libcosim, SSP 1.0), their schemas, the packaged GaitCoupling.ssp, and the
coupled runs under libcosim, against SwingKnee alone on its built-in Winter thigh
(the coupling error, first order in the communication step h) and against a
hand-written fmpy master (libcosim's transfer, exactly)."""

import functools
import shutil
import zipfile
from pathlib import Path

import fmpy
import libcosimpy
import numpy as np
import pytest
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy._internal import get_last_error_message
from lxml import etree

from fmu_helpers import INPUTS, Slave, winter_run

ROOT = Path(__file__).resolve().parent.parent
SYSTEMS = ROOT / "systems"
OSP_PATH = SYSTEMS / "OspSystemStructure.xml"
SSD_PATH = SYSTEMS / "SystemStructure.ssd"
FMU_DIR = ROOT / "target" / "fmu"
SSP_PATH = FMU_DIR / "GaitCoupling.ssp"
BUILD = "build it with `bash scripts/build-fmu` (from the repository root)"

OSP = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
NS = {
    "osp": OSP,
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "ospa": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

T_END = 0.344  # s, both FMUs' DefaultExperiment
STEPS = (2e-3, 1e-3, 5e-4)  # communication steps of the coupled runs, s
FINE = 2.5e-4  # step of the standalone reference, s (SwingKnee's RK4 substeps are <= 0.5 ms)
KNEE_OBSERVED = ["knee_angle", "shank_angle"]
# Every Real output of GaitSource feeds the SwingKnee input of the same name.
CONNECTED = INPUTS


@pytest.fixture(autouse=True)
def quiet_libcosim():
    """libcosim logs every FMU it loads at info level: warnings and up only."""
    log_output_level(CosimLogLevel.WARNING)


def ns_to_s(ns):
    return np.asarray(ns, dtype=np.int64) * 1e-9


def steps_in(h):
    return int(round(T_END / h))


# --- the system files and their schemas -------------------------------------------


@functools.lru_cache(maxsize=None)
def ssp_schema():
    """The SSP 1.0 schema as fmpy (pinned in requirements.txt) ships it:
    SystemStructureDescription.xsd with SystemStructureCommon.xsd, and
    SystemStructureParameterValues.xsd imported beside it, so that the inline
    ssv:ParameterSet (an xs:any with processContents="lax") is validated too."""
    schema_dir = Path(fmpy.__file__).parent / "ssp" / "schema"
    imports = "".join(
        f'<xs:import namespace="{NS[prefix]}" schemaLocation="{(schema_dir / name).as_uri()}"/>'
        for prefix, name in [
            ("ssd", "SystemStructureDescription.xsd"),
            ("ssv", "SystemStructureParameterValues.xsd"),
        ]
    )
    wrapper = f'<xs:schema xmlns:xs="http://www.w3.org/2001/XMLSchema">{imports}</xs:schema>'
    return etree.XMLSchema(etree.fromstring(wrapper.encode()))


@functools.lru_cache(maxsize=None)
def osp_schema():
    """libcosim's OspSystemStructure.xsd: the schema its OSP loader validates every
    file against, embedded as text in libcosimpy's libcosimc (no package ships it
    as a file for this libcosim)."""
    (lib,) = (Path(libcosimpy.__file__).parent / "libcosimc").glob("*libcosimc*")
    data = lib.read_bytes()
    anchor = data.find(f'targetNamespace="{OSP}"'.encode())
    begin = data.rfind(b"<xs:schema", 0, anchor)
    end = data.find(b"</xs:schema>", anchor)
    assert anchor > 0 and begin >= 0 and end > anchor, f"no OspSystemStructure schema in {lib}"
    return etree.XMLSchema(etree.fromstring(data[begin : end + len(b"</xs:schema>")]))


def schema_errors(schema, tree):
    """The schema's complaints about `tree` (an lxml tree or element), [] if valid."""
    if schema.validate(tree):
        return []
    return [f"line {e.line}: {e.message}" for e in schema.error_log]


def parse(path):
    return etree.parse(str(path))


def typed_child(element):
    """The one element child (not a comment) of `element`: the ssc:Real of a
    Connector, the Integer of an InitialValue, the ssv:Integer of a Parameter."""
    (child,) = element.iterchildren(tag=etree.Element)
    return child


def typed_value(element):
    """(type, value text) of an osp:Integer, ssv:Integer, ... element."""
    return etree.QName(element).localname, element.get("value")


def fmu_names(elements):
    """{name: FMU file name} of OSP Simulators or SSD Components."""
    return {e.get("name"): Path(e.get("source")).name for e in elements}


def osp_system(tree):
    """(simulators {name: FMU file name}, initial values {(simulator, variable):
    (type, value)}, connections [(from, variable, to, variable)], base step s)."""
    root = tree.getroot()
    simulators = root.findall("osp:Simulators/osp:Simulator", NS)
    initial = {}
    for s in simulators:
        for v in s.iterfind("osp:InitialValues/osp:InitialValue", NS):
            initial[(s.get("name"), v.get("variable"))] = typed_value(typed_child(v))
    connections = []
    for c in root.iterfind("osp:Connections/osp:VariableConnection", NS):
        a, b = c.iterfind("osp:Variable", NS)
        connections.append((a.get("simulator"), a.get("name"), b.get("simulator"), b.get("name")))
    step = float(root.findtext("osp:BaseStepSize", namespaces=NS))
    return fmu_names(simulators), initial, connections, step


def ssd_system(tree):
    """The same four things from the SSD (the base step from libcosim's
    FixedStepAlgorithm annotation)."""
    root = tree.getroot()
    components = root.findall("ssd:System/ssd:Elements/ssd:Component", NS)
    initial = {}
    for c in components:
        path = (
            "ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues"
            "/ssv:ParameterSet/ssv:Parameters/ssv:Parameter"
        )
        for p in c.iterfind(path, NS):
            initial[(c.get("name"), p.get("name"))] = typed_value(typed_child(p))
    connections = [
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", NS)
    ]
    (algorithm,) = root.iterfind(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']"
        "/ospa:Algorithm/ospa:FixedStepAlgorithm",
        NS,
    )
    return fmu_names(components), initial, connections, float(algorithm.get("baseStepSize"))


def test_ssd_validates_against_the_ssp_1_0_schema():
    errors = schema_errors(ssp_schema(), parse(SSD_PATH))
    assert errors == [], f"{SSD_PATH} against SSP 1.0:\n" + "\n".join(errors)


def _ssd_bad_kind(root):
    root.find(".//ssd:Connector[@kind='input']", NS).set("kind", "inputs")


def _ssd_bad_parameter_value(root):
    # Inside the inline ssv:ParameterSet: only caught if the SSV schema applies.
    root.find(".//ssv:Integer", NS).set("value", "one")


def _ssd_no_source(root):
    del root.find(".//ssd:Component", NS).attrib["source"]


def _ssd_bad_version(root):
    root.set("version", "2.0")


@pytest.mark.parametrize(
    "break_it", [_ssd_bad_kind, _ssd_bad_parameter_value, _ssd_no_source, _ssd_bad_version]
)
def test_a_broken_ssd_fails_the_schema(break_it):
    tree = parse(SSD_PATH)
    break_it(tree.getroot())
    errors = schema_errors(ssp_schema(), tree)
    print(f"{break_it.__name__}: {errors}")
    assert errors, f"{break_it.__name__}: the SSP schema accepted a broken SSD"


def test_osp_file_validates_against_libcosims_schema():
    errors = schema_errors(osp_schema(), parse(OSP_PATH))
    assert errors == [], f"{OSP_PATH} against libcosim's schema:\n" + "\n".join(errors)


def _osp_bad_integer(root):
    root.find(".//osp:InitialValue/osp:Integer", NS).set("value", "1.5")


def _osp_no_source(root):
    del root.find(".//osp:Simulator", NS).attrib["source"]


def _osp_unknown_element(root):
    etree.SubElement(root.find("osp:Connections", NS), f"{{{OSP}}}Wire")


@pytest.mark.parametrize("break_it", [_osp_bad_integer, _osp_no_source, _osp_unknown_element])
def test_a_broken_osp_file_fails_the_schema_and_libcosim_refuses_it(break_it, tmp_path):
    tree = parse(OSP_PATH)
    break_it(tree.getroot())
    errors = schema_errors(osp_schema(), tree)
    print(f"{break_it.__name__}: {errors}")
    assert errors, f"{break_it.__name__}: the OSP schema accepted a broken file"
    # libcosim validates before it looks for the FMUs, so this holds without them.
    path = tmp_path / "OspSystemStructure.xml"
    tree.write(str(path), xml_declaration=True, encoding="UTF-8")
    log_output_level(CosimLogLevel.FATAL)
    with pytest.raises(AssertionError):
        CosimExecution.from_osp_config_file(str(path))
    assert "Validation of" in get_last_error_message(), get_last_error_message()


def test_osp_and_ssd_describe_the_same_system():
    osp = osp_system(parse(OSP_PATH))
    ssd = ssd_system(parse(SSD_PATH))
    assert osp[0] == ssd[0] == {"gait": "GaitSource.fmu", "knee": "SwingKnee.fmu"}
    assert osp[1] == ssd[1] == {
        ("gait", "source"): ("Integer", "1"),
        ("knee", "thigh_source"): ("Integer", "1"),
        ("knee", "thigh_derivatives"): ("Integer", "1"),
    }
    expected = [("gait", name, "knee", name) for name in CONNECTED]
    assert sorted(osp[2]) == sorted(ssd[2]) == sorted(expected)
    assert osp[3] == ssd[3] == 1e-3
    # The sources resolve where scripts/build-fmu puts the FMUs, and inside the .ssp.
    for s in parse(OSP_PATH).getroot().iterfind("osp:Simulators/osp:Simulator", NS):
        assert (SYSTEMS / s.get("source")).resolve() == FMU_DIR / Path(s.get("source")).name
    for c in parse(SSD_PATH).getroot().iterfind(".//ssd:Component", NS):
        assert c.get("source") == f"resources/{Path(c.get('source')).name}"
        assert c.get("type") == "application/x-fmu-sharedlibrary"


# --- the FMUs ---------------------------------------------------------------------


@pytest.mark.parametrize("component", ["gait", "knee"])
def test_connectors_and_parameters_exist_in_the_fmus(component, request):
    """Every SSD connector and parameter, and every OSP initial value, names a
    variable of the FMU with that causality, type and unit (libcosim ignores an
    SSP parameter it cannot apply with a mere warning)."""
    path = request.getfixturevalue("gait_source_path" if component == "gait" else "fmu_path")
    variables = {v.name: v for v in fmpy.read_model_description(path).modelVariables}
    ssd = parse(SSD_PATH).getroot()
    (element,) = ssd.iterfind(f".//ssd:Component[@name='{component}']", NS)
    for connector in element.iterfind("ssd:Connectors/ssd:Connector", NS):
        name = connector.get("name")
        assert name in variables, f"{component}: no variable {name}"
        v = variables[name]
        typed = typed_child(connector)
        assert v.causality == connector.get("kind"), (name, v.causality)
        assert v.type == etree.QName(typed).localname, (name, v.type)
        if typed.get("unit") is not None:
            assert v.unit == typed.get("unit"), (name, v.unit)
    osp = osp_system(parse(OSP_PATH))
    ssd_initial = ssd_system(parse(SSD_PATH))[1]
    for (sim, name), (kind, _) in {**osp[1], **ssd_initial}.items():
        if sim == component:
            assert variables[name].causality == "parameter", name
            assert variables[name].type == kind, name
    connected = {c[1] if component == "gait" else c[3] for c in osp[2]}
    wanted = "output" if component == "gait" else "input"
    real = {n for n, v in variables.items() if v.causality == wanted and v.type == "Real"}
    # The knee's damper_command is a controller's, not the gait model's: it
    # stays at its start (0), inert while the field's gains are 0 (their start).
    real -= {"damper_command"}
    assert connected == real, f"every Real {wanted} of {component} is connected"


def test_ssp_archive_holds_the_ssd_and_both_fmus(fmu_path, gait_source_path):
    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} does not exist: {BUILD}", pytrace=False)
    with zipfile.ZipFile(SSP_PATH) as z:
        files = sorted(n for n in z.namelist() if not n.endswith("/"))
        assert files == [
            "SystemStructure.ssd",
            "resources/GaitSource.fmu",
            "resources/SwingKnee.fmu",
        ]
        assert z.read("SystemStructure.ssd") == SSD_PATH.read_bytes(), (
            f"the .ssp's SystemStructure.ssd is not {SSD_PATH}: rebuild, {BUILD}"
        )
        errors = schema_errors(ssp_schema(), etree.fromstring(z.read("SystemStructure.ssd")))
        assert errors == [], errors
        for name, packaged in [("GaitSource.fmu", gait_source_path), ("SwingKnee.fmu", fmu_path)]:
            with z.open(f"resources/{name}") as inner, zipfile.ZipFile(inner) as fmu:
                inside = {i.filename: i.CRC for i in fmu.infolist()}
            with zipfile.ZipFile(packaged) as fmu:
                beside = {i.filename: i.CRC for i in fmu.infolist()}
            assert "modelDescription.xml" in inside, name
            assert inside == beside, f"resources/{name} differs from {packaged}: rebuild, {BUILD}"


# --- coupled runs -------------------------------------------------------------------


def osp_copy(directory, step=None, initial=None):
    """OspSystemStructure.xml copied into `directory` with absolute FMU sources,
    BaseStepSize `step` and the InitialValues in `initial` {(simulator,
    variable): value} changed; returns its path."""
    tree = parse(OSP_PATH)
    root = tree.getroot()
    for s in root.iterfind("osp:Simulators/osp:Simulator", NS):
        s.set("source", (SYSTEMS / s.get("source")).resolve().as_uri())
        for v in s.iterfind("osp:InitialValues/osp:InitialValue", NS):
            if (s.get("name"), v.get("variable")) in (initial or {}):
                typed_child(v).set("value", str(initial[(s.get("name"), v.get("variable"))]))
    if step is not None:
        root.find("osp:BaseStepSize", NS).text = repr(step)
    path = Path(directory) / "OspSystemStructure.xml"
    tree.write(str(path), xml_declaration=True, encoding="UTF-8")
    return path


def libcosim_run(execution, h, observed=None):
    """Steps `execution` to T_END on h; returns the times t_1..t_n (s) and the
    observed values {(instance, variable): array at t_1..t_n}, of `observed`
    {instance: [variable]} (default: GaitSource's outputs and KNEE_OBSERVED)."""
    n = steps_in(h)
    observer = CosimObserver.create_time_series()
    assert execution.add_observer(observer=observer)
    observed = observed or {"gait": CONNECTED, "knee": KNEE_OBSERVED}
    refs = {}
    for instance, names in observed.items():
        index = execution.slave_index_from_instance_name(instance)
        assert index is not None, f"libcosim has no instance {instance}"
        vrs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        for name in names:
            refs[(instance, name)] = (index, vrs[name])
            assert observer.start_time_series(
                index, value_reference=vrs[name], variable_type=CosimVariableType.REAL
            )
    assert execution.step(step_count=n), f"libcosim failed to step: {get_last_error_message()}"
    values, times = {}, None
    for key, (index, vr) in refs.items():
        # From step 1: libcosimpy drops samples whose step number is 0 when trimming.
        t, _, v = observer.time_series_real_samples(
            slave_index=index, value_reference=vr, from_step=1, sample_count=n
        )
        assert len(v) == n, f"{key}: {len(v)} samples, expected {n}"
        values[key] = np.array(v)
        times = ns_to_s(t) if times is None else times
    k = np.rint(times / h).astype(int)
    assert list(k) == list(range(1, n + 1)), "libcosim's time grid"
    assert np.all(np.abs(times - k * h) < 1e-12), "libcosim's time grid"
    return times, values


def transfer_derivatives(gait, knee):
    """GaitSource's output derivatives (orders 1 and 2, fmi2GetRealOutputDerivatives)
    into SwingKnee's input derivatives (fmi2SetRealInputDerivatives)."""
    order = [1] * len(CONNECTED) + [2] * len(CONNECTED)
    values = gait.fmu.getRealOutputDerivatives([gait.env.vr[n] for n in CONNECTED] * 2, order)
    knee.fmu.setRealInputDerivatives([knee.env.vr[n] for n in CONNECTED] * 2, order, values)


def fmpy_master(knee_env, gait_env, initial, h, derivatives=False):
    """Both FMUs under a hand-written fixed-step master (fmpy.fmi2.FMU2Slave):
    initial values and the t = 0 transfer in initialization mode, then for each
    step both doStep, the knee outputs read, GaitSource's outputs at t_k+1 copied
    to SwingKnee's inputs for the next step. With `derivatives`, the outputs'
    time derivatives go along (what libcosim does not do). Returns GaitSource's
    outputs at t_0..t_n (n+1, 5) and SwingKnee's KNEE_OBSERVED at t_0..t_n (n+1, 2)."""
    gait, knee = Slave(gait_env, "gait"), Slave(knee_env, "knee")
    try:
        for s in (gait, knee):
            s.instantiate()
            s.fmu.setupExperiment(startTime=0.0)
            s.fmu.enterInitializationMode()
        gait.set({name: int(value) for (sim, name), (_, value) in initial.items() if sim == "gait"})
        knee.set({name: int(value) for (sim, name), (_, value) in initial.items() if sim == "knee"})
        u = gait.get(CONNECTED)
        knee.set(dict(zip(CONNECTED, u)))
        for s in (gait, knee):
            s.fmu.exitInitializationMode()
        if derivatives:  # fmi2GetRealOutputDerivatives is not allowed in initialization mode
            transfer_derivatives(gait, knee)
        gait_rows, knee_rows = [u], [knee.get(KNEE_OBSERVED)]
        for _ in range(steps_in(h)):
            gait.step(h)
            knee.step(h)
            knee_rows.append(knee.get(KNEE_OBSERVED))
            u = gait.get(CONNECTED)
            gait_rows.append(u)
            knee.set(dict(zip(CONNECTED, u)))
            if derivatives:
                transfer_derivatives(gait, knee)
    finally:
        gait.close()
        knee.close()
    return np.array(gait_rows), np.array(knee_rows)


@pytest.fixture(scope="module")
def runs(env, gait_env, fmu_path, gait_source_path, tmp_path_factory):
    """Per communication step h: the libcosim run of the OSP system (the file
    itself at 1 ms, a copy with another BaseStepSize otherwise) and the fmpy
    master's run."""
    initial = osp_system(parse(OSP_PATH))[1]
    out = {}
    for h in STEPS:
        if h == 1e-3:
            path = OSP_PATH
        else:
            path = osp_copy(tmp_path_factory.mktemp("osp"), step=h)
        execution = CosimExecution.from_osp_config_file(str(path))
        times, values = libcosim_run(execution, h)
        gait, knee = fmpy_master(env, gait_env, initial, h)
        out[h] = {"times": times, "libcosim": values, "gait": gait, "knee": knee}
    return out


@pytest.fixture(scope="module")
def standalone(env):
    """SwingKnee alone on its built-in Winter thigh (thigh_source = 2), every
    FINE s: knee_angle at t_1, t_2, ..."""
    return winter_run(env, n=steps_in(FINE), h=FINE, name="standalone")[:, 0]


def test_libcosim_transfers_exactly_like_a_hand_written_master(runs):
    for h, r in runs.items():
        for i, name in enumerate(CONNECTED):
            d = np.abs(r["libcosim"][("gait", name)] - r["gait"][1:, i]).max()
            assert d <= 1e-12, f"h = {h}: gait.{name} differs by {d:.3e}"
        for i, name in enumerate(KNEE_OBSERVED):
            d = np.abs(r["libcosim"][("knee", name)] - r["knee"][1:, i]).max()
            print(f"h = {h * 1e3:g} ms: max |libcosim - fmpy master| {name} = {d:.3e} rad")
            assert d <= 1e-12, f"h = {h}: knee.{name} differs by {d:.3e} rad"


def test_gait_source_gives_the_models_winter_thigh(runs, reference):
    """GaitSource's source 1 at t_0..t_n is the model's Winter spline, the thigh
    SwingKnee's built-in source 2 uses (else the comparison below means nothing)."""
    h = 1e-3
    ref = reference("mr", "physical", "winter", T_END, h, with_inputs=True)
    gait = runs[h]["gait"]
    assert len(ref) == len(gait), (len(ref), len(gait))
    for i, name in enumerate(CONNECTED):
        np.testing.assert_allclose(gait[:, i], ref[name], rtol=1e-12, atol=1e-12, err_msg=name)


def leg_parameters(env):
    return {name: float(env.variables[name].start) for name in ("m2", "a2", "l1", "I2")}


def predictions(h, gait, shank, leg):
    """The knee error expected from sampling the gait every h, from the gait
    itself (`gait` at t_0..t_n, columns CONNECTED) and the shank angle.

    With thigh_derivatives = 1 and no input derivatives, SwingKnee extrapolates
    the thigh within a step as a Taylor series about t_k with the acceleration
    (and the hip accelerations) held: the angle and velocity are off by O(h^2),
    the accelerations lag by h/2 on average. The shank equation
    I_K phi'' = -m2 a2 [(g + a_Ky) sin phi + a_Kx cos phi] - Q, I_K = I2 + m2 a2^2,
    a_K = hip acceleration + l1 (theta'' (cos, sin) theta + theta'^2 (-sin, cos) theta),
    linearized in these lags and without the shank's own feedback, gives
    delta phi'' = (h/2) (m2 a2 / I_K)
                  [l1 cos(theta - phi) theta''' + x_h''' cos phi + y_h''' sin phi],
    integrated twice from 0 (the knee error is -delta phi).

    Returns (bound, linear): `bound` = k (h/2) max|theta'(t) - theta'(0) - theta''(0) t|,
    k = m2 a2 l1 / I_K (the thigh term with cos = 1, no hip terms); `linear` = max
    |delta phi| of the full linearization above."""
    t = np.arange(len(gait)) * h
    theta, omega, alpha, ax, ay = gait.T
    i_k = leg["I2"] + leg["m2"] * leg["a2"] ** 2
    k = leg["m2"] * leg["a2"] * leg["l1"] / i_k
    bound = k * h / 2 * np.abs(omega - omega[0] - alpha[0] * t).max()

    def cumulative(y):
        return np.concatenate([[0.0], np.cumsum((y[1:] + y[:-1]) * h / 2)])

    forcing = (leg["m2"] * leg["a2"] / i_k) * (
        leg["l1"] * np.cos(theta - shank) * np.gradient(alpha, h)
        + np.cos(shank) * np.gradient(ax, h)
        + np.sin(shank) * np.gradient(ay, h)
    )
    linear = h / 2 * np.abs(cumulative(cumulative(forcing))).max()
    return bound, linear


def test_coupling_error_is_first_order_in_the_step_as_predicted(runs, standalone, env):
    leg = leg_parameters(env)
    errors = {}
    print(
        f"\n{'h (ms)':>7} {'max |knee - standalone| (rad)':>30} {'at t (s)':>9} "
        f"{'bound k(h/2)max|dw| (rad)':>26} {'linearized (rad)':>17} {'measured/linearized':>20}"
    )
    for h, r in sorted(runs.items(), reverse=True):
        m = int(round(h / FINE))
        knee = r["libcosim"][("knee", "knee_angle")]
        difference = np.abs(knee - standalone[m - 1 :: m][: len(knee)])
        errors[h] = difference.max()
        bound, linear = predictions(h, r["gait"], r["knee"][:, 1], leg)
        t_max = r["times"][np.argmax(difference)]
        print(
            f"{h * 1e3:7g} {errors[h]:30.4e} {t_max:9.3f} {bound:26.4e} {linear:17.4e} "
            f"{errors[h] / linear:20.3f}"
        )
        assert errors[h] <= 1.5 * bound, f"h = {h}: {errors[h]:.3e} rad > 1.5 x bound {bound:.3e}"
        assert 0.67 <= errors[h] / linear <= 1.5, (
            f"h = {h}: measured {errors[h]:.3e} rad, linearized prediction {linear:.3e} rad"
        )
    ordered = sorted(errors)
    for small, large in zip(ordered, ordered[1:]):
        ratio = errors[large] / errors[small]
        print(f"error({large * 1e3:g} ms) / error({small * 1e3:g} ms) = {ratio:.4f}")
        assert 1.6 <= ratio <= 2.4, f"not first order: error({large})/error({small}) = {ratio:.3f}"


def test_passing_gait_sources_output_derivatives_shrinks_the_coupling_error(
    runs, standalone, env, gait_env
):
    """A master that passes GaitSource's exact output derivatives on as SwingKnee's
    input derivatives removes the held-acceleration lag: what remains comes from
    the derivatives held over a step (the spline's third derivative jumps at the
    knots). libcosim cannot do this; fmpy's low-level API can."""
    initial = osp_system(parse(OSP_PATH))[1]
    print(f"\n{'h (ms)':>7} {'values only (rad)':>18} {'with derivatives (rad)':>23} {'ratio':>7}")
    for h in STEPS:
        m = int(round(h / FINE))
        _, knee = fmpy_master(env, gait_env, initial, h, derivatives=True)
        reference = standalone[m - 1 :: m][: len(knee) - 1]
        with_derivatives = np.abs(knee[1:, 0] - reference).max()
        values_only = np.abs(runs[h]["knee"][1:, 0] - reference).max()
        print(f"{h * 1e3:7g} {values_only:18.4e} {with_derivatives:23.4e} "
              f"{values_only / with_derivatives:7.1f}")
        assert with_derivatives < 0.2 * values_only, (h, with_derivatives, values_only)


def test_initial_values_reach_the_fmus(runs, env, tmp_path):
    """With thigh_source = 2 in a copy of each system file, the knee runs on its
    built-in Winter thigh: SwingKnee alone on the same step, not the coupled run.
    (The files' values equal the FMUs' start values, so this is how to see that
    libcosim applies them.)"""
    h = 1e-3
    expected = winter_run(env, n=steps_in(h), h=h, name="alone")[:, 0]
    coupled = runs[h]["libcosim"][("knee", "knee_angle")]
    osp = osp_copy(tmp_path, initial={("knee", "thigh_source"): 2})
    tree = parse(SSD_PATH)
    tree.getroot().find(".//ssv:Parameter[@name='thigh_source']/ssv:Integer", NS).set("value", "2")
    ssd_dir = tmp_path / "ssp"
    (ssd_dir / "resources").mkdir(parents=True)
    tree.write(str(ssd_dir / "SystemStructure.ssd"), xml_declaration=True, encoding="UTF-8")
    for name in ("GaitSource.fmu", "SwingKnee.fmu"):
        shutil.copy(FMU_DIR / name, ssd_dir / "resources" / name)
    for label, execution in [
        ("OSP", lambda: CosimExecution.from_osp_config_file(str(osp))),
        ("SSP", lambda: CosimExecution.from_ssp_file(str(ssd_dir / "SystemStructure.ssd"))),
    ]:
        _, values = libcosim_run(execution(), h)
        knee = values[("knee", "knee_angle")]
        worst = np.abs(knee - expected).max()
        print(f"{label} with thigh_source = 2: max |knee - SwingKnee alone| = {worst:.3e} rad")
        assert worst < 1e-9, label
        assert np.abs(knee - coupled).max() > 1e-4, label


def test_ssp_runs_like_the_osp_system(runs, fmu_path, gait_source_path):
    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} does not exist: {BUILD}", pytrace=False)
    # The default step comes from the SSD's FixedStepAlgorithm annotation.
    for h, step_size in [(1e-3, None), (5e-4, 500_000)]:
        kwargs = {} if step_size is None else {"step_size": step_size}
        execution = CosimExecution.from_ssp_file(str(SSP_PATH), **kwargs)
        _, values = libcosim_run(execution, h)
        for key, osp_values in runs[h]["libcosim"].items():
            d = np.abs(values[key] - osp_values).max()
            assert d <= 1e-12, f"h = {h}: {key} SSP - OSP = {d:.3e}"
        print(f"h = {h * 1e3:g} ms: GaitCoupling.ssp runs like OspSystemStructure.xml")
