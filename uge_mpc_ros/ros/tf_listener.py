"""The little of TF the controller needs: a listener on ``/tf`` and ``/tf_static``.

``tf2_ros`` has no wheel for the ROS 2 Jazzy PyPI install used in development and CI, so
instead of the full buffer (time history, interpolation, message filters) the node subscribes
to ``tf2_msgs/TFMessage`` itself, with tf2_ros's QoS (``/tf``: reliable, depth 100;
``/tf_static``: reliable, transient local, so a late joiner gets the static transforms), and
keeps the latest transform per child frame (``frames.TransformTree``). The same code runs on the
vehicle against the real tf2_msgs. Why this and not tf2_ros built from source:
docs/ros-integration.md.

What it answers: the LiDAR's planar mount in the base frame (``scan_mount``), and a goal point
in the odometry frame (``goal_in``). Refusals are logged with their reason, throttled per kind;
the mount in use is logged once, and again only when it changes.
"""

from __future__ import annotations

import math
import re
import time

import numpy as np
from geometry_msgs.msg import TransformStamped
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from tf2_msgs.msg import TFMessage

from ..frames import FrameError, PlanarMount, TransformTree, base_pose_through, lidar_mount
from .conversions import stamp_ns, to_stamp

TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
TF_STATIC_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
TF_STATIC_PUB_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.TRANSIENT_LOCAL)  # one message holds them all


def transform_msg(parent: str, child: str, translation, quaternion, ns: int) -> TransformStamped:
    """One geometry_msgs/TransformStamped (parent <- child); ``quaternion`` is (x, y, z, w)."""
    msg = TransformStamped()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = to_stamp(ns), parent, child
    t, q = msg.transform.translation, msg.transform.rotation
    t.x, t.y, t.z = (float(v) for v in translation)
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion)
    return msg


