"""The geodesic cost-to-go: the field on hand-made grids, its seeding, its fallbacks, its use in
the cost, the option's plumbing (ROS parameter, bench flag), and the trap it removes."""

import math

import numpy as np
import pytest

from uge_mpc_ros import cost_to_go as ctg
from uge_mpc_ros import kernels
from uge_mpc_ros.cost import CostConfig, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig

RES = 0.1
# A point footprint (tiny circle): the collision field is the occupancy itself.
POINT = CircleFootprint((0.0,), 1e-3)


def grid(occupied: np.ndarray, footprint: CircleFootprint = POINT, origin=(0.0, 0.0)) -> Costmap:
    return Costmap(occupied, RES, origin, footprint, outside_cost=0.0)


def centre(row: int, col: int, origin=(0.0, 0.0)) -> tuple[float, float]:
    return origin[0] + (col + 0.5) * RES, origin[1] + (row + 0.5) * RES


def at(field: ctg.GoalField, x: float, y: float) -> float:
    return float(field.distance(np.array([[x, y, 0.0]]))[0])


def test_free_space_is_the_straight_line_within_3_percent():
    cm = grid(np.zeros((80, 80), bool))
    goal = np.array(centre(40, 40))
    field = ctg.goal_field(cm, goal)
    rows, cols = np.meshgrid(np.arange(0, 80, 3), np.arange(0, 80, 3), indexing="ij")
    xs, ys = (cols + 0.5) * RES, (rows + 0.5) * RES
    straight = np.hypot(xs - goal[0], ys - goal[1])
    far = straight > 1.0
    ratio = field.values[rows, cols][far] / straight[far]
    assert ratio.min() >= 1.0 - 1e-9  # a path is never shorter than the straight line
    assert ratio.max() <= 1.03  # 16-neighbourhood: at most 2.7 % longer (8-connected: 8.2 %)
    assert field.status == ctg.OK and not field.euclidean


def test_l_wall_distance_goes_round_the_corner():
    # A wall along x = 2 (columns 20..21) from y = 0 up to y = 3 (rows 0..29); goal east of it,
    # point west of it, both low: the path goes up to the wall's top corner and down again.
    occ = np.zeros((50, 50), bool)
    occ[0:30, 20:22] = True
    cm = grid(occ)
    goal = np.array(centre(5, 30))
    field = ctg.goal_field(cm, goal)
    start = centre(5, 10)
    corner_w, corner_e = centre(30, 19), centre(30, 22)  # the free cells round the wall's end
    hand = (math.dist(start, corner_w) + math.dist(corner_w, corner_e) + math.dist(corner_e, goal))
    value = at(field, *start)
    assert value == pytest.approx(hand, rel=0.04)
    assert value > 1.5 * math.dist(start, goal)  # far from the straight line (2 m)


@pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba not installed: the scipy path is the only one")
def test_kernel_matches_scipy_reference():
    rng = np.random.default_rng(3)
    occ = rng.random((60, 70)) < 0.25
    walls = ctg.collision_walls(grid(occ))
    for goal in (np.array(centre(30, 35)) + 0.02, np.array([12.0, -3.0])):
        occ_goal = walls.copy()
        cells, dist, status = ctg.seeds(occ_goal, RES, np.zeros(2), goal)
        if status == ctg.GOAL_IN_OBSTACLE:
            occ_goal[30, 35] = False
            cells, dist, status = ctg.seeds(occ_goal, RES, np.zeros(2), goal)
        fast = ctg.search(occ_goal, cells, dist, RES)
        ref = ctg.search_scipy(occ_goal, cells, dist, RES)
        np.testing.assert_array_equal(np.isfinite(fast), np.isfinite(ref))
        np.testing.assert_allclose(fast[np.isfinite(fast)], ref[np.isfinite(ref)], atol=1e-9)
        assert np.isfinite(fast).sum() > 100  # the test means something


def test_walls_are_the_footprint_collision_field():
    # One occupied cell, the truck's circles (r = 0.283 m): cells within r are walls for the search.
    occ = np.zeros((40, 40), bool)
    occ[20, 20] = True
    cm = grid(occ, CircleFootprint.covering(VehicleConfig()))
    walls = ctg.collision_walls(cm)
    assert walls[20, 20] and walls[20, 22] and not walls[20, 24]
    np.testing.assert_array_equal(walls, cm.distance <= cm.footprint.radius)


