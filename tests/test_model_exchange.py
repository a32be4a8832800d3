"""SwingKnee.fmu and GaitSource.fmu as FMI 2.0 Model Exchange FMUs under
importers that integrate them with their own solvers: fmpy's CVode and its
forward Euler, rust-fmi's fmi-sim (forward Euler), and an RK4 importer written
here that couples the two FMUs as one ME system. The knee angle must agree with
the Co-Simulation FMU (itself bit-identical to the model, test_simulation.py)
within 0.01 deg before the first full extension, and the study's metrics within
the precision docs/study.md prints them at."""

import subprocess
from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from test_fmi_sim import fmi_sim

THIGH = ["thigh_angle", "thigh_angular_velocity", "thigh_angular_acceleration",
         "hip_acceleration_x", "hip_acceleration_y"]

# The paper's Table 2 dampers (the FMU's start values) and the study's fitted
# optima (docs/study.md: MR under Table 1's bounds, hydraulic with bounds that
# do not bind), all on Winter's thigh (thigh_source = 2).
CASES = {
    "paper MR": {"damper": 1},
    "paper hydraulic": {"damper": 2},
    "fitted MR": {"damper": 1, "c_o": 923.421615, "f_c": 0.0, "f_o": -97.043362},
    "fitted hydraulic": {"damper": 2, "K": 4630.532079, "l_o": 0.187992, "C": 773.162328},
    # The Spencer damper (four continuous states): the FMU's defaults (Table
    # 2's forces), and with a 40 N yield, whose hysteresis is stiff (CVode's
    # BDF copes).
    "Spencer": {"damper": 3},
    "Spencer, 40 N yield": {"damper": 3, "spencer_alpha": 6673.170203704363},
}
STOP = 0.344  # s, the default experiment's stop time (Winter's heel contact)


def cs_run(fmu_path, start, interval=1e-4):
    """Co-Simulation as the reference: its adaptive integrator at tolerance 1e-10
    (within about 1e-7 deg of the exact swing), unless `start` says otherwise."""
    start = {"tolerance": 1e-10, **start}
    return simulate_fmu(fmu_path, fmi_type="CoSimulation", start_values=start, stop_time=STOP,
                        output_interval=interval,
                        output=["knee_angle", "shank_angular_velocity", "stop_force"])


def metrics(t, knee, shank_velocity):
    """Peak flexion (deg), swing duration (s: toe-off to the knee's first return to
    0, interpolated linearly between samples) and the shank's velocity there (rad/s),
    as model/src/metrics.rs defines them. The velocity is extrapolated linearly from
    the two samples before contact: from contact on the pad's damping decelerates
    the shank at once, so a sample after it would bias an interpolation."""
    k = int(np.argmax(knee <= 0.0))
    if k == 0:  # no full extension within the run (the paper's hydraulic damper)
        return np.degrees(knee.max()), None, None
    f = knee[k - 1] / (knee[k - 1] - knee[k])
    crossing = t[k - 1] + f * (t[k] - t[k - 1])
    slope = (shank_velocity[k - 1] - shank_velocity[k - 2]) / (t[k - 1] - t[k - 2])
    impact = shank_velocity[k - 1] + slope * (crossing - t[k - 1])
    return np.degrees(knee[:k].max()), crossing, impact


def before_extension(cs, t, knee):
    """The largest |knee_angle - CS| (deg) at CS's sample times before the first
    full extension, the ME result interpolated linearly."""
    end = int(np.argmax(cs["knee_angle"] <= 0.0)) or len(cs)
    end = min(end, int(np.searchsorted(cs["time"], t[-1], side="right")))
    ours = np.interp(cs["time"][:end], t, knee)
    return np.degrees(np.max(np.abs(ours - cs["knee_angle"][:end])))


def assert_metrics_agree(name, cs, me):
    # docs/study.md prints max flexion to 0.01 deg, the duration to 1 ms and the
    # impact velocity to 0.001 rad/s: agreement within half of each.
    ours, theirs = metrics(*me), metrics(cs["time"], cs["knee_angle"], cs["shank_angular_velocity"])
    print(f"{name}: ME {ours}, CS {theirs}")
    for got, want, half in zip(ours, theirs, [0.005, 0.0005, 0.0005]):
        assert (got is None) == (want is None), f"{name}: {ours} vs {theirs}"
        assert got is None or abs(got - want) < half, f"{name}: {ours} vs {theirs}"


