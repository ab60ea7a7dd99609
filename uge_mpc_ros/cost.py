"""The trajectory cost of the paper (eq. cost_function_unified) as a sum of terms, vectorised over a batch.

J = sum_{t <= end} C_state(x_t) + lambda_u sum_{t < end} C_u(u_t), where ``end`` is the first
state inside the goal region (radius ``goal_radius - goal_margin``: cost accumulation stops there;
its C_state is the terminal cost) or T. C_state is lambda_obs C_obs + lambda_dist ||p_t - p_goal||
before the first colliding state, and lambda_obs C_collided + lambda_dist d_c from it on, with d_c
frozen at that state. The distance is the paper's straight line, or with ``goal_distance="geodesic"`` the cost-to-go
through the costmap (cost_to_go.py); the goal test is always the straight line.

In the spirit of Nav2's critics (without plugin loading), each part is a term that returns a
(B, T+1) array, entry t being what state t (or the control u_{t-1} that leads to it) costs:

- :class:`ObstacleTerm`: lambda_obs C_obs(x_t);
- :class:`GoalDistanceTerm`: lambda_dist times the straight-line or geodesic distance;
- :class:`SmoothnessTerm`: lambda_u ||(u_{t-1} - u_{t-2}) / scale||^2 (the action regulariser);
- :class:`BrakingTerm`: lambda_brake C_obs of the footprint one stopping distance ahead of x_t
  (not in the paper; 0 in its tables): a plan the truck could not stop on is costed before the
  collision monitor has to stop it;
- :class:`MonitorTerm`: lambda_monitor once for a sample whose first control the collision
  monitor would brake (its stopping path meets a mapped obstacle; not in the paper, 0 in its
  tables): the plan picks a first command the monitor passes where one is at hand;
- :class:`TimeTerm`: lambda_time at every state (not in the paper, 0 in its tables): with the
  goal stop, reaching the goal within the horizon pays lambda_time per state it saves;
- :class:`ApproachTerm`: lambda_approach times the squared planned speed above the navigator's
  goal-approach cap (not in the paper, 0 in its tables): plans slow down near the goal as the
  published commands will.

The trajectory-level rules (:func:`trajectory_rules`: the collision latch and the goal stop)
are applied once, on top of all terms: from the first colliding state on each term takes its
``after_collision`` value (or keeps its own, for the smoothness term), and only the states up to
``end`` count. The per-term sums of a row are :meth:`CostResult.breakdown` (``breakdown=True``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from . import cost_to_go
from .costmap import Costmap
from .param_meta import param

GOAL_DISTANCES = ("euclidean", "geodesic")


@dataclass(frozen=True)
class CostConfig:
    # MPC setting; trajectory optimisation uses 50
    lambda_obs: float = field(default=1e3, metadata=param(
        "weight of the obstacle cost (MPC: 1e3)", range=(0.0, 1e9)))
    lambda_dist: float = field(default=10.0, metadata=param(
        "weight of the distance to the goal", unit="1/m", range=(0.0, 1e9)))
    # action regulariser, 0 in the paper's experiments
    lambda_u: float = field(default=0.0, metadata=param(
        "weight of the control-rate regulariser", range=(0.0, 1e9)))
    # speed-dependent clearance, not in the paper (0: its tables); the vehicle file sets it
    lambda_brake: float = field(default=0.0, metadata=param(
        "weight of the braking-clearance cost: C_obs of the footprint v^2 / (2 max_decel) ahead of each planned "
        "state, so plans slow down where the truck could not stop (0: off, the paper's)", range=(0.0, 1e9)))
    # the collision monitor's rule in the plan, not in the paper (0: its tables); the vehicle file sets it
    lambda_monitor: float = field(default=0.0, metadata=param(
        "cost added once to a sample whose first control the collision monitor would brake (its stopping path, "
        "held safety_time and braked at max_decel, meets a mapped obstacle), so plans choose commands the monitor "
        "passes instead of emergency stops (0: off, the paper's; nothing without safety_time)", range=(0.0, 1e9)))
    # The monitor's stopping path holds the commanded steering; a truck's servo lags it, and a plan
    # that only just passes the monitor's test then met the wall (log-MPPI, gen_mpc_1016: 0.16 m off
    # the approved path at 4 m/s): the term keeps this much more clearance than the monitor asks.
    monitor_margin: float = field(default=0.2, metadata=param(
        "clearance (m) the lambda_monitor term asks of a first control's stopping path beyond the monitor's own "
        "test (which asks none): the monitor does not model the steering servo's lag", unit="m", range=(0.0, 5.0)))
    # The summed distance does not ask for arriving: a plan that stays 0.3 m off the goal for the
    # whole horizon can cost less than a detour that reaches it. A cost per state before the goal
    # makes arriving pay; every plan that misses the goal pays the same, so far from it nothing
    # changes. Session 16: no measurable effect (docs/algorithms-notes.md, "The goal disk in the plan").
    lambda_time: float = field(default=0.0, metadata=param(
        "cost of every planned state before the goal is reached (a time penalty: reaching the goal within the "
        "horizon pays lambda_time per state it saves; 0: off, the paper's)", range=(0.0, 1e9)))
    # The navigator caps the speed near the goal at sqrt(2 max_decel d) after the plan is made, so
    # the plan's pass by the goal was off by ~8 cm and the demo's truck missed the disk by 1.5 cm
    # (docs/algorithms-notes.md, "The goal disk in the plan"): this term plans with the cap.
    # Session 16 at 100: 2 s later to the goal and more loops (same section); off.
    lambda_approach: float = field(default=0.0, metadata=param(
        "weight of the planned speed above the navigator's goal-approach cap sqrt(2 max_decel d), squared (m^2/s^2), "
        "so that plans slow down near the goal as the published commands will; the navigator caps only with "
        "goal_approach and vehicle.actuator_limits on, the term charges whenever it is set (0: off, the paper's)",
        range=(0.0, 1e9)))
    c_collided: float = field(default=1e3, metadata=param(
        "obstacle cost of a collided state (latched)", range=(0.0, 1e9)))
    goal_radius: float = field(default=0.25, metadata=param(
        "goal reached within this distance (m)", unit="m", range=(0.001, 100.0), name="goal_radius"))
    # The real loop ends a little off the plan (the plant's lag, the cycle's delays): a plan that
    # only grazes the goal disk left the demo's truck 0.31 m from the goal, beside a 0.25 m disk,
    # with no forward arc closer (README, session 15). 0: the paper's rule. Session 16: no
    # measurable effect (docs/algorithms-notes.md, "The goal disk in the plan").
    goal_margin: float = field(default=0.0, metadata=param(
        "the plan counts as reaching the goal (and stops costing) only within goal_radius - goal_margin of it, so "
        "it aims this far inside the goal disk; the navigator's arrival test stays goal_radius (0: the paper's)",
        unit="m", range=(0.0, 100.0)))
    goal_distance: str = field(default="euclidean", metadata=param(
        "distance to the goal in the cost: 'euclidean' (the paper's) or 'geodesic' (cost-to-go through the local "
        "costmap)", choices=GOAL_DISTANCES))  # the paper's; "geodesic": cost-to-go around obstacles
    # The grid search knows no heading: gaps a truck fits through straight but cannot turn into
    # look open to it (cost_to_go.py). 0: the footprint circle only (sessions 4-12).
    geodesic_clearance: float = field(default=0.0, metadata=param(
        "geodesic cost-to-go only: cells whose footprint circle comes closer than this (m) to an obstacle are "
        "walls to the search (not to collisions), so gaps narrower than 2 (circle radius + this) are closed; "
        "0: the footprint circle only", unit="m", range=(0.0, 2.0)))

    def __post_init__(self) -> None:
        for name in ("lambda_obs", "lambda_dist", "lambda_u", "lambda_brake", "lambda_monitor", "lambda_time",
                     "lambda_approach", "c_collided"):
            value = getattr(self, name)
            if not (value >= 0 and math.isfinite(value)):
                raise ValueError(f"CostConfig.{name}={value!r} must be a finite number >= 0")
        if not (0.0 <= self.monitor_margin <= 5.0):
            raise ValueError(f"CostConfig.monitor_margin={self.monitor_margin!r} must be in [0, 5] m")
        if not (0.0 <= self.geodesic_clearance <= 2.0):
            raise ValueError(f"CostConfig.geodesic_clearance={self.geodesic_clearance!r} must be in [0, 2] m")
        if not (self.goal_radius > 0 and math.isfinite(self.goal_radius)):
            raise ValueError(f"CostConfig.goal_radius={self.goal_radius!r} must be > 0")
        if not (0.0 <= self.goal_margin < self.goal_radius):
            raise ValueError(f"CostConfig.goal_margin={self.goal_margin!r} must be >= 0 and below "
                             f"goal_radius={self.goal_radius!r} (the plan's goal disk would vanish)")
        if self.goal_distance not in GOAL_DISTANCES:
            raise ValueError(f"CostConfig.goal_distance={self.goal_distance!r}: "
                             f"choose one of {', '.join(GOAL_DISTANCES)}")

    @property
    def plan_goal_radius(self) -> float:
        """The goal disk of the plan's goal stop: ``goal_radius`` less ``goal_margin``."""
        return self.goal_radius - self.goal_margin


