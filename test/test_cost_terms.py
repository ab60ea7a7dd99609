"""The cost as terms (issue 15 item 3): each term and each trajectory-level rule on hand-computed
numbers, the sum against a plain-loop reference written from the paper's definition, and the
per-term breakdown of the chosen plan (Plan.cost_terms, the node's ``cost_<term>`` diagnostics).

Maps: a strip of 0.1 m cells with a point footprint and no inflation, so C_obs is exactly 1 in
a marked cell and 0 elsewhere.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.cost import (
    ApproachTerm, BrakingTerm, CostConfig, CostInputs, GoalDistanceTerm, ObstacleTerm, SmoothnessTerm, cost_terms,
    evaluate_terms, trajectory_cost, trajectory_rules,
)
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig
from uge_mpc_ros.ros.node_status import cost_term_values

POINT = CircleFootprint((0.0,), 0.01)
NO_INFLATION = InflationConfig(inflation_radius=0.0)


def strip(marked: tuple[int, ...] = (), columns: int = 60) -> Costmap:
    """1 m high (y in [-0.5, 0.5)), ``columns`` cells from x = 0; ``marked`` columns occupied."""
    occupied = np.zeros((10, columns), bool)
    for c in marked:
        occupied[:, c] = True
    return Costmap(occupied, 0.1, (0.0, -0.5), POINT, NO_INFLATION, outside_cost=0.0)


def states_at(*xs: float, y: float = 0.0) -> np.ndarray:
    return np.array([[[x, y, 0.0] for x in xs]])


def inputs(states: np.ndarray, costmap: Costmap, goal=(5.0, 0.0), controls=None, previous=None) -> CostInputs:
    if controls is None:
        controls = np.zeros((states.shape[0], states.shape[1] - 1, 2))
    return CostInputs(states, np.asarray(controls, float), costmap, np.array(goal, float), previous)


# -- each term -----------------------------------------------------------------------------------
def test_obstacle_term_is_lambda_obs_times_the_marked_cell() -> None:
    """x = 0.05, 0.15, 0.25: only the second state is in the marked column 1 ([0.1, 0.2))."""
    term = ObstacleTerm(weight=50.0, c_collided=1e3)
    values = term.values(inputs(states_at(0.05, 0.15, 0.25), strip(marked=(1,))))
    np.testing.assert_array_equal(values, [[0.0, 50.0, 0.0]])
    np.testing.assert_array_equal(term.after_collision(values, np.array([1])), [50.0 * 1e3])


def test_goal_distance_term_euclidean() -> None:
    """States (0, 0), (3, 0), (3, 0.4) against the goal (0, 0.4): distances 0.4, 5 ... written out."""
    states = np.array([[[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.0, 0.4, 0.0]]])
    term = GoalDistanceTerm(weight=2.0)
    values = term.values(inputs(states, strip(), goal=(0.0, 0.4)))
    np.testing.assert_allclose(values, [[2 * 0.4, 2 * math.hypot(3.0, 0.4), 2 * 3.0]], rtol=1e-15)
    # frozen at the first colliding state: d_c of state 1
    np.testing.assert_allclose(term.after_collision(values, np.array([1])), [2 * math.hypot(3.0, 0.4)])


def test_goal_distance_term_geodesic_goes_around_a_wall() -> None:
    """Free strip: along the row through the goal the cost-to-go is the straight line (k cells of
    0.1 m). A wall across the strip with one free row at its top makes it longer than the line."""
    goal = (0.55, 0.05)  # a cell centre
    states = states_at(0.95, 1.45, 2.05, y=0.05)  # 4, 9 and 15 cells east of it
    free = GoalDistanceTerm(1.0, "geodesic").values(inputs(states, strip(), goal))
    np.testing.assert_allclose(free, [[0.4, 0.9, 1.5]], atol=1e-12)
    walled = strip()
    walled.occupied[:9, 10] = True  # column 10 (x in [1, 1.1)) closed but for the top row
    walled = Costmap(walled.occupied, 0.1, (0.0, -0.5), POINT, NO_INFLATION, outside_cost=0.0)
    around = GoalDistanceTerm(1.0, "geodesic").values(inputs(states, walled, goal))
    assert around[0, 0] == pytest.approx(0.4, abs=1e-12)  # west of the wall: unchanged
    # East of it every path crosses the gap cell, y >= 0.4: at least the shortest broken line
    # goal -> (x, 0.4) -> state over x in [1, 1.1]; a grid path is at most 8 % longer than that.
    gap_x = np.linspace(1.0, 1.1, 101)
    for k, x in ((1, 1.45), (2, 2.05)):
        bound = float(np.min(np.hypot(gap_x - 0.55, 0.35) + np.hypot(x - gap_x, 0.35)))
        assert bound - 1e-9 <= around[0, k] <= 1.08 * (bound + 0.1)
        assert around[0, k] > free[0, k] + 0.2


def test_braking_term_marks_the_states_the_truck_could_not_stop_from_before_the_wall() -> None:
    """A wall in column 30 (x in [3.0, 3.1)); decel 4 m/s^2. States at x = 1, 2, 2.5 reached at
    2, 4 and 2 m/s stop 0.5, 2 and 0.5 m further on: at 1.5 (free), 4.0 (beyond the wall's
    column: free, a point footprint), 3.0 (in the wall): only the third costs lambda_brake. The
    state now (entry 0) costs nothing, whatever the speed."""
    term = BrakingTerm(weight=7.0, decel=4.0)
    controls = np.array([[[2.0, 0.0], [4.0, 0.0], [2.0, 0.0]]])
    values = term.values(inputs(states_at(2.95, 1.0, 2.0, 2.5), strip(marked=(30,)), controls=controls))
    np.testing.assert_array_equal(values, [[0.0, 0.0, 0.0, 7.0]])
    # reversing at 2 m/s from x = 3.55 heading +x stops 0.5 m behind it, at 3.05: in the wall
    back = term.values(inputs(states_at(3.55, 3.55), strip(marked=(30,)), controls=np.array([[[-2.0, 0.0]]])))
    np.testing.assert_array_equal(back, [[0.0, 7.0]])
    # along the heading: the same state turned to +y stops at (2.5, 0.5), outside the strip's wall
    turned = states_at(2.95, 2.5)
    turned[..., 2] = math.pi / 2
    assert term.values(inputs(turned, strip(marked=(30,)), controls=np.array([[[2.0, 0.0]]])))[0, 1] == 0.0


def test_braking_term_without_a_braking_limit_or_weight_adds_nothing() -> None:
    controls = np.array([[[2.0, 0.0]]])
    ideal = BrakingTerm(weight=7.0)  # no max_decel: the ideal actuator of the paper's tables
    np.testing.assert_array_equal(ideal.values(inputs(states_at(2.5, 2.5), strip(marked=(30,)), controls=controls)),
                                  [[0.0, 0.0]])
    states = np.array([[[2.0, 0.0, 0.0], [2.5, 0.0, 0.0]]])
    cfg = CostConfig(lambda_obs=5.0, lambda_dist=2.0)
    off = trajectory_cost(states, controls, strip(marked=(30,)), np.array([9.0, 0.0]), cfg, braking_decel=4.0)
    on = trajectory_cost(states, controls, strip(marked=(30,)), np.array([9.0, 0.0]),
                         CostConfig(lambda_obs=5.0, lambda_dist=2.0, lambda_brake=7.0), braking_decel=4.0)
    assert off.total[0] == pytest.approx(2.0 * (7.0 + 6.5)) and on.total[0] == pytest.approx(off.total[0] + 7.0)


def test_smoothness_term_charges_each_control_change_at_the_state_it_leads_to() -> None:
    """u_0 = (1, 0), u_1 = (2, 0.1) from the command in effect (0, 0), scale (1, 0.1), weight 3:
    C_u(u_0) = 1^2 + 0 = 1 at state 1, C_u(u_1) = 1^2 + 1^2 = 2 at state 2, nothing at state 0."""
    controls = np.array([[[1.0, 0.0], [2.0, 0.1]]])
    term = SmoothnessTerm(weight=3.0, scale=np.array([1.0, 0.1]))
    values = term.values(inputs(states_at(0.0, 0.1, 0.2), strip(), controls=controls, previous=np.zeros(2)))
    np.testing.assert_allclose(values, [[0.0, 3.0, 6.0]], rtol=1e-12)
    # Without a command in effect the first change is free.
    values = term.values(inputs(states_at(0.0, 0.1, 0.2), strip(), controls=controls))
    np.testing.assert_allclose(values, [[0.0, 0.0, 6.0]], rtol=1e-12)
    assert term.after_collision(values, np.array([1])) is None  # not latched


# -- the rules, once on top --------------------------------------------------------------------
def test_rules_latch_at_the_first_hit_and_stop_at_the_goal() -> None:
    cm = strip(marked=(3,))
    row_hit = [0.05, 0.15, 0.35, 0.55]  # state 2 in column 3
    row_goal = [0.05, 0.15, 0.25, 0.95]  # state 3 within 0.1 of the goal (1.0, 0)
    rules = trajectory_rules(inputs(np.array([states_at(*row_hit)[0], states_at(*row_goal)[0]]), cm, (1.0, 0.0)),
                             goal_radius=0.1)
    np.testing.assert_array_equal(rules.first_hit, [2, 4])  # 4 = T+1: never
    np.testing.assert_array_equal(rules.reached, [False, True])
    np.testing.assert_array_equal(rules.end, [3, 3])
    np.testing.assert_array_equal(rules.latched, [[False, False, True, True], [False] * 4])
    # the goal row: the goal state is the last counted one (the terminal cost)
    rules = trajectory_rules(inputs(states_at(0.05, 0.95, 0.05), cm, (1.0, 0.0)), goal_radius=0.1)
    np.testing.assert_array_equal(rules.counted, [[True, True, False]])
    assert rules.latched is None  # nothing collides: no latch to apply


def test_goal_margin_moves_the_goal_stop_inside_the_disk() -> None:
    """States x = 0.05, 0.85, 0.95 toward the goal (1.05, 0), goal_radius 0.25, lambda_dist 10:
    state 1 is 0.2 m from the goal (inside the disk), state 2 0.1 m. With no margin the plan stops
    at state 1: J = 10 (1.0 + 0.2) = 12. With a 0.1 m margin (plan disk 0.15 m) state 1 does not
    count as reached, state 2 does: J = 10 (1.0 + 0.2 + 0.1) = 13."""
    states, goal, controls = states_at(0.05, 0.85, 0.95), np.array([1.05, 0.0]), np.zeros((1, 2, 2))
    plain = trajectory_cost(states, controls, strip(), goal, CostConfig(lambda_dist=10.0, goal_radius=0.25))
    assert plain.reached[0] and plain.end_index[0] == 1 and plain.total[0] == pytest.approx(12.0, rel=1e-12)
    margin = CostConfig(lambda_dist=10.0, goal_radius=0.25, goal_margin=0.1)
    assert margin.plan_goal_radius == pytest.approx(0.15)
    inner = trajectory_cost(states, controls, strip(), goal, margin)
    assert inner.reached[0] and inner.end_index[0] == 2 and inner.total[0] == pytest.approx(13.0, rel=1e-12)
    # a plan that only grazes the disk (0.2 m at best) does not reach the goal with the margin
    grazing = trajectory_cost(states_at(0.05, 0.85), np.zeros((1, 1, 2)), strip(), goal, margin)
    assert not grazing.reached[0] and grazing.end_index[0] == 1


def test_time_term_charges_every_counted_state_so_reaching_sooner_pays() -> None:
    """Goal (1.05, 0), radius 0.15, lambda_dist 10, lambda_time 2. Standing 0.3 m off the goal for
    T = 3: 4 states x (3 + 2) = 20. Reaching it at state 1 (x = 0.95): 10 (1.0 + 0.1) + 2 x 2
    = 15; without the time term the standing row costs 12 and the reaching one 11: the term
    widens the gap by 2 per state saved."""
    goal, controls = np.array([1.05, 0.0]), np.zeros((2, 3, 2))
    rows = np.array([states_at(0.75, 0.75, 0.75, 0.75)[0], states_at(0.05, 0.95, 0.95, 0.95)[0]])
    with_time = trajectory_cost(rows, controls, strip(), goal, CostConfig(lambda_dist=10.0, lambda_time=2.0,
                                                                          goal_radius=0.15), breakdown=True)
    np.testing.assert_allclose(with_time.total, [20.0, 15.0], rtol=1e-12)
    assert with_time.breakdown(0)["time"] == pytest.approx(8.0)
    assert with_time.breakdown(1)["time"] == pytest.approx(4.0)
    plain = trajectory_cost(rows, controls, strip(), goal, CostConfig(lambda_dist=10.0, goal_radius=0.15))
    np.testing.assert_allclose(plain.total, [12.0, 11.0], rtol=1e-12)


def test_approach_term_charges_the_planned_speed_above_the_navigators_cap() -> None:
    """Goal (1.05, 0), decel 2 m/s^2, weight 10. u_0 = 3 m/s sent from x = 0.05 (d = 1, cap
    sqrt(2 x 2 x 1) = 2): (3 - 2)^2 x 10 = 10 at state 1. u_1 = 1 m/s from x = 0.55 (d = 0.5,
    cap sqrt(2) = 1.41): nothing. A reversing -3 m/s from x = 0.05 costs as +3 does."""
    inputs_ = inputs(np.array([states_at(0.05, 0.55, 0.65)[0], states_at(0.05, 0.55, 0.65)[0]]), strip(),
                     goal=(1.05, 0.0), controls=[[[3.0, 0.0], [1.0, 0.0]], [[-3.0, 0.0], [0.0, 0.0]]])
    values = ApproachTerm(10.0, decel=2.0).values(inputs_)
    np.testing.assert_allclose(values, [[0.0, 10.0, 0.0], [0.0, 10.0, 0.0]], atol=1e-12)
    assert not ApproachTerm(10.0).values(inputs_).any()  # no braking limit: no cap, nothing


def test_time_term_is_the_same_for_every_plan_that_misses_the_goal() -> None:
    rows = np.array([states_at(0.05, 0.15, 0.25)[0], states_at(0.05, 0.35, 0.55)[0]])
    goal, controls = np.array([5.0, 0.0]), np.zeros((2, 2, 2))
    a = trajectory_cost(rows, controls, strip(), goal, CostConfig(lambda_time=3.0)).total
    b = trajectory_cost(rows, controls, strip(), goal, CostConfig()).total
    np.testing.assert_allclose(a - b, [9.0, 9.0], rtol=1e-12)


@pytest.mark.parametrize("margin", [0.25, 0.3, -0.01, math.nan])
def test_a_goal_margin_not_below_the_goal_radius_is_refused(margin: float) -> None:
    with pytest.raises(ValueError, match="goal_margin"):
        CostConfig(goal_radius=0.25, goal_margin=margin)


def test_total_and_breakdown_on_a_three_step_trajectory_through_a_marked_cell() -> None:
    """States x = 0.05, 0.15, 0.25, 0.35 (T = 3), column 1 marked, goal (1.05, 0) never reached;
    lambda_obs 50, C_collided 1000, lambda_dist 10, lambda_u 2 with controls v = 0, 1, 1 from 0.
    obstacle: 0, then latched 50 * 1000 for states 1..3                         -> 150000
    goal: 10 * 1.0 at state 0, then frozen at d_c = 0.9 for states 1..3         -> 10 + 27 = 37
    smoothness: changes 0, 1, 0 -> 2 * 1 at state 2                              -> 2"""
    config = CostConfig(lambda_obs=50.0, lambda_dist=10.0, lambda_u=2.0, c_collided=1e3, goal_radius=0.05)
    controls = np.array([[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]]])
    result = trajectory_cost(states_at(0.05, 0.15, 0.25, 0.35), controls, strip(marked=(1,)), np.array([1.05, 0.0]),
                             config, np.ones(2), np.zeros(2), breakdown=True)
    shares = result.breakdown(0)
    assert shares == pytest.approx({"obstacle": 150000.0, "goal": 37.0, "smoothness": 2.0, "braking": 0.0,
                              "monitor": 0.0, "time": 0.0, "approach": 0.0}, rel=1e-12)
    assert result.total[0] == pytest.approx(150039.0, rel=1e-12)
    assert result.collided[0] and not result.reached[0] and result.end_index[0] == 3


def test_a_zero_weight_term_is_never_evaluated_and_shares_nothing() -> None:
    class Exploding:
        name, weight = "boom", 0.0

        def values(self, inputs):
            raise AssertionError("a zero-weight term must not be evaluated")

        def after_collision(self, values, first_hit):
            return None

    data = inputs(states_at(0.05, 0.15), strip())
    result = evaluate_terms(data, (GoalDistanceTerm(1.0), Exploding()), goal_radius=0.01, breakdown=True)
    assert result.breakdown(0) == {"goal": pytest.approx(4.95 + 4.85), "boom": 0.0}


def test_a_new_term_plugs_in_without_touching_the_sum() -> None:
    """A custom term (1 per state) is added, latched by its own rule and stopped at the goal."""
    class PerState:
        name, weight = "time", 1.0

        def values(self, inputs):
            return np.ones(inputs.states.shape[:2])

        def after_collision(self, values, first_hit):
            return np.full(values.shape[0], 7.0)

    cm = strip(marked=(2,))
    data = inputs(np.array([states_at(0.05, 0.15, 0.25, 0.35)[0], states_at(0.05, 0.95, 1.05, 1.15)[0]]),
                  cm, goal=(1.0, 0.0))
    result = evaluate_terms(data, (PerState(),), goal_radius=0.1)
    np.testing.assert_array_equal(result.total, [1 + 1 + 7 + 7, 1 + 1])  # latched at state 2; goal at state 1


# -- the sum against an independent reference -----------------------------------------------------
def reference_cost(states, controls, cm, goal, cfg, scale, previous) -> np.ndarray:
    """J per row by plain loops over the states, from the paper's definition (module docstring)."""
    totals = []
    for s, u in zip(states, controls):
        obs = [float(cm.footprint_cost(x)) for x in s]
        dist = [math.hypot(x[0] - goal[0], x[1] - goal[1]) for x in s]
        hit = next((t for t, c in enumerate(obs) if c >= 1.0), None)
        in_goal = next((t for t, d in enumerate(dist) if d <= cfg.goal_radius), None)
        reached = in_goal is not None and (hit is None or in_goal < hit)
        end = in_goal if reached else len(s) - 1
        total = 0.0
        for t in range(end + 1):
            if hit is not None and t >= hit:
                total += cfg.lambda_obs * cfg.c_collided + cfg.lambda_dist * dist[hit]
            else:
                total += cfg.lambda_obs * obs[t] + cfg.lambda_dist * dist[t]
        before = u[0] if previous is None else previous
        for t in range(end):
            change = (u[t] - (u[t - 1] if t > 0 else before)) / scale
            total += cfg.lambda_u * float(change @ change)
        totals.append(total)
    return np.array(totals)


