"""One control cycle, ROS-free: odometry + scans -> rolling costmap -> controller -> command.

The controller node is a thin shell around :class:`Navigator`, and bag replay drives the same
class from recorded messages, so a replay reproduces what the vehicle computed. Time is passed
in explicitly (nanoseconds, the message stamps' clock), never read here, which is what makes
replay deterministic. Every command that leaves :meth:`Navigator.cycle` is finite and within
the vehicle limits; anything doubtful (stale data, no goal, goal reached) yields zero.

The cycle wires units with one job each: the input gate (``input_gate.py``: stamps, frames,
odometry tracks and jumps, staleness, the scan queue), scan fusion (``scan_fusion.py``: the
admitted scans -> the local map), the goal in force (``goal.py``), the controller, and the
command stage (``command_stage.py``: limits, smoother, collision monitor, e-stop). What stays
here is the decision between them: which status, the latency prediction, the no-solution stop,
recovery and the progress checker's reaction.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from . import cost_to_go
from .command_stage import CommandStage
from .controllers import Controller, Plan, SamplerConfig, make_config, make_controller, methods
from .cost import CostConfig, CostInputs, GoalDistanceTerm
from .costmap import Costmap
from .dynamics import BicycleModel, VehicleConfig
from .frames import MAX_MOUNT_OFFSET, PlanarMount
from .goal import GOAL_IN_OBSTACLE, GOAL_OK, GOAL_OUTSIDE, NEW, SAME, GoalState, goal_status  # noqa: F401
from .input_gate import STALE_ODOM, STALE_SCAN, WAITING, GateConfig, InputGate, Offered, Scan  # noqa: F401
from .local_map import LocalMapConfig, RollingCostmap
from .odometry import OdometryTracker, TrackConfig
from .progress import ProgressChecker, ProgressConfig
from .recovery import Recovery, RecoveryConfig, ahead
from .scan_fusion import ScanFusion
from .param_meta import group, param

# Cycle status values (published in diagnostics; replay compares them). The input gate decides
# WAITING, STALE_ODOM and STALE_SCAN; they, Scan and the GOAL_* checks are importable from here.
DRIVING, REACHED, NO_GOAL, NO_SOLUTION, ERROR, E_STOP = (
    "driving", "reached", "no_goal", "no_solution", "error", "e_stop")
RECOVERING = "recovering"  # backing up after a persistent no_solution or a hold (the only non-driving motion)
STUCK = "stuck"  # no solution and no recovery left: held at zero (diagnostics: ERROR)
_PURSUING = (DRIVING, NO_SOLUTION, RECOVERING, STUCK)  # the progress checker runs through these
_NO_SOLUTION_HORIZON_S = 0.5  # a plan colliding this soon: stop rather than drive into it
# A hold: driving to the goal with every published speed below this for recovery_after (the
# truck moved less than ~0.2 m in 1 s: stopped by the monitor, or creeping at a wall it cannot
# turn away from; measured: a truck backed up from mpc_1's arm crept back at 0.04 m/s for 15 s).
_HOLD_SPEED = 0.2  # m/s


@dataclass(frozen=True)
class NavigatorConfig:
    control_rate: float = field(default=10.0, metadata=param(
        "control cycles per second (Hz); a change restarts the timer; the period (the time a command is held) must "
        "not exceed stale_timeout nor safety_time when > 0", unit="Hz", range=(2.0, 100.0), rebuild=True))
    stale_timeout: float = field(default=0.5, metadata=param(
        "odometry or scans older than this (s) give a zero command", unit="s", range=(0.01, 10.0)))
    latency_compensation: bool = field(default=True, metadata=param(
        "predict the pose from the odometry stamp to the cycle time"))
    lidar_offset: float = field(default=0.25, metadata=param(
        "LiDAR ahead of the rear axle (m); used only while TF gives no valid base -> laser", unit="m",
        range=(-MAX_MOUNT_OFFSET, MAX_MOUNT_OFFSET)))
    # The rest of the LiDAR mount (the fallback when no TF is published; see frames.PlanarMount).
    lidar_y: float = field(default=0.0, metadata=param(
        "LiDAR left of the rear axle (m); used only while TF gives no valid base -> laser", unit="m",
        range=(-MAX_MOUNT_OFFSET, MAX_MOUNT_OFFSET)))
    lidar_yaw: float = field(default=0.0, metadata=param(
        "LiDAR heading in the base frame (rad); used only while TF gives no valid base -> laser", unit="rad",
        range=(-6.3, 6.3)))
    lidar_upside_down: bool = field(default=False, metadata=param(
        "LiDAR mounted upside down (mirrored beams); used only while TF gives no valid base -> laser"))
    # Collision monitor (command_stage.py): the command, held this long (the reaction time) and
    # then braked at vehicle.max_decel (what the truck is known to reach), must keep the footprint
    # off the mapped obstacles, else the vehicle brakes at emergency_decel. 0 = off.
    safety_time: float = field(default=0.0, metadata=param(
        "collision monitor: brake at emergency_decel if the command held this long (s), then braked to a stop, "
        "hits a mapped obstacle; 0 = off", unit="s", range=(0.0, 5.0)))
    # Approach: the speed toward the goal never exceeds what max_decel can stop at the goal
    # (sqrt(2 a d)); off with the ideal actuator (nothing is rate limited there).
    goal_approach: bool = field(default=True, metadata=param(
        "cap the speed at sqrt(2 max_decel d) so that a stop ends at the goal"))
    # Issue 11: the cap applied after the plan sends less speed than the plan assumed, so near the
    # goal the truck drifts off the planned pass (docs/algorithms-notes.md, "The goal disk in the
    # plan"). On: every sequence of the cycle's plan is held to this cycle's cap (its first control
    # is then what the cap lets through). Off here: measured, not adopted.
    goal_approach_in_plan: bool = field(default=False, metadata=param(
        "with goal_approach: hold every planned speed of the cycle to the cap, "
        "so the plan knows it drives slower"))
    # A goal that moves less than this (position and, when both have one, heading) is the same
    # goal: the controller keeps its warm start and the reached latch (re-published goals).
    goal_tolerance: float = field(default=0.05, metadata=param(
        "a goal moved less than this (m) is the same goal (goal in force and reached latch kept)", unit="m",
        range=(0.0, 10.0)))
    goal_yaw_tolerance: float = field(default=math.radians(5.0), metadata=param(
        "a /goal_pose turned less than this (rad) is the same goal", unit="rad", range=(0.0, 3.14159)))
    odom_history: float = field(default=2.0, metadata=param(
        "odometry kept (s) to look up the pose of each scan; >= stale_timeout", unit="s", range=(0.01, 60.0)))
    # Persistent no_solution: back up (if the vehicle may) or report "stuck" (recovery.py).
    recovery_after: float = field(default=1.0, metadata=param(
        "s of persistent no_solution before backing up (or 'stuck'); 0 = never", unit="s", range=(0.0, 60.0)))
    recovery_time: float = field(default=1.0, metadata=param(
        "s of backing up per recovery (needs vehicle.allow_reverse or recovery_reverse)", unit="s",
        range=(0.01, 10.0)))
    recovery_speed: float = field(default=0.3, metadata=param(
        "backing-up speed of a recovery (m/s); a forward-only truck backs up at most at vehicle.v_max", unit="m/s",
        range=(0.01, 5.0)))
    recovery_attempts: int = field(default=2, metadata=param(
        "recoveries per goal before the status is 'stuck'", range=(0, 100)))
    # A forward-only planner (vehicle.allow_reverse false) may still back up to recover, as
    # Nav2's BackUp does: a short, checked reverse at recovery_speed. Off here (the paper's
    # tables); on in the vehicle file (config/uge_mpc.yaml, issue 11's dead end).
    recovery_reverse: bool = field(default=False, metadata=param(
        "a recovery may back up (at recovery_speed, the way back checked on the local map) although "
        "vehicle.allow_reverse is false"))
    # A truck stopped by the collision monitor facing an obstacle, or whose plan stands (or
    # creeps) still, "drives" forever: recover from that too (only acts when the truck can reverse).
    recovery_on_hold: bool = field(default=True, metadata=param(
        "also recover when, driving to the goal, the truck has crept below 0.2 m/s for recovery_after s and its "
        "plan cannot move it faster (the collision monitor refuses it, or it asks less); needs a way to reverse"))
    # A K-turn's reverse leg instead of straight back (recovery.py): off here (the recovery as
    # measured in sessions 8-12); measured in docs/algorithms-notes.md, "Steered recovery".
    recovery_steer: bool = field(default=False, metadata=param(
        "a recovery may back up on full lock (either side) when that way back is free and leaves the truck "
        "facing the goal better than backing straight (the goal distance, by the cost's measure, one turning "
        "radius ahead of where it ends)"))
    # Progress checker (progress.py): distance to the goal not reduced by required_distance in
    # time_allowance -> no_progress in diagnostics, sampling noise x explore_gain meanwhile.
    progress: ProgressConfig = field(default=ProgressConfig(), metadata=group("progress."))

    def __post_init__(self) -> None:
        if not (0.1 <= self.control_rate <= 100.0):
            raise ValueError(f"control_rate={self.control_rate!r} Hz must be in [0.1, 100]")
        if not (0.0 < self.stale_timeout <= 10.0):
            raise ValueError(f"stale_timeout={self.stale_timeout!r} s must be in (0, 10]")
        if not all(math.isfinite(v) for v in (self.lidar_offset, self.lidar_y, self.lidar_yaw)):
            raise ValueError(f"lidar mount ({self.lidar_offset!r}, {self.lidar_y!r}, {self.lidar_yaw!r}) must be finite")
        if not (0.0 <= self.safety_time <= 5.0):
            raise ValueError(f"safety_time={self.safety_time!r} s must be in [0, 5]")
        # A command is held for one period: it must not outlive the data it was computed from,
        # nor the horizon the collision monitor checked it for.
        if self.period > self.stale_timeout + 1e-9:
            raise ValueError(f"control_rate={self.control_rate:g} Hz holds each command {self.period:.3f} s, longer "
                             f"than stale_timeout={self.stale_timeout:g} s (the command would outlive its data): "
                             f"use control_rate >= {1.0 / self.stale_timeout:g} Hz")
        if self.safety_time > 0 and self.period > self.safety_time + 1e-9:
            raise ValueError(f"control_rate={self.control_rate:g} Hz holds each command {self.period:.3f} s, longer "
                             f"than the collision monitor checked it for (safety_time={self.safety_time:g} s): "
                             f"use control_rate >= {1.0 / self.safety_time:g} Hz")
        if not (0.0 <= self.goal_tolerance <= 10.0 and 0.0 <= self.goal_yaw_tolerance <= math.pi):
            raise ValueError(f"goal_tolerance={self.goal_tolerance!r} m must be in [0, 10] and "
                             f"goal_yaw_tolerance={self.goal_yaw_tolerance!r} rad in [0, pi]")
        if not (self.stale_timeout <= self.odom_history <= 60.0):
            raise ValueError(f"odom_history={self.odom_history!r} s must be in [stale_timeout={self.stale_timeout:g}, "
                             f"60] (scans up to stale_timeout old need their pose)")
        self.recovery  # validates the recovery fields

    @property
    def recovery(self) -> RecoveryConfig:
        return RecoveryConfig(self.recovery_after, self.recovery_time, self.recovery_speed, self.recovery_attempts,
                              self.recovery_reverse, self.recovery_on_hold, self.recovery_steer)

    @property
    def period(self) -> float:
        return 1.0 / self.control_rate

    @property
    def lidar_mount(self) -> PlanarMount:
        return PlanarMount(self.lidar_offset, self.lidar_y, self.lidar_yaw, self.lidar_upside_down)


@dataclass(frozen=True)
class NavigatorSettings:
    """Everything a navigator is configured by; ROS parameters map onto these fields."""

    method: str = field(default="uge", metadata=param(
        "controller: one of {choices}", choices=methods, rebuild=True))
    controller: SamplerConfig = field(default_factory=lambda: make_config("uge"), metadata=group(
        "", rebuild=True, per_method=True))
    vehicle: VehicleConfig = field(default=VehicleConfig(), metadata=group("vehicle.", rebuild=True))
    cost: CostConfig = field(default=CostConfig(), metadata=group("cost.", rebuild=True))
    local_map: LocalMapConfig = field(default=LocalMapConfig(), metadata=group("local_map."))
    navigator: NavigatorConfig = field(default=NavigatorConfig(), metadata=group(""))

    def __post_init__(self) -> None:
        expected = type(make_config(self.method))  # also rejects an unknown method
        if type(self.controller) is not expected:
            raise ValueError(f"method {self.method!r} needs a {expected.__name__}, "
                             f"got {type(self.controller).__name__}")
        if self.controller.dt > self.navigator.period + 1e-9:
            raise ValueError(f"model dt={self.controller.dt} s is longer than the control period "
                             f"{self.navigator.period:.3f} s (control_rate={self.navigator.control_rate} Hz)")
        steps = self.navigator.period / self.controller.dt
        if abs(steps - round(steps)) > 1e-6:  # the warm start shifts by whole model steps
            raise ValueError(f"the control period {self.navigator.period:.4f} s is not a whole number of "
                             f"model steps dt={self.controller.dt} s ({steps:.3f})")
        plan_s = self.controller.horizon * self.controller.dt
        if self.navigator.period > plan_s + 1e-9:
            raise ValueError(f"control_rate={self.navigator.control_rate:g} Hz holds each command "
                             f"{self.navigator.period:.3f} s, longer than the plan it comes from "
                             f"(horizon {self.controller.horizon} x {self.controller.dt} s = {plan_s:.3f} s)")

    @property
    def track(self) -> TrackConfig:
        """The odometry tracker's limits: gaps by stale_timeout, jumps by what the vehicle can do."""
        v = self.vehicle
        speed = max(v.v_max, -v.speed_low)
        return TrackConfig(span_s=self.navigator.odom_history, gap_s=self.navigator.stale_timeout,
                           speed_max=speed, yaw_rate_max=speed * math.tan(v.max_steer) / v.wheelbase)

    @property
    def shifts_per_cycle(self) -> int:
        """Model steps the robot advances per control period (the warm start shifts by as many)."""
        return max(1, round(self.navigator.period / self.controller.dt))


