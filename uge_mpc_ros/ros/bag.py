"""rosbag2 record and play with the ``rosbags`` library (no rosbag2_py / ros2 CLI needed).

Recording subscribes with ``raw=True`` and writes the CDR bytes as received; playing
publishes those bytes unchanged at the recorded pace. Reading decodes with a rosbags
typestore (ROS 2 Jazzy plus the Ackermann messages), so offline replay needs no DDS. The log
time of a message is the recorder's clock at reception, as with ``ros2 bag record``.

A ROS 1 ``.bag`` file (someone else's log) is read too: each message's ROS 1 bytes are converted
to CDR of the ROS 2 type of the same name (rosbags converts the Header, dropping ``seq``, and
the time fields), after checking that the bag's definition is the one ROS 1 Noetic has (its
md5), so every reader downstream sees the same messages as from a rosbag2. The old
``tf/tfMessage`` is read as ``tf2_msgs/TFMessage`` (the same fields).

As rosbag2 does, a topic's connection is added to the bag when its first message arrives, with
the QoS profiles its publishers offer (``offered_qos_profiles`` in the metadata, what
``ros2 bag play`` publishes with: a latched ``/tf_static`` stays latched on replay). A topic
that never got a message is added at the end with the publishers seen then, if any.
"""

from __future__ import annotations

import importlib
import sqlite3
import struct
import time
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple

from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag1 import Reader as Reader1, ReaderError as Reader1Error
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer
from rosbags.serde import SerdeError
from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore

try:  # rosbags' sqlite3 storage reads through apsw, whose errors are not sqlite3.Error
    from apsw import Error as _ApswError
except ImportError:  # pragma: no cover - a rosbags without apsw uses the standard sqlite3
    class _ApswError(Exception):
        pass

# What a closed-loop run records: topic -> message type.
TOPICS: dict[str, str] = {
    "/scan": "sensor_msgs/msg/LaserScan",
    "/odom": "nav_msgs/msg/Odometry",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/drive": "ackermann_msgs/msg/AckermannDriveStamped",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/goal_pose": "geometry_msgs/msg/PoseStamped",
    "/uge_mpc_node/config": "std_msgs/msg/String",
    "/fake_lidar_node/status": "std_msgs/msg/String",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/clock": "rosgraph_msgs/msg/Clock",
}
LATCHED = {"/uge_mpc_node/config", "/fake_lidar_node/status", "/tf_static"}
OPTIONAL = {"/clock"}  # in the bag only when something was published on it
STORAGES = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}
_ACKERMANN = ("AckermannDrive", "AckermannDriveStamped")
# ROS 1 types read as a ROS 2 type of another name (the same fields)
ROS1_ALIASES = {"tf/msg/tfMessage": "tf2_msgs/msg/TFMessage"}


class BagMessage(NamedTuple):
    topic: str
    msgtype: str
    log_ns: int
    msg: Any  # decoded (rosbags dataclass) or raw bytes


@lru_cache(maxsize=1)
def typestore():
    """Jazzy's types plus ackermann_msgs, read from its installed .msg files."""
    store = get_typestore(Stores.ROS2_JAZZY)
    folder = _ackermann_msg_dir()
    types: dict = {}
    for name in _ACKERMANN:  # AckermannDrive first: the stamped one refers to it
        types.update(get_types_from_msg((folder / f"{name}.msg").read_text(), f"ackermann_msgs/msg/{name}"))
    store.register(types)
    return store


