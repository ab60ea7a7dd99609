"""Small synthetic bags as other people's drivers record them (ROS 1 .bag, or rosbag2 mcap /
sqlite3), for the replay tests: a truck driving straight at constant speed past one round post,
with exact ranges raycast from the LiDAR's mount. Messages are built with rosbags' own
typestores (ROS 1 Noetic, ROS 2 Jazzy), so no rclpy is involved and the ROS 1 bytes are the
real ROS 1 wire format (Header.seq, uint32 time).

Everything is deterministic: ``seed`` drives the NaN beams and the intensities.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from uge_mpc_ros.frames import PlanarMount, quaternion_of
from uge_mpc_ros.lidar import raycast
from uge_mpc_ros.world import World

T0_NS = 1_700_000_000 * 1_000_000_000  # a wall-clock epoch, as real logs have
POST = (4.0, 3.2, 0.3)
_TF_MSG = "geometry_msgs/TransformStamped[] transforms\n"  # x, y, radius in the odometry frame: ahead-left of the start


@dataclass
class Spec:
    fmt: str = "ros1"  # "ros1" (.bag file), "mcap" or "sqlite3" (rosbag2 folder)
    scan_topic: str = "/scan"
    extra_scan_topics: tuple[str, ...] = ()  # more LaserScan topics (same scans)
    odom_topic: str | None = "/odom"  # None: no Odometry topic
    odom_on_tf: bool = False  # odom_frame -> base_frame on /tf
    tf_type: str = "tf2_msgs/msg/TFMessage"  # ROS 1 logs of old: "tf/msg/tfMessage"
    odom_frame: str = "odom"
    base_frame: str = "base_link"
    laser_frame: str = "laser"
    mount: tuple[float, float, float, bool] = (0.3, 0.1, 0.0, False)  # x, y, yaw, upside down
    mount_topic: str | None = "/tf_static"  # "/tf": republished with every scan; None: absent
    mount_pitch: float = 0.0  # rad, in the TF only (the scans are raycast level)
    beams: int = 360
    reverse: bool = False  # angle_increment < 0 (beams listed clockwise)
    range_min: float = 0.1
    range_max: float = 12.0
    inf_beyond_max: bool = True  # False: far returns keep their range (limits that clip them)
    nan_fraction: float = 0.0  # beams reading NaN (seeded)
    intensities: bool = False
    # each beam raycast from the pose at its time (the stamp is the first beam's); the sensor
    # turns counter-clockwise, so a reversed listing has a negative time_increment. False: an
    # instantaneous scan, time_increment 0
    sweep: bool = True
    scan_hz: float = 10.0
    odom_hz: float = 20.0
    duration: float = 3.0
    speed: float = 0.5
    start: tuple[float, float, float] = (1.0, 2.0, 0.3)
    goal: tuple[float, float] | None = (8.0, 4.5)
    goal_topic: str = "/goal_pose"
    goal_frame: str = "odom"
    stamp_jump: tuple[float, float] | None = None  # (at s, by s): every stamp from then on shifted
    jump_only_odom_tf: bool = False  # the stamp jump on /tf's odometry only
    stamp_origin_ns: int = T0_NS  # the stamps' clock at the start (sim time: near 0), log time is T0_NS
    compression: str | None = None  # ROS 1 chunk compression: "bz2" or "lz4"
    seed: int = 7
    # the odometry reports the pose of another vehicle frame: (name, x, y, yaw) of that frame in
    # base_frame, published on /tf_static as base_frame -> name unless odom_child_tf is False
    odom_child: tuple[str, float, float, float] | None = None
    odom_child_tf: bool = True
    tf_prefix: str = ""  # a namespaced robot's TF: /robot1/tf, /robot1/tf_static
    unset_odom_stamps: tuple[int, ...] = ()  # these odometry messages (and their /tf) have header stamp 0
    invalid_odom_tf: tuple[int, ...] = ()  # these /tf odometry transforms have a zero quaternion (TF refuses them)
    unset_scan_stamps: tuple[int, ...] = ()  # these scans have header stamp 0
    scan_clock_offset: float = 0.0  # s: the LiDAR driver stamps on its own clock, this far off the odometry's
    extra: list = field(default_factory=list)  # (topic, msgtype, log_ns, message) written as well

    @property
    def planar_mount(self) -> PlanarMount:
        return PlanarMount(self.mount[0], self.mount[1], self.mount[2], self.mount[3])


def pose_at(spec: Spec, t: float) -> np.ndarray:
    x, y, th = spec.start
    return np.array([x + spec.speed * t * math.cos(th), y + spec.speed * t * math.sin(th), th])


def beam_angles(spec: Spec) -> tuple[float, float, np.ndarray]:
    """angle_min, angle_increment, the beam angles (laser frame) as the message lists them."""
    inc = 2 * math.pi / spec.beams
    if spec.reverse:
        amin, inc = math.pi - inc, -inc  # the same beams, listed the other way round
    else:
        amin = -math.pi
    return amin, inc, amin + inc * np.arange(spec.beams)


WORLD = World("post", (-100.0, -100.0, 100.0, 100.0), np.zeros(3), np.zeros((0, 2)), circles=np.array([POST]))


def ranges_at(spec: Spec, pose: np.ndarray, beams: slice = slice(None)) -> np.ndarray:
    mount = spec.planar_mount
    _, _, angles = beam_angles(spec)
    r = raycast(WORLD, np.array(mount.origin(pose)), mount.world_angles(pose[2], angles[beams]))
    if spec.inf_beyond_max:
        r[r > spec.range_max] = np.inf
    return r


def swept_ranges(spec: Spec, t: float) -> np.ndarray:
    """As a rotating LiDAR measures them: entry i from the pose at t + its time (time_increment)."""
    ti, n = 1.0 / spec.scan_hz / spec.beams, spec.beams
    times = t + (np.arange(n)[::-1] if spec.reverse else np.arange(n)) * ti
    return np.array([ranges_at(spec, pose_at(spec, times[i]), slice(i, i + 1))[0] for i in range(n)])


def time_increment(spec: Spec) -> float:
    if not spec.sweep:
        return 0.0
    return (-1.0 if spec.reverse else 1.0) / spec.scan_hz / spec.beams


class _Out:
    """One writer for both bag formats; messages are rosbags dataclasses of the matching store."""

    def __init__(self, path: Path, fmt: str, compression: str | None = None) -> None:
        self.ros1 = fmt == "ros1"
        self.store = get_typestore(Stores.ROS1_NOETIC if self.ros1 else Stores.ROS2_JAZZY)
        if self.ros1:  # Noetic's store has neither tf message; both are this one line
            self.store.register({**get_types_from_msg(_TF_MSG, "tf2_msgs/msg/TFMessage"),
                                 **get_types_from_msg(_TF_MSG, "tf/msg/tfMessage")})
        if self.ros1:
            self.writer = Writer1(path)
            if compression:
                self.writer.set_compression(getattr(Writer1.CompressionFormat, compression.upper()))
        else:
            plugin = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}[fmt]
            self.writer = Writer2(path, version=9, storage_plugin=plugin)
        self.writer.open()
        self.conns: dict[str, object] = {}

    def t(self, name: str):
        return self.store.types[name]

    def header(self, ns: int, frame: str):
        stamp = self.t("builtin_interfaces/msg/Time")(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        if self.ros1:
            return self.t("std_msgs/msg/Header")(seq=0, stamp=stamp, frame_id=frame)
        return self.t("std_msgs/msg/Header")(stamp=stamp, frame_id=frame)

    def write(self, topic: str, msgtype: str, log_ns: int, msg) -> None:
        if topic not in self.conns:
            self.conns[topic] = self.writer.add_connection(topic, msgtype, typestore=self.store)
        data = self.store.serialize_ros1(msg, msgtype) if self.ros1 else self.store.serialize_cdr(msg, msgtype)
        self.writer.write(self.conns[topic], log_ns, bytes(data))

    def close(self) -> None:
        self.writer.close()

    # -- messages ---------------------------------------------------------------------------------
    def vec(self, x=0.0, y=0.0, z=0.0):
        return self.t("geometry_msgs/msg/Vector3")(x=float(x), y=float(y), z=float(z))

    def quat(self, q):
        return self.t("geometry_msgs/msg/Quaternion")(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))

    def transform(self, ns: int, parent: str, child: str, xyz, q):
        tr = self.t("geometry_msgs/msg/Transform")(translation=self.vec(*xyz), rotation=self.quat(q))
        return self.t("geometry_msgs/msg/TransformStamped")(header=self.header(ns, parent), child_frame_id=child,
                                                            transform=tr)

    def tf(self, msgtype: str, transforms):
        return self.t(msgtype)(transforms=transforms)

    def odometry(self, ns: int, frame: str, child: str, pose: np.ndarray, speed: float):
        P = self.t("geometry_msgs/msg/Point")
        pose_msg = self.t("geometry_msgs/msg/Pose")(position=P(x=float(pose[0]), y=float(pose[1]), z=0.0),
                                                    orientation=self.quat(quaternion_of(yaw=float(pose[2]))))
        twist = self.t("geometry_msgs/msg/Twist")(linear=self.vec(speed), angular=self.vec())
        return self.t("nav_msgs/msg/Odometry")(
            header=self.header(ns, frame), child_frame_id=child,
            pose=self.t("geometry_msgs/msg/PoseWithCovariance")(pose=pose_msg, covariance=np.zeros(36)),
            twist=self.t("geometry_msgs/msg/TwistWithCovariance")(twist=twist, covariance=np.zeros(36)))

    def scan(self, ns: int, frame: str, amin: float, inc: float, ranges: np.ndarray, spec: Spec,
             intensities: np.ndarray):
        n = len(ranges)
        return self.t("sensor_msgs/msg/LaserScan")(
            header=self.header(ns, frame), angle_min=float(amin), angle_max=float(amin + (n - 1) * inc),
            angle_increment=float(inc), time_increment=time_increment(spec), scan_time=float(1.0 / spec.scan_hz),
            range_min=float(spec.range_min), range_max=float(spec.range_max),
            ranges=np.asarray(ranges, np.float32), intensities=np.asarray(intensities, np.float32))

    def pose_stamped(self, ns: int, frame: str, x: float, y: float):
        P = self.t("geometry_msgs/msg/Point")
        pose = self.t("geometry_msgs/msg/Pose")(position=P(x=float(x), y=float(y), z=0.0),
                                                orientation=self.quat((0.0, 0.0, 0.0, 1.0)))
        return self.t("geometry_msgs/msg/PoseStamped")(header=self.header(ns, frame), pose=pose)


def write_bag(path: Path, spec: Spec) -> Path:
    """Write the bag of ``spec`` at ``path`` (a .bag file for ROS 1, else a rosbag2 folder)."""
    rng = np.random.default_rng(spec.seed)
    out = _Out(path, spec.fmt, spec.compression)
    tf_type = spec.tf_type if out.ros1 else "tf2_msgs/msg/TFMessage"
    mx, my, myaw, upside = spec.mount
    mount_q = quaternion_of(roll=math.pi if upside else 0.0, pitch=spec.mount_pitch, yaw=myaw)
    lat = 5_000_000  # the recorder got each message 5 ms after its stamp

    def stamp(t: float, odom_tf: bool = False) -> int:
        ns = spec.stamp_origin_ns + int(round(t * 1e9))
        if spec.stamp_jump is not None and t >= spec.stamp_jump[0] and (odom_tf or not spec.jump_only_odom_tf):
            ns += int(round(spec.stamp_jump[1] * 1e9))
        return ns

    def logged(t: float) -> int:  # the recorder's clock never jumps
        return T0_NS + int(round(t * 1e9)) + lat

    events: list[tuple[int, int, str, str, object]] = []  # (log ns, order, topic, type, message)
    if spec.mount_topic == "/tf_static":
        t = out.transform(stamp(0.0), spec.base_frame, spec.laser_frame, (mx, my, 0.2), mount_q)
        events.append((logged(0.0) - lat, 0, "/tf_static", tf_type, out.tf(tf_type, [t])))
    if spec.goal is not None:
        g = out.pose_stamped(stamp(0.0), spec.goal_frame, *spec.goal)
        events.append((logged(0.0), 1, spec.goal_topic, "geometry_msgs/msg/PoseStamped", g))
    if spec.odom_child is not None and spec.odom_child_tf:
        name, cx, cy, cyaw = spec.odom_child
        t = out.transform(stamp(0.0), spec.base_frame, name, (cx, cy, 0.0), quaternion_of(yaw=cyaw))
        events.append((logged(0.0) - lat, 0, "/tf_static", tf_type, out.tf(tf_type, [t])))
    amin, inc, _ = beam_angles(spec)
    n_odom = int(spec.duration * spec.odom_hz) + 1
    for k in range(n_odom):
        t = k / spec.odom_hz
        ns, pose = (0 if k in spec.unset_odom_stamps else stamp(t)), pose_at(spec, t)
        if spec.odom_topic is not None:
            child, reported = spec.base_frame, pose
            if spec.odom_child is not None:
                child, cx, cy, cyaw = spec.odom_child
                c, s = math.cos(pose[2]), math.sin(pose[2])
                reported = np.array([pose[0] + c * cx - s * cy, pose[1] + s * cx + c * cy, pose[2] + cyaw])
            events.append((logged(t), 2, spec.odom_topic, "nav_msgs/msg/Odometry",
                           out.odometry(ns, spec.odom_frame, child, reported, spec.speed)))
        if spec.odom_on_tf:
            tr = out.transform(0 if k in spec.unset_odom_stamps else stamp(t, odom_tf=True), spec.odom_frame, spec.base_frame, (pose[0], pose[1], 0.0),
                               (0.0, 0.0, 0.0, 0.0) if k in spec.invalid_odom_tf else quaternion_of(yaw=float(pose[2])))
            events.append((logged(t), 3, "/tf", tf_type, out.tf(tf_type, [tr])))
    n_scan = int(spec.duration * spec.scan_hz) + 1
    for k in range(n_scan):
        t = k / spec.scan_hz
        ns = 0 if k in spec.unset_scan_stamps else stamp(t) + int(round(spec.scan_clock_offset * 1e9))
        ranges = (swept_ranges(spec, t) if spec.sweep else ranges_at(spec, pose_at(spec, t))).astype(np.float32)
        if spec.nan_fraction > 0:
            ranges[rng.random(ranges.size) < spec.nan_fraction] = np.nan
        inten = rng.uniform(0, 1000, ranges.size) if spec.intensities else np.zeros(0)
        for topic in (spec.scan_topic, *spec.extra_scan_topics):
            events.append((logged(t), 4, topic, "sensor_msgs/msg/LaserScan",
                           out.scan(ns, spec.laser_frame, amin, inc, ranges, spec, inten)))
        if spec.mount_topic == "/tf":  # a static_transform_publisher of ROS 1 repeats it on /tf
            tr = out.transform(ns, spec.base_frame, spec.laser_frame, (mx, my, 0.2), mount_q)
            events.append((logged(t) - 1, 3, "/tf", tf_type, out.tf(tf_type, [tr])))
    for topic, msgtype, log_ns, msg in spec.extra:
        events.append((log_ns, 9, topic, msgtype, msg))
    for log_ns, _, topic, msgtype, msg in sorted(events, key=lambda e: (e[0], e[1])):
        out.write(spec.tf_prefix + topic if topic in ("/tf", "/tf_static") else topic, msgtype, log_ns, msg)
    out.close()
    return path


def bag_path(tmp_path: Path, spec: Spec, name: str = "log") -> Path:
    return tmp_path / (f"{name}.bag" if spec.fmt == "ros1" else name)


def cell_occupied(costmap, x: float, y: float, radius: float = 0.0) -> bool:
    """Whether any occupied cell lies within ``radius`` of (x, y) in the costmap's frame."""
    res = costmap.resolution
    ox, oy = costmap.origin
    rows, cols = np.nonzero(costmap.occupied)
    cx, cy = ox + (cols + 0.5) * res, oy + (rows + 0.5) * res
    return bool(np.any(np.hypot(cx - x, cy - y) <= radius + res))
