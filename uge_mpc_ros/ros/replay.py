"""Offline, deterministic replay of a bag through the same :class:`Navigator` the node runs.

With the controller's own diagnostics in the bag, every recorded cycle is re-run at its
recorded time on exactly the odometry and scans its input gate was given (their stamps are in
the diagnostics; a bag of an older node, counts only: the odometry up to the cycle's stamp and
the newest scans) and with the parameter values the node had applied (``~/config``): the same
method and seed give the recorded commands again. A bag without them (another driver, another
controller) is replayed on a fixed-rate grid from the first odometry, compared with the nearest
recorded ``/drive``. The LiDAR mount comes from the bag's TF (``/tf_static`` and ``/tf``) as on
the node (the ``lidar_*`` parameters when it has none). No DDS and no rclpy runtime are involved.

Someone else's log (ROS 1 ``.bag`` or rosbag2) is read the same way, see :class:`Inputs`: the scan
and odometry topics are the default names, else the only topic of the type (two: an error naming
them); without an odometry topic the pose comes from ``/tf`` (the chain odometry frame -> base
frame). Each scan gets the mount TF gives at its arrival, as the node would see it; a goal in
another frame than the odometry's is transformed with TF, or refused. A bag that cannot be
replayed raises ``ValueError`` with the one reason (the CLI prints it and exits 2).
"""

from __future__ import annotations

import json
import math
import re
from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..costmap import Costmap
from ..frames import FrameError, PlanarMount, TransformTree, base_pose_through, lidar_mount
from ..command_stage import command_figures
from ..navigator import DRIVING, Navigator, NavigatorConfig, Scan
from . import conversions as cv
from .bag import TOPICS, BagError, bag_topics, read_messages
from .params import default_values, goal_from_values, safety_notes, settings_from_values

_OWN = ("/drive", "/diagnostics", "/uge_mpc_node/config", "/tf_static", "/tf")
_TF = ("/tf", "/tf_static")
SCAN_TYPE, ODOM_TYPE, GOAL_TYPE = "sensor_msgs/msg/LaserScan", "nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped"
_GOAL_TOLERANCE = NavigatorConfig().goal_tolerance  # a goal in another frame moves when its transform moves more
GOAL_TOPICS = ("/goal_pose", "/move_base_simple/goal")  # Nav2 / RViz 2, and RViz of ROS 1
MAX_BACKWARD_NS = 1_000_000_000  # stamps of one topic going back more than this: a restarted log
MIN_GAP_NS = 1_000_000_000  # the grid skips a silence longer than this (or twice stale_timeout)


@dataclass(frozen=True)
class Inputs:
    """Which topics and frames of a bag replay reads; None: the default name, else the only
    candidate. Without an odometry topic the pose is TF's ``odom_frame -> base_frame``."""

    scan_topic: str | None = None
    odom_topic: str | None = None
    odom_frame: str | None = None  # default "odom"
    base_frame: str | None = None  # default: the recording node's, else the odometry's child frame, else base_link


@dataclass
class ReplayCycle:
    stamp_ns: int
    status: str
    command: np.ndarray  # replayed [v, delta]
    recorded: np.ndarray | None  # what the bag says was sent
    compute_s: float
    deadline_miss: bool
    clearance: float
    rollouts: int
    best_cost: float
    goal_distance: float
    recorded_status: str | None = None
    scans_fused: int = 0
    faults: tuple[str, ...] = ()


@dataclass
class BagData:
    odom: list[tuple[int, np.ndarray]] = field(default_factory=list)  # by header stamp
    odom_frames: dict[int, str] = field(default_factory=dict)  # header stamp -> header frame_id (the gate checks it)
    scans: list[tuple[int, Scan]] = field(default_factory=list)
    cycles: list[dict] = field(default_factory=list)  # the controller's diagnostics records
    configs: list[tuple[int, dict]] = field(default_factory=list)  # (applied_ns, values)
    drives: list[tuple[int, np.ndarray]] = field(default_factory=list)
    goals: list[tuple[int, np.ndarray]] = field(default_factory=list)
    tf_static: TransformTree = field(default_factory=TransformTree)  # the LiDAR mount, as the node saw it
    notes: list[str] = field(default_factory=list)  # what replay chose or assumed, for the report
    scan_topic: str = "/scan"
    odom_source: str = "/odom"  # the topic, or "/tf odom -> base_link"
    odom_frame: str = "odom"
    base_frame: str = "base_link"


