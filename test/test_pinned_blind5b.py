"""Regression tests for the survivors of the fifth blind mutation list, half b (the navigator path
and the ROS layer: tools/mutants_blind5b.py, results in docs/results/mutation_blind5b.json).

Each test names the mutant it kills and asserts behaviour computed by hand or a property that
the mutant breaks; each was checked to fail with its mutant applied and to pass without it. The
ros/ pieces tested here need no DDS and no rclpy runtime (message classes only), so they run in
the non-DDS stage of the mutation runner."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from stub_node import StubNode


def _twist(v: float, w: float) -> SimpleNamespace:
    return SimpleNamespace(linear=SimpleNamespace(x=v), angular=SimpleNamespace(z=w))


class TestNavigatorRosConversions:
    @pytest.mark.parametrize("v, delta", [(-1.0, 0.3), (-0.4, -0.2), (-2.0, 0.5)])
    def test_a_reversing_twist_gives_back_its_steering_angle(self, v, delta):
        """b5b_conv_twist_atan2_reverse: backing up (v < 0) with steering delta, the yaw rate is
        w = v tan(delta) / L, so delta = atan(w L / v) comes back exactly (within max_steer 30 deg).
        atan2(w L, v) would put it in the other half plane (near -+pi, clamped to the opposite
        full lock): a recovery's reverse on /cmd_vel would turn the wrong way."""
        from uge_mpc_ros.ros import conversions as cv

        wheelbase, max_steer = 0.5, math.radians(30.0)
        w = v * math.tan(delta) / wheelbase
        got = cv.command_of_twist(_twist(v, w), wheelbase, max_steer)
        assert got.tolist() == pytest.approx([v, delta], abs=1e-12)

    @pytest.mark.parametrize("roll, pitch, yaw", [(math.pi, 0.0, 0.7), (0.2, 0.1, 1.0), (-0.3, 0.05, -2.5),
                                                  (math.pi, 0.0, -1.2)])
    def test_the_yaw_of_a_rolled_or_pitched_orientation_is_its_heading(self, roll, pitch, yaw):
        """b5b_conv_yaw_roll_term: an odometry orientation R = Rz(yaw) Ry(pitch) Rx(roll) (a truck
        on a slope, an estimator frame mounted upside down) has the heading yaw: the yaw of
        atan2(R[1, 0], R[0, 0]) = atan2(cos(pitch) sin(yaw), cos(pitch) cos(yaw)). The planar
        quaternions of the other tests (x = y = 0) cannot tell y^2 from x^2 in the formula."""
        from uge_mpc_ros.frames import quaternion_of
        from uge_mpc_ros.ros import conversions as cv

        x, y, z, w = quaternion_of(roll=roll, pitch=pitch, yaw=yaw)
        assert cv.yaw_of(SimpleNamespace(x=x, y=y, z=z, w=w)) == pytest.approx(yaw, abs=1e-9)

    def test_a_drive_message_carries_each_limit_in_its_own_field(self):
        """b5b_conv_drive_limits_swapped: AckermannDrive.acceleration is the speed-change limit
        (m/s^2), steering_angle_velocity the steering rate (rad/s); the node sends the command
        stage's (here 4 m/s^2 braking, 3 rad/s)."""
        from uge_mpc_ros.ros import conversions as cv

        msg = cv.drive_msg(np.array([1.5, -0.2]), 7, acceleration=4.0, steering_rate=3.0)
        assert (msg.drive.acceleration, msg.drive.steering_angle_velocity) == (4.0, 3.0)
        assert (msg.drive.speed, msg.drive.steering_angle) == pytest.approx((1.5, -0.2))


class TestNavigatorRosFootprint:
    def test_the_footprint_polygon_is_the_vehicle_rectangle(self):
        """b5b_footprint_full_width: the default truck (0.8 m x 0.5 m, centred 0.25 m ahead of the
        rear axle) is the rectangle x in [-0.15, 0.65], y in [-0.25, 0.25], corners in the order
        front left, back left, back right, front right."""
        from uge_mpc_ros.dynamics import VehicleConfig
        from uge_mpc_ros.ros.footprint import footprint_msg

        msg = footprint_msg(VehicleConfig(), "base_link")
        assert msg.header.frame_id == "base_link"
        corners = np.array([(p.x, p.y) for p in msg.polygon.points])
        np.testing.assert_allclose(corners, [(0.65, 0.25), (-0.15, 0.25), (-0.15, -0.25), (0.65, -0.25)], atol=1e-7)


