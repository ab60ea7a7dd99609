"""Every output field is read (issue 15, session 10): the message builders the nodes publish with
(``ros/conversions.py``, ``ros/footprint.py``), each field checked against a value worked out by
hand from the input. The meta-check is generated from the message definitions
(``get_fields_and_field_types``): every leaf field of a built message is either expected here or
listed as left at its default (with the reason), and those must still hold the default, so a
builder that starts writing a field, or a field without a check, fails. No DDS: the messages are
plain Python objects.

Inputs are chosen so that every value is exact in float32 where the message field is float32
(AckermannDrive, Point32) and so that a swap of two fields shows (distinct values everywhere)."""

from __future__ import annotations

import json
import math
from dataclasses import fields

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.controllers import Plan
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.navigator import Cycle, Offered
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros.footprint import footprint_msg

NS = 3_500_000_123  # 3 s + 500000123 ns
STAMP = {("header", "stamp", "sec"): 3, ("header", "stamp", "nanosec"): 500_000_123}


def leaves(msg, path: tuple = ()) -> dict[tuple, object]:
    """Every leaf field of a ROS message by its path; sequences of messages by index."""
    out: dict[tuple, object] = {}
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        if hasattr(value, "get_fields_and_field_types"):
            out.update(leaves(value, path + (name,)))
        elif isinstance(value, list) and value and hasattr(value[0], "get_fields_and_field_types"):
            for i, item in enumerate(value):
                out.update(leaves(item, path + (name, i)))
        else:
            out[path + (name,)] = value
    return out


def check_every_leaf(msg, expected: dict[tuple, object], unset: dict[tuple, str], tol: float = 0.0) -> None:
    """``expected`` leaves equal (floats within ``tol``); ``unset`` leaves (path prefixes allowed)
    at a fresh message's value; nothing else in the message."""
    got = leaves(msg)
    fresh = leaves(type(msg)())

    def is_unset(path: tuple) -> bool:
        return any(path[:len(p)] == p for p in unset)

    unchecked = sorted(str(p) for p in got if p not in expected and not is_unset(p))
    assert not unchecked, f"{type(msg).__name__}: fields neither expected nor listed as unset: {unchecked}"
    stale = sorted(str(p) for p in expected if p not in got)
    assert not stale, f"expected fields the message does not have: {stale}"
    for path, value in expected.items():
        if isinstance(value, float) and tol:
            assert got[path] == pytest.approx(value, abs=tol), path
        elif isinstance(value, np.ndarray):
            np.testing.assert_array_equal(np.asarray(got[path]), value, err_msg=str(path))
        else:
            assert got[path] == value, (path, got[path], value)
    for path in got:
        if is_unset(path) and path in fresh:
            default = fresh[path]
            if isinstance(default, np.ndarray) or isinstance(got[path], np.ndarray):
                assert np.array_equal(np.asarray(got[path]), np.asarray(default)), path
            else:
                assert got[path] == default, (path, got[path], default)


# -- commands -----------------------------------------------------------------------------------------
def test_the_drive_message_carries_every_field_of_the_command_and_its_limits() -> None:
    msg = cv.drive_msg(np.array([1.25, -0.25]), NS, "chassis", acceleration=2.5, steering_rate=1.75)
    check_every_leaf(msg, {**STAMP, ("header", "frame_id"): "chassis", ("drive", "speed"): 1.25,
                           ("drive", "steering_angle"): -0.25, ("drive", "acceleration"): 2.5,
                           ("drive", "steering_angle_velocity"): 1.75},
                     {("drive", "jerk"): "no jerk limit (AckermannDrive: 0 = as the drive can)"})


LIMITS = VehicleConfig(max_accel=2.5, max_decel=3.5, emergency_decel=7.5, max_steer_rate=1.75)


