"""Independent oracles for the planar geometry: segment distance, point in polygon, the exact
footprint queries of the referee, rasterisation, the costmap's distance field, and the path
figures (length, self-crossings, SPL).

Each reference here is a different method from the production code (dense sampling, a winding
number, exact rational arithmetic with orientation tests, shapely, per-cell loops), compared on
seeded random inputs and on the edge cases where a `<` for `<=` or an off-by-one shows: exact
ties, zero lengths, vertices on edges, the first and last segment of a loop.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
import shapely

from uge_mpc_ros.costmap import CircleFootprint, Costmap, rasterize
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.geometry import segment_point_distance
from uge_mpc_ros.odometry import path_distance
from uge_mpc_ros.path_metrics import loop_count, mean_spl, path_length, spl, thin
from uge_mpc_ros.world import World, footprint_corners_xy


# -- references ------------------------------------------------------------------------------
def dense_segment_distance(a, b, p, n: int = 20001) -> float:
    s = np.linspace(0.0, 1.0, n)[:, None]
    pts = np.asarray(a, float) + s * (np.asarray(b, float) - np.asarray(a, float))
    return float(np.min(np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1])))


def winding_number(poly: np.ndarray, x: float, y: float) -> int:
    """Dan Sunday's crossing-direction count (no division, no shapely)."""
    wn = 0
    k = len(poly)
    for i in range(k):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % k]
        cross = (x1 - x0) * (y - y0) - (x - x0) * (y1 - y0)
        if y0 <= y < y1 and cross > 0:
            wn += 1
        elif y1 <= y < y0 and cross < 0:
            wn -= 1
    return wn


def on_boundary(poly: np.ndarray, x: float, y: float) -> bool:
    k = len(poly)
    for i in range(k):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % k]
        cross = (x1 - x0) * (y - y0) - (x - x0) * (y1 - y0)
        if cross == 0 and min(x0, x1) <= x <= max(x0, x1) and min(y0, y1) <= y <= max(y0, y1):
            return True
    return False


def star_polygon(rng: np.random.Generator, centre, k: int, r_lo: float, r_hi: float) -> np.ndarray:
    """A simple (star-shaped, usually concave) polygon: sorted angles, random radii."""
    ang = np.sort(rng.uniform(0, 2 * math.pi, k))
    ang += np.linspace(0, 1e-3, k)  # strictly increasing
    rad = rng.uniform(r_lo, r_hi, k)
    return np.column_stack([centre[0] + rad * np.cos(ang), centre[1] + rad * np.sin(ang)])


# -- 1. segment distance ----------------------------------------------------------------------
def test_segment_point_distance_matches_dense_sampling_on_random_segments() -> None:
    rng = np.random.default_rng(101)
    for _ in range(300):
        a, b, p = rng.uniform(-5, 5, (3, 2))
        if rng.random() < 0.2:  # a point on the segment's line, beyond either end or on it
            p = a + rng.uniform(-1.5, 2.5) * (b - a)
        got = segment_point_distance(a, b, p)
        ref = dense_segment_distance(a, b, p)
        step = float(np.hypot(*(b - a))) / 20000
        assert ref - step - 1e-12 <= got <= ref + 1e-12


@pytest.mark.parametrize("a, b, p, expected", [
    ((1.0, 2.0), (1.0, 2.0), (4.0, 6.0), 5.0),  # zero-length segment: distance to the point
    ((0.0, 0.0), (4.0, 0.0), (2.0, 0.0), 0.0),  # on the segment
    ((0.0, 0.0), (4.0, 0.0), (4.0, 0.0), 0.0),  # on the end point
    ((0.0, 0.0), (4.0, 0.0), (7.0, 4.0), 5.0),  # beyond b: the end point, not the line
    ((0.0, 0.0), (4.0, 0.0), (-3.0, -4.0), 5.0),  # before a
    ((0.0, 0.0), (4.0, 0.0), (9.0, 0.0), 5.0),  # on the line beyond b
    ((0.0, 0.0), (0.0, 4.0), (3.0, 2.0), 3.0),  # perpendicular foot inside
])
def test_segment_point_distance_edge_cases(a, b, p, expected) -> None:
    a, b, p = (np.array(v) for v in (a, b, p))
    assert segment_point_distance(a, b, p) == pytest.approx(expected, abs=1e-12)
    assert segment_point_distance(b, a, p) == pytest.approx(expected, abs=1e-12)  # symmetric in a, b


