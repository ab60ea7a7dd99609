"""Second bring-up review: a goal sent in RViz's 'map' frame while map -> odom is corrected.

AMCL or slam_toolbox correct map -> odom all the time, and a relocalisation jumps it. The goal
was converted into odom once, when it arrived, so after a correction the truck drove to where
the goal had been in the world before it (and reported it reached there). Now the goal stays
where it was sent in its own frame: re-expressed with the latest transform at every cycle."""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.parameter import Parameter

from uge_mpc_ros.frames import quaternion_of
from uge_mpc_ros.ros import conversions as cv

pytestmark = pytest.mark.dds


def _map_odom(node, x: float, y: float, yaw: float, stamp_ns: int) -> None:
    node.tf.tree.set("map", "odom", (x, y, 0.0), tuple(quaternion_of(yaw=yaw)), stamp_ns)


def _goal(node) -> tuple[float, float]:
    return node.get_parameter("goal_x").value, node.get_parameter("goal_y").value


def test_a_map_goal_follows_a_relocalisation_of_map_to_odom(in_process_controller):
    node = in_process_controller
    _map_odom(node, 0.0, 0.0, 0.0, 1)
    node._on_goal(cv.goal_pose_msg(np.array([5.0, 2.0]), 0, "map"))
    assert _goal(node) == pytest.approx((5.0, 2.0))
    # relocalised: odom's origin is at map (1, -0.5), turned +90 deg; map (5, 2) is odom (2.5, -4)
    _map_odom(node, 1.0, -0.5, np.pi / 2, 2)
    node._on_timer()  # a cycle (no odometry yet: it waits), which re-expresses the goal first
    assert _goal(node) == pytest.approx((2.5, -4.0), abs=1e-9)
    assert np.allclose(node.navigator.goal, [2.5, -4.0])
    # a correction within goal_tolerance (0.05 m) leaves the goal alone (no parameter churn)
    _map_odom(node, 1.03, -0.5, np.pi / 2, 3)
    node._on_timer()
    assert _goal(node) == pytest.approx((2.5, -4.0), abs=1e-9)


def test_a_goal_set_another_way_is_no_longer_anchored_in_map(in_process_controller):
    node = in_process_controller
    _map_odom(node, 0.0, 0.0, 0.0, 1)
    node._on_goal(cv.goal_pose_msg(np.array([5.0, 2.0]), 0, "map"))
    assert node.set_parameters_atomically([Parameter("goal_x", value=7.0), Parameter("goal_y", value=1.0)]).successful
    _map_odom(node, 2.0, 0.0, 0.0, 2)
    node._on_timer()
    assert _goal(node) == pytest.approx((7.0, 1.0))  # the operator's goal, in odom, stays
    # a goal_pose in the odometry frame replaces a map goal: not moved either
    node._on_goal(cv.goal_pose_msg(np.array([5.0, 2.0]), 0, "map"))
    assert _goal(node) == pytest.approx((3.0, 2.0))
    node._on_goal(cv.goal_pose_msg(np.array([4.0, 4.0]), 0, "odom"))
    _map_odom(node, 0.0, 0.0, 0.0, 3)
    node._on_timer()
    assert _goal(node) == pytest.approx((4.0, 4.0))
    # a cancel (goal_enabled false) ends the anchor: re-enabling keeps the odom goal as it was
    node._on_goal(cv.goal_pose_msg(np.array([5.0, 2.0]), 0, "map"))
    assert node.set_parameters_atomically([Parameter("goal_enabled", value=False)]).successful
    _map_odom(node, 1.0, 0.0, 0.0, 4)
    node._on_timer()
    assert _goal(node) == pytest.approx((5.0, 2.0)) and node.navigator.goal is None


def test_replay_moves_a_map_goal_with_the_bags_map_to_odom_as_the_node_does(tmp_path):
    """Someone else's log (no ~/config): RViz's goal in map, map -> odom on /tf corrected later."""
    from foreign_bags import T0_NS, Spec, _Out, write_bag

    from uge_mpc_ros.ros.replay import load_bag

    out = _Out(tmp_path / "unused", "mcap")

    def map_odom(t: float, x: float) -> tuple:
        msg = out.tf("tf2_msgs/msg/TFMessage", [out.transform(int(t * 1e9), "map", "odom", (x, 0.0, 0.0),
                                                              (0.0, 0.0, 0.0, 1.0))])
        return ("/tf", "tf2_msgs/msg/TFMessage", T0_NS + int(t * 1e9), msg)

    extra = [map_odom(0.0, 2.0), map_odom(0.5, 2.01), map_odom(1.0, 3.0)]  # 1 cm: within goal_tolerance
    out.close()
    data = load_bag(write_bag(tmp_path / "log", Spec(fmt="mcap", goal_frame="map", duration=1.5, extra=extra)))
    goals = [g.tolist() for _, g in data.goals]
    assert goals == [pytest.approx([6.0, 4.5]), pytest.approx([5.0, 4.5])], goals  # the goal (8, 4.5) in map
    assert data.goals[1][0] - data.goals[0][0] == pytest.approx(1e9, abs=2e7)  # when map -> odom moved


def test_a_backward_time_jump_drops_the_dynamic_transforms_so_the_new_ones_are_taken(in_process_controller):
    """A bag played with --loop: its /tf starts again from older stamps. The tree kept the end of
    the first pass (a newer dynamic transform is never replaced by an older one), so map -> odom
    and any mount on /tf stayed frozen there; tf2_ros's buffer clears itself on such a jump."""
    from types import SimpleNamespace

    node = in_process_controller
    node.tf.tree.set("base_link", "laser", (0.3, 0.0, 0.2), (0.0, 0.0, 0.0, 1.0), static=True)
    _map_odom(node, 2.0, 0.0, 0.0, 50_000_000_000)  # the end of the first pass
    node._on_time_jump(SimpleNamespace(delta=SimpleNamespace(nanoseconds=-49_000_000_000),
                                       clock_change=SimpleNamespace(name="ROS_TIME_NO_CHANGE")))
    _map_odom(node, 5.0, 0.0, 0.0, 1_000_000_000)  # the loop starts again
    node._on_goal(cv.goal_pose_msg(np.array([8.0, 1.0]), 0, "map"))
    assert _goal(node) == pytest.approx((3.0, 1.0))  # with the new map -> odom, not (6, 1)
    assert node.tf.tree.lookup("base_link", "laser").translation[0] == pytest.approx(0.3)  # static: kept


def test_a_goal_in_a_frame_of_the_truck_is_converted_once_not_chased(in_process_controller):
    """RViz's fixed frame on base_link: "5 m ahead" is where the truck was when it was sent; a goal
    re-expressed from base_link at every cycle would run ahead of the truck for ever."""
    node = in_process_controller
    node.tf.tree.set("odom", "base_link", (1.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), 1)
    node._on_goal(cv.goal_pose_msg(np.array([5.0, 0.0]), 0, "base_link"))
    assert _goal(node) == pytest.approx((6.0, 0.0))
    node.tf.tree.set("odom", "base_link", (3.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), 2)  # the truck drove 2 m
    node._on_timer()
    assert _goal(node) == pytest.approx((6.0, 0.0))