@pytest.mark.parametrize("case", ["accelerating", "braking", "stopping", "e_stop", "reversing_recovery"])
def test_each_limit_reaches_the_drive_fields(case: str) -> None:
    """The command stage's limit in force for each kind of command, then the drive message
    (controller_node passes the ShapedCommand's acceleration and steering_rate as they are)."""
    stage = CommandStage(LIMITS, 0.1, 0.05, reverse_speed=0.5 if case == "reversing_recovery" else 0.0)
    stage.reset(np.array([2.0, 0.1]) if case != "reversing_recovery" else np.zeros(2))
    requested = {"accelerating": [3.0, 0.1], "braking": [1.0, 0.1], "stopping": [0.0, 0.0],
                 "e_stop": [3.0, 0.1], "reversing_recovery": [-0.5, 0.0]}[case]
    shaped = stage.shape(np.array(requested), e_stop=case == "e_stop", stop=case == "stopping",
                         recovering=case == "reversing_recovery")
    # by hand, over one 0.1 s period from (2.0, 0.1): +0.25, -0.35 m/s; e-stop: -0.75 m/s
    speed, accel = {"accelerating": (2.25, 2.5), "braking": (1.65, 3.5), "stopping": (1.65, 3.5),
                    "e_stop": (1.25, 7.5), "reversing_recovery": (-0.25, 2.5)}[case]
    assert shaped.command[0] == pytest.approx(speed, abs=1e-9)
    assert shaped.acceleration == accel and shaped.steering_rate == 1.75
    assert shaped.emergency == (case == "e_stop")
    msg = cv.drive_msg(shaped.command, NS, acceleration=shaped.acceleration, steering_rate=shaped.steering_rate)
    assert msg.drive.speed == pytest.approx(speed, abs=1e-6)
    assert msg.drive.acceleration == accel and msg.drive.steering_angle_velocity == 1.75
    assert msg.drive.steering_angle == pytest.approx(float(shaped.command[1]), abs=1e-7)


@pytest.mark.parametrize("v, delta", [(2.0, 0.3), (-1.0, 0.3), (0.0, 0.4), (1.5, -0.2)])
def test_the_twist_carries_the_speed_and_the_bicycle_yaw_rate(v: float, delta: float) -> None:
    msg = cv.twist_msg(np.array([v, delta]), 0.5)
    # yaw rate of the bicycle: v tan(delta) / L; reversing with left steering turns clockwise
    check_every_leaf(msg, {("linear", "x"): v, ("angular", "z"): v * math.tan(delta) / 0.5},
                     {("linear", "y"): "planar", ("linear", "z"): "planar", ("angular", "x"): "planar",
                      ("angular", "y"): "planar"}, tol=1e-12)


# -- the footprint ------------------------------------------------------------------------------------
@pytest.mark.parametrize("length, width, offset", [(1.0, 0.5, 0.25), (0.75, 0.5, -0.125), (0.8, 0.5, 0.25)])
def test_the_footprint_polygon_has_the_truck_corners_in_the_base_frame(length: float, width: float,
                                                                         offset: float) -> None:
    msg = footprint_msg(VehicleConfig(length=length, width=width, footprint_offset=offset), "chassis")
    front, back, half = offset + length / 2, offset - length / 2, width / 2
    corners = [(front, half), (back, half), (back, -half), (front, -half)]  # counter-clockwise from front left
    expected = {("header", "frame_id"): "chassis"}
    for i, (x, y) in enumerate(corners):
        expected.update({("polygon", "points", i, "x"): x, ("polygon", "points", i, "y"): y,
                         ("polygon", "points", i, "z"): 0.0})
    check_every_leaf(msg, expected, {("header", "stamp"): "latched, drawn through TF in the base frame"}, tol=1e-6)
    assert len(msg.polygon.points) == 4
    xs, ys = [p.x for p in msg.polygon.points], [p.y for p in msg.polygon.points]
    area = 0.5 * sum(xs[i] * ys[i - 3] - xs[i - 3] * ys[i] for i in range(4))  # shoelace
    assert area == pytest.approx(length * width, rel=1e-6)  # positive: counter-clockwise