def dense_arc_distance(point, p0, p1, turn: float, n: int = 4001) -> float:
    """Distance to the constant-curvature arc from p0 to p1 turning by ``turn``: sampled."""
    chord = np.asarray(p1, float) - np.asarray(p0, float)
    d = float(np.hypot(*chord))
    if d == 0 or abs(turn) < 1e-9:
        return dense_segment_distance(p0, p1, point, n)
    h0 = math.atan2(chord[1], chord[0]) - turn / 2  # the chord halves the heading change
    radius = d / (2 * abs(math.sin(turn / 2)))
    k = math.copysign(1.0 / radius, turn)
    phi = np.linspace(0, turn, n)
    xs = p0[0] + (np.sin(h0 + phi) - math.sin(h0)) / k
    ys = p0[1] - (np.cos(h0 + phi) - math.cos(h0)) / k
    assert abs(xs[-1] - p1[0]) < 1e-9 and abs(ys[-1] - p1[1]) < 1e-9  # the arc ends at p1
    return float(np.min(np.hypot(xs - point[0], ys - point[1])))


def test_path_distance_matches_a_densely_sampled_arc() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        poses = np.zeros((3, 3))
        poses[0] = [*rng.uniform(-2, 2, 2), rng.uniform(-math.pi, math.pi)]
        for i in (1, 2):
            turn = rng.choice([0.0, rng.uniform(-2.5, 2.5), rng.uniform(-0.2, 0.2)])
            length = rng.uniform(0.05, 2.0)
            h = poses[i - 1, 2] + turn / 2
            poses[i] = [poses[i - 1, 0] + length * math.cos(h), poses[i - 1, 1] + length * math.sin(h),
                        poses[i - 1, 2] + turn]
        point = rng.uniform(-4, 4, 2)
        ref = min(dense_arc_distance(point, poses[i, :2], poses[i + 1, :2],
                                     poses[i + 1, 2] - poses[i, 2]) for i in (0, 1))
        got = path_distance(point, poses)
        assert got == pytest.approx(ref, abs=2e-3), (poses, point)


def test_path_distance_edge_cases() -> None:
    # One pose: the distance to it.
    assert path_distance(np.array([3.0, 4.0]), np.zeros((1, 3))) == pytest.approx(5.0)
    # A half circle of radius 1 from (0,0) heading +x to (0,2) heading -x: its far point is (1, 1).
    half = np.array([[0.0, 0.0, 0.0], [0.0, 2.0, math.pi - 1e-4]])
    assert path_distance(np.array([1.0, 1.0]), half) == pytest.approx(0.0, abs=1e-3)
    assert path_distance(np.array([3.0, 1.0]), half) == pytest.approx(2.0, abs=1e-3)  # not the chord's 3
    # The heading change taken across +-pi the short way: +170 deg -> -170 deg is a 20 deg turn.
    wrap = np.array([[0.0, 0.0, math.radians(170)], [-1.0, 0.0, math.radians(-170)]])
    ref = dense_arc_distance(np.array([-0.5, 0.5]), wrap[0, :2], wrap[1, :2], math.radians(20))
    assert path_distance(np.array([-0.5, 0.5]), wrap) == pytest.approx(ref, abs=1e-3)


# -- 1. point in polygon, circles, bounds -----------------------------------------------------------
def test_point_in_polygon_matches_a_winding_number_count() -> None:
    rng = np.random.default_rng(11)
    for trial in range(20):
        poly = star_polygon(rng, (5.0, 5.0), int(rng.integers(3, 12)), 0.5, 3.5)
        world = World("w", (0, 0, 10, 10), np.array([0.2, 0.2, 0]), np.array([[9.8, 9.8]]), polygons=(poly,))
        pts = rng.uniform(1.0, 9.0, (400, 2))
        got = world.is_occupied_xy(pts[:, 0], pts[:, 1])
        ref = np.array([winding_number(poly, x, y) != 0 for x, y in pts])
        np.testing.assert_array_equal(got, ref)


def test_points_on_a_polygon_boundary_and_circle_boundary_are_occupied() -> None:
    # An integer concave polygon, so that on-edge tests are exact; a circle 3-4-5 exact.
    poly = np.array([[2, 2], [6, 2], [6, 6], [4, 4], [2, 6]], float)
    world = World("w", (0, 0, 10, 10), np.array([0.5, 0.5, 0]), np.array([[9.5, 9.5]]),
                  circles=np.array([[8.0, 8.0, 1.0]]), polygons=(poly,))
    grid = np.arange(0.0, 10.01, 0.5)
    gx, gy = np.meshgrid(grid, grid)
    got = world.is_occupied_xy(gx, gy)
    for x, y, occ in zip(gx.ravel(), gy.ravel(), got.ravel()):
        in_circle = (x - 8.0) ** 2 + (y - 8.0) ** 2 <= 1.0
        outside = not (0 < x < 10 and 0 < y < 10)  # the bounds' boundary is wall
        ref = outside or in_circle or on_boundary(poly, x, y) or winding_number(poly, x, y) != 0
        assert bool(occ) == ref, (x, y)
    # The circle's own boundary point (9, 8) is occupied, the next float beyond it is not.
    assert world.is_occupied_xy(9.0, 8.0) and not world.is_occupied_xy(np.nextafter(9.0, 10.0), 8.0)


