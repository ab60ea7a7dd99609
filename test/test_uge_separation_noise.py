"""UGE's separation noise (uge.separation_noise / separation_gain / separation_tau): each shape has
the statistics it claims, the defaults are today's noise (the same stream), bad values are refused
with a reason, and correlated noise turns candidates round where white noise does not."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.controllers import UgeConfig, UgeMpc
from uge_mpc_ros.controllers.shaped_noise import shaped_noise
from uge_mpc_ros.trajopt import TO_SETTINGS, TO_VEHICLE, straight_nominal

STD = np.array([1.0, math.radians(10.0)])
T, DT = 80, 0.05


def white(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).standard_normal((n, T, 2))


def lag1_correlation(x: np.ndarray, t: int) -> float:
    """Across samples: corr(x[:, t], x[:, t + 1]) per component, averaged."""
    return float(np.mean([np.corrcoef(x[:, t, j], x[:, t + 1, j])[0, 1] for j in range(2)]))


def test_control_shape_is_white_with_the_given_std() -> None:
    noise = shaped_noise(white(20000), "control", STD, DT, 1.0)
    np.testing.assert_allclose(noise.std(axis=0).mean(axis=0), STD, rtol=0.02)
    assert abs(lag1_correlation(noise, 40)) < 0.03


def test_rate_shape_is_a_random_walk_ending_at_the_std() -> None:
    noise = shaped_noise(white(20000), "rate", STD, DT, 1.0)
    sd = noise.std(axis=0)  # (T, 2)
    np.testing.assert_allclose(sd[-1], STD, rtol=0.03)
    np.testing.assert_allclose(sd[T // 4 - 1], STD * math.sqrt(0.25), rtol=0.03)  # std ~ sqrt(t / T)
    steps = np.diff(noise, axis=-2)  # independent increments
    np.testing.assert_allclose(steps.std(axis=0).mean(axis=0), STD / math.sqrt(T), rtol=0.02)
    assert abs(lag1_correlation(steps, 40)) < 0.03
    # The mean over the horizon (what sets the heading): std ~ STD / sqrt(3), not STD / sqrt(T).
    np.testing.assert_allclose(noise.mean(axis=-2).std(axis=0), STD / math.sqrt(3), rtol=0.05)


@pytest.mark.parametrize("tau", [0.25, 1.0, 4.0])
def test_lowpass_shape_is_stationary_with_its_correlation_time(tau: float) -> None:
    noise = shaped_noise(white(20000), "lowpass", STD, DT, tau)
    sd = noise.std(axis=0)
    for t in (0, T // 2, T - 1):  # the same std at every step, from the first
        np.testing.assert_allclose(sd[t], STD, rtol=0.03)
    a = math.exp(-DT / tau)
    assert lag1_correlation(noise, 0) == pytest.approx(a, abs=0.02)
    assert lag1_correlation(noise, 60) == pytest.approx(a, abs=0.02)
    assert np.mean([np.corrcoef(noise[:, 10, j], noise[:, 30, j])[0, 1] for j in range(2)]) == pytest.approx(
        a ** 20, abs=0.03)


def test_shapes_transform_the_draw_without_touching_it() -> None:
    draw = white(3)
    kept = draw.copy()
    for shape in ("control", "rate", "lowpass"):
        shaped_noise(draw, shape, STD, DT, 1.0)
    np.testing.assert_array_equal(draw, kept)
    with pytest.raises(ValueError, match="must be one of control, rate, lowpass"):
        shaped_noise(draw, "pink", STD, DT, 1.0)


def controller(**settings) -> UgeMpc:
    c = UgeMpc(UgeConfig(**{"seed": 7, **TO_SETTINGS, **settings}), TO_VEHICLE)
    c.reset(straight_nominal(c.config.horizon))
    return c


def test_defaults_are_the_method_noise_from_the_same_stream() -> None:
    a, b = controller(), controller()
    np.testing.assert_array_equal(a.separation_noise((5,)), b.noise((5,)))
    # "method" follows noise_space: the rate shape of shaped_noise is the base class's rate noise.
    a, b = controller(noise_space="rate"), controller(noise_space="control", separation_noise="rate")
    np.testing.assert_allclose(a.separation_noise((5,)), b.separation_noise((5,)), rtol=1e-12, atol=1e-15)


def test_gain_scales_the_std_and_follows_the_progress_boost() -> None:
    c = controller(separation_noise="rate", separation_gain=(2.0, 3.0))
    noise = c.separation_noise((4000,))
    np.testing.assert_allclose(noise[:, -1].std(axis=0), STD * [2.0, 3.0], rtol=0.05)
    c.set_progress_boost(noise_gain=2.0)
    noise = c.separation_noise((4000,))
    np.testing.assert_allclose(noise[:, -1].std(axis=0), STD * [4.0, 6.0], rtol=0.05)


def test_shaped_separation_does_not_touch_the_mppi_noise() -> None:
    """The final MPPI update keeps the method's noise_std / noise_space: ``noise`` is unchanged."""
    a, b = controller(), controller(separation_noise="lowpass", separation_gain=(1.0, 3.0))
    np.testing.assert_array_equal(a.noise((3,)), b.noise((3,)))


