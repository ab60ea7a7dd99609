"""Regression tests for the sixth blind mutation round (tools/mutants_blind6.py,
docs/results/mutation_blind6.json): the numerical core and the navigator path.

The first two classes pin the two survivors of the run (the list was committed before test/ was
read; the run stopped at 15:10 UTC with 25 of 30 mutants run). The other classes pin the five
mutants the run did not reach; they were written, and checked against their mutants, before
those mutants met the suite, so the blind figure for them is measured with
``--ignore test/test_pinned_blind6.py``. Each test asserts a value worked out by hand or a
property the code must have, and fails on the named mutant.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.cost import CostConfig, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.navigator import DRIVING, STUCK, Navigator, NavigatorSettings, with_method
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.progress import ProgressChecker, ProgressConfig
from uge_mpc_ros.sim.closed_loop import SimConfig, navigator_settings

MS = 1_000_000


def _costmap(occupied: np.ndarray, inflation: InflationConfig = InflationConfig()) -> Costmap:
    return Costmap(occupied, 0.1, (0.0, 0.0), CircleFootprint.covering(VehicleConfig()), inflation, outside_cost=0.0)


# -- survivors ---------------------------------------------------------------------------------------
class TestCoreCostUnlatchedTerms:
    """b6_cost_kept_terms_overwritten: the smoothness and braking terms keep their values after a
    collision; with both on and a colliding row in the batch the second must add to the first,
    not replace it. Every term is its weight times a weight-free array and the rules do not
    depend on the weights, so J is linear in (lambda_u, lambda_brake)."""

    def test_smoothness_and_braking_add_up_in_a_colliding_batch(self):
        occupied = np.zeros((60, 100), bool)
        occupied[:, 60:] = True  # a wall from x = 6 m
        costmap = _costmap(occupied)
        t = 20
        states = np.zeros((2, t + 1, 3))
        states[0, :, 0] = np.linspace(1.0, 8.0, t + 1)  # row 0 drives into the wall
        states[1, :, 0] = np.linspace(1.0, 2.0, t + 1)  # row 1 stays clear
        states[:, :, 1] = 3.0
        controls = np.zeros((2, t, 2))
        controls[:, :, 0] = 1.0 + 0.5 * (np.arange(t) % 2)  # alternating speed: smoothness > 0
        goal = np.array([3.0, 0.5])  # off both rows: row 0 collides before any goal

        def total(lambda_u: float, lambda_brake: float) -> np.ndarray:
            config = CostConfig(lambda_u=lambda_u, lambda_brake=lambda_brake)
            return trajectory_cost(states, controls, costmap, goal, config, braking_decel=4.0).total

        none, smooth, brake, both = total(0.0, 0.0), total(2.0, 0.0), total(0.0, 3.0), total(2.0, 3.0)
        assert trajectory_cost(states, controls, costmap, goal, CostConfig()).collided.tolist() == [True, False]
        # on the colliding row, changes 0.5 m/s up or down at each of the counted steps
        assert smooth[0] - none[0] > 2.0 * 0.25
        np.testing.assert_allclose(both - none, (smooth - none) + (brake - none), rtol=1e-12)


class TestNavigatorProgressNanFirst:
    """b6_progress_nan_distance: a NaN distance "tells nothing", also as the very first one: it
    must not become the baseline (every later comparison with NaN is false, so the window would
    never restart and no_progress would follow while the truck closes in)."""

    def test_a_nan_before_any_baseline_is_ignored(self):
        checker = ProgressChecker(ProgressConfig(required_distance=0.5, time_allowance=1.0))
        assert checker.update(0, math.nan) is False
        assert checker.update(1500 * MS, 5.0) is False  # the first finite distance is the baseline
        assert checker.update(2000 * MS, 4.0) is False and checker.events == 0


# -- the mutants the run did not reach ----------------------------------------------------------------
class TestCoreSimulatorMonitor:
    """b6_sim_safety_time_not_passed: the navigator the simulator runs has the asked monitor."""

    def test_safety_time_reaches_the_navigator(self):
        assert navigator_settings("mppi", {}, config=SimConfig(safety_time=0.3)).navigator.safety_time == 0.3
        assert navigator_settings("mppi", {}).navigator.safety_time == 0.0


def _mppi_navigator() -> Navigator:
    return Navigator(with_method(NavigatorSettings(), "mppi"))


class TestNavigatorHoldClock:
    """b6_nav_hold_clock_reset_when_stuck: the hold clock counts cycles driving to the goal or
    stuck below the hold speed; a 'stuck' cycle must not restart it."""

    def test_the_hold_clock_runs_on_while_stuck(self):
        nav = _mppi_navigator()
        nav._track_standstill(1000 * MS, DRIVING, np.zeros(2), False)
        nav._track_standstill(1100 * MS, STUCK, np.zeros(2), False)
        nav._track_standstill(1200 * MS, DRIVING, np.zeros(2), False)
        assert nav._still_since_ns == 1000 * MS
        nav._track_standstill(1300 * MS, DRIVING, np.array([0.5, 0.0]), False)  # moving: the clock stops
        assert nav._still_since_ns is None


class TestNavigatorRetuneModelDt:
    """b6_nav_retune_warm_start_other_dt: a warm start is per model step; after a retune of model_dt
    the new controller starts from standing still, not from the old sequence."""

    def test_a_retune_of_model_dt_drops_the_warm_start(self):
        nav = _mppi_navigator()
        nav.controller.reset(np.tile([1.0, 0.1], (nav.controller.config.horizon, 1)))
        assert np.abs(nav.controller.nominal).max() > 0
        nav.reconfigure(replace(nav.settings, controller=make_config("mppi", dt=0.025)))
        nav.cycle(0)  # applies the settings (no odometry yet: waiting, nothing planned)
        assert nav.controller.config.dt == 0.025
        np.testing.assert_array_equal(nav.controller.nominal, 0.0)


class TestNavigatorDeskewSegments:
    """b6_gate_deskew_segment_first_beam: each beam segment of a sweep is fused from the pose at
    its middle beam's time. Odometry at 2 m/s along x every 10 ms, a 100-beam sweep of 1 ms per
    beam stamped at 50 ms: the pose of segment s is x = 2 (0.05 + 0.001 i_mid(s))."""

    def test_segments_take_the_pose_at_their_middle_beam(self):
        gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), [], lambda: None)
        v = 2.0
        for k in range(21):
            gate.on_odom(k * 10 * MS, np.array([v * k * 0.01, 0.0, 0.0]))
        n, ti = 100, 0.001
        gate.on_scan(50 * MS, Scan(np.full(n, 3.0), -math.pi, 2 * math.pi / n, 0.1, 10.0, time_increment=ti))
        admitted = list(gate.take_scans(200 * MS))
        assert len(admitted) == 1
        poses = admitted[0][2]
        assert poses.ndim == 2 and len(poses) > 1
        mids = [idx[len(idx) // 2] for idx in np.array_split(np.arange(n), len(poses))]
        np.testing.assert_allclose(poses[:, 0], [v * (0.05 + i * ti) for i in mids], atol=1e-9)


class TestNavigatorLocalMapInflation:
    """b6_lm_inflation_not_passed: local_map.inflation shapes the rolling map's costmap. A return
    1 m ahead of the sensor; a footprint circle 0.6 m from it (clearance about 0.3 m after its
    radius of 0.28 m) costs 0 with an inflation radius of 0.05 m, > 0 with the default 0.6 m."""

    @pytest.mark.parametrize("radius, costs", [(0.05, False), (0.6, True)])
    def test_the_configured_inflation_radius_is_used(self, radius, costs):
        cfg = LocalMapConfig(size=10.0, inflation=InflationConfig(inflation_radius=radius))
        rolling = RollingCostmap(cfg)
        rolling.update(np.zeros(3), np.array([1.0]), 0.0, 0.1, 0.1, 10.0)
        costmap = rolling.costmap()
        cell = costmap._padded[1:-1, 1:-1]
        row, col = costmap.cell_of(np.array([0.4]), np.array([0.05]))  # 0.6 m behind the return
        value = float(costmap._padded[row[0], col[0]])
        assert cell.max() == 1.0 and (value > 0.0) == costs
