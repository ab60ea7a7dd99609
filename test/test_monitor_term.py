"""The collision monitor's rule in the plan (``cost.lambda_monitor``, cost.MonitorTerm).

The term charges a sample whose first control the collision monitor would brake: its stopping
path (held ``safety_time``, then braked at ``max_decel`` with the steering held) meets a mapped
obstacle. It must use the monitor's own test (command_stage.StoppingRule), reach the controller
whatever builds or rebuilds it, and add nothing when the monitor is off.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage, StoppingRule
from uge_mpc_ros.cost import CostConfig, CostInputs, MonitorTerm, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import Navigator, NavigatorConfig, NavigatorSettings, with_method

VEHICLE = VehicleConfig()  # wheelbase 0.5 m, 4 m/s, max_decel 4 m/s^2; footprint front 0.65 m ahead
PERIOD, DT, SAFETY = 0.1, 0.05, 0.3  # the vehicle params file's rate, model step and safety_time


def wall_at(x_wall: float) -> Costmap:
    """A mapped wall at x >= x_wall across the way of a truck at the origin facing +x."""
    res = 0.05
    xs = -2.0 + res * (np.arange(400) + 0.5)
    return Costmap(np.tile(xs >= x_wall, (80, 1)), res, (-2.0, -2.0), CircleFootprint.covering(VEHICLE),
                   outside_cost=0.0)


def batch_from_origin(first: np.ndarray, steps: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """States (B, steps+1, 3) all starting at the origin (the later states do not matter to the
    term) and controls (B, steps, 2) whose first control is ``first`` (B, 2)."""
    first = np.asarray(first, float)
    controls = np.repeat(first[:, None], steps, axis=1)
    states = np.zeros((first.shape[0], steps + 1, 3))
    return states, controls


def test_the_stopping_rule_is_the_monitors_for_each_command_of_a_batch() -> None:
    """A batch of commands gets, command by command, the monitor's own stopping path (to the bit,
    then its stop repeated) and verdict."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    costmap = wall_at(2.5)
    rng = np.random.default_rng(4)
    commands = np.column_stack([rng.uniform(0.0, 4.0, 40), rng.uniform(-0.5, 0.5, 40)])
    paths = stage.rule.paths(np.zeros(3), commands)
    verdicts = stage.rule.collides(np.zeros(3), commands, costmap)
    for command, path, verdict in zip(commands, paths, verdicts):
        own = stage.stopping_path(np.zeros(3), command)
        np.testing.assert_array_equal(path[:len(own)], own)
        np.testing.assert_array_equal(path[len(own):], np.broadcast_to(own[-1], path[len(own):].shape))
        assert verdict == stage.stopping_path_collides(np.zeros(3), command, costmap)
    assert 5 < verdicts.sum() < 35  # both verdicts occur


