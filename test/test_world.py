"""World files: loading, validation messages, and the exact geometry queries."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import yaml

from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.world import (
    World,
    WorldError,
    footprint_corners_xy,
    resolve_world_path,
    shipped_worlds,
)

VEHICLE = VehicleConfig()
TO_GOALS = [[6, 0], [6, -4], [-6, -4], [-6, 0], [-6, 4], [6, 4]]
MPC_WORLDS = [f"mpc_{i}" for i in range(1, 6)]

BASE = {
    "name": "t",
    "bounds": [0.0, 0.0, 10.0, 10.0],
    "start": [1.0, 1.0, 0.0],
    "goals": [[8.0, 8.0]],
    "goal_radius": 0.25,
    "obstacles": {"circles": [[5.0, 5.0, 0.5]], "polygons": [[[6, 1], [8, 1], [8, 3], [6, 3]]]},
}


def _with(**changes: object) -> dict:
    data = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        *parents, leaf = dotted.split("__")
        node = data
        for p in parents:
            node = node[p]
        if value is KeyError:
            del node[leaf]
        else:
            node[leaf] = value
    return data


# ------------------------------------------------------------------ shipped worlds
def test_all_expected_worlds_are_shipped() -> None:
    assert {"to_open", "to_cluttered", *MPC_WORLDS} <= set(shipped_worlds())


@pytest.mark.parametrize("name", shipped_worlds())
def test_every_shipped_world_loads_and_round_trips(name: str) -> None:
    world = World.load(resolve_world_path(name))
    assert world.name == name
    again = World.from_dict(yaml.safe_load(yaml.safe_dump(world.to_dict())), "round-trip")
    assert again.bounds == world.bounds
    np.testing.assert_array_equal(again.goals, world.goals)
    assert len(again.polygons) == len(world.polygons)


@pytest.mark.parametrize("name", ["to_open", "to_cluttered"])
def test_to_worlds_match_the_experiment(name: str) -> None:
    w = World.load(resolve_world_path(name))
    assert w.bounds == (-8.0, -6.0, 8.0, 6.0)
    np.testing.assert_array_equal(w.start, [0, 0, 0])
    np.testing.assert_array_equal(w.goals, TO_GOALS)
    assert w.goal_radius == 0.25


def test_cluttered_circles_block_every_direct_route_but_spare_start_and_goals() -> None:
    w = World.load(resolve_world_path("to_cluttered"))
    assert len(w.circles) > 0 and not w.polygons
    assert np.all((w.circles[:, 2] >= 0.3) & (w.circles[:, 2] <= 0.8))
    circles = shapely.buffer(shapely.points(w.circles[:, :2]), w.circles[:, 2])
    for goal in w.goals:
        route = shapely.LineString([w.start[:2], goal])
        assert shapely.intersects(route, circles).any(), f"direct route to {goal} is open"
    gaps = lambda p: np.hypot(*(w.circles[:, :2] - p).T) - w.circles[:, 2]  # noqa: E731
    assert gaps(w.start[:2]).min() >= 1.2
    for goal in w.goals:
        assert gaps(goal).min() >= 1.0


@pytest.mark.parametrize("name", MPC_WORLDS)
def test_mpc_worlds_have_concave_traps_on_the_way(name: str) -> None:
    w = World.load(resolve_world_path(name))
    assert w.bounds == (0.0, 0.0, 20.0, 20.0)
    np.testing.assert_allclose(w.start, [2, 2, math.pi / 2], atol=1e-7)
    np.testing.assert_array_equal(w.goals, [[18, 18]])
    polys = [shapely.Polygon(p) for p in w.polygons]
    assert any(p.area < 0.9 * p.convex_hull.area for p in polys), "no concave obstacle"
    assert shapely.intersects(shapely.LineString([w.start[:2], w.goals[0]]), polys).any()


def test_mpc_worlds_differ() -> None:
    worlds = [World.load(resolve_world_path(n)) for n in MPC_WORLDS]
    layouts = {tuple(np.concatenate(w.polygons).ravel()) for w in worlds}
    assert len(layouts) == len(MPC_WORLDS)


# ------------------------------------------------------------------ resolving
def test_resolve_by_name_suffix_and_path(tmp_path: Path) -> None:
    by_name = resolve_world_path("mpc_1")
    assert by_name.name == "mpc_1.yaml" and by_name.is_file()
    assert resolve_world_path("mpc_1.yaml") == by_name
    own = tmp_path / "mine.yaml"
    own.write_text(yaml.safe_dump(BASE))
    assert resolve_world_path(own) == own
    assert resolve_world_path(str(own)) == own


def test_resolve_finds_worlds_in_an_installed_share(tmp_path: Path, monkeypatch) -> None:
    share = tmp_path / "share" / "uge_mpc_ros" / "config" / "worlds"
    share.mkdir(parents=True)
    (share / "installed_only.yaml").write_text(yaml.safe_dump(BASE))
    monkeypatch.setattr("sys.prefix", str(tmp_path))
    assert resolve_world_path("installed_only") == share / "installed_only.yaml"
    assert "installed_only" in shipped_worlds()


def test_resolve_unknown_name_lists_the_shipped_worlds() -> None:
    with pytest.raises(WorldError, match=r"no_such_world: .*shipped: .*mpc_1"):
        resolve_world_path("no_such_world")


# ------------------------------------------------------------------ validation
MALFORMED = [
    # (data, key named in the message, problem named in the message)
    (_with(name=KeyError), "name", "missing required key"),
    (_with(bounds=KeyError), "bounds", "missing required key"),
    (_with(start=KeyError), "start", "missing required key"),
    (_with(goals=KeyError), "goals", "missing required key"),
    (_with(name=3), "name", "non-empty string"),
    (_with(bounds="0 0 10 10"), "bounds", "list of 4 numbers"),
    (_with(bounds=[0, 0, 10]), "bounds", "list of 4 numbers"),
    (_with(start=[1, 1]), "start", "list of 3 numbers"),
    (_with(start=[1, True, 0]), "start[1]", "expected a number"),
    (_with(start=[1, "1e0", 0]), "start[1]", "write 1.0e+3"),
    (_with(goals=[]), "goals", "non-empty list"),
    (_with(goals=[[8, 8, 0]]), "goals[0]", "list of 2 numbers"),
    (_with(bounds=[0, 0, float("inf"), 10]), "bounds[2]", "non-finite"),
    (_with(start=[1, float("nan"), 0]), "start[1]", "non-finite"),
    (_with(bounds=[10, 0, 0, 10]), "bounds", "xmin < xmax"),
    (_with(bounds=[0, 5, 10, 5]), "bounds", "ymin < ymax"),
    (_with(goal_radius=0.0), "goal_radius", "must be positive"),
    (_with(obstacle={}), "obstacle", "unknown key"),
    (_with(obstacles__boxes=[]), "obstacles.boxes", "unknown key"),
    (_with(obstacles=[1, 2]), "obstacles", "expected a mapping"),
    (_with(obstacles__circles=[[5, 5, 0.0]]), "obstacles.circles[0]", "non-positive radius"),
    (_with(obstacles__circles=[[5, 5, -1]]), "obstacles.circles[0]", "non-positive radius"),
    (_with(obstacles__circles=[[5, 5]]), "obstacles.circles[0]", "list of 3 numbers"),
    (_with(obstacles__circles={"a": 1}), "obstacles.circles", "expected a list"),
    (_with(obstacles__polygons=[[[1, 1], [2, 2]]]), "obstacles.polygons[0]", "open/degenerate"),
    (_with(obstacles__polygons=[[[3, 3], [4, 3], [3, 3]]]), "obstacles.polygons[0]", "open/"),
    (_with(obstacles__polygons=[[[2, 2], [4, 2], [6, 2]]]), "obstacles.polygons[0]", "zero area"),
    (_with(obstacles__polygons=[[[2, 2], [3, 3], [2, "x"]]]), "obstacles.polygons[0][2][1]", "num"),
    (
        _with(obstacles__polygons=[[[6, 1], [8, 3], [8, 1], [6, 3]]]),
        "obstacles.polygons[0]",
        "self-intersecting polygon (Self-intersection at 7.0 2.0)",
    ),
    (_with(start=[5.2, 5.0, 0.0]), "start", "inside an obstacle"),
    (_with(start=[7.0, 2.0, 0.0]), "start", "inside an obstacle"),
    (_with(start=[11.0, 1.0, 0.0]), "start", "outside the bounds"),
    (_with(goals=[[8, 8], [10.5, 8]]), "goals[1]", "outside the bounds"),
    (_with(goals=[[8, 8], [7.5, 2.5]]), "goals[1]", "inside an obstacle"),
    (_with(goals=[[5.0, 5.4]]), "goals[0]", "inside an obstacle"),
]


@pytest.mark.parametrize(("data", "key", "problem"), MALFORMED)
def test_malformed_world_is_refused_with_file_key_and_problem(
    tmp_path: Path, data: dict, key: str, problem: str
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(WorldError) as err:
        World.load(path)
    assert str(err.value).startswith(f"{path}: {key}: "), str(err.value)
    assert problem in str(err.value)


def test_world_error_is_a_value_error() -> None:
    assert issubclass(WorldError, ValueError)


def test_unreadable_and_not_yaml_files(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match=r"missing\.yaml: cannot read file"):
        World.load(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\nbounds: 1\n")
    with pytest.raises(WorldError, match=r"bad\.yaml: not valid YAML .*line \d+"):
        World.load(bad)
    bad.write_text("- just\n- a list\n")
    with pytest.raises(WorldError, match=r"bad\.yaml: top level: expected a mapping"):
        World.load(bad)
    bad.write_text("")
    with pytest.raises(WorldError, match=r"bad\.yaml: top level: expected a mapping"):
        World.load(bad)


def test_repeated_closing_vertex_is_allowed_and_dropped() -> None:
    w = World.from_dict(_with(obstacles__polygons=[[[6, 1], [8, 1], [8, 3], [6, 3], [6, 1]]]))
    assert w.polygons[0].shape == (4, 2)


def test_optional_keys_default() -> None:
    w = World.from_dict(_with(goal_radius=KeyError, obstacles=KeyError))
    assert w.goal_radius == 0.25 and w.circles.shape == (0, 3) and w.polygons == ()
    assert not w.footprint_collides([5.0, 5.0, 0.0], VEHICLE)


def test_arrays_are_read_only() -> None:
    w = World.from_dict(BASE)
    with pytest.raises(ValueError):
        w.goals[0, 0] = 1.0


# ------------------------------------------------------------------ geometry
WORLD = World.from_dict(BASE, "test")  # circle r=0.5 at (5, 5); square [6, 8] x [1, 3]


def test_is_occupied_xy_vectorised() -> None:
    x = np.array([[5.0, 5.49, 5.51], [7.0, 6.01, 5.99], [-0.1, 10.1, 1.0]])
    y = np.array([[5.0, 5.0, 5.0], [2.0, 1.5, 1.5], [5.0, 5.0, 1.0]])
    expected = [[True, True, False], [True, True, False], [True, True, False]]
    np.testing.assert_array_equal(WORLD.is_occupied_xy(x, y), expected)
    assert WORLD.is_occupied_xy(5.0, 5.0).shape == ()


def test_footprint_corners_follow_the_offset() -> None:
    corners = footprint_corners_xy([1.0, 2.0, math.pi / 2], VEHICLE)
    # length 0.8 along +y from 0.15 behind to 0.65 ahead of the rear axle, width 0.5 along x
    np.testing.assert_allclose(corners.min(0), [0.75, 1.85], atol=1e-12)
    np.testing.assert_allclose(corners.max(0), [1.25, 2.65], atol=1e-12)


# The footprint spans 0.15 behind to 0.65 ahead of the rear axle and +-0.25 sideways.
@pytest.mark.parametrize(
    ("state", "hit"),
    [
        ([3.8, 5.0, 0.0], False),  # nose at 4.45, circle from x = 4.5
        ([3.9, 5.0, 0.0], True),  # nose at 4.55
        ([6.2, 5.0, math.pi], False),  # facing -x: nose at 5.55, circle up to 5.5
        ([6.1, 5.0, math.pi], True),  # nose at 5.45
        ([5.7, 5.0, 0.0], False),  # tail at 5.55
        ([5.6, 5.0, 0.0], True),  # tail at 5.45
        ([5.0, 4.24, 0.0], False),  # left side at y = 4.49, circle from 4.5
        ([5.0, 4.26, 0.0], True),  # left side at 4.51
        ([5.3, 1.8, 0.0], False),  # nose at 5.95, square from x = 6
        ([5.4, 1.8, 0.0], True),  # nose at 6.05
        ([7.0, 3.7, -math.pi / 2], False),  # pointing down: nose at y = 3.05, square top at 3
        ([7.0, 3.6, -math.pi / 2], True),  # nose at 2.95
        ([8.0, 3.4, -3 * math.pi / 4], True),  # diagonal: a nose corner dips into the square
        ([8.0, 3.7, -3 * math.pi / 4], False),  # lowest corner at y = 3.06
        ([9.3, 8.0, 0.0], False),  # nose at 9.95, wall at 10
        ([9.4, 8.0, 0.0], True),  # nose beyond the wall
        ([1.0, 0.2, 0.0], True),  # right side below y = 0
        ([0.1, 5.0, 0.0], True),  # tail behind x = 0
    ],
)
def test_footprint_collides_hand_placed(state: list[float], hit: bool) -> None:
    assert bool(WORLD.footprint_collides(np.array(state), VEHICLE)) is hit


def test_footprint_collides_batched_matches_shapely_ground_truth() -> None:
    rng = np.random.default_rng(0)
    states = np.column_stack(
        [rng.uniform(-0.5, 10.5, 4000), rng.uniform(-0.5, 10.5, 4000), rng.uniform(-4, 4, 4000)]
    ).reshape(40, 100, 3)
    got = WORLD.footprint_collides(states, VEHICLE)
    assert got.shape == (40, 100)
    obstacles = shapely.union_all(
        [shapely.Point(5, 5).buffer(0.5, quad_segs=512), shapely.Polygon(WORLD.polygons[0])]
    )
    free = shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)])
    feet = WORLD.footprint_polygons(states, VEHICLE)
    truth = shapely.intersects(feet, obstacles) | ~shapely.within(feet, free)
    clearance = WORLD.clearance(states, VEHICLE)
    sure = (clearance > 1e-3) | (got & truth)  # skip grazing states where the buffer differs
    np.testing.assert_array_equal(got[sure], truth[sure])
    assert 0.2 < got.mean() < 0.8
    np.testing.assert_array_equal(got, clearance <= 0)


def test_clearance_known_values() -> None:
    # nose at 3.15, circle surface at 4.5 -> 1.35 (the tail is 2.35 from the wall x = 0)
    np.testing.assert_allclose(WORLD.clearance([2.5, 5.0, 0.0], VEHICLE), 1.35, atol=1e-12)
    # tail at 0.35 from the wall x = 0, everything else further
    np.testing.assert_allclose(WORLD.clearance([0.5, 7.0, 0.0], VEHICLE), 0.35, atol=1e-12)
    # nose at 4.0, circle at 4.5 -> 0.5; walls further
    np.testing.assert_allclose(WORLD.clearance([3.35, 5.0, 0.0], VEHICLE), 0.5, atol=1e-12)
    # square top at y = 3, footprint bottom edge at y = 3.6 -> 0.6
    np.testing.assert_allclose(WORLD.clearance([6.7, 3.85, 0.0], VEHICLE), 0.6, atol=1e-12)
    assert WORLD.clearance([7.0, 2.0, 0.0], VEHICLE) == 0.0
    assert WORLD.clearance(np.zeros((2, 3, 3)) + [2, 5, 0], VEHICLE).shape == (2, 3)


def test_goal_reached() -> None:
    xy = np.array([[8.0, 8.0], [8.25, 8.0], [8.0, 8.26], [1.0, 1.0]])
    np.testing.assert_array_equal(WORLD.goal_reached(xy), [True, True, False, False])
    two = World.from_dict(_with(goals=[[8, 8], [2, 8]]))
    assert two.goal_reached([2.1, 8.1], goal_index=1) and not two.goal_reached([2.1, 8.1])
