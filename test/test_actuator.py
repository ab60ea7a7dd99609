"""The actuator model: every sequence it returns is executable from the command in effect, it
leaves feasible sequences alone, the compiled and numpy paths agree, and bad limits are refused."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from limits import violations
from uge_mpc_ros import kernels
from uge_mpc_ros.actuator import ActuatorModel, project_numpy
from uge_mpc_ros.dynamics import VehicleConfig

VEHICLE = VehicleConfig()
DT = 0.05


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(0, 2**31 - 1), st.integers(1, 4), st.floats(-1.0, 6.0), st.floats(-1.0, 1.0),
       st.floats(0.01, 10.0), st.booleans())
def test_projection_satisfies_every_limit_from_the_command_in_effect(seed, hold, v0, d0, scale, reverse):
    vehicle = VehicleConfig(v_min=-2.0 if reverse else 0.0, allow_reverse=reverse)
    model = ActuatorModel(vehicle, DT, hold)
    raw = np.random.default_rng(seed).normal(size=(16, 12, 2)) * scale + [1.0, 0.0]
    start = np.clip([v0, d0], model.lower, model.upper)  # a command in effect is within range
    out = model.project(raw, start)
    for seq in out:
        assert violations(seq, start, vehicle, DT, hold) == []


def test_a_feasible_sequence_is_unchanged_and_an_infeasible_one_is_moved():
    model = ActuatorModel(VEHICLE, DT, hold=2)
    ramp = np.column_stack([np.minimum(0.15 * np.arange(-1, 19).clip(0) + 0.3, 4.0), np.zeros(20)])
    ramp[:2, 0] = 0.3  # held first control: 0.3 m/s after 0.1 s at 3 m/s^2
    ramp[2:, 0] = np.minimum(0.3 + 0.15 * np.arange(1, 19), 4.0)
    np.testing.assert_allclose(model.project(ramp[None], np.zeros(2))[0], ramp, rtol=0, atol=1e-12)
    jump = np.tile([4.0, 0.5], (20, 1))
    out = model.project(jump[None], np.zeros(2))[0]
    assert out[0].tolist() == pytest.approx([0.3, 0.3])  # 3 m/s^2 and 3 rad/s over the 0.1 s period
    assert out[2].tolist() == pytest.approx([0.45, 0.45])  # then per 0.05 s step
    assert out[-1, 1] == pytest.approx(0.5)


def test_braking_uses_max_decel_and_accelerating_max_accel():
    model = ActuatorModel(VEHICLE, DT, hold=1)
    down = model.project(np.zeros((1, 3, 2)), np.array([4.0, 0.0]))[0, :, 0]
    np.testing.assert_allclose(down, [3.8, 3.6, 3.4])  # 4 m/s^2 x 0.05 s
    up = model.project(np.full((1, 3, 2), 4.0) * [1, 0], np.array([1.0, 0.0]))[0, :, 0]
    np.testing.assert_allclose(up, [1.15, 1.3, 1.45])  # 3 m/s^2 x 0.05 s


def test_a_weighted_average_of_feasible_sequences_is_feasible():
    model = ActuatorModel(VEHICLE, DT, hold=2)
    rng = np.random.default_rng(4)
    start = np.array([2.0, -0.2])
    samples = model.project(rng.normal(2.0, 2.0, size=(50, 20, 2)), start)
    weights = rng.dirichlet(np.ones(50))
    average = np.tensordot(weights, samples, axes=1)
    assert violations(average, start, VEHICLE, DT, 2) == []


def test_ideal_actuator_only_clips_to_the_range_and_holds_the_first_control():
    model = ActuatorModel(VehicleConfig(actuator_limits=False), DT, hold=2)
    raw = np.array([[[9.0, 0.1], [0.0, 0.2], [4.0, -2.0]]])
    np.testing.assert_allclose(model.project(raw, np.zeros(2))[0], [[4.0, 0.1], [4.0, 0.1], [4.0, -VEHICLE.max_steer]])


@pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba not installed")
def test_compiled_and_numpy_paths_agree():
    model = ActuatorModel(VehicleConfig(v_min=-1.0, allow_reverse=True), DT, hold=2)
    raw = np.random.default_rng(1).normal(0.5, 2.0, size=(64, 30, 2))
    start = np.array([-0.5, 0.3])
    expected = np.empty_like(raw)
    project_numpy(raw, start, model.hold, model.rates, model.step_rates, model.lower, model.upper, expected)
    np.testing.assert_array_equal(model.project(raw, start), expected)


@pytest.mark.parametrize("name", ["max_accel", "max_decel", "max_steer_rate", "emergency_decel"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf])
def test_a_bad_limit_is_refused_with_its_name(name, value):
    with pytest.raises(ValueError, match=f"{name}={value!r}.*finite number > 0"):
        VehicleConfig(**{name: value})


def test_an_emergency_deceleration_softer_than_a_stop_is_refused():
    with pytest.raises(ValueError, match="emergency_decel=3.0 must be >= max_decel=4.0"):
        VehicleConfig(emergency_decel=3.0)


def test_a_speed_cap_bounds_every_projected_speed_both_ways_and_lifts_exactly():
    """cap_speed(c): |v| <= c in every projected sequence (forwards and, with reverse allowed,
    backwards), the rate limits still from the command in effect; None: the vehicle's range again.
    A cap that is no speed is refused with the reason."""
    vehicle = VehicleConfig(allow_reverse=True, v_min=-2.0)
    model = ActuatorModel(vehicle, 0.05, hold=2)
    rng = np.random.default_rng(4)
    controls = rng.normal(0.0, 3.0, (64, 40, 2))
    free = model.project(controls, np.array([1.0, 0.0]))
    assert np.abs(free[..., 0]).max() > 1.5  # without the cap the samples go faster
    model.cap_speed(1.5)
    capped = model.project(controls, np.array([1.0, 0.0]))
    assert np.abs(capped[..., 0]).max() <= 1.5 and capped[..., 0].min() < -1.0 and capped[..., 0].max() > 1.0
    assert all(violations(seq, np.array([1.0, 0.0]), vehicle, 0.05, 2) == [] for seq in capped)
    model.cap_speed(None)
    assert np.array_equal(model.project(controls, np.array([1.0, 0.0])), free)
    assert model.lower[0] == vehicle.speed_low and model.upper[0] == vehicle.v_max
    for bad in (-0.1, math.nan, math.inf):
        with pytest.raises(ValueError, match="speed cap"):
            model.cap_speed(bad)
