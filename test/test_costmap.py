"""Costmap: cells, inflation, footprint collision, outside and NaN handling, rasterisation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely import affinity

from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig, rasterize
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.world import World, resolve_world_path

POINT = CircleFootprint((0.0,), 0.01)  # a footprint that is (almost) a point


def grid_map(occupied: np.ndarray, resolution: float = 0.1, origin=(-1.0, -1.0), footprint=POINT,
             inflation: InflationConfig = InflationConfig(), outside_cost: float = 1.0) -> Costmap:
    return Costmap(occupied, resolution, origin, footprint, inflation, outside_cost)


def cell_centre(costmap: Costmap, row: int, col: int) -> tuple[float, float]:
    return (costmap.origin[0] + (col + 0.5) * costmap.resolution, costmap.origin[1] + (row + 0.5) * costmap.resolution)


def test_a_marked_cell_is_occupied_where_it_should_be() -> None:
    occupied = np.zeros((20, 30), bool)
    occupied[5, 12] = True  # row = y, column = x
    cm = grid_map(occupied)
    x, y = cell_centre(cm, 5, 12)
    assert (x, y) == pytest.approx((0.25, -0.45))
    assert cm.point_cost(x, y) == 1.0
    assert cm.point_cost(x + 0.1, y) == 0.0 and cm.point_cost(x, y + 0.1) == 0.0
    # The cell spans [0.2, 0.3) x [-0.5, -0.4): inside its edges, not beyond.
    assert cm.point_cost(0.2001, -0.4999) == 1.0 and cm.point_cost(0.3001, -0.45) == 0.0
    assert cm.distance[5, 12] == 0.0
    assert cm.distance[5, 15] == pytest.approx(0.25)  # three centres away, minus half a cell
    assert cm.distance[9, 12] == pytest.approx(0.35)
    assert cm.footprint_cost(np.array([x, y, 1.0])) == 1.0
    assert cm.collides(np.array([x, y, 0.0])) and not cm.collides(np.array([x + 0.2, y, 0.0]))
    assert cm.extent == pytest.approx((-1.0, 2.0, -1.0, 1.0))


def test_inflation_decreases_with_distance() -> None:
    occupied = np.zeros((3, 60), bool)
    occupied[1, 10] = True
    radius, infl = 0.1, InflationConfig(inflation_radius=0.6, cost_scaling=5.0, inscribed_cost=0.99)
    cm = grid_map(occupied, 0.05, (0.0, 0.0), CircleFootprint((0.0,), radius), infl, outside_cost=0.0)
    cols = np.arange(10, 60)
    xs = cm.origin[0] + (cols + 0.5) * cm.resolution
    states = np.column_stack([xs, np.full_like(xs, 0.075), np.zeros_like(xs)])
    cost = cm.footprint_cost(states)
    clearance = (cols - 10) * 0.05 - 0.025 - radius  # edge of the marked cell to the circle
    clearance[0] = -radius
    assert np.all(np.diff(cost) <= 0)
    assert np.all(cost[clearance <= 0] == 1.0)
    band = (clearance > 0) & (clearance < 0.6)
    assert band.sum() > 5 and np.all(np.diff(cost[band]) < 0)  # strictly decreasing in the band
    np.testing.assert_allclose(cost[band], 0.99 * np.exp(-5.0 * clearance[band]), rtol=1e-9)
    assert np.all(cost[clearance >= 0.6] == 0.0)


def test_rotated_footprint_near_a_wall(vehicle: VehicleConfig) -> None:
    """Wall at x >= 2: the 0.8 m truck facing it hits it, turned sideways or away it does not."""
    wall = np.array([[2.0, -3.0], [4.0, -3.0], [4.0, 3.0], [2.0, 3.0]])
    cm = Costmap.from_shapes((-2.0, -3.0, 6.0, 3.0), np.zeros((0, 3)), [wall], vehicle)
    # Rear axle at x = 1.4: the body reaches 1.4 + 0.25 + 0.4 = 2.05 facing +x.
    facing, sideways, away = (np.array([1.4, 0.0, th]) for th in (0.0, math.pi / 2, math.pi))
    assert cm.collides(facing)
    assert not cm.collides(sideways)  # reaches x = 1.4 + 0.25
    assert not cm.collides(away)  # rear end at 1.4 + 0.15
    assert cm.collides(np.array([1.8, 0.0, math.pi / 2]))  # sideways, its side at x = 2.05


def footprint_xy(states: np.ndarray, vehicle: VehicleConfig) -> np.ndarray:
    """World corners (N, 4, 2) of the footprint rectangle, computed here independently."""
    c, s = np.cos(states[:, 2]), np.sin(states[:, 2])
    body = vehicle.footprint_corners()
    x = states[:, None, 0] + c[:, None] * body[:, 0] - s[:, None] * body[:, 1]
    y = states[:, None, 1] + s[:, None] * body[:, 0] + c[:, None] * body[:, 1]
    return np.stack([x, y], axis=-1)


@pytest.mark.parametrize("angle", [0.0, 17.0, 45.0])
def test_footprint_collision_is_sound_and_tight_against_exact_geometry(vehicle: VehicleConfig, angle: float) -> None:
    """Every pose whose exact rectangle overlaps an obstacle collides; every pose farther than
    the covering circles' overhang plus two cells does not."""
    upright = shapely.Polygon([[2.0, -3.0], [4.0, -3.0], [4.0, 3.0], [2.0, 3.0]])
    wall = affinity.rotate(upright, angle, origin=(2.0, 0.0))
    disc = (0.5, 2.2, 0.4)
    res = 0.05
    cm = Costmap.from_shapes((-2.0, -3.0, 6.0, 3.5), np.array([disc]), [np.array(wall.exterior.coords)[:-1]],
                             vehicle, resolution=res)
    obstacles = shapely.union(wall, shapely.Point(disc[:2]).buffer(disc[2], quad_segs=64))
    rng = np.random.default_rng(int(angle))
    states = rng.uniform([-0.5, -1.0, -math.pi], [2.6, 2.6, math.pi], (4000, 3))
    rects = shapely.polygons(footprint_xy(states, vehicle))
    overlaps = shapely.intersects(rects, obstacles)
    distance = shapely.distance(rects, obstacles)
    collides = cm.collides(states)
    fp, half_l, c = cm.footprint, vehicle.length / 2, vehicle.footprint_offset
    overhang = max(fp.offsets[-1] + fp.radius - (c + half_l), (c - half_l) - (fp.offsets[0] - fp.radius),
                   fp.radius - vehicle.width / 2)
    assert overlaps.sum() > 500 and (~overlaps).sum() > 500  # both kinds well represented
    assert not np.any(overlaps & ~collides)
    assert not np.any(collides & (distance > overhang + 2 * res))