@pytest.mark.parametrize("path", ["fmu_path", "gait_source_path"])
def test_both_interfaces_validate(path, request):
    fmu = request.getfixturevalue(path)
    assert validate_fmu(fmu) == []
    md = read_model_description(fmu)
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier


@pytest.mark.parametrize("case", CASES)
def test_cvode_agrees_with_co_simulation(fmu_path, case):
    start = {"thigh_source": 2, **CASES[case]}
    cs = cs_run(fmu_path, start)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", start_values=start,
                      stop_time=STOP, relative_tolerance=1e-9, output_interval=1e-4,
                      record_events=True,
                      output=["knee_angle", "shank_angular_velocity", "stop_force"])
    worst = before_extension(cs, me["time"], me["knee_angle"])
    print(f"CVode (rtol 1e-9), {case}: max |knee_angle - CS| before full extension = {worst:.2e} deg")
    # 0.01 deg is what the issue asks; CVode at 1e-9 gets within 1.2e-5 (the
    # documentation's table: the Spencer damper's two states, constant for
    # the other dampers, dilute CVode's error norm), asserted with a margin.
    assert worst < 3e-5
    assert_metrics_agree(case, cs, (me["time"], me["knee_angle"], me["shank_angular_velocity"]))


@pytest.mark.parametrize("case", ["paper MR", "fitted hydraulic"])
def test_forward_euler_converges_to_co_simulation(fmu_path, case):
    """fmpy's Euler takes one step per output interval: at 1e-5 s it is within
    0.01 deg, and halving the step halves the error (first order)."""
    start = {"thigh_source": 2, **CASES[case]}
    cs = cs_run(fmu_path, start, 1e-3)
    errors = []
    for h in [2e-5, 1e-5]:
        me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", step_size=h,
                          output_interval=h, start_values=start, stop_time=STOP,
                          output=["knee_angle"])
        errors.append(before_extension(cs, me["time"], me["knee_angle"]))
    print(f"Euler, {case}: max |knee_angle - CS| = {errors[0]:.2e} deg at 2e-5 s, "
          f"{errors[1]:.2e} deg at 1e-5 s")
    assert errors[1] < 6e-3
    assert 1.7 < errors[0] / errors[1] < 2.3