def exact_clearance(world: World, state, vehicle: VehicleConfig) -> float:
    """The footprint's clearance from shapely alone (circles as points at distance - r)."""
    rect = shapely.Polygon(footprint_corners_xy(np.asarray(state, float), vehicle))
    xmin, ymin, xmax, ymax = world.bounds
    box = shapely.box(xmin, ymin, xmax, ymax)
    best = shapely.distance(rect, box.exterior) if shapely.contains_properly(box, rect) else 0.0
    for cx, cy, r in world.circles:
        best = min(best, max(shapely.distance(rect, shapely.Point(cx, cy)) - r, 0.0))
    for p in world.polygons:
        best = min(best, shapely.distance(rect, shapely.Polygon(p)))
    return float(best)


def test_footprint_clearance_and_collision_match_shapely_on_random_states() -> None:
    rng = np.random.default_rng(5)
    vehicle = VehicleConfig(length=0.9, width=0.45, footprint_offset=0.3)
    circles = np.column_stack([rng.uniform(1, 9, 6), rng.uniform(1, 7, 6), rng.uniform(0.1, 0.8, 6)])
    polys = (star_polygon(rng, (3.0, 6.0), 7, 0.3, 1.0), star_polygon(rng, (7.0, 2.0), 5, 0.3, 0.9))
    world = World("w", (0, 0, 10, 8), np.array([0.5, 0.5, 0]), np.array([[9.5, 7.5]]),
                  circles=circles, polygons=polys)
    states = np.column_stack([rng.uniform(-0.5, 10.5, 600), rng.uniform(-0.5, 8.5, 600),
                              rng.uniform(-math.pi, math.pi, 600)])
    states[:20, 2] = np.array([-math.pi, math.pi, math.pi / 2, -math.pi / 2, 0.0] * 4)
    got = world.clearance(states, vehicle)
    hit = world.footprint_collides(states, vehicle)
    ref = np.array([exact_clearance(world, s, vehicle) for s in states])
    np.testing.assert_allclose(got, ref, atol=1e-9)
    clear = ref > 1e-9
    np.testing.assert_array_equal(hit[clear], False)
    np.testing.assert_array_equal(hit[ref == 0.0], True)


def test_footprint_touching_a_circle_side_or_corner_exactly_collides() -> None:
    vehicle = VehicleConfig(length=1.0, width=0.5, footprint_offset=0.25)  # body x in [-0.25, 0.75]
    state = np.zeros(3)
    # Front side at x = 0.75: a circle of r 0.5 at (1.25, 0) touches it; a hair smaller does not.
    for circle, touching in (([1.25, 0.0, 0.5], True), ([1.25, 0.0, np.nextafter(0.5, 0.0)], False),
                             # corner (0.75, 0.25) and the 3-4-5 triangle: distance exactly 5
                             ([3.75, 4.25, 5.0], True), ([3.75, 4.25, np.nextafter(5.0, 0.0)], False),
                             # rear-left corner (-0.25, 0.25)
                             ([-3.25, 4.25, 5.0], True), ([-3.25, 4.25, 4.999999], False)):
        world = World("w", (-20, -20, 20, 20), np.array([0.0, -10.0, 0]), np.array([[10.0, -10.0]]),
                      circles=np.array([circle]))
        assert bool(world.footprint_collides(state, vehicle)) is touching, circle
        assert bool(world.clearance(state, vehicle) == 0.0) is touching


def test_footprint_inside_the_bounds_up_to_touching_the_wall() -> None:
    vehicle = VehicleConfig(length=1.0, width=0.5, footprint_offset=0.25)
    world = World("w", (0, 0, 4, 4), np.array([2.0, 2.0, 0]), np.array([[3.0, 3.0]]))
    assert not world.footprint_collides(np.array([3.0, 2.0, 0.0]), vehicle)  # front at 3.75
    assert world.footprint_collides(np.array([3.25, 2.0, 0.0]), vehicle)  # front at 4.0: on the wall
    assert world.footprint_collides(np.array([2.0, 3.75, 0.0]), vehicle)  # left side at 4.0
    # heading exactly pi: the rear (body x = -0.25) points to +x
    assert world.footprint_collides(np.array([3.75, 2.0, math.pi]), vehicle)
    assert not world.footprint_collides(np.array([3.7, 2.0, math.pi]), vehicle)
    assert world.clearance(np.array([3.0, 2.0, 0.0]), vehicle) == pytest.approx(0.25)


