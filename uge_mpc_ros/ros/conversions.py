"""Messages <-> numpy. Readers take any object with the message's attributes, so they work on
rclpy messages and on the ones rosbags deserialises alike (bag replay needs no rclpy)."""

from __future__ import annotations

import array
import json
import math
from typing import Any

import numpy as np
from ackermann_msgs.msg import AckermannDriveStamped
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PoseStamped, Quaternion, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from sensor_msgs.msg import LaserScan
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from ..costmap import Costmap
from ..input_gate import Offered
from ..lidar import LidarConfig
from ..navigator import Cycle, Scan
from .node_status import ERROR, OK, WARN, level_of



# -- time and orientation -----------------------------------------------------------------------
def stamp_ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def to_stamp(ns: int) -> Time:
    return Time(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000))


def yaw_of(q: Any) -> float:
    """Yaw of a quaternion; a non-normalised one is normalised, a zero or non-finite one gives
    NaN (the navigator then refuses the pose; ``quaternion_problem`` says why)."""
    x, y, z, w = float(q.x), float(q.y), float(q.z), float(q.w)
    n2 = x * x + y * y + z * z + w * w
    if not math.isfinite(n2) or n2 < 1e-12:
        return math.nan
    if abs(n2 - 1.0) > 1e-6:
        n = math.sqrt(n2)
        x, y, z, w = x / n, y / n, z / n, w / n
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_problem(q: Any) -> str | None:
    """What is wrong with an orientation quaternion, or None."""
    n2 = float(q.x) ** 2 + float(q.y) ** 2 + float(q.z) ** 2 + float(q.w) ** 2
    if not math.isfinite(n2):
        return "non-finite quaternion"
    if n2 < 1e-12:
        return "zero quaternion"
    if abs(n2 - 1.0) > 1e-3:
        return f"non-normalised quaternion (norm {math.sqrt(n2):.4g}), normalised"
    return None


