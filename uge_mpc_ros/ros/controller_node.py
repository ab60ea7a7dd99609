"""``uge_mpc_node``: the controller on the vehicle, a managed (lifecycle) node around ``Navigator``.

Names are relative, so ``-r __ns:=/truck`` moves them all: inputs ``scan`` (sensor-data QoS),
``odom`` (best effort: matches reliable and best-effort drivers), ``goal_pose``, ``e_stop``
(std_msgs/Bool, true = stop); outputs ``cmd_vel`` (Twist: linear.x = v, angular.z =
v tan(delta)/L) and ``drive`` (AckermannDriveStamped), both reliable with depth 1;
``/diagnostics`` (absolute, by convention: one status per cycle and a 1 Hz summary);
``~/config`` (parameters as applied, JSON, latched) for faithful replay; ``~/goal_status``
(JSON, latched); ``~/enable`` (std_srvs/SetBool, false = stop); with visualisation
``~/candidates``, ``~/plan``, ``~/costmap``.

Life cycle: configure builds the navigator and the subscriptions, activate starts the cycle
timer, deactivate stops it and sends a zero command, cleanup drops the navigator, shutdown
ends the process (exit 0). ``autostart`` (default true) runs configure + activate at startup.

Time: the cycle runs on the node's ROS clock (system time, or ``/clock`` with
``use_sim_time``); that is the time the navigator compares stamps with. The timer never
queues cycles (rcl skips missed periods; overruns are counted as deadline misses). The ROS
callbacks run in one executor thread; a watchdog on the steady clock, in a thread of its own
(``safety_thread.py``), sends zero commands while no cycle has published for
``watchdog_timeout`` (``/clock`` paused, a cycle stalled) and publishes the 1 Hz summary. A
backward jump of the ROS clock clears the navigator's inputs and map.
"""

from __future__ import annotations

import math
import re
import threading
import time
from dataclasses import replace

import numpy as np
from ackermann_msgs.msg import AckermannDriveStamped
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PolygonStamped, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType, JumpThreshold, TimeJump
from rclpy.duration import Duration
from rclpy.event_handler import PublisherEventCallbacks, QoSRequestedIncompatibleQoSInfo, SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_policy_name_from_kind, qos_profile_sensor_data
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Bool, String
from std_srvs.srv import SetBool
from visualization_msgs.msg import MarkerArray

from .. import kernels
from ..dynamics import VehicleConfig
from ..navigator import Cycle, Navigator
from . import conversions as cv
from .clock_guard import refuse_negative_clock
from .footprint import footprint_msg
from .lifecycle_guard import logs_exceptions, refuse_unavailable_transitions
from .parameter_guard import guard_parameter_requests
from .node_status import ERROR, LEVEL_NAMES, OK, WARN, EStop, GoalTracker, SummaryWindow, cost_term_values, level_of
from .params import (SPEC_BY_NAME, SPECS, check_node_values, descriptor, goal_from_values, is_safety_parameter,
                     ros_value, safety_notes, settings_from_values)
from .runtime import StartupError, refuse_unknown_parameters, run_node
from .safety_thread import SafetyThread
from .tf_listener import TfListener

NAME = "uge_mpc_node"
SETTINGS_DEFAULT_VEHICLE = VehicleConfig()  # unconfigured, when the parameters make no vehicle
SUCCESS, FAILURE = TransitionCallbackReturn.SUCCESS, TransitionCallbackReturn.FAILURE
RELIABLE1 = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# A best-effort subscription matches best-effort and reliable publishers alike (REP 2003).
BEST_EFFORT10 = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
SUMMARY_PERIOD = 1.0  # s, steady clock
WATCHDOG_PERIOD = 0.05  # s, steady clock


def _qos_text(qos: QoSProfile) -> str:
    return f"reliability {qos.reliability.name.lower()}, durability {qos.durability.name.lower()}, depth {qos.depth}"


def limited_from(sent: np.ndarray, command: np.ndarray, vehicle, period: float,
                 in_effect: np.ndarray | None = None) -> np.ndarray:
    """``command`` within one period's max_accel and max_steer_rate of ``sent`` (speeding up
    and steering only: braking towards zero is never held back). A command that brakes from
    ``in_effect`` (the one it was shaped from) does not rise above ``sent`` either."""
    v0, d0 = float(sent[0]), float(sent[1])
    v, d = float(command[0]), float(command[1])
    dv, dd = vehicle.max_accel * period, vehicle.max_steer_rate * period
    if in_effect is not None and abs(v) <= abs(float(in_effect[0])) and v * v0 >= 0.0:
        dv = 0.0  # braking: from what was sent, never up again
    if v > v0 >= 0.0 or (v > v0 and v > 0.0):
        v = min(v, max(v0, 0.0) + dv)
    elif v < v0 <= 0.0 or (v < v0 and v < 0.0):
        v = max(v, min(v0, 0.0) - dv)
    return np.array([v, min(max(d, d0 - dd), d0 + dd)])