def test_goal_outside_window_seeds_the_border_with_the_straight_line():
    # Window [0, 5] x [0, 5], goal 3 m east of it. Free space: the field is the straight line from
    # the nearest border cell, i.e. |p - goal| up to the discretisation.
    cm = grid(np.zeros((50, 50), bool))
    goal = np.array([8.0, 2.5])
    field = ctg.goal_field(cm, goal)
    assert field.status == ctg.OUTSIDE and not field.fallback
    for p in [(4.95, 2.55), (2.5, 2.5), (0.5, 4.5)]:
        assert at(field, *p) == pytest.approx(math.dist(p, goal), rel=0.03)
    # A wall across the east edge with a gap at the top: the way out is through the gap.
    occ = np.zeros((50, 50), bool)
    occ[:40, 45:47] = True
    field = ctg.goal_field(grid(occ), goal)
    p = (2.5, 2.5)
    gap = centre(40, 47)
    assert at(field, *p) == pytest.approx(math.dist(p, gap) + math.dist(gap, goal), rel=0.05)
    # Queries outside the window add their straight line to the nearest cell centre.
    assert at(field, 6.0, 4.5) == pytest.approx(at(field, 4.95, 4.5) + 1.05, abs=1e-6)


def test_field_is_cached_per_costmap_and_goal():
    cm = grid(np.zeros((30, 30), bool))
    a = ctg.goal_field(cm, np.array([1.0, 1.0]))
    assert ctg.goal_field(cm, np.array([1.0, 1.0])) is a
    b = ctg.goal_field(cm, np.array([2.0, 1.0]))
    assert b is not a and at(b, 2.0, 1.0) < 0.1


def _cup() -> Costmap:
    """A closed box (rows/cols 10..30 walls) with the goal inside: unreachable from outside."""
    occ = np.zeros((50, 50), bool)
    occ[10:31, 10] = occ[10:31, 30] = occ[10, 10:31] = occ[30, 10:31] = True
    return grid(occ)


def _states_from(x: float, y: float, n: int = 6) -> np.ndarray:
    rng = np.random.default_rng(0)
    states = np.zeros((n, 8, 3))
    states[:, :, 0] = x + np.cumsum(rng.normal(0, 0.3, (n, 8)), axis=1)
    states[:, :, 1] = y + np.cumsum(rng.normal(0, 0.3, (n, 8)), axis=1)
    states[:, 0, :2] = x, y
    return states


@pytest.mark.parametrize("case", ["goal_in_obstacle", "unreachable", "no_free_border"])
def test_fallbacks_use_the_straight_line_and_say_why(case):
    goal = np.array([2.05, 2.05])
    if case == "goal_in_obstacle":
        occ = np.zeros((50, 50), bool)
        occ[18:23, 18:23] = True
        cm, start = grid(occ), (0.5, 0.5)
    elif case == "unreachable":
        cm, start = _cup(), (0.5, 0.5)  # goal inside the closed box, robot outside
    else:
        occ = np.zeros((50, 50), bool)
        occ[[0, -1], :] = occ[:, [0, -1]] = True
        cm, start, goal = grid(occ), (2.5, 2.5), np.array([9.0, 2.5])
    config = CostConfig(goal_distance="geodesic")
    states = _states_from(*start)
    controls = np.zeros((states.shape[0], states.shape[1] - 1, 2))
    result = trajectory_cost(states, controls, cm, goal, config)
    straight = trajectory_cost(states, controls, cm, goal, CostConfig())
    assert np.isfinite(result.total).all()
    np.testing.assert_allclose(result.total, straight.total)
    message = ctg.fallback_message(cm)
    assert message.startswith("geodesic cost-to-go fell back to the straight line")
    expected = {"goal_in_obstacle": ctg.GOAL_IN_OBSTACLE, "unreachable": ctg.START_UNREACHED,
                "no_free_border": ctg.NO_FREE_BORDER}[case]
    assert cm.cost_to_go_cache[1].fallback == expected


