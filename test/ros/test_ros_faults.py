"""Issue 6 over DDS: the controller node as its own process fed malformed, stale and hostile
input by this one; files that are corrupt or malformed. Nothing unsafe is ever published."""

import json
import math
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ros_helpers import PARAMS_FILE, Rig, assert_running

from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros import dds_env

ROOT = Path(__file__).resolve().parents[2]
BAGS = ROOT / "bags"
V_MAX, MAX_STEER, L = 4.0, math.radians(30), 0.5


def start_controller(launch, **params):
    return launch("controller", params_file=PARAMS_FILE, **{"goal_x": 5.0, "goal_y": 0.0, "goal_enabled": True, **params})


def last_cycle(rig):
    return rig.cycles[-1]


def assert_all_commands_safe(rig) -> None:
    assert rig.drives and rig.twists
    for m in rig.drives:
        v, d = m.drive.speed, m.drive.steering_angle
        assert math.isfinite(v) and math.isfinite(d) and 0.0 <= v <= V_MAX and abs(d) <= MAX_STEER * (1 + 1e-6)
    for m in rig.twists:
        v, w = m.linear.x, m.angular.z
        assert math.isfinite(v) and math.isfinite(w) and 0.0 <= v <= V_MAX
        assert abs(w) <= V_MAX * math.tan(MAX_STEER) / L + 1e-9


def _faults(rig) -> set[str]:
    return {f for c in rig.cycles if c.get("fault") for f in c["fault"].split(" | ")}


SCAN_FAULTS = ("angle_increment", "empty ranges", "ranges but the angles give", "in the future", "s old",
               "without a valid beam")


@pytest.mark.dds
def test_malformed_scans_and_odometry_are_refused_counted_and_named(launch, client):
    ctrl = start_controller(launch)
    rig = Rig(client)
    rig.wait_connected()
    rig.wait_driving()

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

    # Until every kind of bad scan has been refused by name (each is sent every 8th tick).
    rig.feed_until(lambda: all(any(w in f for f in _faults(rig)) for w in SCAN_FAULTS)
                   and last_cycle(rig)["odom_refused"] >= 10, 90.0, "every fault named", extra=broken)
    rig.wait_driving()  # good data only: driving again
    assert_running(ctrl)
    last = last_cycle(rig)
    assert last["scans_refused"] > 0 and last["empty_scans"] > 0 and last["invalid_beams"] > 0, last
    assert_all_commands_safe(rig)
    ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(20.0) == 0
    log = Path(ctrl.log).read_text()
    for words in ("non-finite pose", "zero quaternion", "frame 'map' differs", "jump of"):
        assert words in log, (words, log[-3000:])
    assert "Traceback" not in log


@pytest.mark.dds
def test_stale_scans_stop_both_topics_warn_and_recover(launch, client):
    ctrl = start_controller(launch)
    rig = Rig(client)
    rig.wait_connected()
    rig.wait_driving()
    rig.scans = False  # stale_timeout 0.5 s
    rig.feed_until(lambda: rig.status() == "stale_scan", 30.0, "stale_scan")
    k, j, i = len(rig.cycles), len(rig.drives), len(rig.twists)
    rig.feed_until(lambda: len(rig.cycles) >= k + 6 and len(rig.drives) >= j + 6 and len(rig.twists) >= i + 6
                   and rig.drives[-1].drive.speed == 0.0, 30.0, "six more cycles and standstill")
    assert {c["status"] for c in rig.cycles[k:]} == {"stale_scan"}
    # An ordinary stop: braked at max_decel (4 m/s^2 x 0.1 s) to standstill on the arc it was on.
    # The node's cycle records (reliable, depth 10; a loaded test process can miss a /drive message).
    speeds = [c["v"] for c in rig.cycles[k - 1:]]
    assert all(0.0 <= b <= a and a - b <= 0.4 + 1e-6 for a, b in zip(speeds, speeds[1:])), speeds
    assert rig.drives[-1].drive.speed == 0.0 and len({m.drive.steering_angle for m in rig.drives[j + 2:]}) == 1
    assert rig.twists[-1].linear.x == 0.0 and rig.twists[-1].angular.z == 0.0
    stale_cycles = sum(c["status"] == "stale_scan" for c in rig.cycles)
    rig.scans = True
    rig.wait_driving()
    assert_running(ctrl)
    ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(20.0) == 0
    log = Path(ctrl.log).read_text()
    warnings = log.count("no fresh scans")
    assert 1 <= warnings < stale_cycles, (warnings, stale_cycles, log)  # throttled, not one per cycle
    assert "data back (stale_scan cleared)" in log


