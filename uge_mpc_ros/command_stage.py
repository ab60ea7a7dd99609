"""The last stage of every cycle: what may be published, whatever the cycle decided.

In the role of Nav2's velocity_smoother and collision_monitor, ROS-free:

- rate limits: the published command never changes faster than the vehicle's limits relative to
  the previously published one (the plans already obey them; this guards every other path:
  goal reached, stale input, no solution, a parameter change, a method switch). An ordinary stop
  decelerates at ``max_decel``;
- the collision monitor (``safety_time`` > 0): the command, held for ``safety_time`` (the
  reaction time) and then braked at ``max_decel`` to a stop with the steering held, must keep
  the footprint off the mapped obstacles; if not, the vehicle brakes at ``emergency_decel``;
- the e-stop: while latched, the same emergency braking, to zero;
- a recovery that may reverse although the vehicle may not (``reverse_speed`` > 0,
  ``recovery_reverse``): while ``recovering`` (and while such a reverse is braked out) the range
  reaches down to ``-reverse_speed``; the rate limits and the monitor apply as to any command
  (the monitor rolls reverse commands out backwards; a recovery stopped against an obstacle may
  back out of the contact, never into a new one).

The monitor commands ``emergency_decel`` but counts only on ``max_decel``: that is what the
vehicle is known to brake at (the ESC without wheel slip; the simulated plant brakes no harder,
and lags 0.2 s besides). Predicting the stop at ``emergency_decel`` let a 4 m/s truck run 0.31 m
past the stop it had checked; a truck driven at the cup's arm tip of mpc_1 with the demo's
timing hit it after the monitor fired 6-10 times, as the demo's seed 0 did (issue 11;
``test_collision_monitor.py``). ``emergency_decel`` is used by the monitor and the e-stop only.

For the same reason the monitor checks the speed the truck may still have, not the one commanded:
after commands that fell faster than ``max_decel`` (emergency braking), the truck is only known to
have slowed at ``max_decel``. Checking the commanded speed instead let the monitor release its
brake after three emergency cycles (commanded 1.1 m/s, the truck still at 2.7 m/s) and pass a
command that steered back toward the obstacle: MPPI with the vehicle params file hit a wall of
mpc_5 that way (``bench mpc --params``, run 8; session 11).
Every command out of :meth:`CommandStage.shape` is finite and within the range limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .actuator import ActuatorModel
from .costmap import Costmap
from .dynamics import BicycleModel, VehicleConfig
from .recovery import leaves_contact, reversing_vehicle


@dataclass(frozen=True)
class StoppingRule:
    """The collision monitor's test of a command: held for ``reaction_time``, then braked at
    ``decel`` to a stop with the steering held, rolled out on ``vehicle`` every ``dt``. One rule
    for the monitor (one command) and the planner's ``cost.lambda_monitor`` term (a batch of
    first controls), so both judge a command alike."""

    vehicle: VehicleConfig
    reaction_time: float
    decel: float  # m/s^2; inf: the ideal actuator stops at once
    dt: float

    @cached_property
    def model(self) -> BicycleModel:
        return BicycleModel(self.vehicle, self.dt)

    def paths(self, pose: np.ndarray, commands: np.ndarray) -> np.ndarray:
        """(B, N, 3) stopping paths of ``commands`` (B, 2) from ``pose``; a slower command's path
        ends in its stop repeated (as long as the fastest one's)."""
        commands = np.asarray(commands, dtype=float).reshape(-1, 2)
        speed = commands[:, 0]
        reaction = max(1, math.ceil(self.reaction_time / self.dt))
        finite = math.isfinite(self.decel)
        braking = math.ceil(float(np.abs(speed).max()) / (self.decel * self.dt)) if finite and speed.size else 0
        braked = np.sign(speed)[:, None] * np.maximum(
            np.abs(speed)[:, None] - self.decel * self.dt * np.arange(1, braking + 1)[None, :], 0.0)
        speeds = np.concatenate([np.repeat(speed[:, None], reaction, axis=1), braked], axis=1)
        controls = np.stack([speeds, np.repeat(commands[:, 1:], speeds.shape[1], axis=1)], axis=-1)
        return self.model.rollout(np.asarray(pose, float), controls)[:, 1:]

    def collides(self, pose: np.ndarray, commands: np.ndarray, costmap: Costmap, margin: float = 0.0) -> np.ndarray:
        """(B,) bool: the stopping path of each command meets a mapped obstacle (the monitor's
        test), or with ``margin`` > 0 comes closer to one than ``margin`` metres."""
        return costmap.near(self.paths(pose, commands), margin).any(axis=1)


@dataclass(frozen=True)
class ShapedCommand:
    command: np.ndarray  # (2,) [v, delta] to publish
    acceleration: float  # m/s^2 magnitude of the speed change limit in force (AckermannDrive)
    steering_rate: float  # rad/s limit in force (AckermannDrive steering_angle_velocity)
    emergency: bool  # braking at emergency_decel (monitor or e-stop)
    reason: str = ""  # why the request was overridden ("" = published as requested)


class CommandStage:
    def __init__(self, vehicle: VehicleConfig, period: float, model_dt: float, safety_time: float = 0.0,
                 reverse_speed: float = 0.0) -> None:
        self.vehicle = vehicle
        self.period = float(period)
        self.model_dt = float(model_dt)
        self.safety_time = float(safety_time)
        self.actuator = ActuatorModel(vehicle, model_dt)
        # The range of what may be executed: the vehicle's, or reaching back to -reverse_speed
        # for a recovery of a forward-only planner (prediction and monitor roll out with it).
        self.motion_vehicle = reversing_vehicle(vehicle, reverse_speed)
        self.reverse_actuator = ActuatorModel(self.motion_vehicle, model_dt)
        # finer than the controller: the footprint must not skip a wall; braked at max_decel,
        # not emergency_decel (the module docstring says why)
        self.rule = StoppingRule(self.motion_vehicle, self.safety_time,
                                 vehicle.max_decel if vehicle.actuator_limits else math.inf, 0.5 * self.model_dt)
        self.previous = np.zeros(2)  # the command published last
        # The speed the truck may still have (signed): the published speed, or, where that fell
        # faster than max_decel (emergency braking), the speed slowed at max_decel only.
        self.rolling = 0.0
        self.emergency_stops = 0

    def reset(self, command: np.ndarray | None = None, rolling: float | None = None) -> None:
        """``command`` was published last, outside this stage (the node's watchdog zeros, an
        e-stop, a retune's new stage); None: at rest. The truck may still roll as after any
        publication (``rolling_speed``), or at ``rolling`` when that is known (a retune)."""
        if command is None:
            self.previous, self.rolling = np.zeros(2), 0.0
            return
        command = np.asarray(command, float).copy()
        if rolling is not None:
            self.rolling = float(rolling)
        elif not np.array_equal(command, self.previous):  # the same command again publishes nothing new
            self.rolling = self.rolling_speed(command[0])
        self.previous = command

    def rolling_speed(self, speed: float) -> float:
        """The speed the truck may have once ``speed`` is published after the previous command:
        ``speed``, unless the truck cannot be counted on to have slowed that much (it brakes at
        ``max_decel``, whatever was commanded); then the slowest it may be, in its direction."""
        if not self.vehicle.actuator_limits:
            return float(speed)  # the ideal actuator: the command is the speed
        slowest = max(abs(self.rolling) - self.vehicle.max_decel * self.period, 0.0)
        if slowest == 0.0 or (abs(speed) >= slowest and speed * self.rolling >= 0.0):
            return float(speed)
        return math.copysign(slowest, self.rolling)

    def shape(self, requested: np.ndarray, pose: np.ndarray | None = None, costmap: Costmap | None = None,
              e_stop: bool = False, stop: bool = False, recovering: bool = False) -> ShapedCommand:
        """The command to publish for ``requested``; ``stop``: an ordinary stop (no goal, stale
        input, goal reached, no solution), braked at max_decel on the arc it is on (steering held);
        ``recovering``: a recovery's reverse command, within ``-reverse_speed`` (see the module)."""
        requested = np.asarray(requested, dtype=float)
        reason = ""
        if requested.shape != (2,) or not np.isfinite(requested).all():
            requested, reason, stop = np.zeros(2), "non-finite command replaced by a stop", True
        if stop:
            requested = np.array([0.0, self.previous[1]])
        emergency = e_stop
        if e_stop:
            reason = "e-stop"
        actuator = self.reverse_actuator if recovering or self.previous[0] < 0.0 else self.actuator
        if not recovering and self.previous[0] < 0.0 and self.vehicle.speed_low >= 0.0:
            requested = np.array([max(requested[0], 0.0), requested[1]])  # only a recovery reverses
        command = actuator.feasible_step(self.previous, requested, self.period)
        if (not emergency and self.safety_time > 0 and pose is not None and costmap is not None
                and self._monitor_brakes(pose, command, costmap, recovering)):
            emergency, reason = True, f"collision monitor: braking at {self.vehicle.emergency_decel:g} m/s^2"
        if emergency:
            self.emergency_stops += 1
            stop = np.array([0.0, self.previous[1]])  # brake with the steering held
            command = actuator.feasible_step(self.previous, stop, self.period, decel=self.vehicle.emergency_decel)
        accel = self._acceleration_limit(command, emergency)
        self.rolling = self.rolling_speed(command[0])
        self.previous = command
        return ShapedCommand(command, accel, self.vehicle.max_steer_rate, emergency, reason)

    def refuses(self, pose: np.ndarray, requested: np.ndarray, costmap: Costmap) -> bool:
        """Would the monitor brake instead of publishing ``requested`` now? (No state changes.)"""
        if self.safety_time <= 0:
            return False
        command = self.actuator.feasible_step(self.previous, np.asarray(requested, float), self.period)
        return self._monitor_brakes(pose, command, costmap)

    def _monitor_brakes(self, pose: np.ndarray, command: np.ndarray, costmap: Costmap,
                        recovering: bool = False) -> bool:
        """The monitor's test of ``command``: the stopping path from the speed the truck may have
        once it is published (``rolling_speed``), with its steering, meets a mapped obstacle."""
        moving = np.array([self.rolling_speed(command[0]), command[1]])
        return bool(moving[0] != 0.0 and self.stopping_path_collides(pose, moving, costmap, recovering))

    def stopping_path_collides(self, pose: np.ndarray, command: np.ndarray, costmap: Costmap,
                               recovering: bool = False) -> bool:
        """Would ``command``, held for ``safety_time`` and then braked at ``max_decel`` with the
        steering held, put the footprint on a mapped obstacle? A recovery stopped against an
        obstacle may back out of the contact (``recovery.leaves_contact``), no more."""
        hits = costmap.collides(self.stopping_path(pose, command))
        return not leaves_contact(hits, end_free=False) if recovering else bool(hits.any())

    def stopping_path(self, pose: np.ndarray, command: np.ndarray) -> np.ndarray:
        """The states (N, 3) the monitor checks for ``command`` from ``pose``: held for
        ``safety_time``, then braked at ``max_decel`` (not ``emergency_decel``: the module
        docstring says why) to a stop, the steering held (``self.rule``)."""
        return self.rule.paths(pose, np.asarray(command, float)[None])[0]

    def planner_rule(self) -> StoppingRule | None:
        """The rule for the planner's ``cost.lambda_monitor`` term (None: the monitor is off)."""
        return self.rule if self.safety_time > 0 else None

    def _acceleration_limit(self, command: np.ndarray, emergency: bool) -> float:
        if emergency:
            return self.vehicle.emergency_decel
        return self.vehicle.max_accel if abs(command[0]) > abs(self.previous[0]) else self.vehicle.max_decel


def command_figures(commands: np.ndarray, period: float) -> dict:
    """What a sequence of published commands (M, 2), one per period from standstill, asks of the
    actuators: peak acceleration and deceleration (m/s^2), peak steering rate (rad/s) and the
    mean |steering change| per cycle (deg). The benchmarks and replay report these."""
    commands = np.asarray(commands, dtype=float).reshape(-1, 2)
    if len(commands) == 0:
        return {"peak_accel": 0.0, "peak_decel": 0.0, "peak_steer_rate": 0.0, "mean_steer_change_deg": 0.0}
    change = np.diff(np.vstack([np.zeros((1, 2)), commands]), axis=0)
    return {"peak_accel": round(float(max(change[:, 0].max(), 0.0) / period), 3),
            "peak_decel": round(float(max(-change[:, 0].min(), 0.0) / period), 3),
            "peak_steer_rate": round(float(np.abs(change[:, 1]).max() / period), 3),
            "mean_steer_change_deg": round(float(np.degrees(np.abs(change[1:, 1]).mean())) if len(change) > 1 else 0.0, 3)}