def _ackermann_msg_dir() -> Path:
    """The .msg files: installed package share (vehicle or venv), else the source tree."""
    candidates = []
    try:
        from ament_index_python.packages import get_package_share_directory

        candidates.append(Path(get_package_share_directory("ackermann_msgs")) / "msg")
    except Exception:  # noqa: BLE001 - no ament index here (PyPI wheels): try the next place
        pass
    try:
        import ackermann_msgs

        # <prefix>/lib/pythonX.Y/site-packages/ackermann_msgs -> <prefix>/share/ackermann_msgs/msg
        candidates.append(Path(ackermann_msgs.__file__).resolve().parents[4] / "share" / "ackermann_msgs" / "msg")
    except ImportError:
        pass
    candidates.append(Path(__file__).resolve().parents[2] / "interfaces" / "ackermann_msgs" / "msg")
    for folder in candidates:
        if (folder / "AckermannDriveStamped.msg").is_file():
            return folder
    raise FileNotFoundError("ackermann_msgs .msg files not found in: " + ", ".join(map(str, candidates)))


def message_class(msgtype: str):
    """``sensor_msgs/msg/LaserScan`` -> the rclpy message class."""
    package, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def qos_for(topic: str, publisher: bool = False):
    """Sensor data for /scan (what the drivers offer), latched status/config, else reliable."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

    if topic == "/scan":
        if publisher:
            return qos_profile_sensor_data
        # best effort, as the drivers offer, but a deep queue: with the sensor profile's 5 a busy
        # recorder lost 40 of 179 scans, 29 of them fused by the node (replay then differs)
        return QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT)
    if topic in LATCHED:  # a recorder keeps a few, so that none is overwritten before it is written
        return QoSProfile(depth=1 if publisher else 100 if topic == "/tf_static" else 10,
                          reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    return QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


# -- reading --------------------------------------------------------------------------------------
class BagError(ValueError):
    """A bag that cannot be read (corrupt, truncated, unknown type): names the file and the problem."""


# What a damaged bag raises inside rosbags / sqlite / the CDR decoder (rosbags' ROS 1 reader
# checks its records with assert; lz4 raises RuntimeError; a .db3 cut short raises apsw's
# CorruptError while its rows are read). Only the reading is inside the try.
_READ_ERRORS = (ReaderError, Reader1Error, SerdeError, TypesysError, sqlite3.Error, _ApswError, struct.error,
                KeyError, IndexError, ValueError, OSError, EOFError, AssertionError, RuntimeError)


def _unreadable(path: str | Path, exc: Exception) -> BagError:
    hint = ""
    if is_ros1(path) and isinstance(exc, Reader1Error) and "index" in str(exc):
        hint = "; a ROS 1 bag cut short (recorder killed, copy incomplete) may be repaired with `rosbag reindex`"
    what = str(exc) or "a record fails the reader's consistency check"
    return BagError(f"bag {path}: cannot be read ({type(exc).__name__}: {what}){hint}")


def is_ros1(path: str | Path) -> bool:
    """A ROS 1 bag is one file ending in .bag (rosbag2 is a folder, a .mcap or a .db3); a
    .bag.active is one whose recorder died (rosbags then says it needs ``rosbag reindex``)."""
    name = Path(path).name
    return name.endswith(".bag") or name.endswith(".bag.active")


def open_reader(path: str | Path):
    """rosbags' reader for the bag (ROS 1 or rosbag2); both have connections, topics, messages."""
    path = Path(path)
    if not is_ros1(path) and path.is_dir() and not (path / "metadata.yaml").exists():
        # rosbags says "Expected metadata file '<folder>' does not exist": name the file, and what reads
        data = sorted(f for f in path.iterdir() if f.suffix in (".mcap", ".db3"))
        hint = f"; its data file can be read by itself: {data[0]}" if len(data) == 1 else (
            f"; it holds {len(data)} data files, each can be read by itself" if data else ", nor a .mcap / .db3 file")
        raise BagError(f"bag {path}: the folder has no metadata.yaml{hint}")
    return Reader1(path) if is_ros1(path) else Reader(path)


def ros2_type(msgtype: str) -> str:
    return ROS1_ALIASES.get(msgtype, msgtype)