@pytest.mark.parametrize("settings", [dict(separation_noise="control", separation_gain=(1.0, 2.5)),
                                      dict(separation_noise="rate", separation_gain=(1.0, 3.0))])
def test_fused_and_plain_candidate_paths_agree(settings: dict) -> None:
    """The one-pass kernel gets the separation's std (control shape), the plain path the shaped
    noise: both separate the same particles from the same seed."""
    fused = controller(**settings)
    plain = controller(**settings)
    plain.model.feasible_distributions = None  # the path of a model without the fused kernel
    p1, m1, _ = fused.separate(np.zeros(3))
    p2, m2, _ = plain.separate(np.zeros(3))
    np.testing.assert_allclose(p1, p2, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(m1, m2, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("settings, reason", [
    (dict(separation_noise="pink"), "separation_noise='pink' must be one of method, control, rate, lowpass"),
    (dict(separation_gain=(0.0, 1.0)), r"separation_gain=\(0.0, 1.0\) must be two multiples of noise_std"),
    (dict(separation_gain=(1.0, float("nan"))), "must be two multiples of noise_std in"),
    (dict(separation_gain=(1.0, 101.0)), r"in \(0, 100\]"),
    (dict(separation_gain=(1.0,)), "must be two multiples"),
    (dict(separation_gain="2"), "separation_gain='2' must be two multiples"),
    (dict(separation_gain=(1.0, "3")), "must be two multiples"),
    (dict(separation_gain=None), "separation_gain=None must be two multiples"),
    (dict(separation_tau="1"), "separation_tau='1' must be a positive number of seconds"),
    (dict(separation_tau=0.0), "separation_tau=0.0 must be a positive number of seconds"),
    (dict(separation_tau=float("inf")), "separation_tau=inf must be a positive"),
])
def test_bad_values_are_refused_with_a_reason(settings: dict, reason: str) -> None:
    with pytest.raises(ValueError, match=reason):
        UgeConfig(**settings)


def initial_headings(seed: int, **settings) -> np.ndarray:
    """|heading| (deg) after the 4 s horizon of the 15 initial particles (Alg. 1's first draw,
    no separation iteration) around the straight 0.5 m/s warm start."""
    c = controller(seed=seed, num_particles=16, separation=False, **settings)
    _, means, _ = c.separate(np.zeros(3))
    return np.degrees(np.abs(means[1:, -1, 2]))


def test_correlated_noise_turns_initial_candidates_round_where_white_noise_does_not() -> None:
    """The failure it is for: the heading follows the mean steering, whose std under white noise
    is 10 deg / sqrt(80). Measured (seeds 0-9): white <= 20 deg on every particle; the random
    walk reaches 60-126 deg on every seed, > 90 deg on 4 seeds; lowpass (tau 1 s) 63-142 deg."""
    white_max = [initial_headings(s).max() for s in range(10)]
    assert max(white_max) < 30.0
    for shape in ("rate", "lowpass"):
        shaped_max = np.array([initial_headings(s, separation_noise=shape).max() for s in range(10)])
        assert shaped_max.min() > 45.0, shape
        assert (shaped_max > 90.0).sum() >= 2, shape


@pytest.mark.parametrize("seed", [0, 1, 2, 4, 5])
def test_rate_space_uge_turns_round_in_the_cluttered_world(seed: int) -> None:
    """Table I's hand-made cluttered world, goal (-6, 0) behind the robot, budget 2048: seeds on
    which UGE-MPC with its default white noise failed after 100 iterations (docs/results/
    table1_fair_2048). With ``noise_space=rate`` (separation and MPPI update in rate space) each is
    solved, and the solution is checked against the exact world geometry."""
    from uge_mpc_ros.bench.settings import method_settings
    from uge_mpc_ros.bench.to import TO_LAMBDA_OBS
    from uge_mpc_ros.controllers import make_controller
    from uge_mpc_ros.cost import CostConfig
    from uge_mpc_ros.costmap import Costmap
    from uge_mpc_ros.dynamics import VehicleConfig
    from uge_mpc_ros.trajopt import optimise_to_goal
    from uge_mpc_ros.world import World, resolve_world_path

    world = World.load(resolve_world_path("to_cluttered"))
    costmap = Costmap.from_world(world, VehicleConfig())
    goal = np.asarray(world.goals[3], dtype=float)
    assert np.allclose(goal, [-6.0, 0.0])
    cost = CostConfig(lambda_obs=TO_LAMBDA_OBS)
    settings = {**TO_SETTINGS, **method_settings("uge", 2048, seed, overrides={"noise_space": "rate"})}
    result = optimise_to_goal(make_controller("uge", TO_VEHICLE, cost, **settings), costmap, world.start, goal,
                              max_iters=100)
    assert result.success
    states = result.plan.states
    in_goal = np.hypot(*(states[:, :2] - goal).T) <= cost.goal_radius
    assert not world.footprint_collides(states[: np.argmax(in_goal) + 1], VehicleConfig()).any()
