"""The goal in force (goal.py) on hand-made inputs: re-sent goals, the reached latch, the swept
goal test that never looks across an odometry track, and the goal check against the map."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.goal import GOAL_IN_OBSTACLE, GOAL_OK, GOAL_OUTSIDE, NEW, RETARGETED, SAME, GoalState, goal_status
from uge_mpc_ros.odometry import OdometryTracker, TrackConfig

MS = 1_000_000
TOL, YAW_TOL = 0.05, math.radians(5.0)


def test_a_goal_within_the_tolerances_is_the_same_goal_and_changes_nothing():
    g = GoalState()
    assert g.set(np.array([5.0, 0.0]), None, TOL, YAW_TOL) == NEW
    assert g.set(np.array([5.04, 0.0]), None, TOL, YAW_TOL) == SAME
    assert g.goal.tolist() == [5.0, 0.0]
    assert g.set(np.array([5.0, 0.0]), 0.0, TOL, YAW_TOL) == SAME  # the first heading is adopted ...
    assert g.yaw == 0.0
    assert g.set(np.array([5.0, 0.0]), math.radians(4.0), TOL, YAW_TOL) == SAME  # ... and compared to
    assert g.set(np.array([5.0, 0.0]), math.radians(6.0), TOL, YAW_TOL) == RETARGETED
    assert g.yaw == pytest.approx(math.radians(6.0))


def test_a_moved_goal_is_retargeted_under_way_and_new_after_arrival_or_when_cleared():
    g = GoalState()
    assert g.set(np.array([5.0, 0.0]), None, TOL, YAW_TOL) == NEW
    assert g.set(np.array([5.2, 0.0]), None, TOL, YAW_TOL) == RETARGETED  # the anchor moved with it
    assert g.set(np.array([5.24, 0.0]), None, TOL, YAW_TOL) == SAME
    g.reached = True
    assert g.set(np.array([9.0, 0.0]), None, TOL, YAW_TOL) == NEW and not g.reached
    assert g.set(None, 1.0, TOL, YAW_TOL) == NEW and g.goal is None and g.yaw is None


@pytest.mark.parametrize("goal, yaw", [([math.nan, 0.0], None), ([1.0], None), ([1.0, 2.0], math.inf)])
def test_a_bad_goal_is_refused_and_the_goal_in_force_kept(goal, yaw):
    g = GoalState()
    g.set(np.array([5.0, 0.0]), None, TOL, YAW_TOL)
    with pytest.raises(ValueError, match="goal"):
        g.set(np.array(goal), yaw, TOL, YAW_TOL)
    assert g.goal.tolist() == [5.0, 0.0]


def tracker(poses: list[tuple[int, float]]) -> OdometryTracker:
    odom = OdometryTracker(TrackConfig(gap_s=0.5, jump_margin_m=10.0))
    for stamp_ms, x in poses:
        assert odom.accept(stamp_ms * MS, np.array([x, 0.0, 0.0])).refused is None
    return odom


def test_the_goal_test_sweeps_the_poses_since_it_last_ran():
    """Passing through the goal region between two cycles counts (a fast truck)."""
    g = GoalState()
    g.set(np.array([1.0, 0.3]), None, TOL, YAW_TOL)
    odom = tracker([(0, 0.0), (100, 0.5)])
    assert not g.arrived(g.sweep(odom, 100 * MS), 0.25)
    for stamp_ms, x in [(200, 1.0), (300, 1.5)]:  # the segment 0.5 -> 1.5 passes 0.3 m from the goal
        odom.accept(stamp_ms * MS, np.array([x, 0.0, 0.0]))
    assert not g.arrived(g.sweep(odom, 300 * MS), 0.25)
    g2 = GoalState()
    g2.set(np.array([1.0, 0.2]), None, TOL, YAW_TOL)
    g2.sweep(odom, 100 * MS)  # as if the test had last run at 100 ms
    swept = g2.sweep(odom, 300 * MS)
    assert swept[:, 0].tolist() == [0.5, 1.0, 1.5] and g2.arrived(swept, 0.25)
    assert g2.arrived(np.array([[9.0, 9.0, 0.0]]), 0.25)  # latched


def test_the_sweep_never_looks_across_a_new_track():
    g = GoalState()
    g.set(np.array([1.0, 0.0]), None, TOL, YAW_TOL)
    odom = tracker([(0, 1.0), (100, 1.0)])
    g.sweep(odom, 100 * MS)
    odom.accept(800 * MS, np.array([5.0, 0.0, 0.0]))  # a gap: a new track starts at 5 m
    odom.accept(900 * MS, np.array([5.1, 0.0, 0.0]))
    swept = g.sweep(odom, 900 * MS)
    assert swept[:, 0].tolist() == [5.0, 5.1]  # not the old track's poses at the goal
    assert not g.arrived(swept, 0.25)


def test_restart_voids_the_latch_and_the_sweep():
    g = GoalState()
    g.set(np.array([1.0, 0.0]), None, TOL, YAW_TOL)
    odom = tracker([(0, 0.0), (100, 0.5), (200, 1.0)])
    assert g.arrived(g.sweep(odom, 200 * MS), 0.25)
    g.restart()
    assert not g.reached
    assert g.sweep(odom, 200 * MS)[:, 0].tolist() == [0.0, 0.5, 1.0]  # from the track's start again


def test_goal_status_against_the_map():
    grid = np.zeros((40, 40), bool)
    grid[20, 30] = True  # x 1.0..1.1, y 0.0..0.1: the window is -2..2 m at 0.1 m
    costmap = Costmap(grid, 0.1, np.array([-2.0, -2.0]), CircleFootprint.covering(VehicleConfig()))
    assert goal_status(np.array([1.05, 0.05]), costmap) == GOAL_IN_OBSTACLE
    assert goal_status(np.array([0.0, 0.0]), costmap) == GOAL_OK
    assert goal_status(np.array([2.0, 0.0]), costmap) == GOAL_OUTSIDE  # the window ends at x = 2.0