# -- 1. rasterisation -------------------------------------------------------------------------------
def brute_raster(bounds, circles, polygons, res: float, margin: float):
    """Per-cell loop of the documented rule: the centre is outside the bounds, or an obstacle
    comes within half a cell diagonal of it (distance <= half diagonal)."""
    xmin, ymin, xmax, ymax = bounds
    ox, oy = xmin - margin, ymin - margin
    w = int(math.ceil((xmax - xmin + 2 * margin) / res))
    h = int(math.ceil((ymax - ymin + 2 * margin) / res))
    half = 0.5 * math.sqrt(2.0) * res
    out = np.zeros((h, w), bool)
    for r in range(h):
        for c in range(w):
            x, y = ox + (c + 0.5) * res, oy + (r + 0.5) * res
            occ = x < xmin or x > xmax or y < ymin or y > ymax
            for cx, cy, rad in circles:
                occ = occ or math.hypot(x - cx, y - cy) - rad <= half
            for p in polygons:
                if occ:
                    break
                inside = winding_number(p, x, y) != 0
                d = 0.0 if inside else min(segment_point_distance(p[i], p[(i + 1) % len(p)], np.array([x, y]))
                                           for i in range(len(p)))
                occ = d <= half
            out[r, c] = occ
    return out, np.array([ox, oy])


def test_rasterize_matches_a_per_cell_brute_force() -> None:
    rng = np.random.default_rng(3)
    for trial in range(4):
        bounds = (0.0, 0.0, float(rng.uniform(3, 5)), float(rng.uniform(2, 4)))
        res = float(rng.choice([0.1, 0.13, 0.2]))
        circles = np.column_stack([rng.uniform(0, 5, 3), rng.uniform(0, 4, 3), rng.uniform(0.02, 0.6, 3)])
        polys = [star_polygon(rng, rng.uniform(1, 3, 2), 6, 0.1, 0.8)]
        got, origin = rasterize(bounds, circles, polys, res, margin=0.3)
        ref, ref_origin = brute_raster(bounds, circles, polys, res, 0.3)
        np.testing.assert_array_equal(origin, ref_origin)
        mismatch = np.argwhere(got != ref)
        assert len(mismatch) == 0, mismatch[:5]


def test_a_disc_on_a_cell_corner_marks_the_four_cells_around_it() -> None:
    res = 0.25
    # A tiny disc centred on the corner shared by four cells: each centre is half a diagonal away.
    got, origin = rasterize((0, 0, 4, 4), np.array([[2.0, 2.0, 1e-6]]), [], res, margin=0.0)
    marked = np.argwhere(got)
    assert {tuple(m) for m in marked} == {(7, 7), (7, 8), (8, 7), (8, 8)}


def test_the_half_diagonal_threshold_is_inclusive() -> None:
    res = 0.25
    half = 0.5 * math.sqrt(2.0) * res
    # Disc centred on the centre of cell (8, 8); cell (8, 11) is 3 cells = 0.75 m to its right.
    cx = cy = 8.5 * res
    r = 0.75 - half
    while r + half > 0.75:
        r = np.nextafter(r, 0.0)
    while r + half < 0.75:
        r = np.nextafter(r, 1.0)
    assert math.hypot(0.75, 0.0) - r <= half  # the tie, as the rule reads it
    at, _ = rasterize((0, 0, 5, 5), np.array([[cx, cy, r]]), [], res, margin=0.0)
    assert at[8, 11] and at[8, 5]  # exactly at the threshold: occupied (<=)
    r_less = np.nextafter(r, 0.0)
    while math.hypot(0.75, 0.0) - r_less <= half:
        r_less = np.nextafter(r_less, 0.0)
    below, _ = rasterize((0, 0, 5, 5), np.array([[cx, cy, r_less]]), [], res, margin=0.0)
    assert not below[8, 11] and not below[8, 5]


def test_a_polygon_edge_through_cell_centres_marks_them() -> None:
    res = 0.25
    # A square whose left edge x = 1.125 runs through the centres of column 4 (margin 0).
    square = np.array([[1.125, 1.125], [2.125, 1.125], [2.125, 2.125], [1.125, 2.125]])
    got, _ = rasterize((0, 0, 4, 4), np.zeros((0, 3)), [square], res, margin=0.0)
    ref, _ = brute_raster((0, 0, 4, 4), np.zeros((0, 3)), [square], res, 0.0)
    np.testing.assert_array_equal(got, ref)
    assert got[4:9, 4].all()  # centres exactly on the edge
    assert not got[4:9, 3].any()  # centres 0.25 m out: beyond the half diagonal (0.177 m)


