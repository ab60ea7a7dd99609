"""The goal in force: re-sent goals within tolerance, the reached latch, and the swept goal test.

The goal test looks along the odometry poses since it last ran (a fast truck may pass through
the goal region between two cycles), never across an odometry track (a gap or a jump: the
vehicle may have been moved). A goal within the tolerances of the goal in force is the same
goal, re-sent, and changes nothing; what a real change means for the controller is the
navigator's (it is told whether the truck was under way).
"""

from __future__ import annotations

import math

import numpy as np

from .costmap import Costmap
from .frames import MAX_POSITION_M
from .odometry import OdometryTracker, path_distance, wrap

# The goal check reported with every driving cycle.
GOAL_OK, GOAL_OUTSIDE, GOAL_IN_OBSTACLE = "ok", "outside_window", "in_obstacle"
# What a set() did: nothing (the same goal), a new goal while on the way to the old one, or a
# first goal / one after arrival / the goal cleared.
SAME, RETARGETED, NEW = "same", "retargeted", "new"


class GoalState:
    def __init__(self) -> None:
        self.goal: np.ndarray | None = None
        self.yaw: float | None = None
        self._anchor: tuple[np.ndarray, float | None] | None = None  # (goal, yaw) in force
        self.reached = False
        self._checked: tuple[int, int] | None = None  # (track, odom stamp) the goal test covered

    def set(self, goal: np.ndarray | None, yaw: float | None, tolerance: float, yaw_tolerance: float) -> str:
        """Take a goal (x, y; ``yaw`` only tells a turned goal from the same one; None clears
        it); returns SAME, RETARGETED or NEW. Raises ValueError on a non-finite goal or yaw, or a
        goal beyond MAX_POSITION_M."""
        if goal is not None:
            goal = np.asarray(goal, dtype=float)[:2]
            if goal.shape != (2,) or not np.isfinite(goal).all():
                raise ValueError(f"goal must be two finite numbers, got {goal!r}")
            if not np.abs(goal).max() <= MAX_POSITION_M:
                raise ValueError(f"goal {goal.tolist()!r} is beyond +-{MAX_POSITION_M:g} m")
            if yaw is not None and not math.isfinite(yaw):
                raise ValueError(f"goal yaw must be finite, got {yaw!r}")
            if self._anchor is not None and _same(goal, yaw, *self._anchor, tolerance, yaw_tolerance):
                if self._anchor[1] is None and yaw is not None:  # the first heading: later ones compare to it
                    self._anchor = (self._anchor[0], float(yaw))
                    self.yaw = float(yaw)
                return SAME
        under_way = self.goal is not None and goal is not None and not self.reached
        self.goal = goal
        self.yaw = None if yaw is None or goal is None else float(yaw)
        self._anchor = None if goal is None else (goal.copy(), self.yaw)
        self.reached = False
        return RETARGETED if under_way else NEW

    def restart(self) -> None:
        """A new odometry track: the sweep starts over and the latch is void (if the vehicle is
        still at the goal, the test says so again)."""
        self.reached = False
        self._checked = None

    def forget_sweep(self) -> None:
        self._checked = None

    def sweep(self, odom: OdometryTracker, odom_ns: int) -> np.ndarray:
        """The odometry poses since the goal test last ran (up to ``odom_ns``), inside the
        current track only; the next sweep starts here."""
        checked, self._checked = self._checked, (odom.track, odom_ns)
        if checked is None or checked[0] != odom.track:
            return odom.path_since(odom.track_start_ns)  # this track's poses so far
        return odom.path_since(checked[1])

    def arrived(self, swept: np.ndarray, radius: float) -> bool:
        """Whether the goal was reached (latched until the goal or the track changes)."""
        if self.reached or path_distance(self.goal, swept) <= radius:
            self.reached = True
        return self.reached


def goal_status(goal: np.ndarray, costmap: Costmap) -> str:
    x0, x1, y0, y1 = costmap.extent
    if not (x0 <= goal[0] < x1 and y0 <= goal[1] < y1):
        return GOAL_OUTSIDE  # unknown there: the controller heads for it through what is mapped
    return GOAL_IN_OBSTACLE if costmap.point_cost(goal[0], goal[1]) >= 1.0 else GOAL_OK


def _same(goal: np.ndarray, yaw: float | None, anchor: np.ndarray, anchor_yaw: float | None,
          tolerance: float, yaw_tolerance: float) -> bool:
    if float(np.hypot(*(goal - anchor))) > tolerance:
        return False
    return yaw is None or anchor_yaw is None or abs(wrap(yaw - anchor_yaw)) <= yaw_tolerance
