"""Batched kinematic bicycle model (state [x, y, theta], control [v, delta]).

Explicit Euler at ``dt``; the reference point is the rear axle. Because Euler integrates
theta first and x, y from the *previous* heading, a whole batch of rollouts is three cumulative
sums: no Python loop over time steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .param_meta import param


_RATE_NAMES = ("max_accel", "max_decel", "max_steer_rate", "emergency_decel")


@dataclass(frozen=True)
class VehicleConfig:
    """Geometry and limits of the 1/5-scale truck (all SI units, angles in radians)."""

    wheelbase: float = field(default=0.50, metadata=param(
        "wheelbase L (m); yaw rate = v tan(delta) / L", unit="m", range=(0.01, 10.0)))
    # footprint rectangle along the heading
    length: float = field(default=0.80, metadata=param("footprint length (m)", unit="m", range=(0.01, 20.0)))
    width: float = field(default=0.50, metadata=param("footprint width (m)", unit="m", range=(0.01, 10.0)))
    footprint_offset: float = field(default=0.25, metadata=param(
        "footprint centre ahead of the rear axle (m)", unit="m", range=(-10.0, 10.0)))
    v_min: float = field(default=0.0, metadata=param(
        "lowest commanded speed (m/s); <= 0 (a truck must be able to stop); < 0 needs allow_reverse", unit="m/s",
        range=(-20.0, 0.0)))
    v_max: float = field(default=4.0, metadata=param(
        "highest commanded speed (m/s)", unit="m/s", range=(0.01, 20.0)))
    max_steer: float = field(default=math.radians(30.0), metadata=param(
        "steering limit (rad)", unit="rad", range=(0.01, 1.5)))
    allow_reverse: bool = field(default=False, metadata=param("allow negative speeds"))
    # Actuator limits of the ESC and steering servo (see actuator.py). Defaults: a 1/5-scale
    # truck reaches 4 m/s in ~1.3 s and brakes from it in 1 s on tarmac; a standard servo turns
    # lock to lock (60 deg) in ~0.35 s, derated to 3 rad/s for the load of the front axle.
    # Lower bounds (session 15): the collision monitor's stopping path has v / (max_decel x dt)
    # states per command (command_stage.StoppingRule; the planner's monitor term rolls one out for
    # its samples), so 0.001 m/s^2 made 160,000 from 4 m/s and cycles of 0.3-0.5 s with the vehicle
    # file (period 0.1 s); at 0.5 m/s^2 the median cycle is that of 4 m/s^2 (37 vs 36 ms). A truck that cannot brake at 0.5 m/s^2 needs 16 m from 4 m/s, past the 10 m
    # the local map sees ahead: not a vehicle this controller can keep safe. The e-stop's brake
    # is never softer (>= max_decel). A truck below 0.1 m/s^2 of drive takes 40 s to 4 m/s and
    # moves 0.8 m in a 4 s plan; a servo below 0.1 rad/s takes 10 s lock to lock: neither is a
    # vehicle this controller serves (nothing in a cycle grows with their inverse).
    max_accel: float = field(default=3.0, metadata=param(
        "ESC: largest speed increase (m/s^2); every plan and command obeys it", unit="m/s^2", range=(0.1, 100.0)))
    max_decel: float = field(default=4.0, metadata=param(
        "ESC: largest speed decrease of ordinary stops and plans (m/s^2)", unit="m/s^2", range=(0.5, 100.0)))
    max_steer_rate: float = field(default=3.0, metadata=param(
        "steering servo: largest steering rate (rad/s)", unit="rad/s", range=(0.1, 100.0)))
    emergency_decel: float = field(default=8.0, metadata=param(
        "braking of the collision monitor and the e-stop only (m/s^2), >= max_decel", unit="m/s^2",
        range=(0.5, 100.0)))
    actuator_limits: bool = field(default=True, metadata=param(
        "apply the rate limits (False: the paper's ideal actuator; never on a vehicle)"))

    def __post_init__(self) -> None:
        checks = {
            # finite first: NaN compares false, inf passes "> 0" (a NaN footprint collides nowhere)
            "wheelbase": math.isfinite(self.wheelbase) and self.wheelbase > 0,
            "length": math.isfinite(self.length) and self.length > 0,
            "width": math.isfinite(self.width) and self.width > 0,
            "footprint_offset": math.isfinite(self.footprint_offset),
            "max_steer": 0 < self.max_steer < math.pi / 2,
            "v_max": self.v_max > 0 and math.isfinite(self.v_max),
            "v_min": self.v_min <= self.v_max and math.isfinite(self.v_min),
            **{name: math.isfinite(getattr(self, name)) and getattr(self, name) > 0
               for name in ("max_accel", "max_decel", "max_steer_rate", "emergency_decel")},
        }
        for name, ok in checks.items():
            if not ok:
                raise ValueError(f"VehicleConfig.{name}={getattr(self, name)!r} is invalid"
                                 + (" (must be a finite number > 0)" if name in _RATE_NAMES else ""))
        if self.emergency_decel < self.max_decel:
            raise ValueError(f"VehicleConfig.emergency_decel={self.emergency_decel} must be >= "
                             f"max_decel={self.max_decel} (an emergency stop is never softer than a stop)")
        if self.v_min > 0:  # every stop (e-stop, monitor, goal, stale input) targets 0: a floor above it
            # would keep the truck rolling at v_min through all of them
            raise ValueError(f"VehicleConfig.v_min={self.v_min} must be <= 0: a truck must be able to stop")
        if self.v_min < 0 and not self.allow_reverse:
            raise ValueError(
                f"VehicleConfig.v_min={self.v_min} < 0 needs allow_reverse=True"
            )

    @property
    def speed_low(self) -> float:
        """Lowest commanded speed: ``v_min``, but never below 0 without reverse."""
        return self.v_min if self.allow_reverse else max(self.v_min, 0.0)

    def braking_distance(self, speed: float, decel: float | None = None) -> float:
        """Metres to stop from ``speed`` at ``decel`` (default max_decel); 0 without limits."""
        if not self.actuator_limits:
            return 0.0
        return speed * speed / (2.0 * (self.max_decel if decel is None else decel))

    @property
    def min_turn_radius(self) -> float:
        return self.wheelbase / math.tan(self.max_steer)

    def footprint_corners(self) -> np.ndarray:
        """(4, 2) footprint corners in the body frame (x forward), counter-clockwise."""
        half_l, half_w, c = self.length / 2, self.width / 2, self.footprint_offset
        return np.array(
            [[c - half_l, -half_w], [c + half_l, -half_w], [c + half_l, half_w], [c - half_l, half_w]]
        )


class BicycleModel:
    """Kinematic bicycle with control clipping, batched rollouts and the state Jacobian."""

    def __init__(self, vehicle: VehicleConfig, dt: float) -> None:
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"model dt={dt!r} must be a positive number of seconds")
        self.vehicle = vehicle
        self.dt = float(dt)
        self.lower = np.array([vehicle.speed_low, -vehicle.max_steer])
        self.upper = np.array([vehicle.v_max, vehicle.max_steer])

    def clip(self, controls: np.ndarray) -> np.ndarray:
        """Clip controls (..., 2) to the vehicle limits (returns a new array)."""
        return np.clip(controls, self.lower, self.upper)

    def step(self, state: np.ndarray, control: np.ndarray) -> np.ndarray:
        """One Euler step for states (..., 3) and (already clipped) controls (..., 2)."""
        x, y, th = state[..., 0], state[..., 1], state[..., 2]
        v, delta = control[..., 0], control[..., 1]
        dt = self.dt
        return np.stack(
            [
                x + v * np.cos(th) * dt,
                y + v * np.sin(th) * dt,
                th + v * np.tan(delta) / self.vehicle.wheelbase * dt,
            ],
            axis=-1,
        )

    def rollout(self, state: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """Roll out (already clipped) controls (B, T, 2) from one state (3,): states (B, T+1, 3)."""
        if kernels.HAVE_NUMBA:
            controls = np.ascontiguousarray(controls, dtype=float)
            out = np.empty((controls.shape[0], controls.shape[1] + 1, 3))
            return kernels.rollout_flat(np.asarray(state, float), controls, self.dt, self.vehicle.wheelbase, out)
        return self.rollout_numpy(state, controls)

    def rollout_numpy(self, state: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """The numpy reference of ``rollout``.

        theta_{t+1} = theta_t + v_t tan(delta_t)/L dt and x_{t+1} = x_t + v_t cos(theta_t) dt,
        so theta is a cumulative sum of yaw increments and x, y are cumulative sums over the
        headings *before* each step.
        """
        controls = np.asarray(controls, dtype=float)
        batch, horizon = controls.shape[0], controls.shape[1]
        v, delta = controls[..., 0], controls[..., 1]
        dt = self.dt
        states = np.empty((batch, horizon + 1, 3))
        states[:, 0, :] = state
        np.cumsum(v * np.tan(delta) * (dt / self.vehicle.wheelbase), axis=1, out=states[:, 1:, 2])
        states[:, 1:, 2] += state[2]
        heading = states[:, :-1, 2]
        vdt = v * dt
        np.cumsum(vdt * np.cos(heading), axis=1, out=states[:, 1:, 0])
        np.cumsum(vdt * np.sin(heading), axis=1, out=states[:, 1:, 1])
        states[:, 1:, 0] += state[0]
        states[:, 1:, 1] += state[1]
        return states

    def jacobian_terms(self, states: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The non-trivial column of A_t = I + c_t e_theta^T: (a_t, b_t) = (-v sin th dt, v cos th dt).

        states (B, T+1, 3), controls (B, T, 2) -> two (B, T) arrays.
        """
        vdt = controls[..., 0] * self.dt
        heading = states[:, :-1, 2]
        return -vdt * np.sin(heading), vdt * np.cos(heading)

    def jacobian(self, state: np.ndarray, control: np.ndarray) -> np.ndarray:
        """Full 3x3 state Jacobian df/dx at (..., 3), (..., 2): (..., 3, 3)."""
        a_col = np.zeros(state.shape[:-1] + (3, 3))
        a_col[..., 0, 0] = a_col[..., 1, 1] = a_col[..., 2, 2] = 1.0
        vdt = control[..., 0] * self.dt
        a_col[..., 0, 2] = -vdt * np.sin(state[..., 2])
        a_col[..., 1, 2] = vdt * np.cos(state[..., 2])
        return a_col
