"""One control cycle, ROS-free: odometry + scans -> rolling costmap -> controller -> command.

The controller node is a thin shell around :class:`Navigator`, and bag replay drives the same
class from recorded messages, so a replay reproduces what the vehicle computed. Time is passed
in explicitly (nanoseconds, the message stamps' clock), never read here, which is what makes
replay deterministic. Every command that leaves :meth:`Navigator.cycle` is finite and within
the vehicle limits; anything doubtful (stale data, no goal, goal reached) yields zero.
"""

from __future__ import annotations

import bisect
import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from .controllers import Controller, Plan, SamplerConfig, make_config, make_controller
from .cost import CostConfig
from .costmap import Costmap
from .dynamics import BicycleModel, VehicleConfig
from .local_map import LocalMapConfig, RollingCostmap

# Cycle status values (published in diagnostics; replay compares them).
DRIVING, REACHED, NO_GOAL, WAITING, STALE_ODOM, STALE_SCAN = (
    "driving", "reached", "no_goal", "waiting", "stale_odom", "stale_scan")
_ODOM_HISTORY = 64  # odometry kept to look up the pose of each scan (6 s at 10 Hz)


@dataclass(frozen=True)
class NavigatorConfig:
    control_rate: float = 10.0  # Hz; the controller's model dt may be shorter
    stale_timeout: float = 0.5  # s without fresh odometry or scans -> zero command
    latency_compensation: bool = True  # predict the pose from the odometry stamp to the cycle time
    lidar_offset: float = 0.25  # m, LiDAR ahead of the rear axle along the heading
    # Collision monitor: the command, held this long, must keep the footprint off the mapped
    # obstacles, else the speed is set to zero (the vehicle waits for a better plan). 0 = off.
    safety_time: float = 0.0

    def __post_init__(self) -> None:
        if not (0.1 <= self.control_rate <= 100.0):
            raise ValueError(f"control_rate={self.control_rate!r} Hz must be in [0.1, 100]")
        if not (0.0 < self.stale_timeout <= 10.0):
            raise ValueError(f"stale_timeout={self.stale_timeout!r} s must be in (0, 10]")
        if not math.isfinite(self.lidar_offset):
            raise ValueError(f"lidar_offset={self.lidar_offset!r} must be finite")
        if not (0.0 <= self.safety_time <= 5.0):
            raise ValueError(f"safety_time={self.safety_time!r} s must be in [0, 5]")

    @property
    def period(self) -> float:
        return 1.0 / self.control_rate


@dataclass(frozen=True)
class NavigatorSettings:
    """Everything a navigator is configured by; ROS parameters map onto these fields."""

    method: str = "uge"
    controller: SamplerConfig = field(default_factory=lambda: make_config("uge"))
    vehicle: VehicleConfig = VehicleConfig()
    cost: CostConfig = CostConfig()
    local_map: LocalMapConfig = LocalMapConfig()
    navigator: NavigatorConfig = NavigatorConfig()

    def __post_init__(self) -> None:
        expected = type(make_config(self.method))  # also rejects an unknown method
        if type(self.controller) is not expected:
            raise ValueError(f"method {self.method!r} needs a {expected.__name__}, "
                             f"got {type(self.controller).__name__}")
        if self.controller.dt > self.navigator.period + 1e-9:
            raise ValueError(f"model dt={self.controller.dt} s is longer than the control period "
                             f"{self.navigator.period:.3f} s (control_rate={self.navigator.control_rate} Hz)")

    @property
    def shifts_per_cycle(self) -> int:
        """Model steps the robot advances per control period (the warm start shifts by as many)."""
        return max(1, round(self.navigator.period / self.controller.dt))


@dataclass(frozen=True)
class Scan:
    """The fields of a sensor_msgs/LaserScan the map needs (ranges in m, inf = no return)."""

    ranges: np.ndarray
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float


