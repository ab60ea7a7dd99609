"""``recovery_steer``: the escape as the reverse leg of a K-turn (recovery.py).

Backing straight out of a pocket whose way on needs a turn the truck cannot make forward returns
it to the same pose facing the same wall. With the option the escape also tries both full locks
and takes the free way back after which the nose (one turning radius ahead) is nearest the goal
by the cost's measure; straight back wins ties, and a blocked arc is never taken.
"""

import math

import numpy as np
import pytest

from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.navigator import Navigator, NavigatorConfig, NavigatorSettings
from uge_mpc_ros.recovery import Recovery, RecoveryConfig, ahead, escape_commands, reversing_vehicle

VEHICLE = VehicleConfig()  # forward-only, wheelbase 0.5 m, max_steer 0.5236 rad: turning radius 0.866 m
NS = 1_000_000_000
NORTH = np.array([0.0, 0.0, math.pi / 2])
STEER = RecoveryConfig(reverse=True, speed=0.5, reverse_s=2.0, steer=True)


def window(occupied=None) -> Costmap:
    """A 16 x 16 m map centred on the origin (outside free), empty or with ``occupied(x, y)``."""
    res = 0.05
    c = -8.0 + res * (np.arange(320) + 0.5)
    x, y = np.meshgrid(c, c)
    occ = np.zeros_like(x, bool) if occupied is None else occupied(x, y)
    return Costmap(occ, res, (-8.0, -8.0), CircleFootprint.covering(VEHICLE), outside_cost=0.0)


def toward(goal) -> callable:
    goal = np.asarray(goal, float)
    reach = VEHICLE.wheelbase / math.tan(VEHICLE.max_steer)
    return lambda ends: np.hypot(*(ahead(ends, reach)[:, :2] - goal).T)


def escape(config: RecoveryConfig, costmap: Costmap, rank) -> np.ndarray:
    action = Recovery().held(2 * NS, 1.5, "held", config, VEHICLE, 0.05, NORTH, costmap, rank)
    assert action is not None and action.kind == "reverse"
    return action.command


def end_of(command: np.ndarray, seconds: float = 2.0) -> np.ndarray:
    model = BicycleModel(reversing_vehicle(VEHICLE, 0.5), 0.05)
    return model.rollout(NORTH, np.broadcast_to(command, (1, round(seconds / 0.05), 2)))[0, -1]


def test_the_ways_back_are_straight_then_both_locks_only_with_steer():
    assert [c.tolist() for c in escape_commands(STEER, VEHICLE)] == [
        [-0.5, 0.0], [-0.5, VEHICLE.max_steer], [-0.5, -VEHICLE.max_steer]]
    plain = RecoveryConfig(reverse=True, speed=0.5)
    assert [c.tolist() for c in escape_commands(plain, VEHICLE)] == [[-0.5, 0.0]]
    assert [c.tolist() for c in escape_commands(RecoveryConfig(steer=True), VEHICLE)] == [[0.0, 0.0]]  # may not reverse


def test_facing_north_with_the_goal_east_it_backs_up_on_left_lock_and_ends_facing_east():
    """Reversing with the wheels turned left swings the nose right (clockwise): 1 m of arc on
    the 0.866 m radius turns the heading by 1.15 rad, from north to 0.42 rad (east-north-east)."""
    command = escape(STEER, window(), toward((6.0, 0.0)))
    assert command.tolist() == [-0.5, VEHICLE.max_steer]
    end = end_of(command)
    assert end[2] == pytest.approx(math.pi / 2 - 1.0 / 0.866, abs=0.02)
    assert escape(STEER, window(), toward((-6.0, 0.0))).tolist() == [-0.5, -VEHICLE.max_steer]  # goal west


def test_without_steer_or_when_straight_back_faces_the_goal_best_it_backs_straight():
    assert escape(RecoveryConfig(reverse=True, speed=0.5, reverse_s=2.0), window(), toward((6.0, 0.0))).tolist() \
        == [-0.5, 0.0]
    assert escape(STEER, window(), toward((0.0, 6.0))).tolist() == [-0.5, 0.0]  # the goal ahead: straight
    assert escape(STEER, window(), None).tolist() == [-0.5, 0.0]  # no rank: straight
    assert escape(STEER, window(), lambda ends: np.zeros(len(ends))).tolist() == [-0.5, 0.0]  # a tie


def test_a_blocked_arc_is_not_taken_and_the_escape_runs_on_its_own_way_back():
    """A post of 0.3 m radius at (-0.95, -1.0), where the left-lock arc's rear ends (at
    (-0.5, -0.8), heading 0.42 rad): that arc is not free, straight back (ending at (0, -1)
    facing north) is, so with the goal east the escape backs straight; once under way it keeps
    its command (the way it checked), whatever the later poses."""
    post = window(lambda x, y: np.hypot(x + 0.95, y + 1.0) < 0.3)
    recovery = Recovery()
    action = recovery.held(2 * NS, 1.5, "held", STEER, VEHICLE, 0.05, NORTH, post, toward((6.0, 0.0)))
    assert action.kind == "reverse" and action.command.tolist() == [-0.5, 0.0]
    steered = Recovery()
    first = steered.held(2 * NS, 1.5, "held", STEER, VEHICLE, 0.05, NORTH, window(), toward((6.0, 0.0)))
    later = steered.held(int(2.5 * NS), 0.0, "", STEER, VEHICLE, 0.05, end_of(first.command, 0.5), window(),
                         toward((-6.0, 0.0)))
    assert later.kind == "reverse" and later.command.tolist() == first.command.tolist()
    assert "steering left" in first.note


def test_the_navigators_rank_follows_the_cost_measure():
    """Two ends: A faces the goal straight across a wall, B faces the way round the wall's end.
    With the straight-line cost A ranks first; with the geodesic cost-to-go, B."""
    wall = window(lambda x, y: (np.abs(x - 2.0) < 0.1) & (y < 3.0))
    goal = np.array([4.0, 0.0])
    a, b = np.array([0.0, 0.0, 0.0]), np.array([0.5, 1.5, 1.2])

    def rank(goal_distance: str) -> np.ndarray:
        from uge_mpc_ros.cost import CostConfig

        settings = NavigatorSettings(navigator=NavigatorConfig(recovery_reverse=True, recovery_steer=True),
                                     cost=CostConfig(goal_distance=goal_distance))
        nav = Navigator(settings)
        nav.set_goal(goal)
        return nav._escape_rank(np.array([0.0, -1.0, 0.0]), wall)(np.stack([a, b]))

    straight, geodesic = rank("euclidean"), rank("geodesic")
    assert straight[0] < straight[1] and geodesic[1] < geodesic[0]
    assert Navigator(NavigatorSettings())._escape_rank(np.zeros(3), wall) is None  # the option off
