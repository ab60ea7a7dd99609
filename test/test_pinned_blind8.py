"""Regression tests for the eighth blind mutation round (tools/mutants_blind8.py,
docs/results/mutation_blind8.json): the numerical core and the navigator path.

The list was committed (993949e, 19:10:50 UTC; one mutant replaced in 15fcc30, 19:11:03 UTC)
before anything under test/ was read; this file was written afterwards, kept outside the
worktree while the round ran (so that it judged no mutant of the run), and pins the 6 mutants
that survived the suite as it was, and 3 of the 5 the run did not reach before it was stopped
(b8_braking_term_infinite_decel, b8_cost_min_goal_distance_uncounted,
b8_stage_refuses_with_monitor_off). Each test asserts a value worked out by hand or a property
the documentation states, and fails on the named mutant. b8_nav_predict_planner_range, not run
either, is equivalent by reading: BicycleModel.step does not clip, and the two vehicles differ
only in their speed range, so the prediction is the same.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.cost import CostConfig, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.frames import PlanarMount, TransformTree
from uge_mpc_ros.input_gate import MAX_SCANS_PER_CYCLE, GateConfig, InputGate, Scan
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.scan_fusion import ScanFusion, pool_factor
from uge_mpc_ros.stats import median_iqr, wilson

MS = 1_000_000


class TestCoreWilsonRefusesMoreSuccessesThanTrials:
    """b8_stats_wilson_k_above_n: wilson() checks "0 <= k <= n" and says so. Without the upper
    bound, k > n only fails by accident at the default z (p(1 - p)/n + z^2/4n^2 < 0 for k >= n + 1
    when z^2 < 4: math's "domain error"); at z = 3 (a 99.7 % interval) the radicand is
    (4 k (n - k) + z^2 n) / 4 n^3 = (-44 + 90) / 4000 > 0 for k = 11, n = 10, and an "interval"
    above 1 would come back."""

    @pytest.mark.parametrize("z", [1.959964, 3.0])
    def test_k_above_n_is_refused_with_the_reason(self, z):
        with pytest.raises(ValueError, match=r"0 <= k <= n"):
            wilson(11, 10, z)

    def test_k_equal_n_is_still_an_interval(self):
        low, high = wilson(10, 10, 3.0)
        assert high == 1.0 and low == pytest.approx(10 / (10 + 9.0))  # centre - half = n / (n + z^2) at p = 1


class TestCoreMedianIqrRefusesInfiniteTimes:
    """b8_stats_median_iqr_accepts_inf: "times must be finite" (stats.median_iqr): an infinite
    time (a run that never arrived, put in by mistake) is refused like a NaN, not averaged into a
    quartile."""

    @pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan])
    def test_a_non_finite_time_is_refused(self, bad):
        with pytest.raises(ValueError, match="finite"):
            median_iqr([1.0, 2.0, bad])


def _wall_costmap(vehicle: VehicleConfig = VehicleConfig()) -> Costmap:
    """5 cm cells, x in [0, 5) m, y in [0, 3) m, a wall filling x >= 3.15 m; no inflation."""
    occupied = np.zeros((60, 100), bool)
    occupied[:, 63:] = True
    return Costmap(occupied, 0.05, (0.0, 0.0), CircleFootprint.covering(vehicle), InflationConfig(inflation_radius=0.0),
                   0.0)


class TestNavRefusesIsTheMonitorsVerdict:
    """b8_stage_refuses_with_monitor_off: ``refuses`` is "would the monitor brake instead of
    publishing ``requested`` now?", and the monitor is off at safety_time 0 ("0 = off").

    By hand: the truck at x = 2 m rolling at 2 m/s toward a wall whose cells start at 3.15 m. Its
    front covering circle (centre 0.517 m ahead, radius 0.283 m) reaches 2.80 m; stopping from
    2 m/s at max_decel 4 takes 0.5 m, so any stopping path that brakes from 2 m/s meets the wall,
    and with safety_time 0.2 s (0.4 m more at 2 m/s) the monitor refuses. With safety_time 0 the
    monitor never brakes (shape publishes 2 m/s), so refuses must say False too."""

    POSE = np.array([2.0, 1.5, 0.0])
    COMMAND = np.array([2.0, 0.0])

    def _stage(self, safety_time: float) -> CommandStage:
        stage = CommandStage(VehicleConfig(), 0.1, 0.05, safety_time)
        stage.reset(self.COMMAND)  # published last: the truck rolls at 2 m/s
        return stage

    def test_with_the_monitor_on_the_command_is_refused(self):
        assert not _wall_costmap().collides(self.POSE[None])[0]
        assert self._stage(0.2).refuses(self.POSE, self.COMMAND, _wall_costmap())

    def test_with_the_monitor_off_nothing_is_refused_and_nothing_brakes(self):
        stage = self._stage(0.0)
        assert not stage.refuses(self.POSE, self.COMMAND, _wall_costmap())
        shaped = stage.shape(self.COMMAND, self.POSE, _wall_costmap())
        assert not shaped.emergency and shaped.command[0] == pytest.approx(2.0)


class TestNavFloodCapAtExactlyTheCap:
    """b8_gate_flood_at_exactly_the_cap: the gate keeps "the newest MAX_SCANS_PER_CYCLE"; exactly
    that many scans are all admitted, none is counted as skipped and no fault is raised."""

    def test_exactly_the_cap_is_no_flood(self):
        faults: list[str] = []
        gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
        gate.on_odom(0, np.zeros(3))
        for k in range(MAX_SCANS_PER_CYCLE):
            ranges = np.full(360, np.inf)
            ranges[0] = 1.0 + k
            gate.on_scan(k * MS, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.1, 10.0))
        got = [float(s.ranges[0]) for _, s, _ in gate.take_scans(20 * MS)]
        assert got == [1.0 + k for k in range(MAX_SCANS_PER_CYCLE)]
        assert faults == [] and gate.scans_refused == 0


class TestNavFrameIsNotBelowItself:
    """b8_frames_is_below_itself: TransformTree.is_below: "a frame is not below itself". (Its
    callers in ros/ rule the self case out before calling, so there the mutant changes nothing:
    this pins the method's documented contract.)"""

    def test_is_below(self):
        tree = TransformTree()
        tree.set("base_link", "laser", [0.25, 0.0, 0.1], [0.0, 0.0, 0.0, 1.0])
        tree.set("odom", "base_link", [1.0, 2.0, 0.0], [0.0, 0.0, 0.0, 1.0])
        assert tree.is_below("laser", "base_link") and tree.is_below("laser", "odom")
        assert tree.is_below("/laser", "/odom")
        assert not tree.is_below("base_link", "laser")
        for frame in ("laser", "base_link", "odom"):
            assert not tree.is_below(frame, frame)


class TestCoreBrakingTermWithoutALimitAddsNothing:
    """b8_braking_term_infinite_decel: "Without a braking limit (decel infinite) it adds nothing"
    (BrakingTerm), also where the states themselves are in the inflation (C_obs > 0)."""

    def test_infinite_decel_adds_nothing_near_a_wall(self):
        costmap = Costmap(_wall_costmap().occupied, 0.05, (0.0, 0.0), CircleFootprint.covering(VehicleConfig()))
        states = np.array([[[1.9, 1.5, 0.0], [2.0, 1.5, 0.0], [2.0, 1.5, 0.0]]])
        controls = np.array([[[2.0, 0.0], [0.0, 0.0]]])
        assert (costmap.footprint_cost(states[0, 1:]) > 0).all() and not costmap.collides(states).any()
        config = CostConfig(lambda_obs=0.0, lambda_dist=0.0, lambda_brake=1.0)
        assert trajectory_cost(states, controls, costmap, np.array([0.5, 1.5]), config).total[0] == 0.0
        finite = trajectory_cost(states, controls, costmap, np.array([0.5, 1.5]), config, braking_decel=4.0)
        assert finite.total[0] > 0.0  # with a limit the term is on (the same states)


class TestCoreMinGoalDistanceOverCountedStates:
    """b8_cost_min_goal_distance_uncounted: CostResult.min_goal_distance is "over the counted
    states", which end at the first state inside the goal region. By hand: goal (5, 0), radius
    0.25; states at x = 4, 4.8 (0.2 m: in the goal, the end) and 5.0 (after the end): 0.2."""

    def test_states_after_the_goal_do_not_count(self):
        free = Costmap(np.zeros((40, 40), bool), 0.5, (-10.0, -10.0), CircleFootprint.covering(VehicleConfig()),
                       outside_cost=0.0)
        states = np.array([[[4.0, 0.0, 0.0], [4.8, 0.0, 0.0], [5.0, 0.0, 0.0]]])
        controls = np.zeros((1, 2, 2))
        result = trajectory_cost(states, controls, free, np.array([5.0, 0.0]), CostConfig(goal_radius=0.25))
        assert result.reached[0] and result.end_index[0] == 1
        assert result.min_goal_distance[0] == pytest.approx(0.2)


class TestCoreAZeroRangeIsInvalid:
    """b8_lm_zero_range_is_a_return: ScanStats.invalid counts "NaN, negative, zero or below
    range_min" beams; a 0 m reading is no return even when range_min is 0, and marks nothing."""

    def test_zero_is_invalid_at_range_min_zero(self):
        lm = RollingCostmap(LocalMapConfig(size=10.0, resolution=0.1))
        ranges = np.full(8, np.inf)
        ranges[0] = 0.0
        stats = lm.update(np.zeros(3), ranges, 0.0, 2 * math.pi / 8, 0.0, 5.0)
        assert (stats.hits, stats.no_return, stats.invalid) == (0, 7, 1)
        assert not lm.occupied.any()


class _RecordingMap(RollingCostmap):
    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.calls: list[tuple[np.ndarray, float, float]] = []

    def update(self, pose, ranges, angle_min, angle_increment, *args, **kw):
        self.calls.append((np.asarray(ranges, float).copy(), float(angle_min), float(angle_increment)))
        return super().update(pose, ranges, angle_min, angle_increment, *args, **kw)


class TestNavPooledBeamPointsAtItsGroup:
    """b8_fusion_pooled_angle_first_beam: beams denser than the map are pooled, k consecutive
    beams into one (scan_fusion.py), so the traced beam stands for its group: its direction is the
    group's centre, within (k - 1) / 2 increments of every beam of the group, never a whole group
    width from one of them. By hand: 3600 beams over 360 deg, range_max 10 m, 0.1 m cells:
    k = int(0.1 / 10 / (2 pi / 3600)) = 5; a single return at beam 1004 (the last of group 200,
    beams 1000-1004) is traced at beam 1002's angle, 2 increments away."""

    def test_a_pooled_return_is_traced_from_its_groups_centre(self):
        n = 3600
        inc = 2 * math.pi / n
        assert pool_factor(inc, 10.0, 0.1) == 5
        ranges = np.full(n, np.inf)
        ranges[1004] = 5.0
        m = _RecordingMap(LocalMapConfig(size=20.0, resolution=0.1))
        ScanFusion([])._update(m, np.zeros(3), Scan(ranges, -math.pi, inc, 0.15, 10.0), PlanarMount())
        (pooled, amin, pinc), = m.calls
        assert pooled.size == n // 5 and pinc == pytest.approx(5 * inc)
        (idx,) = np.flatnonzero(np.isfinite(pooled))
        traced = amin + pinc * idx
        assert pooled[idx] == 5.0
        assert abs(traced - (-math.pi + inc * 1004)) <= 2 * inc + 1e-12
        assert traced == pytest.approx(-math.pi + inc * 1002, abs=1e-12)
