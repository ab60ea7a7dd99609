"""Controller.set_progress_boost: the navigator's reaction to no progress, as controller state
that changes only when the boost does and is restored exactly when progress resumes."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.controllers import METHODS, make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig

COST = CostConfig(goal_radius=0.3)


@pytest.mark.parametrize("method", METHODS)
def test_the_boost_scales_the_noise_and_progress_restores_noise_and_cost_exactly(method):
    c = make_controller(method, VehicleConfig(), COST, noise_std=(0.7, math.radians(9.0)))
    noise, cost = c.noise_std.copy(), c.cost_config
    c.set_progress_boost(2.5)
    np.testing.assert_array_equal(c.noise_std, noise * 2.5)
    assert c.cost_config is cost
    c.set_progress_boost(2.5, geodesic=True)  # switch_to_geodesic on top
    np.testing.assert_array_equal(c.noise_std, noise * 2.5)
    assert c.cost_config == replace(cost, goal_distance="geodesic")
    c.set_progress_boost(1.0, geodesic=True)  # progress again; the geodesic cost stays for the goal
    np.testing.assert_array_equal(c.noise_std, noise)
    c.set_progress_boost(1.0, geodesic=False)  # a new goal
    np.testing.assert_array_equal(c.noise_std, noise)
    assert c.cost_config is cost


def test_the_boost_does_not_compound_and_a_repeat_changes_nothing():
    c = make_controller("mppi", VehicleConfig(), COST)
    noise = c.noise_std.copy()
    unboosted = c.noise_std
    c.set_progress_boost()  # off while off: the very same state
    assert c.noise_std is unboosted
    c.set_progress_boost(3.0)
    boosted, cost = c.noise_std, c.cost_config
    for _ in range(3):  # every cycle of a stall calls it again
        c.set_progress_boost(3.0)
    assert c.noise_std is boosted and c.cost_config is cost
    np.testing.assert_array_equal(c.noise_std, noise * 3.0)  # x3 once, not x27
    c.set_progress_boost(2.0)  # a retuned explore_gain during the stall: from the original noise
    np.testing.assert_array_equal(c.noise_std, noise * 2.0)


def test_the_boosted_noise_is_what_the_sampler_draws():
    """Same seed: the boosted controller's perturbations are the unboosted ones x gain."""
    a = make_controller("mppi", VehicleConfig(), COST, seed=3)
    b = make_controller("mppi", VehicleConfig(), COST, seed=3)
    b.set_progress_boost(2.0)
    np.testing.assert_allclose(b.noise((4,)), 2.0 * a.noise((4,)), rtol=1e-12)


def test_a_geodesic_boost_reaches_the_cost():
    """The boosted cost config is the one evaluate() uses (the geodesic cost-to-go goes round the wall)."""
    vehicle = VehicleConfig()
    grid = np.zeros((60, 60), bool)
    grid[10:50, 45] = True  # a wall at x = 1.5 m, y -2..2 m, between the start and the goal
    costmap = Costmap(grid, 0.1, (-3.0, -3.0), CircleFootprint.covering(vehicle), outside_cost=0.0)
    c = make_controller("mppi", vehicle, COST)
    states = np.zeros((1, c.config.horizon + 1, 3))
    controls = np.zeros((1, c.config.horizon, 2))
    goal = np.array([2.5, 0.0])
    straight = float(c.evaluate(states, controls, costmap, goal).total[0])
    c.set_progress_boost(1.0, geodesic=True)
    around = float(c.evaluate(states, controls, costmap, goal).total[0])
    c.set_progress_boost(1.0, geodesic=False)
    assert not c.evaluate(states, controls, costmap, goal).collided[0]
    assert around > 1.5 * straight and float(c.evaluate(states, controls, costmap, goal).total[0]) == straight


@pytest.mark.parametrize("gain", [0.0, -1.0, math.nan, math.inf])
def test_a_bad_gain_is_refused_and_nothing_changes(gain):
    c = make_controller("mppi", VehicleConfig(), COST)
    noise = c.noise_std
    with pytest.raises(ValueError, match="noise_gain"):
        c.set_progress_boost(gain)
    assert c.noise_std is noise
