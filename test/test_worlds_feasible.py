"""Every shipped world is fair: the truck can reach every goal, with room to spare."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.world import World, resolve_world_path
from uge_mpc_ros.world_check import shortest_feasible_path

VEHICLE = VehicleConfig()  # 0.8 x 0.5 m footprint, min turning radius 0.866 m
TO_REACH = 16.0  # 4 s horizon at 4 m/s
TO_MARGIN = 0.1  # the optimiser sees an inflated costmap: leave it some room
MPC_MARGIN = 0.3
MPC_REACH = 60.0 * 1.0  # 60 s at a cautious 1 m/s


def _check(world: World, goal: int, margin: float, max_length: float) -> float:
    path = shortest_feasible_path(world, VEHICLE, goal, margin=margin, max_length=max_length)
    assert path is not None, f"{world.name}: no path to goal {goal} {world.goals[goal]}"
    assert path.length <= max_length
    assert path.min_clearance >= margin - 1e-9
    assert not world.footprint_collides(path.states, VEHICLE).any()
    assert world.goal_reached(path.states[-1, :2], goal)
    np.testing.assert_array_equal(path.states[0], world.start)
    steps = np.diff(path.states, axis=0)
    assert np.all(np.hypot(steps[:, 0], steps[:, 1]) < 0.11)  # dense, forward samples
    turn = np.abs(np.diff(path.states[:, 2])) / np.hypot(steps[:, 0], steps[:, 1])
    assert np.all(turn <= 1.001 / VEHICLE.min_turn_radius)  # chord, not arc: +0.06 %
    return path.length


@pytest.mark.parametrize("name", ["to_open", "to_cluttered"])
def test_to_goals_reachable_within_the_horizon(name: str) -> None:
    world = World.load(resolve_world_path(name))
    for goal in range(len(world.goals)):
        length = _check(world, goal, TO_MARGIN, TO_REACH)
        straight = math.dist(world.start[:2], world.goals[goal]) - world.goal_radius
        assert length >= straight - 1e-9


@pytest.mark.parametrize("name", [f"mpc_{i}" for i in range(1, 6)])
def test_mpc_goal_reachable_with_clearance(name: str) -> None:
    _check(World.load(resolve_world_path(name)), 0, MPC_MARGIN, MPC_REACH)


def test_open_world_lengths_are_near_the_dubins_optimum() -> None:
    world = World.load(resolve_world_path("to_open"))
    ahead = shortest_feasible_path(world, VEHICLE, 0)
    assert ahead is not None and 5.75 <= ahead.length <= 5.9  # straight ahead, 5.75 m to the rim
    behind = shortest_feasible_path(world, VEHICLE, 3)
    # (-6, 0) behind: a half-turn at R = 0.866 (2.72 m) then ~ 6 m back: about 8.7 m
    assert behind is not None and 8.3 <= behind.length <= 9.5


def test_enclosed_goal_has_no_path() -> None:
    world = World.from_dict(
        {
            "name": "boxed",
            "bounds": [0, 0, 10, 10],
            "start": [1, 5, 0],
            "goals": [[7, 5]],
            "obstacles": {  # a closed box of four walls round the goal
                "polygons": [
                    [[5, 3], [9, 3], [9, 3.5], [5, 3.5]],
                    [[5, 6.5], [9, 6.5], [9, 7], [5, 7]],
                    [[5, 3], [5.5, 3], [5.5, 7], [5, 7]],
                    [[8.5, 3], [9, 3], [9, 7], [8.5, 7]],
                ]
            },
        }
    )
    assert shortest_feasible_path(world, VEHICLE, 0) is None


def test_point_goal_and_too_short_budget() -> None:
    world = World.load(resolve_world_path("to_open"))
    assert shortest_feasible_path(world, VEHICLE, np.array([3.0, 0.0])) is not None
    assert shortest_feasible_path(world, VEHICLE, 3, max_length=6.0) is None
