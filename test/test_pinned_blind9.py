"""Regression tests for the ninth blind mutation round (tools/mutants_blind9.py,
docs/results/mutation_blind9.json): the numerical core and the navigator path.

The list was committed (0a97547, 22:13:03 UTC) before anything under test/ was read; this file
was written afterwards, kept outside the worktree while the round ran (so that it judged no
mutant of the run), and pins the mutants that survived the suite as it was (and those the run
did not reach before it was stopped). Each test asserts a value worked out by hand or a property
the documentation (a docstring, a parameter's description, an error message's promise) states,
and fails on the named mutant. b9_stage_rule_forward_vehicle is equivalent by reading and not
pinned: StoppingRule.paths rolls out with BicycleModel.rollout, which does not clip and reads
only the wheelbase of its vehicle, and the stage's motion_vehicle differs from the vehicle only
in its speed range (the reverse actuator, which does clip, keeps motion_vehicle).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from uge_mpc_ros import params_file, world_gen
from uge_mpc_ros.bench.settings import parse_overrides
from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.controllers import make_config, make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
from uge_mpc_ros.navigator import Navigator, NavigatorConfig, NavigatorSettings
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.path_metrics import thin
from uge_mpc_ros.sim.closed_loop import SimConfig, _navigator_around, plant_vehicle
from uge_mpc_ros.stats import mcnemar
from uge_mpc_ros.world import World

MS = 1_000_000
FOOTPRINT = CircleFootprint.covering(VehicleConfig())


def _wall_costmap() -> Costmap:
    """5 cm cells, x in [0, 5) m, y in [0, 3) m, a wall filling x >= 3.15 m; no inflation."""
    occupied = np.zeros((60, 100), bool)
    occupied[:, 63:] = True
    return Costmap(occupied, 0.05, (0.0, 0.0), FOOTPRINT, InflationConfig(inflation_radius=0.0), 0.0)


# == numerical core ===============================================================================
class TestCoreValidationsKeepTheirPromise:
    """Each check's message states the accepted range; a value just outside it is refused."""

    def test_cost_monitor_margin_is_not_negative(self):  # b9_cost_monitor_margin_negative
        with pytest.raises(ValueError, match=r"monitor_margin.*\[0, 5\]"):
            CostConfig(monitor_margin=-0.1)
        assert CostConfig(monitor_margin=0.0).monitor_margin == 0.0

    def test_cost_goal_radius_is_finite(self):  # b9_cost_goal_radius_infinite
        with pytest.raises(ValueError, match="goal_radius"):
            CostConfig(goal_radius=math.inf)

    def test_sampler_temperature_is_finite(self):  # b9_base_temperature_infinite
        with pytest.raises(ValueError, match="temperature"):
            make_config("mppi", temperature=math.inf)

    def test_costmap_grid_is_not_empty(self):  # b9_costmap_empty_grid
        with pytest.raises(ValueError, match="non-empty"):
            Costmap(np.zeros((0, 4), bool), 0.05, (0.0, 0.0), FOOTPRINT)

    def test_costmap_outside_cost_is_not_negative(self):  # b9_costmap_outside_cost_negative
        with pytest.raises(ValueError, match=r"outside_cost.*\[0, 1\]"):
            Costmap(np.zeros((4, 4), bool), 0.05, (0.0, 0.0), FOOTPRINT, outside_cost=-0.5)

    def test_uge_separation_gain_is_positive(self):  # b9_uge_zero_separation_gain
        with pytest.raises(ValueError, match=r"separation_gain.*\(0, 100\]"):
            make_config("uge", separation_gain=(0.0, 1.0))

    def test_thin_spacing_is_finite(self):  # b9_path_thin_infinite_spacing
        with pytest.raises(ValueError, match="min_spacing"):
            thin(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), math.inf)

    def test_mcnemar_counts_are_not_negative(self):  # b9_stats_mcnemar_negative_b
        for a, b in ((-1, 1), (1, -1)):
            with pytest.raises(ValueError, match=">= 0"):
                mcnemar(a, b)

    @pytest.mark.parametrize("item", ["=1", " =1"])
    def test_override_needs_a_key(self, item):  # b9_bench_empty_override_key
        with pytest.raises(ValueError, match="KEY=VALUE"):
            parse_overrides([item])