class TestNavigatorTfListener:
    def test_without_tf_the_fallback_mount_is_not_a_change(self):
        """b5b_tf_changed_against_tf_mount: with no transform base_link -> laser the node fuses every
        scan with the lidar_* fallback; that mount stays the same from scan to scan, so no scan may
        report a mount change (each change clears the local map: the truck would forget every
        obstacle at every scan). When TF then gives the mount, that is one change, once."""
        from uge_mpc_ros.frames import PlanarMount, quaternion_of
        from uge_mpc_ros.ros.tf_listener import TfListener, transform_msg
        from tf2_msgs.msg import TFMessage

        tf = TfListener(StubNode(), "base_link")
        fallback = PlanarMount(0.25)
        assert [tf.scan_mount("laser", fallback) for _ in range(3)] == [(None, False)] * 3
        tf._on_tf(TFMessage(transforms=[transform_msg("base_link", "laser", (0.3, 0.0, 0.2),
                                                      quaternion_of(), 0)]), True)
        mount, changed = tf.scan_mount("laser", fallback)
        assert changed and mount == PlanarMount(0.3, 0.0, 0.0, False)
        assert tf.scan_mount("laser", fallback) == (mount, False)


class TestNavigatorGoalStatus:
    def test_the_window_test_takes_each_coordinate_against_its_own_axis(self):
        """b5b_goal_status_axis: a window away from the origin (x in [5, 9), y in [-2, 2), as the
        local map is once the truck has driven 7 m): the goal (7, 0) is inside it, (7, 2.5) and
        (4, 0) are not, and the goal on the occupied cell (7.05, 0.05) is in an obstacle. A window
        centred on the origin (test_goal.py) cannot tell goal[0] from goal[1] in the y test."""
        from uge_mpc_ros.costmap import CircleFootprint, Costmap
        from uge_mpc_ros.dynamics import VehicleConfig
        from uge_mpc_ros.goal import GOAL_IN_OBSTACLE, GOAL_OK, GOAL_OUTSIDE, goal_status

        grid = np.zeros((40, 40), bool)
        grid[20, 20] = True  # x 7.0..7.1, y 0.0..0.1
        costmap = Costmap(grid, 0.1, np.array([5.0, -2.0]), CircleFootprint.covering(VehicleConfig()))
        assert costmap.extent == pytest.approx((5.0, 9.0, -2.0, 2.0))
        assert goal_status(np.array([7.0, -1.0]), costmap) == GOAL_OK
        assert goal_status(np.array([7.05, 0.05]), costmap) == GOAL_IN_OBSTACLE
        assert goal_status(np.array([7.0, 2.5]), costmap) == GOAL_OUTSIDE
        assert goal_status(np.array([4.0, 0.0]), costmap) == GOAL_OUTSIDE


def _foreign_bags():
    """test/ros/foreign_bags.py (synthetic bags written with rosbags only: no DDS, no rclpy)."""
    import sys
    from pathlib import Path

    folder = str(Path(__file__).resolve().parent / "ros")
    if folder not in sys.path:
        sys.path.insert(0, folder)
    import foreign_bags

    return foreign_bags