# The footprint lookup has a compiled path and the numpy reference: both must behave.
LOOKUPS = ["footprint_cost", "footprint_cost_numpy"]


@pytest.mark.parametrize("lookup", LOOKUPS)
@pytest.mark.parametrize("outside_cost", [0.0, 0.4, 1.0])
def test_outside_the_grid_costs_outside_cost(outside_cost: float, lookup: str) -> None:
    cm = grid_map(np.zeros((20, 20), bool), outside_cost=outside_cost)  # covers [-1, 1]^2, free
    inside = np.array([[0.0, 0.0, 0.0], [0.9, -0.9, 2.0]])
    outside = np.array([[5.0, 0.0, 0.0], [0.0, -1.01, 0.0], [-30.0, 40.0, 1.0], [1e300, 0.0, 0.0]])
    np.testing.assert_array_equal(getattr(cm, lookup)(inside), 0.0)
    np.testing.assert_array_equal(getattr(cm, lookup)(outside), outside_cost)
    np.testing.assert_array_equal(cm.point_cost(outside[:, 0], outside[:, 1]), outside_cost)
    np.testing.assert_array_equal(cm.point_cost(inside[:, 0], inside[:, 1]), 0.0)


@pytest.mark.parametrize("lookup", LOOKUPS)
def test_non_finite_states_land_on_the_border(lookup: str) -> None:
    cm = grid_map(np.zeros((20, 20), bool), outside_cost=1.0)
    bad = np.array([[np.nan, 0.0, 0.0], [0.0, np.nan, 0.0], [0.0, 0.0, np.nan], [np.inf, 0.0, 0.0],
                    [-np.inf, -np.inf, 0.0], [0.0, 0.0, np.inf]])
    with np.errstate(invalid="ignore"):  # cos(inf) warns; the answer is what matters
        cost = getattr(cm, lookup)(bad)
        collides = cm.collides(bad)
    np.testing.assert_array_equal(cost, 1.0)
    assert collides.all()
    free = grid_map(np.zeros((20, 20), bool), outside_cost=0.0)
    with np.errstate(invalid="ignore"):
        np.testing.assert_array_equal(getattr(free, lookup)(bad), 0.0)