# -- the plan, candidates and the costmap -------------------------------------------------------------
def test_the_path_carries_every_state_with_the_header() -> None:
    states = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, math.pi / 2], [1.5, 2.0, -math.pi / 3]])
    msg = cv.path_msg(states, NS, "odom")
    expected = {**STAMP, ("header", "frame_id"): "odom"}
    for i, (x, y, th) in enumerate(states):
        base = ("poses", i)
        expected.update({base + ("header", "stamp", "sec"): 3, base + ("header", "stamp", "nanosec"): 500_000_123,
                         base + ("header", "frame_id"): "odom",
                         base + ("pose", "position", "x"): x, base + ("pose", "position", "y"): y,
                         base + ("pose", "position", "z"): 0.0,
                         base + ("pose", "orientation", "x"): 0.0, base + ("pose", "orientation", "y"): 0.0,
                         base + ("pose", "orientation", "z"): math.sin(th / 2),
                         base + ("pose", "orientation", "w"): math.cos(th / 2)})
    check_every_leaf(msg, expected, {}, tol=1e-12)
    assert len(msg.poses) == 3


def _plan_with(candidates: np.ndarray, costs: np.ndarray, covs: np.ndarray | None) -> Plan:
    states = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.25, 0.0]])
    return Plan(command=np.zeros(2), controls=np.zeros((2, 2)), states=states, cost=1.0, collided=False,
                reached=False, rollouts=7, candidates=candidates, candidate_costs=costs, candidate_covariances=covs)


def test_the_candidate_markers_rank_colour_and_place_every_trajectory() -> None:
    cands = np.array([[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 1.0, 0.0]],
                      [[0.0, 0.0, 0.0], [1.0, -1.0, 0.0], [2.0, -2.0, 0.0]],
                      [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [3.0, 0.0, 0.0]]])
    covs = np.zeros((3, 3, 6))
    covs[:, 2] = [4.0, 1.0, 0.0, 0.0, 0.0, 0.0]  # xx = 4, yy = 1: semi-axes 2 and 1 along x
    cycle = Cycle(stamp_ns=NS, status="driving", command=np.zeros(2), plan=_plan_with(cands, np.array([3.0, 1.0, 2.0]),
                                                                                        covs))
    out = cv.candidate_markers(cycle, "odom", ellipse_every=2)
    clear, *lines, plan, e0, e1, e2 = out.markers
    assert clear.action == clear.DELETEALL and clear.header.frame_id == "odom"
    assert len(lines) == 3
    rank = [1.0, 0.0, 0.5]  # costs 3, 1, 2: the cheapest greenest
    for k, m in enumerate(lines):
        assert (m.ns, m.id, m.type, m.action) == ("candidates", k, m.LINE_STRIP, m.ADD)
        assert (m.header.frame_id, m.header.stamp.sec, m.header.stamp.nanosec) == ("odom", 3, 500_000_123)
        assert [m.color.r, m.color.g, m.color.b, m.color.a] == pytest.approx([rank[k], 1 - rank[k], 0.0, 0.8])
        assert [(p.x, p.y, p.z) for p in m.points] == [(x, y, 0.0) for x, y, _ in cands[k]]
        assert m.scale.x == pytest.approx(0.03) and m.pose.orientation.w == 1.0
    # every field of a candidate's marker: the ones above, the rest at their defaults
    first = {("header", "frame_id"): "odom", ("header", "stamp", "sec"): 3, ("header", "stamp", "nanosec"): 500_000_123,
             ("ns",): "candidates", ("id",): 0, ("type",): lines[0].LINE_STRIP, ("action",): lines[0].ADD,
             ("pose", "orientation", "w"): 1.0, ("scale", "x"): 0.03,
             ("color", "r"): 1.0, ("color", "g"): 0.0, ("color", "b"): 0.0, ("color", "a"): 0.8}
    for i, (x, y, _) in enumerate(cands[0]):
        first.update({("points", i, "x"): x, ("points", i, "y"): y, ("points", i, "z"): 0.0})
    check_every_leaf(lines[0], first, {
        ("pose", "position"): "the points are in the frame", ("pose", "orientation", "x"): "identity",
        ("pose", "orientation", "y"): "identity", ("pose", "orientation", "z"): "identity",
        ("scale", "y"): "a line strip has a width only", ("scale", "z"): "a line strip has a width only",
        ("lifetime",): "replaced by the next cycle's DELETEALL", ("frame_locked",): "drawn where planned",
        ("colors",): "one colour per strip", ("texture_resource",): "no texture", ("texture",): "no texture",
        ("uv_coordinates",): "no texture", ("text",): "no text", ("mesh_resource",): "no mesh",
        ("mesh_file",): "no mesh", ("mesh_use_embedded_materials",): "no mesh"}, tol=1e-6)
    assert (plan.ns, plan.id, plan.type) == ("plan", 0, plan.LINE_STRIP) and plan.scale.x == pytest.approx(0.06)
    assert [(p.x, p.y) for p in plan.points] == [(0.0, 0.0), (0.5, 0.0), (1.0, 0.25)]
    assert [plan.color.r, plan.color.g, plan.color.b, plan.color.a] == pytest.approx([0.1, 0.3, 1.0, 1.0])
    for k, e in enumerate((e0, e1, e2)):  # one ellipse per candidate at step 2
        assert (e.ns, e.id, e.type) == ("uncertainty", k, e.CYLINDER)
        assert (e.pose.position.x, e.pose.position.y) == (cands[k, 2, 0], cands[k, 2, 1])
        assert (e.scale.x, e.scale.y, e.scale.z) == pytest.approx((4.0, 2.0, 0.01))  # 2 x the 1-sigma semi-axes
        yaw = 2 * math.atan2(e.pose.orientation.z, e.pose.orientation.w)
        assert math.cos(yaw) ** 2 == pytest.approx(1.0)  # the major axis along x (either direction)


