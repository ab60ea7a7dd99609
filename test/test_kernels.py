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


def test_ray_kernel_clears_the_cells_of_the_numpy_reference():
    """The local map's compiled clearing marks exactly the cells of the numpy reference: beams
    with returns (near and far), without (inf, beyond range_max), invalid (NaN, below range_min),
    from poses near the window border, with a mounted LiDAR."""
    from uge_mpc_ros.frames import PlanarMount
    from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap

    rng = np.random.default_rng(11)
    for trial in range(12):
        grid = RollingCostmap(LocalMapConfig(size=8.0 + trial, resolution=0.05 + 0.01 * (trial % 3)))
        pose = np.array([rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-np.pi, np.pi)])
        grid._recentre(pose[0] + rng.uniform(-3, 3), pose[1] + rng.uniform(-3, 3))  # off-centre window
        ranges = rng.uniform(0.0, 12.0, 360)
        ranges[rng.random(360) < 0.1] = np.inf
        ranges[rng.random(360) < 0.05] = np.nan
        mount = PlanarMount(x=0.3, y=-0.1, yaw=0.2) if trial % 2 else PlanarMount.forward(0.0)
        sx, sy = mount.origin(pose)
        angles = mount.world_angles(pose[2], -np.pi + (2 * np.pi / 360) * np.arange(360))
        res, range_max = grid.config.resolution, 10.0
        hit = np.isfinite(ranges) & (ranges >= 0.15) & (ranges <= range_max)
        no_return = np.isposinf(ranges) | (np.isfinite(ranges) & (ranges > range_max))
        free_len = np.minimum(np.where(hit, ranges - res, np.where(no_return, range_max, 0.0)), range_max)
        cos, sin = np.cos(angles), np.sin(angles)
        end_x, end_y = sx + cos * np.where(hit, ranges, 0.0), sy + sin * np.where(hit, ranges, 0.0)
        steps = np.arange(0.0, range_max, 0.5 * res)
        args = (sx, sy, cos, sin, free_len, hit, end_x, end_y, steps)
        compiled, reference = grid._cleared(*args), grid._cleared_numpy(*args)
        assert compiled.any(), trial  # rays cross the window
        assert np.array_equal(compiled, reference), trial
