"""Gaussian trajectory distributions: Bhattacharyya / Hellinger and covariance propagation.

Everything is checked against computations written here from scratch: the Bhattacharyya
coefficient in precision form (a different derivation from the core's covariance form), a
Monte-Carlo estimate of BC = E_p[sqrt(q/p)], and the plain covariance recursion with
finite-difference Jacobians of the model step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import block_diag
from scipy.stats import multivariate_normal

from uge_mpc_ros.controllers import UgeConfig, UgeMpc
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.gaussian import (
    hellinger_sq,
    log_bhattacharyya,
    log_bhattacharyya_dense,
    pairwise_log_bhattacharyya,
    propagate_covariances,
    propagate_covariances_recursive,
    to_matrix,
    trajectory_covariances,
)

# Order of the six stored covariance entries (gaussian.py's documented layout).
SIX = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def random_spd(rng: np.random.Generator, dim: int) -> np.ndarray:
    """A random, reasonably conditioned symmetric positive-definite matrix."""
    a = rng.standard_normal((dim, dim))
    return a @ a.T + 0.2 * dim * np.eye(dim)


def to_six(matrix: np.ndarray) -> np.ndarray:
    """(..., 3, 3) -> (..., 6), written independently of gaussian.to_matrix."""
    return np.stack([matrix[..., i, j] for i, j in SIX], axis=-1)


def log_bc_precision_form(mu_a: np.ndarray, cov_a: np.ndarray, mu_b: np.ndarray, cov_b: np.ndarray) -> float:
    """log of the integral of sqrt(p q), by completing the square in the precision matrices.

    sqrt(p q) = (2 pi)^(-d/2) |Sa|^(-1/4) |Sb|^(-1/4) exp(-1/4 [(x-a)'Pa(x-a) + (x-b)'Pb(x-b)]);
    with P = (Pa + Pb)/2 and m = P^-1 (Pa a + Pb b)/2 the exponent is -1/2 (x-m)'P(x-m) - c,
    c = 1/4 (a'Pa a + b'Pb b) - 1/2 m'P m, and the Gaussian integral gives (2 pi)^(d/2) |P|^(-1/2).
    """
    p_a, p_b = np.linalg.inv(cov_a), np.linalg.inv(cov_b)
    p = 0.5 * (p_a + p_b)
    m = np.linalg.solve(p, 0.5 * (p_a @ mu_a + p_b @ mu_b))
    c = 0.25 * (mu_a @ p_a @ mu_a + mu_b @ p_b @ mu_b) - 0.5 * m @ p @ m
    logdet = lambda s: float(np.sum(np.log(np.linalg.eigvalsh(s))))  # noqa: E731
    return -0.25 * logdet(cov_a) - 0.25 * logdet(cov_b) - 0.5 * logdet(p) - c


# --- closed form ------------------------------------------------------------------------------
@pytest.mark.parametrize("dim", [1, 2, 3, 6, 12])
def test_dense_closed_form_matches_precision_form(dim: int) -> None:
    rng = np.random.default_rng(100 + dim)
    for _ in range(20):
        mu_a, mu_b = rng.standard_normal(dim), rng.standard_normal(dim)
        cov_a, cov_b = random_spd(rng, dim), random_spd(rng, dim)
        expected = log_bc_precision_form(mu_a, cov_a, mu_b, cov_b)
        assert log_bhattacharyya_dense(mu_a, cov_a, mu_b, cov_b) == pytest.approx(expected, rel=1e-9, abs=1e-12)
        assert expected <= 1e-12  # BC <= 1


def test_per_step_formula_matches_dense_on_random_3x3_blocks() -> None:
    rng = np.random.default_rng(7)
    for _ in range(50):
        cov_a, cov_b = random_spd(rng, 3), random_spd(rng, 3)
        mu_a, mu_b = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)  # |dtheta| < pi: no wrapping
        got = log_bhattacharyya(mu_a[None], to_six(cov_a)[None], mu_b[None], to_six(cov_b)[None])
        assert got == pytest.approx(log_bc_precision_form(mu_a, cov_a, mu_b, cov_b), rel=1e-9, abs=1e-12)


def test_per_step_factorisation_equals_stacked_block_diagonal() -> None:
    """Sum over steps of the (T+1, 3)/(T+1, 6) formula == one dense 3(T+1)-dim Gaussian."""
    rng = np.random.default_rng(11)
    steps = 7
    for _ in range(10):
        blocks_a = [random_spd(rng, 3) for _ in range(steps)]
        blocks_b = [random_spd(rng, 3) for _ in range(steps)]
        mu_a, mu_b = rng.uniform(-1, 1, (steps, 3)), rng.uniform(-1, 1, (steps, 3))
        got = log_bhattacharyya(mu_a, to_six(np.array(blocks_a)), mu_b, to_six(np.array(blocks_b)))
        dense_a, dense_b = block_diag(*blocks_a), block_diag(*blocks_b)
        expected = log_bc_precision_form(mu_a.ravel(), dense_a, mu_b.ravel(), dense_b)
        assert got == pytest.approx(expected, rel=1e-9)
        core_dense = log_bhattacharyya_dense(mu_a.ravel(), dense_a, mu_b.ravel(), dense_b)
        assert core_dense == pytest.approx(expected, rel=1e-9)


def test_broadcasting_and_precomputed_logdets_match_pairwise_calls() -> None:
    """The (candidates x particles) broadcast used by UGE gives the pairwise values."""
    rng = np.random.default_rng(3)
    steps, n_a, n_b = 5, 4, 3
    cov_a = to_six(np.array([[random_spd(rng, 3) for _ in range(steps)] for _ in range(n_a)]))
    cov_b = to_six(np.array([[random_spd(rng, 3) for _ in range(steps)] for _ in range(n_b)]))
    mu_a, mu_b = rng.uniform(-1, 1, (n_a, steps, 3)), rng.uniform(-1, 1, (n_b, steps, 3))
    table = log_bhattacharyya(mu_a[:, None], cov_a[:, None], mu_b[None], cov_b[None])
    logdet = lambda c: np.log(np.linalg.det(to_matrix(c)))  # noqa: E731
    table_ld = log_bhattacharyya(mu_a[:, None], cov_a[:, None], mu_b[None], cov_b[None],
                                 logdet_a=logdet(cov_a)[:, None], logdet_b=logdet(cov_b)[None])
    assert table.shape == (n_a, n_b)
    for i in range(n_a):
        for k in range(n_b):
            single = log_bhattacharyya(mu_a[i], cov_a[i], mu_b[k], cov_b[k])
            assert table[i, k] == pytest.approx(single, rel=1e-12)
            assert table_ld[i, k] == pytest.approx(single, rel=1e-9)


def test_pairwise_table_used_by_uge_matches_independent_dense_values() -> None:
    """pairwise_log_bhattacharyya (compiled when numba is there) on (G, M) x N trajectories,
    headings up to a few turns apart, against the precision form on the block-diagonal Gaussians."""
    rng = np.random.default_rng(13)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = random_controls(rng, model, 7, 20)
    states = model.rollout(np.array([0.0, 0.0, 0.5]), controls)
    covs = trajectory_covariances(states, controls, model.dt, np.array([0.05, 0.05, 0.002]))
    c_means, c_covs = states[:4].reshape(2, 2, 21, 3), covs[:4].reshape(2, 2, 21, 6)
    means, p_covs = states[4:], covs[4:]
    table = pairwise_log_bhattacharyya(c_means, c_covs, means, p_covs)
    assert table.shape == (2, 2, 3)
    for g in range(2):
        for m in range(2):
            for n in range(3):
                d = c_means[g, m] - means[n]
                d[:, 2] = np.angle(np.exp(1j * d[:, 2]))  # the heading difference, wrapped
                expected = log_bc_precision_form(d.ravel(), block_diag(*to_matrix(c_covs[g, m])),
                                                 np.zeros(d.size), block_diag(*to_matrix(p_covs[n])))
                assert table[g, m, n] == pytest.approx(expected, rel=1e-9)


def test_heading_difference_is_wrapped() -> None:
    rng = np.random.default_rng(5)
    cov = to_six(np.array([random_spd(rng, 3) for _ in range(4)]))
    mu_a = rng.uniform(-1, 1, (4, 3))
    mu_b = mu_a + rng.uniform(-0.3, 0.3, (4, 3))
    turned = mu_b.copy()
    turned[:, 2] += np.array([2, -2, 4, 0]) * math.pi  # the same headings, whole turns apart
    assert log_bhattacharyya(mu_a, cov, turned, cov) == pytest.approx(log_bhattacharyya(mu_a, cov, mu_b, cov), rel=1e-9)


# --- Monte Carlo --------------------------------------------------------------------------------
MC_SAMPLES = 200_000


@pytest.mark.parametrize("dim,seed", [(2, 0), (2, 1), (3, 2), (3, 3)])
def test_closed_form_matches_monte_carlo(dim: int, seed: int) -> None:
    """BC = E_p[sqrt(q/p)]. The summand has variance 1 - BC^2 (its square has mean 1), so the
    standard error is at most sqrt(1/N) = 0.0022; allow 5 estimated standard errors."""
    rng = np.random.default_rng(seed)
    mu_a, mu_b = rng.standard_normal(dim), rng.standard_normal(dim)
    cov_a, cov_b = random_spd(rng, dim), random_spd(rng, dim)
    x = rng.multivariate_normal(mu_a, cov_a, size=MC_SAMPLES)
    ratio = np.exp(0.5 * (multivariate_normal(mu_b, cov_b).logpdf(x) - multivariate_normal(mu_a, cov_a).logpdf(x)))
    estimate, std_err = ratio.mean(), ratio.std(ddof=1) / math.sqrt(MC_SAMPLES)
    exact = math.exp(log_bhattacharyya_dense(mu_a, cov_a, mu_b, cov_b))
    assert 0.05 < exact < 0.98  # an informative case, not a trivially 0 or 1 overlap
    assert abs(estimate - exact) < 5 * std_err
    if dim == 3:
        stored = log_bhattacharyya(mu_a[None], to_six(cov_a)[None], mu_b[None], to_six(cov_b)[None])
        assert abs(estimate - math.exp(stored)) < 5 * std_err


# --- Hellinger and saturation -----------------------------------------------------------------
def test_hellinger_is_exact_near_zero_and_clamped() -> None:
    assert hellinger_sq(np.array(-1e-14)) == pytest.approx(1e-14, rel=1e-9, abs=0)  # 1 - exp(-1e-14) = 9.992e-15
    assert hellinger_sq(np.array(0.0)) == 0.0
    assert hellinger_sq(np.array(1e-15)) == 0.0  # a rounding-positive log BC is BC = 1, never H^2 < 0
    assert hellinger_sq(np.array(-np.inf)) == 1.0
    assert hellinger_sq(np.array(-0.5)) == pytest.approx(1 - math.exp(-0.5), rel=1e-12)


def straight_trajectory(lateral: float, steps: int = 81, speed: float = 2.0, dt: float = 0.05) -> np.ndarray:
    mu = np.zeros((steps, 3))
    mu[:, 0] = speed * dt * np.arange(steps)
    mu[:, 1] = lateral
    return mu


def test_identical_distributions_have_zero_distance() -> None:
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = np.tile([2.0, 0.1], (1, 80, 1))
    mu = model.rollout(np.zeros(3), controls)
    a, b = model.jacobian_terms(mu, controls)
    cov = propagate_covariances(a, b, np.array(UgeConfig().process_noise))
    log_bc = log_bhattacharyya(mu, cov, mu, cov)
    assert abs(log_bc) < 1e-9
    assert hellinger_sq(log_bc) < 1e-9


def test_saturated_hellinger_keeps_a_finite_ordered_bhattacharyya_distance() -> None:
    """Far apart, H^2 is exactly 1.0 in float64, but log BC stays finite and ranks the distance."""
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = np.tile([2.0, 0.0], (1, 80, 1))
    mu0 = model.rollout(np.zeros(3), controls)[0]
    a, b = model.jacobian_terms(mu0[None], controls)
    cov = propagate_covariances(a, b, np.array(UgeConfig().process_noise))[0]
    offsets = [10.0, 20.0, 50.0, 100.0, 1e4]
    log_bc = np.array([log_bhattacharyya(straight_trajectory(0.0), cov, straight_trajectory(d), cov) for d in offsets])
    h2 = hellinger_sq(log_bc)
    assert np.all(h2 == 1.0)
    assert np.all(np.isfinite(log_bc))
    assert np.all(np.diff(log_bc) < 0)  # farther apart -> larger Bhattacharyya distance


# --- covariance propagation -------------------------------------------------------------------
def fd_jacobian(model: BicycleModel, state: np.ndarray, control: np.ndarray, h: float = 1e-5) -> np.ndarray:
    """Central differences of model.step with respect to the state.

    h = 1e-5 balances rounding (~eps |x| / h) against truncation (~h^2): the recursion built from
    these matches to ~2e-9 of its scale over 80 steps, so FD_ATOL = 1e-7 leaves a 50x margin
    while any error in the closed form shows up at order 1."""
    jac = np.empty((3, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        jac[:, k] = (model.step(state + e, control) - model.step(state - e, control)) / (2 * h)
    return jac


FD_ATOL = 1e-7


def recursion_with_fd(model: BicycleModel, states: np.ndarray, controls: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Sigma_0 = Q, Sigma_{t+1} = A_t Sigma_t A_t^T + Q with finite-difference A_t: (T+1, 3, 3)."""
    q_mat = np.diag(q)
    sigmas = [q_mat]
    for t in range(controls.shape[0]):
        a_t = fd_jacobian(model, states[t], controls[t])
        sigmas.append(a_t @ sigmas[-1] @ a_t.T + q_mat)
    return np.array(sigmas)


