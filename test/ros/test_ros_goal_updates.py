"""Issue 14, item 1 in the node: a /goal_pose is applied with one set_goal call (its three
parameters atomically), and a re-published, jittered goal does not reset the controller."""

import math

import numpy as np
import pytest

from uge_mpc_ros.ros import conversions as cv


@pytest.fixture
def node(in_process_controller):
    return in_process_controller


def goal_msg(x, y, yaw=0.0):
    msg = cv.goal_pose_msg(np.array([x, y]), 0)
    msg.pose.orientation.z, msg.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return msg


def test_a_goal_pose_is_one_set_goal_and_jitter_keeps_the_controller(node, monkeypatch):
    calls, resets = [], []
    real_set, real_reset = node.navigator.set_goal, node.navigator.controller.reset
    monkeypatch.setattr(node.navigator, "set_goal", lambda *a, **k: (calls.append(a), real_set(*a, **k))[1])
    monkeypatch.setattr(node.navigator.controller, "reset", lambda *a, **k: (resets.append(1), real_reset(*a, **k))[1])
    node._on_goal(goal_msg(18.0, 18.0))
    assert len(calls) == 1 and len(resets) == 1
    assert node.navigator.goal.tolist() == [18.0, 18.0]
    assert node.values["goal_x"] == 18.0 and node.values["goal_y"] == 18.0 and node.values["goal_enabled"]
    rng = np.random.default_rng(1)
    for _ in range(20):  # re-published at +-1 cm with a little heading noise: the same goal
        node._on_goal(goal_msg(*(18.0 + rng.uniform(-0.01, 0.01, 2)), yaw=rng.uniform(-0.02, 0.02)))
    assert len(calls) == 21 and len(resets) == 1
    assert node.navigator.goal.tolist() == [18.0, 18.0] and node.navigator.goal_yaw == pytest.approx(0.0)
    assert abs(calls[-1][1]) < 0.02  # the heading is passed on
    node._on_goal(goal_msg(18.0, 18.0, yaw=math.pi / 2))  # turned round: a new goal
    assert node.navigator.goal_yaw == pytest.approx(math.pi / 2)
    node._on_goal(goal_msg(10.0, 18.0))  # moved: a new goal, the warm start kept (under way)
    assert node.navigator.goal.tolist() == [10.0, 18.0] and len(resets) == 1


def test_a_re_sent_goal_leaves_the_goal_status_as_it_was(node, monkeypatch):
    """~/goal_status compared exact floats: each jittered re-send published 'active' with the
    noisy goal, then the cycle 'reached' again (session-19 review). It follows the goal in force."""
    published = []
    monkeypatch.setattr(node, "_publish_goal_status", lambda: published.append(node.goals.status))
    node._on_goal(goal_msg(18.0, 18.0))
    assert [(s.state, s.goal) for s in published] == [("active", (18.0, 18.0))]
    assert node.goals.on_cycle("reached", [])  # the truck arrived
    rng = np.random.default_rng(2)
    for _ in range(10):
        node._on_goal(goal_msg(*(18.0 + rng.uniform(-0.01, 0.01, 2))))
    assert node.goals.status.state == "reached" and node.goals.status.goal == (18.0, 18.0)
    assert len(published) == 1
    node._on_goal(goal_msg(10.0, 18.0))  # moved beyond the tolerance: a new goal
    assert [(s.state, s.goal) for s in published[1:]] == [("active", (10.0, 18.0))]