@dataclass
class ReplayResult:
    source: Path
    mode: str  # "recorded cycles" or "grid"
    method: str
    cycles: list[ReplayCycle]
    poses: np.ndarray  # (K, 3) odometry of the bag
    costmap: Costmap | None  # the local map after the last cycle
    plans: list[np.ndarray]  # some planned state sequences, for drawing
    period: float
    notes: list[str] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        drive = [c for c in self.cycles if c.status == DRIVING]
        ms = np.array([c.compute_s * 1e3 for c in drive]) if drive else np.zeros(0)
        compared = [c for c in self.cycles if c.recorded is not None]
        diff = np.array([np.abs(c.command - c.recorded) for c in compared]).reshape(-1, 2)
        clear = np.array([c.clearance for c in self.cycles if math.isfinite(c.clearance)])
        statuses: dict[str, int] = {}
        for c in self.cycles:
            statuses[c.status] = statuses.get(c.status, 0) + 1
        cmds = np.array([c.command for c in drive]).reshape(-1, 2)
        same_status = [c.status == c.recorded_status for c in self.cycles if c.recorded_status is not None]

        def stat(a: np.ndarray, f) -> float | None:
            return float(f(a)) if a.size else None

        return {
            "bag": str(self.source), "mode": self.mode, "method": self.method, "cycles": len(self.cycles),
            "statuses": statuses,
            "speed_mean": stat(cmds[:, 0], np.mean), "speed_max": stat(cmds[:, 0], np.max),
            "steer_abs_max": stat(np.abs(cmds[:, 1]), np.max),
            "compute_median_ms": stat(ms, np.median), "compute_p99_ms": stat(ms, lambda a: np.percentile(a, 99)),
            "compute_max_ms": stat(ms, np.max),
            "deadline_misses": int(sum(c.deadline_miss for c in self.cycles)),
            "min_clearance_m": stat(clear, np.min),
            "compared_cycles": len(compared),
            "speed_diff_max": stat(diff[:, 0], np.max), "speed_diff_mean": stat(diff[:, 0], np.mean),
            "steer_diff_max": stat(diff[:, 1], np.max), "steer_diff_mean": stat(diff[:, 1], np.mean),
            "identical_commands": int((diff.max(axis=1) == 0.0).sum()) if diff.size else 0,
            "same_status": int(sum(same_status)) if same_status else None,
            # what the commands ask of the actuators: replayed, and as recorded (where compared)
            **command_figures(np.array([c.command for c in self.cycles]).reshape(-1, 2), self.period),
            "recorded_actuation": command_figures(np.array([c.recorded for c in compared]).reshape(-1, 2),
                                                  self.period) if compared else None,
            "scans_fused": int(sum(c.scans_fused for c in self.cycles)),
            "faults": _fault_counts(self.cycles),  # the refusals, most frequent first
            "notes": list(self.notes),
        }


def _fault_counts(cycles: list[ReplayCycle], top: int = 6) -> dict[str, int]:
    counts: dict[str, int] = {}
    for c in cycles:
        for f in c.faults:
            counts[f] = counts.get(f, 0) + 1
    return dict(sorted(counts.items(), key=lambda kv: -kv[1])[:top])


def _main_fault(cycles: list[ReplayCycle]) -> str | None:
    """The most frequent fault, those that differ only in their numbers counted as one (every
    scan of a LiDAR on another clock is refused with its own age), as its latest instance."""
    groups: dict[str, tuple[int, str]] = {}
    for c in cycles:
        for f in c.faults:
            key = re.sub(r"\d+(\.\d+)?", "#", f)
            groups[key] = (groups.get(key, (0, f))[0] + 1, f)
    return max(groups.values(), key=lambda g: g[0])[1] if groups else None


def choose_topic(topics: dict[str, tuple[str, int]], wanted: str | None, default: str, msgtype: str,
                 option: str) -> tuple[str | None, str | None]:
    """(topic, note): ``wanted`` if given (it must exist with ``msgtype``), else ``default``, else
    the only topic of ``msgtype`` with messages (None if there is none); two such: ValueError."""
    of_type = sorted(t for t, (mt, n) in topics.items() if mt == msgtype and n > 0)
    if wanted is not None:
        if wanted not in topics:
            raise ValueError(f"{option} {wanted}: no such topic in the bag ({msgtype} topics: "
                             f"{', '.join(of_type) or 'none'})")
        if topics[wanted][0] != msgtype:
            raise ValueError(f"{option} {wanted}: has type {topics[wanted][0]}, not {msgtype}")
        return wanted, None
    if default in of_type:
        return default, None
    if len(of_type) == 1:
        return of_type[0], f"{of_type[0]}: the bag has no {default}, and it is the only {msgtype} topic ({option} to choose)"
    if len(of_type) > 1:
        raise ValueError(f"no {default} and {len(of_type)} {msgtype} topics ({', '.join(of_type)}): "
                         f"choose one with {option}")
    if default in topics and topics[default][0] != msgtype:  # the usual name, but not what it should be
        raise ValueError(f"topic {default} has type {topics[default][0]}, expected {msgtype} ({option} to name another)")
    return None, None


def load_bag(path: str | Path, inputs: Inputs | None = None) -> BagData:
    try:
        return _load_bag(path, inputs or Inputs())
    except BagError:
        raise
    except ValueError as exc:  # one line that names the bag
        raise ValueError(f"{path}: {exc}") from exc


