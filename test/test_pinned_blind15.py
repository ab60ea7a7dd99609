"""Regression tests for the fifteenth blind mutation round (tools/mutants_blind15.py,
docs/results/mutation_blind15.json).

The list was committed (9f9687f) by a helper who read nothing under test/; the round ran on a
detached copy of that commit while this file was written in the main tree (it judged no mutant
of the run). Each test asserts a property a docstring or comment states and fails on the named
mutant.
"""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros.lidar import LidarConfig, simulate_scan
from uge_mpc_ros.world import World


class TestLidarNoiseOnHitsOnly:
    """b15_lidar_noise_on_misses: range noise is on true hits only (``simulate_scan``: "a noisy
    hit stays a hit"); a beam with no return stays inf. With the mutant, inf + noise clipped to
    range_max turned every miss into a hit at range_max: a wall around the truck that is not there."""

    def test_a_beam_without_a_return_stays_without_one_when_noise_is_on(self):
        world = World.from_dict({"name": "one_post", "bounds": [-50.0, -50.0, 50.0, 50.0], "start": [0.0, 0.0, 0.0],
                                 "goals": [[1.0, 1.0]], "obstacles": {"circles": [[3.0, 0.0, 0.5]], "polygons": []}})
        config = LidarConfig(noise_std=0.03)
        pose = np.zeros(3)
        clean = simulate_scan(world, pose, LidarConfig())
        noisy = simulate_scan(world, pose, config, np.random.default_rng(3))
        hits = np.isfinite(clean)
        assert 0 < hits.sum() < 40  # the post ahead; everything else is out of range
        np.testing.assert_array_equal(np.isfinite(noisy), hits)
        assert np.all(np.abs(noisy[hits] - clean[hits]) < 0.2) and not np.array_equal(noisy[hits], clean[hits])


class TestSimDelaysShorterThanThePeriod:
    """b15_sim_delays_equal_period_accepted: ``SimConfig`` needs cycle_delay + command_delay
    *shorter* than the control period (its message); delays that add up to exactly the period
    (a command arriving as the next cycle starts) are refused, just shorter ones accepted."""

    def test_delays_adding_up_to_the_period_are_refused(self):
        from uge_mpc_ros.sim.closed_loop import SimConfig

        period = SimConfig().control_period
        with pytest.raises(ValueError, match="shorter than the control period"):
            SimConfig(cycle_delay=period / 2, command_delay=period / 2)
        with pytest.raises(ValueError, match="shorter than the control period"):
            SimConfig(command_delay=period)
        assert SimConfig(cycle_delay=period / 2, command_delay=period / 2 - 0.01).command_delay == period / 2 - 0.01


class TestTableOneIterationsOverSuccesses:
    """b15_bench_to_iters_over_failures: Table I's iterations, like its times, are over the
    successful trials only (``bench.to.summarise``'s docstring): a failure spends max_iters."""

    def test_mean_iterations_leave_the_failures_out(self):
        from uge_mpc_ros.bench.to import summarise

        def trial(k, success, iterations):
            return {"world": "w", "goal": [1.0, 2.0], "method": "uge", "goal_index": 0, "success": success,
                    "iterations": iterations, "wall_s": 0.1 * (k + 1), "cpu_s": 0.1 * (k + 1)}

        trials = [trial(0, True, 4), trial(1, True, 8), trial(2, False, 100)]
        [row] = summarise(trials).values()
        assert row["n"] == 3 and row["sr"] == pytest.approx(2 / 3)
        assert row["iters"] == 6.0 and row["time"] == pytest.approx(0.15)


class TestRecoveryNanRankIsWorst:
    """b15_recovery_nan_rank_best: a way back whose end the navigator cannot rank (NaN: no
    cost-to-go there) ranks worst, never best; ``_escape`` keeps straight back unless another way
    scores lower. With the mutant NaN became 0 and the unrankable way won."""

    def test_an_unrankable_way_back_is_not_taken(self):
        from test_recovery_steer import NORTH, STEER, VEHICLE as V, window

        from uge_mpc_ros.recovery import Recovery

        seen = []

        def rank(ends):
            seen.append(len(ends))
            return np.array([1.0, np.nan, 2.0])[: len(ends)]

        action = Recovery().held(2 * 10**9, 1.5, "held", STEER, V, 0.05, NORTH, window(), rank)
        assert seen == [3]  # all three ways free and ranked
        assert action.kind == "reverse" and action.command.tolist() == [-0.5, 0.0]  # straight back
