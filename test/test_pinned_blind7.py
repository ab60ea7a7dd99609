"""Regression tests for the seventh blind mutation round (tools/mutants_blind7.py,
docs/results/mutation_blind7.json): the numerical core and the navigator path.

The list was committed (33dcc41, 16:30:53 UTC) before anything under test/ was read; this file
was written afterwards, kept outside the worktree while the round ran (so that it judged no
mutant of the run), and pins the mutants that survived the suite as it was. Each test asserts a
value worked out by hand or a property the documentation states, and fails on the named mutant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig


class TestCorePlannerBrakingUsesMaxDecel:
    """b7_base_braking_emergency_decel: the braking clearance of a controller's cost is "C_obs of
    the footprint v^2 / (2 max_decel) ahead of each planned state" (CostConfig.lambda_brake), not
    the emergency deceleration, which only the collision monitor and the e-stop use.

    By hand: the 0.8 x 0.5 m truck is covered by 3 circles of radius 0.283 m, the front one
    0.517 m ahead of the rear axle. At 2 m/s the stopping distance is 4 / 8 = 0.5 m at max_decel 4
    (0.25 m at 8). The state at x = 2.0 m has its front circle's centre at 2.517 m; moved 0.5 m it
    is at 3.017 m, 0.125 m from the wall's first cell (its centre 3.175 m, less half a 5 cm
    cell): inside the radius, a collision. Moved 0.25 m it is 0.375 m away: free. Without
    inflation C_obs is 0 or 1, so with only lambda_brake = 1 the plan costs 1 (or 0)."""

    def _cost(self, vehicle: VehicleConfig) -> float:
        occupied = np.zeros((60, 100), bool)
        occupied[:, 63:] = True  # a wall from x = 3.15 m
        footprint = CircleFootprint.covering(vehicle)
        costmap = Costmap(occupied, 0.05, (0.0, 0.0), footprint, InflationConfig(inflation_radius=0.0), 0.0)
        cost = CostConfig(lambda_obs=0.0, lambda_dist=0.0, lambda_brake=1.0)
        ctrl = make_controller("mppi", vehicle, cost, horizon=2, hold_steps=1, sample_budget=8, seed=0)
        states = np.array([[[1.9, 1.5, 0.0], [2.0, 1.5, 0.0], [2.0, 1.5, 0.0]]])
        controls = np.array([[[2.0, 0.0], [0.0, 0.0]]])  # 2 m/s leads to state 1; state 2 stands
        assert not costmap.collides(states).any()  # the states themselves are clear of the wall
        return float(ctrl.evaluate(states, controls, costmap, np.array([0.5, 1.5])).total[0])

    def test_the_stopping_distance_is_taken_at_max_decel(self):
        assert self._cost(VehicleConfig(max_decel=4.0, emergency_decel=8.0)) == pytest.approx(1.0)

    def test_a_harder_max_decel_stops_short_of_the_wall(self):
        assert self._cost(VehicleConfig(max_decel=8.0, emergency_decel=8.0)) == pytest.approx(0.0)


class TestCoreMppiDrawsTheCheapest:
    """b7_mppi_draws_the_worst: MPPI's plan carries, for drawing, "the cheapest few" of its rolled
    samples (controllers/mppi.py, DRAWN = 32), cheapest first: the first drawn cost is the best
    sample's, and no sample left out is cheaper than the dearest one drawn."""

    def test_the_drawn_candidates_are_the_cheapest_samples(self, open_costmap):
        ctrl = make_controller("mppi", VehicleConfig(), CostConfig(), horizon=20, sample_budget=128, seed=4)
        ctrl.reset(np.tile([1.0, 0.0], (20, 1)))
        plan = ctrl.optimise(np.zeros(3), open_costmap, np.array([6.0, 4.0]))
        costs = plan.candidate_costs
        assert len(costs) == 32 and plan.candidates.shape == (32, 21, 3)
        assert np.all(np.diff(costs) >= 0)  # cheapest first
        assert costs[0] == plan.info["best_sample_cost"]


class TestCoreEmergencyDecelMayEqualMaxDecel:
    """b7_vehicle_emergency_equal_refused: vehicle.emergency_decel is documented as ">= max_decel"
    (an emergency stop is never softer than a stop): equal is allowed, only softer is refused."""

    def test_equal_is_accepted(self):
        vehicle = VehicleConfig(max_decel=5.0, emergency_decel=5.0)
        assert vehicle.emergency_decel == vehicle.max_decel == 5.0

    def test_softer_is_refused(self):
        with pytest.raises(ValueError, match="emergency_decel"):
            VehicleConfig(max_decel=5.0, emergency_decel=4.999)