def _load_bag(path: str | Path, inputs: Inputs) -> BagData:
    data = BagData()
    topics = bag_topics(path)
    odom_topic, odom_note = choose_topic(topics, inputs.odom_topic, "/odom", ODOM_TYPE, "--odom-topic")
    scan_topic, note = choose_topic(topics, inputs.scan_topic, "/scan", SCAN_TYPE, "--scan-topic")
    if scan_topic is None:
        raise ValueError(f"no {SCAN_TYPE} topic with messages (topics: {', '.join(sorted(topics)) or 'none'})")
    data.notes += [f"scan topic {n}" for n in [note] if n] + [f"odometry topic {n}" for n in [odom_note] if n]
    goal_topics = [t for t in GOAL_TOPICS if topics.get(t, ("", 0))[0] == GOAL_TYPE]
    own = [t for t in _OWN if t in topics and topics[t][0] == TOPICS[t]]
    data.notes += [f"{t} ignored: type {topics[t][0]}, not {TOPICS[t]}" for t in _OWN if t in topics and t not in own]
    tf_roles = {t: t for t in _TF if t in own}  # the bag's TF topic -> the node's (/tf or /tf_static)
    if not tf_roles:
        tf_roles = _namespaced_tf(topics, scan_topic)
        if tf_roles:
            data.notes.append(f"TF from {', '.join(sorted(tf_roles))}: the bag has no /tf or /tf_static, and "
                              f"these are in the namespace of {scan_topic} (the node subscribes /tf and /tf_static)")
    wanted = {scan_topic, *goal_topics, *own, *tf_roles, *([odom_topic] if odom_topic else [])}

    statics: list[tuple] = []  # transforms of /tf_static: (parent, child, xyz, q, stamp)
    events: list[tuple[int, int, str, Any]] = []  # (log ns, order, kind, payload): /tf, scans, goals
    odom_msgs: list[tuple[int, np.ndarray, str, str]] = []  # (stamp, pose, frame, child)
    last: dict[str, int] = {}
    unset: dict[str, int] = {}  # topic -> messages with header stamp 0, skipped
    first_log: int | None = None
    for m in read_messages(path, wanted):
        first_log = m.log_ns if first_log is None else first_log
        if m.topic in (scan_topic, odom_topic):
            ns = cv.stamp_ns(m.msg.header.stamp)
            if ns == 0:  # an unset stamp (a driver before its clock is set): the node cannot use it either
                unset[m.topic] = unset.get(m.topic, 0) + 1
                continue
            _check_monotonic(m.topic, last, ns, m.log_ns - first_log)
        if m.topic == odom_topic:
            odom_msgs.append((ns, cv.pose_of_odom(m.msg), m.msg.header.frame_id, m.msg.child_frame_id))
            # in the arrival order: a pose of another vehicle frame goes through the TF of its moment
            events.append((m.log_ns, 1, "odom", (ns, odom_msgs[-1][1], m.msg.child_frame_id.lstrip("/"),
                                                 m.msg.header.frame_id)))
        elif m.topic == scan_topic:
            events.append((m.log_ns, 1, "scan", (ns, cv.scan_of_msg(m.msg), m.msg.header.frame_id)))
        elif m.topic in tf_roles:
            tfs = [(t.header.frame_id.lstrip("/"), t.child_frame_id.lstrip("/"),
                    (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z),
                    (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w),
                    cv.stamp_ns(t.header.stamp)) for t in m.msg.transforms]
            if tf_roles[m.topic] == "/tf_static":  # latched: the node has them from the start
                statics += tfs
            else:
                events.append((m.log_ns, 0, "tf", tfs))
        elif m.topic == "/diagnostics":
            rec = cv.parse_diagnostics(m.msg)
            if rec is not None:
                data.cycles.append(rec)
        elif m.topic == "/uge_mpc_node/config":
            doc = json.loads(m.msg.data)
            data.configs.append((int(doc["applied_ns"]), doc["values"]))
        elif m.topic == "/drive":
            data.drives.append((cv.stamp_ns(m.msg.header.stamp), cv.command_of_drive(m.msg)))
        elif m.topic in goal_topics:
            events.append((m.log_ns, 2, "goal", (cv.goal_of_pose(m.msg), m.msg.header.frame_id)))
    events.sort(key=lambda e: (e[0], e[1]))
    data.scan_topic = scan_topic
    data.notes += [_unset_note(topic, n) for topic, n in unset.items()]

    edges = {child: parent for parent, child, *_ in statics}
    edges.update({child: parent for _, _, kind, tfs in events if kind == "tf" for parent, child, *_ in tfs})
    own_base = data.configs[0][1].get("base_frame") if data.configs else None
    odom_child = next((c for *_, c in odom_msgs if c), None)
    if odom_topic is not None:
        data.odom_source = odom_topic
        data.odom_frame = inputs.odom_frame or next((f.lstrip("/") for _, _, f, _ in odom_msgs if f), "odom")
        data.base_frame = inputs.base_frame or own_base or (odom_child or "base_link").lstrip("/")
        chain = None
    else:
        data.odom_frame = inputs.odom_frame or "odom"
        data.base_frame = inputs.base_frame or own_base or _default_base(edges)
        chain = _chain(edges, data.base_frame, data.odom_frame)
        if chain is None:
            frames = sorted(set(edges) | set(edges.values()))
            raise ValueError(f"no odometry: no {ODOM_TYPE} topic, and TF has no chain "
                             f"{data.odom_frame!r} -> {data.base_frame!r} (frames: {', '.join(frames) or 'none'}); "
                             f"name them with --odom-topic, or --odom-frame / --base-frame")
        data.odom_source = f"/tf {data.odom_frame} -> {data.base_frame}"
        data.notes.append(f"odometry from {data.odom_source} (the bag has no {ODOM_TYPE} topic)")

    _replay_tf(data, statics, events, chain)
    if odom_topic is None and not data.odom:
        raise ValueError(f"no odometry: {data.odom_frame!r} -> {data.base_frame!r} is never on /tf "
                         f"(only in /tf_static)")
    for items in (data.odom, data.scans, data.configs, data.drives):
        items.sort(key=lambda item: item[0])
    data.cycles.sort(key=lambda rec: rec["stamp_ns"])
    data.notes += _scan_notes(data)
    return data


