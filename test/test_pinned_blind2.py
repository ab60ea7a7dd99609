"""Behaviour pinned by the second blind mutation round (tools/mutants_blind2.py, issue 15).

Each test here kills a mutant of that list that survived the whole suite as it was; the mutant's
id is named in the test's docstring. Every test checks the behaviour against an independent
oracle (a closed-form moment, a hand-computed value, a geometric fact), never against output
the code itself recorded, and passes on the unmutated code (checked with ``tools/mutation_blind.py
--list blind2 --only ID --tests test/test_pinned_blind2.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.controllers.log_mppi import lognormal_parameters

from recording import record_rollouts


# -- controllers/log_mppi.py -------------------------------------------------------------------
@pytest.mark.parametrize("mean, variance", [(1.0, 1.0), (2.0, 1.0), (0.5, 0.3), (3.0, 7.0)])
def test_the_textbook_log_normal_factor_has_the_asked_mean_and_variance(mean: float, variance: float) -> None:
    """b2_logmppi_textbook_mean: exp(z), z ~ N(mu, sigma^2), has mean exp(mu + sigma^2 / 2) and
    variance (exp(sigma^2) - 1) exp(2 mu + sigma^2): the textbook parameters must give back the
    mean and variance asked for, at any mean (not only at the default mean 1)."""
    mu, sigma = lognormal_parameters(mean, variance)
    assert math.exp(mu + 0.5 * sigma**2) == pytest.approx(mean, rel=1e-12)
    assert math.expm1(sigma**2) * math.exp(2 * mu + sigma**2) == pytest.approx(variance, rel=1e-12)


def test_log_mppi_textbook_samples_a_factor_of_the_configured_mean() -> None:
    """b2_logmppi_textbook_mean, through the controller: with ln_mean = 2 and ln_variance = 1 the
    sampled factor exp(z) has mean 2 and variance 1 (seeded draw of 200 000; the mean within 5
    standard errors, the variance within 10 %: dividing by the mean instead of its square
    would double it)."""
    controller = make_controller("log_mppi", seed=11, horizon=50, lognormal="textbook", ln_mean=2.0, ln_variance=1.0)
    controller.noise = lambda shape: np.ones(shape + (50, 2))  # isolate the factor exp(z)
    factor = controller.sample_noise(2000).ravel()
    assert abs(factor.mean() - 2.0) < 5 * math.sqrt(1.0 / factor.size)
    assert factor.var() == pytest.approx(1.0, rel=0.1)


# -- input_gate.py -----------------------------------------------------------------------------
def test_held_back_odometry_that_arrived_out_of_order_is_taken_in_stamp_order() -> None:
    """b2_gate_deferred_unsorted: two messages beyond the horizon arrive newest first (a
    reordering transport); at the next cycle both are in the past and must both enter the track
    in stamp order, none refused as out of order."""
    from uge_mpc_ros.input_gate import GateConfig, InputGate
    from uge_mpc_ros.odometry import TrackConfig

    ms = 1_000_000
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    gate.on_odom(0, np.zeros(3))
    gate.begin_cycle(0)  # horizon 0 + 100 ms + 200 ms skew
    assert gate.on_odom(360 * ms, np.array([0.2, 0.0, 0.0])) is None  # held back
    assert gate.on_odom(330 * ms, np.array([0.1, 0.0, 0.0])) is None  # held back, arrived later
    gate.begin_cycle(300 * ms)
    assert gate.odom_refused == 0 and faults == []
    assert gate.odom.history.stamps.tolist() == [0, 330 * ms, 360 * ms]
    assert gate.odom.newest[1].tolist() == [0.2, 0.0, 0.0]


# -- controllers/base.py -----------------------------------------------------------------------
@pytest.mark.parametrize("method", ["mppi", "log_mppi", "mog_mppi", "svmpc", "uge"])
def test_with_one_model_step_per_period_the_command_is_the_first_control(method: str, open_costmap) -> None:
    """b2_base_plan_command_index: the plan executes controls[0]. With hold_steps = 2 (the
    navigator's default) the first two controls are equal, which hides an off-by-one; with one
    model step per period they differ and the command must still be the first."""
    controller = make_controller(method, seed=4, horizon=30, hold_steps=1)
    plan = controller.step(np.array([0.5, -0.3, 0.2]), open_costmap, np.array([4.0, 0.0]))
    assert not np.array_equal(plan.controls[0], plan.controls[1])  # the case that tells them apart
    np.testing.assert_array_equal(plan.command, plan.controls[0])


def test_a_non_finite_sample_cost_gets_weight_zero_and_the_rest_their_softmax() -> None:
    """b2_base_softmax_nan_guard: a NaN (or -inf) cost, e.g. of a rollout that overflowed, gets
    weight 0; the finite ones keep exp(-(J - J_min) / lambda), normalised (hand-computed)."""
    from uge_mpc_ros.controllers.base import softmax_weights

    w = softmax_weights(np.array([1.0, np.nan, 2.0, -np.inf]), 1.0)
    e = math.exp(-1.0)
    np.testing.assert_allclose(w, [1 / (1 + e), 0.0, e / (1 + e), 0.0], rtol=1e-12)


# -- controllers/uge.py ------------------------------------------------------------------------
def _log_sum_exp_score(log_bc: np.ndarray, n: int) -> np.ndarray:
    """-log sum_{n' != i} BC(candidate of particle i, particle n'), written out: (N-1, M)."""
    out = np.empty(log_bc.shape[:2])
    for i in range(n - 1):
        others = [k for k in range(n) if k != i + 1]
        values = log_bc[i][:, others]
        top = values.max(axis=1, keepdims=True)
        out[i] = -(top[:, 0] + np.log(np.exp(values - top).sum(axis=1)))
    return out


def test_separation_scores_every_iteration_against_the_current_particles(open_costmap) -> None:
    """b2_uge_stale_logdet: Alg. 1 written out with the same scripted perturbations: each
    iteration scores the candidates against the particles as they are now (their means,
    covariances and so their determinants, computed afresh here by the numpy reference
    formula), and keeps per particle the candidate of least overlap."""
    from uge_mpc_ros.gaussian import log_bhattacharyya

    n, m, k, horizon = 6, 10, 8, 40
    controller = make_controller("uge", seed=0, horizon=horizon, num_particles=n, iterations=k,
                                 candidates_per_particle=m, mppi_samples=8, sample_budget=1024)
    controller.reset(np.tile([1.5, 0.0], (horizon, 1)))
    rng = np.random.default_rng(0)  # a case where a stale determinant changes a choice
    draws: list[np.ndarray] = []

    def scripted(shape):
        draws.append(rng.normal(size=shape + (horizon, 2)) * controller.noise_std * [1.5, 3.0])
        return draws[-1]

    controller.noise = scripted
    state = np.zeros(3)
    particles, _, _ = controller.separate(state)

    nominal = controller.nominal
    ref = np.empty((n, horizon, 2))
    ref[0] = nominal
    ref[1:] = controller.feasible(nominal + draws[0])
    means, covs = controller.distributions(state, ref)
    rows = np.arange(n - 1)
    for it in range(k):
        cands = controller.feasible(ref[1:, None] + draws[it + 1])
        c_means, c_covs = controller.distributions(state, cands.reshape(-1, horizon, 2))
        c_means, c_covs = c_means.reshape(n - 1, m, -1, 3), c_covs.reshape(n - 1, m, -1, 6)
        log_bc = log_bhattacharyya(c_means[:, :, None], c_covs[:, :, None], means[None, None], covs[None, None])
        best = np.argmax(_log_sum_exp_score(log_bc, n), axis=1)
        ref[1:], means[1:], covs[1:] = cands[rows, best], c_means[rows, best], c_covs[rows, best]
    np.testing.assert_allclose(particles, ref, rtol=0, atol=1e-12)


# -- controllers/mog_mppi.py -------------------------------------------------------------------
def test_each_mog_component_is_updated_by_the_softmax_of_its_own_samples(open_costmap) -> None:
    """b2_mog_softmax_axis: "each component updated as an MPPI": component g's new mean is the
    average of its own samples weighted by exp(-(J - min_g J) / lambda), normalised over its own
    samples (written out here from the recorded samples and their costs)."""
    controller = make_controller("mog_mppi", seed=2, horizon=20, num_components=4, samples_per_component=16,
                                 sample_budget=128)
    inner = controller.model.rollout
    batches = record_rollouts(controller)
    state, goal = np.zeros(3), np.array([4.0, 1.0])
    controller.optimise(state, open_costmap, goal)
    samples = batches[0]  # (G * S, T, 2), the first batch rolled out
    costs = controller.evaluate(inner(state, samples), samples, open_costmap, goal).total.reshape(4, 16)
    weights = np.exp(-(costs - costs.min(axis=1, keepdims=True)) / controller.config.temperature)
    weights /= weights.sum(axis=1, keepdims=True)
    expected = controller.feasible(np.einsum("gs,gstk->gtk", weights, samples.reshape(4, 16, 20, 2)))
    np.testing.assert_allclose(controller.means, expected, rtol=0, atol=1e-9)


# -- navigator.py ------------------------------------------------------------------------------
def test_after_braking_the_controller_plans_from_the_command_actually_published() -> None:
    """b2_nav_no_command_in_effect: the e-stop brakes the published command below the last
    plan's; after the release the next plan must start from what was published (its first
    control reachable from it within one period's rate limits), so the command stage passes
    it unchanged instead of clipping a plan that assumed the old speed."""
    from uge_mpc_ros.controllers import make_config
    from uge_mpc_ros.input_gate import Scan
    from uge_mpc_ros.navigator import DRIVING, E_STOP, Navigator, NavigatorSettings

    ms = 1_000_000
    nav = Navigator(NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60)))
    nav.set_goal(np.array([20.0, 0.0]))
    vehicle, period = nav.settings.vehicle, nav.settings.navigator.period
    ranges = np.full(360, np.inf)

    def cycle(k: int):
        nav.on_odom(100 * k * ms, np.zeros(3))
        nav.on_scan(100 * k * ms, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.15, 10.0))
        return nav.cycle(100 * k * ms + 20 * ms)

    for k in range(8):
        assert cycle(k).status == DRIVING
    before = nav.stage.previous[0]
    assert before > 1.5  # under way
    nav.set_estop(True)
    for k in range(8, 10):
        assert cycle(k).status == E_STOP
    nav.set_estop(False)
    out = cycle(10)
    assert out.status == DRIVING
    published = out.command_in_effect[0]
    assert published < before - 1.0  # the e-stop braked it
    v0 = out.plan.controls[0, 0]
    assert published - vehicle.max_decel * period - 1e-9 <= v0 <= published + vehicle.max_accel * period + 1e-9
    np.testing.assert_allclose(out.command, out.plan.command, rtol=0, atol=1e-12)


def _stuck_navigator(monkeypatch, navigator_config):
    """A navigator on the small UGE settings whose every plan is refused as no solution."""
    from dataclasses import replace

    from uge_mpc_ros.controllers import make_config
    from uge_mpc_ros.navigator import Navigator, NavigatorSettings

    settings = NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60))
    nav = Navigator(replace(settings, navigator=navigator_config))
    nav.set_goal(np.array([5.0, 0.0]))
    monkeypatch.setattr(nav, "_no_solution", lambda plan, costmap: "no solution: test")
    return nav


def _run(nav, t0_ms: int, t1_ms: int, pose=(0.0, 0.0, 0.0), ranges=None) -> list:
    from uge_mpc_ros.input_gate import Scan

    ms = 1_000_000
    ranges = np.full(360, np.inf) if ranges is None else ranges
    out = []
    for t in range(t0_ms, t1_ms, 100):
        nav.on_odom(t * ms, np.array(pose, float))
        nav.on_scan(t * ms, Scan(ranges, -math.pi, 2 * math.pi / 360, 0.15, 10.0))
        out.append(nav.cycle((t + 10) * ms))
    return out


def test_a_truck_without_a_plan_for_longer_than_the_allowance_reports_no_progress(monkeypatch) -> None:
    """b2_nav_pursuing_no_solution: no_solution is still pursuing the goal (the progress checker
    runs through it): 2.5 s without a plan and without recovery (recovery_after 0) is a
    no_progress after the 1 s allowance, reported once."""
    from uge_mpc_ros.navigator import NO_SOLUTION, NavigatorConfig
    from uge_mpc_ros.progress import ProgressConfig

    nav = _stuck_navigator(monkeypatch, NavigatorConfig(recovery_after=0.0, progress=ProgressConfig(time_allowance=1.0)))
    cycles = _run(nav, 100, 2600)
    assert {c.status for c in cycles} == {NO_SOLUTION}
    assert not cycles[5].no_progress and cycles[-1].no_progress
    assert nav.no_progress_events == 1


def test_a_retune_of_the_vehicle_keeps_the_mapped_wall_where_it_is(monkeypatch) -> None:
    """b2_nav_retune_map_origin: a vehicle parameter change keeps the map's evidence (same grid)
    and its place in the world: after the truck moved 1 m the wall mapped before stays at its
    world position (scrolled with the window), not 1 m further."""
    from dataclasses import replace

    from uge_mpc_ros.controllers import make_config
    from uge_mpc_ros.navigator import DRIVING, Navigator, NavigatorSettings

    nav = Navigator(NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60)))
    nav.set_goal(np.array([0.0, 8.0]))
    wall = np.full(360, np.inf)
    wall[170:191] = 3.0  # 3 m ahead of the LiDAR, 0.25 m ahead of the axle: x = 3.25
    assert _run(nav, 0, 100, ranges=wall)[-1].status == DRIVING
    costmap = nav.map.costmap()
    assert costmap.point_cost(3.27, 0.02) >= 1.0
    nav.reconfigure(replace(nav.settings, vehicle=replace(nav.settings.vehicle, max_accel=2.5)))
    blind = np.full(360, np.nan)  # no valid beam: the map scrolls but learns nothing
    _run(nav, 100, 200, pose=(1.0, 0.0, 0.0), ranges=blind)
    assert nav.settings.vehicle.max_accel == 2.5
    costmap = nav.map.costmap()
    assert costmap.point_cost(3.27, 0.02) >= 1.0  # the wall, where it was
    assert costmap.point_cost(4.27, 0.02) < 1.0  # not shifted with the truck


# -- recovery.py -------------------------------------------------------------------------------
def test_a_recovery_under_way_checks_only_the_rest_of_its_way_back() -> None:
    """b2_rec_remaining_horizon: backing up 1 s at 0.3 m/s from x = 0, with a wall behind that
    the whole 0.3 m of the recovery stays clear of; 0.8 s later (at x = -0.24) the way still to
    go (0.2 s, to x = -0.30) is free, so it keeps reversing; checking the full 1 s again (to
    x = -0.54, which would touch the wall) would call it stuck."""
    from uge_mpc_ros.costmap import CircleFootprint, Costmap
    from uge_mpc_ros.dynamics import VehicleConfig
    from uge_mpc_ros.recovery import Recovery, RecoveryConfig

    vehicle = VehicleConfig(v_min=-1.0, allow_reverse=True)
    occupied = np.zeros((80, 80), bool)  # 4 x 4 m at 5 cm, origin (-2, -2)
    occupied[:, 16:24] = True  # x in [-1.2, -0.8)
    costmap = Costmap(occupied, 0.05, (-2.0, -2.0), CircleFootprint.covering(vehicle), outside_cost=0.0)
    # The geometry the test relies on (checked, not assumed):
    assert not costmap.collides(np.array([[x, 0.0, 0.0] for x in np.linspace(-0.30, 0.0, 31)])).any()
    assert costmap.collides(np.array([-0.54, 0.0, 0.0]))
    config = RecoveryConfig(after_s=0.1, reverse_s=1.0, speed=0.3, attempts=2)
    recovery, ns = Recovery(), 1_000_000_000
    assert recovery.no_solution(0, config, vehicle, 0.05, np.zeros(3), costmap).kind == "wait"
    start = recovery.no_solution(ns // 10, config, vehicle, 0.05, np.zeros(3), costmap)
    assert start.kind == "reverse" and start.command.tolist() == [-0.3, 0.0]
    later = recovery.no_solution(9 * ns // 10, config, vehicle, 0.05, np.array([-0.24, 0.0, 0.0]), costmap)
    assert later.kind == "reverse", later.note


# -- cost_to_go.py -----------------------------------------------------------------------------
def test_the_field_lookup_interpolates_a_plane_exactly() -> None:
    """b2_ctg_bilinear_swap: bilinear interpolation between cell centres reproduces a plane
    a x + b y exactly, so a lookup off the cell centres must give a x + b y (with a != b the
    two axes' weights cannot be exchanged)."""
    from uge_mpc_ros import cost_to_go as ctg

    res, origin = 0.1, np.array([-1.0, -2.0])
    height, width = 30, 40
    xs = origin[0] + (np.arange(width) + 0.5) * res
    ys = origin[1] + (np.arange(height) + 0.5) * res
    values = 3.0 * xs[None, :] + 0.5 * ys[:, None] + 10.0
    field = ctg.GoalField(np.array([9.0, 9.0]), values, np.ones(values.shape, bool), ctg.OK, origin, res)
    points = np.array([[0.33, -0.71, 0.0], [1.07, -1.12, 0.0], [-0.52, 0.48, 0.0]])
    np.testing.assert_allclose(field.distance(points), 3.0 * points[:, 0] + 0.5 * points[:, 1] + 10.0, rtol=1e-12)


# -- bench/tables.py ---------------------------------------------------------------------------
def test_the_mean_arrival_time_is_over_the_arrivals_only() -> None:
    """b2_tables_time_all_rows: Table II's mean time (the summary's "time", drawn by
    bench/figures.py and printed for summaries without the times) is over the successes: three
    arrivals at 10, 20 and 40 s and a failure at the 60 s limit give 70 / 3 s, not 130 / 4."""
    from uge_mpc_ros.bench.tables import mpc_summary

    trials = [{"world": "mpc_1", "method": "mppi", "success": True, "reason": "goal", "sim_time_s": t}
              for t in (10.0, 20.0, 40.0)] + [{"world": "mpc_1", "method": "mppi", "success": False,
                                                "reason": "time_limit", "sim_time_s": 60.0}]
    summary = mpc_summary(trials)
    for key in (("all", "mppi"), ("mpc_1", "mppi")):
        assert summary[key]["time"] == pytest.approx(70.0 / 3)
        assert summary[key]["times"] == [10.0, 20.0, 40.0] and summary[key]["sr"] == 0.75