# -- 1. the costmap's distance field ------------------------------------------------------------------
def test_costmap_distance_field_matches_brute_force_over_occupied_cells() -> None:
    """Documented: metres from each cell centre to the nearest occupied cell's edge, taken as
    the centre-to-centre distance less half a cell (the edge of the cell's inscribed disc)."""
    rng = np.random.default_rng(17)
    vehicle = VehicleConfig()
    for trial in range(5):
        occ = rng.random((14, 19)) < 0.06
        if trial == 0:
            occ[:] = False
            occ[0, 0] = True  # a single corner cell
        res = 0.1
        cm = Costmap(occ, res, (0.0, 0.0), CircleFootprint.covering(vehicle))
        cells = np.argwhere(occ)
        for (r, c), d in np.ndenumerate(cm.distance):
            if occ[r, c]:
                assert d == 0.0
                continue
            centre = np.hypot(cells[:, 0] - r, cells[:, 1] - c).min() * res
            assert d == pytest.approx(max(centre - 0.5 * res, 0.0), abs=1e-12)
            # never more than the nearest cell square's own distance plus the (sqrt2 - 1)/2 cell
            box = np.hypot(np.maximum(np.abs(cells[:, 0] - r) - 0.5, 0),
                           np.maximum(np.abs(cells[:, 1] - c) - 0.5, 0)).min() * res
            assert box - 1e-12 <= d <= box + 0.5 * (math.sqrt(2) - 1) * res + 1e-12


# -- 2. path metrics ------------------------------------------------------------------------------
def _orient(a, b, c) -> int:
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def _crossing_point(p, p2, q, q2):
    """The intersection point of two non-parallel segments (exact), or None if they miss."""
    o1, o2, o3, o4 = _orient(p, p2, q), _orient(p, p2, q2), _orient(q, q2, p), _orient(q, q2, p2)
    if o1 == o2 == 0:
        return None  # collinear: an overlap, never a crossing
    if o1 * o2 > 0 or o3 * o4 > 0:
        return None  # both ends of one strictly on one side of the other
    # Intersection of the two lines (they are not parallel: collinear was handled and parallel
    # non-collinear segments have o1 == o2 != 0).
    rx, ry = p2[0] - p[0], p2[1] - p[1]
    sx, sy = q2[0] - q[0], q2[1] - q[1]
    den = rx * sy - ry * sx
    if den == 0:
        return None
    t = ((q[0] - p[0]) * sy - (q[1] - p[1]) * sx) / den
    return (p[0] + t * rx, p[1] + t * ry)


def brute_loop_count(path) -> int:
    """O(n^2) with exact rationals and orientation tests: pairs of non-adjacent segments (zero
    -length ones dropped first) meeting at a point that is not the end point of either (each
    segment half-open, so a crossing through a shared vertex counts once)."""
    pts = [tuple(Fraction(float(v)) for v in p[:2]) for p in path]
    segs = [(a, b) for a, b in zip(pts[:-1], pts[1:]) if a != b]
    count = 0
    for i in range(len(segs)):
        for j in range(i + 2, len(segs)):
            x = _crossing_point(*segs[i], *segs[j])
            if x is not None and x != segs[i][1] and x != segs[j][1]:
                count += 1
    return count


def test_loop_count_matches_exact_brute_force_on_random_integer_paths() -> None:
    """Small integer grids make vertices on edges, touching and collinear pairs common."""
    rng = np.random.default_rng(23)
    seen_nonzero = 0
    for _ in range(300):
        n = int(rng.integers(2, 14))
        path = rng.integers(0, 4, (n, 2)).astype(float)
        got = loop_count(path, min_spacing=0.0)
        ref = brute_loop_count(path)
        assert got == ref, path.tolist()
        seen_nonzero += ref > 0
    assert seen_nonzero > 50


def test_loop_count_matches_brute_force_on_random_real_paths() -> None:
    rng = np.random.default_rng(29)
    for _ in range(60):
        path = np.cumsum(rng.normal(0, 1, (int(rng.integers(3, 60)), 2)), axis=0)
        assert loop_count(path, min_spacing=0.0) == brute_loop_count(path)


