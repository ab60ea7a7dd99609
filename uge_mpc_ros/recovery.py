"""What to do when the truck cannot go on toward the goal, ROS-free (the role of Nav2's BackUp).

A short, bounded escape: backing up straight for ``reverse_s`` at ``speed``, only if the way
back is free on the local map (the footprint along the whole way, not a point). Two triggers:

- ``no_solution``: after ``after_s`` of consecutive ``no_solution`` cycles; a feasible plan ends
  that escape at once;
- a hold (``on_hold``): the truck has stood (or crept, below 0.2 m/s) for ``after_s`` while
  driving to the goal and the plan cannot move it (the collision monitor refuses its command, or
  the plan asks less). The planner thinks such plans feasible, so a feasible plan does not end this
  escape: it runs its ``reverse_s`` unless the way back becomes blocked.

Reversing needs ``vehicle.allow_reverse`` with ``v_min`` < 0 (which then bounds the speed) or, for a planner
that is forward-only, ``reverse`` (``recovery_reverse``): the escape alone may then command
``-speed``, as Nav2's BackUp reverses a robot whose planner never does. After ``attempts``
escapes for the same goal, or when the way back is blocked, the status is ``stuck``: held at
zero until a plan is feasible (and, for a hold, movable) again or a new goal comes. Without any
way to reverse, a persistent no_solution is ``stuck`` and a hold changes nothing (the paper's
forward-only truck, as before).

``steer`` (``recovery_steer``) makes the escape the reverse leg of a K-turn: besides straight back,
it tries both full locks and takes the free way back after which the truck faces the goal best
(the navigator's ``rank``: the goal distance, by the cost's own measure, of the point one turning
radius ahead of where the way back ends). Backing straight out of a pocket whose way on needs a
turn returns the truck to the same pose facing the same wall; a forward-only planner cannot turn it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .costmap import Costmap
from .dynamics import BicycleModel, VehicleConfig

_NS = 1_000_000_000
NO_SOLUTION_CAUSE, HOLD_CAUSE = "no_solution", "hold"


@dataclass(frozen=True)
class RecoveryConfig:
    after_s: float = 1.0  # s of consecutive no_solution (or of a hold) before recovering; 0 = never
    reverse_s: float = 1.0  # s of backing up per attempt
    speed: float = 0.3  # m/s backwards (limited by the vehicle's v_min when it may reverse)
    attempts: int = 2  # escapes per goal before "stuck"
    reverse: bool = False  # the escape may reverse although vehicle.allow_reverse is false
    on_hold: bool = True  # also escape from a hold (only acts when the truck can reverse)
    steer: bool = False  # the escape may back up on full lock to turn toward the goal (module docstring)

    def __post_init__(self) -> None:
        if not (0.0 <= self.after_s <= 60.0):
            raise ValueError(f"recovery_after={self.after_s!r} s must be in [0, 60]")
        if not (0.0 < self.reverse_s <= 10.0):
            raise ValueError(f"recovery_time={self.reverse_s!r} s must be in (0, 10]")
        if not (0.0 < self.speed <= 5.0):
            raise ValueError(f"recovery_speed={self.speed!r} m/s must be in (0, 5]")
        if not (0 <= self.attempts <= 100):
            raise ValueError(f"recovery_attempts={self.attempts!r} must be in [0, 100]")
        for name in ("reverse", "on_hold", "steer"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"recovery_{name}={getattr(self, name)!r} must be true or false")


@dataclass(frozen=True)
class Action:
    kind: str  # "wait" (zero, still counting), "reverse" (command below), "stuck" (zero, hold)
    command: np.ndarray
    note: str = ""
    started: bool = False  # this reverse begins an escape (counted per trigger by the navigator)


def reverse_command(config: RecoveryConfig, vehicle: VehicleConfig) -> np.ndarray:
    """The escape's command: -speed (bounded by v_min when the vehicle may reverse; else by
    v_max, the one speed limit a forward-only truck has), or zero when it may not and
    ``config.reverse`` is off."""
    if vehicle.speed_low < 0.0:  # allow_reverse with v_min < 0 (allow_reverse with v_min 0 plans forward only)
        return np.array([max(-config.speed, vehicle.speed_low), 0.0])
    # recovery_speed is range-checked alone, and v_max can be set below it
    return np.array([-min(config.speed, vehicle.v_max) if config.reverse else 0.0, 0.0])


def reversing_vehicle(vehicle: VehicleConfig, speed: float) -> VehicleConfig:
    """``vehicle`` with the range of a recovery that may reverse at ``speed`` although the
    vehicle may not (its rollouts would otherwise clip the reverse command to a standstill)."""
    if vehicle.speed_low < 0.0 or speed <= 0.0:  # it reverses itself (v_min bounds it), or need not
        return vehicle
    return replace(vehicle, allow_reverse=True, v_min=min(vehicle.v_min, -min(float(speed), vehicle.v_max)))


# rank(poses (N, 3)) -> (N,): lower is a better pose to drive on from (the navigator's measure).
Rank = Callable[[np.ndarray], np.ndarray]


def escape_commands(config: RecoveryConfig, vehicle: VehicleConfig) -> list[np.ndarray]:
    """The ways back an escape may take, straight first: with ``steer``, both full locks too."""
    straight = reverse_command(config, vehicle)
    if not config.steer or straight[0] >= 0.0:
        return [straight]
    return [straight] + [np.array([straight[0], side * vehicle.max_steer]) for side in (1.0, -1.0)]


def ahead(poses: np.ndarray, distance: float) -> np.ndarray:
    """Poses (N, 3) moved ``distance`` along their heading: where each one's nose points."""
    poses = np.asarray(poses, dtype=float)
    return poses + distance * np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2]), np.zeros(len(poses))], axis=1)