def test_cost_is_in_unit_interval_on_a_cluttered_world(vehicle: VehicleConfig) -> None:
    world = World.load(resolve_world_path("to_cluttered"))
    cm = Costmap.from_world(world, vehicle)
    rng = np.random.default_rng(9)
    states = rng.uniform([-9.0, -7.0, -4.0], [9.0, 7.0, 4.0], (50, 200, 3))
    cost = cm.footprint_cost(states)
    assert cost.shape == (50, 200)
    assert np.all((cost >= 0.0) & (cost <= 1.0))
    assert np.any(cost == 1.0) and np.any(cost == 0.0) and np.any((cost > 0) & (cost < 1))
    np.testing.assert_array_equal(cm.collides(states), cost >= 1.0)
    assert cm.footprint_cost(np.array(world.start)) < 1.0


def test_open_world_costmap(open_costmap: Costmap, open_world: World) -> None:
    assert open_costmap.footprint_cost(np.array(open_world.start)) == 0.0
    assert open_costmap.collides(np.array([7.9, 0.0, 0.0]))  # the body pokes through x = 8
    assert open_costmap.collides(np.array([0.0, 20.0, 0.0]))  # off the grid
    assert open_costmap.point_cost(-8.2, 0.0) == 1.0 and open_costmap.point_cost(-7.8, 0.0) == 0.0


# --- rasterisation ---------------------------------------------------------------------------
def cell_centres(bounds, resolution: float, margin: float, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    xs = bounds[0] - margin + (np.arange(shape[1]) + 0.5) * resolution
    ys = bounds[1] - margin + (np.arange(shape[0]) + 0.5) * resolution
    return np.meshgrid(xs, ys)


def test_rasterize_circle_and_concave_polygon() -> None:
    bounds, res, margin = (0.0, 0.0, 6.0, 4.0), 0.05, 0.5
    circle = (1.5, 2.0, 0.7)
    l_shape = np.array([[3.0, 0.5], [5.5, 0.5], [5.5, 1.2], [3.8, 1.2], [3.8, 3.5], [3.0, 3.5]])
    occupied, origin = rasterize(bounds, np.array([circle]), [l_shape], res, margin)
    assert origin == pytest.approx((-0.5, -0.5))
    assert occupied.shape == (round(5.0 / res), round(7.0 / res))
    gx, gy = cell_centres(bounds, res, margin, occupied.shape)
    points = shapely.points(gx, gy)
    shapes = shapely.union(shapely.Point(circle[:2]).buffer(circle[2], quad_segs=128), shapely.Polygon(l_shape))
    outside_bounds = (gx < 0) | (gx > 6) | (gy < 0) | (gy > 4)
    inside = shapely.contains(shapes, points)
    near = shapely.distance(shapes, points) <= 0.5 * math.sqrt(2) * res + 1e-9
    assert np.all(occupied[inside]) and np.all(occupied[outside_bounds])
    assert not np.any(occupied & ~near & ~outside_bounds)  # no stray cells
    # The notch of the L (x in (3.8, 5.5), y in (1.2, 3.5)) stays free away from its edges.
    assert not occupied[(gx > 4.0) & (gx < 5.3) & (gy > 1.4) & (gy < 3.3)].any()
    circle_cells = occupied & (np.hypot(gx - 1.5, gy - 2.0) < 1.0)
    assert circle_cells.sum() * res**2 == pytest.approx(math.pi * 0.7**2, rel=0.12)


def test_thin_obstacles_are_not_lost_between_cell_centres() -> None:
    res = 0.1
    sliver = np.array([[1.02, 0.0], [1.03, 0.0], [1.03, 2.0], [1.02, 2.0]])  # 1 cm wide, off-centre
    occupied, _ = rasterize((0.0, 0.0, 2.0, 2.0), np.zeros((0, 3)), [sliver], res, margin=0.0)
    gx, gy = cell_centres((0.0, 0.0, 2.0, 2.0), res, 0.0, occupied.shape)
    wall_cols = occupied[(gy > 0.2) & (gy < 1.8)].reshape(-1, occupied.shape[1]).any(axis=0)
    assert wall_cols.any()
    # Every row crossing the sliver has a marked cell there: no gaps a robot could slip through.
    assert np.all(occupied[2:-2, np.flatnonzero(wall_cols)].any(axis=1))
    tiny_disc = np.array([[0.52, 0.52, 0.005]])
    occ_disc, _ = rasterize((0.0, 0.0, 2.0, 2.0), tiny_disc, [], res, margin=0.0)
    assert occ_disc.any()


def test_invalid_costmaps_are_refused() -> None:
    with pytest.raises(ValueError, match="2D"):
        Costmap(np.zeros(5, bool), 0.1, (0, 0), POINT)
    with pytest.raises(ValueError, match="resolution"):
        Costmap(np.zeros((5, 5), bool), 0.0, (0, 0), POINT)
    with pytest.raises(ValueError, match="outside_cost"):
        Costmap(np.zeros((5, 5), bool), 0.1, (0, 0), POINT, outside_cost=2.0)