def _namespaced_tf(topics: dict[str, tuple[str, int]], scan_topic: str) -> dict[str, str]:
    """A namespaced robot's TF (``/robot1/tf``, ``/robot1/tf_static``) in the scan topic's
    namespace or the nearest one above it: bag topic -> the node's topic ({} if none)."""
    ns = scan_topic.rsplit("/", 1)[0]
    while ns:
        found = {ns + t: t for t in _TF if topics.get(ns + t, ("", 0))[0] == TOPICS[t]}
        if found:
            return found
        ns = ns.rsplit("/", 1)[0]
    return {}


def _unset_note(topic: str, count: int) -> str:
    return (f"{count} message(s) on {topic} with header stamp 0 (unset: the driver's clock not yet set) skipped; "
            f"the node cannot use them either (odometry older than the previous one, a stale scan)")


def _check_monotonic(topic: str, last: dict[str, int], ns: int, offset_ns: int) -> None:
    """A stamp far behind the newest one of its topic: the log was restarted or looped (sim time),
    and sorting by stamp would interleave two runs."""
    newest = last.get(topic)
    if newest is not None and ns < newest - MAX_BACKWARD_NS:
        raise ValueError(f"stamps on {topic} jump back by {(newest - ns) * 1e-9:.3f} s ({offset_ns * 1e-9:.3f} s into the bag): "
                         f"a restarted or looped recording; replay needs stamps that move forward")
    last[topic] = ns if newest is None else max(newest, ns)


def _default_base(edges: dict[str, str]) -> str:
    frames = set(edges) | set(edges.values())
    return next((f for f in ("base_link", "base_footprint") if f in frames), "base_link")


def _chain(edges: dict[str, str], base: str, odom: str) -> list[str] | None:
    """The child frames from ``base`` up to (not including) ``odom``, or None if not connected."""
    chain, frame = [], base
    while frame != odom:
        if frame not in edges or len(chain) > len(edges):
            return None
        chain.append(frame)
        frame = edges[frame]
    return chain


