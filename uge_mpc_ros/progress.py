"""Progress checker: the role of Nav2's progress checker, measured toward the goal.

Nav2's ``SimpleProgressChecker`` fails when the robot has not moved ``required_movement_radius``
from a baseline pose within ``movement_time_allowance``. A truck circling in a cup moves a lot
without getting anywhere, so here the measure is the distance to the goal: the baseline is the
distance (and time) when progress was last made; the distance falling ``required_distance``
below it is progress (a new baseline), and ``time_allowance`` seconds without that is
``no_progress``, which holds until progress is made again.

The distance is the straight line from the rear axle to the goal, whatever the cost uses: the
geodesic cost-to-go is computed on the rolling local map, which grows when walls come into
view, so it rises and falls while the truck stands still and would read as (lack of) progress.

The reactions are the navigator's, both off by default (measured: docs/algorithms-notes.md,
"Progress checker"): ``explore_gain`` scales the controller's sampling noise while
``no_progress`` holds; ``switch_to_geodesic`` makes the cost use the geodesic cost-to-go from the
first ``no_progress`` until the goal changes (a straight-line cost that traps the truck is left
for good; switching back at the first progress would lead it back into the trap).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .param_meta import param


@dataclass(frozen=True)
class ProgressConfig:
    required_distance: float = field(default=0.5, metadata=param(
        "progress checker: the distance to the goal (straight line) must fall by this (m) ...", unit="m",
        range=(0.001, 100.0)))
    time_allowance: float = field(default=10.0, metadata=param(
        "... within this time (s), else the cycle reports no_progress", unit="s", range=(0.1, 600.0)))
    # Sampling noise x this while no_progress holds (1 = no reaction). Default from the
    # measurement in docs/algorithms-notes.md, "Progress checker".
    explore_gain: float = field(default=1.0, metadata=param(
        "while no_progress holds, the controller's sampling noise x this (1 = no reaction)", range=(1.0, 10.0)))
    switch_to_geodesic: bool = field(default=False, metadata=param(
        "from the first no_progress until the goal changes, the cost uses the geodesic cost-to-go (when "
        "cost.goal_distance is euclidean)"))

    def __post_init__(self) -> None:
        if not (math.isfinite(self.required_distance) and 0.0 < self.required_distance <= 100.0):
            raise ValueError(f"progress.required_distance={self.required_distance!r} m must be in (0, 100]")
        if not (math.isfinite(self.time_allowance) and 0.1 <= self.time_allowance <= 600.0):
            raise ValueError(f"progress.time_allowance={self.time_allowance!r} s must be in [0.1, 600]")
        if not (math.isfinite(self.explore_gain) and 1.0 <= self.explore_gain <= 10.0):
            raise ValueError(f"progress.explore_gain={self.explore_gain!r} must be in [1, 10] (1 = no reaction)")
        if not isinstance(self.switch_to_geodesic, bool):
            raise ValueError(f"progress.switch_to_geodesic={self.switch_to_geodesic!r} must be true or false")


class ProgressChecker:
    """Feed it the distance to the goal each driving cycle; it says whether progress stalled."""

    def __init__(self, config: ProgressConfig = ProgressConfig()) -> None:
        self.config = config
        self.events = 0  # times no_progress began (over every goal)
        self.reset()

    def reset(self, new_goal: bool = False) -> None:
        """Forget the baseline (a new goal, a stop, a gap in the data): the window starts over."""
        self._baseline: tuple[int, float] | None = None  # (stamp ns, distance m)
        self.stalled = False
        if new_goal:
            self.stalled_this_goal = False

    stalled_this_goal = False  # no_progress happened since the goal was set (switch_to_geodesic)

    def update(self, now_ns: int, distance: float) -> bool:
        """Whether progress has stalled at ``now_ns`` with the goal ``distance`` m away; a
        non-finite distance tells nothing and leaves the state as it is."""
        if not math.isfinite(distance):
            return self.stalled
        base = self._baseline
        if base is None or distance <= base[1] - self.config.required_distance or now_ns < base[0]:
            self._baseline = (int(now_ns), float(distance))  # progress (or a clock jump back)
            self.stalled = False
        elif not self.stalled and (now_ns - base[0]) * 1e-9 > self.config.time_allowance:
            self.stalled = self.stalled_this_goal = True
            self.events += 1
        return self.stalled

    def describe(self) -> str:
        """The fault text of a detection."""
        c = self.config
        base = "?" if self._baseline is None else f"{self._baseline[1]:.2f}"
        return (f"no progress: distance to goal not reduced by {c.required_distance:g} m in {c.time_allowance:g} s "
                f"(from {base} m)" + (f"; sampling noise x{c.explore_gain:g}" if c.explore_gain != 1.0 else "")
                + ("; geodesic cost-to-go until the goal changes" if c.switch_to_geodesic else ""))

    @property
    def noise_scale(self) -> float:
        return self.config.explore_gain if self.stalled else 1.0

    @property
    def use_geodesic(self) -> bool:
        return self.config.switch_to_geodesic and self.stalled_this_goal