def test_the_term_charges_once_the_samples_whose_first_command_the_monitor_brakes() -> None:
    """Wall at x = 2.5 m, truck at the origin facing it, footprint front 0.65 m ahead. Straight
    at 4 m/s: 1.2 m reaction + ~2 m braking: hits. 3 m/s: 0.9 + ~1.1 m, front at ~2.7 m: hits.
    2 m/s: 0.6 + ~0.5 m, front at ~1.8 m: free. 1 m/s: free. 4 m/s at 0.5 rad of steering: a
    0.92 m turning radius keeps the whole footprint within x < 1.5 m: free (the steering is held
    while braking). Only entry 1 (what u_0 leads to) is charged, the weight once."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    first = np.array([[4.0, 0.0], [3.0, 0.0], [2.0, 0.0], [1.0, 0.0], [4.0, 0.5]])
    states, controls = batch_from_origin(first)
    values = MonitorTerm(250.0, stage.rule).values(CostInputs(states, controls, wall_at(2.5), np.array([9.0, 0.0])))
    expected = np.zeros((5, 5))
    expected[:2, 1] = 250.0
    np.testing.assert_array_equal(values, expected)


def test_the_term_adds_nothing_without_the_monitor_or_without_weight() -> None:
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    states, controls = batch_from_origin(np.array([[4.0, 0.0], [1.0, 0.0]]))
    goal = np.array([9.0, 0.0])
    no_rule = MonitorTerm(250.0, None).values(CostInputs(states, controls, wall_at(2.5), goal))
    np.testing.assert_array_equal(no_rule, np.zeros((2, 5)))
    assert CommandStage(VEHICLE, PERIOD, DT, 0.0).planner_rule() is None  # safety_time 0: the monitor is off
    off = trajectory_cost(states, controls, wall_at(2.5), goal, CostConfig(), braking_decel=4.0, stopping=stage.rule)
    on = trajectory_cost(states, controls, wall_at(2.5), goal, CostConfig(lambda_monitor=250.0), braking_decel=4.0,
                         stopping=stage.rule)
    np.testing.assert_array_equal(on.total - off.total, [250.0, 0.0])


def test_the_term_follows_each_samples_own_start_when_the_starts_differ() -> None:
    """Rows from different states (not what a controller hands over, but a valid batch): each
    row is tested from its own start. At x = 1.5 facing the wall 1 m/s (0.41 m + 0.65 m front)
    reaches 2.56 m: hits; from the origin the same command is free."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    states, controls = batch_from_origin(np.array([[1.0, 0.0], [1.0, 0.0]]))
    states[1, :, 0] = 1.5
    values = MonitorTerm(3.0, stage.rule).values(CostInputs(states, controls, wall_at(2.5), np.array([9.0, 0.0])))
    np.testing.assert_array_equal(values[:, 1], [0.0, 3.0])


def test_the_stopping_rule_reaches_every_controller_the_navigator_builds() -> None:
    """Built with the monitor on, a method switch, a retune of safety_time (on and off): the
    controller always holds the current stage's rule, None while the monitor is off."""
    settings = with_method(NavigatorSettings(navigator=NavigatorConfig(safety_time=SAFETY),
                                             cost=CostConfig(lambda_monitor=1000.0)), "mppi")
    nav = Navigator(settings)
    assert nav.controller.stopping_rule is nav.stage.rule
    assert nav.controller.stopping_rule.reaction_time == SAFETY
    assert nav.controller.stopping_rule.decel == VEHICLE.max_decel

    def retune(new: NavigatorSettings) -> None:
        nav.reconfigure(new)
        nav._apply_pending()  # as the next cycle does first

    retune(with_method(settings, "uge"))
    assert nav.controller.name == "uge" and nav.controller.stopping_rule is nav.stage.rule
    off = replace(nav.settings, navigator=replace(nav.settings.navigator, safety_time=0.0))
    retune(off)
    assert nav.controller.stopping_rule is None
    retune(replace(off, navigator=replace(off.navigator, safety_time=0.5)))
    assert nav.controller.stopping_rule is nav.stage.rule and nav.stage.rule.reaction_time == 0.5


def test_without_an_actuator_limit_the_stop_is_the_reaction_only() -> None:
    """The ideal actuator stops at once: the path is the command held for safety_time."""
    rule = CommandStage(replace(VEHICLE, actuator_limits=False), PERIOD, DT, SAFETY).rule
    assert math.isinf(rule.decel)
    path = rule.paths(np.zeros(3), np.array([[2.0, 0.0]]))[0]
    assert path.shape == (12, 3)  # 0.3 s at 0.025 s
    assert path[-1, 0] == pytest.approx(0.6)


def test_stopping_rule_is_a_plain_value() -> None:
    """Equal rules for equal settings (a retune to the same monitor keeps the plans' cost)."""
    assert StoppingRule(VEHICLE, 0.3, 4.0, 0.025) == CommandStage(VEHICLE, PERIOD, DT, SAFETY).rule