def test_a_non_finite_goal_is_refused_without_a_crash():
    field = ctg.goal_field(grid(np.zeros((20, 20), bool)), np.array([np.nan, 1.0]))
    assert field.euclidean and field.status == ctg.INVALID_GOAL
    field.distance(np.zeros((1, 2, 3)))
    assert "not finite" in field.message()


def test_unreached_cells_are_finite_and_worse_than_reached_ones():
    cm = _cup()
    goal = np.array([0.5, 0.5])  # outside the box; the box inside is unreached
    field = ctg.goal_field(cm, goal)
    assert np.isfinite(field.values).all()
    inside, outside = field.values[20, 20], field.values[45, 45]  # (2.05, 2.05), (4.55, 4.55)
    assert not field.reached[20, 20] and field.reached[45, 45]
    assert inside > outside  # inside is closer in a straight line but unreachable
    # From a start inside the box, the evaluation falls back to the straight line.
    d = field.distance(np.array([[[2.0, 2.0, 0.0], [1.5, 1.5, 0.0]]]))
    assert field.fallback == ctg.START_UNREACHED
    np.testing.assert_allclose(d, [[math.dist((2, 2), goal), math.dist((1.5, 1.5), goal)]])
    field.distance(np.array([[[4.5, 4.5, 0.0]]]))
    assert field.fallback == ""  # the next evaluation from a reached start clears it


def test_geodesic_cost_ranks_the_way_round_above_the_dead_end():
    # Goal behind the L-wall: the straight-line cost prefers a trajectory that ends at the wall
    # (closer in a straight line); the geodesic cost prefers the one that heads for the wall's end.
    occ = np.zeros((50, 50), bool)
    occ[0:30, 20:22] = True
    cm = grid(occ)
    goal = np.array(centre(5, 30))
    t = np.linspace(0.0, 1.0, 11)
    dead_end = np.stack([1.0 + 0.8 * t, np.full_like(t, 0.55), np.zeros_like(t)], -1)  # east, to the wall
    round_ = np.stack([np.full_like(t, 1.0), 0.55 + 2.5 * t, np.zeros_like(t)], -1)  # north, towards the end
    states = np.stack([dead_end, round_])
    controls = np.zeros((2, 10, 2))
    euclid = trajectory_cost(states, controls, cm, goal, CostConfig(lambda_obs=0.0)).total
    geo = trajectory_cost(states, controls, cm, goal, CostConfig(lambda_obs=0.0, goal_distance="geodesic")).total
    assert euclid[0] < euclid[1] and geo[1] < geo[0]
    assert np.isfinite(geo).all() and ctg.fallback_message(cm) == ""


def test_goal_test_stays_euclidean_and_frozen_distance_is_geodesic():
    occ = np.zeros((50, 50), bool)
    occ[0:30, 20:22] = True
    cm = grid(occ)
    goal = np.array(centre(5, 30))
    geo = CostConfig(goal_distance="geodesic", lambda_obs=0.0, c_collided=0.0)
    # One state on the goal: reached (Euclidean test); one trajectory into the wall: the frozen
    # d_c is the field's value at the first colliding state (not its straight line).
    states = np.array([[[goal[0], goal[1], 0.0]] * 3,
                       [[1.85, 0.55, 0.0], [2.05, 0.55, 0.0], [2.25, 0.55, 0.0]]])
    result = trajectory_cost(states, np.zeros((2, 2, 2)), cm, goal, geo)
    assert result.reached[0] and not result.reached[1] and result.collided[1]
    field = cm.cost_to_go_cache[1]
    d = field.distance(states[1:])[0]
    assert result.total[1] == pytest.approx(geo.lambda_dist * (d[0] + 2 * d[1]))
    assert d[1] > 2.0 * math.dist(states[1, 1, :2], goal)  # the wall is "far" by the way round
    assert result.min_goal_distance[1] == pytest.approx(math.dist(states[1, 2, :2], goal))


def test_goal_distance_option_is_validated():
    with pytest.raises(ValueError, match="goal_distance"):
        CostConfig(goal_distance="manhattan")
    assert CostConfig().goal_distance == "euclidean"  # the paper's setting stays the default