# -- what the terms read -----------------------------------------------------------------------
@dataclass
class CostInputs:
    """A batch to cost, with the per-state quantities that terms and rules share (computed once)."""

    states: np.ndarray  # (B, T+1, 3)
    controls: np.ndarray  # (B, T, 2)
    costmap: Costmap
    goal: np.ndarray  # (2,)
    previous_command: np.ndarray | None = None  # (2,) u_{-1}, the command in effect
    footprint: np.ndarray = field(init=False)  # (B, T+1) C_obs in [0, 1]; 1 = collision
    straight: np.ndarray = field(init=False)  # (B, T+1) straight-line distance to the goal

    def __post_init__(self) -> None:
        self.footprint = self.costmap.footprint_cost(self.states)
        dx = self.states[..., 0] - self.goal[0]
        self.straight = np.hypot(dx, self.states[..., 1] - self.goal[1], out=dx)  # one temporary fewer


# -- the terms ---------------------------------------------------------------------------------
class CostTerm(Protocol):
    """One additive part of J. ``weight`` 0 switches it off (it then costs nothing to evaluate)."""

    name: str
    weight: float

    def values(self, inputs: CostInputs) -> np.ndarray:
        """(B, T+1): the cost at each state before the trajectory-level rules; a new array,
        which the sum may overwrite (never an array of ``inputs``)."""
        ...

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> np.ndarray | None:
        """(B,) the value of every state from the first colliding one on (``first_hit`` (B,),
        clipped to T), or None to keep ``values`` there."""
        ...