def _replay_tf(data: BagData, statics: list[tuple], events: list[tuple], chain: list[str] | None) -> None:
    """Feed TF in arrival order into one tree, as the node's listener does; each scan takes the
    mount of that moment, each goal is put in the odometry frame, and (``chain``) every /tf
    update of the odometry chain is an odometry sample."""
    tree = data.tf_static
    refused: dict[str, str] = {}

    def put(tfs, static: bool) -> list[tuple[str, int]]:
        """Set each transform; the (child, stamp) of those the tree took."""
        taken = []
        for parent, child, xyz, q, ns in tfs:
            try:
                tree.set(parent, child, xyz, q, stamp_ns=ns, static=static)
                taken.append((child, ns))
            except FrameError as exc:  # the node refuses it as well
                refused.setdefault(f"{parent} -> {child}", str(exc))
        return taken

    put(statics, True)
    links = set(chain or ())
    # a goal is timed on the stamps' clock: its log time less the newest scan's delay (a log
    # recorded on sim time has stamps far from its log times)
    delays = [log_ns - p[0] for log_ns, _, kind, p in events if kind == "scan"]
    delay = delays[0] if delays else 0
    mounts: dict[tuple[str, int], tuple[PlanarMount | None, str, bool]] = {}
    without, refused_mounts, changes, previous = {}, {}, 0, ...
    last_tf: dict[str, int] = {}
    unset_tf = 0  # /tf updates of the odometry chain with stamp 0, skipped
    odom_refused: dict[str, int] = {}
    anchor: tuple[str, float, float] | None = None  # a goal sent in another frame: it follows that frame (as on the node)
    for log_ns, _, kind, payload in events:
        if kind == "odom":
            ns, pose, child, frame = payload
            if child and child != data.base_frame and np.isfinite(pose).all():  # as the node's _on_odom
                pose, why = base_pose_through(tree, child, data.base_frame, pose)
                if pose is None:
                    key = f"child_frame_id {child!r} is not base frame {data.base_frame!r} and TF does not give it ({why})"
                    odom_refused[key] = odom_refused.get(key, 0) + 1
                    continue
            data.odom.append((ns, pose))
            data.odom_frames[ns] = frame
        elif kind == "tf":
            taken = put(payload, False)
            if anchor is not None and data.goals:
                try:
                    moved_goal = tree.lookup(data.odom_frame, anchor[0]).apply((anchor[1], anchor[2], 0.0))[:2]
                except FrameError:
                    moved_goal = None
                if moved_goal is not None and float(np.hypot(*(moved_goal - data.goals[-1][1]))) > _GOAL_TOLERANCE:
                    data.goals.append((log_ns - delay, np.asarray(moved_goal, dtype=float)))
            # only a transform the tree took moves the chain: a refused one (say, a NaN quaternion)
            # would otherwise stamp the previous pose as new
            moved = [ns for child, ns in taken if child in links]
            if moved and max(moved) == 0:  # unset stamps: the tree keeps the newer transform, no sample
                unset_tf += 1
            elif moved:
                _check_monotonic("/tf", last_tf, max(moved), log_ns - events[0][0])
                try:
                    t = tree.lookup(data.odom_frame, data.base_frame)
                except FrameError:
                    continue
                yaw = math.atan2(t.rotation[1, 0], t.rotation[0, 0])
                data.odom.append((max(moved), np.array([t.translation[0], t.translation[1], yaw])))
        elif kind == "scan":
            ns, scan, frame = payload
            delay = log_ns - ns
            key = (frame, tree.version)
            if key not in mounts:
                mounts[key] = _mount(tree, data.base_frame, frame)
            mount, why, unusable = mounts[key]
            if mount is None:
                (refused_mounts if unusable else without).setdefault(frame, why)
            if previous is not ... and mount != previous:
                changes += 1
            previous = mount
            problem = f"LiDAR mount {data.base_frame!r} -> {frame!r} from TF refused ({why})" if unusable else ""
            data.scans.append((ns, replace(scan, mount=mount, frame=frame, mount_problem=problem)))
        else:
            goal, frame = payload
            frame = frame.lstrip("/")
            fixed = frame not in ("", data.odom_frame) and not tree.is_below(frame, data.odom_frame)  # as the node
            sent = (frame, float(goal[0]), float(goal[1])) if fixed else None
            if frame not in ("", data.odom_frame):
                try:
                    goal = tree.lookup(data.odom_frame, frame).apply((goal[0], goal[1], 0.0))[:2]
                except FrameError as exc:
                    data.notes.append(f"goal ({goal[0]:.2f}, {goal[1]:.2f}) in frame {frame!r} refused: {exc}")
                    continue  # the goal in force, and its anchor, stay (as on the node)
                data.notes.append(f"goal in frame {frame!r} is ({goal[0]:.2f}, {goal[1]:.2f}) in {data.odom_frame!r}")
            data.goals.append((log_ns - delay, np.asarray(goal, dtype=float)))
            anchor = sent
    if unset_tf:
        data.notes.append(_unset_note(f"/tf {data.odom_frame} -> {data.base_frame}", unset_tf))
    for link, why in refused.items():
        data.notes.append(f"TF {link} refused: {why}")
    for why, n in odom_refused.items():
        data.notes.append(f"{n} odometry message(s) refused, as on the node: {why}")
    converted = {p[2] for _, _, kind, p in events if kind == "odom" and p[2] and p[2] != data.base_frame}
    if converted and data.odom:
        data.notes.append(f"odometry of {', '.join(sorted(converted))} moved to {data.base_frame!r} through TF, "
                          f"as on the node")
    for frame, why in without.items():
        data.notes.append(f"LiDAR mount {data.base_frame!r} -> {frame!r} not from TF ({why}): "
                          f"the lidar_* parameters are used (--set lidar_offset:=..., lidar_y, lidar_yaw, lidar_upside_down)")
    for frame, why in refused_mounts.items():
        data.notes.append(f"LiDAR mount {data.base_frame!r} -> {frame!r} from TF refused ({why}): its scans are "
                          f"refused, as on the node (the lidar_* parameters stand in only for a LiDAR without TF)")
    if changes:
        data.notes.append(f"the LiDAR mount changes {changes} times in TF: the map is cleared at each change, as on the node")
    found = {m.describe() for _, s in data.scans if (m := s.mount) is not None}
    if found and not changes:
        data.notes.append(f"LiDAR mount from TF {data.base_frame!r} -> scan frame: {found.pop()}")


