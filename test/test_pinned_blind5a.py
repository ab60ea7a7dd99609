"""Regression tests for the survivors of the fifth blind mutation round, half a (the numerical
core: tools/mutants_blind5a.py, docs/results/mutation_blind5a.json). Each test asserts a value
worked out by hand or a property the code must have, and fails on the named mutant."""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig

START = np.zeros(3)


class TestCoreSvmpcStepSize:
    """b5a_svmpc_step_size_ignored: with one particle the kernel is [[1]] and there is no repulsion,
    so the SVGD step is z + eps (zbar_w - z): the particle moves the fraction eps of the way to
    the MPPI mean of its samples. With the same seed (the same samples) and no clipping (ideal
    actuator, speeds well inside the range), eps = 0.5 lands exactly half-way between the warm
    start and the eps = 1 result."""

    def _particle(self, open_costmap, step_size: float) -> tuple[np.ndarray, np.ndarray]:
        ctrl = make_controller("svmpc", VehicleConfig(actuator_limits=False), seed=3, horizon=20, hold_steps=1,
                               num_particles=1, samples_per_particle=32, step_size=step_size)
        ctrl.reset(np.tile([2.0, 0.0], (20, 1)))
        before = ctrl.particles[0].copy()
        ctrl.optimise(START, open_costmap, np.array([6.0, 2.0]))
        return before, ctrl.particles[0].copy()

    def test_half_a_step_moves_half_way_to_the_weighted_mean(self, open_costmap):
        start, full = self._particle(open_costmap, 1.0)
        start_half, half = self._particle(open_costmap, 0.5)
        np.testing.assert_array_equal(start, start_half)
        assert np.abs(full - start).max() > 0.05  # the full step does move the particle
        np.testing.assert_allclose(half, 0.5 * (start + full), rtol=0, atol=1e-12)


class TestCoreEuclideanAblation:
    """b5a_uge_euclidean_heading: the euclidean ablation measures the distance of the mean
    *positions*; a candidate on the other particle's positions with another heading is at
    distance 0 from it, whatever the heading (radians are not metres)."""

    def test_the_heading_does_not_count(self):
        from uge_mpc_ros.controllers.uge import _other_particles, euclidean_score

        means = np.array([[[0.0, 0.0, 0.0]], [[3.0, 4.0, 0.0]]])  # (N=2, T+1=1, 3)
        # particle 1's candidates: on particle 0's position turned by 3 rad, and 0.5 m from it
        c_means = np.array([[[[0.0, 0.0, 3.0]], [[0.5, 0.0, 0.0]]]])  # (N-1=1, M=2, T+1=1, 3)
        scores = euclidean_score(c_means, means, _other_particles(2))
        assert scores[0].tolist() == pytest.approx([0.0, 0.5], abs=1e-12)
        assert int(np.argmax(scores[0])) == 1


class TestCoreMppiUpdateWithoutNominal:
    """b5a_mppi_update_nominal_unconditional: ``nominal_cost`` only matters with include_nominal;
    without it the update averages the rolled samples alone (UGE-MPC with include_nominal=False
    passes its best particle's cost, which must then be ignored)."""

    def test_a_known_nominal_cost_is_ignored_without_include_nominal(self, open_costmap):
        from uge_mpc_ros.controllers.base import mppi_update, softmax_weights

        ctrl = make_controller("mppi", VehicleConfig(), seed=1, horizon=20, include_nominal=False)
        ctrl.set_command_in_effect(np.array([1.0, 0.0]))
        mean = np.tile([1.0, 0.0], (20, 1))
        noise = np.random.default_rng(7).normal(0.0, [0.5, 0.2], (8, 20, 2))
        out = mppi_update(ctrl, START, mean, open_costmap, np.array([6.0, 0.0]), 8, noise=noise.copy(),
                          nominal_cost=-1e6)  # a nominal that would take all the weight if it counted
        assert out["costs"].shape == (8,)
        np.testing.assert_array_equal(out["costs"], out["rolled_costs"])
        samples = ctrl.feasible(mean + noise)
        weights = softmax_weights(out["rolled_costs"], ctrl.config.temperature)
        np.testing.assert_allclose(out["mean"], np.tensordot(weights, samples, axes=1), rtol=0, atol=1e-12)


class TestCoreBenchLambdaU:
    """b5a_bench_mpc_lambda_u_dropped: --lambda-u reaches the trial's navigator and the controller
    it runs, not only the spec and the meta."""

    def test_the_trial_runs_with_the_configured_lambda_u(self):
        from uge_mpc_ros.bench import mpc

        config = mpc.MpcBenchConfig(worlds=("mpc_1",), methods=("mppi",), runs=1, budget=64, lambda_u=10.0)
        navigator, _, _ = mpc.trial_setup(mpc.specs(config)[0])
        assert navigator.settings.cost.lambda_u == 10.0
        assert navigator.controller.cost_config.lambda_u == 10.0