def random_controls(rng: np.random.Generator, model: BicycleModel, batch: int, horizon: int) -> np.ndarray:
    v = rng.uniform(0.0, model.vehicle.v_max, (batch, horizon))
    delta = rng.uniform(-model.vehicle.max_steer, model.vehicle.max_steer, (batch, horizon))
    return model.clip(np.stack([v, delta], axis=-1))


@pytest.mark.parametrize("q", [UgeConfig().process_noise, (0.05, 0.02, 0.003), (1e-4, 2e-3, 0.1)])
def test_closed_form_covariances_match_fd_recursion(q: tuple[float, float, float]) -> None:
    rng = np.random.default_rng(21)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = random_controls(rng, model, 3, 80)
    start = np.array([0.3, -1.2, 2.5])
    states = model.rollout(start, controls)
    a, b = model.jacobian_terms(states, controls)
    closed = to_matrix(propagate_covariances(a, b, np.asarray(q)))
    for k in range(controls.shape[0]):
        expected = recursion_with_fd(model, states[k], controls[k], np.asarray(q))
        scale = np.abs(expected).max(axis=(-1, -2), keepdims=True)
        np.testing.assert_allclose(closed[k] / scale, expected / scale, rtol=0, atol=FD_ATOL)
        assert np.all(np.linalg.eigvalsh(closed[k]) > 0)  # every step's covariance is SPD