@pytest.mark.parametrize("path, crossings", [
    ([[0, 0], [2, 0], [2, 2], [1, -1]], 1),  # last segment crosses the first
    ([[1, -1], [1, 1], [0, 0], [2, 0]], 1),  # first crosses the last
    ([[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]], 0),  # a closed square: the loop closes on its start
    ([[0, 0], [2, 0], [2, 2], [0, 2], [0, -1]], 1),  # closes through the first segment's start
    ([[0, 0], [2, 0], [2, 2], [1, 0], [1, -1]], 1),  # touches the first segment's interior at a vertex
    ([[0, 0], [2, 0], [2, 2], [1, 0], [1, 2]], 1),  # touches and turns back: the rule counts it once
    ([[0, 0], [4, 0], [4, 1], [2, 0], [0, 0]], 0),  # comes back along the first segment: collinear
    ([[0, 0], [4, 0], [4, 1], [3, 1], [3, -1]], 1),  # plain crossing of the first segment
    ([[0, 0], [1, 0]], 0),
    ([[0, 0]], 0),
    ([[0, 0], [0, 0], [0, 0]], 0),
    ([[0, 0], [2, 2], [2, 2], [0, 2], [2, 0]], 1),  # a repeated point: adjacency after dropping it
])
def test_loop_count_edge_cases(path, crossings) -> None:
    arr = np.array(path, float)
    assert brute_loop_count(arr) == crossings  # the reference agrees with the hand count
    assert loop_count(arr, min_spacing=0.0) == crossings
    assert loop_count(arr[::-1], min_spacing=0.0) == brute_loop_count(arr[::-1])


def test_path_length_and_thinning_against_plain_loops() -> None:
    rng = np.random.default_rng(31)
    for _ in range(50):
        path = np.cumsum(rng.normal(0, 0.1, (int(rng.integers(1, 80)), 3)), axis=0)
        assert path_length(path) == pytest.approx(sum(math.dist(a[:2], b[:2]) for a, b in zip(path[:-1], path[1:])))
        spacing = float(rng.uniform(0.0, 0.4))
        kept = [path[0, :2]]
        for p in path[1:]:
            if math.dist(p[:2], kept[-1]) >= spacing:
                kept.append(p[:2])
        if len(path) > 1 and spacing > 0 and not np.array_equal(kept[-1], path[-1, :2]):
            kept.append(path[-1, :2])
        np.testing.assert_array_equal(thin(path, spacing), np.array(kept) if spacing > 0 else path[:, :2])
    assert path_length(np.zeros((0, 2))) == 0.0 and path_length(np.ones((1, 2))) == 0.0
    # "at least min_spacing": a point exactly that far from the last kept one is kept
    line = np.array([[0, 0], [0.5, 0], [1.0, 0], [1.25, 0], [1.5, 0]])
    np.testing.assert_array_equal(thin(line, 0.5), line[[0, 1, 2, 4]])
    np.testing.assert_array_equal(thin(line, 0.75), line[[0, 2, 4]])  # the last point always kept


@pytest.mark.parametrize("success, driven, shortest, expected", [
    (True, 12.0, 10.0, 10.0 / 12.0), (True, 10.0, 10.0, 1.0), (True, 8.0, 10.0, 1.0),  # shorter: capped at 1
    (False, 10.0, 10.0, 0.0), (True, 0.0, 3.0, 1.0), (True, 5.0, None, None), (False, 5.0, None, 0.0),
])
def test_spl_is_success_times_l_over_max_p_l(success, driven, shortest, expected) -> None:
    got = spl(success, driven, shortest)
    assert got == (pytest.approx(expected) if expected is not None else None)


def test_mean_spl_skips_unknown_references_only() -> None:
    assert mean_spl([1.0, None, 0.0, 0.5]) == (pytest.approx(0.5), 3)
    assert mean_spl([None]) == (None, 0) and mean_spl([]) == (None, 0)
    for bad in (math.nan, -1.0, math.inf):
        with pytest.raises(ValueError):
            spl(True, bad, 3.0)
    for bad in (0.0, -2.0, math.nan):
        with pytest.raises(ValueError):
            spl(True, 3.0, bad)