class TestCoreLoopCount:
    """b5a_loops_last_pair: four segments, the last one crossing the second at (1, 1) (t = u = 1/2):
    one crossing, found only if segment n-3 is tested against segment n-1."""

    def test_a_crossing_of_the_last_segment_with_the_third_to_last_counts(self):
        from uge_mpc_ros.path_metrics import loop_count

        path = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 1.0], [2.0, 1.0]])
        assert loop_count(path, min_spacing=0.0) == 1
        assert loop_count(path[::-1], min_spacing=0.0) == 1  # the same crossing driven the other way


class TestCoreRasterCorner:
    """b5a_raster_half_cell: a cell is occupied when an obstacle comes within half a cell *diagonal*
    of its centre. A 5 mm disc on a cell corner is 0.0657 m from the four centres around it
    (res 0.1: half diagonal 0.0707, half a cell 0.05): all four cells are marked, none is lost."""

    def test_a_small_disc_on_a_cell_corner_marks_the_four_cells_around_it(self):
        from uge_mpc_ros.costmap import rasterize

        occupied, origin = rasterize((0.0, 0.0, 2.0, 2.0), np.array([[0.5, 0.5, 0.005]]), [], 0.1, margin=0.0)
        assert origin.tolist() == [0.0, 0.0]
        marked = np.argwhere(occupied)  # (row, col); no margin, so no cell lies outside the bounds
        assert sorted(map(tuple, marked.tolist())) == [(4, 4), (4, 5), (5, 4), (5, 5)]


class TestCoreMinTurnRadius:
    """b5a_dyn_min_turn_radius_sin: the rear axle at full lock runs on a circle of radius
    L / tan(max_steer) (yaw rate v tan(delta) / L): a half turn of the bicycle model moves it
    sideways by the diameter. (The suite caught this mutant only through the byte-for-byte
    rebuild of the committed generated worlds, a change detector; this is the semantic pin.)"""

    def test_the_radius_is_that_of_the_bicycle_at_full_lock(self):
        from uge_mpc_ros.dynamics import BicycleModel

        vehicle = VehicleConfig()
        model = BicycleModel(vehicle, 1e-4)
        yaw_rate = 0.5 * np.tan(vehicle.max_steer) / vehicle.wheelbase
        steps = int(round(np.pi / yaw_rate / 1e-4))
        states = model.rollout_numpy(START, np.tile([0.5, vehicle.max_steer], (1, steps, 1)))
        assert abs(states[0, -1, 2] - np.pi) < 1e-3  # a half turn
        diameter = states[0, -1, 1]
        assert vehicle.min_turn_radius == pytest.approx(diameter / 2, rel=1e-3)
        assert vehicle.min_turn_radius == pytest.approx(0.5 / np.tan(np.radians(30.0)), rel=1e-12)


class TestCoreMogRangeCover:
    """b5a_mog_grid_floor: the default 16 components are the warm start and 15 constant controls on
    a grid of 2 speeds (v_max / 2, v_max) x 8 steering angles from full left to full right (16
    points, one dropped by the even spread: index 7 of round(linspace(0, 15, 15))). Every initial
    component differs: two equal ones would get equal updates in expectation."""

    def test_sixteen_components_are_fifteen_distinct_grid_points(self):
        from uge_mpc_ros.controllers.mog_mppi import cover_range

        vehicle = VehicleConfig(actuator_limits=False)
        ctrl = make_controller("mog_mppi", vehicle, horizon=5)
        out = cover_range(ctrl, np.tile([1.0, 0.05], (5, 1)), 16)
        firsts = out[1:, 0]
        assert len({tuple(p) for p in firsts.tolist()}) == 15
        steers = np.linspace(-vehicle.max_steer, vehicle.max_steer, 8)
        grid = [(v, s) for v in (2.0, 4.0) for s in steers]
        expected = [grid[k] for k in range(16) if k != 7]
        np.testing.assert_allclose(firsts, expected, rtol=0, atol=1e-12)


class TestCoreRefineWarmStartCheapest:
    """b5a_uge_refine_both_always: refine=best_and_nominal splits the MPPI samples only when an
    explored particle is the cheapest; with the warm start cheapest it is Alg. 2's one update of
    all L samples, so the plan is bit-identical to refine=best. At the default temperature (1e-3)
    the softmax keeps only the best sample and a split update can give the same bits by chance;
    at temperature 100 the weighted mean mixes many samples and a split is visible."""

    def test_the_option_changes_nothing_when_the_warm_start_is_cheapest(self, open_costmap):
        from uge_mpc_ros.controllers import UgeConfig, UgeMpc
        from uge_mpc_ros.cost import CostConfig

        plans = {}
        for refine in ("best", "best_and_nominal"):
            ctrl = UgeMpc(UgeConfig(seed=3, refine=refine, temperature=100.0), VehicleConfig(), CostConfig())
            ctrl.reset(ctrl.feasible(np.tile([2.0, 0.0], (ctrl.config.horizon, 1))))
            plans[refine] = ctrl.optimise(START, open_costmap, np.array([6.0, 0.0]))
        assert plans["best"].info["best_particle"] == 0
        np.testing.assert_array_equal(plans["best"].controls, plans["best_and_nominal"].controls)