def test_no_plan_gives_only_the_clearing_marker() -> None:
    out = cv.candidate_markers(Cycle(stamp_ns=NS, status="no_goal", command=np.zeros(2)), "odom")
    assert len(out.markers) == 1 and out.markers[0].action == out.markers[0].DELETEALL


def test_the_occupancy_grid_carries_the_geometry_and_the_inflated_cost_of_every_cell() -> None:
    occupied = np.zeros((3, 4), dtype=bool)
    occupied[1, 1] = True
    costmap = Costmap(occupied, 1.0, (-2.0, -1.5), CircleFootprint(np.zeros(1), 0.2), InflationConfig(0.6, 5.0, 0.99), outside_cost=0.0)
    msg = cv.occupancy_grid(costmap, NS, "odom")
    # by hand: the 4 side neighbours are 1 - 0.5 m from the cell's edge (clearance 0.3 after the
    # 0.2 m circle): 98 x 0.99 x exp(-5 x 0.3) = 21.6 -> 21; the diagonals' clearance 0.71 > 0.6: 0;
    # (1, 3) is 2 - 0.5 = 1.5 m away: 0.
    cost = np.zeros((3, 4), dtype=np.int8)
    cost[1, 1] = 100
    for r, c in ((0, 1), (2, 1), (1, 0), (1, 2)):
        cost[r, c] = int(98 * 0.99 * math.exp(-5 * 0.3))
    check_every_leaf(msg, {**STAMP, ("header", "frame_id"): "odom",
                           ("info", "map_load_time", "sec"): 3, ("info", "map_load_time", "nanosec"): 500_000_123,
                           ("info", "resolution"): 1.0, ("info", "width"): 4, ("info", "height"): 3,
                           ("info", "origin", "position", "x"): -2.0, ("info", "origin", "position", "y"): -1.5,
                           ("info", "origin", "position", "z"): 0.0,
                           ("info", "origin", "orientation", "w"): 1.0, ("info", "origin", "orientation", "x"): 0.0,
                           ("info", "origin", "orientation", "y"): 0.0, ("info", "origin", "orientation", "z"): 0.0,
                           ("data",): cost.ravel()}, {})
    assert cost[1, 0] == 21


