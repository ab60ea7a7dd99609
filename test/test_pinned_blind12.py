"""Regression tests for the twelfth blind mutation round (tools/mutants_blind12.py,
docs/results/mutation_blind12.json): the numerical core and the navigator path.

The list was committed (8f152d2, 07:12:09 UTC) before anything under test/ was read; this file
was written afterwards, kept outside the worktree while the round ran (so that it judged no
mutant of the run), and pins the mutants that survived the suite as it was. Each test asserts a
value worked out by hand or a property the documentation (a docstring, a comment, a help text)
states, and fails on the named mutant.
"""

from __future__ import annotations

import argparse
import socket
from types import SimpleNamespace

import numpy as np
import pytest

from uge_mpc_ros import kernels
from uge_mpc_ros.costmap import Costmap
from uge_mpc_ros.dynamics import VehicleConfig

VEHICLE = VehicleConfig()
NS = 1_000_000_000


# -- numerical core ------------------------------------------------------------------------------
def test_b12_the_default_kernel_threads_share_the_cores_among_the_jobs(monkeypatch):
    """b12_backends_threads_not_shared: ``--threads`` of bench to|mpc defaults to "the cores
    available / --jobs" (its help text): 4 cores and 2 jobs give each worker 2 threads."""
    from uge_mpc_ros.bench import backends

    seen: list[int] = []
    monkeypatch.setattr(kernels, "available_cores", lambda: 4)
    monkeypatch.setattr(kernels, "set_threads", lambda n: seen.append(n) or n)
    args = argparse.Namespace(threads=None, jobs=2, backend="local", address=None)
    assert backends.from_args(args) is None  # local processes
    assert seen == [2]


def test_b12_a_bracketed_ipv6_ray_address_that_listens_is_accepted():
    """b12_backends_ipv6_brackets_kept: check_address takes ``HOST:PORT`` (optionally ``ray://``)
    of a cluster that accepts a TCP connection; an IPv6 host is written in brackets."""
    from uge_mpc_ros.bench import backends

    try:
        server = socket.socket(socket.AF_INET6, socket.SOCK_STREAM)
        server.bind(("::1", 0))
    except OSError:
        pytest.skip("no IPv6 loopback here")
    server.listen(1)
    try:
        port = server.getsockname()[1]
        backends.check_address(f"[::1]:{port}")
        backends.check_address(f"ray://[::1]:{port}")
    finally:
        server.close()


def test_b12_the_top_of_a_knob_range_is_in_the_space():
    """b12_tune_contains_high_open: a knob's range is ``low``..``high`` (Optuna suggests both
    ends): the default with the horizon at 120 or the temperature at 0.1 is a point of the space."""
    from uge_mpc_ros.bench import tune_space

    default = tune_space.default_params("mppi", 512)
    assert tune_space.contains("mppi", 512, default)
    assert tune_space.contains("mppi", 512, {**default, "horizon": 120})
    assert tune_space.contains("mppi", 512, {**default, "temperature": 0.1})
    assert not tune_space.contains("mppi", 512, {**default, "horizon": 130})


def test_b12_set_keys_are_taken_without_their_blanks():
    """b12_parse_overrides_key_unstripped: ``--set KEY=VALUE``; blanks around the key are not part
    of it (a blank key is refused)."""
    from uge_mpc_ros.bench.settings import parse_overrides

    assert parse_overrides(["temperature = 0.01", " horizon=40"]) == {"temperature": 0.01, "horizon": 40}


def test_b12_a_tuning_study_records_its_time_limit_as_an_objective_setting():
    """b12_tune_objective_time_limit_dropped: objective_attrs is "what a trial's value depends on
    besides the parameters (a resumed study must match)": a run judged under another time limit
    is another objective."""
    from uge_mpc_ros.bench import tune

    me = SimpleNamespace(budget=64, train_worlds=(), runs_per_world=1, seed=0, time_limit=3.0, actuator="truck",
                         goal_distance="geodesic", extra={})
    a = tune.TuneConfig.objective_attrs(me, "mppi")
    b = tune.TuneConfig.objective_attrs(replace_ns(me, time_limit=5.0), "mppi")
    assert a["time_limit"] == 3.0 and a != b


def replace_ns(ns: SimpleNamespace, **changes) -> SimpleNamespace:
    return SimpleNamespace(**{**vars(ns), **changes})


def test_b12_a_run_lasts_its_whole_time_limit():
    """b12_sim_time_limit_floor: a run ends at the time limit (0.3 s = 6 model steps of 0.05 s,
    although 0.3 / 0.05 is 5.999999999999999 in floating point): a truck told to stand still
    runs 6 steps, its last state at 0.3 s."""
    from constant_controller import ConstantCommand

    from uge_mpc_ros.controllers import MppiConfig
    from uge_mpc_ros.sim.closed_loop import SimConfig, simulate
    from uge_mpc_ros.world import World

    world = World.from_dict({"name": "open", "bounds": [0.0, 0.0, 20.0, 20.0], "start": [5.0, 10.0, 0.0],
                             "goals": [[15.0, 10.0]], "goal_radius": 0.25,
                             "obstacles": {"circles": [], "polygons": []}})
    agent = ConstantCommand(MppiConfig(horizon=20, sample_budget=16))
    for limit, steps in ((0.3, 6), (0.7, 14), (1.0, 20)):
        result = simulate(world, agent, config=SimConfig(time_limit=limit))
        assert result.reason == "time_limit"
        assert len(result.states) == steps + 1 and result.sim_time_s == pytest.approx(limit), limit