class TestNavigatorReplayMount:
    def test_a_mount_that_changes_on_tf_reaches_the_scans_after_the_change(self, tmp_path):
        """b5b_replay_mount_cache_unversioned: a bag whose base_link -> laser comes on /tf, once
        at the start (0.3, 0.1, facing forward) and again at 1.0 s (turned round, yaw pi: the
        LiDAR was remounted). Each scan takes the mount TF gives at its arrival, as on the node:
        the scans before 1.0 s the first, those from 1.0 s on the second, and replay says the
        mount changed once (the map is cleared there)."""
        fb = _foreign_bags()
        from uge_mpc_ros.frames import PlanarMount, quaternion_of
        from uge_mpc_ros.ros.replay import load_bag

        out = fb._Out(tmp_path / "unused", "mcap")

        def mount_tf(t: float, yaw: float):
            ns = fb.T0_NS + int(round(t * 1e9))
            tr = out.transform(ns, "base_link", "laser", (0.3, 0.1, 0.2), quaternion_of(yaw=yaw))
            return ("/tf", "tf2_msgs/msg/TFMessage", ns, out.tf("tf2_msgs/msg/TFMessage", [tr]))

        out.close()
        spec = fb.Spec(fmt="mcap", mount_topic=None, duration=2.0, extra=[mount_tf(0.0, 0.0), mount_tf(1.0, math.pi)])
        data = load_bag(fb.write_bag(fb.bag_path(tmp_path, spec), spec))
        mounts = {round((ns - fb.T0_NS) * 1e-9, 3): scan.mount for ns, scan in data.scans}
        assert len(mounts) == 21
        forward = PlanarMount(0.3, 0.1, 0.0, False)
        assert all(m == forward for t, m in mounts.items() if t < 1.0), mounts
        turned = [m for t, m in mounts.items() if t >= 1.0]
        assert len(turned) == 11 and all(m.x == pytest.approx(0.3) and m.y == pytest.approx(0.1)
                                         and abs(abs(m.yaw) - math.pi) < 1e-9 for m in turned), turned
        assert any("the LiDAR mount changes 1 times in TF" in n for n in data.notes), data.notes


class TestNavigatorRosParams:
    @pytest.mark.parametrize("text", ["safety_time:=true", "vehicle.v_max:=True", "goal_x=false"])
    def test_a_boolean_is_not_a_number_for_a_double_parameter(self, text):
        """b5b_params_float_accepts_bool: bool is an int in Python, but "safety_time:=true" is a
        typo or a wrong name, not 1.0 s of collision-monitor reaction time: refused with the type,
        as the ROS descriptor refuses a bool for a double."""
        from uge_mpc_ros.ros.params import parse_assignment

        with pytest.raises(ValueError, match="expected float"):
            parse_assignment(text)

    def test_an_integer_is_still_a_number_for_a_double_parameter(self):
        from uge_mpc_ros.ros.params import SPEC_BY_NAME, check_value

        value = check_value(SPEC_BY_NAME["safety_time"], 1)
        assert value == 1.0 and isinstance(value, float)


class TestNavigatorFramesBasePose:
    @pytest.mark.parametrize("offset", [(0.2, 0.1, 0.5), (-0.35, 0.0, 0.0), (0.0, -0.15, -1.2)])
    def test_the_base_pose_from_the_pose_of_an_offset_vehicle_frame(self, offset):
        """b5b_frames_base_pose_lookup_swapped: an odometry reporting the pose of another vehicle
        frame (an IMU at (cx, cy, cyaw) in base_link). The IMU's pose is the base pose composed
        with the offset: (x + cos(th) cx - sin(th) cy, y + sin(th) cx + cos(th) cy, th + cyaw);
        base_pose_through must undo exactly that and give the base pose back. ROS-free (the
        test/ros replay and node tests reach it too, outside the non-DDS suite)."""
        from uge_mpc_ros.frames import TransformTree, base_pose_through, quaternion_of

        cx, cy, cyaw = offset
        tree = TransformTree()
        tree.set("base_link", "imu", (cx, cy, 0.05), quaternion_of(yaw=cyaw), static=True)
        x, y, th = 1.0, 2.0, 0.3
        c, s = math.cos(th), math.sin(th)
        imu = np.array([x + c * cx - s * cy, y + s * cx + c * cy, th + cyaw])
        base, why = base_pose_through(tree, "imu", "base_link", imu)
        assert why == "" and base.tolist() == pytest.approx([x, y, th], abs=1e-12)

    def test_an_upside_down_vehicle_frame_or_no_transform_gives_the_reason(self):
        from uge_mpc_ros.frames import TransformTree, base_pose_through, quaternion_of

        tree = TransformTree()
        tree.set("base_link", "imu", (0.1, 0.0, 0.0), quaternion_of(roll=math.pi), static=True)
        assert base_pose_through(tree, "imu", "base_link", np.zeros(3))[0] is None
        pose, why = base_pose_through(tree, "gps", "base_link", np.zeros(3))
        assert pose is None and "gps" in why