# -- 1. costmap lookups and the footprint circles ------------------------------------------------------
def test_point_cost_matches_a_plain_cell_lookup_on_edges_and_borders() -> None:
    rng = np.random.default_rng(37)
    occ = rng.random((6, 9)) < 0.4
    res, origin = 0.25, (-1.0, 0.5)
    for outside in (0.0, 1.0):
        cm = Costmap(occ, res, origin, CircleFootprint((0.0,), 0.1), outside_cost=outside)
        xs = np.concatenate([origin[0] + res * np.arange(-1, 11) * 1.0, rng.uniform(-2, 2, 30),
                             [origin[0] + 9 * res, np.nextafter(origin[0] + 9 * res, 0.0)]])
        ys = np.concatenate([origin[1] + res * np.arange(-1, 8) * 1.0, rng.uniform(0, 3, 30),
                             [origin[1] + 6 * res, np.nextafter(origin[1] + 6 * res, 0.0)]])
        gx, gy = np.meshgrid(xs, ys)
        got = cm.point_cost(gx, gy)
        for x, y, g in zip(gx.ravel(), gy.ravel(), got.ravel()):
            # cell [origin + c res, origin + (c + 1) res): the lower and left edges belong to it
            c = math.floor((x - origin[0]) / res)
            r = math.floor((y - origin[1]) / res)
            ref = float(occ[r, c]) if 0 <= r < 6 and 0 <= c < 9 else outside
            assert g == ref, (x, y)


def test_footprint_circles_cover_the_rectangle() -> None:
    rng = np.random.default_rng(41)
    for length, width, offset in ((0.8, 0.5, 0.25), (1.0, 1.0, 0.0), (2.3, 0.4, -0.3), (0.3, 0.9, 0.1)):
        vehicle = VehicleConfig(length=length, width=width, footprint_offset=offset)
        fp = CircleFootprint.covering(vehicle)
        pts = np.column_stack([rng.uniform(offset - length / 2, offset + length / 2, 4000),
                               rng.uniform(-width / 2, width / 2, 4000)])
        corners = vehicle.footprint_corners()
        pts = np.vstack([pts, corners, [[offset, width / 2], [offset, -width / 2]]])
        centres = np.asarray(fp.offsets)
        d = np.hypot(pts[:, :1] - centres[None, :], pts[:, 1:])
        assert (d.min(axis=1) <= fp.radius + 1e-12).all()  # every point of the rectangle is covered
        assert centres.min() >= offset - length / 2 and centres.max() <= offset + length / 2
        # no bigger than needed: the corners are exactly on the end circles' rims
        assert d[-6:-2].min(axis=1) == pytest.approx(np.full(4, fp.radius), rel=1e-12)


# -- 1. world_check: the feasibility search's pieces -----------------------------------------------------
def test_distance_field_matches_dijkstra_on_the_octile_grid() -> None:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    from uge_mpc_ros.world_check import _distance_field

    rng = np.random.default_rng(43)
    vehicle = VehicleConfig()
    world = World("w", (0, 0, 6, 4), np.array([0.5, 0.5, 0]), np.array([[5.5, 3.5]]),
                  circles=np.column_stack([rng.uniform(1, 5, 4), rng.uniform(0.5, 3.5, 4), rng.uniform(0.2, 0.5, 4)]))
    res = 0.25
    nx, ny = 24, 16
    goal = np.array([5.5, 3.5])
    margin = 0.3
    got = _distance_field(world, vehicle, goal, margin, res, nx, ny)
    # Documented: a cell is blocked when its centre is closer to an obstacle or wall than the
    # rear axle's depth inside the footprint (+ margin) minus half a cell diagonal.
    corners = vehicle.footprint_corners()
    need = max(min(-corners[0, 0], corners[1, 0], vehicle.width / 2) + margin - res * math.sqrt(0.5), 0.0)
    blocked = np.zeros((nx, ny), bool)
    for i in range(nx):
        for j in range(ny):
            x, y = (i + 0.5) * res, (j + 0.5) * res
            clearance = max(min(x, 6 - x, y, 4 - y), 0.0)
            for cx, cy, r in world.circles:
                clearance = min(clearance, max(math.hypot(x - cx, y - cy) - r, 0.0))
            blocked[i, j] = clearance <= need
    gi, gj = int(goal[0] / res), int(goal[1] / res)
    # Dijkstra over the free cells (the blocked set as the field reports it), 8-connected.
    idx = np.arange(nx * ny).reshape(nx, ny)
    rows, cols, w = [], [], []
    for i in range(nx):
        for j in range(ny):
            if blocked[i, j] and (i, j) != (gi, gj):
                continue
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    a, b = i + di, j + dj
                    if (di or dj) and 0 <= a < nx and 0 <= b < ny and not (blocked[a, b] and (a, b) != (gi, gj)):
                        rows.append(idx[i, j])
                        cols.append(idx[a, b])
                        w.append(res * math.hypot(di, dj))
    graph = coo_matrix((w, (rows, cols)), shape=(nx * ny, nx * ny)).tocsr()
    ref = dijkstra(graph, indices=idx[gi, gj]).reshape(nx, ny)
    assert 60 < blocked.sum() < nx * ny - 100
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)  # inf where blocked or cut off