@lru_cache(maxsize=1)
def _noetic():
    """ROS 1 Noetic's definitions (for the md5 check), plus the two TF messages it lacks."""
    store = get_typestore(Stores.ROS1_NOETIC)
    tf = "geometry_msgs/TransformStamped[] transforms\n"
    store.register({**get_types_from_msg(tf, "tf2_msgs/msg/TFMessage"), **get_types_from_msg(tf, "tf/msg/tfMessage")})
    return store


def ros1_problem(conn) -> str | None:
    """Why a ROS 1 connection cannot be read as its ROS 2 type (None: it can)."""
    target = ros2_type(conn.msgtype)
    if target not in typestore().fielddefs:
        return f"has the ROS 1 type {conn.msgtype}, which has no ROS 2 counterpart here"
    try:
        md5 = _noetic().generate_msgdef(conn.msgtype)[1]
    except TypesysError:
        md5 = None
    if md5 is not None and conn.digest and conn.digest != md5:
        return f"has a definition of {conn.msgtype} other than ROS 1 Noetic's (md5 {conn.digest}, not {md5})"
    return None


def read_messages(path: str | Path, topics: Iterable[str] | None = None, decode: bool = True) -> Iterator[BagMessage]:
    """Messages of a bag (directory, .mcap, .db3 or ROS 1 .bag) in log-time order; a damaged bag
    raises :class:`BagError` (also part-way through, so a caller must not commit output before
    the end). ROS 1 messages come as their ROS 2 type (decoded, or as CDR bytes)."""
    try:
        yield from _read_messages(path, topics, decode)
    except (BagError, FileNotFoundError):  # a missing bag names itself already
        raise
    except _READ_ERRORS as exc:
        raise _unreadable(path, exc) from exc


def _read_messages(path: str | Path, topics: Iterable[str] | None, decode: bool) -> Iterator[BagMessage]:
    store = typestore()
    wanted = None if topics is None else set(topics)
    ros1 = is_ros1(path)
    with open_reader(path) as reader:
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        if not conns:
            return
        for conn in conns:
            msgtype = ros2_type(conn.msgtype)
            expected = TOPICS.get(conn.topic)
            if decode and expected is not None and msgtype != expected:
                raise BagError(f"bag {path}: topic {conn.topic} has type {conn.msgtype}, expected {expected}")
            if ros1 and (problem := ros1_problem(conn)) is not None:
                raise BagError(f"bag {path}: topic {conn.topic} {problem}")
            if decode and msgtype not in store.fielddefs:
                raise BagError(f"bag {path}: topic {conn.topic} has unknown message type {conn.msgtype}")
        for conn, log_ns, raw in reader.messages(connections=conns):
            msgtype = ros2_type(conn.msgtype)
            if ros1:
                raw = store.ros1_to_cdr(raw, msgtype)
            msg = store.deserialize_cdr(raw, msgtype) if decode else bytes(raw)
            yield BagMessage(conn.topic, msgtype, int(log_ns), msg)


def bag_topics(path: str | Path) -> dict[str, tuple[str, int]]:
    """topic -> (message type, count); a ROS 1 type as the ROS 2 type it is read as."""
    try:
        with open_reader(path) as reader:
            return {t: (ros2_type(info.msgtype), info.msgcount) for t, info in reader.topics.items()}
    except (BagError, FileNotFoundError):
        raise
    except _READ_ERRORS as exc:
        raise _unreadable(path, exc) from exc


