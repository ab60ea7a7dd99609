"""Gaussian trajectory distributions: covariance propagation and the Hellinger distance.

Covariances of 3x3 state blocks are stored as their six distinct entries
[xx, yy, tt, xy, xt, yt] in the last axis, so determinants and quadratic forms are explicit
cofactor formulas over whole (candidates x particles x steps) arrays.
"""

from __future__ import annotations

import numpy as np

from . import kernels

XX, YY, TT, XY, XT, YT = range(6)


def propagate_covariances(a: np.ndarray, b: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Sigma_t for t = 0..T of Sigma_{t+1} = A_t Sigma_t A_t^T + Q, Sigma_0 = Q, in closed form.

    For the bicycle model A_t = I + (a_t, b_t, 0)^T e_theta^T. With Ca_t = sum_{s<t} a_s the
    error of x_t is sum_r w^x_r + sum_{r<t} (Ca_t - Ca_r) w^theta_r, so every entry is a
    combination of prefix sums. a, b: (B, T); q: (3,) diagonal of Q -> (B, T+1, 6).
    """
    qx, qy, qth = (float(v) for v in q)
    batch, horizon = a.shape
    ca = np.zeros((batch, horizon + 1))
    cb = np.zeros((batch, horizon + 1))
    np.cumsum(a, axis=1, out=ca[:, 1:])
    np.cumsum(b, axis=1, out=cb[:, 1:])

    def prefix(values: np.ndarray) -> np.ndarray:  # sum_{r<t} values_r
        out = np.zeros_like(values)
        np.cumsum(values[:, :-1], axis=1, out=out[:, 1:])
        return out

    s_a, s_b = prefix(ca), prefix(cb)
    s_aa, s_bb, s_ab = prefix(ca * ca), prefix(cb * cb), prefix(ca * cb)
    t = np.arange(horizon + 1, dtype=float)
    cov = np.empty((batch, horizon + 1, 6))
    cov[..., XX] = (t + 1) * qx + qth * (t * ca * ca - 2 * ca * s_a + s_aa)
    cov[..., YY] = (t + 1) * qy + qth * (t * cb * cb - 2 * cb * s_b + s_bb)
    cov[..., TT] = (t + 1) * qth
    cov[..., XY] = qth * (t * ca * cb - ca * s_b - cb * s_a + s_ab)
    cov[..., XT] = qth * (t * ca - s_a)
    cov[..., YT] = qth * (t * cb - s_b)
    return cov


def trajectory_covariances(states: np.ndarray, controls: np.ndarray, dt: float, q: np.ndarray) -> np.ndarray:
    """Covariances (B, T+1, 6) along rollouts states (B, T+1, 3) of controls (B, T, 2).

    The compiled plain recursion when numba is there, else the closed form above (equal up to
    rounding; test_gaussian checks both against finite-difference Jacobians).
    """
    if kernels.HAVE_NUMBA:
        out = np.empty(states.shape[:-1] + (6,))
        return kernels.covariance_recursion(states, np.ascontiguousarray(controls), dt,
                                            float(q[0]), float(q[1]), float(q[2]), out)
    vdt = controls[..., 0] * dt
    heading = states[:, :-1, 2]
    return propagate_covariances(-vdt * np.sin(heading), vdt * np.cos(heading), q)


def propagate_covariances_recursive(jacobians: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Reference recursion with full matrices: jacobians (B, T, 3, 3) -> (B, T+1, 3, 3)."""
    batch, horizon = jacobians.shape[:2]
    q_mat = np.diag(q)
    out = np.empty((batch, horizon + 1, 3, 3))
    out[:, 0] = q_mat
    for t in range(horizon):
        a_t = jacobians[:, t]
        out[:, t + 1] = a_t @ out[:, t] @ np.swapaxes(a_t, -1, -2) + q_mat
    return out


def covariances_from_jacobians(jacobians: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Sigma_t (B, T+1, 6) of Sigma_{t+1} = A_t Sigma_t A_t^T + Q, Sigma_0 = Q, for any state
    Jacobians A_t (B, T, 3, 3): the generic path of a MotionModel (the bicycle has a faster one)."""
    return from_matrix(propagate_covariances_recursive(jacobians, np.asarray(q, float)))


def from_matrix(m: np.ndarray) -> np.ndarray:
    """(..., 3, 3) symmetric -> (..., 6)."""
    return np.stack([m[..., 0, 0], m[..., 1, 1], m[..., 2, 2], m[..., 0, 1], m[..., 0, 2], m[..., 1, 2]], axis=-1)


def to_matrix(cov6: np.ndarray) -> np.ndarray:
    """(..., 6) -> (..., 3, 3)."""
    m = np.empty(cov6.shape[:-1] + (3, 3))
    m[..., 0, 0], m[..., 1, 1], m[..., 2, 2] = cov6[..., XX], cov6[..., YY], cov6[..., TT]
    m[..., 0, 1] = m[..., 1, 0] = cov6[..., XY]
    m[..., 0, 2] = m[..., 2, 0] = cov6[..., XT]
    m[..., 1, 2] = m[..., 2, 1] = cov6[..., YT]
    return m


def log_det(cov6: np.ndarray) -> np.ndarray:
    xx, yy, tt, xy, xt, yt = (cov6[..., k] for k in range(6))
    det = xx * (yy * tt - yt * yt) - xy * (xy * tt - yt * xt) + xt * (xy * yt - yy * xt)
    return np.log(det)


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap to (-pi, pi]."""
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)


def log_bhattacharyya(
    mu_a: np.ndarray, cov_a: np.ndarray, mu_b: np.ndarray, cov_b: np.ndarray,
    logdet_a: np.ndarray | None = None, logdet_b: np.ndarray | None = None,
) -> np.ndarray:
    """log BC of two block-diagonal Gaussian trajectories, summed over steps.

    mu (..., T+1, 3) and cov (..., T+1, 6) broadcast against each other; returns (...).
    log BC_t = 1/4 log|S_a| + 1/4 log|S_b| - 1/2 log|S_bar| - 1/8 dmu^T S_bar^-1 dmu.
    """
    if logdet_a is None:
        logdet_a = log_det(cov_a)
    if logdet_b is None:
        logdet_b = log_det(cov_b)
    s = 0.5 * (cov_a + cov_b)
    xx, yy, tt, xy, xt, yt = (s[..., k] for k in range(6))
    # Cofactors of the symmetric mean covariance.
    c_xx = yy * tt - yt * yt
    c_yy = xx * tt - xt * xt
    c_tt = xx * yy - xy * xy
    c_xy = xt * yt - xy * tt
    c_xt = xy * yt - xt * yy
    c_yt = xy * xt - xx * yt
    det = xx * c_xx + xy * c_xy + xt * c_xt
    d = mu_a - mu_b
    dx, dy = d[..., 0], d[..., 1]
    dth = wrap_angle(d[..., 2])
    quad = (
        c_xx * dx * dx + c_yy * dy * dy + c_tt * dth * dth
        + 2.0 * (c_xy * dx * dy + c_xt * dx * dth + c_yt * dy * dth)
    ) / det
    per_step = 0.25 * (logdet_a + logdet_b) - 0.5 * np.log(det) - 0.125 * quad
    return per_step.sum(axis=-1)


def pairwise_log_bhattacharyya(c_means: np.ndarray, c_covs: np.ndarray, means: np.ndarray,
                               covs: np.ndarray, c_logdet: np.ndarray | None = None,
                               logdet: np.ndarray | None = None, skip: int = -1) -> np.ndarray:
    """log BC of every candidate (G, M, T+1, .) against every particle (N, T+1, .): (G, M, N).

    The compiled kernel when numba is there, else the broadcast numpy formula. ``c_logdet`` /
    ``logdet``: the log dets of the covariances when the caller has them (``log_det``'s values);
    ``skip`` >= 0: the kernel may leave the pairs n == g + skip out (NaN) for a caller that
    masks them (the numpy path computes them anyway).
    """
    c_logdet = log_det(c_covs) if c_logdet is None else c_logdet
    logdet = log_det(covs) if logdet is None else logdet
    if kernels.HAVE_NUMBA:
        out = np.empty(c_means.shape[:2] + (means.shape[0],))
        return kernels.pairwise_log_bc(np.ascontiguousarray(c_means), np.ascontiguousarray(c_covs),
                                       np.ascontiguousarray(c_logdet), np.ascontiguousarray(means),
                                       np.ascontiguousarray(covs), np.ascontiguousarray(logdet), out, skip)
    return log_bhattacharyya(c_means[:, :, None], c_covs[:, :, None], means[None, None], covs[None, None],
                             logdet_a=c_logdet[:, :, None], logdet_b=logdet[None, None])


def hellinger_sq(log_bc: np.ndarray) -> np.ndarray:
    """H^2 = 1 - BC computed as -expm1(log BC): exact near 0, saturates cleanly at 1."""
    return -np.expm1(np.minimum(log_bc, 0.0))


def log_bhattacharyya_dense(mu_a: np.ndarray, cov_a: np.ndarray, mu_b: np.ndarray, cov_b: np.ndarray) -> float:
    """Textbook log BC of two dense Gaussians (vectors, full matrices): the independent check."""
    s = 0.5 * (cov_a + cov_b)
    d = mu_a - mu_b
    _, ld_a = np.linalg.slogdet(cov_a)
    _, ld_b = np.linalg.slogdet(cov_b)
    _, ld_s = np.linalg.slogdet(s)
    return float(0.25 * ld_a + 0.25 * ld_b - 0.5 * ld_s - 0.125 * d @ np.linalg.solve(s, d))