@dataclass
class Cycle:
    """What one cycle did; the node turns it into messages, replay into a report."""

    stamp_ns: int
    status: str
    command: np.ndarray  # (2,) [v, delta]: finite, within limits, zero unless driving
    compute_s: float = 0.0
    deadline_miss: bool = False
    rollouts: int = 0
    best_cost: float = math.nan
    goal_distance: float = math.nan
    clearance: float = math.nan  # m from the footprint to the nearest mapped obstacle
    odom_stamp_ns: int = -1
    scan_stamp_ns: int = -1  # newest scan fused so far
    scans_fused: int = 0  # in this cycle
    pose: np.ndarray | None = None  # the state the controller planned from
    plan: Plan | None = None
    costmap: Costmap | None = None


class Navigator:
    """Owns the controller, the rolling map, the latest data and the goal."""

    def __init__(self, settings: NavigatorSettings = NavigatorSettings()) -> None:
        self.settings = settings
        self.controller = self._make_controller(settings)
        self.map = RollingCostmap(settings.local_map, settings.vehicle)
        self._pending: NavigatorSettings | None = None
        self._odom_stamps: list[int] = []
        self._odom_poses: list[np.ndarray] = []
        self._scans: list[tuple[int, Scan]] = []
        self.last_scan_ns = -1
        self.goal: np.ndarray | None = None
        self.reached = False
        self._last_pose: np.ndarray | None = None  # previous cycle's odometry, for the swept goal test
        self._last_command = np.zeros(2)
        self.cycles = 0
        self.misses = 0
        self.dropped_scans = 0
        self.safety_stops = 0

    def warm_up(self) -> float:
        """One throw-away cycle on a synthetic scan, so that the first real cycle is not slowed
        by first-call costs; the controller is then reset to its seed (replay stays exact)."""
        start = time.perf_counter()
        scratch = RollingCostmap(self.settings.local_map, self.settings.vehicle)
        angles = np.linspace(-math.pi, math.pi, 360, endpoint=False)
        scratch.update(np.zeros(3), np.where(np.abs(angles) < 0.3, 3.0, np.inf), -math.pi, angles[1] - angles[0],
                       0.1, 10.0)
        self.controller.optimise(np.zeros(3), scratch.costmap(), np.array([5.0, 0.0]))
        self.controller.reset(seed=self.settings.controller.seed)
        return time.perf_counter() - start

    # -- inputs -----------------------------------------------------------------------------------
    def reconfigure(self, settings: NavigatorSettings) -> None:
        """Take ``settings`` from the next cycle on (never in the middle of one)."""
        self._pending = settings

    def set_goal(self, goal: np.ndarray | None) -> None:
        if goal is not None:
            goal = np.asarray(goal, dtype=float)[:2]
            if goal.shape != (2,) or not np.isfinite(goal).all():
                raise ValueError(f"goal must be two finite numbers, got {goal!r}")
            if self.goal is not None and np.array_equal(goal, self.goal):
                return  # the same goal again (e.g. re-sent): keep the latch
        self.goal = goal
        self.reached = False
        self.controller.reset()

    def on_odom(self, stamp_ns: int, pose: np.ndarray) -> None:
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (3,) or not np.isfinite(pose).all():
            return  # a broken message is ignored; staleness then stops the vehicle
        if self._odom_stamps and stamp_ns < self._odom_stamps[-1]:
            return  # out of order: keep the history sorted
        self._odom_stamps.append(int(stamp_ns))
        self._odom_poses.append(pose)
        if len(self._odom_stamps) > _ODOM_HISTORY:
            del self._odom_stamps[0], self._odom_poses[0]

    def on_scan(self, stamp_ns: int, scan: Scan) -> None:
        """Queue a scan; it is fused at the next cycle with the odometry of its stamp."""
        self._scans.append((int(stamp_ns), scan))

    # -- the cycle --------------------------------------------------------------------------------
    def cycle(self, now_ns: int) -> Cycle:
        start = time.perf_counter()
        self._apply_pending()
        fused = self._fuse_scans()
        out = self._decide(int(now_ns))
        out.scans_fused = fused
        out.scan_stamp_ns = self.last_scan_ns
        out.command = self._safe(out.command)
        self._last_command = out.command
        out.compute_s = time.perf_counter() - start
        out.deadline_miss = out.compute_s > self.settings.navigator.period
        self.cycles += 1
        self.misses += out.deadline_miss
        return out

    def _decide(self, now_ns: int) -> Cycle:
        zero = np.zeros(2)
        nav = self.settings.navigator
        timeout_ns = int(nav.stale_timeout * 1e9)
        if not self._odom_stamps or self.last_scan_ns < 0:
            return Cycle(now_ns, WAITING, zero)
        odom_ns, odom_pose = self._odom_stamps[-1], self._odom_poses[-1]
        if now_ns - odom_ns > timeout_ns:
            return Cycle(now_ns, STALE_ODOM, zero, odom_stamp_ns=odom_ns)
        if now_ns - self.last_scan_ns > timeout_ns:
            return Cycle(now_ns, STALE_SCAN, zero, odom_stamp_ns=odom_ns)
        previous, self._last_pose = self._last_pose, odom_pose
        if self.goal is None:
            return Cycle(now_ns, NO_GOAL, zero, odom_stamp_ns=odom_ns, pose=odom_pose)
        costmap = self.map.costmap()
        distance = float(np.hypot(*(odom_pose[:2] - self.goal)))
        swept = previous if previous is not None else odom_pose
        if self.reached or _segment_distance(self.goal, swept[:2], odom_pose[:2]) <= self.settings.cost.goal_radius:
            self.reached = True
            return Cycle(now_ns, REACHED, zero, goal_distance=distance, odom_stamp_ns=odom_ns,
                         pose=odom_pose, clearance=clearance(costmap, odom_pose), costmap=costmap)
        pose = odom_pose
        if nav.latency_compensation:
            pose = self._predict(odom_pose, (now_ns - odom_ns) * 1e-9)
        plan = self.controller.step(pose, costmap, self.goal)
        for _ in range(self.settings.shifts_per_cycle - 1):
            self.controller.shift()
        command = plan.command
        if nav.safety_time > 0 and self._held_collides(pose, self._safe(command), costmap, nav.safety_time):
            command = np.array([0.0, command[1]])
            self.safety_stops += 1
        return Cycle(now_ns, DRIVING, command, rollouts=plan.rollouts, best_cost=plan.cost,
                     goal_distance=distance, clearance=clearance(costmap, pose), odom_stamp_ns=odom_ns,
                     pose=pose, plan=plan, costmap=costmap)

    # -- helpers ----------------------------------------------------------------------------------
    def _fuse_scans(self) -> int:
        """Fuse queued scans in stamp order, each at the newest odometry not after its stamp."""
        fused = 0
        offset = self.settings.navigator.lidar_offset
        for stamp, scan in sorted(self._scans, key=lambda s: s[0]):
            pose = self._pose_at(stamp)
            if pose is None:
                self.dropped_scans += 1
                continue
            try:
                self.map.update(pose, scan.ranges, scan.angle_min, scan.angle_increment,
                                scan.range_min, scan.range_max, offset)
            except ValueError:  # malformed scan header: drop it, staleness guards the rest
                self.dropped_scans += 1
                continue
            self.last_scan_ns = max(self.last_scan_ns, stamp)
            fused += 1
        self._scans.clear()
        return fused

    def _pose_at(self, stamp_ns: int) -> np.ndarray | None:
        if not self._odom_stamps:
            return None
        i = bisect.bisect_right(self._odom_stamps, stamp_ns) - 1
        if i < 0:  # the scan is older than all odometry: only accept it if close
            i = 0
            if self._odom_stamps[0] - stamp_ns > int(self.settings.navigator.period * 1e9):
                return None
        return self._odom_poses[i]

    def _predict(self, pose: np.ndarray, latency_s: float) -> np.ndarray:
        """Advance ``pose`` by the command in force since the odometry stamp."""
        latency_s = min(max(latency_s, 0.0), self.settings.navigator.stale_timeout)
        steps = math.ceil(latency_s / self.settings.controller.dt)
        if steps == 0 or not self._last_command[0]:
            return pose
        model = BicycleModel(self.settings.vehicle, latency_s / steps)
        for _ in range(steps):
            pose = model.step(pose, self._last_command)
        return pose

    def _held_collides(self, pose: np.ndarray, command: np.ndarray, costmap: Costmap, horizon: float) -> bool:
        """Would ``command``, held for ``horizon`` s, put the footprint on a mapped obstacle?"""
        if command[0] == 0.0:
            return False
        steps = max(1, math.ceil(horizon / (0.5 * self.settings.controller.dt)))
        model = BicycleModel(self.settings.vehicle, horizon / steps)
        states = model.rollout(pose, np.broadcast_to(command, (1, steps, 2)))[0, 1:]
        return bool(costmap.collides(states).any())

    def _safe(self, command: np.ndarray) -> np.ndarray:
        command = np.asarray(command, dtype=float)
        if command.shape != (2,) or not np.isfinite(command).all():
            return np.zeros(2)
        return self.controller.model.clip(command)

    def _apply_pending(self) -> None:
        new, self._pending = self._pending, None
        if new is None or new == self.settings:
            return
        old = self.settings
        if (new.method, new.controller, new.vehicle, new.cost) != (old.method, old.controller, old.vehicle, old.cost):
            nominal = self.controller.nominal
            self.controller = self._make_controller(new)
            if nominal.shape == self.controller.nominal.shape and new.controller.dt == old.controller.dt:
                self.controller.reset(nominal=nominal)  # warm start across a retune (clipped to new limits)
        if (new.local_map, new.vehicle) != (old.local_map, old.vehicle):
            fresh = RollingCostmap(new.local_map, new.vehicle)
            if new.local_map == old.local_map:  # same grid: keep the evidence, new footprint
                fresh.log_odds, fresh.origin_cell = self.map.log_odds, self.map.origin_cell
            self.map = fresh
        self.settings = new

    @staticmethod
    def _make_controller(settings: NavigatorSettings) -> Controller:
        return make_controller(settings.method, settings.vehicle, settings.cost,
                               **_fields(settings.controller))