class Recovery:
    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """A new goal or a new odometry track: a fresh start."""
        self.attempts = 0
        self.cause: str | None = None  # what started the escape under way
        self._command = np.zeros(2)  # the escape's command (its way back), set when one starts
        self.solved()

    def solved(self) -> None:
        """A feasible plan: a no_solution escape ends, the no-solution clock restarts (an escape
        from a hold runs on: see :meth:`held`)."""
        self._since_ns: int | None = None
        if self.cause != HOLD_CAUSE:
            self._reverse_until_ns: int | None = None
            self.cause = None

    @property
    def escaping_hold(self) -> bool:
        """An escape from a hold is under way."""
        return self.cause == HOLD_CAUSE and self._reverse_until_ns is not None

    def no_solution(self, now_ns: int, config: RecoveryConfig, vehicle: VehicleConfig, dt: float,
                    pose: np.ndarray, costmap: Costmap, rank: Rank | None = None) -> Action:
        zero = np.zeros(2)
        if self._since_ns is None:
            self._since_ns = now_ns
        if self._reverse_until_ns is not None:
            action = self._continue(now_ns, config, vehicle, dt, pose, costmap)
            if action is not None:
                return action
            self._since_ns = now_ns  # done: try planning again, count afresh
        waited = (now_ns - self._since_ns) / _NS
        if config.after_s == 0.0 or waited < config.after_s:
            return Action("wait", zero)
        return self._escape(now_ns, config, vehicle, dt, pose, costmap, NO_SOLUTION_CAUSE,
                            f"no solution for {waited:.1f} s", rank)

    def held(self, now_ns: int, held_s: float, why: str, config: RecoveryConfig, vehicle: VehicleConfig,
             dt: float, pose: np.ndarray, costmap: Costmap, rank: Rank | None = None) -> Action | None:
        """The truck has been held (standing, or creeping below the navigator's hold speed)
        ``held_s`` s while driving to the goal and its plan cannot move it (``why``). An escape from a hold under way goes on; else one starts after
        ``after_s``. None: nothing to do (not yet, off, or no way to reverse): the plan drives."""
        if self.escaping_hold:
            action = self._continue(now_ns, config, vehicle, dt, pose, costmap)
            if action is not None:
                return action
        if (config.after_s == 0.0 or not config.on_hold or held_s < config.after_s
                or reverse_command(config, vehicle)[0] >= 0.0):
            return None
        return self._escape(now_ns, config, vehicle, dt, pose, costmap, HOLD_CAUSE, f"{why} for {held_s:.1f} s",
                            rank)

    def _continue(self, now_ns: int, config: RecoveryConfig, vehicle: VehicleConfig, dt: float,
                  pose: np.ndarray, costmap: Costmap) -> Action | None:
        """The escape under way: reversing while its time lasts and the rest of the way back is
        free; None when it is over."""
        if now_ns < self._reverse_until_ns:
            command = self._command
            if _clear_behind(pose, command, (self._reverse_until_ns - now_ns) / _NS,
                             reversing_vehicle(vehicle, config.speed), dt, costmap):
                return Action("reverse", command, "recovery: reversing")
            self._reverse_until_ns, self.cause = None, None
            return Action("stuck", np.zeros(2), "stuck: the way back is blocked on the local map")
        self._reverse_until_ns, self.cause = None, None
        return None

    def _escape(self, now_ns: int, config: RecoveryConfig, vehicle: VehicleConfig, dt: float, pose: np.ndarray,
                costmap: Costmap, cause: str, why: str, rank: Rank | None = None) -> Action:
        zero = np.zeros(2)
        if self.attempts >= config.attempts:
            return Action("stuck", zero, f"stuck: {why} after {self.attempts} recoveries")
        if reverse_command(config, vehicle)[0] >= 0.0:
            return Action("stuck", zero, f"stuck: {why} and reversing is not allowed (recovery_reverse is false "
                                         f"and vehicle.allow_reverse false or vehicle.v_min 0)")
        reversing = reversing_vehicle(vehicle, config.speed)
        ways = [(c, end) for c in escape_commands(config, vehicle)
                for free, end in [_way_back(pose, c, config.reverse_s, reversing, dt, costmap)] if free]
        if not ways:
            return Action("stuck", zero, f"stuck: {why} and the way back is blocked")
        command = ways[0][0]
        if rank is not None and len(ways) > 1:
            scores = np.asarray(rank(np.stack([end for _, end in ways])), dtype=float)
            scores = np.where(np.isnan(scores), np.inf, scores)
            best = int(np.argmin(scores))  # ties (and all inf) keep the first: straight back
            command = ways[best][0] if scores[best] < scores[0] else command
        self.attempts += 1
        self.cause = cause
        self._command = command
        self._reverse_until_ns = now_ns + int(config.reverse_s * _NS)
        turn = "" if command[1] == 0.0 else f", steering {'left' if command[1] > 0 else 'right'}"
        return Action("reverse", command, f"recovery {self.attempts}/{config.attempts}: reversing "
                                          f"{config.reverse_s:g} s at {-command[0]:g} m/s{turn} after {why}", started=True)