@dataclass
class Cycle:
    """What one cycle did; the node turns it into messages, replay into a report."""

    stamp_ns: int
    status: str
    command: np.ndarray  # (2,) [v, delta]: finite, within limits; requested zero unless driving or recovering
    compute_s: float = 0.0
    acceleration: float = 0.0  # m/s^2 limit in force for this command (AckermannDrive.acceleration)
    steering_rate: float = 0.0  # rad/s limit in force (AckermannDrive.steering_angle_velocity)
    emergency: bool = False  # the command stage is braking at emergency_decel
    requested: np.ndarray | None = None  # what the cycle decided, before the command stage
    command_in_effect: np.ndarray | None = None  # the last published command the stage limited from
    deadline_miss: bool = False
    rollouts: int = 0
    best_cost: float = math.nan
    goal_distance: float = math.nan
    clearance: float = math.nan  # m from the footprint to the nearest mapped obstacle
    odom_stamp_ns: int = -1
    scan_stamp_ns: int = -1  # newest scan fused so far
    scans_fused: int = 0  # in this cycle
    odom_offered: Offered = Offered()  # the odometry given since the last cycle (stamps, for replay)
    scans_offered: Offered = Offered()  # the scans given since the last cycle
    pose: np.ndarray | None = None  # the state the controller planned from
    plan: Plan | None = None
    costmap: Costmap | None = None
    goal_status: str = ""  # GOAL_* while driving
    no_progress: bool = False  # the progress checker's verdict (progress.py)
    faults: list[str] = field(default_factory=list)  # inputs refused (or cleaned) since the last cycle


