"""Issue 6 over DDS: the controller node as its own process fed malformed, stale and hostile
input by this one; files that are corrupt or malformed. Nothing unsafe is ever published."""

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from ackermann_msgs.msg import AckermannDriveStamped
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from ros_helpers import PARAMS_FILE, assert_running
from sensor_msgs.msg import LaserScan

from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros import dds_env

ROOT = Path(__file__).resolve().parents[2]
BAGS = ROOT / "bags"
LIDAR = LidarConfig()
V_MAX, MAX_STEER, L = 4.0, math.radians(30), 0.5


class Rig:
    """This process as the vehicle's sensors, and a listener to everything the node sends."""

    def __init__(self, client):
        self.client = client
        node = client.node
        self.scan_pub = node.create_publisher(LaserScan, "/scan", qos_profile_sensor_data)
        self.odom_pub = node.create_publisher(Odometry, "/odom", QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.drives, self.twists, self.cycles = [], [], []
        node.create_subscription(AckermannDriveStamped, "/drive", self.drives.append, 50)
        node.create_subscription(Twist, "/cmd_vel", self.twists.append, 50)
        node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: self.cycles.append(cv.parse_diagnostics(m)), 50)
        self.pose = np.zeros(3)

    def now(self) -> int:
        return self.client.node.get_clock().now().nanoseconds

    def good_scan(self):
        ranges = np.full(LIDAR.num_beams, np.inf)
        ranges[160:200] = 4.0
        return cv.scan_msg(ranges, LIDAR, self.now())

    def good_odom(self):
        return cv.odom_msg(self.pose, 0.0, 0.0, self.now())

    def feed(self, seconds: float, scans: bool = True, odom: bool = True, extra=None) -> None:
        """Sensors at 10 Hz for ``seconds`` (``extra()`` is published each tick too)."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            if odom:
                self.odom_pub.publish(self.good_odom())
            if scans:
                self.scan_pub.publish(self.good_scan())
            if extra is not None:
                extra()
            self.client.spin_for(0.1)

    def wait_connected(self, timeout: float = 30.0) -> None:
        self.client.spin_until(lambda: self.cycles and self.scan_pub.get_subscription_count() > 0
                               and self.odom_pub.get_subscription_count() > 0, timeout, "the node")

    def assert_all_commands_safe(self) -> None:
        assert self.drives and self.twists
        for m in self.drives:
            v, d = m.drive.speed, m.drive.steering_angle
            assert math.isfinite(v) and math.isfinite(d) and 0.0 <= v <= V_MAX and abs(d) <= MAX_STEER * (1 + 1e-6)
        for m in self.twists:
            v, w = m.linear.x, m.angular.z
            assert math.isfinite(v) and math.isfinite(w) and 0.0 <= v <= V_MAX
            assert abs(w) <= V_MAX * math.tan(MAX_STEER) / L + 1e-9


def start_controller(launch, **params):
    return launch("controller", params_file=PARAMS_FILE, **{"goal_x": 5.0, "goal_y": 0.0, "goal_enabled": True, **params})


def last_cycle(rig):
    return next(c for c in reversed(rig.cycles) if c is not None)


@pytest.mark.dds
def test_malformed_scans_and_odometry_are_refused_counted_and_named(launch, client):
    ctrl = start_controller(launch)
    rig = Rig(client)
    rig.wait_connected()
    rig.feed(1.0)
    assert last_cycle(rig)["status"] == "driving"

    tick = [0]

    def broken():
        now = rig.now()
        bad = []
        for change in ({"angle_increment": 0.0}, {"angle_increment": -0.01}, {"ranges": np.zeros(0, np.float32)},
                       {"ranges": np.full(100, 2.0, np.float32)}, {"stamp": now + 3_600_000_000_000},
                       {"stamp": now - 60_000_000_000}, {"ranges": np.full(360, np.nan, np.float32)},
                       {"ranges": np.array([np.nan, np.inf, -np.inf, 0.0, -1.0, 1e9] * 60, np.float32)}):
            msg = rig.good_scan()
            if "stamp" in change:
                msg.header.stamp = cv.to_stamp(change["stamp"])
            elif "ranges" in change:
                msg.ranges = change["ranges"]
            else:
                msg.angle_increment = change["angle_increment"]
            bad.append(msg)
        tick[0] += 1
        rig.scan_pub.publish(bad[tick[0] % len(bad)])  # one a tick: sensor QoS keeps only 5 queued
        odom = []
        for kind in ("nan", "zero_q", "frame", "jump", "future"):
            msg = rig.good_odom()
            if kind == "nan":
                msg.pose.pose.position.x = float("nan")
            elif kind == "zero_q":
                q = msg.pose.pose.orientation
                q.x = q.y = q.z = q.w = 0.0
            elif kind == "frame":
                msg.header.frame_id = "map"
            elif kind == "jump":
                msg.pose.pose.position.x = 25.0
            else:
                msg.header.stamp = cv.to_stamp(now + 3_600_000_000_000)
            odom.append(msg)
        for msg in odom:
            rig.odom_pub.publish(msg)

    rig.feed(2.0, extra=broken)
    rig.feed(1.0)  # good data only: driving again
    assert_running(ctrl)
    last = last_cycle(rig)
    assert last["status"] == "driving", last
    assert last["scans_refused"] > 0 and last["empty_scans"] > 0 and last["invalid_beams"] > 0, last
    assert last["odom_refused"] >= 10, last
    faults = {f for c in rig.cycles if c is not None and c.get("fault") for f in c["fault"].split(" | ")}
    for words in ("angle_increment", "empty ranges", "ranges but the angles give", "in the future", "s old",
                  "without a valid beam"):
        assert any(words in f for f in faults), (words, faults)
    rig.assert_all_commands_safe()
    ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(10.0) == 0
    log = Path(ctrl.log).read_text()
    for words in ("non-finite pose", "zero quaternion", "frame 'map' differs", "jump of"):
        assert words in log, (words, log[-3000:])
    assert "Traceback" not in log


@pytest.mark.dds
def test_stale_scans_stop_both_topics_warn_and_recover(launch, client):
    ctrl = start_controller(launch)
    rig = Rig(client)
    rig.wait_connected()
    rig.feed(1.0)
    assert any(m.drive.speed > 0.1 for m in rig.drives)
    rig.feed(1.0, scans=False)  # stale_timeout 0.5 s
    del rig.drives[:], rig.twists[:], rig.cycles[:]
    rig.feed(0.6, scans=False)
    assert {c["status"] for c in rig.cycles if c} == {"stale_scan"}
    assert all(m.drive.speed == 0.0 and m.drive.steering_angle == 0.0 for m in rig.drives)
    assert all(m.linear.x == 0.0 and m.angular.z == 0.0 for m in rig.twists) and len(rig.twists) >= 4
    rig.feed(1.0)
    assert last_cycle(rig)["status"] == "driving" and rig.drives[-1].drive.speed > 0.0
    assert_running(ctrl)
    ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(10.0) == 0
    log = Path(ctrl.log).read_text()
    assert log.count("no fresh scans") == 1, log  # throttled: one line for the 1.6 s outage
    assert "data back (stale_scan cleared)" in log


@pytest.mark.dds
def test_goal_outside_the_window_nan_goal_and_every_invalid_parameter(launch, client):
    from test_ros_nodes import get_param, set_param

    ctrl = start_controller(launch, goal_x=60.0)
    rig = Rig(client)
    rig.wait_connected()
    rig.feed(0.5)
    assert last_cycle(rig)["goal"] == "outside_window"
    refused = {
        "goal_x": math.nan, "control_rate": 0.0, "stale_timeout": 0.0, "model_dt": 0.5, "horizon": 1,
        "sample_budget": 0, "temperature": -1.0, "noise_std_v": math.inf, "vehicle.max_steer": 3.0,
        "vehicle.wheelbase": "long", "local_map.resolution": 0.0, "uge.iterations": -1, "cost.lambda_obs": math.nan,
        "local_map.min_log_odds": 1.0, "method": "", "seed": 1.5,
    }
    before = {name: get_param(client, name) for name in refused}
    for name, value in refused.items():
        result = set_param(client, name, value)
        assert not result.successful and result.reason, (name, value)
    assert {name: get_param(client, name) for name in refused} == before
    rig.feed(0.5)
    assert_running(ctrl)
    assert last_cycle(rig)["goal"] == "outside_window" and last_cycle(rig)["status"] == "driving"
    rig.assert_all_commands_safe()


@pytest.mark.dds
def test_overrunning_cycles_are_counted_and_not_queued(launch, client):
    from test_ros_nodes import set_param

    ctrl = start_controller(launch)
    rig = Rig(client)
    rig.wait_connected()
    rig.feed(0.5)
    assert set_param(client, "sample_budget", 40000).successful  # UGE fits its candidates to it: slow
    rig.feed(3.0)
    slow = [c for c in rig.cycles if c and c["compute_ms"] > 100.0]
    assert slow, [c["compute_ms"] for c in rig.cycles if c]
    misses = last_cycle(rig)["deadline_misses"]
    assert misses >= len(slow) - 1 and last_cycle(rig)["deadline_miss"] in (0, 1)
    assert set_param(client, "sample_budget", 512).successful
    rig.feed(0.5)
    del rig.cycles[:]
    rig.feed(1.0)
    # no burst of queued cycles once fast again: at most one period's worth per 100 ms
    assert 7 <= len(rig.cycles) <= 12, len(rig.cycles)
    assert all(c["compute_ms"] < 100.0 for c in rig.cycles if c)
    assert_running(ctrl)


@pytest.mark.dds
@pytest.mark.parametrize("which, content, words", [
    ("controller", "uge_mpc_node:\n  ros__parameters:\n    horizon: [1, 2\n", "Couldn't parse params file"),
    ("controller", "uge_mpc_node:\n  ros__parameters:\n    horizon: 80.5\n", "horizon"),
    ("controller", "uge_mpc_node:\n  ros__parameters:\n    sample_budget: -5\n", "sample_budget"),
    ("fake_lidar", "name: bad\nbounds: [0.0, 0.0, 10.0\n", "not valid YAML"),
    ("fake_lidar", "name: bad\nbounds: [0.0, 0.0, 10.0, 10.0]\nstart: [1.0, 1.0, 0.0]\n", "goals"),
])
def test_a_malformed_params_or_world_file_is_one_line_exit_2(launch, tmp_path, which, content, words):
    bad = tmp_path / "bad.yaml"
    bad.write_text(content)
    proc = launch("controller", params_file=bad) if which == "controller" else launch("fake_lidar", world=str(bad))
    assert proc.wait(30.0) == 2
    lines = [line for line in Path(proc.log).read_text().splitlines() if "cannot start" in line]
    assert len(lines) == 1 and str(bad) in lines[0] and words in lines[0], Path(proc.log).read_text()
    assert "Traceback" not in Path(proc.log).read_text()


# -- bags: no DDS involved, the replay command in this process ---------------------------------------
def _cli(*args) -> tuple[int, str]:
    out = subprocess.run([sys.executable, "-m", "uge_mpc_ros.cli", *map(str, args)], capture_output=True,
                         text=True, timeout=60, cwd=ROOT)
    return out.returncode, out.stderr.strip()


def _truncated(tmp_path: Path, name: str) -> Path:
    import shutil

    bag = tmp_path / name
    shutil.copytree(BAGS / name, bag)
    data = next(p for p in bag.iterdir() if p.suffix in (".mcap", ".db3"))
    data.write_bytes(data.read_bytes()[: data.stat().st_size // 2])
    return bag


@pytest.mark.parametrize("name", ["mpc_4_uge", "mpc_3_uge_noisy_sqlite3"])
def test_replay_of_a_truncated_bag_is_one_error_line_and_writes_nothing(tmp_path, name):
    bag = _truncated(tmp_path, name)
    out = tmp_path / "out"
    code, err = _cli("replay", bag, "--out", out)
    assert code == 2 and len(err.splitlines()) == 1 and str(bag) in err and "cannot be read" in err, err
    assert not out.exists()


def test_replay_of_a_bag_with_an_unknown_or_wrong_topic_type_names_it(tmp_path):
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import get_types_from_msg

    from uge_mpc_ros.ros.bag import typestore

    store = typestore()
    store.register(get_types_from_msg("float64 x\n", "fuzz_msgs/msg/Odd"))
    for topic, msgtype, words in (("/scan", "fuzz_msgs/msg/Odd", "has type fuzz_msgs/msg/Odd, expected"),
                                  ("/odom", "std_msgs/msg/String", "has type std_msgs/msg/String")):
        bag = tmp_path / topic.strip("/")
        with Writer(bag, version=9) as writer:
            conn = writer.add_connection(topic, msgtype, typestore=store)
            msg = store.types[msgtype](x=1.0) if msgtype.startswith("fuzz") else store.types[msgtype](data="x")
            writer.write(conn, 1, store.serialize_cdr(msg, msgtype))
        code, err = _cli("replay", bag, "--out", tmp_path / "out")
        assert code == 2 and len(err.splitlines()) == 1 and words in err and str(bag) in err, err
    assert not (tmp_path / "out").exists()


@pytest.mark.dds
def test_fuzz_script_smoke(tmp_path):
    """A tiny run of tools/fuzz_node.py: it runs, checks, and writes its figures."""
    out = tmp_path / "fuzz.json"
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "fuzz_node.py"), "--messages", "600", "--rate", "300",
                           "--json", out, "--log-dir", tmp_path], env=dds_env.child_env(dds_env.random_domain_id()),
                          capture_output=True, text=True, timeout=90)
    result = json.loads(out.read_text())
    assert result["messages_sent"] == 600 and result["malformed_sent"] > 200
    assert result["invalid_commands"] == 0 and result["commands_checked"] > 0 and result["node_alive_at_end"]
    assert proc.returncode in (0, 1)  # 1 only if a loaded machine slowed a second below 9 cycles
