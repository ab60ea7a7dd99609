"""Bicycle model: the batched rollout is repeated Euler steps, limits, and the state Jacobian."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig


def random_controls(rng: np.random.Generator, model: BicycleModel, batch: int, horizon: int) -> np.ndarray:
    v = rng.uniform(model.lower[0], model.upper[0], (batch, horizon))
    delta = rng.uniform(-model.vehicle.max_steer, model.vehicle.max_steer, (batch, horizon))
    return np.stack([v, delta], axis=-1)


def test_step_follows_the_bicycle_equations() -> None:
    model = BicycleModel(VehicleConfig(wheelbase=0.5), 0.1)
    x = model.step(np.array([1.0, 2.0, math.pi / 2]), np.array([2.0, math.radians(20)]))
    assert x == pytest.approx([1.0, 2.0 + 0.2, math.pi / 2 + 2.0 * math.tan(math.radians(20)) / 0.5 * 0.1], abs=1e-12)


@pytest.mark.parametrize("vehicle", [VehicleConfig(), VehicleConfig(v_min=-1.0, allow_reverse=True, wheelbase=0.3)])
def test_rollout_equals_repeated_steps(vehicle: VehicleConfig) -> None:
    rng = np.random.default_rng(1)
    model = BicycleModel(vehicle, 0.05)
    controls = random_controls(rng, model, 5, 60)
    start = np.array([0.5, -2.0, 3.0])
    states = model.rollout(start, controls)
    assert states.shape == (5, 61, 3)
    x = np.repeat(start[None], 5, axis=0)
    np.testing.assert_array_equal(states[:, 0], x)
    for t in range(60):
        x = model.step(x, controls[:, t])
        np.testing.assert_allclose(states[:, t + 1], x, rtol=0, atol=1e-10)


def test_clip_applies_the_vehicle_limits() -> None:
    vehicle = VehicleConfig()
    model = BicycleModel(vehicle, 0.05)
    clipped = model.clip(np.array([[9.0, 2.0], [-3.0, -2.0], [1.0, 0.1]]))
    np.testing.assert_array_equal(clipped, [[vehicle.v_max, vehicle.max_steer], [0.0, -vehicle.max_steer], [1.0, 0.1]])
    reverse = BicycleModel(VehicleConfig(v_min=-1.0, allow_reverse=True), 0.05)
    assert reverse.clip(np.array([-3.0, 0.0]))[0] == -1.0


def test_invalid_vehicle_and_dt_are_refused() -> None:
    with pytest.raises(ValueError, match="allow_reverse"):
        VehicleConfig(v_min=-1.0)
    with pytest.raises(ValueError, match="max_steer"):
        VehicleConfig(max_steer=math.pi)
    with pytest.raises(ValueError, match="dt"):
        BicycleModel(VehicleConfig(), 0.0)
    with pytest.raises(ValueError, match="dt"):
        BicycleModel(VehicleConfig(), float("nan"))


@pytest.mark.parametrize("name", ["wheelbase", "length", "width", "footprint_offset"])
@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf")])
def test_non_finite_geometry_is_refused_by_name(name: str, value: float) -> None:
    # A NaN footprint collides with nothing and an infinite wheelbase never turns: both would
    # plan silently wrong, so the config refuses them and names the field.
    with pytest.raises(ValueError, match=f"VehicleConfig.{name}="):
        VehicleConfig(**{name: value})


def test_jacobian_equals_finite_differences() -> None:
    rng = np.random.default_rng(2)
    model = BicycleModel(VehicleConfig(), 0.05)
    states = rng.uniform([-5, -5, -math.pi], [5, 5, math.pi], (20, 3))
    controls = random_controls(rng, model, 20, 1)[:, 0]
    jac = model.jacobian(states, controls)
    h = 1e-5
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        fd = (model.step(states + e, controls) - model.step(states - e, controls)) / (2 * h)
        np.testing.assert_allclose(jac[..., k], fd, rtol=0, atol=1e-8)


def test_jacobian_terms_are_the_theta_column() -> None:
    rng = np.random.default_rng(3)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = random_controls(rng, model, 4, 30)
    states = model.rollout(np.array([0.0, 0.0, 1.0]), controls)
    a, b = model.jacobian_terms(states, controls)
    jac = model.jacobian(states[:, :-1], controls)
    np.testing.assert_allclose(a, jac[..., 0, 2], rtol=0, atol=1e-15)
    np.testing.assert_allclose(b, jac[..., 1, 2], rtol=0, atol=1e-15)
    # A_t = I + c_t e_theta^T: everything else is the identity.
    rest = jac.copy()
    rest[..., 0, 2] = rest[..., 1, 2] = 0.0
    np.testing.assert_array_equal(rest, np.broadcast_to(np.eye(3), rest.shape))