@dataclass(frozen=True)
class ObstacleTerm:
    """lambda_obs C_obs(x_t); lambda_obs C_collided from the first collision on."""

    weight: float
    c_collided: float
    name: str = "obstacle"

    def values(self, inputs: CostInputs) -> np.ndarray:
        return self.weight * inputs.footprint

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> np.ndarray:
        return np.full(values.shape[0], self.weight * self.c_collided)


@dataclass(frozen=True)
class GoalDistanceTerm:
    """lambda_dist d(p_t, goal), d the straight line or the geodesic cost-to-go; frozen at the
    first colliding state (d_c), so a rollout gains nothing by leaving the wall towards the goal."""

    weight: float
    distance: str = "euclidean"
    clearance: float = 0.0  # m, the geodesic search's (CostConfig.geodesic_clearance)
    name: str = "goal"

    def values(self, inputs: CostInputs) -> np.ndarray:
        if self.distance == "geodesic":
            field = cost_to_go.goal_field(inputs.costmap, inputs.goal, self.clearance)
            return self.weight * field.distance(inputs.states)
        return self.weight * inputs.straight

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> np.ndarray:
        return values[np.arange(values.shape[0]), first_hit]


@dataclass(frozen=True)
class SmoothnessTerm:
    """lambda_u C_u(u_{t-1}) at state t (entry 0 is 0): C_u(u_t) = ||(u_t - u_{t-1}) / scale||^2,
    u_{-1} the command in effect (without one, u_0: the first change is free). Not latched."""

    weight: float
    scale: np.ndarray | None = None  # (2,), default ones
    name: str = "smoothness"

    def values(self, inputs: CostInputs) -> np.ndarray:
        controls = inputs.controls
        batch = controls.shape[0]
        scale = np.ones(2) if self.scale is None else np.asarray(self.scale)
        previous = inputs.previous_command
        first = controls[:, :1] if previous is None else np.broadcast_to(previous, (batch, 1, 2))
        change = (np.diff(controls, axis=1, prepend=first) / scale) ** 2  # (B, T, 2): u_t - u_{t-1}
        out = np.zeros(inputs.states.shape[:2])
        out[:, 1:] = self.weight * change.sum(axis=-1)
        return out

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> None:
        return None