def test_a_controller_handed_to_the_simulator_gets_the_rule_too() -> None:
    """``simulate`` with a bare Controller wraps it in a navigator: the rule reaches it as well."""
    from uge_mpc_ros.controllers import make_controller
    from uge_mpc_ros.sim.closed_loop import SimConfig, _navigator_around

    controller = make_controller("mppi", VEHICLE, CostConfig(lambda_monitor=1000.0))
    nav = _navigator_around(controller, SimConfig(safety_time=SAFETY))
    assert nav.controller is controller and controller.stopping_rule is nav.stage.rule
    assert _navigator_around(make_controller("mppi", VEHICLE, CostConfig()), SimConfig()).controller.stopping_rule is None


def test_footprint_clearance_is_the_distance_from_the_covering_circles_to_the_wall() -> None:
    """Wall at x = 2.5: a metre closer is a metre less clearance (whole cells); facing it, the
    clearance is the wall's distance from the front circle's front point (half a cell either way);
    off the grid of a local map (outside free) it is infinite."""
    costmap = wall_at(2.5)
    fp = costmap.footprint
    here, closer = costmap.footprint_clearance(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))
    assert here - closer == pytest.approx(1.0, abs=1e-9)
    assert here == pytest.approx(2.5 - (max(fp.offsets) + fp.radius), abs=0.05)
    assert costmap.footprint_clearance(np.array([0.0, 30.0, 0.0])) == np.inf


def test_the_margin_charges_a_stop_that_ends_just_short_of_the_wall() -> None:
    """2 m/s straight stops with the footprint's front ~1.75 m ahead; with the wall at 1.9 m the
    stop is free (the monitor passes it) but within 0.2 m of the wall: charged with the margin,
    not without; the monitor's own test (the stage) is unchanged."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    costmap = wall_at(1.9)
    command = np.array([[2.0, 0.0]])
    end = stage.rule.paths(np.zeros(3), command)[0, -1]
    assert 0.0 < costmap.footprint_clearance(end) < 0.2
    assert not stage.stopping_path_collides(np.zeros(3), command[0], costmap)
    states, controls = batch_from_origin(command)
    inputs = CostInputs(states, controls, costmap, np.array([9.0, 0.0]))
    assert MonitorTerm(5.0, stage.rule).values(inputs)[0, 1] == 0.0
    assert MonitorTerm(5.0, stage.rule, margin=0.2).values(inputs)[0, 1] == 5.0


def test_monitor_margin_is_validated() -> None:
    with pytest.raises(ValueError, match="monitor_margin"):
        CostConfig(monitor_margin=-0.1)
    with pytest.raises(ValueError, match="monitor_margin"):
        CostConfig(monitor_margin=float("nan"))


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("outside_cost", [0.0, 1.0])
def test_near_is_a_collision_or_a_clearance_below_the_margin(outside_cost: float, compiled: bool, monkeypatch) -> None:
    """Costmap.near (the term's one-pass test) against its definition, collides | clearance <
    margin, on seeded random states that reach off the grid; and at a hand-set distance: the
    truck facing a wall 0.30 m beyond its front circle is near at a margin of 0.35 m, not at 0.25.
    With and without the compiled kernels."""
    from uge_mpc_ros import kernels

    if not compiled:
        monkeypatch.setattr(kernels, "HAVE_NUMBA", False)
    rng = np.random.default_rng(7)
    occupied = rng.random((60, 50)) < 0.02
    costmap = Costmap(occupied, 0.1, (-2.5, -3.0), CircleFootprint.covering(VEHICLE), outside_cost=outside_cost)
    states = np.stack([rng.uniform(-4, 4, 4000), rng.uniform(-5, 5, 4000), rng.uniform(-4, 4, 4000)], 1)
    for margin in (0.0, 0.1, 0.3):
        expected = costmap.collides(states) | (costmap.footprint_clearance(states) < margin)
        np.testing.assert_array_equal(costmap.near(states, margin), expected)
    wall = wall_at(1.5)
    fp = wall.footprint
    pose = np.array([1.5 - 0.30 - (max(fp.offsets) + fp.radius), 0.0, 0.0])
    clearance = float(wall.footprint_clearance(pose))
    assert clearance == pytest.approx(0.30, abs=0.05)
    assert wall.near(pose[None], clearance + 0.05)[0] and not wall.near(pose[None], clearance - 0.05)[0]
