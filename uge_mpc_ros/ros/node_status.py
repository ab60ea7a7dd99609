"""The controller node's bookkeeping that needs no ROS: the e-stop latch, the goal's status,
the diagnostic level of a cycle and the 1 Hz summary. Kept apart from the node so that each
rule is tested directly (test/ros/test_ros_node_status.py) and the node stays a thin shell."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

# DiagnosticStatus levels (diagnostic_msgs defines them as bytes; plain ints here).
OK, WARN, ERROR = 0, 1, 2
LEVEL_NAMES = {OK: "OK", WARN: "WARN", ERROR: "ERROR"}
# Statuses with which the truck is held by something an operator must act on ...
ERROR_STATUSES = frozenset({"e_stop", "stuck", "error", "stalled"})
# ... and those where it waits for input that should come by itself.
WARN_STATUSES = frozenset({"stale_odom", "stale_scan", "waiting", "no_solution", "recovering", "inactive"})


def level_of(status: str, deadline_miss: bool = False, faults: int = 0) -> int:
    """OK / WARN / ERROR of one cycle: ERROR while a fault, the e-stop or ``stuck`` holds the
    truck; WARN for stale or missing input, no feasible plan, an overrun or refused input."""
    if status in ERROR_STATUSES:
        return ERROR
    if status in WARN_STATUSES or deadline_miss or faults:
        return WARN
    return OK


@dataclass
class EStop:
    """A latched stop from two inputs: the ``~/enable`` service and the ``e_stop`` topic.
    Either may stop; the truck drives only when both allow it. Each input is released only
    by itself (a topic ``false`` does not undo a service stop, and vice versa)."""

    by_service: bool = False
    by_topic: bool = False

    @property
    def active(self) -> bool:
        return self.by_service or self.by_topic

    def set(self, source: str, stop: bool) -> bool:
        """Record a request from ``source`` ("service" | "topic"); True if ``active`` changed."""
        before = self.active
        if source == "service":
            self.by_service = bool(stop)
        elif source == "topic":
            self.by_topic = bool(stop)
        else:
            raise ValueError(f"unknown e-stop source {source!r}")
        return self.active != before

    def describe(self) -> str:
        held = [name for name, on in (("~/enable", self.by_service), ("e_stop", self.by_topic)) if on]
        return f"stopped by {' and '.join(held)}" if held else "released (driving allowed)"


GOAL_NONE, GOAL_ACTIVE, GOAL_REACHED, GOAL_ABORTED = "none", "active", "reached", "aborted"


@dataclass
class GoalStatus:
    state: str = GOAL_NONE
    goal: tuple[float, float] | None = None
    reason: str = ""

    def to_json(self, stamp_ns: int) -> str:
        return json.dumps({"state": self.state, "goal": None if self.goal is None else list(self.goal),
                           "reason": self.reason, "stamp_ns": int(stamp_ns)})


class GoalTracker:
    """active -> reached | aborted (with the reason); each method returns True when the status
    changed, so the node publishes the latched ``~/goal_status`` only then."""

    def __init__(self) -> None:
        self.status = GoalStatus()

    def _become(self, state: str, goal: tuple[float, float] | None, reason: str = "") -> bool:
        new = GoalStatus(state, goal, reason)
        changed = new != self.status
        self.status = new
        return changed

    def set_goal(self, goal: np.ndarray | None) -> bool:
        current = self.status
        if goal is None:
            if current.state == GOAL_ACTIVE:
                return self._become(GOAL_ABORTED, current.goal, "canceled (goal_enabled set to false)")
            return False if current.state == GOAL_NONE else self._become(GOAL_NONE, None)
        xy = (float(goal[0]), float(goal[1]))
        if xy == current.goal and current.state in (GOAL_ACTIVE, GOAL_REACHED):
            return False  # the same goal again: the navigator keeps its latch, so do we
        return self._become(GOAL_ACTIVE, xy)

    def on_cycle(self, status: str, faults: list[str]) -> bool:
        current = self.status
        if current.goal is None:
            return False
        if current.state == GOAL_ACTIVE and status == "reached":
            return self._become(GOAL_REACHED, current.goal)
        if current.state == GOAL_ACTIVE and status == "stuck":
            why = " | ".join(dict.fromkeys(faults)) or "no feasible plan"
            return self._become(GOAL_ABORTED, current.goal, f"stuck: {why}")
        if current.state == GOAL_ABORTED and current.reason.startswith("stuck") and status == "driving":
            return self._become(GOAL_ACTIVE, current.goal)  # recovered by itself
        return False

    def abort(self, reason: str) -> bool:
        if self.status.state != GOAL_ACTIVE:
            return False
        return self._become(GOAL_ABORTED, self.status.goal, reason)

    def resume(self) -> bool:
        """After re-activation: a goal aborted by deactivation is pursued again."""
        if self.status.state == GOAL_ABORTED and self.status.reason.startswith("node "):
            return self._become(GOAL_ACTIVE, self.status.goal)
        return False


@dataclass
class SummaryWindow:
    """What happened since the last 1 Hz summary: worst level, cycles, compute times."""

    levels: list[int] = field(default_factory=list)
    compute_ms: list[float] = field(default_factory=list)
    statuses: dict[str, int] = field(default_factory=dict)

    def add(self, status: str, level: int, compute_ms: float) -> None:
        self.levels.append(level)
        self.compute_ms.append(compute_ms)
        self.statuses[status] = self.statuses.get(status, 0) + 1

    def take(self) -> dict:
        """The window's figures, and start a new window."""
        ms = np.asarray(self.compute_ms, float)
        out = {"cycles": len(self.levels), "worst_level": max(self.levels, default=OK),
               "compute_median_ms": float(np.median(ms)) if ms.size else math.nan,
               "compute_max_ms": float(ms.max()) if ms.size else math.nan,
               "statuses": dict(self.statuses)}
        self.levels, self.compute_ms, self.statuses = [], [], {}
        return out


def cost_term_values(plan) -> dict[str, str]:
    """Diagnostic keys ``cost_<term>`` with the chosen plan's share of its cost per term
    (cost.py), e.g. cost_obstacle, cost_goal, cost_smoothness; none without a plan."""
    terms = getattr(plan, "cost_terms", None) or {}
    return {f"cost_{name}": f"{value:.6g}" for name, value in terms.items()}