def _scan_notes(data: BagData) -> list[str]:
    """Warn of scan limits that make most beams useless (the node treats them the same way)."""
    notes = []
    finite = outside = 0
    for _, scan in data.scans:
        r = scan.ranges[np.isfinite(scan.ranges)]
        finite += r.size
        outside += int(((r < scan.range_min) | (r > scan.range_max)).sum())
    total = sum(s.ranges.size for _, s in data.scans)
    nan = sum(int(np.isnan(s.ranges).sum()) for _, s in data.scans)
    if total and nan > 0.1 * total:
        notes.append(f"{100 * nan / total:.0f}% of the beams on {data.scan_topic} are NaN: ignored, as on the node")
    if finite and outside > 0.5 * finite:
        s = data.scans[0][1]
        notes.append(f"{100 * outside / finite:.0f}% of the finite ranges on {data.scan_topic} lie outside "
                     f"[range_min, range_max] = [{s.range_min:g}, {s.range_max:g}] m: beyond range_max they count "
                     f"as no return, below range_min as invalid; check the driver's limits")
    return notes


def replay_bag(path: str | Path, method: str | None = None, overrides: dict[str, Any] | None = None,
               goal: np.ndarray | None = None, rate: float | None = None, plan_every: int = 10,
               max_cycles: int | None = None, inputs: Inputs | None = None) -> ReplayResult:
    """Re-run the navigator on a bag. ``method`` / ``overrides`` change the recorded parameters;
    ``goal`` replaces the recorded one; ``rate`` forces the fixed-rate grid at that rate;
    ``max_cycles`` stops early; ``inputs`` picks topics and frames of someone else's log."""
    data = load_bag(path, inputs)
    if not data.odom or not data.scans:
        raise ValueError(f"{path}: replay needs odometry ({data.odom_source}) and scans ({data.scan_topic}) "
                         f"(found {len(data.odom)} and {len(data.scans)})")
    if goal is None and not data.configs and not data.cycles and not data.goals:  # not the node's bag
        x, y, _ = data.odom[0][1]
        refused = "".join(f" ({n})" for n in data.notes if n.startswith("goal "))
        raise ValueError(f"{path}: no goal: the bag is not the controller's own and has no usable goal on "
                         f"{' or '.join(GOAL_TOPICS)}{refused}; give one with --goal X Y (m, in the odometry frame "
                         f"{data.odom_frame!r}; the first pose is ({x:.2f}, {y:.2f}))")
    changes = dict(overrides or {})
    if method is not None:
        changes["method"] = method

    def values_at(ns: int) -> dict:
        i = bisect_right([a for a, _ in data.configs], ns) - 1
        base = data.configs[i][1] if i >= 0 else (data.configs[0][1] if data.configs else default_values())
        return {**base, **changes}

    use_recorded = bool(data.cycles) and rate is None
    if use_recorded:
        schedule = [(r["stamp_ns"], r["odom_stamp_ns"], r["scan_stamp_ns"], r["scans_fused"]) for r in data.cycles]
        mode = "recorded cycles"
    else:
        values = values_at(data.odom[0][0])
        hz = rate or float(values.get("control_rate", 10.0))
        step = int(round(1e9 / hz))
        gap = max(MIN_GAP_NS, int(2e9 * float(values.get("stale_timeout", 0.5))))
        schedule = [(t, t, t, None) for t in _grid(data, step, gap)]
        mode = f"grid at {hz:g} Hz"
    schedule = schedule[:max_cycles]
    if not schedule:
        raise ValueError(f"{path}: nothing to replay (no cycles)")
    recorded = _recorded_commands(data, use_recorded)

    first_values = values_at(schedule[0][0])
    settings = settings_from_values(first_values)
    # what the node warns of at startup (a log without ~/config runs on the defaults: safety_time 0)
    data.notes += [f"parameters: {n}" for n in safety_notes(first_values)]
    nav = Navigator(settings)
    current_goal = goal if goal is not None else _goal_at(first_values, data, schedule[0][0])
    nav.set_goal(current_goal)
    nav.warm_up()
    applied = first_values
    records = data.cycles if use_recorded else []
    odom_feed = _Feed(data.odom, "odometry messages", records, "odom_offered", data.notes)
    scan_feed = _Feed(data.scans, "scans", records, "scans_offered", data.notes)
    last_mount: dict[str, Any] = {}  # frame -> the mount of its previous scan
    cycles: list[ReplayCycle] = []
    plans: list[np.ndarray] = []
    for k, (stamp, odom_until, scan_until, fused) in enumerate(schedule):
        values = values_at(stamp)
        if values != applied:
            nav.reconfigure(settings_from_values(values))
            applied = values
        if goal is None:
            g = _goal_at(values, data, stamp)
            if (g is None) != (current_goal is None) or (g is not None and not np.array_equal(g, current_goal)):
                nav.set_goal(g)
                current_goal = g
        record = data.cycles[k] if use_recorded else {}
        for ns, pose in odom_feed.for_cycle(record, "odom_offered", odom_until):
            nav.on_odom(ns, pose, data.odom_frames.get(ns, ""))
        # an older node's record (counts only): the newest ``scans_fused`` up to its scan stamp
        # (older ones in the bag arrived before the node had subscribed, never reaching its map)
        for scan in scan_feed.for_cycle(record, "scans_offered", scan_until, newest=fused):
            previous = last_mount.get(scan[1].frame, ...)
            if previous is not ... and scan[1].mount != previous:
                nav.map.clear()  # what this LiDAR fused with its previous mount is void (as on the node)
            last_mount[scan[1].frame] = scan[1].mount
            # a bag of a node that had no scan_deskew did not deskew (one without a config: default)
            ti = scan[1].time_increment * (-1.0 if values.get("scan_time_reversed", False) else 1.0)
            nav.on_scan(scan[0], replace(scan[1], time_increment=ti if values.get("scan_deskew", False) else 0.0))
        if use_recorded and "prev_v" in data.cycles[k]:
            # the node may have published outside its cycle (watchdog zeros, e-stop, deactivate):
            # its command stage limited this cycle from what it had sent, so must replay's
            nav.stage.reset(np.array([data.cycles[k]["prev_v"], data.cycles[k]["prev_delta"]]))
        c = nav.cycle(stamp)
        rec_cmd, rec_status = recorded[k] if use_recorded else _nearest_drive(data.drives, stamp, step)
        cycles.append(ReplayCycle(stamp, c.status, c.command, rec_cmd, c.compute_s, c.deadline_miss, c.clearance,
                                  c.rollouts, c.best_cost, c.goal_distance, rec_status, c.scans_fused,
                                  tuple(dict.fromkeys(c.faults))))
        if c.plan is not None and k % plan_every == 0:
            plans.append(c.plan.states)
    data.notes += odom_feed.missing_notes() + scan_feed.missing_notes()
    try:
        costmap = nav.map.costmap()
    except RuntimeError:
        costmap = None
    if not any(c.scans_fused for c in cycles):
        why = _main_fault(cycles) or "no scan reached a cycle"
        raise ValueError(f"{path}: no scan on {data.scan_topic} could be used in {len(cycles)} cycles ({why})")
    poses = np.array([p for _, p in data.odom])
    return ReplayResult(Path(path), mode, nav.settings.method, cycles, poses, costmap, plans,
                        nav.settings.navigator.period, data.notes)