def test_ros_parameter_sets_the_option():
    from uge_mpc_ros.ros.params import SPEC_BY_NAME, check_value, settings_from_values

    spec = SPEC_BY_NAME["cost.goal_distance"]
    assert spec.default == "euclidean"
    assert settings_from_values({"cost.goal_distance": "geodesic"}).cost.goal_distance == "geodesic"
    with pytest.raises(ValueError):
        settings_from_values({"cost.goal_distance": "bogus"})
    with pytest.raises(ValueError):
        check_value(spec, 1.0)


def test_bench_flag_reaches_the_cost_and_the_resume_check(tmp_path):
    import argparse

    from uge_mpc_ros.bench import mpc
    from uge_mpc_ros.commands import bench

    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    args = parser.parse_args(["mpc", "--goal-distance", "geodesic"])
    assert args.goal_distance == "geodesic"
    with pytest.raises(SystemExit):
        parser.parse_args(["mpc", "--goal-distance", "bogus"])
    config = mpc.MpcBenchConfig(worlds=("mpc_1",), methods=("mppi",), runs=1, goal_distance="geodesic")
    assert config.meta()["goal_distance"] == "geodesic"
    assert all(s["goal_distance"] == "geodesic" for s in mpc.specs(config))
    with pytest.raises(ValueError):
        mpc.MpcBenchConfig(goal_distance="bogus")
    # --resume refuses a results file made with the other distance.
    import json

    (tmp_path / "results.json").write_text(json.dumps({"meta": config.meta() | {"goal_distance": "euclidean"},
                                                       "trials": []}))
    with pytest.raises(ValueError, match="goal_distance"):
        mpc.main(config, tmp_path, resume=True, figures=False)


@pytest.mark.parametrize("method", ["uge", "mppi"])
def test_geodesic_option_escapes_the_corner_pocket_where_euclidean_stays(method):
    """mpc_3 (corner pocket on the straight line), budget 512, truck actuator, seed 0, 14 s: with
    the straight line both methods stay in the pocket; with the cost-to-go they arrive."""
    from uge_mpc_ros.bench.settings import method_settings
    from uge_mpc_ros.navigator import Navigator
    from uge_mpc_ros.sim import SimConfig, navigator_settings, simulate
    from uge_mpc_ros.world import World, resolve_world_path

    world = World.load(resolve_world_path("mpc_3"))
    sim = SimConfig(time_limit=14.0)
    results = {}
    for distance in ("euclidean", "geodesic"):
        settings = navigator_settings(method, method_settings(method, 512, seed=0), VehicleConfig(),
                                      CostConfig(goal_distance=distance), sim)
        results[distance] = simulate(world, Navigator(settings), VehicleConfig(), sim, seed=0)
    assert results["geodesic"].success and results["geodesic"].reason == "goal"
    assert not results["euclidean"].success and results["euclidean"].reason == "time_limit"
    # Trapped means still south of the wall (y = 9) that the way out goes round.
    assert results["euclidean"].states[-1, 1] < 9.0


def test_navigator_reports_the_fallback_and_drives_safely():
    import math as m
    from dataclasses import replace

    from uge_mpc_ros.controllers import make_config
    from uge_mpc_ros.navigator import DRIVING, Navigator, NavigatorSettings, Scan

    settings = NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60),
                                 cost=CostConfig(goal_distance="geodesic"))
    ranges = np.full(360, np.inf)
    ranges[170:191] = 3.0  # a wall 3 m ahead (beam 180 points straight ahead)

    def cycles(goal, n=3):
        nav = Navigator(settings)
        nav.set_goal(np.array(goal))
        out = []
        for k in range(n):
            nav.on_odom(100 * k * 1_000_000, np.zeros(3))
            nav.on_scan(100 * k * 1_000_000, Scan(ranges, -m.pi, 2 * m.pi / 360, 0.15, 10.0))
            out.append(nav.cycle((100 * k + 20) * 1_000_000))
        return out

    for c in cycles([3.3, 0.0]):  # on the wall (+ the LiDAR's 0.25 m offset): in the collision field
        assert c.status == DRIVING and np.isfinite(c.command).all() and np.isfinite(c.best_cost)
        assert any("fell back to the straight line: goal inside an obstacle" in f for f in c.faults)
    for c in cycles([1.0, 4.0]):
        assert c.status == DRIVING and not any("cost-to-go" in f for f in c.faults)
    assert replace(settings, cost=CostConfig()).cost.goal_distance == "euclidean"