def test_uge_distributions_use_the_propagated_covariances() -> None:
    """The pipeline UGE actually runs (rollout + Jacobian + closed form) agrees with the recursion."""
    rng = np.random.default_rng(4)
    controller = UgeMpc(UgeConfig(process_noise=(0.03, 0.04, 0.005)))
    controls = random_controls(rng, controller.model, 2, controller.config.horizon)
    start = np.array([1.0, 2.0, -0.7])
    means, covs = controller.distributions(start, controls)
    np.testing.assert_allclose(means, controller.model.rollout(start, controls))
    for k in range(2):
        expected = recursion_with_fd(controller.model, means[k], controls[k], np.array([0.03, 0.04, 0.005]))
        scale = np.abs(expected).max(axis=(-1, -2), keepdims=True)
        np.testing.assert_allclose(to_matrix(covs[k]) / scale, expected / scale, rtol=0, atol=FD_ATOL)


def test_reference_recursion_agrees_with_closed_form() -> None:
    rng = np.random.default_rng(8)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = random_controls(rng, model, 4, 40)
    states = model.rollout(np.zeros(3), controls)
    q = np.array([0.05, 0.05, 0.002])
    a, b = model.jacobian_terms(states, controls)
    jac = model.jacobian(states[:, :-1], controls)
    np.testing.assert_allclose(to_matrix(propagate_covariances(a, b, q)),
                               propagate_covariances_recursive(jac, q), rtol=1e-10, atol=1e-12)