def quaternion(yaw: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


# -- odometry and scans -------------------------------------------------------------------------
def pose_of_odom(msg: Any) -> np.ndarray:
    p = msg.pose.pose
    return np.array([p.position.x, p.position.y, yaw_of(p.orientation)])


def odom_msg(pose: np.ndarray, speed: float, yaw_rate: float, ns: int, frame: str = "odom",
             child: str = "base_link") -> Odometry:
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = to_stamp(ns), frame, child
    msg.pose.pose.position.x, msg.pose.pose.position.y = float(pose[0]), float(pose[1])
    msg.pose.pose.orientation = quaternion(float(pose[2]))
    msg.twist.twist.linear.x, msg.twist.twist.angular.z = float(speed), float(yaw_rate)
    return msg


def scan_of_msg(msg: Any, deskew: bool = True, time_reversed: bool = False) -> Scan:
    """A LaserScan with ``angle_increment < 0`` (beams listed clockwise, as some drivers publish
    an inverted sensor) is the same set of beams listed the other way round: reversed here, so
    the map, which needs increasing angles, fuses it instead of refusing it. ``deskew``: keep the
    message's ``time_increment`` (the navigator then fuses each part of the sweep from the pose
    of its time); false, or a non-finite value: an instantaneous scan. ``time_reversed``: the
    driver lists the beams last measured first with a positive ``time_increment`` (Slamtec's
    drivers: the sensor turns clockwise, the listing runs counter-clockwise); the times are run
    backwards, so the stamp stays the first measured beam's. Intensities are not used."""
    with np.errstate(invalid="ignore"):  # any NaN payload becomes NaN (an ignored beam), silently
        ranges = np.asarray(msg.ranges, dtype=float)
    amin, inc, amax = float(msg.angle_min), float(msg.angle_increment), float(msg.angle_max)
    ti = float(getattr(msg, "time_increment", 0.0)) if deskew else 0.0
    ti = ti if math.isfinite(ti) else 0.0
    ti = -ti if time_reversed else ti
    if inc < 0 and math.isfinite(inc) and math.isfinite(amin) and ranges.size:
        first = amin + inc * (ranges.size - 1)  # the last beam listed is the most clockwise
        # angle_max keeps its distance to angle_min, so the gate's beam-count check still applies
        amin, inc, amax = first, -inc, first + (amin - amax)
        ranges = ranges[::-1].copy()
        ti = -ti  # the first entry now is the last beam measured
    return Scan(ranges, amin, inc, float(msg.range_min), float(msg.range_max), amax, time_increment=ti)


def scan_msg(ranges: np.ndarray, config: LidarConfig, ns: int, frame: str = "laser", rate: float = 10.0) -> LaserScan:
    msg = LaserScan()
    msg.header.stamp, msg.header.frame_id = to_stamp(ns), frame
    msg.angle_min, msg.angle_max = float(config.angle_min), float(config.angle_max)
    msg.angle_increment = float(config.angle_increment)
    msg.scan_time = 1.0 / rate
    msg.time_increment = 0.0  # simulated scans are instantaneous at their stamp (nothing to deskew)
    msg.range_min, msg.range_max = float(config.range_min), float(config.range_max)
    msg.ranges = np.asarray(ranges, dtype=np.float32)
    return msg


def goal_of_pose(msg: Any) -> np.ndarray:
    return np.array([msg.pose.position.x, msg.pose.position.y])


def goal_pose_msg(goal: np.ndarray, ns: int, frame: str = "odom") -> PoseStamped:
    msg = PoseStamped()
    msg.header.stamp, msg.header.frame_id = to_stamp(ns), frame
    msg.pose.position.x, msg.pose.position.y = float(goal[0]), float(goal[1])
    msg.pose.orientation.w = 1.0
    return msg


# -- commands -----------------------------------------------------------------------------------
def twist_msg(command: np.ndarray, wheelbase: float) -> Twist:
    """linear.x = v, angular.z = v tan(delta) / L."""
    v, delta = float(command[0]), float(command[1])
    msg = Twist()
    msg.linear.x, msg.angular.z = v, v * math.tan(delta) / wheelbase
    return msg


def command_of_twist(msg: Any, wheelbase: float, max_steer: float) -> np.ndarray:
    """Invert the yaw rate to a steering angle; at (near) standstill steering is undefined: 0."""
    v, w = float(msg.linear.x), float(msg.angular.z)
    if not (math.isfinite(v) and math.isfinite(w)):
        return np.zeros(2)
    delta = math.atan(w * wheelbase / v) if abs(v) > 1e-6 else 0.0
    return np.array([v, min(max(delta, -max_steer), max_steer)])


def drive_msg(command: np.ndarray, ns: int, frame: str = "base_link", acceleration: float = 0.0,
              steering_rate: float = 0.0) -> AckermannDriveStamped:
    """``acceleration`` / ``steering_rate``: the limits the drive may use to reach the command
    (AckermannDrive reads 0 as "as fast as possible", so the node always sends its limits)."""
    msg = AckermannDriveStamped()
    msg.header.stamp, msg.header.frame_id = to_stamp(ns), frame
    msg.drive.speed, msg.drive.steering_angle = float(command[0]), float(command[1])
    msg.drive.acceleration, msg.drive.steering_angle_velocity = float(acceleration), float(steering_rate)
    return msg


def command_of_drive(msg: Any) -> np.ndarray:
    cmd = np.array([msg.drive.speed, msg.drive.steering_angle], dtype=float)
    return cmd if np.isfinite(cmd).all() else np.zeros(2)


# -- visualisation ------------------------------------------------------------------------------
def path_msg(states: np.ndarray, ns: int, frame: str) -> Path:
    msg = Path()
    msg.header.stamp, msg.header.frame_id = to_stamp(ns), frame
    for x, y, th in np.asarray(states, float):
        p = PoseStamped()
        p.header = msg.header
        p.pose.position.x, p.pose.position.y = float(x), float(y)
        p.pose.orientation = quaternion(float(th))
        msg.poses.append(p)
    return msg


def candidate_markers(cycle: Cycle, frame: str, ellipse_every: int = 10) -> MarkerArray:
    """Candidate trajectories as line strips (cheapest greenest), the plan in blue, and for
    UGE the 1-sigma position ellipses of each particle every ``ellipse_every`` steps."""
    out = MarkerArray()
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = frame
    out.markers.append(clear)
    plan = cycle.plan
    if plan is None:
        return out
    stamp = to_stamp(cycle.stamp_ns)

    def marker(kind: int, ident: int, ns: str, colour: tuple[float, float, float, float]) -> Marker:
        m = Marker(type=kind, action=Marker.ADD, id=ident, ns=ns)
        m.header.stamp, m.header.frame_id = stamp, frame
        m.pose.orientation.w = 1.0
        m.color = ColorRGBA(r=colour[0], g=colour[1], b=colour[2], a=colour[3])
        return m

    cands = plan.candidates if plan.candidates is not None else np.zeros((0, 1, 3))
    costs = plan.candidate_costs if plan.candidate_costs is not None else np.zeros(len(cands))
    rank = np.argsort(np.argsort(costs)) / max(len(cands) - 1, 1)
    for k, states in enumerate(cands):
        m = marker(Marker.LINE_STRIP, k, "candidates", (float(rank[k]), 1.0 - float(rank[k]), 0.0, 0.8))
        m.scale.x = 0.03
        m.points = [Point(x=float(x), y=float(y)) for x, y, _ in states]
        out.markers.append(m)
    best = marker(Marker.LINE_STRIP, 0, "plan", (0.1, 0.3, 1.0, 1.0))
    best.scale.x = 0.06
    best.points = [Point(x=float(x), y=float(y)) for x, y, _ in plan.states]
    out.markers.append(best)
    if plan.candidate_covariances is not None:
        ident = 0
        for k, (states, covs) in enumerate(zip(cands, plan.candidate_covariances)):
            for t in range(ellipse_every, len(states), ellipse_every):
                major, minor, angle = _ellipse(covs[t])
                m = marker(Marker.CYLINDER, ident, "uncertainty", (0.2, 0.6, 1.0, 0.25))
                ident += 1
                m.pose.position.x, m.pose.position.y = float(states[t, 0]), float(states[t, 1])
                m.pose.orientation = quaternion(angle)
                m.scale.x, m.scale.y, m.scale.z = 2 * major, 2 * minor, 0.01
                out.markers.append(m)
    return out


def _ellipse(cov6: np.ndarray) -> tuple[float, float, float]:
    """1-sigma semi-axes and angle of the position block [[xx, xy], [xy, yy]]."""
    xx, yy, xy = float(cov6[0]), float(cov6[1]), float(cov6[3])
    vals, vecs = np.linalg.eigh(np.array([[xx, xy], [xy, yy]]))
    vals = np.sqrt(np.maximum(vals, 1e-12))
    return float(vals[1]), float(vals[0]), math.atan2(vecs[1, 1], vecs[0, 1])


def occupancy_grid(costmap: Costmap, ns: int, frame: str) -> OccupancyGrid:
    """Occupied 100; other cells the inflation cost of a footprint circle centred there, 0..99."""
    msg = OccupancyGrid()
    msg.header.stamp, msg.header.frame_id = to_stamp(ns), frame
    msg.info.map_load_time = msg.header.stamp
    msg.info.resolution = float(costmap.resolution)
    msg.info.width, msg.info.height = int(costmap.width), int(costmap.height)
    msg.info.origin.position.x, msg.info.origin.position.y = (float(v) for v in costmap.origin)
    msg.info.origin.orientation.w = 1.0
    infl = costmap.inflation
    clearance = costmap.distance - costmap.footprint.radius
    cost = np.where(clearance < infl.inflation_radius,
                    98.0 * infl.inscribed_cost * np.exp(-infl.cost_scaling * np.maximum(clearance, 0.0)), 0.0)
    cost = np.where(clearance <= 0.0, 99.0, cost)
    cost = np.where(costmap.occupied, 100.0, cost)
    msg.data = array.array("b", cost.astype(np.int8).tobytes())  # row-major from cell (0, 0)
    return msg


# -- diagnostics --------------------------------------------------------------------------------
# diagnostic_updater's naming: "<node name>: <task>". The per-cycle record is the task
# "controller" (bag replay reads it back), the 1 Hz summary the task "summary".
CYCLE_TASK, SUMMARY_TASK = "controller", "summary"
DIAG_NAME = f"uge_mpc_node: {CYCLE_TASK}"  # the per-cycle record's name under the default node name
_LEVELS = {OK: DiagnosticStatus.OK, WARN: DiagnosticStatus.WARN, ERROR: DiagnosticStatus.ERROR}


def diagnostics_msg(cycle: Cycle, method: str, totals: dict[str, int], hardware_id: str,
                    node_name: str = "uge_mpc_node") -> DiagnosticArray:
    """One status per cycle; ``parse_diagnostics`` reads it back (replay, demo figures)."""
    values = {
        "status": cycle.status, "method": method, "compute_ms": f"{cycle.compute_s * 1e3:.3f}",
        "rollouts": str(cycle.rollouts), "best_cost": f"{cycle.best_cost:.6g}",
        "goal_distance": f"{cycle.goal_distance:.4f}", "clearance": f"{cycle.clearance:.4f}",
        "v": repr(float(cycle.command[0])), "delta": repr(float(cycle.command[1])),
        "deadline_miss": str(int(cycle.deadline_miss)), "emergency": str(int(cycle.emergency)),
        **({} if cycle.command_in_effect is None else
           {"prev_v": repr(float(cycle.command_in_effect[0])), "prev_delta": repr(float(cycle.command_in_effect[1]))}),
        "acceleration": repr(float(cycle.acceleration)), "steering_rate": repr(float(cycle.steering_rate)),
        "odom_stamp_ns": str(cycle.odom_stamp_ns), "scan_stamp_ns": str(cycle.scan_stamp_ns),
        "scans_fused": str(cycle.scans_fused), "goal": cycle.goal_status,
        # the inputs by stamp, for an exact replay
        **_offered_values("odom_offered", cycle.odom_offered), **_offered_values("scans_offered", cycle.scans_offered),
        "fault": " | ".join(dict.fromkeys(cycle.faults)), "faults": str(len(cycle.faults)),  # distinct reasons
        **{k: str(v) for k, v in totals.items()},
    }
    level = level_of(cycle.status, cycle.deadline_miss, len(cycle.faults))
    status = DiagnosticStatus(level=_LEVELS[level], name=f"{node_name}: {CYCLE_TASK}", hardware_id=hardware_id,
                              message=f"{cycle.status}, {cycle.compute_s * 1e3:.1f} ms")
    status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
    msg = DiagnosticArray()
    msg.header.stamp = to_stamp(cycle.stamp_ns)
    msg.status = [status]
    return msg


def _offered_values(key: str, offered: Offered) -> dict[str, str]:
    """``<key>_ns``: the stamps, comma-separated; after a flood ``<key>_span_ns``: low,high,count."""
    if offered.stamps is None:
        return {f"{key}_span_ns": f"{offered.low},{offered.high},{offered.count}"}
    return {f"{key}_ns": ",".join(map(str, offered.stamps))}


def summary_msg(level: int, message: str, values: dict[str, Any], stamp: int, hardware_id: str,
                node_name: str) -> DiagnosticArray:
    """The 1 Hz summary, as a diagnostic_updater task would publish it."""
    status = DiagnosticStatus(level=_LEVELS[level], name=f"{node_name}: {SUMMARY_TASK}", hardware_id=hardware_id,
                              message=message)
    status.values = [KeyValue(key=k, value=v if isinstance(v, str) else json.dumps(v)) for k, v in values.items()]
    msg = DiagnosticArray()
    msg.header.stamp = to_stamp(stamp)
    msg.status = [status]
    return msg


def parse_summary(msg: Any) -> dict[str, Any] | None:
    """The summary's level, message and values (strings) from a DiagnosticArray, or None."""
    for status in msg.status:
        if status.name.endswith(f": {SUMMARY_TASK}"):
            level = status.level if isinstance(status.level, int) else int.from_bytes(status.level, "little")
            return {"level": level, "message": status.message, "name": status.name,
                    "hardware_id": status.hardware_id, **{kv.key: kv.value for kv in status.values}}
    return None


_INT_KEYS = {"rollouts", "deadline_miss", "emergency", "odom_stamp_ns", "scan_stamp_ns", "scans_fused", "cycles",
             "deadline_misses", "late_cycles", "safety_stops", "scans_refused", "empty_scans", "invalid_beams",
             "odom_refused", "no_solution", "faults", "watchdog_stops", "level"}
_STR_KEYS = {"status", "method", "goal", "fault"}
# comma-separated integers -> list[int]
_STAMP_LIST_KEYS = {"odom_offered_ns", "scans_offered_ns", "odom_offered_span_ns", "scans_offered_span_ns"}


def parse_diagnostics(msg: Any) -> dict[str, Any] | None:
    """The controller's cycle record from a DiagnosticArray, or None if it holds none; a value
    that is not of its key's type raises ValueError naming the key (replay: one line, exit 2)."""
    for status in msg.status:
        if not status.name.endswith(f": {CYCLE_TASK}"):  # any node name: renamed nodes too
            continue
        rec: dict[str, Any] = {"stamp_ns": stamp_ns(msg.header.stamp)}
        level = status.level if isinstance(status.level, int) else int.from_bytes(status.level, "little")
        rec["level"] = level
        for kv in status.values:
            try:
                if kv.key in _STR_KEYS:
                    rec[kv.key] = kv.value
                elif kv.key in _STAMP_LIST_KEYS:
                    rec[kv.key] = [int(v) for v in kv.value.split(",")] if kv.value else []
                elif kv.key in _INT_KEYS:
                    rec[kv.key] = int(kv.value)
                else:
                    rec[kv.key] = float(kv.value)
            except ValueError:
                raise ValueError(f"/diagnostics cycle record at {rec['stamp_ns'] * 1e-9:.3f} s: key {kv.key!r} has the "
                                 f"malformed value {kv.value[:60]!r}") from None
        return rec
    return None


def config_json(values: dict[str, Any], applied_ns: int) -> str:
    """The node's parameter values as it applies them (``~/config``), for faithful replay. An
    array is a tuple (defaults), a list (params file, ``-p``) or an ``array.array`` (rclpy's type
    for one set over the parameter service, which json cannot encode: the cycle raised)."""
    def plain(v: Any) -> Any:
        return list(v) if isinstance(v, (tuple, list, array.array)) else v

    return json.dumps({"applied_ns": applied_ns, "values": {k: plain(v) for k, v in values.items()}}, sort_keys=True)
