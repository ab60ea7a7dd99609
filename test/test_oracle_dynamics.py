"""Independent oracles for the motion model: rollouts against a plain-Python Euler loop, the
linearised covariance recursion against finite-difference Jacobians of that loop's step, and
the actuator projection against a plain loop whose reachable speeds come from simulating the
ESC in fine sub-steps (|v| grows at most at max_accel, shrinks at most at max_decel).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uge_mpc_ros import kernels
from uge_mpc_ros.actuator import ActuatorModel, project_numpy, speed_bounds
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.gaussian import propagate_covariances, to_matrix, trajectory_covariances
from uge_mpc_ros.motion_model import BicycleActuatorModel

DT = 0.05


def euler_step(s, u, dt: float, wheelbase: float):
    x, y, th = s
    v, delta = u
    return (x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th + v * math.tan(delta) / wheelbase * dt)


def euler_rollout(s0, controls, dt: float, wheelbase: float) -> np.ndarray:
    out = [tuple(float(v) for v in s0)]
    for u in controls:
        out.append(euler_step(out[-1], (float(u[0]), float(u[1])), dt, wheelbase))
    return np.array(out)


def random_controls(rng, batch: int, horizon: int, vehicle: VehicleConfig) -> np.ndarray:
    c = np.stack([rng.uniform(-2.0, vehicle.v_max, (batch, horizon)),
                  rng.uniform(-vehicle.max_steer, vehicle.max_steer, (batch, horizon))], axis=-1)
    c[0, :, 1] = vehicle.max_steer  # full lock
    c[1, :, 1] = -vehicle.max_steer
    c[2, :, 0] = -1.5  # reversing with steering: the yaw rate flips sign with v
    c[3] = 0.0  # standing
    return c


@pytest.mark.parametrize("path", ["compiled", "numpy"])
def test_rollout_matches_a_plain_euler_loop(path: str) -> None:
    rng = np.random.default_rng(211)
    vehicle = VehicleConfig(wheelbase=0.37)
    model = BicycleModel(vehicle, DT)
    controls = random_controls(rng, 12, 30, vehicle)
    for s0 in (np.array([0.3, -1.2, 2.9]), np.array([0.0, 0.0, -math.pi]), np.array([5.0, 5.0, math.pi])):
        got = model.rollout(s0, controls) if path == "compiled" else model.rollout_numpy(s0, controls)
        for b in range(len(controls)):
            np.testing.assert_allclose(got[b], euler_rollout(s0, controls[b], DT, vehicle.wheelbase), atol=1e-10)
    # step: one Euler step for a batch
    s = rng.normal(size=(7, 3))
    u = controls[:7, 0]
    np.testing.assert_allclose(model.step(s, u), [euler_step(a, b, DT, vehicle.wheelbase) for a, b in zip(s, u)],
                               atol=1e-12)


def test_reversing_with_steering_turns_the_other_way() -> None:
    vehicle = VehicleConfig(allow_reverse=True, v_min=-2.0)
    model = BicycleModel(vehicle, DT)
    fwd = model.rollout(np.zeros(3), np.tile([1.0, 0.3], (1, 10, 1)))[0, -1]
    rev = model.rollout(np.zeros(3), np.tile([-1.0, 0.3], (1, 10, 1)))[0, -1]
    assert fwd[2] > 0 > rev[2]  # left steering: forward turns left, reverse turns the tail left (yaw down)
    assert rev[2] == pytest.approx(-fwd[2]) and rev[0] < 0


def fd_jacobians(states, controls, dt, wheelbase, eps: float = 1e-6):
    """A_t = df/dx, B_t = df/du of the plain Euler step, by central differences."""
    horizon = len(controls)
    a = np.zeros((horizon, 3, 3))
    b = np.zeros((horizon, 3, 2))
    for t in range(horizon):
        for k in range(3):
            e = np.zeros(3)
            e[k] = eps
            a[t, :, k] = (np.array(euler_step(states[t] + e, controls[t], dt, wheelbase))
                          - np.array(euler_step(states[t] - e, controls[t], dt, wheelbase))) / (2 * eps)
        for k in range(2):
            e = np.zeros(2)
            e[k] = eps
            b[t, :, k] = (np.array(euler_step(states[t], controls[t] + e, dt, wheelbase))
                          - np.array(euler_step(states[t], controls[t] - e, dt, wheelbase))) / (2 * eps)
    return a, b


def test_jacobians_and_covariances_match_finite_differences_of_the_plain_step() -> None:
    rng = np.random.default_rng(223)
    vehicle = VehicleConfig(wheelbase=0.5)
    model = BicycleActuatorModel(vehicle, DT)
    controls = random_controls(rng, 5, 25, vehicle)
    states = model.rollout(np.array([1.0, 2.0, 3.0]), controls)
    q = np.array([2e-4, 5e-4, 1e-3])
    a, b = model.jacobians(states, controls)
    covs = {"model": model.covariances(states, controls, q),
            "kernel/closed form": trajectory_covariances(states, controls, DT, q)}
    vdt = controls[..., 0] * DT
    heading = states[:, :-1, 2]
    covs["closed form"] = propagate_covariances(-vdt * np.sin(heading), vdt * np.cos(heading), q)
    for i in range(len(controls)):
        fa, fb = fd_jacobians(states[i], controls[i], DT, vehicle.wheelbase)
        np.testing.assert_allclose(a[i], fa, atol=1e-8)
        np.testing.assert_allclose(b[i], fb, atol=1e-7)
        sigma = [np.diag(q)]  # Sigma_0 = Q, Sigma_{t+1} = A Sigma A^T + Q
        for t in range(len(controls[i])):
            sigma.append(fa[t] @ sigma[-1] @ fa[t].T + np.diag(q))
        for name, cov in covs.items():
            np.testing.assert_allclose(to_matrix(cov[i]), np.array(sigma), rtol=1e-6, atol=1e-12, err_msg=name)


def test_fused_pipeline_equals_project_rollout_covariances() -> None:
    rng = np.random.default_rng(227)
    vehicle = VehicleConfig()
    model = BicycleActuatorModel(vehicle, DT, hold=2)
    raw = random_controls(rng, 9, 16, vehicle)
    start = np.array([1.2, -0.2])
    q = np.array([1e-4, 2e-4, 3e-4])
    feasible, states, covs, logdet = model.feasible_distributions(np.array([0.5, 0.5, 0.1]), raw, q, start)
    np.testing.assert_allclose(feasible, model.actuator.project(raw, start), atol=1e-12)
    for i in range(len(raw)):
        np.testing.assert_allclose(states[i], euler_rollout([0.5, 0.5, 0.1], feasible[i], DT, vehicle.wheelbase),
                                   atol=1e-10)
    np.testing.assert_allclose(np.exp(logdet), np.linalg.det(to_matrix(covs)), rtol=1e-9)


# -- the actuator projection ---------------------------------------------------------------------
def simulated_speed_range(pv: float, span: float, accel: float, decel: float, steps: int = 4000):
    """Lowest and highest speed after ``span`` s from ``pv``, simulating the ESC in sub-steps:
    heading away from 0 |v| grows at ``accel``, towards 0 it shrinks at ``decel``."""
    h = span / steps
    out = []
    for direction in (-1.0, 1.0):
        v = pv
        for _ in range(steps):
            towards_zero = v * direction < 0
            rate = decel if towards_zero else accel
            nv = v + direction * rate * h
            if towards_zero and nv * v < 0:  # crosses 0 inside the sub-step: the rest at accel
                rest = h - abs(v) / decel
                nv = direction * accel * rest
            v = nv
        out.append(v)
    return out[0], out[1]


def plain_projection(controls, start, vehicle: VehicleConfig, dt: float, hold: int) -> np.ndarray:
    lower = np.array([vehicle.speed_low, -vehicle.max_steer])
    upper = np.array([vehicle.v_max, vehicle.max_steer])
    prev = np.clip(np.asarray(start, float), lower, upper)
    out = np.empty_like(controls)
    k = 0
    while k < len(controls):
        width = hold if k == 0 else 1
        span = width * dt
        if vehicle.actuator_limits:
            lo, hi = simulated_speed_range(prev[0], span, vehicle.max_accel, vehicle.max_decel)
            dlo, dhi = prev[1] - vehicle.max_steer_rate * span, prev[1] + vehicle.max_steer_rate * span
        else:
            lo, hi, dlo, dhi = -np.inf, np.inf, -np.inf, np.inf
        # The nearest point to the wanted control of reachable and range sets together.
        v = min(max(controls[k, 0], max(lo, lower[0])), min(hi, upper[0]))
        d = min(max(controls[k, 1], max(dlo, lower[1])), min(dhi, upper[1]))
        out[k:k + width] = (v, d)
        prev = np.array([v, d])
        k += width
    return out


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(0, 2**31 - 1), st.integers(1, 4), st.booleans(), st.booleans(),
       st.floats(-3.0, 5.0), st.floats(-0.8, 0.8))
def test_projection_matches_a_plain_loop_over_simulated_esc_limits(seed, hold, reverse, limits, v0, d0) -> None:
    vehicle = VehicleConfig(v_min=-2.0 if reverse else 0.0, allow_reverse=reverse, actuator_limits=limits,
                            max_accel=2.0, max_decel=5.0, max_steer_rate=2.5)
    rng = np.random.default_rng(seed)
    raw = np.stack([rng.uniform(-3.0, 5.0, (6, 11)), rng.uniform(-0.8, 0.8, (6, 11))], axis=-1)
    raw[0, :, 0] = -3.0 * (1 if rng.random() < 0.5 else -1)  # full reverse / full ahead: crossing 0
    model = ActuatorModel(vehicle, DT, hold)
    start = np.array([v0, d0])  # clipped into range by the projection (a command in effect may not be)
    got = model.project(raw, start)
    ref_out = np.empty_like(raw)
    lower, upper = model.lower, model.upper
    project_numpy(np.ascontiguousarray(raw), np.clip(start, lower, upper), hold, model.rates, model.step_rates,
                  lower, upper, ref_out)
    np.testing.assert_array_equal(got, ref_out)  # compiled and numpy paths: the same
    for b in range(len(raw)):
        ref = plain_projection(raw[b], start, vehicle, DT, hold)
        np.testing.assert_allclose(got[b], ref, atol=2e-3 * DT * 5.0 + 1e-12)
        assert np.all(got[b, :hold] == got[b, 0])  # the first control held for the period


@pytest.mark.parametrize("pv", [-2.0, -0.31, -0.1, 0.0, 0.05, 0.3, 0.5, 3.0])
def test_speed_bounds_match_the_sub_step_simulation(pv: float) -> None:
    accel, decel, span = 2.0, 5.0, 0.1
    down, up = speed_bounds(np.array(pv), accel * span, decel * span)
    lo, hi = simulated_speed_range(pv, span, accel, decel, steps=20000)
    assert float(down) == pytest.approx(lo, abs=1e-3) and float(up) == pytest.approx(hi, abs=1e-3)
    kd, ku = kernels.speed_bounds(pv, accel * span, decel * span)
    assert (kd, ku) == pytest.approx((float(down), float(up)), abs=1e-15)


def test_feasible_step_against_the_plain_rules() -> None:
    rng = np.random.default_rng(229)
    vehicle = VehicleConfig(v_min=-1.5, allow_reverse=True, max_accel=2.0, max_decel=4.0, emergency_decel=9.0)
    model = ActuatorModel(vehicle, DT)
    for _ in range(200):
        prev = np.array([rng.uniform(-1.5, 4.0), rng.uniform(-0.5, 0.5)])
        target = np.array([rng.uniform(-3, 6), rng.uniform(-1, 1)])
        period = float(rng.uniform(0.02, 0.3))
        decel = float(rng.choice([vehicle.max_decel, vehicle.emergency_decel]))
        got = model.feasible_step(prev, target, period, decel=decel)
        lo, hi = simulated_speed_range(prev[0], period, vehicle.max_accel, decel, steps=3000)
        tv = min(max(target[0], vehicle.speed_low), vehicle.v_max)
        td = min(max(target[1], -vehicle.max_steer), vehicle.max_steer)
        ref_v = min(max(tv, lo), hi)
        ref_d = min(max(td, prev[1] - vehicle.max_steer_rate * period), prev[1] + vehicle.max_steer_rate * period)
        assert got[0] == pytest.approx(ref_v, abs=2e-3) and got[1] == pytest.approx(ref_d, abs=1e-12)
    # A command in force above a lowered v_max comes down at max_decel, not in one step.
    lowered = ActuatorModel(VehicleConfig(v_max=2.0), DT)
    np.testing.assert_allclose(lowered.feasible_step(np.array([3.0, 0.0]), np.array([3.0, 0.0]), 0.1), [2.6, 0.0])
    # ... and so do a reverse speed below a raised v_min and a steering beyond a lowered max_steer.
    narrow = ActuatorModel(VehicleConfig(v_min=-0.5, allow_reverse=True, max_steer=0.3, max_decel=4.0,
                                         max_steer_rate=3.0), DT)
    np.testing.assert_allclose(narrow.feasible_step(np.array([-1.0, -0.6]), np.array([-1.0, -0.6]), 0.05),
                               [-0.8, -0.45], atol=1e-12)
    np.testing.assert_allclose(narrow.feasible_step(np.array([0.1, 0.5]), np.array([0.1, 0.5]), 0.05),
                               [0.1, 0.35], atol=1e-12)
    # A stop ends at exactly 0.0.
    assert lowered.feasible_step(np.array([0.2, 0.0]), np.zeros(2), 0.05)[0] == 0.0


# -- the simulated plant: first-order lag behind the rate limits ------------------------------------
def test_plant_matches_a_plain_loop_of_lag_rate_limits_and_euler() -> None:
    from uge_mpc_ros.plant import ActuatorPlant, PlantConfig

    rng = np.random.default_rng(233)
    vehicle = VehicleConfig(v_min=-1.0, allow_reverse=True, max_accel=2.0, max_decel=3.0, max_steer_rate=2.0)
    for config in (PlantConfig(), PlantConfig(limit_scale=0.5), PlantConfig.ideal(),
                   PlantConfig(speed_tau=0.0, steer_tau=0.3)):
        plant = ActuatorPlant(vehicle, DT, config, state=np.array([1.0, -1.0, 3.0]))
        state, v, d = [1.0, -1.0, 3.0], 0.0, 0.0
        scale = config.limit_scale
        for step in range(60):
            command = (float(rng.uniform(-2, 5)), float(rng.uniform(-0.8, 0.8))) if step % 10 == 0 else command
            tv = min(max(command[0], vehicle.speed_low), vehicle.v_max)
            td = min(max(command[1], -vehicle.max_steer), vehicle.max_steer)
            # first-order lag over dt, exact for a held target
            nv = tv if config.speed_tau == 0 else v + (tv - v) * (1 - math.exp(-DT / config.speed_tau))
            nd = td if config.steer_tau == 0 else d + (td - d) * (1 - math.exp(-DT / config.steer_tau))
            if config.rate_limits:
                lo, hi = simulated_speed_range(v, DT, vehicle.max_accel * scale, vehicle.max_decel * scale, 400)
                nv = min(max(nv, lo), hi)
                rate = vehicle.max_steer_rate * scale * DT
                nd = min(max(nd, d - rate), d + rate)
            nv = tv if abs(tv - nv) < 1e-3 else nv  # the deadband snap
            nd = td if abs(td - nd) < 1e-3 else nd
            v = min(max(nv, vehicle.speed_low), vehicle.v_max)
            d = min(max(nd, -vehicle.max_steer), vehicle.max_steer)
            state = list(euler_step(state, (v, d), DT, vehicle.wheelbase))
            got = plant.step(np.array(command))
            assert plant.actual == pytest.approx([v, d], abs=1e-4), (config, step)
            v, d = float(plant.actual[0]), float(plant.actual[1])  # no drift of the sub-step error
            assert got == pytest.approx(state, abs=1e-3)
            state = [float(s) for s in got]
