"""Regression tests for the sixteenth blind mutation round (tools/mutants_blind16.py,
docs/results/mutation_blind16.json).

The list was committed (d9bae1b, cherry-picked as ede1771) by a helper who read nothing under
test/; the round ran on a detached copy of that commit while this file was written in the main
tree (it judged no mutant of the run). Each test asserts a property a docstring or comment
states and fails on the named mutant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros import cost_to_go as ctg
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap


class TestAdoptOffTheDiagonal:
    """b16_localmap_adopt_rows_from_x: ``RollingCostmap.adopt`` resamples the evidence of a map
    whose resolution or size changed live, "each cell given the value of ``other``'s cell under its
    centre". The earlier test had the window at the origin, where x and y origins are equal, so
    rows computed from the x origin went unseen; away from it the obstacles moved in y."""

    def test_an_obstacle_keeps_its_place_when_the_window_is_off_the_diagonal(self):
        old = RollingCostmap(LocalMapConfig(size=4.0, resolution=0.1), VehicleConfig())
        old._recentre(3.0, -1.0)  # window [1, 5) x [-3, 1)
        col = math.floor(3.25 / 0.1) - old.origin_cell[0]  # the cell [3.2, 3.3) x [-0.9, -0.8)
        row = math.floor(-0.85 / 0.1) - old.origin_cell[1]
        old.log_odds[row, col] = 3.0
        new = RollingCostmap(LocalMapConfig(size=2.0, resolution=0.05), VehicleConfig())
        new.adopt(old)
        cells = {(math.floor(y / 0.05) - new.origin_cell[1], math.floor(x / 0.05) - new.origin_cell[0])
                 for x in (3.225, 3.275) for y in (-0.875, -0.825)}  # the four 0.05 m cells inside it
        assert sorted(map(tuple, np.argwhere(new.log_odds != 0.0).tolist())) == sorted(cells)


class TestGoalOutsideTheWindowOnEverySide:
    """b16_ctg_outside_goal_seeds_one_row: a goal outside the window "seeds every free border
    cell with its straight-line distance to the goal" (cost_to_go.py). The earlier test put the
    goal east of the window only; with the top row not seeded, a goal ahead beyond the top edge
    routed the field to the corners."""

    @pytest.mark.parametrize("goal", [(2.5, 8.0), (2.5, -3.0), (-3.0, 2.5), (8.0, 2.5)])
    def test_free_space_is_the_straight_line_to_a_goal_beyond_any_edge(self, goal):
        costmap = Costmap(np.zeros((50, 50), bool), 0.1, (0.0, 0.0), CircleFootprint((0.0,), 1e-3), outside_cost=0.0)
        field = ctg.goal_field(costmap, np.array(goal))
        assert field.status == ctg.OUTSIDE and not field.fallback
        for p in [(2.5, 2.5), (2.55, 4.95), (2.55, 0.05), (0.05, 2.55), (4.95, 2.55)]:
            value = float(field.distance(np.array([[*p, 0.0]]))[0])
            assert value == pytest.approx(math.dist(p, goal), rel=0.03), p
