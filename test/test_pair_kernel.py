"""The vectorised pairwise Bhattacharyya kernel (kernels._pair_terms / _pair_sum over packed
trajectories) gives, pair for pair, the bits of the scalar formula (kernels._pair_scalar), and the
values of gaussian.log_bhattacharyya's numpy formula to rounding; inputs outside the range where its
pre-scaled sums are exact, and heading differences beyond its in-range wrap, take the scalar formula."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros import kernels
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.gaussian import log_bhattacharyya, log_det, trajectory_covariances

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="the compiled kernel")


def _trajectories(count: int, steps: int, seed: int, spin: float = 0.0):
    """Rollouts of random controls, their covariances and log dets; ``spin``: each trajectory's
    heading offset uniformly in [-spin, spin] (heading differences that need the angle wrap)."""
    rng = np.random.default_rng(seed)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = model.clip(rng.normal([1.5, 0.0], [1.5, 0.4], size=(count, steps, 2)))
    states = model.rollout(np.array([0.3, -0.2, 2.5]), controls)
    states[:, :, 2] += rng.uniform(-spin, spin, size=(count, 1))
    covs = trajectory_covariances(states, controls, 0.05, np.array([0.2, 0.2, 0.01]))
    return states, covs, log_det(covs)


def _split(states, covs, logdet, g: int, m: int):
    c = g * m
    return (states[:c].reshape(g, m, -1, 3), covs[:c].reshape(g, m, -1, 6), logdet[:c].reshape(g, m, -1),
            states[c:], covs[c:], logdet[c:])


def _scalar_table(c_means, c_covs, c_logdet, means, covs, logdet) -> np.ndarray:
    g, m, n = c_means.shape[0], c_means.shape[1], means.shape[0]
    out = np.empty((g, m, n))
    for i in range(g):
        for j in range(m):
            for k in range(n):
                out[i, j, k] = kernels._pair_scalar(i, j, k, c_means, c_covs, c_logdet, means, covs, logdet)
    return out


def _kernel(args, skip: int = -1) -> np.ndarray:
    c_means = args[0]
    out = np.empty(c_means.shape[:2] + (args[3].shape[0],))
    return kernels.pairwise_log_bc(*args, out, skip)


@pytest.mark.parametrize("spin", [0.0, 2.0, 9.0], ids=["no-wrap", "in-range-wraps", "wraps-beyond-4pi"])
def test_every_pair_is_the_scalar_formulas_bits(spin):
    args = _split(*_trajectories(5 * 7 + 6, 60, seed=31, spin=spin), 5, 7)
    fast = _kernel(args)
    assert np.array_equal(fast, _scalar_table(*args))
    dth = args[0][:, :, None, :, 2] - args[3][None, None, :, :, 2]
    wrapped = (dth > math.pi) | (dth <= -math.pi)
    if spin:  # the angle wrap was exercised (and, at 9 rad, differences beyond the in-range wrap)
        assert wrapped.mean() > 0.1
    if spin > 6:
        assert (np.abs(math.pi - dth) >= 4 * math.pi).any()


def test_kernel_matches_the_numpy_formula_to_rounding():
    """Against gaussian.log_bhattacharyya (one log per step, numpy): an independent formula."""
    args = _split(*_trajectories(4 * 6 + 5, 80, seed=12, spin=4.0), 4, 6)
    c_means, c_covs, c_logdet, means, covs, logdet = args
    reference = log_bhattacharyya(c_means[:, :, None], c_covs[:, :, None], means[None, None], covs[None, None])
    fast = _kernel(args)
    assert np.allclose(fast, reference, rtol=1e-10, atol=1e-9)
    assert np.isfinite(fast).all()


def _step_term(a_cov, b_cov, a_mean, b_mean, a_ld, b_ld) -> tuple[float, float]:
    """One step of the scalar formula in Python floats (CPython's % is numba's): (term, det)."""
    s = [0.5 * (a_cov[k] + b_cov[k]) for k in range(6)]
    xx, yy, tt, xy, xt, yt = s
    k_xx = yy * tt - yt * yt
    k_yy = xx * tt - xt * xt
    k_tt = xx * yy - xy * xy
    k_xy = xt * yt - xy * tt
    k_xt = xy * yt - xt * yy
    k_yt = xy * xt - xx * yt
    det = xx * k_xx + xy * k_xy + xt * k_xt
    dx, dy, dth = (a_mean[k] - b_mean[k] for k in range(3))
    if dth > math.pi or dth <= -math.pi:
        dth = math.pi - ((math.pi - dth) % (2.0 * math.pi))
    quad = (k_xx * dx * dx + k_yy * dy * dy + k_tt * dth * dth
            + 2.0 * (k_xy * dx * dy + k_xt * dx * dth + k_yt * dy * dth)) / det
    return 0.25 * (a_ld + b_ld) - 0.125 * quad, det


def test_per_step_terms_and_the_branch_free_wrap_at_its_edges():
    """Heading differences at and next to every edge of the wrap (+-pi, +-3pi, +-2pi, 0) and
    random ones: each step's term and determinant are the scalar formula's bits; differences
    beyond the in-range wrap are counted (not computed wrongly)."""
    pi = math.pi
    edges = [0.0, pi, -pi, 3 * pi, -3 * pi, 2 * pi, -2 * pi, 1.0, -1.0]
    d = []
    for e in edges:
        d += [e, math.nextafter(e, math.inf), math.nextafter(e, -math.inf)]
    rng = np.random.default_rng(5)
    d += list(rng.uniform(-3 * pi + 1e-9, 3 * pi - 1e-9, 200))
    d = np.array(d)
    steps = d.size
    a_cov = np.column_stack([rng.uniform(0.1, 2.0, (steps, 3)), rng.uniform(-0.05, 0.05, (steps, 3))])
    b_cov = np.column_stack([rng.uniform(0.1, 2.0, (steps, 3)), rng.uniform(-0.05, 0.05, (steps, 3))])
    a_mean = rng.normal(size=(steps, 3))
    b_mean = a_mean.copy()
    b_mean[:, 2] = a_mean[:, 2] - d  # dth = a - b, up to the rounding of the subtraction
    b_mean[:, :2] += rng.normal(scale=0.3, size=(steps, 2))
    a_ld, b_ld = log_det(a_cov), log_det(b_cov)
    packed = np.empty((2, kernels.PACKED, steps))
    assert kernels._pack_trajectory(a_mean, a_cov, a_ld, packed[0])
    assert kernels._pack_trajectory(b_mean, b_cov, b_ld, packed[1])
    term, dets = np.empty(steps), np.empty(steps)
    dth = a_mean[:, 2] - b_mean[:, 2]
    beyond = np.abs(math.pi - dth) >= 4 * math.pi  # d = -3 pi and below: fmod is not one subtraction there
    assert 0 < beyond.sum() < 4
    assert kernels._pair_terms(packed[0], packed[1], term, dets) == beyond.sum()
    for t in np.flatnonzero(~beyond):
        want = _step_term(a_cov[t], b_cov[t], a_mean[t], b_mean[t], a_ld[t], b_ld[t])
        assert (term[t], dets[t]) == want, (t, a_mean[t, 2] - b_mean[t, 2])
    # Beyond |pi - dth| >= 4 pi the fmod is no longer one subtraction: such steps are counted.
    b_mean[:3, 2] = a_mean[:3, 2] - np.array([3.5 * pi, -5 * pi, 40.0])
    kernels._pack_trajectory(b_mean, b_cov, b_ld, packed[1])
    assert kernels._pair_terms(packed[0], packed[1], term, dets) == 2 + beyond[3:].sum()  # 3.5 pi: within


def test_pre_scaled_sums_are_exact_in_the_checked_range_only():
    """0.5 a + 0.5 b == 0.5 (a + b) for numbers _packed_normal accepts; not always below it,
    which is why such inputs take the scalar formula."""
    rng = np.random.default_rng(2)
    a = rng.choice([-1.0, 1.0], 200_000) * rng.uniform(1, 10, 200_000) * 10.0 ** rng.integers(-300, 299, 200_000)
    b = rng.choice([-1.0, 1.0], 200_000) * rng.uniform(1, 10, 200_000) * 10.0 ** rng.integers(-300, 299, 200_000)
    b[::2] = -a[::2] * (1 + rng.normal(scale=1e-12, size=100_000))  # cancellation
    assert all(kernels._packed_normal(v) for v in a[:2000])
    assert np.array_equal(0.5 * a + 0.5 * b, 0.5 * (a + b))
    assert np.array_equal(0.25 * a + 0.25 * b, 0.25 * (a + b))
    tiny = np.array([2.0 ** -1074, 2.0 ** -1074])  # the smallest subnormal: its half rounds to 0
    assert 0.5 * tiny[0] + 0.5 * tiny[1] != 0.5 * (tiny[0] + tiny[1])
    assert not kernels._packed_normal(tiny[0]) and not kernels._packed_normal(1e301)
    assert not kernels._packed_normal(math.inf) and not kernels._packed_normal(math.nan)
    assert kernels._packed_normal(0.0) and kernels._packed_normal(-1e-300)


@pytest.mark.parametrize("where", ["candidate", "particle"])
@pytest.mark.parametrize("value", [3 * 2.0 ** -1074, 1e301, math.nan, math.inf])
def test_inputs_outside_the_exact_range_take_the_scalar_formula(where, value):
    states, covs, logdet = _trajectories(3 * 4 + 5, 30, seed=9, spin=1.0)
    index = 1 if where == "candidate" else 3 * 4 + 2
    covs[index, 5:9, 3] = value  # an off-diagonal entry of a few steps
    logdet = log_det(covs) if math.isfinite(value) and abs(value) < 1 else logdet
    args = _split(states, covs, logdet, 3, 4)
    fast = _kernel(args)
    assert np.array_equal(fast, _scalar_table(*args), equal_nan=True)
    untouched = np.ones(fast.shape, dtype=bool)
    if where == "candidate":
        untouched[0, 1] = False
    else:
        untouched[:, :, 2] = False
    assert np.isfinite(fast[untouched]).all()  # the other pairs keep their (fast-path) values


@pytest.mark.skipif(kernels.max_threads() < 2, reason="numba has one thread only")
def test_serial_and_parallel_variants_are_bit_identical_with_mixed_paths():
    """Fast pairs, wraps beyond the in-range wrap and a subnormal candidate row in one call: the
    prange variant gives the plain one's bits (each candidate row is one item)."""
    states, covs, logdet = _trajectories(6 * 8 + 9, 50, seed=17, spin=9.0)
    covs[10, 20:25, 4] = 3 * 2.0 ** -1074
    args = _split(states, covs, logdet, 6, 8)
    packed = np.empty((9, kernels.PACKED, 51))
    ok = kernels._pack_particles(args[3], args[4], args[5], packed)
    assert ok
    serial = kernels._pairs_serial(*args, packed, ok, 1, np.empty((6, 8, 9)))
    kernels.set_threads(2)
    try:
        parallel = kernels._pairs_parallel(*args, packed, ok, 1, np.empty((6, 8, 9)))
    finally:
        kernels.set_threads(1)
    assert np.array_equal(serial, parallel, equal_nan=True)
    table = _scalar_table(*args)
    own = np.zeros((6, 8, 9), dtype=bool)
    for g in range(6):
        own[g, :, g + 1] = True
    assert np.isnan(serial[own]).all() and np.array_equal(serial[~own], table[~own])