def _clear_behind(pose: np.ndarray, command: np.ndarray, horizon: float, vehicle: VehicleConfig, dt: float,
                  costmap: Costmap) -> bool:
    """Is backing up with ``command`` for ``horizon`` s free on the map? A footprint already in
    contact may move out of it (the hits must be a prefix that ends before the last state)."""
    return _way_back(pose, command, horizon, vehicle, dt, costmap)[0]


def _way_back(pose: np.ndarray, command: np.ndarray, horizon: float, vehicle: VehicleConfig, dt: float,
              costmap: Costmap) -> tuple[bool, np.ndarray]:
    """(free, end pose) of backing up with ``command`` for ``horizon`` s (see _clear_behind)."""
    steps = max(1, math.ceil(horizon / dt))
    model = BicycleModel(vehicle, horizon / steps)
    states = model.rollout(np.asarray(pose, float), np.broadcast_to(model.clip(command), (1, steps, 2)))[0]
    return leaves_contact(costmap.collides(states)), states[-1]


def leaves_contact(hits: np.ndarray, end_free: bool = True) -> bool:
    """Collision flags along a way back: free, or in contact only at its start (a footprint
    stopped against an obstacle may back out of it; once free it must stay free). ``end_free``:
    the way must also end free (the whole escape; the monitor's short stopping path need not)."""
    hits = np.asarray(hits, bool)
    if hits.size == 0 or not hits.any():
        return True
    if hits.all():
        return not end_free and bool(hits[0])
    if hits[-1]:
        return False
    free = np.flatnonzero(~hits)
    return bool(hits[free[0]:].sum() == 0)