def cluttered(rng: np.random.Generator) -> Costmap:
    occupied = np.zeros((80, 80), bool)  # 8 x 8 m at 10 cm, origin (-1, -1)
    for _ in range(4):
        r, c = rng.integers(35, 70, 2)  # away from the start (1, 1)
        occupied[r:r + rng.integers(3, 12), c:c + rng.integers(3, 12)] = True
    return Costmap(occupied, 0.1, (-1.0, -1.0), CircleFootprint((0.0, 0.3), 0.2), InflationConfig(), outside_cost=0.0)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("lambda_u", [0.0, 3.0])
def test_random_batches_match_the_reference(seed: int, lambda_u: float) -> None:
    """Random rollouts from one start through an inflated cluttered map, some colliding and some
    reaching a goal on the way of a free row. (Before the split this test compared the terms with
    the monolithic function they replaced: equal, bit for bit at lambda_u = 0.)"""
    rng = np.random.default_rng(seed)
    cm = cluttered(rng)
    steps, batch = 30, 24
    xy = 1.0 + np.cumsum(rng.normal(0.12, 0.1, (batch, steps, 2)), axis=1)
    xy[:, 0] = 1.0
    states = np.concatenate([xy, np.cumsum(rng.normal(0.0, 0.1, (batch, steps)), axis=1)[..., None]], axis=-1)
    controls = rng.normal(0.0, 1.0, (batch, steps - 1, 2))
    free_rows = np.flatnonzero(~cm.collides(states[:, :25]).any(axis=1))
    goal = states[free_rows[0], int(rng.integers(5, 25)), :2]
    cfg = CostConfig(lambda_obs=float(rng.choice([0.0, 50.0, 1e3])), lambda_u=lambda_u, goal_radius=0.6)
    scale = np.array([1.0, 0.17])
    previous = rng.normal(size=2) if seed % 2 else None
    result = trajectory_cost(states, controls, cm, goal, cfg, scale, previous, breakdown=True)
    assert result.collided.any() and result.reached.any() and not result.collided.all()  # rules exercised
    np.testing.assert_allclose(result.total, reference_cost(states, controls, cm, goal, cfg, scale, previous),
                               rtol=1e-12)
    shares = np.array([sum(result.breakdown(k).values()) for k in range(batch)])
    np.testing.assert_allclose(shares, result.total, rtol=1e-12)


