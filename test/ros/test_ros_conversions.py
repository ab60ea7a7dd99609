"""Messages <-> numpy, and rclpy CDR <-> rosbags CDR (no DDS needed)."""

import math

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.navigator import Cycle, Offered
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros.bag import message_class, typestore


@pytest.mark.parametrize("yaw", [0.0, 1.0, -2.5, math.pi - 1e-9, 3 * math.pi / 2])
def test_odometry_round_trip(yaw):
    pose = np.array([3.5, -1.25, yaw])
    msg = cv.odom_msg(pose, 2.0, 0.3, 1_234_567_890_123, "odom", "base_link")
    back = cv.pose_of_odom(msg)
    assert back[:2] == pytest.approx(pose[:2])
    assert math.remainder(back[2] - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    assert cv.stamp_ns(msg.header.stamp) == 1_234_567_890_123


def test_scan_round_trip_keeps_no_return_as_inf():
    cfg = LidarConfig()
    ranges = np.linspace(0.5, 9.5, cfg.num_beams)
    ranges[::7] = np.inf
    scan = cv.scan_of_msg(cv.scan_msg(ranges, cfg, 5, "laser"))
    assert scan.ranges == pytest.approx(ranges.astype(np.float32))
    assert np.isinf(scan.ranges[::7]).all()
    assert scan.angle_increment == pytest.approx(2 * math.pi / cfg.num_beams)
    assert (scan.range_min, scan.range_max) == (pytest.approx(cfg.range_min), pytest.approx(cfg.range_max))


@pytest.mark.parametrize("command", [(2.0, 0.3), (4.0, -0.5235), (0.5, 0.0), (1.0, 0.52)])
def test_twist_yaw_rate_is_v_tan_delta_over_l_and_inverts(command):
    wheelbase = 0.5
    twist = cv.twist_msg(np.array(command), wheelbase)
    assert twist.linear.x == command[0]
    assert twist.angular.z == pytest.approx(command[0] * math.tan(command[1]) / wheelbase)
    assert cv.command_of_twist(twist, wheelbase, math.radians(30)) == pytest.approx(command)


def test_twist_at_standstill_or_nan_gives_safe_commands():
    twist = cv.twist_msg(np.array([0.0, 0.4]), 0.5)
    assert cv.command_of_twist(twist, 0.5, 0.5).tolist() == [0.0, 0.0]
    twist.linear.x = float("nan")
    assert cv.command_of_twist(twist, 0.5, 0.5).tolist() == [0.0, 0.0]


def test_drive_message_carries_speed_and_steering():
    msg = cv.drive_msg(np.array([3.0, -0.25]), 42, "base_link")
    assert cv.command_of_drive(msg) == pytest.approx([3.0, -0.25])
    msg.drive.speed = float("inf")
    assert cv.command_of_drive(msg).tolist() == [0.0, 0.0]


def _cycle_with_uge_plan() -> Cycle:
    occupied = np.zeros((60, 60), bool)
    occupied[30:34, 40:44] = True
    cm = Costmap(occupied, 0.1, (-1.0, -3.0), CircleFootprint.covering(VehicleConfig()), outside_cost=0.0)
    plan = make_controller("uge", horizon=20, seed=1).step(np.zeros(3), cm, np.array([4.0, 0.0]))
    return Cycle(7_000_000_000, "driving", plan.command, compute_s=0.012, rollouts=plan.rollouts, best_cost=plan.cost,
                 goal_distance=4.0, clearance=0.8, odom_stamp_ns=6_900_000_000, scan_stamp_ns=6_950_000_000,
                 scans_fused=1, scans_offered=Offered((6_950_000_000,), 1, 6_950_000_000, 6_950_000_000),
                 odom_offered=Offered((6_900_000_000, 6_850_000_000), 2, 6_850_000_000, 6_900_000_000),
                 plan=plan, costmap=cm)


def test_diagnostics_round_trip():
    cycle = _cycle_with_uge_plan()
    msg = cv.diagnostics_msg(cycle, "uge", {"cycles": 12, "deadline_misses": 1, "late_cycles": 0}, "uge_mpc_node")
    rec = cv.parse_diagnostics(msg)
    assert rec["stamp_ns"] == cycle.stamp_ns and rec["status"] == "driving" and rec["method"] == "uge"
    assert (rec["v"], rec["delta"]) == (float(cycle.command[0]), float(cycle.command[1]))  # exact, for replay
    assert rec["odom_stamp_ns"] == cycle.odom_stamp_ns and rec["scan_stamp_ns"] == cycle.scan_stamp_ns
    assert rec["rollouts"] == cycle.rollouts and rec["deadline_misses"] == 1
    assert rec["scans_offered_ns"] == [6_950_000_000] and rec["odom_offered_ns"] == [6_900_000_000, 6_850_000_000]
    assert rec["compute_ms"] == pytest.approx(12.0)


def test_markers_draw_every_candidate_and_the_uge_ellipses():
    cycle = _cycle_with_uge_plan()
    markers = cv.candidate_markers(cycle, "odom", ellipse_every=5).markers
    by_ns = {}
    for m in markers[1:]:
        by_ns.setdefault(m.ns, []).append(m)
    k = len(cycle.plan.candidates)
    assert markers[0].action == markers[0].DELETEALL
    assert len(by_ns["candidates"]) == k and len(by_ns["plan"]) == 1
    assert len(by_ns["uncertainty"]) == k * (20 // 5)  # steps 5, 10, 15, 20 of 21 states
    assert all(m.scale.x >= m.scale.y > 0 for m in by_ns["uncertainty"])


def test_occupancy_grid_marks_obstacles_and_inflation():
    cycle = _cycle_with_uge_plan()
    grid = cv.occupancy_grid(cycle.costmap, cycle.stamp_ns, "odom")
    data = np.array(grid.data, dtype=np.int8).reshape(grid.info.height, grid.info.width)
    assert (data[cycle.costmap.occupied] == 100).all()
    assert data.min() == 0 and 0 < data[29, 38] < 100  # next to the block: inflated, not occupied
    assert (grid.info.origin.position.x, grid.info.origin.position.y) == (-1.0, -3.0)


@pytest.mark.parametrize("msgtype", ["ackermann_msgs/msg/AckermannDriveStamped", "sensor_msgs/msg/LaserScan",
                                     "nav_msgs/msg/Odometry", "diagnostic_msgs/msg/DiagnosticArray"])
def test_rclpy_cdr_reads_in_rosbags_and_back(msgtype):
    msg = {"ackermann_msgs/msg/AckermannDriveStamped": lambda: cv.drive_msg(np.array([1.5, 0.2]), 99),
           "sensor_msgs/msg/LaserScan": lambda: cv.scan_msg(np.array([1.0, np.inf, 2.5, 9.0]),
                                                            LidarConfig(num_beams=4), 99),
           "nav_msgs/msg/Odometry": lambda: cv.odom_msg(np.array([1.0, 2.0, 0.5]), 1.0, 0.1, 99),
           "diagnostic_msgs/msg/DiagnosticArray": lambda: cv.diagnostics_msg(
               _cycle_with_uge_plan(), "uge", {"cycles": 1}, "x")}[msgtype]()
    store, cls = typestore(), message_class(msgtype)
    decoded = store.deserialize_cdr(serialize_message(msg), msgtype)
    assert cv.stamp_ns(decoded.header.stamp) == cv.stamp_ns(msg.header.stamp)
    again = deserialize_message(bytes(store.serialize_cdr(decoded, msgtype)), cls)
    assert again == deserialize_message(serialize_message(msg), cls)  # float32 fields rounded once
