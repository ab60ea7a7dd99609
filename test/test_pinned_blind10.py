"""Regression tests for the tenth blind mutation round (tools/mutants_blind10.py,
docs/results/mutation_blind10.json): the numerical core and the navigator path.

The list was committed (7ba9730, 01:23:50 UTC) before anything under test/ was read; this file
was written afterwards, kept outside the worktree while the round ran (so that it judged no
mutant of the run), and pins the mutants that survived the suite as it was. Each test asserts a
value worked out by hand or a property the documentation (a docstring, a comment, an error
message's promise, a parameter's description or range) states, and fails on the named mutant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros import cost_to_go as ctg
from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.cost import CostInputs, MonitorTerm
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.local_map import RollingCostmap
from uge_mpc_ros.navigator import DRIVING, Navigator, NavigatorConfig, NavigatorSettings
from uge_mpc_ros.progress import ProgressChecker, ProgressConfig
from uge_mpc_ros.recovery import RecoveryConfig

NS = 1_000_000_000
VEHICLE = VehicleConfig()  # wheelbase 0.5 m, max_decel 4 m/s^2; covering circles of 0.283 m
FOOTPRINT = CircleFootprint.covering(VEHICLE)


def _wall_x(x_wall: float, res: float = 0.05, x0: float = -2.0, cols: int = 400, rows: int = 80,
            y0: float = -2.0) -> Costmap:
    """A mapped wall filling x >= x_wall (cell centres), outside the grid free; no inflation."""
    xs = x0 + res * (np.arange(cols) + 0.5)
    return Costmap(np.tile(xs >= x_wall, (rows, 1)), res, (x0, y0), FOOTPRINT,
                   InflationConfig(inflation_radius=0.0), outside_cost=0.0)


# == numerical core ===============================================================================
def test_inflation_radius_nan_is_refused():  # b10_costmap_inflation_radius_nan
    """InflationConfig: "inflation_radius ... must be >= 0"; NaN is no number >= 0."""
    with pytest.raises(ValueError, match="inflation_radius"):
        InflationConfig(inflation_radius=math.nan)
    assert InflationConfig(inflation_radius=0.0).inflation_radius == 0.0


class TestSearchWalls:
    """cost_to_go.search_walls: with clearance c > 0 the cells whose footprint circle is within c
    of an obstacle are walls, but not those within radius + c of the goal. The wall fills
    x >= 3.0 m (5 cm cells), so a free cell centred at x is 3.0 - x from it (less half a cell
    to the occupied cell's centre: exactly 3.0 - x); r = 0.283 m, c = 0.2 m: cells with
    x > 2.517 m are close, cells with x >= 2.717 m collide."""

    C = 0.2

    def _map(self) -> Costmap:
        return _wall_x(3.0, x0=0.0, cols=100, rows=60, y0=0.0)

    def _cells(self, cm: Costmap) -> tuple[np.ndarray, np.ndarray]:
        xs = cm.origin[0] + (np.arange(cm.width) + 0.5) * cm.resolution
        ys = cm.origin[1] + (np.arange(cm.height) + 0.5) * cm.resolution
        return np.meshgrid(xs, ys)

    def test_cells_within_radius_plus_clearance_of_the_goal_stay_open(self):  # b10_ctg_near_goal_without_radius
        cm = self._map()
        goal = np.array([2.61, 1.51])  # 0.39 m from the wall: free, but close
        walls = ctg.search_walls(cm, goal, self.C)
        collision = ctg.collision_walls(cm)
        x, y = self._cells(cm)
        near_goal = np.hypot(x - goal[0], y - goal[1]) <= cm.footprint.radius + self.C
        close = (x > 2.517 + 1e-9) & ~collision
        # the band the docstring keeps open reaches beyond c of the goal
        assert (near_goal & close & (np.hypot(x - goal[0], y - goal[1]) > self.C + 0.05)).any()
        assert not (walls & near_goal & ~collision).any()
        # e.g. the cell 0.3 m north of the goal (close to the wall, within r + c of the goal)
        r, col = int(1.81 / 0.05), int(2.61 / 0.05)
        assert not walls[r, col] and not collision[r, col]
        # further along the wall the close cells are walls
        assert walls[int(0.51 / 0.05), col]



def test_monitor_margin_holds_in_the_per_start_branch_too():  # b10_cost_monitor_per_start_margin_dropped
    """MonitorTerm keeps ``margin`` of clearance beyond the monitor's test whether the rows share
    a start (one batched test) or not (one test per row): 2 m/s straight from the origin stops
    with the front ~1.75 m ahead, within 0.2 m of a wall at 1.9 m but free; charged with the
    margin in both branches. A row started at (-1.5, 0) facing away is free either way."""
    stage = CommandStage(VEHICLE, 0.1, 0.05, 0.3)
    costmap = _wall_x(1.9)
    end = stage.rule.paths(np.zeros(3), np.array([[2.0, 0.0]]))[0, -1]
    assert 0.0 < costmap.footprint_clearance(end) < 0.2
    controls = np.tile([2.0, 0.0], (2, 4, 1))
    same = np.zeros((2, 5, 3))
    differ = same.copy()
    differ[1, :] = [-1.5, 0.0, math.pi]
    goal = np.array([9.0, 0.0])
    batched = MonitorTerm(5.0, stage.rule, margin=0.2).values(CostInputs(same, controls, costmap, goal))
    per_row = MonitorTerm(5.0, stage.rule, margin=0.2).values(CostInputs(differ, controls, costmap, goal))
    np.testing.assert_array_equal(batched[:, 1], [5.0, 5.0])
    np.testing.assert_array_equal(per_row[:, 1], [5.0, 0.0])
    assert MonitorTerm(5.0, stage.rule).values(CostInputs(differ, controls, costmap, goal))[0, 1] == 0.0


def test_local_map_refuses_a_negative_range_min():  # b10_local_map_negative_range_min
    """RollingCostmap.update refuses range limits outside 0 <= range_min < range_max."""
    lm = RollingCostmap()
    ranges = np.full(8, 3.0)
    with pytest.raises(ValueError, match="range limits"):
        lm.update(np.zeros(3), ranges, -math.pi, math.pi / 4, -0.1, 10.0)
    lm.update(np.zeros(3), ranges, -math.pi, math.pi / 4, 0.0, 10.0)  # 0 is a valid range_min


# == navigator path ===============================================================================
def test_the_escape_rank_follows_the_progress_checkers_switch():  # b10_nav_escape_rank_settings_cost
    """_escape_rank: "the controller's own goal-distance term (straight line or geodesic, as the
    cost in force, progress checker's switch included)". A wall x in [1.9, 2.1], y < 3 between
    the truck and the goal (4, 0); end A faces the goal across the wall, end B the way round it.
    With the straight-line cost A ranks first; once the progress checker switched the cost to
    the geodesic cost-to-go (what _check_progress hands the controller), B."""
    res = 0.05
    c = -8.0 + res * (np.arange(320) + 0.5)
    x, y = np.meshgrid(c, c)
    wall = Costmap((np.abs(x - 2.0) < 0.1) & (y < 3.0), res, (-8.0, -8.0), FOOTPRINT, outside_cost=0.0)
    nav = Navigator(NavigatorSettings(navigator=NavigatorConfig(recovery_reverse=True, recovery_steer=True)))
    nav.set_goal(np.array([4.0, 0.0]))
    ends = np.array([[0.0, 0.0, 0.0], [0.5, 1.5, 1.2]])
    pose = np.array([0.0, -1.0, 0.0])
    straight = nav._escape_rank(pose, wall)(ends)
    assert straight[0] < straight[1]
    nav.controller.set_progress_boost(1.0, True)  # the switch_to_geodesic reaction
    assert nav.controller.cost_config.goal_distance == "geodesic"
    switched = nav._escape_rank(pose, wall)(ends)
    assert switched[1] < switched[0]


def test_the_monitor_hold_is_remembered_until_the_truck_moves_on():  # b10_nav_monitor_held_cleared_when_still
    """Navigator._monitor_held: "the collision monitor braked and the truck has not moved on
    since": a cycle standing still without the monitor braking keeps it; a published speed of
    at least the hold speed (0.2 m/s) clears it."""
    nav = Navigator()
    nav._track_standstill(1 * NS, DRIVING, np.zeros(2), True)
    assert nav._monitor_held
    nav._track_standstill(2 * NS, DRIVING, np.array([0.05, 0.0]), False)
    assert nav._monitor_held
    nav._track_standstill(3 * NS, DRIVING, np.array([0.5, 0.0]), False)
    assert not nav._monitor_held


def test_recovery_steer_must_be_a_bool():  # b10_recovery_steer_not_validated
    """RecoveryConfig: "recovery_<name> must be true or false", for steer as for reverse and on_hold."""
    with pytest.raises(ValueError, match="recovery_steer"):
        RecoveryConfig(steer=1)
    with pytest.raises(ValueError, match="recovery_steer"):
        NavigatorConfig(recovery_steer="yes")


def test_a_stop_keeps_the_geodesic_switch_until_the_goal_changes():  # b10_progress_reset_forgets_switch
    """progress.py: switch_to_geodesic holds "from the first no_progress until the goal changes";
    ProgressChecker.reset() without new_goal (a stop, a gap in the data) only restarts the window."""
    checker = ProgressChecker(ProgressConfig(switch_to_geodesic=True, time_allowance=1.0))
    checker.update(0, 5.0)
    assert checker.update(2 * NS, 5.0) and checker.use_geodesic
    checker.reset()
    assert not checker.stalled and checker.use_geodesic
    checker.reset(new_goal=True)
    assert not checker.use_geodesic