# -- recording ------------------------------------------------------------------------------------
class BagRecorder:
    """Record topics of a running graph into a new bag through ``node``'s subscriptions."""

    def __init__(self, node, path: str | Path, topics: dict[str, str] | None = None, storage: str = "mcap") -> None:
        if storage not in STORAGES:
            raise ValueError(f"storage={storage!r}: use one of {', '.join(STORAGES)}")
        self.path = Path(path)
        self.node = node
        self.counts: dict[str, int] = {}
        self.writer = Writer(self.path, version=9, storage_plugin=STORAGES[storage])
        self.writer.open()
        self.topics = dict(topics or TOPICS)
        self._conns = {}
        self._subs = []
        for topic, msgtype in self.topics.items():
            self.counts[topic] = 0
            self._subs.append(node.create_subscription(
                message_class(msgtype), topic, lambda raw, t=topic: self._write(t, raw), qos_for(topic), raw=True))
        self.closed = False

    def _connection(self, topic: str):
        if topic not in self._conns:
            offered = [offered_qos(info.qos_profile) for info in self.node.get_publishers_info_by_topic(topic)]
            self._conns[topic] = self.writer.add_connection(topic, self.topics[topic], typestore=typestore(),
                                                            offered_qos_profiles=offered)
        return self._conns[topic]

    def _write(self, topic: str, raw: bytes) -> None:
        if self.closed:
            return
        self.writer.write(self._connection(topic), self.node.get_clock().now().nanoseconds, raw)
        self.counts[topic] += 1

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        for topic in self.topics:  # every topic asked for is in the bag, as before (but /clock)
            if topic not in OPTIONAL or self.node.get_publishers_info_by_topic(topic):
                self._connection(topic)
        for sub in self._subs:
            self.node.destroy_subscription(sub)
        self.writer.close()


def offered_qos(profile) -> Qos:
    """An rclpy QoSProfile (as discovered) in rosbags' terms; the enum values are rmw's in
    both, and an infinite duration is rmw's (9223372036 s, 854775807 ns), as rosbag2 writes it."""
    def span(d) -> QosTime:
        ns = d.nanoseconds
        return QosTime(ns // 1_000_000_000, ns % 1_000_000_000)

    return Qos(QosHistory(int(profile.history)), int(profile.depth), QosReliability(int(profile.reliability)),
               QosDurability(int(profile.durability)), span(profile.deadline), span(profile.lifespan),
               QosLiveliness(int(profile.liveliness)), span(profile.liveliness_lease_duration),
               bool(profile.avoid_ros_namespace_conventions))


# -- playing over DDS -----------------------------------------------------------------------------
class BagPlayer:
    """Publish a bag's raw CDR over DDS at its recorded pace (``rate`` times faster)."""

    def __init__(self, node, path: str | Path, rate: float = 1.0, topics: Iterable[str] | None = None,
                 duration: float | None = None, start: float = 0.0) -> None:
        if not rate > 0:
            raise ValueError(f"rate={rate!r} must be > 0")
        if not start >= 0:
            raise ValueError(f"start={start!r} must be >= 0 s")
        self.node, self.path, self.rate, self.duration, self.start = node, Path(path), float(rate), duration, start
        available = bag_topics(path)
        wanted = set(available) if topics is None else set(topics)
        missing = wanted - set(available)
        if missing:
            raise ValueError(f"{path}: no topic(s) {', '.join(sorted(missing))}; it has {', '.join(sorted(available))}")
        self.publishers = {t: node.create_publisher(message_class(available[t][0]), t, qos_for(t, publisher=True)) for t in sorted(wanted)}
        self.published: dict[str, int] = {t: 0 for t in self.publishers}

    def wait_for_subscribers(self, timeout: float = 5.0, settle: float = 0.3) -> bool:
        """Until every publisher has a subscriber (or timeout), then a settle for matching to finish."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if all(p.get_subscription_count() > 0 for p in self.publishers.values()):
                time.sleep(settle)
                return True
            time.sleep(0.02)
        return False

    def play(self) -> int:
        """Blocking; returns the number of messages published."""
        with open_reader(self.path) as reader:
            first = reader.start_time + int(self.start * 1e9)  # bag time where playing starts
        start = time.monotonic()
        total = 0
        for m in read_messages(self.path, self.publishers, decode=False):
            offset = (m.log_ns - first) * 1e-9
            if offset < 0:
                continue
            if self.duration is not None and offset > self.duration:
                break
            delay = start + offset / self.rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            self.publishers[m.topic].publish(m.msg)
            self.published[m.topic] += 1
            total += 1
        return total
