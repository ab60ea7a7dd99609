"""The trajectory cost on hand-built trajectories: collision latch, frozen distance, goal stop.

The map is a 12 x 2 m strip at 10 cm with an optional wall x in [3, 4), and a point footprint
with no inflation, so C_obs is exactly 1 inside the wall and 0 elsewhere: every expected value
below is a sum written out from the paper's definition.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.cost import CostConfig, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig

CFG = CostConfig(lambda_obs=50.0, lambda_dist=10.0, c_collided=1e3, goal_radius=0.25)
STEPS = 13  # states x_t = 0.25 + 0.5 t: 0.25 .. 6.25; t = 6, 7 (x = 3.25, 3.75) are in the wall
XS = 0.25 + 0.5 * np.arange(STEPS)


def strip(wall: bool, inflation: InflationConfig = InflationConfig(inflation_radius=0.0)) -> Costmap:
    occupied = np.zeros((20, 120), bool)  # origin (-1, -1): column c covers x in [-1 + c/10, ...)
    if wall:
        occupied[:, 40:50] = True
    return Costmap(occupied, 0.1, (-1.0, -1.0), CircleFootprint((0.0,), 0.01), inflation, outside_cost=1.0)


def line(xs: np.ndarray = XS, y: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    states = np.column_stack([xs, np.full_like(xs, y), np.zeros_like(xs)])[None]
    return states, np.ones((1, len(xs) - 1, 2))


def dist(goal: tuple[float, float], x: float, y: float = 0.0) -> float:
    return math.hypot(x - goal[0], y - goal[1])


def test_obstacle_free_cost_is_the_sum_of_goal_distances() -> None:
    goal = (10.0, 0.5)
    states, controls = line()
    result = trajectory_cost(states, controls, strip(wall=False), np.array(goal), CFG)
    assert result.total[0] == pytest.approx(sum(CFG.lambda_dist * dist(goal, x) for x in XS), rel=1e-12)
    assert not result.collided[0] and not result.reached[0]
    assert result.end_index[0] == STEPS - 1
    assert result.min_goal_distance[0] == pytest.approx(dist(goal, XS[-1]))


def test_collision_latches_with_the_distance_frozen() -> None:
    """From the first colliding state on, every state costs lambda_obs C_collided + lambda_dist d_c,
    d_c the goal distance *at that state*, though the trajectory leaves the wall and gets closer."""
    goal = (10.0, 0.0)
    states, controls = line()
    result = trajectory_cost(states, controls, strip(wall=True), np.array(goal), CFG)
    first_hit = 6
    d_c = dist(goal, XS[first_hit])
    expected = sum(CFG.lambda_dist * dist(goal, x) for x in XS[:first_hit])
    expected += (STEPS - first_hit) * (CFG.lambda_obs * CFG.c_collided + CFG.lambda_dist * d_c)
    assert result.total[0] == pytest.approx(expected, rel=1e-12)
    assert result.collided[0] and not result.reached[0]
    # The states after the wall are free (C_obs = 0) and nearer the goal: the latch, not the
    # states, sets their cost.
    assert strip(wall=True).footprint_cost(states[0, first_hit + 2:]).max() == 0.0


def test_latch_beats_a_cheaper_unlatched_reading() -> None:
    """Shorter stay in the wall does not help: the latched cost depends only on the first hit."""
    goal = (10.0, 0.0)
    cm = strip(wall=True)
    through, controls = line()
    grazing = through.copy()
    grazing[0, 7:, 0] = 1.0  # backs out of the wall right after the first hit, far from the goal
    assert cm.footprint_cost(grazing[0, 7:]).max() == 0.0
    a = trajectory_cost(through, controls, cm, np.array(goal), CFG).total[0]
    b = trajectory_cost(grazing, controls, cm, np.array(goal), CFG).total[0]
    assert a == pytest.approx(b, rel=1e-12)


def test_accumulation_stops_at_the_first_goal_state() -> None:
    goal = (2.35, 0.1)  # state t = 4 (x = 2.25) is 0.14 m from it: inside; t = 3 is 0.61 m away
    states, controls = line()
    result = trajectory_cost(states, controls, strip(wall=False), np.array(goal), CFG)
    expected = sum(CFG.lambda_dist * dist(goal, x) for x in XS[:5])  # terminal = C_state of t = 4
    assert result.total[0] == pytest.approx(expected, rel=1e-12)
    assert result.reached[0] and not result.collided[0]
    assert result.end_index[0] == 4
    assert result.min_goal_distance[0] == pytest.approx(dist(goal, XS[4]))


def test_states_after_the_goal_do_not_count_even_when_they_collide() -> None:
    """Reaching the goal ends the trajectory: a wall crossed afterwards neither costs nor collides."""
    goal = (2.35, 0.1)
    states, controls = line()
    free = trajectory_cost(states, controls, strip(wall=False), np.array(goal), CFG)
    walled = trajectory_cost(states, controls, strip(wall=True), np.array(goal), CFG)
    assert walled.total[0] == free.total[0]
    assert walled.reached[0] and not walled.collided[0]


def test_a_colliding_state_inside_the_goal_region_is_a_collision() -> None:
    goal = (3.3, 0.0)  # t = 6 (x = 3.25) is both the first goal state and the first hit
    states, controls = line()
    result = trajectory_cost(states, controls, strip(wall=True), np.array(goal), CFG)
    assert result.collided[0] and not result.reached[0]
    assert result.end_index[0] == STEPS - 1
    d_c = dist(goal, XS[6])
    expected = sum(CFG.lambda_dist * dist(goal, x) for x in XS[:6])
    expected += (STEPS - 6) * (CFG.lambda_obs * CFG.c_collided + CFG.lambda_dist * d_c)
    assert result.total[0] == pytest.approx(expected, rel=1e-12)


def test_entering_the_goal_after_a_collision_does_not_reach() -> None:
    """A trajectory that passes the wall and then enters the goal has collided, and accumulates
    the latched cost to the end of the horizon instead of stopping at the goal."""
    goal = (5.25, 0.0)  # t = 10
    states, controls = line()
    result = trajectory_cost(states, controls, strip(wall=True), np.array(goal), CFG)
    assert result.collided[0] and not result.reached[0]
    assert result.end_index[0] == STEPS - 1


def test_inflation_cost_enters_the_sum_with_lambda_obs() -> None:
    """With real inflation, each free state adds lambda_obs C_obs (read per state from the map)."""
    cm = strip(wall=True, inflation=InflationConfig(inflation_radius=0.6, cost_scaling=5.0))
    goal = (10.0, 0.0)
    xs = np.linspace(0.0, 2.9, 30)  # approaches the wall without touching it
    states, controls = line(xs)
    per_state = [float(cm.footprint_cost(s)) for s in states[0]]
    assert max(per_state) < 1.0 and sum(c > 0 for c in per_state) >= 5
    expected = sum(CFG.lambda_obs * c + CFG.lambda_dist * dist(goal, x) for c, x in zip(per_state, xs))
    result = trajectory_cost(states, controls, cm, np.array(goal), CFG)
    assert result.total[0] == pytest.approx(expected, rel=1e-12)
    assert not result.collided[0]


def test_control_rate_regulariser() -> None:
    rng = np.random.default_rng(0)
    states, _ = line()
    controls = rng.normal(size=(1, STEPS - 1, 2))
    scale = np.array([1.0, 0.2])
    config = CostConfig(lambda_obs=50.0, lambda_u=2.0)
    goal = np.array([10.0, 0.0])
    base = trajectory_cost(states, controls, strip(wall=False), goal, CFG).total[0]
    with_u = trajectory_cost(states, controls, strip(wall=False), goal, config, control_scale=scale).total[0]
    rate = sum(float(np.sum(((controls[0, t] - controls[0, t - 1]) / scale) ** 2)) for t in range(1, STEPS - 1))
    assert with_u - base == pytest.approx(2.0 * rate, rel=1e-12)


def test_a_batch_is_costed_row_by_row() -> None:
    """Vectorised over the batch: each row equals its own single-row evaluation."""
    rng = np.random.default_rng(1)
    cm = strip(wall=True, inflation=InflationConfig())
    xs = np.cumsum(rng.uniform(0, 0.6, (8, STEPS)), axis=1)
    states = np.stack([xs, rng.uniform(-0.5, 0.5, (8, STEPS)), rng.uniform(-1, 1, (8, STEPS))], axis=-1)
    controls = np.zeros((8, STEPS - 1, 2))
    goal = np.array([2.0, 0.0])
    batch = trajectory_cost(states, controls, cm, goal, CFG)
    for k in range(8):
        one = trajectory_cost(states[k:k + 1], controls[k:k + 1], cm, goal, CFG)
        assert batch.total[k] == one.total[0]
        for name in ("collided", "reached", "end_index"):
            assert getattr(batch, name)[k] == getattr(one, name)[0]
    assert np.all(np.isfinite(batch.total))


def test_invalid_cost_config_is_refused() -> None:
    bad_settings = (dict(lambda_obs=-1.0), dict(lambda_dist=float("nan")), dict(goal_radius=0.0),
                    dict(c_collided=float("inf")))
    for bad in bad_settings:
        with pytest.raises(ValueError, match=next(iter(bad))):
            CostConfig(**bad)