class _Feed:
    """One topic's messages of the bag (stamp first, in stamp order), handed to the cycles.

    A cycle record of a node since session 20 names what was given to its input gate since the
    previous cycle: the stamps in arrival order (``<key>_ns``: each given once, a repeated stamp
    takes the next message with it, one the bag lacks is counted), or after a flood the stamp
    range (``<key>_span_ns``). Else (an older record, the grid): every message up to the stamp.
    A bag that holds fewer than half of the named stamps (its odometry from another source than
    the node's) is fed by time, with a note."""

    def __init__(self, items: list, what: str, records: list[dict], key: str, notes: list[str]) -> None:
        self.items, self.what = items, what
        self.stamps = [item[0] for item in items]
        self._next = 0  # the first message not yet handed out by time
        self._by_stamp: dict[int, list] = {}
        for item in items:
            self._by_stamp.setdefault(item[0], []).append(item)
        self._used: dict[int, int] = {}
        self.missing, self.first_missing = 0, -1
        named = {ns for r in records for ns in r.get(f"{key}_ns", [])}
        found = sum(ns in self._by_stamp for ns in named)
        self.by_stamp = 2 * found >= len(named)
        if not self.by_stamp:
            notes.append(f"the bag holds {found} of the {len(named)} stamps of {what} the node's records name "
                         f"(recorded from another source?): given by time, as for an older node's bag")

    def for_cycle(self, record: dict, key: str, until_ns: int, newest: int | None = None) -> list:
        """This cycle's messages; ``newest``: of an older record's count rule, only the newest
        that many of those up to ``until_ns``."""
        if self.by_stamp and f"{key}_ns" in record:
            return self._named(record[f"{key}_ns"])
        if self.by_stamp and f"{key}_span_ns" in record and len(record[f"{key}_span_ns"]) == 3:
            low, high, _ = record[f"{key}_span_ns"]
            out = self.items[bisect_left(self.stamps, low):bisect_right(self.stamps, high)]
            self._advance(high)
            return out
        first = self._next
        self._advance(until_ns)
        if newest is not None:
            first = max(first, self._next - newest)
        return self.items[first:self._next]

    def _named(self, stamps: list[int]) -> list:
        out = []
        for ns in stamps:
            used, candidates = self._used.get(ns, 0), self._by_stamp.get(ns, [])
            if used < len(candidates):
                out.append(candidates[used])
                self._used[ns] = used + 1
            else:
                self.missing += 1
                self.first_missing = ns if self.first_missing < 0 else self.first_missing
        self._advance(max(stamps, default=-1))
        return out

    def _advance(self, until_ns: int) -> None:
        self._next = max(self._next, bisect_right(self.stamps, until_ns))

    def missing_notes(self) -> list[str]:
        if not self.missing:
            return []
        return [f"the bag lacks {self.missing} {self.what} the node was given (first stamp {self.first_missing}): "
                f"the recorder lost them, or this reader could not use them (stamp 0, no TF to the base frame); "
                f"the cycles from then on may differ from the recorded ones"]