class ControllerNode(LifecycleNode):
    def __init__(self) -> None:
        super().__init__(NAME)
        refuse_unavailable_transitions(self)  # rclpy would end the process on one
        guard_parameter_requests(self)  # likewise on a ParameterValue.type it does not know
        refuse_negative_clock(self)  # and on a /clock before 1970 with use_sim_time
        for spec in SPECS:
            self.declare_parameter(spec.name, ros_value(spec.default), descriptor(spec))
        refuse_unknown_parameters(self)  # a misspelt name in the params file must not pass unseen
        self.values = {spec.name: self.get_parameter(spec.name).value for spec in SPECS}
        self.navigator: Navigator | None = None
        self.estop = EStop()
        self.goals = GoalTracker()
        self.active = False
        self.finished = False  # after the shutdown transition: run_node ends the process
        self.frame = "odom"
        self.late_cycles = self.watchdog_stops = 0
        self._configure_error = ""
        self._transition_error = ""  # what a lifecycle callback raised last (logs_exceptions)
        self._config_dirty = True
        self.rate = 0.0
        self._last_start_ns: int | None = None
        self._last_status, self._last_goal = "", ""
        self._last_level, self._last_message = WARN, "unconfigured"
        self._warned: dict[str, float] = {}  # warning kind -> when last logged
        self._window = SummaryWindow()
        self._subs: list = []
        self._odom_sub = None  # also in _subs: its publishers are counted
        self.cycle_timer = None
        # Commands leave from the cycle and from the watchdog thread: one at a time.
        self._cmd_lock = threading.Lock()
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._last_cycle_steady = self.steady.now().nanoseconds
        self._stalled = False
        self._sent_outside_cycle: np.ndarray | None = None  # guarded by _cmd_lock
        self._last_sent = np.zeros(2)  # the command published last (guarded by _cmd_lock)

        # Always present, whatever the lifecycle state: commands (for the zero on deactivate
        # and shutdown), diagnostics, goal status and the e-stop inputs.
        self.cmd_pub = self._publisher(Twist, "cmd_vel", RELIABLE1)
        self.drive_pub = self._publisher(AckermannDriveStamped, "drive", RELIABLE1)
        self.diag_pub = self._publisher(DiagnosticArray, "/diagnostics", QoSProfile(depth=10))
        self.config_pub = self._publisher(String, "~/config", LATCHED)
        self.goal_status_pub = self._publisher(String, "~/goal_status", LATCHED)
        self._estop_sub = self._subscription(Bool, "e_stop", lambda m: self._on_estop("topic", bool(m.data)),
                           QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.create_service(SetBool, "~/enable", self._on_enable)
        self._publish_goal_status()
        self.tf = TfListener(self, self.values["base_frame"])  # LiDAR mount, goals in other frames
        self.footprint_pub = self.create_publisher(PolygonStamped, "~/footprint", LATCHED)  # for RViz
        self._goal_yaw: float | None = None  # heading of a goal_pose being applied
        self._odom_pubs_checked = -math.inf  # when the odometry topic's publishers were last counted
        # A goal_pose in another frame (RViz's 'map'): (frame, x, y) as sent, re-expressed in the
        # odometry frame each cycle, so a map -> odom correction (relocalisation) moves it too
        self._goal_anchor: tuple[str, float, float] | None = None
        self._anchor_pending: tuple[str, float, float] | None = None  # the anchor of a goal being applied

        self.add_on_set_parameters_callback(self._validate)
        self.add_post_set_parameters_callback(self._apply)
        self._jump_handle = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=None, min_backward=Duration(nanoseconds=-1), on_clock_change=True),
            post_callback=self._on_time_jump)
        # beside a stalled cycle: its own thread, not an executor's (safety_thread.py says why)
        self.safety = SafetyThread(self._on_watchdog, self._on_summary, WATCHDOG_PERIOD, SUMMARY_PERIOD,
                                   on_error=lambda text: self.get_logger().error(text))

        if self.values["autostart"]:
            if self.trigger_configure() != SUCCESS:
                raise StartupError(self._configure_error or self._transition_error
                                   or "configure failed (see the log)")
            if self.trigger_activate() != SUCCESS:
                raise StartupError(self._transition_error or "activate failed (see the log)")
        self.safety.start()  # after the start-up transitions: it never sees a half-built node

    # -- QoS-checked endpoints --------------------------------------------------------------------
    def _publisher(self, msg_type, topic: str, qos: QoSProfile):
        pub = self.create_publisher(msg_type, topic, qos, event_callbacks=PublisherEventCallbacks(
            incompatible_qos=lambda info: self._incompatible(pub.topic_name, "subscription", qos, info)))
        return pub

    def _subscription(self, msg_type, topic: str, callback, qos: QoSProfile):
        sub = self.create_subscription(msg_type, topic, callback, qos, event_callbacks=SubscriptionEventCallbacks(
            incompatible_qos=lambda info: self._incompatible(sub.topic_name, "publisher", qos, info)))
        return sub

    def _incompatible(self, topic: str, other: str, qos: QoSProfile, info: QoSRequestedIncompatibleQoSInfo) -> None:
        self._warn(f"{topic}: a {other} with incompatible QoS does not match ({qos_policy_name_from_kind(info.last_policy_kind)} "
                   f"policy; {info.total_count} so far); this side offers/requests {_qos_text(qos)}", every=10.0)

    # -- lifecycle --------------------------------------------------------------------------------
    @logs_exceptions  # rclpy would turn an exception into ERROR without a log line
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            settings = settings_from_values(self.values)
            goal = goal_from_values(self.values)
            check_node_values(self.values)
        except ValueError as exc:
            self._configure_error = f"invalid parameters: {exc}"
            self.get_logger().error(f"configure refused: {self._configure_error}")
            return FAILURE
        self._threads = kernels.set_threads(self.values["threads"])  # before the warm-up compiles
        self.navigator = Navigator(settings)
        self.navigator.set_goal(goal)
        self.navigator.set_estop(self.estop.active)
        warm = self.navigator.warm_up()
        self.footprint_pub.publish(footprint_msg(settings.vehicle, self.values["base_frame"]))
        self._odom_sub = self._subscription(Odometry, "odom", self._on_odom, BEST_EFFORT10)
        self._subs = [
            self._subscription(LaserScan, "scan", self._on_scan, qos_profile_sensor_data),
            self._odom_sub,
            self._subscription(PoseStamped, "goal_pose", self._on_goal, RELIABLE1),
        ]
        if self.goals.set_goal(goal):
            self._publish_goal_status()
        self._config_dirty = True  # publish the configuration with the first cycle
        self._log_startup(warm)
        self._last_level, self._last_message = WARN, "inactive"
        return SUCCESS

    @logs_exceptions
    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        rate = self.navigator.settings.navigator.control_rate
        self.rate = rate
        self._last_start_ns = None
        self._last_cycle_steady = self.steady.now().nanoseconds
        self.cycle_timer = self.create_timer(1.0 / rate, self._on_timer)
        self.active = True
        if self.goals.resume():
            self._publish_goal_status()
        self.get_logger().info(f"active: cycling at {rate:g} Hz on the "
                               f"{'simulated (/clock)' if self._sim_time() else 'system'} ROS clock")
        return super().on_activate(state)

    @logs_exceptions
    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop_cycling()
        if self.goals.abort("node deactivated"):
            self._publish_goal_status()
        self.get_logger().info("inactive: zero command sent, cycle timer stopped")
        return super().on_deactivate(state)

    @logs_exceptions
    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._drop_navigator()
        self.get_logger().info("unconfigured: navigator and subscriptions dropped")
        return super().on_cleanup(state)

    @logs_exceptions
    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop_cycling()
        if self.goals.abort("node shut down"):
            self._publish_goal_status()
        self._drop_navigator()
        self.finished = True
        self.get_logger().info("finalized: exiting")
        return SUCCESS

    @logs_exceptions
    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop_cycling()
        self._drop_navigator()
        self.get_logger().error(f"error in transition from {state.label}: zero command sent, back to unconfigured")
        return SUCCESS

    def _stop_cycling(self) -> None:
        self.active = False
        if self.cycle_timer is not None:
            self.cycle_timer.cancel()
            self.destroy_timer(self.cycle_timer)
            self.cycle_timer = None
        self._publish_command(self._held_stop(), self.get_clock().now().nanoseconds, last=True)
        self._last_level, self._last_message = WARN, "inactive"

    def _drop_navigator(self) -> None:
        for sub in self._subs:
            self.destroy_subscription(sub)
        self._subs, self._odom_sub = [], None
        self.navigator = None
        self._last_level, self._last_message = WARN, "unconfigured"

    def _sim_time(self) -> bool:
        return bool(self.get_parameter("use_sim_time").value)

    def _log_startup(self, warm_s: float) -> None:
        """Every value the vehicle's safety depends on, where an operator looks first."""
        s = self.navigator.settings
        v, nav = s.vehicle, s.navigator
        log = self.get_logger()
        topics = ", ".join(x.topic_name for x in self._subs + [self.cmd_pub, self.drive_pub])
        log.info(f"{self.get_fully_qualified_name()}: {s.method}, budget {s.controller.sample_budget}, "
                 f"goal {None if self.navigator.goal is None else self.navigator.goal.tolist()}, "
                 f"{self._threads} kernel thread(s), warm-up {warm_s * 1e3:.0f} ms; topics {topics}")
        log.info(f"safety: v_max {v.v_max:g} m/s, v_min {v.v_min:g} m/s, allow_reverse {v.allow_reverse}, "
                 f"max_steer {math.degrees(v.max_steer):.1f} deg, footprint {v.length:g} x {v.width:g} m "
                 f"(offset {v.footprint_offset:g} m), control_rate {nav.control_rate:g} Hz, "
                 f"stale_timeout {nav.stale_timeout:g} s, safety_time {nav.safety_time:g} s, "
                 f"watchdog_timeout {self.values['watchdog_timeout']:g} s, goal_radius {s.cost.goal_radius:g} m, "
                 f"lidar_offset {nav.lidar_offset:g} m, use_sim_time {self._sim_time()}, "
                 f"e-stop {self.estop.describe()}")
        for note in safety_notes(self.values):
            if note.startswith("collision monitor is OFF"):
                note += ". The vehicle params file (config/uge_mpc.yaml, keyed /**) sets 0.3 s: was it loaded?"
            log.warning(note)

    # -- parameters -------------------------------------------------------------------------------
    def _validate(self, params: list[Parameter]) -> SetParametersResult:
        ours = [p for p in params if p.name in SPEC_BY_NAME]  # use_sim_time etc. belong to rclpy
        if not ours:
            return SetParametersResult(successful=True)
        values = {**self.values, **{p.name: p.value for p in ours}}
        try:
            settings_from_values(values)
            goal_from_values(values)
            check_node_values(values)
        except ValueError as exc:
            names = ", ".join(p.name for p in ours)
            return SetParametersResult(successful=False, reason=f"refused ({names}): {exc}")
        return SetParametersResult(successful=True)

    def _apply(self, params: list[Parameter]) -> None:
        ours = [p for p in params if p.name in SPEC_BY_NAME]
        if not ours:
            return
        old_goal = goal_from_values(self.values)
        old_values, self.values = self.values, {**self.values, **{p.name: p.value for p in ours}}
        self._announce_changes(old_values)
        goal = goal_from_values(self.values)
        changed = (goal is None) != (old_goal is None) or (goal is not None and not np.array_equal(goal, old_goal))
        yaw, self._goal_yaw = self._goal_yaw, None
        if any(p.name in ("goal_x", "goal_y", "goal_enabled") for p in ours):
            # a goal set any other way (a parameter, a goal_pose in the odometry frame) is not anchored
            self._goal_anchor, self._anchor_pending = self._anchor_pending, None
        if self.navigator is not None:
            self.navigator.reconfigure(settings_from_values(self.values))  # taken at the next cycle
            if any(p.name in ("goal_x", "goal_y", "goal_enabled") for p in ours):
                # one call per change: the navigator tells a moved goal from the same one re-sent
                self.navigator.set_goal(goal, yaw)
        # the goal in force: a re-sent goal within the tolerances leaves the navigator's goal (and
        # its reached latch) as it was, and so ~/goal_status too (it flapped to active and back)
        in_force = self.navigator.goal if self.navigator is not None else goal
        if changed and self.goals.set_goal(in_force):
            self._publish_goal_status()
        self._config_dirty = True

    def _announce_changes(self, old: dict) -> None:
        """Every live change in the log; a safety setting's as a warning, and a check it turns off
        or weakens as an error, so nothing on a running vehicle changes unseen."""
        def plain(v):  # ROS arrays arrive as array.array, defaults are lists
            return tuple(v) if isinstance(v, (list, tuple)) or type(v).__name__ == "array" else v

        changed = {k: (plain(old[k]), plain(v)) for k, v in self.values.items()
                   if plain(old.get(k)) != plain(v) and k not in ("goal_x", "goal_y", "goal_enabled")}  # _on_goal logs
        safety = {k: ov for k, ov in changed.items() if is_safety_parameter(k)}
        if not changed:
            return
        text = ", ".join(f"{k} {o!r} -> {n!r}" for k, (o, n) in changed.items())
        if safety:
            self.get_logger().warning(f"safety parameter(s) changed while {self._state_label()}: {text}")
        else:
            self.get_logger().info(f"parameter(s) changed: {text}")
        before = set(safety_notes(old))
        for note in safety_notes(self.values):
            if note not in before:
                self.get_logger().error(note)
        if any(k.startswith("vehicle.") for k in safety) and self.navigator is not None:
            vehicle = settings_from_values(self.values).vehicle  # RViz shows the footprint checked
            self.footprint_pub.publish(footprint_msg(vehicle, self.values["base_frame"]))

    # -- inputs -----------------------------------------------------------------------------------
    def _on_scan(self, msg: LaserScan) -> None:
        if self.navigator is None:
            return
        mount, changed = self.tf.scan_mount(msg.header.frame_id, self.navigator.settings.navigator.lidar_mount)
        if changed:
            self.navigator.map.clear()  # what was fused with the previous mount is void
        scan = replace(cv.scan_of_msg(msg, self.values["scan_deskew"], self.values["scan_time_reversed"]), mount=mount,
                       mount_problem=self.tf.mount_problem(msg.header.frame_id))
        self.navigator.on_scan(cv.stamp_ns(msg.header.stamp), scan)  # checked at the cycle

    def _on_odom(self, msg: Odometry) -> None:
        if self.navigator is None:
            return
        self._check_odom_publishers()
        problem = cv.quaternion_problem(msg.pose.pose.orientation)
        if problem is not None:
            self._warn(f"odom: {problem}")
        pose = cv.pose_of_odom(msg)
        child, base = msg.child_frame_id.lstrip("/"), self.values["base_frame"]
        if child and child != base and np.isfinite(pose).all():
            # the pose of another frame of the vehicle: the footprint and the LiDAR are placed
            # from base_frame's, so it is moved there through TF, or refused (never used as is)
            pose, why = self.tf.base_pose_of(child, pose)
            if pose is None:
                reason = self.navigator.gate.refuse_odom(
                    f"odom refused: child_frame_id {child!r} is not base_frame {base!r} and TF does not give "
                    f"{base!r} -> {child!r} ({why}); set base_frame or publish the transform")
                self._warn(f"{reason} ({self.navigator.odom_refused} refused)")
                return
        reason = self.navigator.on_odom(cv.stamp_ns(msg.header.stamp), pose, msg.header.frame_id)
        if reason is not None:
            self._warn(f"{reason} ({self.navigator.odom_refused} refused)")
        else:
            self.frame = self.navigator.odom_frame or self.frame

    def _check_odom_publishers(self) -> None:
        """Two estimators on one odometry topic (the wheel driver and robot_localization's EKF
        both on odom) interleave two tracks that drift apart: a track zig-zagging between them
        (scan poses between the two), or, once farther apart than a jump, every other message
        refused. Nothing in a message names its publisher: warn by count."""
        now = time.monotonic()
        if now - self._odom_pubs_checked < 1.0 or self._odom_sub is None:
            return
        self._odom_pubs_checked = now
        count = self._odom_sub.get_publisher_count()
        if count > 1:
            self._warn(f"{self._odom_sub.topic_name} has {count} publishers: their poses interleave (two estimators "
                       f"drift apart: a zig-zag track, or every other message refused as a jump); remap odom to "
                       f"one of them", every=10.0)

    def _on_goal(self, msg: PoseStamped) -> None:
        goal = self.tf.goal_in(self.frame, msg.header.frame_id, *(float(v) for v in cv.goal_of_pose(msg)))
        if goal is None:  # no transform to the odometry frame: refused, the reason logged
            return
        x, y = goal
        frame = msg.header.frame_id.lstrip("/")
        # anchored in a frame above odom (map, world); one below it (base_link: RViz's fixed frame
        # on the truck, "5 m ahead") moves with the truck: converted once, as Nav2 does
        fixed = frame not in ("", self.frame) and not self.tf.tree.is_below(frame, self.frame)
        self._anchor_pending = (frame, *(float(v) for v in cv.goal_of_pose(msg))) if fixed else None
        # the heading counts for the goal tolerance only in the odometry frame (not rotated here)
        yaw = cv.yaw_of(msg.pose.orientation) if msg.header.frame_id.lstrip("/") in ("", self.frame) else math.nan
        self._goal_yaw = yaw if math.isfinite(yaw) else None  # taken by _apply
        # atomically: one _apply, one set_goal, one goal status (not one per coordinate)
        result = self.set_parameters_atomically([Parameter("goal_x", value=x), Parameter("goal_y", value=y),
                                                 Parameter("goal_enabled", value=True)])
        self._goal_yaw = self._anchor_pending = None
        if not result.successful:
            self.get_logger().warning(f"goal_pose refused: {result.reason}")
        else:
            self.get_logger().info(f"goal ({x:.2f}, {y:.2f}) from goal_pose", throttle_duration_sec=2.0)

    def _follow_goal_anchor(self) -> None:
        """A goal sent in another frame (map) stays where it was sent in that frame: re-expressed in
        the odometry frame with the latest transforms, it moves when map -> odom is corrected (a
        relocalisation) by more than goal_tolerance. Converted once, the truck drove to where the
        goal had been before the correction, and reported it reached there."""
        if self._goal_anchor is None or not self.values["goal_enabled"]:
            return
        frame, x, y = self._goal_anchor
        point = self.tf.goal_in(self.frame, frame, x, y, quiet=True)
        if point is None:
            return  # the transform went away: the goal stays where it last was
        old = (self.values["goal_x"], self.values["goal_y"])
        tolerance = self.navigator.settings.navigator.goal_tolerance
        if math.hypot(point[0] - old[0], point[1] - old[1]) <= tolerance:
            return
        self._anchor_pending = self._goal_anchor
        result = self.set_parameters_atomically([Parameter("goal_x", value=point[0]),
                                                 Parameter("goal_y", value=point[1])])
        self._anchor_pending = None
        if result.successful:
            self._warn(f"goal ({x:.2f}, {y:.2f}) in {frame!r} moved with {frame} -> {self.frame}: now "
                       f"({point[0]:.2f}, {point[1]:.2f}) in {self.frame!r} (was ({old[0]:.2f}, {old[1]:.2f}))")
        else:
            self._warn(f"goal in {frame!r} not moved with {frame} -> {self.frame}: {result.reason}")

    def _vehicle_in_effect(self) -> VehicleConfig:
        """The navigator's vehicle, or without one (unconfigured: before configure, after cleanup)
        the one the parameters give: the zero sent then (shutdown after cleanup) carried the
        default vehicle's max_decel and max_steer_rate, not the truck's. The defaults only when the
        parameters do not make a vehicle (a configure refused them)."""
        if self.navigator is not None:
            return self.navigator.settings.vehicle
        try:
            return settings_from_values(self.values).vehicle
        except ValueError:
            return SETTINGS_DEFAULT_VEHICLE

    def _held_stop(self) -> np.ndarray:
        """Zero speed with the steering last sent: a stop on the arc being driven (the drive brakes
        at the max_decel it is sent), never a steering jump."""
        with self._cmd_lock:
            return np.array([0.0, self._last_sent[1]])

    def _estop_command(self) -> tuple[np.ndarray, float, float]:
        """The e-stop's command: braking at emergency_decel through the command stage (the
        steering held), or zero when there is no navigator (nothing was commanded)."""
        if self.navigator is None:
            v = self._vehicle_in_effect()
            return np.zeros(2), v.emergency_decel, v.max_steer_rate
        shaped = self.navigator.stage.shape(np.zeros(2), e_stop=True)
        return shaped.command, shaped.acceleration, shaped.steering_rate

    def _on_estop(self, source: str, stop: bool) -> bool:
        """Latch or release one e-stop input; a new stop goes out at once, not at the next cycle."""
        changed = self.estop.set(source, stop)
        if self.navigator is not None:
            self.navigator.set_estop(self.estop.active)
        if changed and self.estop.active:
            if self.active:
                self._publish_command(self._held_stop(), self.get_clock().now().nanoseconds)
            self.get_logger().error(f"E-STOP: {self.estop.describe()}; zero commands until released")
        elif changed:
            self.get_logger().warning(f"e-stop released: {self.estop.describe()}")
        if source == "topic" and not stop and self._estop_sub.get_publisher_count() > 1:
            # a Bool carries no sender (nor does rclpy's MessageInfo): any publisher's false
            # releases the stop another one holds, e.g. a dashboard's heartbeat a remote's stop
            self._warn(f"e_stop has {self._estop_sub.get_publisher_count()} publishers: a false from any of them "
                       f"releases a stop another holds; give each button its own node or use ~/enable", every=10.0)
        return changed

    def _on_enable(self, request: SetBool.Request, response: SetBool.Response) -> SetBool.Response:
        self._on_estop("service", not request.data)
        response.success = True
        response.message = f"e-stop {self.estop.describe()}"
        return response

    def _on_time_jump(self, jump: TimeJump) -> None:
        """A backward jump (a bag played with --loop, a simulator restart) or a switch between
        system and simulated time voids every stored stamp: start from empty inputs."""
        self.tf.on_time_jump()  # also while unconfigured: the tree outlives the navigator
        if self.navigator is None:
            return
        self.navigator.reset_inputs()
        self._last_start_ns = None
        self.get_logger().warning(f"ROS time jumped by {jump.delta.nanoseconds * 1e-9:+.3f} s "
                                  f"({jump.clock_change.name}): odometry, scans and local map cleared, "
                                  f"dynamic transforms dropped")

    # -- the cycle --------------------------------------------------------------------------------
    def _on_timer(self) -> None:
        if not self.active or self.navigator is None:
            return
        now = self.get_clock().now().nanoseconds
        period_ns = int(1e9 / self.rate)
        if self._last_start_ns is not None and now - self._last_start_ns > 1.5 * period_ns:
            self.late_cycles += 1  # the previous cycle (or the machine) made this one late
        self._last_start_ns = now
        dirty, self._config_dirty = self._config_dirty, False
        with self._cmd_lock:
            outside, self._sent_outside_cycle = self._sent_outside_cycle, None
        if outside is not None:
            self.navigator.stage.reset(outside)
        self._follow_goal_anchor()
        try:
            cycle = self.navigator.cycle(now)
        except Exception as exc:  # noqa: BLE001 - a bug must stop the vehicle, not the node
            self.get_logger().error(f"cycle failed, commanding standstill: {exc!r}")
            self._publish_command(self._held_stop(), now, from_cycle=True)
            self._record("error", ERROR, f"cycle failed: {exc!r}", 0.0)
            return
        if dirty:
            self.config_pub.publish(String(data=cv.config_json(self.values, now)))
        self._publish_command(cycle.command, now, from_cycle=True, limits=(cycle.acceleration, cycle.steering_rate),
                              shaped_estop=cycle.status == "e_stop", in_effect=cycle.command_in_effect)
        if self.values["diagnostics"]:
            nav = self.navigator
            totals = {"cycles": nav.cycles, "deadline_misses": nav.misses,
                      "late_cycles": self.late_cycles, "safety_stops": nav.safety_stops,
                      "scans_refused": nav.dropped_scans, "empty_scans": nav.empty_scans,
                      "invalid_beams": nav.invalid_beams, "odom_refused": nav.odom_refused,
                      "no_solution": nav.no_solution, "watchdog_stops": self.watchdog_stops,
                      # progress checker: 1 while the distance to the goal is not falling; times it began
                      "no_progress": int(cycle.no_progress), "no_progress_events": nav.no_progress_events,
                      **cost_term_values(cycle.plan)}  # the chosen plan's cost per term
            self.diag_pub.publish(cv.diagnostics_msg(cycle, nav.settings.method, totals,
                                                     self.get_fully_qualified_name(), self.get_name()))
        self._publish_visualisation(cycle)
        self._report(cycle)
        level = level_of(cycle.status, cycle.deadline_miss, len(cycle.faults))
        self._record(cycle.status, level, cycle.status, cycle.compute_s * 1e3)
        if self.goals.on_cycle(cycle.status, cycle.faults):
            self._publish_goal_status()
        if cycle.deadline_miss:
            self.get_logger().warning(
                f"cycle took {cycle.compute_s * 1e3:.1f} ms > period {1e3 / self.rate:.0f} ms "
                f"({self.navigator.misses} misses)", throttle_duration_sec=5.0)
        self._retime()

    def _record(self, status: str, level: int, message: str, compute_ms: float) -> None:
        with self._cmd_lock:  # the summary takes the window from the other thread
            self._window.add(status, level, compute_ms)
            self._last_level, self._last_message = level, message

    def _report(self, cycle: Cycle) -> None:
        """Throttled warnings for what the operator must know; one line when it clears."""
        log = self.get_logger()
        for fault in cycle.faults:
            if not fault.startswith("odom refused"):  # those are logged on arrival
                self._warn(fault)
        if cycle.status in ("stale_odom", "stale_scan"):
            which = "odometry" if cycle.status == "stale_odom" else "scans"
            newest = cycle.odom_stamp_ns if cycle.status == "stale_odom" else cycle.scan_stamp_ns
            # odometry that arrives, but stamped on another clock, is stale too: say how old it is
            age = "" if newest < 0 else (f" (the newest is {(cycle.stamp_ns - newest) * 1e-9:.3f} s old on the "
                                         f"{'simulated (/clock)' if self._sim_time() else 'system'} clock)")
            self._warn(f"no fresh {which} for more than stale_timeout{age}: commanding standstill")
        elif self._last_status in ("stale_odom", "stale_scan"):
            log.info(f"data back ({self._last_status} cleared): {cycle.status}")
        if cycle.goal_status in ("outside_window", "in_obstacle") and cycle.goal_status != self._last_goal:
            log.warning(f"goal is {cycle.goal_status.replace('_', ' ')} of the local costmap")
        self._last_status, self._last_goal = cycle.status, cycle.goal_status

    def _warn(self, text: str, every: float = 2.0) -> None:
        """A warning throttled per kind of problem (the text without its numbers)."""
        key = re.sub(r"[-+]?[0-9.]+(e[-+]?[0-9]+)?", "#", text)
        now = time.monotonic()
        if now - self._warned.get(key, -math.inf) >= every:
            self._warned[key] = now
            self.get_logger().warning(text)

    def _publish_command(self, command: np.ndarray, now: int, from_cycle: bool = False,
                         limits: tuple[float, float] | None = None, shaped_estop: bool = False,
                         in_effect: np.ndarray | None = None, last: bool = False) -> None:
        """Publish on cmd_vel and drive. Cycle commands come shaped by the navigator's command stage
        (rate limits); a zero sent from anywhere else (deactivate, watchdog, shutdown) carries
        max_decel in drive.acceleration, so the drive knows how hard it may brake. ``last``: no
        command follows (deactivate, shutdown, error): it stays zero under an e-stop too."""
        vehicle = self._vehicle_in_effect()
        accel, steer_rate = limits if limits is not None else (vehicle.max_decel, vehicle.max_steer_rate)
        if self.estop.active and not shaped_estop:
            # also covers a cycle that started before the stop arrived: brake at emergency_decel
            ramp, accel, steer_rate = self._estop_command()
            # the e-stop's ramp (non-zero for a few cycles) relies on the cycles that follow; a
            # drive holding a last one kept driving (2.4 m/s after an e-stop at 4 m/s), so the
            # last command is the zero, braked at emergency_decel
            command = command if last else ramp
        with self._cmd_lock:
            outside = self._sent_outside_cycle if from_cycle else None
            if outside is not None:
                # sent while this cycle computed (the watchdog's zero beside a stalled cycle): the
                # cycle shaped its command from the one before, so limit it again from the one sent
                command = limited_from(outside, command, vehicle, 1.0 / self.rate if self.rate > 0 else 0.1, in_effect)
            self.cmd_pub.publish(cv.twist_msg(command, vehicle.wheelbase))
            self.drive_pub.publish(cv.drive_msg(command, now, acceleration=accel, steering_rate=steer_rate))
            # a command sent outside the cycle (watchdog, deactivate, e-stop), or a cycle's limited
            # from one: the next cycle's rate limits start from it, not from the cycle's own
            self._sent_outside_cycle = (None if outside is None else np.asarray(command, float).copy()) \
                if from_cycle else np.asarray(command, float).copy()
            self._last_sent = np.asarray(command, float).copy()
            if from_cycle:
                self._last_cycle_steady = self.steady.now().nanoseconds
                if self._stalled:
                    self._stalled = False
                    self.get_logger().info("control cycles resumed")

    # -- steady-clock safety: watchdog and summary ------------------------------------------------
    def _on_watchdog(self) -> None:
        if not self.active:
            return
        silent_s = (self.steady.now().nanoseconds - self._last_cycle_steady) * 1e-9
        if silent_s <= self.values["watchdog_timeout"]:
            return
        self._publish_command(self._held_stop(), self.get_clock().now().nanoseconds)
        self.watchdog_stops += 1
        if not self._stalled:
            self._stalled = True
            self._last_level, self._last_message = ERROR, f"stalled: no cycle for {silent_s:.2f} s"
        self._warn(f"no control cycle for {silent_s:.2f} s (watchdog_timeout {self.values['watchdog_timeout']:g} s; "
                   f"{'/clock stopped? ' if self._sim_time() else ''}cycle stalled?): commanding zero", every=5.0)

    def _on_summary(self) -> None:
        """1 Hz, in diagnostic_updater's convention; on the steady clock, so it reports a stall."""
        with self._cmd_lock:
            window = self._window.take()
        state = self._state_label()
        if self._stalled:
            level, message = ERROR, "stalled: watchdog commanding zero"
        elif not self.active:
            level, message = WARN, state
        else:
            level = max(window["worst_level"], self._last_level) if window["cycles"] else ERROR
            message = self._last_message if window["cycles"] else "no cycle in the last second"
        nav = self.navigator
        goal = self.goals.status
        values = {
            "lifecycle_state": state, "e_stop": self.estop.describe(), "goal_state": goal.state,
            "goal": "" if goal.goal is None else f"{goal.goal[0]:.3f}, {goal.goal[1]:.3f}",
            "goal_reason": goal.reason, "cycles_last_period": window["cycles"],
            "statuses_last_period": window["statuses"],
            "compute_median_ms": round(window["compute_median_ms"], 3) if window["cycles"] else "",
            "compute_max_ms": round(window["compute_max_ms"], 3) if window["cycles"] else "",
            "watchdog_stops": self.watchdog_stops, "late_cycles": self.late_cycles,
            "clock": "sim (/clock)" if self._sim_time() else "system",
        }
        if nav is not None:
            values.update({"method": nav.settings.method, "cycles": nav.cycles, "deadline_misses": nav.misses,
                           "safety_stops": nav.safety_stops, "collision_monitor_s": nav.settings.navigator.safety_time,
                           "scans_refused": nav.dropped_scans, "odom_refused": nav.odom_refused,
                           "no_progress": int(nav.progress.stalled), "no_progress_events": nav.no_progress_events})
        self.diag_pub.publish(cv.summary_msg(level, f"{LEVEL_NAMES[level]}: {message}", values,
                                             self.get_clock().now().nanoseconds, self.get_fully_qualified_name(),
                                             self.get_name()))

    def _state_label(self) -> str:
        if self.active:
            return "active"
        return "inactive" if self.navigator is not None else ("finalized" if self.finished else "unconfigured")

    # -- outputs ----------------------------------------------------------------------------------
    def _publish_goal_status(self) -> None:
        self.goal_status_pub.publish(String(data=self.goals.status.to_json(self.get_clock().now().nanoseconds)))

    def _publish_visualisation(self, cycle: Cycle) -> None:
        if self.values["visualize"] and cycle.plan is not None:
            self._viz("markers", MarkerArray, "~/candidates").publish(cv.candidate_markers(cycle, self.frame))
            self._viz("plan", Path, "~/plan").publish(cv.path_msg(cycle.plan.states, cycle.stamp_ns, self.frame))
        every = self.values["costmap_every"]
        if self.values["publish_costmap"] and cycle.costmap is not None and self.navigator.cycles % every == 0:
            self._viz("costmap", OccupancyGrid, "~/costmap").publish(
                cv.occupancy_grid(cycle.costmap, cycle.stamp_ns, self.frame))

    def _viz(self, key: str, msg_type, topic: str):
        """Visualisation publishers, created when first asked for."""
        pubs = self.__dict__.setdefault("_viz_pubs", {})
        if key not in pubs:
            pubs[key] = self.create_publisher(msg_type, topic, 1)
        return pubs[key]

    def _retime(self) -> None:
        rate = self.navigator.settings.navigator.control_rate
        if rate != self.rate and self.cycle_timer is not None:  # a new timer from the next period on
            self.cycle_timer.cancel()
            self.destroy_timer(self.cycle_timer)
            self.rate = rate
            self.cycle_timer = self.create_timer(1.0 / rate, self._on_timer)
            self.get_logger().info(f"control rate now {rate:g} Hz")

    def shutdown(self) -> None:
        """Last words on SIGINT / SIGTERM: a zero command, so the vehicle does not keep the last one."""
        self.active = False
        self.safety.stop()
        self._publish_command(self._held_stop(), self.get_clock().now().nanoseconds, last=True)
        for pub in (self.cmd_pub, self.drive_pub):  # delivered before the writers go away
            pub.wait_for_all_acked(Duration(seconds=1.0))
        nav = self.navigator
        self.get_logger().info(f"stopping after {0 if nav is None else nav.cycles} cycles, "
                               f"{0 if nav is None else nav.misses} deadline misses, "
                               f"{self.watchdog_stops} watchdog stops")


    def destroy_node(self) -> None:
        self.safety.stop()  # no tick may touch a destroyed publisher
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    # one thread for the ROS callbacks; the watchdog has its own (see safety_thread.py)
    return run_node(ControllerNode, NAME, args, executor_factory=SingleThreadedExecutor)


if __name__ == "__main__":
    raise SystemExit(main())