class TestCoreCostmapExtent:
    """b9_costmap_extent_swapped: ``extent`` is (xmin, xmax, ymin, ymax); rows are y and columns
    x ("row = y, column = x"). By hand: 60 rows x 100 columns of 5 cm from (1, -2): x spans
    100 x 0.05 = 5 m, y spans 60 x 0.05 = 3 m."""

    def test_a_non_square_grid(self):
        costmap = Costmap(np.zeros((60, 100), bool), 0.05, (1.0, -2.0), FOOTPRINT)
        assert costmap.extent == pytest.approx((1.0, 6.0, -2.0, 1.0))


class TestCoreFromWorldKeepsItsInflation:
    """b9_costmap_from_world_inflation_dropped: ``Costmap.from_world(world, vehicle, resolution,
    inflation)`` builds the map with that inflation. By hand: a 10 x 10 m world, the footprint
    (covering circles of 0.283 m) 0.5 m from the bounds' wall: inside the default 0.6 m inflation
    (cost > 0), outside a 0.1 m one (cost 0)."""

    def test_the_inflation_given_is_the_one_used(self):
        world = World.from_dict({"name": "box", "bounds": [0.0, 0.0, 10.0, 10.0], "start": [5.0, 5.0, 0.0],
                                 "goals": [[8.0, 5.0]], "obstacles": {"circles": [], "polygons": []}})
        narrow = InflationConfig(inflation_radius=0.1)
        costmap = Costmap.from_world(world, VehicleConfig(), 0.05, narrow)
        assert costmap.inflation == narrow
        # the truck across the map, its circles' centres at y = 0.283 + 0.5 from the wall y = 0
        state = np.array([[5.0, FOOTPRINT.radius + 0.5, 0.0]])
        assert costmap.footprint_cost(state)[0] == 0.0
        assert Costmap.from_world(world, VehicleConfig(), 0.05).footprint_cost(state)[0] > 0.0


@pytest.fixture(scope="module")
def generated():
    p = world_gen.family_params("to_cluttered")
    return p, world_gen.generate_one(p, 3)


class TestCoreWorldGenDraws:
    """b9_world_gen_draw_zero_based, b9_world_gen_one_draw_short: ``Generated.draw`` is "1-based:
    how many draws this seed needed", and ``generate_one`` makes up to ``max_draws`` draws. So a
    world is at draw >= 1, and the same seed with max_draws = draw gives the same world again."""

    def test_draw_is_the_number_of_draws_needed(self, generated):
        p, g = generated
        assert 1 <= g.draw <= p.max_draws
        again = world_gen.generate_one(dataclasses.replace(p, max_draws=g.draw), 3)
        assert again.draw == g.draw and str(again.world.to_dict()) == str(g.world.to_dict())
        assert f"kept at draw {g.draw}" in g.to_yaml()

    def test_one_draw_is_made_with_max_draws_one(self):
        p = dataclasses.replace(world_gen.family_params("to_cluttered"), max_draws=1)
        try:
            g = world_gen.generate_one(p, 3)
        except world_gen.GenerationError as exc:
            assert "(last: no draw)" not in str(exc)  # a draw was made and failed for a reason
        else:
            assert g.draw == 1

    def test_an_existing_empty_folder_is_written_without_force(self, generated, tmp_path):
        # b9_world_gen_empty_out_refused: "an existing non-empty out is refused unless force"
        out = tmp_path / "empty"
        out.mkdir()
        paths = world_gen.write_worlds([generated[1]], out)
        assert [p.name for p in paths] == [f"{generated[1].world.name}.yaml"] and paths[0].is_file()