def test_search_primitives_are_constant_curvature_arcs() -> None:
    from uge_mpc_ros.world_check import _primitives

    vehicle = VehicleConfig()
    prims = _primitives(vehicle, 0.5, 0.1, 5)
    kappas = np.linspace(-1, 1, 5) / vehicle.min_turn_radius
    for j, k in enumerate(kappas):
        # integrate x' = cos th, y' = sin th, th' = k in fine steps (midpoint rule)
        s_end = prims[j, :, 3]
        n = 20000
        h = s_end[-1] / n
        th = k * (np.arange(n) + 0.5) * h
        x = np.concatenate([[0.0], np.cumsum(np.cos(th) * h)])
        y = np.concatenate([[0.0], np.cumsum(np.sin(th) * h)])
        at = np.round(s_end / h).astype(int)
        np.testing.assert_allclose(prims[j, :, 0], x[at], atol=1e-8)
        np.testing.assert_allclose(prims[j, :, 1], y[at], atol=1e-8)
        np.testing.assert_allclose(prims[j, :, 2], k * s_end, atol=1e-12)
    np.testing.assert_allclose(prims[0, :, 3], np.linspace(0.1, 0.5, 5))  # the last sample is the step


def test_footprint_cost_matches_a_per_circle_brute_force() -> None:
    """Documented: the cost of a footprint is the largest cost of its circles, each read in the
    cell its centre falls in: 1 at clearance <= 0 (clearance = the cell's distance to the
    nearest occupied cell less the circle radius), inscribed_cost x exp(-scaling x clearance)
    below the inflation radius, 0 from it on, and outside_cost outside the grid."""
    from uge_mpc_ros.costmap import InflationConfig

    rng = np.random.default_rng(47)
    occ = rng.random((30, 40)) < 0.03
    res, origin = 0.1, np.array([-1.0, -0.5])
    vehicle = VehicleConfig()
    fp = CircleFootprint.covering(vehicle)
    infl = InflationConfig(inflation_radius=0.4, cost_scaling=3.0, inscribed_cost=0.8)
    cells = np.argwhere(occ)
    for outside in (0.0, 1.0):
        cm = Costmap(occ, res, origin, fp, infl, outside_cost=outside)
        states = np.column_stack([rng.uniform(-1.5, 3.5, 300), rng.uniform(-1.0, 3.0, 300),
                                  rng.uniform(-math.pi, math.pi, 300)])
        states[:4] = [[0.0, 0.0, 0.0], [1.0, 1.0, math.pi / 2], [-0.75, 0.25, math.pi], [2.0, 2.0, -math.pi / 2]]
        fast, ref_np = cm.footprint_cost(states), cm.footprint_cost_numpy(states)
        for s, got, got_np in zip(states, fast, ref_np):
            worst = 0.0
            for off in fp.offsets:
                x, y = s[0] + off * math.cos(s[2]), s[1] + off * math.sin(s[2])
                c, r = math.floor((x - origin[0]) / res), math.floor((y - origin[1]) / res)
                if not (0 <= r < 30 and 0 <= c < 40):
                    cost = outside
                elif occ[r, c]:
                    cost = 1.0
                else:
                    dist = max(np.hypot(cells[:, 0] - r, cells[:, 1] - c).min() * res - 0.5 * res, 0.0)
                    clearance = dist - fp.radius
                    if clearance <= 0:
                        cost = 1.0
                    elif clearance < infl.inflation_radius:
                        cost = infl.inscribed_cost * math.exp(-infl.cost_scaling * clearance)
                    else:
                        cost = 0.0
                worst = max(worst, cost)
            assert got == pytest.approx(worst, abs=1e-12) and got_np == pytest.approx(worst, abs=1e-12), s
    # The inflation edge: clearance exactly at the radius costs 0 (strictly below costs > 0).
    one = np.zeros((1, 41), bool)
    one[0, 0] = True
    cm = Costmap(one, 0.25, (0.0, 0.0), CircleFootprint((0.0,), 0.125),
                 InflationConfig(inflation_radius=0.5, cost_scaling=1.0, inscribed_cost=0.5), outside_cost=0.0)
    # Cells of 0.25 m, cell 0 occupied, circle radius 0.125 (all exact in binary). Cell 1: distance
    # 0.125, clearance 0: lethal. Cell 2: clearance 0.25: 0.5 exp(-0.25). Cell 3: clearance 0.5,
    # exactly the inflation radius: 0.
    xs = np.array([0.3, 0.55, 0.8, 0.875])
    got = cm.footprint_cost(np.column_stack([xs, np.full(4, 0.1), np.zeros(4)]))
    np.testing.assert_allclose(got, [1.0, 0.5 * math.exp(-0.25), 0.0, 0.0], atol=1e-12)