def test_fmi_sim_model_exchange_agrees_with_co_simulation(fmu_path, tmp_path):
    out = tmp_path / "me.csv"
    done = subprocess.run(
        [fmi_sim(), "--model", fmu_path, "-o", str(out), "-q", "model-exchange",
         "--init-values", "thigh_source=2", "--step", "1e-5", "--output-interval", "1e-5",
         "-n", "0"],
        capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    got = np.genfromtxt(out, delimiter=",", names=True)
    cs = cs_run(fmu_path, {"thigh_source": 2}, 1e-3)
    worst = before_extension(cs, got["time"], got["knee_angle"])
    # (fmi-sim's ME steps at the output interval: without it, the default
    # experiment's 1 ms.)
    print(f"fmi-sim model-exchange (Euler, 1e-5 s): max |knee_angle - CS| = {worst:.2e} deg")
    assert worst < 6e-3


def test_gait_source_as_model_exchange_gives_its_co_simulation_motion(gait_source_path):
    cs = simulate_fmu(gait_source_path, fmi_type="CoSimulation", output=THIGH, output_interval=1e-3)
    me = simulate_fmu(gait_source_path, fmi_type="ModelExchange", output=THIGH, output_interval=1e-3)
    assert len(me) == len(cs)
    for name in THIGH:
        assert np.array_equal(me[name], cs[name]), name


class Model:
    """An FMU instantiated for Model Exchange through fmpy's low-level API."""

    def __init__(self, path, name, start):
        md = read_model_description(path)
        from fmpy import extract
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(path),
                             modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        for k, v in start.items():
            setter = self.fmu.setInteger if isinstance(v, int) else self.fmu.setReal
            setter([self.vr[k]], [v])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        info = self.fmu.newDiscreteStates()
        assert not info[0]
        self.fmu.enterContinuousTimeMode()

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def vector(self, function, n, values=None):
        """Calls an ME function of a double vector of length `n` (filled from
        `values` first, if given) and returns the vector."""
        x = np.zeros(n) if values is None else np.array(values, dtype=float)
        function(x.ctypes.data_as(POINTER(c_double)), n)
        return x


def rk4_swing(knee, gait=None, h=5e-4):
    """RK4 over the ME FMU `knee` until its event indicator (the knee angle) first
    changes sign; with `gait`, the thigh inputs are GaitSource's outputs at each
    stage's time (the coupled system as one ME system). Returns the knee angle at
    the start and after each step."""
    def f(t, x):
        if gait is not None:
            gait.fmu.setTime(t)
            knee.fmu.setReal([knee.vr[n] for n in THIGH], gait.get(THIGH))
        knee.fmu.setTime(t)
        knee.vector(knee.fmu.setContinuousStates, nx, x)
        return knee.vector(knee.fmu.getDerivatives, nx)

    nx = knee.md.numberOfContinuousStates
    x = knee.vector(knee.fmu.getContinuousStates, nx)
    f(0.0, x)  # the inputs at the start
    angles = [knee.vector(knee.fmu.getEventIndicators, 1)[0]]
    for k in range(int(round(STOP / h))):
        t = k * h
        k1 = f(t, x)
        k2 = f(t + h / 2, x + h / 2 * k1)
        k3 = f(t + h / 2, x + h / 2 * k2)
        k4 = f(t + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        f(t + h, x)
        knee.fmu.completedIntegratorStep()
        z = knee.vector(knee.fmu.getEventIndicators, 1)[0]
        if z <= 0.0:
            break
        angles.append(z)
    return np.array(angles)


def test_thigh_inputs_from_gait_source_agree_with_the_built_in_source(fmu_path, gait_source_path):
    """The coupled system as Model Exchange: SwingKnee with thigh_source = 1 and its
    inputs from GaitSource at every stage time agrees with SwingKnee's built-in
    Winter source integrated the same way (the same splines, so to rounding), and
    both with Co-Simulation."""
    coupled = rk4_swing(Model(fmu_path, "knee", {"thigh_source": 1}),
                        Model(gait_source_path, "gait", {}))
    builtin = rk4_swing(Model(fmu_path, "builtin", {"thigh_source": 2}))
    n = min(len(coupled), len(builtin))
    assert n > 500 and abs(len(coupled) - len(builtin)) <= 1
    worst = np.max(np.abs(coupled[:n] - builtin[:n]))
    print(f"ME coupled with GaitSource vs built-in source: max |knee_angle difference| = {worst:.2e} rad")
    assert worst < 1e-12
    # Co-Simulation's fixed RK4 at 0.5 ms: the same grid as the importer's.
    cs = cs_run(fmu_path, {"thigh_source": 2, "integrator": 2}, 1e-3)
    t = 5e-4 * np.arange(n)
    assert before_extension(cs, t, coupled[:n]) < 1e-9


def test_a_knee_resting_on_the_stop_under_cvode(fmu_path):
    """Thigh held 0.3 rad behind the vertical, the knee let go at 0.3 rad of
    flexion: it swings into the stop and stays there. CVode locates the contact
    and the bounces, the events end, and the knee rests inside the pad."""
    start = {"thigh_angle": -0.3, "shank_angle_start": -0.6, "shank_angular_velocity_start": 0.0}
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", start_values=start,
                      stop_time=3.0, output_interval=1e-2, record_events=True,
                      output=["knee_angle", "shank_angular_velocity", "stop_force"])
    t = me["time"]
    events = t[1:][np.diff(t) == 0.0]
    print(f"resting on the stop: {len(events)} events, the last at t = {events.max():.4f} s")
    assert 1 <= len(events) < 20 and events.max() < 1.0
    tail = me[t > 2.0]
    assert np.all(tail["knee_angle"] < 0.0) and np.all(tail["stop_force"] > 0.0)
    assert np.max(np.abs(tail["shank_angular_velocity"])) < 1e-6