# -- cost.geodesic_clearance: gaps a truck cannot turn into are closed to the search --------------
def _gap_wall(gap: float) -> Costmap:
    """10 x 6 m window (outside free), the truck's covering circles (radius 0.283 m); a 0.2 m
    wall along y = 3 from x = 2.5 to the window's east edge with a ``gap`` m opening centred on
    x = 5 (the way round is its west end, 2.5 m from the window's west edge)."""
    occ = np.zeros((60, 100), bool)
    xs = (np.arange(100) + 0.5) * RES
    occ[29:31, :] = (np.abs(xs - 5.0) > gap / 2) & (xs > 2.5)
    return grid(occ, CircleFootprint.covering(VehicleConfig()))


def test_a_gap_narrower_than_twice_radius_plus_clearance_is_closed_to_the_search():
    """A 1.2 m opening: open to the footprint circle (2 x 0.283 < 1.2), so the field through it
    is about the 2 m straight line; at clearance 0.4 m (2 x 0.683 > 1.2) it is closed and the
    way round the wall's west end (x = 2.5 less the 0.683 m kept: >= 2 hypot(3.18, 1) ~ 6.7 m)
    is the field; at 0.2 m (2 x 0.483 < 1.2) it stays open."""
    cm = _gap_wall(1.2)
    goal, start = np.array([5.0, 4.0]), (5.0, 2.0)
    assert at(ctg.compute(cm, goal), *start) == pytest.approx(2.0, abs=0.1)
    assert at(ctg.compute(cm, goal, 0.2), *start) == pytest.approx(2.0, abs=0.1)
    closed = ctg.compute(cm, goal, 0.4)
    assert at(closed, *start) >= 2 * math.hypot(5.0 - 2.5 + 0.683, 1.0) - 0.1 and closed.fallback == ""
    # the walls of the search, not of collisions: the costmap's collision test is unchanged
    assert not cm.collides(np.array([[5.0, 3.0, math.pi / 2]]))[0]


def test_a_goal_within_the_clearance_of_a_wall_stays_reachable():
    """The goal 0.35 m from the wall (inside radius + clearance 0.683 m): the field is seeded
    there and is the path length (about the straight line), not the straight-line fallback."""
    cm = _gap_wall(0.0)  # a closed wall
    goal = np.array([2.0, 3.45])  # 0.35 m above the wall's top face
    field = ctg.compute(cm, goal, 0.4)
    assert field.status == ctg.OK
    value = at(field, 2.0, 5.5)
    assert field.fallback == "" and value == pytest.approx(2.05, abs=0.15)


def test_the_cache_keeps_one_field_per_clearance():
    cm = _gap_wall(1.2)
    goal = np.array([5.0, 4.0])
    open_field = ctg.goal_field(cm, goal)
    closed = ctg.goal_field(cm, goal, 0.4)
    assert closed is not open_field and at(closed, 5.0, 2.0) > at(open_field, 5.0, 2.0) + 5.0
    assert ctg.goal_field(cm, goal, 0.4) is closed


def test_geodesic_clearance_reaches_the_goal_term_and_is_validated():
    """The cost of a state in front of a closed gap counts the way round (the term reads the
    option); out-of-range values are refused with the field's name."""
    cm = _gap_wall(1.2)
    goal = np.array([5.0, 4.0])
    states = np.array([[[5.0, 2.0, math.pi / 2]] * 2])
    controls = np.zeros((1, 1, 2))
    cost = {c: trajectory_cost(states, controls, cm, goal, CostConfig(goal_distance="geodesic", lambda_obs=0.0,
                                                                     geodesic_clearance=c), np.ones(2)).total[0]
            for c in (0.0, 0.4)}
    assert cost[0.4] > cost[0.0] + 5.0
    for bad in (-0.1, 2.5, float("nan")):
        with pytest.raises(ValueError, match="geodesic_clearance"):
            CostConfig(geodesic_clearance=bad)