@dataclass(frozen=True)
class BrakingTerm:
    """lambda_brake C_obs of the footprint at x_t moved along its heading by the distance needed
    to stop from the speed that reaches x_t, u_{t-1}[0]^2 / (2 decel) (backwards when reversing);
    entry 0 (the state now) is 0, the collision monitor's. The stop is taken straight ahead, the
    steering held straight while braking: on a curve that reaches further than the truck would
    (the monitor rolls the held steering out). Without a braking limit (decel infinite) it adds
    nothing. Not latched: a trajectory that has collided already costs C_collided."""

    weight: float
    decel: float = math.inf  # the planner's braking, VehicleConfig.max_decel (m/s^2)
    name: str = "braking"

    def values(self, inputs: CostInputs) -> np.ndarray:
        out = np.zeros(inputs.states.shape[:2])
        if not (math.isfinite(self.decel) and self.decel > 0):
            return out
        speed = inputs.controls[..., 0]  # (B, T): the speed that leads to state t + 1
        reach = np.sign(speed) * speed ** 2 / (2.0 * self.decel)
        ahead = inputs.states[:, 1:].copy()
        ahead[..., 0] += reach * np.cos(ahead[..., 2])
        ahead[..., 1] += reach * np.sin(ahead[..., 2])
        out[:, 1:] = self.weight * inputs.costmap.footprint_cost(ahead)
        return out

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> None:
        return None


class StoppingCheck(Protocol):
    """The collision monitor's test (command_stage.StoppingRule)."""

    def collides(self, pose: np.ndarray, commands: np.ndarray, costmap: Costmap, margin: float = 0.0) -> np.ndarray:
        """(B,) bool: the stopping path of each of ``commands`` (B, 2) from ``pose`` meets an
        obstacle, or passes closer to one than ``margin`` metres."""
        ...


@dataclass(frozen=True)
class MonitorTerm:
    """lambda_monitor at entry 1 (what u_0 leads to) of every sample whose first control the
    collision monitor would brake: ``rule`` is the monitor's own test (the command held for
    safety_time, then braked at max_decel with the steering held), applied from the state now.
    Without a rule (the monitor off) it adds nothing. Not latched. The monitor tests the speed
    the truck may still have (``CommandStage.rolling_speed``), the term the planned u_0: they
    differ only just after an emergency stop, when the monitor is the stricter one."""

    weight: float
    rule: StoppingCheck | None = None
    margin: float = 0.0  # m of clearance kept beyond the monitor's own test (CostConfig.monitor_margin)
    name: str = "monitor"

    def values(self, inputs: CostInputs) -> np.ndarray:
        out = np.zeros(inputs.states.shape[:2])
        if self.rule is None or inputs.controls.shape[1] == 0:
            return out
        starts, first = inputs.states[:, 0], inputs.controls[:, 0]
        if (starts == starts[0]).all():  # a batch rolled out from one state: one batched test
            hits = self.rule.collides(starts[0], first, inputs.costmap, self.margin)
        else:
            hits = np.array([self.rule.collides(s, u[None], inputs.costmap, self.margin)[0]
                             for s, u in zip(starts, first)])
        out[:, 1] = self.weight * hits
        return out

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> None:
        return None


@dataclass(frozen=True)
class TimeTerm:
    """lambda_time at every state (entry 0 too): with the goal stop, lambda_time times the number
    of counted states, so a plan that reaches the goal sooner costs less by lambda_time per state;
    the same for every plan that does not reach it. Not latched (it is the same after a collision)."""

    weight: float
    name: str = "time"

    def values(self, inputs: CostInputs) -> np.ndarray:
        return np.full(inputs.states.shape[:2], self.weight)

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> None:
        return None