def clearance(costmap: Costmap, pose: np.ndarray) -> float:
    """Metres from the footprint's covering circles to the nearest occupied cell (inf: none)."""
    cx, cy = costmap.footprint.centres(np.asarray(pose, float)[None])
    row, col = costmap.cell_of(cx[0], cy[0])
    row, col = row - 1, col - 1  # cell_of indexes the padded field
    inside = (row >= 0) & (row < costmap.height) & (col >= 0) & (col < costmap.width)
    if not inside.any():
        return math.inf
    return float(costmap.distance[row[inside], col[inside]].min() - costmap.footprint.radius)


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Distance from point p to the segment a-b (the path between two odometry samples)."""
    ab = b - a
    denom = float(ab @ ab)
    t = 0.0 if denom == 0.0 else min(max(float((p - a) @ ab) / denom, 0.0), 1.0)
    return float(np.hypot(*(a + t * ab - p)))


def _fields(config) -> dict:
    return {name: getattr(config, name) for name in config.__dataclass_fields__}


def with_method(settings: NavigatorSettings, method: str, **controller_settings) -> NavigatorSettings:
    """The same settings with another controller (its defaults, the common fields kept)."""
    common = {k: v for k, v in _fields(settings.controller).items() if k in SamplerConfig.__dataclass_fields__}
    common.update(controller_settings)
    return replace(settings, method=method, controller=make_config(method, **common))
