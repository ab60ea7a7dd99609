"""Regression tests for the survivors of the fifth blind mutation round, half a (the numerical
core: tools/mutants_blind5a.py, docs/results/mutation_blind5a.json). Each test asserts a value
worked out by hand or a property the code must have, and fails on the named mutant."""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.cost import BrakingTerm, CostInputs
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


class TestCoreBrakingReversing:
    """b5a_cost_braking_no_sign: reversing at 2 m/s with 4 m/s^2 the truck stops 0.5 m *behind*
    the state it reaches, so the braking term is C_obs of the footprint moved back 0.5 m: a wall
    behind costs, the free space ahead does not."""

    def test_the_stop_of_a_reversing_truck_is_looked_up_behind_it(self):
        vehicle = VehicleConfig()
        occupied = np.zeros((100, 100), bool)  # 5 x 5 m at 5 cm, origin (-2.5, -2.5)
        occupied[:, 26:28] = True  # a wall at x in [-1.2, -1.1)
        costmap = Costmap(occupied, 0.05, (-2.5, -2.5), CircleFootprint.covering(vehicle), outside_cost=0.0)
        states = np.array([[[0.0, 0.0, 0.0], [-0.1, 0.0, 0.0]]])
        controls = np.array([[[-2.0, 0.0]]])
        values = BrakingTerm(1.0, decel=4.0).values(CostInputs(states, controls, costmap, np.array([5.0, 0.0])))
        behind = float(costmap.footprint_cost(np.array([-0.6, 0.0, 0.0])))
        ahead = float(costmap.footprint_cost(np.array([0.4, 0.0, 0.0])))
        assert behind > 0.1 and ahead == 0.0  # the oracle tells the two directions apart
        assert values[0].tolist() == pytest.approx([0.0, behind], abs=1e-12)
