"""Offline replay of the recorded bags in bags/ (no DDS needed)."""

import json
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Writer

from uge_mpc_ros.cli import main as cli_main
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros.bag import STORAGES, bag_topics, read_messages, typestore
from uge_mpc_ros.ros.replay import load_bag, replay_bag

BAGS = Path(__file__).resolve().parents[2] / "bags"
SHIPPED = sorted(p for p in BAGS.iterdir() if (p / "metadata.yaml").is_file())


def test_bags_are_shipped_and_small():
    assert len(SHIPPED) >= 3
    storages = {next(p.glob("*.mcap"), None) is not None for p in SHIPPED}
    assert storages == {True, False}  # mcap and sqlite3 both present
    total = sum(f.stat().st_size for p in SHIPPED for f in p.iterdir())
    assert total < 5e6


# The shipped bags were recorded on another CPU: numba compiles the kernels for the host (FMA
# contraction, vector width), so the last bits of a plan may differ from the recording (1 ulp of a
# steering angle in one cycle of mpc_3_uge_noisy on an AMD EPYC, recorded on an Intel Xeon).
# Bags recorded and replayed on one machine (test_ros_closed_loop.py) compare bit for bit.
COMMAND_ATOL = 1e-9  # m/s, rad: far below any change of behaviour, far above a rounding difference


@pytest.mark.parametrize("bag", SHIPPED, ids=lambda p: p.name)
def test_replay_reproduces_the_recorded_commands(bag):
    result = replay_bag(bag, max_cycles=120)
    assert result.mode == "recorded cycles"
    assert len(result.cycles) == min(120, len(load_bag(bag).cycles))
    assert all(c.recorded is not None for c in result.cycles)
    for c in result.cycles:
        # (before the goal, "waiting" and "no_goal" may differ: the bag can start a scan later)
        assert (c.status == "driving") == (c.recorded_status == "driving")
        assert np.allclose(c.command, c.recorded, rtol=0.0, atol=COMMAND_ATOL), (c.stamp_ns, c.command, c.recorded)
    assert any(c.status == "driving" and c.command[0] > 0 for c in result.cycles)


def test_replay_with_another_method_is_deterministic_and_differs():
    bag = BAGS / "mpc_4_uge"
    a = replay_bag(bag, method="mppi", max_cycles=40)
    b = replay_bag(bag, method="mppi", max_cycles=40)
    assert a.method == "mppi"
    assert np.array_equal([c.command for c in a.cycles], [c.command for c in b.cycles])
    s = a.summary()
    assert s["compared_cycles"] == 40 and s["speed_diff_max"] > 0
    assert max(c.rollouts for c in a.cycles) == 512


def _strip_to_sensors(src: Path, dst: Path, storage: str) -> None:
    """A bag as another driver would record it: scans, odometry and commands only."""
    store = typestore()
    writer = Writer(dst, version=9, storage_plugin=STORAGES[storage])
    writer.open()
    conns = {}
    for m in read_messages(src, ["/scan", "/odom", "/drive"], decode=False):
        if m.topic not in conns:
            conns[m.topic] = writer.add_connection(m.topic, m.msgtype, typestore=store)
        writer.write(conns[m.topic], m.log_ns, m.msg)
    writer.close()


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_a_bag_without_controller_diagnostics_replays_on_a_grid(tmp_path, storage):
    bag = tmp_path / "sensors"
    _strip_to_sensors(BAGS / "mpc_4_uge", bag, storage)
    assert set(bag_topics(bag)) == {"/scan", "/odom", "/drive"}
    with pytest.raises(FileNotFoundError):
        replay_bag(tmp_path / "missing")
    result = replay_bag(bag, goal=np.array([18.0, 18.0]), max_cycles=160)
    assert result.mode.startswith("grid at 10")
    stamps = np.array([c.stamp_ns for c in result.cycles])
    assert (np.diff(stamps) == 100_000_000).all()
    drives = load_bag(bag).drives
    first, last = drives[0][0], drives[-1][0]
    within = ((stamps >= first - 50_000_000) & (stamps <= last + 50_000_000)).sum()
    assert within > 40
    # a grid cycle is compared with the recorded command within half a period of it, if any
    drive_ns = np.array([t for t, _ in drives])
    near = np.array([np.abs(drive_ns - t).min() <= 50_000_000 for t in stamps])
    assert result.summary()["compared_cycles"] == near.sum() >= 0.9 * within
    assert any(c.status == "driving" for c in result.cycles)


def test_replay_command_writes_report_files(tmp_path, capsys):
    out = tmp_path / "replay"
    code = cli_main(["replay", str(BAGS / "mpc_1_mppi_10s"), "--out", str(out), "--world", "mpc_1"])
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "mppi" and summary["identical_commands"] == summary["compared_cycles"] > 0
    assert summary["deadline_misses"] >= 0 and summary["min_clearance_m"] > 0
    assert (out / "replay.png").stat().st_size > 10_000
    lines = (out / "cycles.csv").read_text().splitlines()
    assert lines[0].startswith("t_s,status,v,delta,recorded_v") and len(lines) == summary["cycles"] + 1
    assert "identical" in capsys.readouterr().out


def test_bag_values_round_trip_in_both_storages(tmp_path):
    store = typestore()
    odom = cv.odom_msg(np.array([1.0, -2.0, 0.7]), 1.5, 0.2, 10)
    laser = cv.scan_msg(np.array([1.0, np.inf, 3.25]), LidarConfig(num_beams=3), 20)
    drive = cv.drive_msg(np.array([2.5, -0.125]), 30)
    for storage in STORAGES:
        path = tmp_path / storage
        writer = Writer(path, version=9, storage_plugin=STORAGES[storage])
        writer.open()
        for topic, msgtype, msg, t in (("/odom", "nav_msgs/msg/Odometry", odom, 1), ("/scan", "sensor_msgs/msg/LaserScan", laser, 2),
                                       ("/drive", "ackermann_msgs/msg/AckermannDriveStamped", drive, 3)):
            writer.write(writer.add_connection(topic, msgtype, typestore=store), t, serialize_message(msg))
        writer.close()
        got = {m.topic: m for m in read_messages(path)}
        assert [m.log_ns for m in read_messages(path)] == [1, 2, 3]
        assert cv.pose_of_odom(got["/odom"].msg) == pytest.approx([1.0, -2.0, 0.7])
        assert cv.scan_of_msg(got["/scan"].msg).ranges.tolist() == [1.0, np.inf, 3.25]
        assert cv.command_of_drive(got["/drive"].msg).tolist() == [2.5, -0.125]
