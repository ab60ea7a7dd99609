"""The trajectory cost of the paper (eq. cost_function_unified), vectorised over a batch.

J = sum_{t <= end} C_state(x_t) + lambda_u sum_{t < end} C_u(u_t), where ``end`` is the first
state inside the goal region (cost accumulation stops there; its C_state is the terminal cost)
or T. C_state is lambda_obs C_obs + lambda_dist ||p_t - p_goal|| before the first colliding
state, and lambda_obs C_collided + lambda_dist d_c from it on, with d_c frozen at that state.
The distance is the paper's straight line, or with ``goal_distance="geodesic"`` the cost-to-go
through the costmap (cost_to_go.py); the goal test is always the straight line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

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
    c_collided: float = field(default=1e3, metadata=param(
        "obstacle cost of a collided state (latched)", range=(0.0, 1e9)))
    goal_radius: float = field(default=0.25, metadata=param(
        "goal reached within this distance (m)", unit="m", range=(0.001, 100.0), name="goal_radius"))
    goal_distance: str = field(default="euclidean", metadata=param(
        "distance to the goal in the cost: 'euclidean' (the paper's) or 'geodesic' (cost-to-go through the local "
        "costmap)", choices=GOAL_DISTANCES))  # the paper's; "geodesic": cost-to-go around obstacles

    def __post_init__(self) -> None:
        for name in ("lambda_obs", "lambda_dist", "lambda_u", "c_collided"):
            value = getattr(self, name)
            if not (value >= 0 and math.isfinite(value)):
                raise ValueError(f"CostConfig.{name}={value!r} must be a finite number >= 0")
        if not (self.goal_radius > 0 and math.isfinite(self.goal_radius)):
            raise ValueError(f"CostConfig.goal_radius={self.goal_radius!r} must be > 0")
        if self.goal_distance not in GOAL_DISTANCES:
            raise ValueError(f"CostConfig.goal_distance={self.goal_distance!r}: "
                             f"choose one of {', '.join(GOAL_DISTANCES)}")


@dataclass
class CostResult:
    total: np.ndarray  # (B,) J per trajectory
    collided: np.ndarray  # (B,) bool: some state (before reaching the goal) collides
    reached: np.ndarray  # (B,) bool: enters the goal region before any collision
    end_index: np.ndarray  # (B,) last state that counts (goal state or T)
    min_goal_distance: np.ndarray  # (B,) over the counted states


def trajectory_cost(
    states: np.ndarray,
    controls: np.ndarray,
    costmap: Costmap,
    goal: np.ndarray,
    config: CostConfig,
    control_scale: np.ndarray | None = None,
    previous_command: np.ndarray | None = None,
) -> CostResult:
    """Cost of states (B, T+1, 3) driven by controls (B, T, 2) towards goal (2,).

    ``control_scale`` (2,) normalises the smoothness regulariser C_u(u_t) = ||(u_t - u_{t-1}) /
    scale||^2, with u_{-1} = ``previous_command`` (the command in effect; default: u_0, so the
    first change is free), summed over the counted steps.
    """
    batch, steps = states.shape[0], states.shape[1]
    obs = costmap.footprint_cost(states)
    straight = np.hypot(states[..., 0] - goal[0], states[..., 1] - goal[1])
    dist = straight
    if config.goal_distance == "geodesic":
        dist = cost_to_go.goal_field(costmap, goal).distance(states)
    hit = obs >= 1.0
    in_goal = straight <= config.goal_radius
    never = steps  # index past the last state
    first_hit = np.where(hit.any(axis=1), hit.argmax(axis=1), never)
    first_goal = np.where(in_goal.any(axis=1), in_goal.argmax(axis=1), never)
    reached = first_goal < first_hit  # a colliding state in the goal region is a collision
    end = np.where(reached, first_goal, steps - 1)

    t = np.arange(steps)
    stage = config.lambda_obs * obs + config.lambda_dist * dist
    latched = first_hit[:, None] <= t
    if latched.any():
        d_c = dist[np.arange(batch), np.minimum(first_hit, steps - 1)]
        frozen = config.lambda_obs * config.c_collided + config.lambda_dist * d_c
        stage = np.where(latched, frozen[:, None], stage)
    counted = t <= end[:, None]
    total = np.where(counted, stage, 0.0).sum(axis=1)

    if config.lambda_u > 0:
        scale = np.ones(2) if control_scale is None else np.asarray(control_scale)
        first = controls[:, :1] if previous_command is None else np.broadcast_to(previous_command, (batch, 1, 2))
        change = (np.diff(controls, axis=1, prepend=first) / scale) ** 2  # (B, T, 2): u_t - u_{t-1}
        total = total + config.lambda_u * np.where(t[:-1] < end[:, None], change.sum(axis=-1), 0.0).sum(axis=1)

    min_dist = np.where(counted, straight, np.inf).min(axis=1)
    # Only counted states can collide: a wall met after the goal is not the trajectory's (and
    # trajopt's success test, reached and not collided, must not fail on it).
    return CostResult(total, first_hit <= end, reached, end, min_dist)