@dataclass(frozen=True)
class ApproachTerm:
    """lambda_approach max(0, |u_{t-1}[0]| - sqrt(2 decel d(x_{t-1})))^2 at state t (entry 0 is 0):
    the planned speed above the cap the navigator puts on a command sent from x_{t-1}, d the
    straight-line distance to the goal (the navigator's ``goal_approach``). Without a braking
    limit (decel infinite) it adds nothing. Not latched."""

    weight: float
    decel: float = math.inf  # VehicleConfig.max_decel (m/s^2), the cap's
    name: str = "approach"

    def values(self, inputs: CostInputs) -> np.ndarray:
        out = np.zeros(inputs.states.shape[:2])
        if not (math.isfinite(self.decel) and self.decel > 0):
            return out
        cap = np.sqrt(2.0 * self.decel * inputs.straight[:, :-1])  # (B, T): at the state each control starts from
        excess = np.maximum(np.abs(inputs.controls[..., 0]) - cap, 0.0)
        out[:, 1:] = self.weight * excess ** 2
        return out

    def after_collision(self, values: np.ndarray, first_hit: np.ndarray) -> None:
        return None


def cost_terms(config: CostConfig, control_scale: np.ndarray | None = None,
               braking_decel: float = math.inf, stopping: StoppingCheck | None = None) -> tuple[CostTerm, ...]:
    """The terms of ``config`` in the paper's order (the order their values are added in), then
    the braking clearance (``braking_decel``: the vehicle's max_decel) and the monitor's rule
    (``stopping``: the command stage's, None when the monitor is off)."""
    return (ObstacleTerm(config.lambda_obs, config.c_collided),
            GoalDistanceTerm(config.lambda_dist, config.goal_distance, config.geodesic_clearance),
            SmoothnessTerm(config.lambda_u, control_scale),
            BrakingTerm(config.lambda_brake, braking_decel),
            MonitorTerm(config.lambda_monitor, stopping, config.monitor_margin),
            TimeTerm(config.lambda_time),
            ApproachTerm(config.lambda_approach, braking_decel))


# -- the trajectory-level rules ----------------------------------------------------------------
@dataclass
class Rules:
    first_hit: np.ndarray  # (B,) first colliding state, T+1 if none
    reached: np.ndarray  # (B,) bool: enters the goal region before any collision
    end: np.ndarray  # (B,) last state that counts: the goal state, or T
    latched: np.ndarray | None  # (B, T+1) bool: at or after the first collision; None if no row collides
    counted: np.ndarray  # (B, T+1) bool: t <= end


def trajectory_rules(inputs: CostInputs, goal_radius: float) -> Rules:
    """The collision latch and the goal stop. A colliding state in the goal region is a collision."""
    steps = inputs.states.shape[1]
    hit = inputs.footprint >= 1.0
    in_goal = inputs.straight <= goal_radius
    never = steps  # index past the last state
    first_hit = np.where(hit.any(axis=1), hit.argmax(axis=1), never)
    first_goal = np.where(in_goal.any(axis=1), in_goal.argmax(axis=1), never)
    reached = first_goal < first_hit
    end = np.where(reached, first_goal, steps - 1)
    t = np.arange(steps)
    latched = first_hit[:, None] <= t
    return Rules(first_hit, reached, end, latched if latched.any() else None, t <= end[:, None])


# -- the sum -----------------------------------------------------------------------------------
@dataclass
class TermPart:
    """One term's (B, T+1) values before the rules, and its (B,) value from the first collision on."""

    values: np.ndarray
    frozen: np.ndarray | None  # None: no row collides, or the term is not latched


@dataclass
class CostResult:
    total: np.ndarray  # (B,) J per trajectory
    collided: np.ndarray  # (B,) bool: some state (before reaching the goal) collides
    reached: np.ndarray  # (B,) bool: enters the goal region before any collision
    end_index: np.ndarray  # (B,) last state that counts (goal state or T)
    min_goal_distance: np.ndarray  # (B,) over the counted states
    # With ``breakdown=True`` only (the plan's, once per cycle): per term its part (None: weight
    # 0) and the rules' masks. Not kept for the sample batches: holding every term's (B, T+1)
    # array measured 0.3-0.7 ms slower per 512 x 81 batch (fresh pages for each allocation).
    parts: dict[str, TermPart | None] | None = None
    latched: np.ndarray | None = None
    counted: np.ndarray | None = None

    def breakdown(self, row: int = 0) -> dict[str, float]:
        """{term name: its share of ``total[row]``}; the shares add up to it (to round-off)."""
        if self.parts is None:
            raise ValueError("this cost was computed without breakdown=True")
        out = {}
        for name, part in self.parts.items():
            if part is None:
                out[name] = 0.0
                continue
            values = part.values[row]
            if part.frozen is not None:
                values = np.where(self.latched[row], part.frozen[row], values)
            out[name] = float(np.where(self.counted[row], values, 0.0).sum())
        return out