class TestCoreGeodesicKnightMoves:
    """b7_ctg_knight_via_wrong_cell: a knight move of the 16-neighbourhood passes "only through
    free cells" (cost_to_go.py): the segment from cell (0, 0) to (2, 1) crosses (1, 0) and
    (1, 1), so a wall at (1, 1) blocks it even though (1, 0) and (0, 1) are free.

    By hand, on the 3 x 2 grid below (rows up, seed at (0, 0), 0.1 m cells): with the knight
    blocked and the diagonal (1, 0) -> (2, 1) cutting the wall's corner, the way to (2, 1) is
    three orthogonal steps, 0.3 m; the knight would give sqrt(5) x 0.1 = 0.224 m."""

    WALLS = np.array([[False, False],
                      [False, True],
                      [False, False]])

    @pytest.mark.parametrize("search", ["search", "search_scipy"])
    def test_a_knight_move_does_not_cut_a_wall(self, search):
        from uge_mpc_ros import cost_to_go

        values = getattr(cost_to_go, search)(self.WALLS, np.array([0], np.int64), np.array([0.0]), 0.1)
        assert values[2, 1] == pytest.approx(0.3)
        assert values[2, 0] == pytest.approx(0.2) and values[0, 1] == pytest.approx(0.1)
        assert math.isinf(values[1, 1])  # the wall itself is never reached

    def test_the_knight_is_taken_where_its_cells_are_free(self):
        from uge_mpc_ros import cost_to_go

        values = cost_to_go.search(np.zeros((3, 2), bool), np.array([0], np.int64), np.array([0.0]), 0.1)
        assert values[2, 1] == pytest.approx(math.sqrt(5) * 0.1)


class TestCoreSimCycleDelay:
    """b7_sim_cycle_delay_ms: with SimConfig.cycle_delay the navigator "cycles cycle_delay s after
    the odometry and scan of the tick" (sim/closed_loop.py): the cycle time the navigator is given
    is the tick's stamp + 50 ms for a 0.05 s delay. The plant's timing alone (what
    test_sim_config_reach.py probes) does not show it: the navigator's clock does, e.g. the
    latency its prediction covers when latency_compensation is on (the deployed default)."""

    @staticmethod
    def _times(cycle_delay: float) -> tuple[list[int], list[int]]:
        from uge_mpc_ros.navigator import Navigator
        from uge_mpc_ros.sim.closed_loop import SimConfig, navigator_settings, simulate
        from uge_mpc_ros.world import World

        world = World.from_dict({"name": "open", "bounds": [0.0, 0.0, 20.0, 20.0], "start": [2.0, 10.0, 0.0],
                                 "goals": [[18.0, 10.0]], "goal_radius": 0.25,
                                 "obstacles": {"circles": [], "polygons": []}})
        config = SimConfig(time_limit=0.3, cycle_delay=cycle_delay)
        nav = Navigator(navigator_settings("mppi", {"horizon": 10, "sample_budget": 2}, VehicleConfig(), config=config))
        odom, cycles = [], []
        on_odom, cycle = nav.on_odom, nav.cycle
        nav.on_odom = lambda stamp, pose, frame="": (odom.append(stamp), on_odom(stamp, pose, frame))[1]
        nav.cycle = lambda now: (cycles.append(now), cycle(now))[1]
        simulate(world, nav, config=config)
        return odom, cycles

    def test_the_cycle_runs_the_delay_after_the_tick(self):
        odom, cycles = self._times(0.05)
        assert odom == [0, 100_000_000, 200_000_000]
        assert cycles == [t + 50_000_000 for t in odom]

    def test_without_a_delay_the_cycle_runs_at_the_tick(self):
        odom, cycles = self._times(0.0)
        assert cycles == odom == [0, 100_000_000, 200_000_000]


class TestNavigatorCommandFiguresSteerRate:
    """b7_cmdfig_peak_steer_signed: command_figures' peak steering rate is the largest |steering
    change| per period, whichever way: a run that only steers right (negative delta) asks the
    servo as much as one that steers left."""

    def test_steering_only_to_the_right(self):
        from uge_mpc_ros.command_stage import command_figures

        figures = command_figures(np.array([[0.3, -0.1], [0.6, -0.25], [0.6, -0.25]]), 0.1)
        # from standstill: steering -0.1, -0.15, 0 rad per 0.1 s -> peak 1.5 rad/s
        assert figures["peak_steer_rate"] == pytest.approx(1.5)
        mirrored = command_figures(np.array([[0.3, 0.1], [0.6, 0.25], [0.6, 0.25]]), 0.1)
        assert mirrored["peak_steer_rate"] == pytest.approx(figures["peak_steer_rate"])


class TestNavigatorGateOffsetWording:
    """b7_gate_offset_older_newer_swapped: a scan without odometry at its stamp names where the
    newest odometry lies from it: 'older' when the odometry is older than the scan."""

    def test_odometry_older_than_the_scan_is_called_older(self):
        from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
        from uge_mpc_ros.odometry import TrackConfig

        ms = 1_000_000
        faults: list[str] = []
        gate = InputGate(GateConfig(TrackConfig(gap_s=2.0), 2.0, 0.1), faults, lambda: None)
        gate.on_odom(0, np.zeros(3))
        ranges = np.full(360, np.inf)
        ranges[0] = 2.0
        gate.on_scan(3000 * ms, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.1, 10.0))
        assert list(gate.take_scans(3100 * ms)) == []
        assert faults == ["scan refused: no odometry at its stamp (the newest odometry is 3.000 s older)"]

    def test_odometry_newer_than_the_scan_is_called_newer(self):
        from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
        from uge_mpc_ros.odometry import TrackConfig

        ms = 1_000_000
        faults: list[str] = []
        gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), faults, lambda: None)
        gate.on_odom(1150 * ms, np.zeros(3))  # the first odometry, 0.6 s after the scan below
        ranges = np.full(360, np.inf)
        ranges[0] = 2.0
        gate.on_scan(550 * ms, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.1, 10.0))  # 0.45 s old at 1.0 s
        assert list(gate.take_scans(1000 * ms)) == []
        assert faults == ["scan refused: no odometry at its stamp (the newest odometry is 0.600 s newer)"]
