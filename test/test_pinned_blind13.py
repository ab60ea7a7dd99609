"""Regression tests for the thirteenth blind mutation round (tools/mutants_blind13.py,
docs/results/mutation_blind13.json): the numerical core and the navigator path.

The list was committed (c39d8ae) before anything under test/ was read; this file was written
afterwards, kept outside the worktree while the round ran (so that it judged no mutant of the
run), and pins the mutants that survived the suite as it was. Each test asserts a value worked
out by hand or a property the documentation (a docstring, a comment, a help text) states, and
fails on the named mutant.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from uge_mpc_ros.dynamics import VehicleConfig

from tool_module import load_tool
VEHICLE = VehicleConfig()
NS = 1_000_000_000


def _tool(name: str):
    return load_tool(name)


# -- numerical core ------------------------------------------------------------------------------
def test_b13_mog_component_choices_leave_two_samples_per_component_after_the_plan():
    """b13_tune_space_mog_counts_plan: MoG-MPPI spends "c components x s samples + 1 plan" with
    s = (budget - 1) // c (MogMppiConfig.per_component / rollouts_per_step), and the space offers
    only component counts that leave each component at least two samples (the rule its code
    states, as the SV-MPC knob's does for particles). By hand: at budget 64, 32 components would
    get 63 // 32 = 1 sample each, so the choices are 4, 8 and 16; at budget 32, 31 // 16 = 1 leaves
    4 and 8."""
    from uge_mpc_ros.bench import tune_space
    from uge_mpc_ros.controllers import make_config

    def choices(budget):
        (knob,) = [k for k in tune_space.space("mog_mppi", budget) if k.name == "num_components"]
        return tuple(knob.choices)

    assert choices(64) == (4, 8, 16)
    assert choices(32) == (4, 8)
    for budget in (17, 24, 32, 33, 64, 65, 128, 512, 2048):
        for c in choices(budget):
            config = make_config("mog_mppi", sample_budget=budget, num_components=c)
            assert config.per_component >= 2, (budget, c)
            assert config.rollouts_per_step()[0] <= budget


def test_b13_best_trial_looks_only_at_the_first_trials_completed(monkeypatch):
    """b13_tune_best_beyond_trials: best_trial is "the best of the first ``trials`` completed
    trials": a study extended earlier with more trials must not hand a later trial's setting to an
    equal-budget run of ``trials``."""
    from uge_mpc_ros.bench import tune

    trials = [SimpleNamespace(number=n, value=v) for n, v in ((0, 0.5), (1, 0.6), (2, 0.4), (3, 0.9), (4, 0.95))]
    monkeypatch.setattr(tune, "completed", lambda study: trials)
    assert tune.best_trial(None, 3).number == 1
    assert tune.best_trial(None, 4).number == 3
    assert tune.best_trial(None, 5).number == 4
    assert tune.best_trial(None, 1).number == 0  # only the default


def test_b13_the_part_of_a_step_before_the_command_arrives_follows_the_old_command():
    """b13_sim_late_part_new_command: "the command reaches the plant command_delay s after the
    cycle; until then the plant follows the previous command" (SimConfig). With the paper's plant
    (the command followed instantly) on a straight line, 0.01 s + 0.015 s of delay and a 0.05 s
    model step: the first step moves the truck only 0.05 - 0.025 = 0.025 s at the first command
    (it stood still before), the second the whole 0.05 s, so the first control period moves it
    v0 x 0.075 m, v0 the first published speed."""
    from constant_controller import ConstantCommand

    from uge_mpc_ros.controllers import MppiConfig
    from uge_mpc_ros.plant import PlantConfig
    from uge_mpc_ros.sim.closed_loop import SimConfig, simulate
    from uge_mpc_ros.world import World

    class Forward(ConstantCommand):
        command = (1.0, 0.0)

    world = World.from_dict({"name": "open", "bounds": [0.0, 0.0, 30.0, 20.0], "start": [5.0, 10.0, 0.0],
                             "goals": [[25.0, 10.0]], "goal_radius": 0.25,
                             "obstacles": {"circles": [], "polygons": []}})
    config = SimConfig(time_limit=0.5, plant=PlantConfig.ideal(), cycle_delay=0.01, command_delay=0.015)
    result = simulate(world, Forward(MppiConfig(horizon=20, sample_budget=16)), config=config)
    v0, steer0 = result.commands[0]
    assert v0 > 0.0 and steer0 == 0.0
    x = result.states[:, 0] - 5.0
    assert x[1] == pytest.approx(v0 * 0.025, abs=1e-9)
    assert x[2] == pytest.approx(v0 * 0.075, abs=1e-9)
    assert np.allclose(result.states[:3, 1:], [10.0, 0.0])


def test_b13_paired_report_lost_runs_are_the_base_arrivals_the_other_missed():
    """b13_demo_lost_gained_swapped: per OTHER against BASE, "arrivals with the lost / gained
    runs": lost = runs BASE arrived in and OTHER did not. By hand: BASE arrives in a/0, a/1 and
    b/0, OTHER only in b/0 and c/0 (which BASE missed): lost 2, gained 1."""
    tool = _tool("paired_demo_reports")

    def row(world, seed, outcome):
        return {"world": world, "seed": seed, "outcome": outcome, "monitor_stops": 0,
                "arrival_s": 10.0 if outcome == "arrived" else None, "recoveries": {"no_solution": 0, "hold": 0}}

    runs = (("a", 0), ("a", 1), ("b", 0), ("c", 0))
    base = {k: row(*k, "arrived" if k != ("c", 0) else "timeout") for k in runs}
    other = {k: row(*k, "arrived" if k in (("b", 0), ("c", 0)) else "collided") for k in runs}
    c = tool.compare(base, other)
    assert c["arrived"] == (3, 2)
    assert (c["lost"], c["gained"]) == (2, 1)
    back = tool.compare(other, base)
    assert (back["lost"], back["gained"]) == (1, 2)


def test_b13_at_rest_means_a_step_changes_nothing():
    """b13_plant_at_rest_ignores_steer: at_rest_with is "standing still and the actuators already at
    ``command``: integrating changes nothing". A truck at rest with its wheels straight and a
    steering command is not: the servo turns the wheels (the fake LiDAR node skips the
    integration when at_rest_with holds)."""
    from uge_mpc_ros.plant import ActuatorPlant

    plant = ActuatorPlant(VEHICLE, 0.05, state=np.array([1.0, 2.0, 0.3]))
    steer = np.array([0.0, 0.3])
    assert plant.at_rest_with(np.zeros(2))
    assert not plant.at_rest_with(steer)
    plant.step(steer)
    assert plant.actual[0] == 0.0 and plant.actual[1] > 0.0
    assert np.array_equal(plant.state, [1.0, 2.0, 0.3])  # steering at a standstill moves no pose
    # the property over seeded states: whenever at_rest_with holds, a step changes neither the
    # pose nor the actuators
    rng = np.random.default_rng(13)
    for _ in range(200):
        plant = ActuatorPlant(VEHICLE, 0.05, state=rng.normal(size=3))
        plant.actual = np.array([rng.choice([0.0, 0.5]), rng.choice([0.0, 0.1, -0.2])])
        command = np.array([rng.choice([0.0, 1.0]), rng.choice([0.0, 0.1, -0.2])])
        if plant.at_rest_with(command):
            state, actual = plant.state.copy(), plant.actual.copy()
            plant.step(command)
            assert np.array_equal(plant.state, state) and np.array_equal(plant.actual, actual)


def test_b13_the_test_set_counts_only_best_as_the_runs_the_tuned_setting_won(monkeypatch):
    """b13_tune_summary_pairs_swapped: the test-set comparison is paired on (world, seed), with
    "only_best" the runs the tuned setting arrived in and the default did not. By hand: best
    arrives in w/0, w/1 and w/2, the default in w/2 and w/3: only_best 2, only_default 1, 4 shared."""
    from uge_mpc_ros.bench import tune

    def trial(number, value, default):
        return SimpleNamespace(number=number, value=value, params={"temperature": 0.01 * (number + 1)},
                               user_attrs={"default": default, "overrides": {},
                                           "runs": [{"success": True, "spl": 1.0}]})

    monkeypatch.setattr(tune, "completed", lambda study: [trial(0, 0.5, True), trial(1, 0.8, False)])
    config = SimpleNamespace(trials=2, budget=64)

    def runs(arrived):
        return [{"world": "w", "seed": s, "success": s in arrived, "spl": 0.5 if s in arrived else None}
                for s in range(4)]

    s = tune.summarise(config, "mppi", None, runs({0, 1, 2}), runs({2, 3}))
    assert s["best"]["number"] == 1 and not s["best"]["is_default"]
    paired = s["test"]["paired"]
    assert (paired["only_best"], paired["only_default"], paired["shared"]) == (2, 1, 4)
    assert s["test"]["best"]["successes"] == 3 and s["test"]["default"]["successes"] == 2


# -- navigator path ------------------------------------------------------------------------------
def test_b13_an_estop_release_without_a_stop_keeps_the_warm_start():
    """b13_nav_estop_release_resets_always: set_estop resets the controller when a stop is released
    ("the warm start is as old as the stop"); the node passes the e-stop state on with every e-stop
    message, so a release that ends no stop must keep the warm start."""
    from uge_mpc_ros.navigator import Navigator, NavigatorSettings

    nav = Navigator(NavigatorSettings())
    warm = np.tile([1.0, 0.05], (nav.controller.config.horizon, 1))
    nav.controller.reset(nominal=warm)
    kept = nav.controller.nominal.copy()
    assert np.abs(kept).sum() > 0.0
    for _ in range(3):
        nav.set_estop(False)
        assert np.array_equal(nav.controller.nominal, kept)
    nav.set_estop(True)
    assert np.array_equal(nav.controller.nominal, kept)
    nav.set_estop(False)  # a stop released: standing still
    assert not np.abs(nav.controller.nominal).any()


def test_b13_an_empty_matching_params_section_applies_and_gives_no_values(tmp_path):
    """b13_params_file_empty_section_refused: load_node_params refuses a file that "has no section
    for the node (rcl would ignore it)"; a matching section with an empty mapping is a section
    (rcl applies it: the node keeps its defaults), so it gives no values, not an error."""
    from uge_mpc_ros.params_file import load_node_params

    path = tmp_path / "empty.yaml"
    path.write_text("/**:\n  ros__parameters: {}\n")
    assert load_node_params(path) == {}
    other = tmp_path / "other.yaml"
    other.write_text("some_other_node:\n  ros__parameters: {}\n")
    with pytest.raises(ValueError, match="no section applies"):
        load_node_params(other)


def _gate():
    from uge_mpc_ros.input_gate import GateConfig, InputGate
    from uge_mpc_ros.odometry import TrackConfig

    faults: list[str] = []
    return InputGate(GateConfig(TrackConfig(), stale_timeout=0.5, period=0.1), faults, lambda: None), faults


def test_b13_a_gate_reset_also_forgets_the_odometry_held_for_the_next_cycle():
    """b13_gate_reset_keeps_deferred: reset is "forget the odometry and the queued scans (the
    clock jumped back)": odometry held back beyond the last cycle's horizon is odometry too. After
    a jump back from 10 s to 1 s, the first cycle neither refuses it as future nor plans from it."""
    gate, faults = _gate()
    gate.begin_cycle(10 * NS)
    assert gate.on_odom(10 * NS + 400_000_000, np.zeros(3)) is None  # beyond 10 s + period + skew: held back
    gate.reset()
    gate.begin_cycle(1 * NS)
    assert gate.odom_refused == 0 and not faults
    assert gate.odom.newest is None


def test_b13_with_one_lock_blocked_the_other_still_competes_with_straight_back():
    """b13_recovery_rank_needs_three_ways: the escape "takes the free way back after which the nose
    (one turning radius ahead) is nearest the goal"; with the right-lock arc blocked by a post at
    (0.95, -1.0) (the mirror of test_recovery_steer's), straight back and left lock are free and,
    the goal east, left lock wins (as it does with all three free)."""
    from test_recovery_steer import NORTH, STEER, VEHICLE as V, toward, window

    from uge_mpc_ros.recovery import Recovery

    post = window(lambda x, y: np.hypot(x - 0.95, y + 1.0) < 0.3)
    free = Recovery().held(2 * NS, 1.5, "held", STEER, V, 0.05, NORTH, window(), toward((-6.0, 0.0)))
    assert free.command.tolist() == [-0.5, -V.max_steer]  # goal west: right lock, when free
    blocked = Recovery().held(2 * NS, 1.5, "held", STEER, V, 0.05, NORTH, post, toward((-6.0, 0.0)))
    assert blocked.kind == "reverse" and blocked.command.tolist() == [-0.5, 0.0]  # right blocked: not taken
    action = Recovery().held(2 * NS, 1.5, "held", STEER, V, 0.05, NORTH, post, toward((6.0, 0.0)))
    assert action.kind == "reverse" and action.command.tolist() == [-0.5, V.max_steer]


def test_b13_a_live_stale_timeout_change_reaches_the_input_gate():
    """b13_nav_gate_not_reconfigured: reconfigure takes the settings "from the next cycle on";
    stale_timeout is the age beyond which odometry may not be planned from. Raised from 0.5 s to
    1 s, odometry 0.7 s old is fresh at the next check; lowered to 0.3 s, it is stale."""
    from dataclasses import replace

    from uge_mpc_ros.input_gate import STALE_ODOM
    from uge_mpc_ros.navigator import Navigator, NavigatorSettings

    nav = Navigator(NavigatorSettings())
    assert nav.settings.navigator.stale_timeout == 0.5
    for t, timeout, status in ((1 * NS, 1.0, None), (10 * NS, 0.3, STALE_ODOM)):
        nav.reconfigure(replace(nav.settings, navigator=replace(nav.settings.navigator, stale_timeout=timeout)))
        nav.cycle(t)  # the settings are taken here
        assert nav.settings.navigator.stale_timeout == timeout
        assert nav.gate.on_odom(t, np.zeros(3)) is None
        assert nav.gate.freshness(t + 700_000_000, t + 700_000_000).status == status