class TestCoreSimulator:
    def test_allow_reverse_with_v_min_zero_counts_as_forward_only(self):
        # b9_sim_plant_vehicle_allow_reverse: plant_vehicle's ESC reverses "to -v_max" whatever
        # allow_reverse says; "allow_reverse with v_min 0 plans forward only, so it counts as
        # forward-only here".
        v = VehicleConfig(allow_reverse=True, v_min=0.0)
        assert v.speed_low == 0.0
        assert plant_vehicle(v).speed_low == -v.v_max
        assert plant_vehicle(VehicleConfig()).speed_low == -VehicleConfig().v_max

    def test_a_controller_handed_to_the_simulator_gets_the_monitors_rule(self):
        # b9_sim_wrapped_controller_no_rule: "as for the navigator's own controller"
        controller = make_controller("mppi", cost=CostConfig(lambda_monitor=100.0), sample_budget=64)
        navigator = _navigator_around(controller, SimConfig(safety_time=0.3))
        assert navigator.controller is controller
        assert controller.stopping_rule is not None
        assert controller.stopping_rule.reaction_time == pytest.approx(0.3)


# == navigator path ===============================================================================
class TestNavStageRules:
    def test_no_rule_for_the_planner_with_the_monitor_off(self):
        # b9_stage_planner_rule_monitor_off: "None: the monitor is off"
        assert CommandStage(VehicleConfig(), 0.1, 0.05, 0.0).planner_rule() is None
        on = CommandStage(VehicleConfig(), 0.1, 0.05, 0.2)
        assert on.planner_rule() is on.rule

    def test_an_emergency_stop_reports_emergency_decel(self):
        # b9_stage_emergency_accel_reported: ShapedCommand.acceleration is the "magnitude of the
        # speed change limit in force"; an emergency brakes at emergency_decel (8 m/s^2, not 4).
        vehicle = VehicleConfig()
        stage = CommandStage(vehicle, 0.1, 0.05)
        stage.reset(np.array([2.0, 0.0]))
        shaped = stage.shape(np.array([2.0, 0.0]), e_stop=True)
        assert shaped.emergency
        assert shaped.acceleration == vehicle.emergency_decel == 8.0
        assert shaped.command[0] == pytest.approx(2.0 - 8.0 * 0.1)

    def test_reset_to_rest_forgets_the_rolling_speed(self):
        # b9_stage_reset_keeps_rolling: reset(None) means "at rest". By hand: the truck at x = 2 m
        # faces a wall at 3.15 m (front circle to 2.80 m). From rest, 0.1 m/s held 0.2 s and
        # braked moves it 0.02 m: no hit. Had it still rolled at 2 m/s, the monitor would check
        # max(2 - 0.4, 0) = 1.6 m/s: 0.32 + 0.32 m, into the wall.
        stage = CommandStage(VehicleConfig(), 0.1, 0.05, 0.2)
        stage.reset(np.array([2.0, 0.0]))
        assert stage.rolling == 2.0
        stage.reset()
        assert stage.rolling == 0.0 and stage.rolling_speed(0.1) == 0.1
        shaped = stage.shape(np.array([0.1, 0.0]), np.array([2.0, 1.5, 0.0]), _wall_costmap())
        assert not shaped.emergency and shaped.command[0] == pytest.approx(0.1)

    def test_refuses_tests_the_step_shape_would_publish(self):
        # b9_stage_refuses_unlimited_request: "Would the monitor brake instead of publishing
        # requested now?" From rest, 4 m/s is published as 0 + max_accel x period = 0.3 m/s (0.07
        # m to a stop: no hit), so the monitor does not brake and refuses says no.
        pose, request = np.array([2.0, 1.5, 0.0]), np.array([4.0, 0.0])
        stage = CommandStage(VehicleConfig(), 0.1, 0.05, 0.2)
        assert not stage.refuses(pose, request, _wall_costmap())
        shaped = stage.shape(request, pose, _wall_costmap())
        assert not shaped.emergency and shaped.command[0] == pytest.approx(0.3)