# -- simulator outputs ------------------------------------------------------------------------------
def test_the_odometry_carries_the_pose_the_twist_and_both_frames() -> None:
    msg = cv.odom_msg(np.array([1.5, -2.0, 2.0]), 0.75, -0.5, NS, "odom", "base_link")
    expected = {**STAMP, ("header", "frame_id"): "odom", ("child_frame_id",): "base_link",
                ("pose", "pose", "position", "x"): 1.5, ("pose", "pose", "position", "y"): -2.0,
                ("pose", "pose", "orientation", "z"): math.sin(1.0), ("pose", "pose", "orientation", "w"): math.cos(1.0),
                ("twist", "twist", "linear", "x"): 0.75, ("twist", "twist", "angular", "z"): -0.5}
    check_every_leaf(msg, expected, {("pose", "covariance"): "unknown", ("twist", "covariance"): "unknown",
                                     ("pose", "pose", "position", "z"): "planar",
                                     ("pose", "pose", "orientation", "x"): "planar",
                                     ("pose", "pose", "orientation", "y"): "planar",
                                     ("twist", "twist", "linear", "y"): "planar",
                                     ("twist", "twist", "linear", "z"): "planar",
                                     ("twist", "twist", "angular", "x"): "planar",
                                     ("twist", "twist", "angular", "y"): "planar"}, tol=1e-12)


def test_the_scan_carries_the_lidar_geometry_and_the_ranges() -> None:
    config = LidarConfig(num_beams=8, fov=math.pi, range_max=6.0, range_min=0.25, angle_min=-math.pi / 2)
    ranges = np.array([1.0, 2.0, 0.5, np.inf, 6.0, 3.25, 0.25, 4.5])
    msg = cv.scan_msg(ranges, config, NS, "laser", rate=12.5)
    check_every_leaf(msg, {**STAMP, ("header", "frame_id"): "laser", ("angle_min",): -math.pi / 2,
                           ("angle_max",): math.pi / 2, ("angle_increment",): math.pi / 7,
                           ("time_increment",): 0.0, ("scan_time",): 0.08, ("range_min",): 0.25,
                           ("range_max",): 6.0, ("ranges",): ranges.astype(np.float32)},
                     {("intensities",): "the fake LiDAR measures none"}, tol=1e-6)
    # a partial field of view has a beam at each end: 8 beams over pi are pi / 7 apart


def test_the_goal_pose_carries_the_goal() -> None:
    msg = cv.goal_pose_msg(np.array([4.5, -1.25]), NS, "map")
    check_every_leaf(msg, {**STAMP, ("header", "frame_id"): "map", ("pose", "position", "x"): 4.5,
                           ("pose", "position", "y"): -1.25, ("pose", "orientation", "w"): 1.0},
                     {("pose", "position", "z"): "planar", ("pose", "orientation", "x"): "no heading",
                      ("pose", "orientation", "y"): "no heading", ("pose", "orientation", "z"): "no heading"})


# -- diagnostics --------------------------------------------------------------------------------------
def _cycle(**changes) -> Cycle:
    values = dict(stamp_ns=NS, status="driving", command=np.array([1.25, -0.125]), compute_s=0.0123456,
                  acceleration=2.5, steering_rate=1.75, emergency=True, requested=np.array([2.0, 0.0]),
                  command_in_effect=np.array([1.0, -0.0625]), deadline_miss=False, rollouts=513,
                  best_cost=1234.56789, goal_distance=3.14159, clearance=0.98765, odom_stamp_ns=3_400_000_000,
                  scan_stamp_ns=3_450_000_000, scans_fused=2, scans_offered=Offered((3_440_000_000, 3_450_000_000), 2, 3_440_000_000, 3_450_000_000),
                  odom_offered=Offered(None, 70, 3_300_000_000, 3_400_000_000), goal_status="pursuing", no_progress=False,
                  faults=["odometry jump", "scan in the future", "odometry jump"])
    values.update(changes)
    return Cycle(**values)