class TfListener:
    def __init__(self, node, base_frame: str = "base_link", warn_every: float = 5.0) -> None:
        self.node = node
        self.base_frame = base_frame
        self.tree = TransformTree()
        self.warn_every = warn_every
        self.refused = 0  # transforms refused (invalid, loop, re-parented)
        self._warned: dict[str, float] = {}
        self._mounts: dict[str, tuple[int, PlanarMount | None, str, str]] = {}  # frame -> (version, mount, note, problem)
        self._last: dict[str, tuple[PlanarMount | None, str]] = {}  # frame -> (mount in effect, note logged)
        node.create_subscription(TFMessage, "/tf", lambda m: self._on_tf(m, False), TF_QOS)
        node.create_subscription(TFMessage, "/tf_static", lambda m: self._on_tf(m, True), TF_STATIC_QOS)

    def _on_tf(self, msg: TFMessage, static: bool) -> None:
        for t in msg.transforms:
            tr, q = t.transform.translation, t.transform.rotation
            try:
                self.tree.set(t.header.frame_id, t.child_frame_id, (tr.x, tr.y, tr.z), (q.x, q.y, q.z, q.w),
                              stamp_ns(t.header.stamp), static)
            except FrameError as exc:
                self.refused += 1
                topic = "/tf_static" if static else "/tf"
                self._warn(f"{topic}: {t.header.frame_id!r} -> {t.child_frame_id!r} refused: {exc}")

    def on_time_jump(self) -> None:
        """ROS time jumped back (a bag played with --loop, a simulator restarted): the dynamic
        transforms held are newer than every one to come and would keep them out, frozen at the
        end of the old time line (map -> odom, a mount on /tf); they are dropped, as tf2_ros's
        buffer clears itself. The static ones stay."""
        self.tree.forget_dynamic()

    # -- what the node asks -------------------------------------------------------------------
    def scan_mount(self, laser_frame: str, fallback: PlanarMount | None = None) -> tuple[PlanarMount | None, bool]:
        """The LiDAR in the base frame from TF, or None (use the lidar_* parameters, ``fallback``)
        with the reason logged; and whether the mount in effect changed since the previous scan
        (the map built with the old one is then void)."""
        cached = self._mounts.get(laser_frame)
        if cached is None or cached[0] != self.tree.version:
            cached = (self.tree.version, *self._resolve(laser_frame))
            self._mounts[laser_frame] = cached
        _, mount, note, _problem = cached
        effective = mount if mount is not None else fallback
        # per frame: two LiDARs on one topic (front and rear) alternate frames, and each keeps
        # its own mount; only a change of one sensor's mount voids what it fused
        seen = self._last.get(laser_frame)
        changed = seen is not None and effective != seen[0]
        if seen is None or note != seen[1]:
            if mount is not None:  # two call sites: rclpy refuses a severity change at one
                self.node.get_logger().info(note)
            else:
                self.node.get_logger().warning(note)
        self._last[laser_frame] = (effective, note)
        return mount, changed

    def mount_problem(self, laser_frame: str) -> str:
        """Why this LiDAR's scans are refused ("" if they are not): TF gives its mount, tilted.
        Valid after :meth:`scan_mount` for the same frame (it shares that cache)."""
        cached = self._mounts.get(laser_frame)
        return cached[3] if cached is not None else ""

    def _resolve(self, laser_frame: str) -> tuple[PlanarMount | None, str, str]:
        if not laser_frame:
            return None, "scans have no header.frame_id: LiDAR mount from the lidar_* parameters", ""
        mount, why, refused = lidar_mount(self.tree, self.base_frame, laser_frame)
        link = f"{self.base_frame!r} -> {laser_frame!r}"
        if refused:
            problem = f"LiDAR mount {link} from TF refused ({why}); not replaced by the lidar_* parameters"
            return None, f"{problem}: its scans are refused", problem
        if mount is None:
            return None, f"LiDAR mount {link} not from TF ({why}): using the lidar_* parameters", ""
        return mount, f"LiDAR mount from TF {link}: {mount.describe()}", ""

    def base_pose_of(self, child_frame: str, pose: np.ndarray) -> tuple[np.ndarray | None, str]:
        """The base frame's planar pose from the pose of ``child_frame`` (an odometry whose
        child_frame_id is another frame of the vehicle), through the latest base <-> child
        transform; (None, why) when TF cannot give it."""
        return base_pose_through(self.tree, child_frame, self.base_frame, pose)

    def goal_in(self, target_frame: str, frame_id: str, x: float, y: float,
                quiet: bool = False) -> tuple[float, float] | None:
        """(x, y) given in ``frame_id`` expressed in ``target_frame`` (the odometry frame), with
        the latest transforms; None (reason logged, throttled) if TF cannot connect the two.
        ``quiet``: nothing is logged (the node re-converts an anchored goal every cycle)."""
        if frame_id.lstrip("/") in ("", target_frame):
            return x, y
        try:
            point = self.tree.lookup(target_frame, frame_id).apply((x, y, 0.0))
        except FrameError as exc:
            if not quiet:
                self._warn(f"goal in frame {frame_id!r} refused: {exc}")
            return None
        if not all(math.isfinite(v) for v in point[:2]):
            if not quiet:
                self._warn(f"goal in frame {frame_id!r} refused: not finite in {target_frame!r}")
            return None
        if not quiet:
            self.node.get_logger().info(f"goal ({x:.2f}, {y:.2f}) in {frame_id!r} is ({point[0]:.2f}, {point[1]:.2f}) "
                                        f"in {target_frame!r} (latest transform)")
        return float(point[0]), float(point[1])

    def _warn(self, text: str) -> None:
        key = re.sub(r"[-+]?[0-9.]+(e[-+]?[0-9]+)?", "#", text)
        now = time.monotonic()
        if now - self._warned.get(key, -math.inf) >= self.warn_every:
            self._warned[key] = now
            self.node.get_logger().warning(text)