def evaluate_terms(inputs: CostInputs, terms: tuple[CostTerm, ...], goal_radius: float,
                   breakdown: bool = False) -> CostResult:
    """J of ``inputs`` as the sum of ``terms`` under the trajectory-level rules.

    Per state the latched terms are added in order and the latch replaces their sum by the sum
    of their frozen values (one pass over the batch, not one per term); terms that keep their
    values after a collision are added after it."""
    rules = trajectory_rules(inputs, goal_radius)
    first_hit = None if rules.latched is None else np.minimum(rules.first_hit, inputs.states.shape[1] - 1)
    stage = frozen_sum = kept = None
    parts: dict[str, TermPart | None] | None = {} if breakdown else None
    for term in terms:
        if term.weight == 0:  # adds exactly nothing: skip the work
            if parts is not None:
                parts[term.name] = None
            continue
        values = term.values(inputs)
        frozen = None if first_hit is None else term.after_collision(values, first_hit)
        if parts is not None:
            parts[term.name] = TermPart(values, frozen)
        # Sums accumulate in place into the first term's own array (a copy if the breakdown keeps
        # it): the same values as np.where and +, elementwise in the same order, with few
        # full-batch allocations (each one more measured 0.3 ms per 512 x 81 batch in page faults).
        own = values if parts is None else values.copy()
        if first_hit is not None and frozen is None:
            if kept is None:
                kept = own
            else:
                kept += values
            continue
        if stage is None:
            stage = own
        else:
            stage += values
        if frozen is not None:
            frozen_sum = frozen if frozen_sum is None else frozen_sum + frozen
    values = own = None  # free the last term's array before the masks' temporaries
    if stage is None:
        stage = np.zeros(inputs.states.shape[:2])
    if frozen_sum is not None:
        np.copyto(stage, frozen_sum[:, None], where=rules.latched)
    if kept is not None:
        stage += kept
    np.copyto(stage, 0.0, where=~rules.counted)
    total = stage.sum(axis=1)
    min_dist = np.where(rules.counted, inputs.straight, np.inf).min(axis=1)
    # Only counted states can collide: a wall met after the goal is not the trajectory's (and
    # trajopt's success test, reached and not collided, must not fail on it).
    if parts is None:
        return CostResult(total, rules.first_hit <= rules.end, rules.reached, rules.end, min_dist)
    return CostResult(total, rules.first_hit <= rules.end, rules.reached, rules.end, min_dist,
                      parts, rules.latched, rules.counted)


def trajectory_cost(
    states: np.ndarray,
    controls: np.ndarray,
    costmap: Costmap,
    goal: np.ndarray,
    config: CostConfig,
    control_scale: np.ndarray | None = None,
    previous_command: np.ndarray | None = None,
    breakdown: bool = False,
    braking_decel: float = math.inf,
    stopping: StoppingCheck | None = None,
) -> CostResult:
    """Cost of states (B, T+1, 3) driven by controls (B, T, 2) towards goal (2,).

    ``control_scale`` (2,) normalises the smoothness regulariser C_u(u_t) = ||(u_t - u_{t-1}) /
    scale||^2, with u_{-1} = ``previous_command`` (the command in effect; default: u_0, so the
    first change is free), summed over the counted steps. ``breakdown``: keep what
    :meth:`CostResult.breakdown` needs. ``braking_decel``: the deceleration of the braking
    clearance (VehicleConfig.max_decel; the term is off with ``lambda_brake`` 0). ``stopping``: the
    collision monitor's test for ``lambda_monitor`` (None: that term adds nothing).
    """
    inputs = CostInputs(states, controls, costmap, goal, previous_command)
    return evaluate_terms(inputs, cost_terms(config, control_scale, braking_decel, stopping), config.plan_goal_radius,
                          breakdown)

