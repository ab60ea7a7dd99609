"""The cost as terms (issue 15 item 3): the split cost against the monolithic one it replaced.

TEMPORARY stage: random batches through both; replaced by hand-computed numbers once the
monolithic function is deleted.
"""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros.cost import CostConfig, _trajectory_cost_legacy, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig


def cluttered(rng: np.random.Generator) -> Costmap:
    occupied = np.zeros((80, 80), bool)  # 8 x 8 m at 10 cm, origin (-1, -1)
    for _ in range(4):
        r, c = rng.integers(35, 70, 2)  # away from the start (1, 1)
        occupied[r:r + rng.integers(3, 12), c:c + rng.integers(3, 12)] = True
    return Costmap(occupied, 0.1, (-1.0, -1.0), CircleFootprint((0.0, 0.3), 0.2), InflationConfig(), outside_cost=0.0)


def random_batch(rng: np.random.Generator, batch: int = 64, steps: int = 30):
    xy = 1.0 + np.cumsum(rng.normal(0.12, 0.1, (batch, steps, 2)), axis=1)
    xy[:, 0] = 1.0
    theta = np.cumsum(rng.normal(0.0, 0.1, (batch, steps)), axis=1)
    states = np.concatenate([xy, theta[..., None]], axis=-1)
    controls = rng.normal(0.0, 1.0, (batch, steps - 1, 2))
    return states, controls


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("lambda_u", [0.0, 3.0])
@pytest.mark.parametrize("distance", ["euclidean", "geodesic"])
def test_split_cost_equals_the_monolithic_one(seed: int, lambda_u: float, distance: str) -> None:
    rng = np.random.default_rng(seed)
    cm = cluttered(rng)
    states, controls = random_batch(rng)
    free_rows = np.flatnonzero(~cm.collides(states[:, :25]).any(axis=1))
    goal = states[free_rows[0], int(rng.integers(5, 25)), :2]  # on the way of a free row
    config = CostConfig(lambda_obs=float(rng.choice([0.0, 50.0, 1e3])), lambda_u=lambda_u, goal_radius=0.6,
                        goal_distance=distance)
    scale = np.array([1.0, 0.17])
    previous = rng.normal(size=2) if seed % 2 else None
    new = trajectory_cost(states, controls, cm, goal, config, scale, previous)
    old = _trajectory_cost_legacy(states, controls, cm, goal, config, scale, previous)
    assert old.collided.any() and old.reached.any() and not old.collided.all()  # the rules are exercised
    if lambda_u == 0.0:
        np.testing.assert_array_equal(new.total, old.total)  # bit-identical: the bags replay exactly
    else:
        np.testing.assert_allclose(new.total, old.total, rtol=1e-13, atol=0.0)
    for name in ("collided", "reached", "end_index", "min_goal_distance"):
        np.testing.assert_array_equal(getattr(new, name), getattr(old, name))
    shares = np.array([sum(new.breakdown(k).values()) for k in range(len(new.total))])
    np.testing.assert_allclose(shares, new.total, rtol=1e-12)