EXPECTED_VALUES = {
    "status": "driving", "method": "uge", "compute_ms": "12.346", "rollouts": "513", "best_cost": "1234.57",
    "goal_distance": "3.1416", "clearance": "0.9877", "v": "1.25", "delta": "-0.125", "deadline_miss": "0",
    "emergency": "1", "prev_v": "1.0", "prev_delta": "-0.0625", "acceleration": "2.5", "steering_rate": "1.75",
    "odom_stamp_ns": "3400000000", "scan_stamp_ns": "3450000000", "scans_fused": "2", "goal": "pursuing",
    "scans_offered_ns": "3440000000,3450000000", "odom_offered_span_ns": "3300000000,3400000000,70",
    "fault": "odometry jump | scan in the future", "faults": "3", "cycles": "41", "safety_stops": "2",
}

# Cycle fields that the diagnostics do not carry, and why (each other field has its key above).
NOT_IN_DIAGNOSTICS = {
    "stamp_ns": "the array's header stamp", "requested": "replay recomputes it; drawn in no message",
    "pose": "published as the TF the node listens to, not re-published", "plan": "~/plan and ~/candidates",
    "costmap": "~/costmap", "no_progress": "the 1 Hz summary (no_progress_events)",
}
CYCLE_KEYS = {"status": "status", "command": "v", "compute_s": "compute_ms", "acceleration": "acceleration",
              "steering_rate": "steering_rate", "emergency": "emergency", "command_in_effect": "prev_v",
              "deadline_miss": "deadline_miss", "rollouts": "rollouts", "best_cost": "best_cost",
              "goal_distance": "goal_distance", "clearance": "clearance", "odom_stamp_ns": "odom_stamp_ns",
              "scan_stamp_ns": "scan_stamp_ns", "scans_fused": "scans_fused", "goal_status": "goal", "faults": "faults",
              "scans_offered": "scans_offered_ns", "odom_offered": "odom_offered_span_ns"}


def test_the_diagnostics_carry_every_cycle_value_by_hand() -> None:
    msg = cv.diagnostics_msg(_cycle(), "uge", {"cycles": 41, "safety_stops": 2}, "truck-7", "nav")
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (3, 500_000_123)
    (status,) = msg.status
    assert status.name == "nav: controller" and status.hardware_id == "truck-7"
    assert status.message == "driving, 12.3 ms"
    assert status.level == b"\x01"  # WARN: faults were refused since the last cycle
    assert {kv.key: kv.value for kv in status.values} == EXPECTED_VALUES
    assert len(status.values) == len(EXPECTED_VALUES)  # no key twice


def test_every_cycle_field_has_a_diagnostics_key_or_a_reason() -> None:
    names = {f.name for f in fields(Cycle)}
    assert names == set(CYCLE_KEYS) | set(NOT_IN_DIAGNOSTICS), names ^ (set(CYCLE_KEYS) | set(NOT_IN_DIAGNOSTICS))
    assert set(CYCLE_KEYS.values()) <= set(EXPECTED_VALUES)