def test_cost_terms_follow_the_config() -> None:
    terms = cost_terms(CostConfig(lambda_obs=5.0, lambda_dist=2.0, lambda_u=1.5, c_collided=9.0,
                                  goal_distance="geodesic"), np.array([1.0, 2.0]))
    assert [t.name for t in terms] == ["obstacle", "goal", "smoothness", "braking", "monitor", "time", "approach"]
    assert (terms[0].weight, terms[0].c_collided) == (5.0, 9.0)
    assert (terms[1].weight, terms[1].distance) == (2.0, "geodesic")
    assert terms[2].weight == 1.5 and terms[2].scale.tolist() == [1.0, 2.0]


# -- the chosen plan's breakdown -----------------------------------------------------------------
@pytest.mark.parametrize("method", ["mppi", "uge"])
def test_the_plan_carries_its_cost_per_term(method: str) -> None:
    """Near a wall with the regulariser on: the shares add up to the plan's cost, and the
    obstacle share is lambda_obs times the footprint cost summed along the plan (no collision)."""
    occupied = np.zeros((60, 60), bool)
    occupied[33:36, 10:40] = True  # a wall 0.3 m left of the straight line: in its inflation
    cm = Costmap(occupied, 0.1, (-1.0, -3.0), CircleFootprint((0.0,), 0.2), InflationConfig(), outside_cost=0.0)
    cost = CostConfig(lambda_u=5.0)
    controller = make_controller(method, cost=cost, horizon=20, sample_budget=256, seed=3)
    plan = controller.step(np.zeros(3), cm, np.array([4.0, 0.0]))
    assert set(plan.cost_terms) == {"obstacle", "goal", "smoothness", "braking", "monitor", "time", "approach"}
    assert sum(plan.cost_terms.values()) == pytest.approx(plan.cost, rel=1e-12)
    assert not plan.collided and not plan.reached
    assert plan.cost_terms["obstacle"] == pytest.approx(cost.lambda_obs * cm.footprint_cost(plan.states).sum(), rel=1e-12)
    assert plan.cost_terms["obstacle"] > 0 and plan.cost_terms["smoothness"] > 0
    keys = cost_term_values(plan)
    assert sorted(keys) == ["cost_approach", "cost_braking", "cost_goal", "cost_monitor", "cost_obstacle",
                            "cost_smoothness", "cost_time"]
    assert float(keys["cost_obstacle"]) == pytest.approx(plan.cost_terms["obstacle"], rel=1e-5)
    assert cost_term_values(None) == {}