def _grid(data: BagData, step: int, gap: int) -> list[int]:
    """Cycle times every ``step`` from the first odometry to the last message, except within a
    silence longer than ``gap`` (a forward time jump, a paused recorder): the grid resumes at the
    next message, and the navigator sees the gap as one."""
    stamps = sorted([t for t, _ in data.odom] + [t for t, _ in data.scans])
    start = data.odom[0][0]
    stamps = [t for t in stamps if t >= start]
    out: list[int] = []
    seg = start
    for before, after in zip(stamps, stamps[1:] + [None]):
        if after is None or after - before > gap:
            out += range(seg, before + 1, step)
            if after is not None:
                out.append(min(before + step, after))  # one cycle in the silence: it goes stale
                seg = after
    return sorted(set(out))


def _mount(tree: TransformTree, base: str, frame: str) -> tuple[PlanarMount | None, str, bool]:
    """The scan frame's planar mount in ``base``, as on the node (``frames.lidar_mount``)."""
    return lidar_mount(tree, base, frame)


def _goal_at(values: dict, data: BagData, ns: int) -> np.ndarray | None:
    """The node's goal parameters, else (a bag without them) the last /goal_pose so far."""
    if data.configs:
        return goal_from_values(values)
    earlier = [g for t, g in data.goals if t <= ns]
    return earlier[-1] if earlier else goal_from_values(values)


def _recorded_commands(data: BagData, use_recorded: bool) -> list[tuple[np.ndarray | None, str | None]]:
    if not use_recorded:
        return []
    return [(np.array([r["v"], r["delta"]]), r["status"]) for r in data.cycles]


def _nearest_drive(drives: list[tuple[int, np.ndarray]], ns: int, step: int) -> tuple[np.ndarray | None, None]:
    if not drives:
        return None, None
    stamps = [t for t, _ in drives]
    i = bisect_right(stamps, ns)
    best = min((j for j in (i - 1, i) if 0 <= j < len(drives)), key=lambda j: abs(stamps[j] - ns))
    return (drives[best][1], None) if abs(stamps[best] - ns) <= step // 2 else (None, None)


def draw_replay(result: ReplayResult, out: Path, world=None) -> Path:
    import matplotlib.pyplot as plt

    from ..plotting import draw_world, save

    fig, (ax, ax_c) = plt.subplots(1, 2, figsize=(14, 6), gridspec_kw={"width_ratios": [1.1, 1]})
    if world is not None:
        draw_world(ax, world)
    cm = result.costmap
    if cm is not None:
        ax.imshow(np.where(cm.occupied, 1.0, np.nan), origin="lower", extent=cm.extent, cmap="Reds",
                  vmin=0, vmax=1.2, alpha=0.9, interpolation="nearest")
        x0, x1, y0, y1 = cm.extent
        ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], color="tab:red", linewidth=0.8, linestyle=":",
                label="local map window (end)")
    for states in result.plans:
        ax.plot(states[:, 0], states[:, 1], color="tab:cyan", linewidth=0.7, alpha=0.6)
    p = result.poses
    ax.plot(p[:, 0], p[:, 1], color="tab:blue", linewidth=2, label="odometry")
    ax.set_aspect("equal")
    if world is None:
        ax.autoscale()
    ax.legend(loc="lower right")
    ax.set_title(f"{result.source.name}: path, replayed plans (cyan), local costmap at the end")
    t0 = result.cycles[0].stamp_ns
    t = np.array([(c.stamp_ns - t0) * 1e-9 for c in result.cycles])
    cmd = np.array([c.command for c in result.cycles])
    ax_c.plot(t, cmd[:, 0], color="tab:blue", label=f"v replayed ({result.method})")
    ax_c.plot(t, cmd[:, 1], color="tab:green", label="delta replayed")
    rec = [(ti, c.recorded) for ti, c in zip(t, result.cycles) if c.recorded is not None]
    if rec:
        rt = np.array([r[0] for r in rec])
        rc = np.array([r[1] for r in rec])
        ax_c.plot(rt, rc[:, 0], "k--", linewidth=0.8, label="v recorded")
        ax_c.plot(rt, rc[:, 1], color="0.5", linestyle="--", linewidth=0.8, label="delta recorded")
    ax_c.set_xlabel("time (s)")
    ax_c.set_ylabel("v (m/s), delta (rad)")
    ax_t = ax_c.twinx()
    ax_t.plot(t, [c.compute_s * 1e3 for c in result.cycles], ".", markersize=2, color="tab:red", alpha=0.5)
    ax_t.set_ylabel("compute (ms, red dots)")
    ax_c.legend(loc="upper right", fontsize=8)
    ax_c.set_title(f"commands ({result.mode})")
    return save(fig, out)