def test_b12_adaptive_choice_averages_seconds_per_unit_of_work():
    """b12_adaptive_rate_not_per_work: AdaptiveChoice keeps "the moving average of seconds per
    unit of work" of each variant. By hand: a call of 100 units of work taking 2 s is 0.02 s per
    unit (the first call of each variant is not counted)."""

    class Clock:
        now = 0.0

        def __call__(self):
            return self.now

    clock = Clock()
    choice = kernels.AdaptiveChoice(clock=clock)

    def kernel():
        clock.now += 2.0

    for _ in range(2):
        choice.run("pairs", 100.0, kernel, kernel, ())  # both calls: the parallel variant first
    stats = choice.stats[("pairs", (100).bit_length())]
    assert stats.rate[1] == pytest.approx(0.02)


def test_b12_the_split_refinement_spends_every_mppi_sample_also_when_odd():
    """b12_uge_refine_split_drops_one: refine=best_and_nominal splits "the samples" between the two
    updates: with 127 MPPI samples the plan spends what rollouts_per_step books, as Alg. 2 does."""
    from uge_mpc_ros.controllers import UgeConfig, UgeMpc
    from uge_mpc_ros.cost import CostConfig
    from uge_mpc_ros.world import World, resolve_world_path

    costmap = Costmap.from_world(World.load(resolve_world_path("to_open")), VEHICLE)
    ctrl = UgeMpc(UgeConfig(seed=3, refine="best_and_nominal", mppi_samples=127), VEHICLE, CostConfig())
    ctrl.reset(ctrl.feasible(np.tile([2.0, 0.0], (ctrl.config.horizon, 1))))
    plan = ctrl.optimise(np.zeros(3), costmap, np.array([-6.0, 0.0]))  # goal behind: an explored particle wins
    assert plan.info["best_particle"] != 0
    assert plan.rollouts == ctrl.config.rollouts_per_step()[0]


def test_b12_tuning_objective_is_rate_plus_spl_over_n_plus_one():
    """b12_tune_objective_tiebreak_weight: "rate + SPL / (n + 1)" (SPL the mean, a failure 0). By
    hand: one success of SPL 0.5 and one failure: 0.5 + 0.25 / 3."""
    from uge_mpc_ros.bench import tune

    records = [{"success": True, "spl": 0.5}, {"success": False, "spl": None}]
    assert tune.objective_value(records) == pytest.approx(0.5 + 0.25 / 3)


def test_b12_best_trial_ties_go_to_the_earlier_trial(monkeypatch):
    """b12_tune_best_trial_later_tie: "ties go to the earlier (the default)"."""
    from uge_mpc_ros.bench import tune

    trials = [SimpleNamespace(number=0, value=0.5), SimpleNamespace(number=1, value=0.7),
              SimpleNamespace(number=2, value=0.7), SimpleNamespace(number=3, value=0.2)]
    monkeypatch.setattr(tune, "completed", lambda study: trials)
    assert tune.best_trial(None, 4).number == 1
    monkeypatch.setattr(tune, "completed", lambda study: [SimpleNamespace(number=0, value=0.5),
                                                          SimpleNamespace(number=1, value=0.5)])
    assert tune.best_trial(None, 2).number == 0


# -- navigator path ------------------------------------------------------------------------------
def test_b12_a_new_capacity_rebounds_the_odometry_history():
    """b12_odom_configure_capacity_ignored: configure takes "new limits; the history is kept
    (re-bounded if its span or capacity changed)"."""
    from uge_mpc_ros.odometry import OdometryTracker, TrackConfig

    odom = OdometryTracker(TrackConfig(capacity=64))
    for k in range(20):
        odom.accept(k * 10_000_000, np.array([0.01 * k, 0.0, 0.0]))
    odom.configure(TrackConfig(capacity=8))
    assert odom.history.capacity == 8 and len(odom.history) <= 8
    for k in range(20, 40):
        odom.accept(k * 10_000_000, np.array([0.01 * k, 0.0, 0.0]))
    assert len(odom.history) <= 8
    assert odom.newest[0] == 390_000_000


def test_b12_a_new_odometry_track_starts_the_progress_window_over():
    """b12_nav_track_restart_progress_kept: a new track (a gap or a confirmed jump: "the vehicle may
    have been moved") voids the navigator's state; the progress checker's is "forget the baseline
    (a new goal, a stop, a gap in the data): the window starts over". A baseline taken before a
    confirmed jump must not make the first check after it, 20 s later, a no_progress."""
    from uge_mpc_ros.navigator import Navigator, NavigatorSettings

    nav = Navigator(NavigatorSettings())
    nav.set_goal(np.array([10.0, 0.0]))
    assert nav.progress.update(0, 10.0) is False  # the baseline: 10 m at 0 s
    for k in range(4):
        nav.on_odom(k * 20_000_000, np.zeros(3), "odom")
    for k in range(4, 4 + nav.gate.odom.config.confirm):  # moved 5 m: a jump, confirmed
        nav.on_odom(k * 20_000_000, np.array([-5.0, 0.0, 0.0]), "odom")
    assert nav.tracks_restarted == 1
    assert nav.progress.update(20 * NS, 15.0) is False