@pytest.mark.parametrize("status, miss, faults, level", [
    ("driving", False, [], b"\x00"), ("driving", True, [], b"\x01"), ("stale_scan", False, [], b"\x01"),
    ("stuck", False, [], b"\x02"), ("e_stop", False, ["x"], b"\x02"), ("reached", False, ["x"], b"\x01"),
])
def test_the_diagnostics_level_and_what_parse_reads_back(status: str, miss: bool, faults: list, level: bytes) -> None:
    msg = cv.diagnostics_msg(_cycle(status=status, deadline_miss=miss, faults=faults, command_in_effect=None),
                             "mppi", {}, "hw")
    (st,) = msg.status
    assert st.level == level and st.name == "uge_mpc_node: controller"
    keys = {kv.key for kv in st.values}
    assert "prev_v" not in keys and "prev_delta" not in keys  # no command in effect: no keys
    rec = cv.parse_diagnostics(msg)
    assert rec["level"] == level[0] and rec["status"] == status and rec["method"] == "mppi"
    assert rec["deadline_miss"] == int(miss) and rec["faults"] == len(faults)
    assert rec["v"] == 1.25 and rec["delta"] == -0.125 and rec["stamp_ns"] == NS and rec["rollouts"] == 513


def test_the_summary_carries_its_values_as_strings_or_json() -> None:
    values = {"statuses": {"driving": 9, "stale_scan": 1}, "cycles": 10, "method": "uge", "compute_max_ms": 41.5}
    msg = cv.summary_msg(1, "WARN: stale", values, NS, "truck-7", "nav")
    (st,) = msg.status
    assert (st.level, st.name, st.message, st.hardware_id) == (b"\x01", "nav: summary", "WARN: stale", "truck-7")
    assert {kv.key: kv.value for kv in st.values} == {
        "statuses": '{"driving": 9, "stale_scan": 1}', "cycles": "10", "method": "uge", "compute_max_ms": "41.5"}
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (3, 500_000_123)
    parsed = cv.parse_summary(msg)
    assert parsed["level"] == 1 and parsed["name"] == "nav: summary" and parsed["cycles"] == "10"


def test_the_config_record_carries_every_value_and_the_time_it_was_applied() -> None:
    text = cv.config_json({"method": "svmpc", "noise_std": (1.0, 0.25), "horizon": 40, "visualize": True}, NS)
    assert json.loads(text) == {"applied_ns": NS, "values": {"method": "svmpc", "noise_std": [1.0, 0.25],
                                                             "horizon": 40, "visualize": True}}


def test_the_cost_terms_of_the_chosen_plan_become_diagnostic_keys() -> None:
    from uge_mpc_ros.ros.node_status import cost_term_values

    plan = _plan_with(None, None, None)
    plan.cost_terms = {"obstacle": 1.5, "goal": 20.0, "smoothness": 0.000123456789}
    assert cost_term_values(plan) == {"cost_obstacle": "1.5", "cost_goal": "20", "cost_smoothness": "0.000123457"}
    assert cost_term_values(None) == {}


def test_the_goal_status_record_carries_every_field() -> None:
    from uge_mpc_ros.ros.node_status import GoalStatus

    status = GoalStatus("aborted", (4.5, -1.25), "stuck: no feasible plan")
    record = json.loads(status.to_json(NS))
    assert record == {"state": "aborted", "goal": [4.5, -1.25], "reason": "stuck: no feasible plan", "stamp_ns": NS}
    assert set(record) == {f.name for f in fields(GoalStatus)} | {"stamp_ns"}  # a field added later is published
    assert json.loads(GoalStatus().to_json(0))["goal"] is None


def test_the_summary_window_figures_by_hand() -> None:
    from uge_mpc_ros.ros.node_status import SummaryWindow

    window = SummaryWindow()
    for status, level, ms in (("driving", 0, 12.0), ("driving", 1, 40.0), ("stale_scan", 1, 3.0), ("stuck", 2, 7.0)):
        window.add(status, level, ms)
    assert window.take() == {"cycles": 4, "worst_level": 2, "compute_median_ms": 9.5, "compute_max_ms": 40.0,
                             "statuses": {"driving": 2, "stale_scan": 1, "stuck": 1}}
    empty = window.take()  # a new window
    assert empty["cycles"] == 0 and empty["worst_level"] == 0 and empty["statuses"] == {}
    assert math.isnan(empty["compute_median_ms"]) and math.isnan(empty["compute_max_ms"])
