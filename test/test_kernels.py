"""The compiled kernels give the numpy reference results (or are the numpy paths themselves)."""

import math

import numpy as np
import pytest

from uge_mpc_ros import kernels
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.gaussian import (
    log_bhattacharyya, log_det, pairwise_log_bhattacharyya, propagate_covariances, trajectory_covariances,
)

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba not installed: numpy paths only")


@pytest.fixture
def batch():
    rng = np.random.default_rng(7)
    model = BicycleModel(VehicleConfig(), 0.05)
    controls = model.clip(rng.normal([2.0, 0.0], [1.5, 0.4], size=(12, 80, 2)))
    return model, controls, np.array([0.3, -0.2, 2.5])


def test_rollout_kernel_matches_cumsum_rollout(batch):
    model, controls, x0 = batch
    np.testing.assert_allclose(model.rollout(x0, controls), model.rollout_numpy(x0, controls), atol=1e-10)


def test_covariance_recursion_matches_closed_form(batch):
    model, controls, x0 = batch
    states = model.rollout(x0, controls)
    q = np.array([0.05, 0.04, 0.002])
    a, b = model.jacobian_terms(states, controls)
    np.testing.assert_allclose(trajectory_covariances(states, controls, model.dt, q),
                               propagate_covariances(a, b, q), rtol=1e-9, atol=1e-12)


def test_pairwise_kernel_matches_broadcast_formula(batch):
    model, controls, x0 = batch
    states = model.rollout(x0, controls)
    covs = trajectory_covariances(states, controls, model.dt, np.array([0.05, 0.05, 0.002]))
    states[:, :, 2] += np.linspace(0, 3 * math.pi, 12)[:, None]  # exercise the angle wrap
    c_means, c_covs = states[:8].reshape(2, 4, 81, 3), covs[:8].reshape(2, 4, 81, 6)
    fast = pairwise_log_bhattacharyya(c_means, c_covs, states[8:], covs[8:])
    slow = log_bhattacharyya(c_means[:, :, None], c_covs[:, :, None], states[None, None, 8:], covs[None, None, 8:],
                             logdet_a=log_det(c_covs)[:, :, None], logdet_b=log_det(covs[8:])[None, None])
    assert fast.shape == (2, 4, 4)
    np.testing.assert_allclose(fast, slow, rtol=1e-10)


def test_footprint_kernel_matches_numpy_lookup():
    rng = np.random.default_rng(3)
    occupied = rng.random((60, 80)) < 0.05
    cm = Costmap(occupied, 0.1, (-2.0, -1.0), CircleFootprint.covering(VehicleConfig()), outside_cost=1.0)
    states = np.column_stack([rng.uniform(-3, 7, 4000), rng.uniform(-2, 6, 4000), rng.uniform(-7, 7, 4000)])
    states[:5] = np.nan
    np.testing.assert_array_equal(cm.footprint_cost(states.reshape(40, 100, 3)),
                                  cm.footprint_cost_numpy(states.reshape(40, 100, 3)))