class TestNavigatorRosPinnedToo:
    """Mutants the test/ros files kill (outside the runner's non-DDS stage), pinned here as well
    with a smaller, ROS-runtime-free test."""

    def test_a_ros1_old_tf_topic_is_listed_as_the_ros2_type_it_is_read_as(self, tmp_path):
        """b5b_bag_topics_ros1_alias: a ROS 1 log of old has /tf as tf/tfMessage; it is read as
        tf2_msgs/msg/TFMessage (the same fields), and bag_topics must say so, or replay's type
        check sets /tf aside and loses the mount and the TF odometry."""
        fb = _foreign_bags()
        from uge_mpc_ros.ros.bag import bag_topics

        spec = fb.Spec(fmt="ros1", tf_type="tf/msg/tfMessage", duration=0.5)
        topics = bag_topics(fb.write_bag(fb.bag_path(tmp_path, spec), spec))
        assert topics["/tf_static"][0] == "tf2_msgs/msg/TFMessage"
        assert topics["/scan"] == ("sensor_msgs/msg/LaserScan", 6)

    def test_a_sim_time_goal_is_timed_on_the_stamps_clock(self, tmp_path):
        """b5b_replay_goal_log_clock: stamps from a simulator's clock (12 s), log times from the
        wall clock (1.7e9 s): the /goal_pose sent at the start is due at the first scan's stamp
        (its log time less the scans' delay), not 1.7e9 s later."""
        fb = _foreign_bags()
        from uge_mpc_ros.ros.replay import load_bag

        spec = fb.Spec(fmt="mcap", stamp_origin_ns=12_000_000_000, duration=1.0)
        data = load_bag(fb.write_bag(fb.bag_path(tmp_path, spec), spec))
        assert data.scans[0][0] == 12_000_000_000
        assert len(data.goals) == 1 and abs(data.goals[0][0] - 12_000_000_000) <= 5_000_000

    def test_the_monitor_off_note_is_the_note_for_safety_time_zero(self):
        """b5b_params_safety_off_strict: safety_time 0 is the monitor switched off: that note,
        not the one comparing the watchdog with a (zero) collision-check horizon."""
        from uge_mpc_ros.ros.params import safety_notes

        notes = safety_notes({"safety_time": 0.0, "watchdog_timeout": 0.3})
        assert notes == ["collision monitor is OFF (safety_time 0): commands are not checked against the map"]

    def test_a_command_limited_after_a_watchdog_zero_keeps_the_steering_rate(self):
        """b5b_node_limited_from_steer_unlimited: after the watchdog's zero (steering 0.1 held), a
        cycle's command asking 0.9 rad gets 0.1 + 3 rad/s x 0.1 s = 0.4 rad, and one asking -0.6
        gets 0.1 - 0.3 = -0.2: the steering rate limit applies from what was sent."""
        from uge_mpc_ros.dynamics import VehicleConfig
        from uge_mpc_ros.ros.controller_node import limited_from

        zero = np.array([0.0, 0.1])
        got = limited_from(zero, np.array([0.2, 0.9]), VehicleConfig(), 0.1)
        assert got.tolist() == pytest.approx([0.2, 0.4])
        got = limited_from(zero, np.array([0.0, -0.6]), VehicleConfig(), 0.1)
        assert got.tolist() == pytest.approx([0.0, -0.2])

    def test_replay_starts_each_cycle_from_the_command_the_node_had_in_effect(self, monkeypatch):
        """b5b_replay_prev_delta_from_speed: the node's cycle records say which command its stage
        limited from (prev_v, prev_delta); replay must start each cycle's command stage from
        exactly that pair (speed and steering each from its own key), whatever it computed itself."""
        from pathlib import Path

        from uge_mpc_ros.navigator import Navigator
        from uge_mpc_ros.ros.replay import load_bag, replay_bag

        bag = Path(__file__).resolve().parents[1] / "bags" / "mpc_4_uge"
        records = load_bag(bag).cycles[:40]
        assert all("prev_v" in r for r in records)
        assert any(abs(r["prev_delta"]) > 1e-3 and r["prev_delta"] != r["prev_v"] for r in records)
        seen = []
        real = Navigator.cycle

        def cycle(nav, now_ns):
            seen.append(nav.stage.previous.copy())
            return real(nav, now_ns)

        monkeypatch.setattr(Navigator, "cycle", cycle)
        replay_bag(bag, max_cycles=len(records))
        np.testing.assert_array_equal(np.array(seen), [[r["prev_v"], r["prev_delta"]] for r in records])