@pytest.mark.dds
def test_goal_outside_the_window_nan_goal_and_every_invalid_parameter(launch, client):
    from test_ros_nodes import get_param, set_param

    ctrl = start_controller(launch, goal_x=60.0)
    rig = Rig(client)
    rig.wait_connected()
    rig.feed_until(lambda: rig.cycles and last_cycle(rig)["goal"] == "outside_window", 30.0, "the goal check")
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
    rig.wait_driving()  # the sensors paused during the service calls: fresh data first
    k = len(rig.cycles)
    # Five driving cycles in a row: on a loaded machine a scan can be late and one cycle report
    # stale_scan (CI saw it once), which is the node doing its job, not a parameter let through.
    rig.feed_until(lambda: len(rig.cycles) >= k + 5 and all(c["status"] == "driving" for c in rig.cycles[-5:]),
                   60.0, "five driving cycles in a row")
    assert_running(ctrl)
    after = rig.cycles[k:]
    assert all(c["goal"] == "outside_window" for c in after if c["status"] == "driving"), after
    assert all(c["status"] in ("driving", "stale_scan", "stale_odom") for c in after), after
    assert_all_commands_safe(rig)


@pytest.mark.dds
def test_overrunning_cycles_are_counted_and_not_queued(launch, client):
    from test_ros_nodes import set_param

    ctrl = start_controller(launch)
    rig = Rig(client)
    rig.wait_connected()
    rig.wait_driving()
    assert set_param(client, "sample_budget", 40000).successful  # UGE fits its candidates to it: slow
    rig.feed_until(lambda: sum(c["compute_ms"] > 100.0 for c in rig.cycles) >= 3, 90.0, "three slow cycles")
    slow = [c for c in rig.cycles if c["compute_ms"] > 100.0]
    misses = last_cycle(rig)["deadline_misses"]
    assert misses >= len(slow) - 1
    clear = [c for c in rig.cycles if abs(c["compute_ms"] - 100.0) > 1.0]  # away from rounding at the limit
    assert clear and all(c["deadline_miss"] == int(c["compute_ms"] > 100.0) for c in clear)
    assert set_param(client, "sample_budget", 512).successful
    rig.feed_until(lambda: last_cycle(rig)["rollouts"] <= 512 and last_cycle(rig)["status"] == "driving", 60.0,
                   "a cycle on the small budget")
    cycles = rig.feed_cycles(12)
    # No burst of queued cycles once fast again: by the node's own stamps, at most one cycle per
    # period (rcl skips missed periods), whatever the machine's load did to their spacing.
    span_s = (cycles[-1]["stamp_ns"] - cycles[0]["stamp_ns"]) * 1e-9
    assert len(cycles) - 1 <= span_s / 0.1 + 1.0, f"{len(cycles)} cycles in {span_s:.3f} s; nodes {rig.graph()}"
    assert all(c["rollouts"] <= 512 for c in cycles)
    assert_running(ctrl)


@pytest.mark.dds
@pytest.mark.parametrize("which, content, words", [
    ("controller", "uge_mpc_node:\n  ros__parameters:\n    horizon: [1, 2\n", "Couldn't parse params file"),
    ("controller", "uge_mpc_node:\n  ros__parameters:\n    horizon: 80.5\n", "horizon"),
    ("controller", "/**:\n  ros__parameters:\n    sample_budget: -5\n", "sample_budget"),
    # rcl drops names nobody declares and files keyed for another node: the monitor stayed off
    ("controller", "/**:\n  ros__parameters:\n    safty_time: 0.3\n", "did you mean 'safety_time'"),
    ("controller", "uge_mpc:\n  ros__parameters:\n    safety_time: 0.3\n", "no section applies to /uge_mpc_node"),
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
    assert result["outcome"] == "completed" and result["node_exit_code"] == 0
    # the script's verdict: exit 1 only for a cycle rate outside 9..11 Hz (a loaded machine)
    rate_ok = 9 <= result["cycle_rate_min_hz"] and result["cycle_rate_max_hz"] <= 11
    assert proc.returncode == (0 if rate_ok else 1), proc.stdout[-2000:]
