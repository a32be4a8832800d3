"""The FMU under fmpy's master against the Rust model it wraps
(`swingknee_model::simulate`, through the `trajectory` example)."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from fmu_helpers import INPUTS, OUTPUTS

STEP = 1e-3
# The DefaultExperiment's stop time, and Winter's heel contact (rounded down to the grid).
STOP_TIMES = [0.344, 0.386]
# The FMU runs the model's own RK4 on the same grid, so only rounding can differ
# (the FMU aligns its time to the master's communication points): measured at most
# 2.2e-16 rad in the angles, 1.3e-15 rad/s and 2.8e-14 N (of about 200 N) in the rest.
AGREEMENT = 2e-15  # rad
# Every output relative to its scale (max(1, max |reference|)).
RELATIVE_AGREEMENT = 1e-14


def test_validate_fmu_finds_no_problems(fmu_path):
    problems = validate_fmu(fmu_path)
    for p in problems:
        print("validate_fmu:", p)
    assert problems == []


def simulate(env, start_values, stop_time, **kwargs):
    return simulate_fmu(
        env.unzipdir,
        model_description=env.md,
        start_values=start_values,
        stop_time=stop_time,
        output_interval=STEP,
        output=OUTPUTS,
        **kwargs,
    )


def compare(result, ref, name="knee_angle"):
    """Max |FMU - model| of `name`, after checking that the time grids agree."""
    assert len(result) == len(ref), (len(result), len(ref))
    np.testing.assert_allclose(result["time"], ref["time"], rtol=0, atol=1e-12)
    return float(np.max(np.abs(result[name] - ref[name])))


@pytest.mark.parametrize("stop_time", STOP_TIMES)
@pytest.mark.parametrize(
    "damper, source, start_values",
    [
        ("mr", "winter", {"thigh_source": 2, "damper": 1}),
        ("hydraulic", "winter", {"thigh_source": 2, "damper": 2}),
        ("mr", "harmonic", {"thigh_source": 3, "damper": 1}),
    ],
)
def test_builtin_sources_match_the_model(env, reference, damper, source, start_values, stop_time):
    result = simulate(env, start_values, stop_time)
    ref = reference(damper, "physical", source, stop_time, STEP)
    worst = {name: compare(result, ref, name) for name in OUTPUTS}
    print(f"{damper} {source} to {stop_time} s: max |FMU - model| per output: {worst}")
    assert worst["knee_angle"] < AGREEMENT
    assert worst["shank_angle"] < AGREEMENT
    # Every output (the loads too), relative to its scale.
    for name in OUTPUTS:
        scale = max(1.0, float(np.abs(ref[name]).max()))
        assert worst[name] <= RELATIVE_AGREEMENT * scale, (name, worst[name], scale)


def test_the_literal_convention_matches_the_model(env, reference):
    result = simulate(env, {"thigh_source": 2, "force_convention": 2}, 0.344)
    worst = compare(result, reference("mr", "literal", "winter", 0.344, STEP))
    print(f"paper-literal MR: max |knee_angle FMU - model| = {worst:.3e} rad")
    assert worst < AGREEMENT


def input_signal(samples, names=INPUTS):
    """An fmpy input signal (structured array) of the model's thigh spline samples."""
    signal = np.zeros(len(samples), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    signal["time"] = samples["time"]
    for n in names:
        signal[n] = samples[n]
    return signal


@pytest.fixture(scope="module")
def spline_samples(reference):
    """Winter's thigh splines sampled every 0.1 ms (the model's own, printed by the
    example with --with-inputs), to 0.345 s."""
    return reference("mr", "physical", "winter", 0.345, 1e-4, with_inputs=True)


# Feeding the inputs cannot reproduce the model to 1e-6 rad: the FMU sees them only
# at the communication points. Within a step it moves the thigh by its Taylor
# expansion (angle + velocity tau + acceleration tau^2 / 2, velocity + acceleration
# tau), so it holds the thigh's angular acceleration and the hip accelerations over
# the step, while the model's splines keep changing: along Winter's swing the thigh
# acceleration changes by up to 5 rad/s^2 per ms (1.8 on average) and the hip
# accelerations by up to 0.2 m/s^2 per ms, and both drive the shank's equation of
# motion directly. That is a hold error proportional to the step: measured 4.22e-3 rad
# in knee_angle at 1 ms (3.07e-3 rad in shank_angle; knee_angle adds the thigh angle's
# one-step lag, since fmpy reads the outputs after fmi2DoStep and before it sets the
# next inputs), and exactly half that at 0.5 ms. The test checks both: the bound just above the
# 1 ms figure, and the first-order convergence that identifies the mechanism.
INPUTS_BOUND = 4.5e-3  # rad, at 1 ms


def test_inputs_fed_from_the_splines_match_the_model(env, reference, spline_samples):
    """thigh_source = inputs, all five inputs fed from the model's own splines.

    fmpy sets the inputs at each communication point (interpolating linearly
    between the samples, which are 0.1 ms apart and include every point), and
    within a step the FMU extrapolates them (see INPUTS_BOUND)."""
    ref = reference("mr", "physical", "winter", 0.344, STEP)
    worst = {}
    for step in (STEP, STEP / 2):
        result = simulate_fmu(
            env.unzipdir,
            model_description=env.md,
            start_values={"thigh_source": 1},
            stop_time=0.344,
            output_interval=step,
            output=OUTPUTS,
            input=input_signal(spline_samples),
        )
        # Every other point at 0.5 ms is on the model's 1 ms grid; the model takes
        # the same 0.5 ms RK4 substeps on either grid.
        on_grid = result[:: int(round(STEP / step))]
        worst[step] = compare(on_grid, ref)
        print(
            f"inputs from the splines, step {step} s: max |knee_angle FMU - model| = "
            f"{worst[step]:.3e} rad, shank_angle {compare(on_grid, ref, 'shank_angle'):.3e} rad"
        )
    assert worst[STEP] < INPUTS_BOUND
    ratio = worst[STEP / 2] / worst[STEP]
    print(f"error ratio at half the step: {ratio:.3f} (first order: 0.5)")
    assert 0.45 < ratio < 0.55


def test_estimated_derivatives_track_the_fed_ones(env, spline_samples):
    """thigh_derivatives = estimated, fed only thigh_angle and the hip accelerations
    at 1 ms steps, against the run fed all five inputs."""
    full = simulate(env, {"thigh_source": 1}, 0.344, input=input_signal(spline_samples))
    angle_only = input_signal(
        spline_samples, ["thigh_angle", "hip_acceleration_x", "hip_acceleration_y"]
    )
    estimated = simulate(env, {"thigh_source": 1, "thigh_derivatives": 2}, 0.344, input=angle_only)
    difference = estimated["knee_angle"] - full["knee_angle"]
    rms = float(np.degrees(np.sqrt(np.mean(difference**2))))
    worst = float(np.degrees(np.max(np.abs(difference))))
    print(f"estimated derivatives: knee-angle RMS difference {rms:.4f} deg (max {worst:.4f} deg)")
    assert rms < 0.5
    # And the estimate is really used: with the derivative inputs all zero instead,
    # the knee goes somewhere else entirely.
    zeroed = input_signal(spline_samples)
    zeroed["thigh_angular_velocity"] = 0.0
    zeroed["thigh_angular_acceleration"] = 0.0
    wrong = simulate(env, {"thigh_source": 1}, 0.344, input=zeroed)
    rms_wrong = float(np.degrees(np.sqrt(np.mean((wrong["knee_angle"] - full["knee_angle"]) ** 2))))
    print(f"zero derivative inputs instead: RMS difference {rms_wrong:.2f} deg")
    assert rms_wrong > 10 * rms