class TestNavGate:
    def test_a_retuned_gap_reaches_the_odometry_tracker(self):
        # b9_gate_configure_track_dropped: the gate's new track limits (a retune) apply: a 0.3 s
        # odometry gap starts a new track under gap_s 0.2 s (and not under 0.5 s).
        for gap_s, restarts in ((0.5, 0), (0.2, 1)):
            faults: list[str] = []
            gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
            gate.configure(GateConfig(TrackConfig(gap_s=gap_s), gap_s, 0.1))
            assert gate.on_odom(0, np.zeros(3)) is None
            assert gate.on_odom(300 * MS, np.zeros(3)) is None
            assert gate.tracks_restarted == restarts

    def test_an_infinite_angle_increment_is_refused(self):
        # b9_gate_infinite_angle_increment: "angle_increment=... must be > 0" and finite (every
        # beam after the first would lie at an infinite angle)
        faults: list[str] = []
        gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), faults, lambda: None)
        reason = gate.scan_problem(0, Scan(np.ones(10), 0.0, math.inf, 0.1, 10.0), 0)
        assert reason is not None and "angle_increment" in reason


class TestNavSettings:
    def test_odometry_gaps_are_judged_by_stale_timeout(self):
        # b9_nav_track_gap_from_history: NavigatorSettings.track: "gaps by stale_timeout"
        settings = NavigatorSettings(navigator=NavigatorConfig(stale_timeout=0.5, odom_history=2.0))
        assert settings.track.gap_s == 0.5

    def test_odom_history_below_stale_timeout_is_refused(self):
        # b9_nav_odom_history_below_stale: "odom_history ... must be in [stale_timeout, 60]"
        with pytest.raises(ValueError, match="odom_history"):
            NavigatorConfig(stale_timeout=0.5, odom_history=0.4)
        assert NavigatorConfig(stale_timeout=0.5, odom_history=0.5).odom_history == 0.5

    def test_params_star_is_one_token(self):
        # b9_params_star_crosses_slash: "``*`` one token, ``**`` any number of tokens"
        assert params_file.matches("/ns/*", "/ns/uge_mpc_node")
        assert not params_file.matches("/ns/*", "/ns/a/uge_mpc_node")
        assert not params_file.matches("/*", "/ns/uge_mpc_node")
        assert params_file.matches("/**", "/ns/a/uge_mpc_node")


def _settings(safety_time: float) -> NavigatorSettings:
    return NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=64),
                             cost=CostConfig(lambda_monitor=100.0),
                             navigator=NavigatorConfig(safety_time=safety_time))


class TestNavRetuneRewiresTheMonitor:
    """b9_nav_retune_keeps_old_rule, b9_nav_stage_kept_on_navigator_retune: a retune takes effect
    from the next cycle (``reconfigure``); the command stage is the new settings' (safety_time is
    the collision monitor's reaction time) and the planner's ``lambda_monitor`` term uses the
    stage's rule ("a new controller, or a new monitor")."""

    def test_turning_the_monitor_on(self):
        nav = Navigator(_settings(0.0))
        assert nav.controller.stopping_rule is None
        nav.reconfigure(_settings(0.3))
        nav.cycle(0)  # no inputs: "waiting", but the settings are taken
        assert nav.stage.safety_time == pytest.approx(0.3)
        assert nav.controller.stopping_rule is nav.stage.rule
        assert nav.controller.stopping_rule.reaction_time == pytest.approx(0.3)

    def test_a_new_controller_keeps_the_monitors_rule(self):
        nav = Navigator(_settings(0.3))
        rule = nav.controller.stopping_rule
        assert rule is not None
        retuned = dataclasses.replace(_settings(0.3), controller=make_config("mppi", sample_budget=64, seed=5))
        nav.reconfigure(retuned)
        nav.cycle(0)
        assert nav.controller.config.seed == 5
        assert nav.controller.stopping_rule is nav.stage.rule