class Navigator:
    """Owns the units of the cycle (input gate, scan fusion, goal, controller, map, command stage)."""

    def __init__(self, settings: NavigatorSettings = NavigatorSettings()) -> None:
        self.settings = settings
        self.controller = self._make_controller(settings)
        self.map = RollingCostmap(settings.local_map, settings.vehicle)
        self.stage = self._make_stage(settings)
        self.controller.stopping_rule = self.stage.planner_rule()
        self._pending: NavigatorSettings | None = None
        self._faults: list[str] = []  # inputs refused (or cleaned) since the last cycle; shared by the units
        self.gate = InputGate(self._gate_config(settings), self._faults, self._restart_track)
        self.fusion = ScanFusion(self._faults)
        self.goal_state = GoalState()
        self.recovery = Recovery()
        self.progress = ProgressChecker(settings.navigator.progress)
        self.cycles = 0
        self.misses = 0
        self.no_solution = 0
        self.safety_stops = 0
        self.recoveries = {"no_solution": 0, "hold": 0}  # escapes started, by trigger
        self._still_since_ns: int | None = None  # driving to the goal below _HOLD_SPEED since (the hold clock)
        self._monitor_held = False  # the collision monitor braked and the truck has not moved on since
        self.estop = False  # latched by the node's e-stop inputs: every cycle commands zero

    # -- what the node, replay and the tests read ------------------------------------------------
    @property
    def odom(self) -> OdometryTracker:
        return self.gate.odom

    @property
    def odom_frame(self) -> str:
        return self.gate.odom_frame

    @property
    def odom_refused(self) -> int:
        return self.gate.odom_refused

    @property
    def tracks_restarted(self) -> int:
        """Odometry gaps and confirmed jumps (each cleared the map)."""
        return self.gate.tracks_restarted

    @property
    def dropped_scans(self) -> int:
        """Refused scans (flood cap, header, stamp, no pose, rejected by the map)."""
        return self.gate.scans_refused + self.fusion.refused

    @property
    def empty_scans(self) -> int:
        """Fused but without a single valid beam: they do not count as fresh."""
        return self.fusion.empty_scans

    @property
    def invalid_beams(self) -> int:
        return self.fusion.invalid_beams

    @property
    def last_scan_ns(self) -> int:
        return self.fusion.last_scan_ns

    @property
    def goal(self) -> np.ndarray | None:
        return self.goal_state.goal

    @property
    def goal_yaw(self) -> float | None:
        return self.goal_state.yaw

    @property
    def reached(self) -> bool:
        return self.goal_state.reached

    @property
    def no_progress_events(self) -> int:
        return self.progress.events

    # -- inputs -----------------------------------------------------------------------------------
    def set_estop(self, active: bool) -> None:
        """Hold the vehicle (status ``e_stop``, zero command) until released; the map keeps updating."""
        if self.estop and not active:
            self.controller.reset()  # the warm start is as old as the stop
        self.estop = bool(active)

    def reset_inputs(self) -> None:
        """Forget odometry, scans and the map (the clock jumped back: every stored stamp is void)."""
        self.gate.reset()
        self.fusion.reset()
        self.goal_state.forget_sweep()
        self.map.clear()
        self.controller.reset()
        self._reset_recovery()
        self.progress.reset()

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

    def reconfigure(self, settings: NavigatorSettings) -> None:
        """Take ``settings`` from the next cycle on (never in the middle of one)."""
        self._pending = settings

    def set_goal(self, goal: np.ndarray | None, yaw: float | None = None) -> None:
        """A new goal (x, y; ``yaw`` only tells a turned goal from the same one). Within the
        goal tolerances of the goal in force it is the same goal, re-sent: nothing changes (the
        goal, the controller's warm start and the reached latch are kept), so a jittered stream
        drives exactly like the goal sent once. A real change clears the reached latch; while the
        truck is on its way to a goal it keeps the controller's warm start (the plan being
        executed; the next cycles re-optimise it for the new goal), so a goal stream that moves
        more than the tolerance does not brake the truck to a standstill plan at every message.
        A first goal, or one after arrival, starts the controller from standing still."""
        nav = self.settings.navigator
        change = self.goal_state.set(goal, yaw, nav.goal_tolerance, nav.goal_yaw_tolerance)
        if change == SAME:
            return
        self._reset_recovery()
        self.progress.reset(new_goal=True)
        if change == NEW:
            self.controller.reset()

    def on_odom(self, stamp_ns: int, pose: np.ndarray, frame: str = "") -> str | None:
        """Take one odometry message; returns why it was refused (None: accepted, or held for
        the next cycle). A refused message is simply not used: staleness then stops the vehicle."""
        return self.gate.on_odom(stamp_ns, pose, frame)

    def on_scan(self, stamp_ns: int, scan: Scan) -> None:
        """Queue a scan; it is fused at the next cycle with the odometry of its stamp."""
        self.gate.on_scan(stamp_ns, scan)

    def _restart_track(self) -> None:
        """A gap or a confirmed jump (the gate counted and named it): the old map, warm start,
        goal sweep and reached latch are void (the vehicle may have been moved)."""
        self.goal_state.restart()
        self.map.clear()
        self.controller.reset()
        self._reset_recovery()
        self.progress.reset()

    # -- the cycle --------------------------------------------------------------------------------
    def cycle(self, now_ns: int) -> Cycle:
        start = time.perf_counter()
        now_ns = int(now_ns)
        self._apply_pending()
        self.gate.begin_cycle(now_ns)
        try:
            fused = self.fusion.fuse(self.gate.take_scans(now_ns), now_ns, self.map,
                                     self.settings.navigator.lidar_mount)
        except Exception as exc:  # noqa: BLE001 - as below: the map may be half updated, so no plan on it
            self._faults.append(f"scan fusion failed: {exc!r}")
            fused = None
        try:
            if self.estop:
                out = Cycle(now_ns, E_STOP, np.zeros(2))
            else:
                out = Cycle(now_ns, ERROR, np.zeros(2)) if fused is None else self._decide(now_ns)
        except Exception as exc:  # noqa: BLE001 - a bug must stop the vehicle, through the stage
            self._faults.append(f"cycle failed: {exc!r}")
            out = Cycle(now_ns, ERROR, np.zeros(2))
        if out.status not in _PURSUING:  # stopped for another reason: the progress window starts over
            self.progress.reset()
        out.faults = self._faults.copy()
        self._faults.clear()  # cleared in place: the gate and the fusion append to this list
        out.scans_fused = fused or 0
        out.odom_offered, out.scans_offered = self.gate.odom_offered.take(), self.gate.scans_offered.take()
        out.scan_stamp_ns = self.last_scan_ns
        out.requested = out.command
        out.command_in_effect = self.stage.previous.copy()  # the rate limits start here (replay resets to it)
        shaped = self.stage.shape(out.command, out.pose, out.costmap, e_stop=out.status == E_STOP,
                                  stop=out.status not in (DRIVING, RECOVERING), recovering=out.status == RECOVERING)
        if shaped.emergency:
            self.safety_stops += 1
        self._track_standstill(now_ns, out.status, shaped.command, shaped.emergency and out.status != E_STOP)
        out.command, out.emergency = shaped.command, shaped.emergency
        out.acceleration, out.steering_rate = shaped.acceleration, shaped.steering_rate
        out.compute_s = time.perf_counter() - start
        out.deadline_miss = out.compute_s > self.settings.navigator.period
        self.cycles += 1
        self.misses += out.deadline_miss
        return out

    def _decide(self, now_ns: int) -> Cycle:
        zero = np.zeros(2)
        nav = self.settings.navigator
        fresh = self.gate.freshness(now_ns, self.last_scan_ns)
        if fresh.status is not None:
            return Cycle(now_ns, fresh.status, zero, odom_stamp_ns=fresh.odom_ns)
        odom_ns, odom_pose = fresh.odom_ns, fresh.pose
        swept = self.goal_state.sweep(self.odom, odom_ns)  # also without a goal: the next test starts here
        if self.goal is None:
            return Cycle(now_ns, NO_GOAL, zero, odom_stamp_ns=odom_ns, pose=odom_pose)
        costmap = self.map.costmap()
        distance = float(np.hypot(*(odom_pose[:2] - self.goal)))
        if self.goal_state.arrived(swept, self.settings.cost.goal_radius):
            return Cycle(now_ns, REACHED, zero, goal_distance=distance, odom_stamp_ns=odom_ns,
                         pose=odom_pose, clearance=clearance(costmap, odom_pose), costmap=costmap)
        pose = odom_pose
        if nav.latency_compensation:
            pose = self._predict(odom_pose, (now_ns - odom_ns) * 1e-9)
        status_of_goal = goal_status(self.goal, costmap)
        no_progress = self._check_progress(now_ns, distance)
        self.controller.set_command_in_effect(self.stage.previous)
        cap = self._approach_cap(pose)
        self.controller.set_speed_cap(cap if nav.goal_approach_in_plan else None)
        plan = self.controller.step(pose, costmap, self.goal)
        if cost_to_go.fallback_message(costmap):  # geodesic option: why it used the straight line
            self._faults.append(cost_to_go.fallback_message(costmap))
        for _ in range(self.settings.shifts_per_cycle - 1):
            self.controller.shift()
        command = plan.command
        reason = self._no_solution(plan, costmap)
        action = None
        if reason is not None:
            self.no_solution += 1
            self._faults.append(reason)
            action = self.recovery.no_solution(now_ns, nav.recovery, self.settings.vehicle, self.settings.controller.dt,
                                               pose, costmap, self._escape_rank(pose, costmap))
        else:
            self.recovery.solved()
            action = self._hold(now_ns, command, pose, costmap)
        if action is not None:
            if action.note:
                self._faults.append(action.note)
            if action.started:
                self.recoveries[self.recovery.cause] += 1
            status = {"wait": NO_SOLUTION, "reverse": RECOVERING, "stuck": STUCK}[action.kind]
            return Cycle(now_ns, status, action.command, rollouts=plan.rollouts, best_cost=plan.cost,
                         goal_distance=distance, clearance=clearance(costmap, pose), odom_stamp_ns=odom_ns,
                         pose=pose, plan=plan, costmap=costmap, goal_status=status_of_goal,
                         no_progress=no_progress)
        if cap is not None:
            # Backwards too (vehicle.allow_reverse): min() alone let a reversing truck arrive at full
            # reverse speed and stop past the goal region.
            command = np.array([min(max(command[0], -cap), cap), command[1]])
        return Cycle(now_ns, DRIVING, command, rollouts=plan.rollouts, best_cost=plan.cost,
                     goal_distance=distance, clearance=clearance(costmap, pose), odom_stamp_ns=odom_ns,
                     pose=pose, plan=plan, costmap=costmap, goal_status=status_of_goal,
                     no_progress=no_progress)

    def _approach_cap(self, pose: np.ndarray) -> float | None:
        """The goal approach's speed cap at ``pose`` (None: no cap). The cost stops counting at the
        goal region, so plans arrive at full speed; the cap lets a stop at max_decel end at the
        goal instead of metres past it."""
        if not (self.settings.navigator.goal_approach and self.settings.vehicle.actuator_limits):
            return None
        return math.sqrt(2.0 * self.settings.vehicle.max_decel * float(np.hypot(*(pose[:2] - self.goal))))

    def _reset_recovery(self) -> None:
        """A new goal or track: the recovery's attempts and the hold clock start over."""
        self.recovery.reset()
        self._still_since_ns = None

    def _track_standstill(self, now_ns: int, status: str, published: np.ndarray, monitor: bool) -> None:
        """The hold clock: cycles driving to the goal (or stuck) at a published speed below _HOLD_SPEED."""
        moving = abs(float(published[0])) >= _HOLD_SPEED
        if monitor:
            self._monitor_held = True
        elif moving:
            self._monitor_held = False
        if status in (DRIVING, STUCK) and not moving:
            if self._still_since_ns is None:
                self._still_since_ns = now_ns
        else:
            self._still_since_ns = None

    def _hold(self, now_ns: int, command: np.ndarray, pose: np.ndarray, costmap: Costmap):
        """A feasible plan that cannot move the truck held (standing or creeping): recovery's turn
        (None: the plan drives). The cause (collision monitor or a standstill plan) goes to diagnostics."""
        nav = self.settings.navigator
        held_s, why = 0.0, ""
        if not self.recovery.escaping_hold:
            if self._still_since_ns is None or abs(float(self.stage.previous[0])) >= _HOLD_SPEED:
                return None
            if self.stage.refuses(pose, command, costmap):
                why = "held by the collision monitor"
            elif abs(float(command[0])) < _HOLD_SPEED:
                why = ("held by the collision monitor, the plan a standstill" if self._monitor_held
                       else "standing still: the plan does not move the truck")
            else:
                return None
            held_s = (now_ns - self._still_since_ns) * 1e-9
        return self.recovery.held(now_ns, held_s, why, nav.recovery, self.settings.vehicle,
                                  self.settings.controller.dt, pose, costmap, self._escape_rank(pose, costmap))

    def _escape_rank(self, pose: np.ndarray, costmap: Costmap):
        """recovery_steer: how well a pose faces the goal, for choosing an escape's way back: the
        controller's own goal-distance term (straight line or geodesic, as the cost in force,
        progress checker's switch included) at the point one turning radius ahead. None: the
        option is off."""
        if not self.settings.navigator.recovery_steer:
            return None
        vehicle, goal, cost = self.settings.vehicle, self.goal, self.controller.cost_config
        reach = vehicle.wheelbase / math.tan(vehicle.max_steer)
        term = GoalDistanceTerm(1.0, cost.goal_distance, cost.geodesic_clearance)

        def rank(ends: np.ndarray) -> np.ndarray:
            # one batch whose first state is the truck's own pose: the geodesic field judges
            # reachability from a batch's first state
            batch = np.concatenate([np.asarray(pose, float)[None], ahead(ends, reach)])[None]
            return term.values(CostInputs(batch, np.zeros((1, 0, 2)), costmap, goal))[0, 1:]

        return rank

    def _check_progress(self, now_ns: int, distance: float) -> bool:
        """The progress checker's verdict; its reaction: the controller samples wider (and, with
        switch_to_geodesic, uses the geodesic cost-to-go) meanwhile."""
        was = self.progress.stalled
        stalled = self.progress.update(now_ns, distance)
        if stalled and not was:
            self._faults.append(self.progress.describe())
        geodesic = self.progress.use_geodesic and self.settings.cost.goal_distance != "geodesic"
        self.controller.set_progress_boost(self.progress.noise_scale, geodesic)
        return stalled

    def _no_solution(self, plan: Plan, costmap: Costmap) -> str | None:
        """Why the plan must not be driven (None: it may)."""
        command = np.asarray(plan.command, dtype=float)
        if command.shape != (2,) or not np.isfinite(command).all():
            return f"no solution: non-finite command {command.tolist()}"
        if not math.isfinite(plan.cost):
            return f"no solution: non-finite plan cost {plan.cost!r}"
        if plan.collided:
            steps = max(1, math.ceil(_NO_SOLUTION_HORIZON_S / self.settings.controller.dt))
            hits = costmap.collides(plan.states[1:steps + 1])
            if hits.any():
                return (f"no solution: the best plan collides {(int(np.argmax(hits)) + 1) * self.settings.controller.dt:.2f}"
                        f" s ahead (cost {plan.cost:.4g})")
        return None

    def _predict(self, pose: np.ndarray, latency_s: float) -> np.ndarray:
        """Advance ``pose`` by the command in force since the odometry stamp."""
        latency_s = min(max(latency_s, 0.0), self.settings.navigator.stale_timeout)
        steps = math.ceil(latency_s / self.settings.controller.dt)
        command = self.stage.previous  # what was published last, hence executing now
        if steps == 0 or not command[0]:
            return pose
        model = BicycleModel(self.stage.motion_vehicle, latency_s / steps)  # a recovery may reverse
        for _ in range(steps):
            pose = model.step(pose, command)
        return pose

    # -- settings ---------------------------------------------------------------------------------
    def _apply_pending(self) -> None:
        new, self._pending = self._pending, None
        if new is None or new == self.settings:
            return
        old = self.settings
        # shifts_per_cycle: the controller's actuator model holds each command for that many model
        # steps (control_rate / model_dt); a changed control_rate must rebuild it too.
        if ((new.method, new.controller, new.vehicle, new.cost, new.shifts_per_cycle)
                != (old.method, old.controller, old.vehicle, old.cost, old.shifts_per_cycle)):
            nominal = self.controller.nominal
            try:
                controller = self._make_controller(new)
            except (ValueError, TypeError, OverflowError) as exc:
                # settings that build no controller (a config valid by itself, e.g. seed=-1, which
                # numpy refuses): refused and named, the settings in force kept; this raised out of
                # cycle() (the ROS node's range checks refuse them before they get here)
                self._faults.append(f"settings refused: the controller cannot be built: {exc}")
                return
            self.controller = controller
            if nominal.shape == self.controller.nominal.shape and new.controller.dt == old.controller.dt:
                self.controller.reset(nominal=nominal)  # warm start across a retune (clipped to new limits)
        # the stage's stopping rule steps at the model's dt: a live model_dt change rebuilds it too
        if (new.vehicle, new.navigator, new.controller.dt) != (old.vehicle, old.navigator, old.controller.dt):
            previous, rolling = self.stage.previous, self.stage.rolling  # limits change; the truck's motion does not
            self.stage = self._make_stage(new)
            self.stage.reset(previous, rolling)
        self.controller.stopping_rule = self.stage.planner_rule()  # a new controller, or a new monitor
        if (new.local_map, new.vehicle) != (old.local_map, old.vehicle):
            fresh = RollingCostmap(new.local_map, new.vehicle)
            fresh.adopt(self.map)  # the obstacles seen stay (a new grid is resampled, not emptied)
            self.map = fresh
        self.gate.configure(self._gate_config(new))
        self.progress.config = new.navigator.progress
        self.settings = new

    @staticmethod
    def _gate_config(settings: NavigatorSettings) -> GateConfig:
        return GateConfig(settings.track, settings.navigator.stale_timeout, settings.navigator.period)

    @staticmethod
    def _make_stage(settings: NavigatorSettings) -> CommandStage:
        nav = settings.navigator
        return CommandStage(settings.vehicle, nav.period, settings.controller.dt, nav.safety_time,
                            reverse_speed=nav.recovery_speed if nav.recovery_reverse else 0.0)

    @staticmethod
    def _make_controller(settings: NavigatorSettings) -> Controller:
        # The plan holds each control as long as the cycle executes it: one control period.
        fields = {**_fields(settings.controller), "hold_steps": settings.shifts_per_cycle}
        return make_controller(settings.method, settings.vehicle, settings.cost, **fields)


def clearance(costmap: Costmap, pose: np.ndarray) -> float:
    """Metres from the footprint's covering circles to the nearest occupied cell (inf: none; the
    rolling map's outside is free), for diagnostics: ``Costmap.footprint_clearance`` of one pose."""
    return float(costmap.footprint_clearance(np.asarray(pose, float)))


def _fields(config) -> dict:
    return {name: getattr(config, name) for name in config.__dataclass_fields__}


def with_method(settings: NavigatorSettings, method: str, **controller_settings) -> NavigatorSettings:
    """The same settings with another controller (its defaults, the common fields kept)."""
    common = {k: v for k, v in _fields(settings.controller).items() if k in SamplerConfig.__dataclass_fields__}
    common.update(controller_settings)
    return replace(settings, method=method, controller=make_config(method, **common))
