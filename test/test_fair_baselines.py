"""Each baseline as its reference implementation configures it (issue 10): the unperturbed
sample per method, log-MPPI's two log-normal parameterisations, SV-MPC executing a sequence it
scored, MoG-MPPI's components covering the control range, and every setting reaching the ROS
parameters and the benchmarks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.bench.settings import describe, method_settings
from uge_mpc_ros.controllers import METHODS, Controller, make_config, make_controller
from uge_mpc_ros.controllers.log_mppi import authors_parameters, lognormal_parameters
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import Costmap
from uge_mpc_ros.ros.params import SPEC_BY_NAME, settings_from_values
from uge_mpc_ros.trajopt import TO_SETTINGS, TO_VEHICLE, straight_nominal

from recording import record_rollouts

GOAL = np.array([4.0, 2.0])
START = np.zeros(3)
# What each reference does with the unperturbed mean (docs/algorithms-notes.md names the code).
REFERENCE_INCLUDE_NOMINAL = {"mppi": False, "log_mppi": True, "mog_mppi": False, "svmpc": False, "uge": True}


def test_include_nominal_defaults_are_the_references() -> None:
    for method in METHODS:
        assert make_config(method).include_nominal is REFERENCE_INCLUDE_NOMINAL[method], method
        assert make_config(method, include_nominal=not REFERENCE_INCLUDE_NOMINAL[method]).include_nominal \
            is not REFERENCE_INCLUDE_NOMINAL[method]  # still an option


@pytest.mark.parametrize("method", ["mppi", "log_mppi", "mog_mppi", "svmpc"])
@pytest.mark.parametrize("include", [False, True])
def test_include_nominal_decides_whether_an_unperturbed_sequence_is_rolled_out(
        method: str, include: bool, open_costmap: Costmap) -> None:
    """Off: no sampled sequence equals the mean it was drawn around; on: one per mean does."""
    controller = make_controller(method, seed=3, horizon=20, include_nominal=include)
    controller.reset(straight_nominal(20))
    means = {"mog_mppi": "means", "svmpc": "particles"}.get(method)
    centres = getattr(controller, means).copy() if means else controller.nominal[None].copy()
    batches = record_rollouts(controller)
    controller.optimise(START, open_costmap, GOAL)
    samples = batches[0]  # the first batch is the samples (the plan and scored particles follow)
    hits = sum(int(np.any(np.all(samples == c, axis=(1, 2)))) for c in centres)
    assert hits == (len(centres) if include else 0)


@pytest.mark.parametrize("mode, expected", [
    ("authors", authors_parameters((1.0, math.radians(10.0)))),
    ("textbook", lognormal_parameters(1.0, 1.0)),
])
def test_log_mppi_samples_the_intended_log_space_moments(mode: str, expected: tuple[float, float]) -> None:
    """log|eps / n| of the noise log-MPPI actually samples is z ~ N(mu_ln, sigma_ln^2): its
    moments on a seeded draw match the intended ones within 5 standard errors."""
    controller = make_controller("log_mppi", seed=7, horizon=50, lognormal=mode)
    assert controller.config.log_space_parameters == pytest.approx(expected)
    controller.noise = lambda shape: np.ones(shape + (50, 2))  # isolate the factor exp(z)
    z = np.log(controller.sample_noise(2000)).ravel()  # 200 000 draws
    mu, sigma = expected
    se_mean, se_std = sigma / math.sqrt(z.size), sigma / math.sqrt(2 * z.size)
    assert abs(z.mean() - mu) < 5 * se_mean
    assert abs(z.std() - sigma) < 5 * se_std


def test_log_mppi_parameterisations_are_the_documented_numbers() -> None:
    """The authors' Normal2LogN(0, mean(std_n)) moments read as log-space parameters: (1.341,
    1.199) at Sigma_u = (1.0, 10 deg), a x16 standard deviation; the textbook factor of mean 1
    and variance 1: (-0.347, 0.833), a x1.41 standard deviation."""
    authors = make_config("log_mppi").log_space_parameters
    textbook = make_config("log_mppi", lognormal="textbook").log_space_parameters
    assert authors == pytest.approx((1.3413, 1.1990), abs=1e-4)
    assert textbook == pytest.approx((-0.3466, 0.8326), abs=1e-4)
    for (mu, sigma), std_ratio in ((authors, 16.1), (textbook, 1.414)):
        assert math.sqrt(math.exp(2 * mu + 2 * sigma**2)) == pytest.approx(std_ratio, rel=1e-2)
    with pytest.raises(ValueError, match="lognormal"):
        make_config("log_mppi", lognormal="other")


def test_svmpc_executes_the_cheapest_updated_particle_it_rolled_out(open_costmap: Costmap) -> None:
    controller = make_controller("svmpc", seed=5, horizon=30, num_particles=4, sample_budget=64)
    controller.reset(straight_nominal(30))
    batches = record_rollouts(controller)
    plan = controller.optimise(START, open_costmap, GOAL)
    scored = batches[-2]  # the updated particles, rolled out before the plan
    np.testing.assert_array_equal(scored, controller.particles)
    states = controller.model.rollout(START, scored)
    costs = controller.evaluate(states, scored, open_costmap, GOAL).total
    np.testing.assert_array_equal(plan.controls, scored[np.argmin(costs)])
    assert plan.cost == pytest.approx(costs.min())
    assert plan.rollouts == controller.config.rollouts_per_step()[0] == 4 * 14 + 4 + 1  # (64 - 1 - 4) // 4 samples each


def test_svmpc_mixture_prior_is_inert_with_one_svgd_step(open_costmap: Costmap) -> None:
    """Why "none" is the default: at the default 80-step horizon and 16 particles, the mixture
    centred on the particles it is evaluated at has a negligible gradient (responsibilities of
    the other components ~exp(-D) in D = 160 whitened dimensions), so both settings move the
    particles alike (measured: 4e-8 apart after 3 steps; at a 30-step horizon, 3e-3)."""
    particles = []
    for prior in ("none", "mixture"):
        controller = make_controller("svmpc", seed=2, prior=prior)
        controller.reset(straight_nominal(controller.config.horizon))
        controller.step(START, open_costmap, GOAL)
        particles.append(controller.particles.copy())
    np.testing.assert_allclose(particles[0], particles[1], atol=1e-6)
    with pytest.raises(ValueError, match="prior"):
        make_config("svmpc", prior="gaussian")


def end_points(controller: Controller) -> np.ndarray:
    return controller.model.rollout(START, controller.means)[:, -1]


def test_mog_components_cover_the_control_range() -> None:
    """range: the warm start plus components ending on both sides and behind the start; spread
    (the old initialisation) stays in a tube around the warm start."""
    ends = {}
    for init in ("range", "spread"):
        controller = make_controller("mog_mppi", TO_VEHICLE, seed=1, init=init, **TO_SETTINGS)
        nominal = straight_nominal(controller.config.horizon)
        controller.reset(nominal)
        np.testing.assert_array_equal(controller.means[0], controller.feasible(nominal))
        ends[init] = end_points(controller)
    wide, narrow = ends["range"], ends["spread"]
    assert np.ptp(wide[:, 1]) > 10.0 and wide[:, 0].min() < 0.0  # both sides, and behind
    assert np.ptp(narrow[:, 1]) < 1.0  # the check above can fail
    steer = make_controller("mog_mppi", TO_VEHICLE, **TO_SETTINGS)
    steer.reset(straight_nominal(steer.config.horizon))
    assert steer.means[1:, 0, 1].min() == pytest.approx(-TO_VEHICLE.max_steer)
    assert steer.means[1:, 0, 1].max() == pytest.approx(TO_VEHICLE.max_steer)
    with pytest.raises(ValueError, match="init"):
        make_config("mog_mppi", init="grid")


def test_settings_reach_the_ros_parameters() -> None:
    for method, default in REFERENCE_INCLUDE_NOMINAL.items():
        assert SPEC_BY_NAME[f"{method}.include_nominal"].default is default
    assert "include_nominal" not in SPEC_BY_NAME  # one default per method, not one for all
    settings = settings_from_values({"method": "mppi", "mppi.include_nominal": True})
    assert settings.controller.include_nominal is True
    for method, name, value in (("log_mppi", "lognormal", "textbook"), ("mog_mppi", "init", "spread"),
                                ("svmpc", "prior", "mixture"), ("uge", "selection", "euclidean")):
        assert getattr(settings_from_values({"method": method, f"{method}.{name}": value}).controller, name) == value
    with pytest.raises(ValueError, match="selection"):
        settings_from_values({"method": "uge", "uge.selection": "closest"})


def test_bench_overrides_can_target_one_method() -> None:
    overrides = {"uge.selection": "random", "mppi.include_nominal": True, "temperature": 0.01}
    assert method_settings("uge", 512, overrides=overrides)["selection"] == "random"
    mppi = method_settings("mppi", 512, overrides=overrides)
    assert mppi["include_nominal"] is True and "selection" not in mppi and mppi["temperature"] == 0.01
    with pytest.raises(ValueError, match="not a method"):
        method_settings("uge", 512, overrides={"dwa.selection": "random"})
    with pytest.raises(ValueError, match="unknown setting"):
        method_settings("mppi", 512, overrides={"selection": "random"})  # unprefixed: every method


def test_results_record_every_setting_a_method_ran_with() -> None:
    assert describe("mppi", 512)["config"]["include_nominal"] is False
    assert describe("log_mppi", 512)["config"]["lognormal"] == "authors"
    uge = describe("uge", 512, {"uge.selection": "random"})
    assert uge["config"]["selection"] == "random" and uge["config"]["noise_std"] == [1.0, math.radians(10.0)]
    assert "seed" not in uge["config"] and uge["rollouts_per_step"] == 493


def test_parameters_of_bags_recorded_before_issue_10_replay_the_old_behaviour() -> None:
    """Old bags carry one common ``include_nominal`` and none of the new settings: they map onto
    the method's own parameter and the old behaviour (test_ros_replay.py replays such bags)."""
    old = {"include_nominal": True}
    assert settings_from_values({**old, "method": "mppi"}).controller.include_nominal is True
    uge = settings_from_values({**old, "method": "uge"}).controller
    assert uge.include_nominal is True and uge.selection == "hellinger_sum"
    assert settings_from_values({**old, "method": "log_mppi"}).controller.lognormal == "textbook"
    assert settings_from_values({**old, "method": "mog_mppi"}).controller.init == "spread"
    assert settings_from_values({**old, "method": "svmpc", "svmpc.prior": "none"}).controller.prior == "none"
    assert settings_from_values({"method": "uge"}).controller.selection == "hellinger"  # new bags, new defaults
