"""Independent oracles for sensing: the simulated LiDAR against marching each ray through the
referee's point query (then bisecting the first occupied step), and the local map's ray clearing
against an exact ray-cell clipping (Liang-Barsky) of each beam.

The clearing rule as documented in ``local_map.py``: free space up to (not including) each
return, sampled every half cell along the ray up to ``range - resolution`` (no return: up to
``range_max``); each touched cell gets one miss per scan, each return's cell one hit. So a
cell the ray crosses for at least half a cell before that length is always cleared, a cell it
does not reach never is.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from scipy.spatial.transform import Rotation

from uge_mpc_ros.frames import PlanarMount, Transform, planar_mount
from uge_mpc_ros.lidar import LidarConfig, beam_angles, raycast, simulate_scan
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.world import World


# -- the LiDAR ----------------------------------------------------------------------------------
def marched_range(world: World, origin, angle: float, step: float = 0.004, t_max: float = 40.0) -> float:
    """First occupied point along the ray: march at ``step``, then bisect (a different method
    from the analytic intersections; it can only miss a grazing touch thinner than ``step``)."""
    d = np.array([math.cos(angle), math.sin(angle)])
    ts = np.arange(0.0, t_max, step)
    occ = world.is_occupied_xy(origin[0] + ts * d[0], origin[1] + ts * d[1])
    k = int(np.argmax(occ))
    assert occ[k] and k > 0, "the ray starts in an obstacle or never hits"
    lo, hi = ts[k - 1], ts[k]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if world.is_occupied_xy(origin[0] + mid * d[0], origin[1] + mid * d[1]):
            hi = mid
        else:
            lo = mid
    return float(hi)


def surface_distance(world: World, p) -> float:
    """Distance from p to the nearest obstacle surface (circle rims, polygon edges, walls)."""
    x, y = p
    xmin, ymin, xmax, ymax = world.bounds
    best = min(abs(x - xmin), abs(x - xmax), abs(y - ymin), abs(y - ymax))
    for cx, cy, r in world.circles:
        best = min(best, abs(math.hypot(x - cx, y - cy) - r))
    for poly in world.polygons:
        best = min(best, shapely.distance(shapely.Point(x, y), shapely.Polygon(poly).exterior))
    return best


def cluttered_world(seed: int) -> World:
    rng = np.random.default_rng(seed)
    circles = np.column_stack([rng.uniform(1, 11, 8), rng.uniform(1, 7, 8), rng.uniform(0.15, 0.9, 8)])
    polys = []
    for c in ((3.0, 2.0), (9.0, 6.0)):
        ang = np.sort(rng.uniform(0, 2 * math.pi, 6)) + np.linspace(0, 1e-3, 6)
        rad = rng.uniform(0.3, 1.0, 6)
        polys.append(np.column_stack([c[0] + rad * np.cos(ang), c[1] + rad * np.sin(ang)]))
    return World("clutter", (0, 0, 12, 8), np.array([0.1, 0.1, 0]), np.array([[11.9, 7.9]]),
                 circles=circles, polygons=tuple(polys))


def test_raycast_matches_marching_the_referee_point_query() -> None:
    for seed in (1, 2):
        world = cluttered_world(seed)
        rng = np.random.default_rng(100 + seed)
        origins = []
        while len(origins) < 6:
            o = rng.uniform([0.2, 0.2], [11.8, 7.8])
            if not world.is_occupied_xy(*o):
                origins.append(o)
        for o in origins:
            angles = np.concatenate([rng.uniform(-math.pi, math.pi, 40),
                                     [0.0, math.pi / 2, math.pi, -math.pi / 2, -math.pi]])
            got = raycast(world, o, angles)
            for a, t in zip(angles, got):
                ref = marched_range(world, o, a)
                assert t <= ref + 1e-9, (o, a)  # never past the first obstacle on the ray
                hit = o + t * np.array([math.cos(a), math.sin(a)])
                assert surface_distance(world, hit) < 1e-9, (o, a)  # it stops on a surface
                # earlier than the march only on a graze thinner than one marching step
                assert t >= ref - 1e-9 or not world.is_occupied_xy(*(o + (t + 0.004) * np.array(
                    [math.cos(a), math.sin(a)]))), (o, a, t, ref)


def test_raycast_axis_beams_corners_vertices_and_collinear_edges() -> None:
    square = np.array([[4.0, 1.0], [6.0, 1.0], [6.0, 3.0], [4.0, 3.0]])
    world = World("box", (0, 0, 10, 5), np.array([1, 2, 0]), np.array([[9, 4]]), polygons=(square,))
    o = np.array([1.0, 2.0])
    got = raycast(world, o, np.array([0.0, math.pi / 2, math.pi, -math.pi / 2, -math.pi]))
    np.testing.assert_allclose(got, [3.0, 3.0, 1.0, 2.0, 1.0], atol=1e-12)
    # Exactly through the square's vertex (4, 3) and on to nothing else: the vertex is the hit.
    a = math.atan2(1.0, 3.0)
    assert raycast(world, o, np.array([a]))[0] == pytest.approx(math.hypot(3, 1), abs=1e-12)
    # Along the line of the square's bottom edge y = 1: it meets the corner (4, 1).
    assert raycast(world, np.array([1.0, 1.0]), np.array([0.0]))[0] == pytest.approx(3.0, abs=1e-12)
    # Into the world's corner (10, 5) from (5, 4.5) (above the square): the corner is the hit.
    o2 = np.array([5.0, 4.5])
    a2 = math.atan2(0.5, 5.0)
    assert raycast(world, o2, np.array([a2]))[0] == pytest.approx(math.hypot(5, 0.5), abs=1e-9)
    # A circle straight ahead, tangent ray and a hair inside the tangent.
    circ = World("c", (-10, -10, 10, 10), np.array([0, 0, 0]), np.array([[9, 9]]),
                 circles=np.array([[5.0, 1.0, 1.0]]))
    assert raycast(circ, np.zeros(2), np.array([0.0]))[0] == pytest.approx(5.0, abs=1e-9)  # tangent at (5, 0)
    assert raycast(circ, np.array([0.0, -1e-6]), np.array([0.0]))[0] == pytest.approx(10.0)  # misses: the wall
    assert raycast(circ, np.array([0.0, 1.0]), np.array([0.0]))[0] == pytest.approx(4.0)
    # From inside the circle: where the ray leaves it (the exit, as documented).
    assert raycast(circ, np.array([5.0, 1.0]), np.array([math.pi]))[0] == pytest.approx(1.0)


def test_simulated_scan_uses_the_mount_and_the_range_limits() -> None:
    world = cluttered_world(3)
    rng = np.random.default_rng(9)
    for upside_down in (False, True):
        cfg = LidarConfig(num_beams=90, mount_x=0.3, mount_y=-0.1, mount_yaw=0.7, upside_down=upside_down,
                          range_max=4.0, range_min=0.5)
        for _ in range(5):
            pose = np.array([*rng.uniform([1, 1], [11, 7]), rng.uniform(-math.pi, math.pi)])
            # The sensor through a 3D rotation (roll pi when upside down), as TF would give it.
            rot = Rotation.from_euler("ZYX", [cfg.mount_yaw, 0.0, math.pi if upside_down else 0.0])
            c, s = math.cos(pose[2]), math.sin(pose[2])
            origin = pose[:2] + np.array([c * 0.3 + s * 0.1, s * 0.3 - c * 0.1])
            if world.is_occupied_xy(*origin):
                continue
            dirs = rot.apply(np.column_stack([np.cos(beam_angles(cfg)), np.sin(beam_angles(cfg)),
                                              np.zeros(cfg.num_beams)]))
            world_angles = pose[2] + np.arctan2(dirs[:, 1], dirs[:, 0])
            ref = raycast(world, origin, world_angles)
            ref[(ref > 4.0) | (ref < 0.5)] = np.inf
            got = simulate_scan(world, pose, cfg)
            np.testing.assert_allclose(got, ref, atol=1e-9)
    # Exactly at range_max is a return; beyond it, no return.
    box = World("b", (0, 0, 20, 5), np.array([1, 2.5, 0]), np.array([[9, 4]]))
    cfg = LidarConfig(num_beams=4, mount_x=0.0, range_max=4.0)
    assert simulate_scan(box, np.array([16.0, 2.5, 0.0]), cfg)[2] == pytest.approx(4.0)  # beam 2: angle 0
    assert math.isinf(simulate_scan(box, np.array([15.9, 2.5, 0.0]), cfg)[2])


# -- the local map's ray clearing -------------------------------------------------------------------
def clip_chord(sx: float, sy: float, angle: float, length: float, x0: float, y0: float, res: float):
    """Liang-Barsky: the part [t0, t1] of the ray segment [0, length] inside the closed cell box."""
    d = (math.cos(angle), math.sin(angle))
    t0, t1 = 0.0, length
    for o, dv, lo, hi in ((sx, d[0], x0, x0 + res), (sy, d[1], y0, y0 + res)):
        if abs(dv) < 1e-15:
            if not lo <= o <= hi:
                return None
            continue
        ta, tb = (lo - o) / dv, (hi - o) / dv
        t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
    return (t0, t1) if t0 <= t1 else None


def fuse_one(cfg: LocalMapConfig, pose, ranges, angles, mount: PlanarMount, range_max: float = 10.0):
    """Fuse one scan of beams at explicit sensor-frame angles into a fresh map (one beam per
    update would count a shared cell twice, so the beams are given as one scan)."""
    lm = RollingCostmap(cfg)
    # The map takes evenly spaced beams: give the wanted angles as the only finite ones.
    inc = 2 * math.pi / 3600
    full = np.full(3600, np.nan)  # NaN beams are invalid: they change nothing
    idx = np.round((np.asarray(angles) + math.pi) / inc).astype(int) % 3600
    full[idx] = ranges
    lm.update(np.asarray(pose, float), full, -math.pi, inc, 0.15, range_max, mount)
    idx = np.unique(idx)  # two wanted angles in one bin: the later range was kept
    return lm, -math.pi + inc * idx, full[idx]


def check_clearing(lm: RollingCostmap, cfg: LocalMapConfig, pose, ranges, angles, mount: PlanarMount,
                   range_max: float = 10.0) -> None:
    res = cfg.resolution
    sx, sy = mount.origin(np.asarray(pose, float))
    world_angles = mount.world_angles(pose[2], angles)
    ox, oy = lm.origin_cell
    cleared = lm.log_odds < 0
    value = lm.log_odds.astype(float)
    hit_cells = set()
    for a, r in zip(world_angles, ranges):
        if math.isfinite(r) and 0.15 <= r <= range_max:
            hx, hy = sx + r * math.cos(a), sy + r * math.sin(a)
            rc = (math.floor(hy / res) - oy, math.floor(hx / res) - ox)
            if 0 <= rc[0] < cfg.cells and 0 <= rc[1] < cfg.cells:  # returns outside the window: dropped
                hit_cells.add(rc)
    # Every return's cell: one hit (and one miss if a ray's sampled part reaches it).
    for rc in hit_cells:
        assert value[rc] == pytest.approx(cfg.hit_log_odds) or value[rc] == pytest.approx(
            cfg.hit_log_odds + cfg.miss_log_odds), rc
    must, may = set(), set()
    n = cfg.cells
    for a, r in zip(world_angles, ranges):
        free = (r - res) if math.isfinite(r) and r <= range_max else range_max
        free = min(free, range_max)
        if free <= 0:
            continue
        # Cells near the ray (its bounding box, one cell more).
        ex, ey = sx + free * math.cos(a), sy + free * math.sin(a)
        for col in range(math.floor(min(sx, ex) / res) - 1, math.floor(max(sx, ex) / res) + 2):
            for row in range(math.floor(min(sy, ey) / res) - 1, math.floor(max(sy, ey) / res) + 2):
                chord = clip_chord(sx, sy, a, free, col * res, row * res, res)
                if chord is None:
                    continue
                cell = (row - oy, col - ox)
                if not (0 <= cell[0] < n and 0 <= cell[1] < n):
                    continue
                may.add(cell)
                if chord[1] - chord[0] >= 0.5 * res + 1e-9:
                    must.add(cell)
    got = {tuple(c) for c in np.argwhere(cleared | (np.isclose(value, cfg.hit_log_odds + cfg.miss_log_odds)))}
    got_miss_only = {tuple(c) for c in np.argwhere(cleared)}
    assert got_miss_only <= may, sorted(got_miss_only - may)[:5]  # never clears beyond the ray
    assert must - hit_cells <= got_miss_only, sorted(must - hit_cells - got_miss_only)[:5]
    assert (must & hit_cells) <= got  # a crossed return cell: both a miss and its hit
    for rc in got_miss_only:
        assert value[rc] == pytest.approx(cfg.miss_log_odds)  # one miss per scan, however many rays
    touched = {tuple(c) for c in np.argwhere(value != 0)}
    assert touched <= may | hit_cells


@pytest.mark.parametrize("mount", [PlanarMount(), PlanarMount(0.31, -0.07, 0.4), PlanarMount(0.2, 0.0, 2.0, True)])
def test_clearing_matches_exact_ray_cell_clipping_on_random_scans(mount: PlanarMount) -> None:
    rng = np.random.default_rng(13)
    cfg = LocalMapConfig(size=12.0, resolution=0.1)
    for _ in range(6):
        pose = np.array([*rng.uniform(-3, 3, 2), rng.uniform(-math.pi, math.pi)])
        angles = rng.uniform(-math.pi, math.pi, 25)
        ranges = rng.uniform(0.3, 5.5, 25)
        ranges[:3] = np.inf  # no returns: cleared up to range_max
        lm, exact, used = fuse_one(cfg, pose, ranges, angles, mount, range_max=5.5)
        check_clearing(lm, cfg, pose, used, exact, mount, range_max=5.5)


def test_clearing_along_the_axes_from_a_cell_centre() -> None:
    cfg = LocalMapConfig(size=12.0, resolution=0.1)
    pose = np.array([0.05, 0.05, 0.0])  # the sensor at a cell centre
    angles = np.array([0.0, math.pi / 2, math.pi, -math.pi / 2])
    ranges = np.array([1.02, 2.02, 0.52, 3.02])  # away from the half-cell ties of the sampling
    lm, exact, used = fuse_one(cfg, pose, ranges, angles, PlanarMount())
    check_clearing(lm, cfg, pose, used, exact, PlanarMount())
    ox, oy = lm.origin_cell
    row0, col0 = -oy, -ox  # the sensor's cell
    # +x: a return at 1.07 (cell 10); cleared from the sensor's cell up to x = 0.97 (cell 9).
    assert (lm.log_odds[row0, col0:col0 + 10] < 0).all()
    assert lm.log_odds[row0, col0 + 10] == pytest.approx(cfg.hit_log_odds)
    assert lm.log_odds[row0, col0 + 11] == 0.0
    # -x: a return at x = -0.47 (cell -5): cleared to -0.37, cells -4 .. 0, not -5.
    assert (lm.log_odds[row0, col0 - 4:col0] < 0).all()
    assert lm.log_odds[row0, col0 - 5] == pytest.approx(cfg.hit_log_odds)
    # +y: a return at y = 2.07: cells 1..19 cleared, cell 20 the hit; -y: a return at y = -2.97:
    # cleared to -2.87, cells -1..-29, the hit in -30.
    assert (lm.log_odds[row0 + 1:row0 + 20, col0] < 0).all() and lm.log_odds[row0 + 20, col0] > 0
    assert (lm.log_odds[row0 - 29:row0, col0] < 0).all() and lm.log_odds[row0 - 30, col0] > 0
    assert lm.log_odds[row0 + 21, col0] == 0.0 and lm.log_odds[row0 - 31, col0] == 0.0
    # Nothing off the four axes.
    off = lm.log_odds.copy()
    off[row0, :] = 0
    off[:, col0] = 0
    assert not off.any()


def test_an_upside_down_mount_marks_the_return_where_the_rotated_beam_points() -> None:
    cfg = LocalMapConfig(size=12.0, resolution=0.1)
    rng = np.random.default_rng(19)
    for _ in range(20):
        yaw = rng.uniform(-math.pi, math.pi)
        q = Rotation.from_euler("ZYX", [yaw, 0.0, math.pi]).as_quat()
        mount = planar_mount(Transform.from_msg_values([0.2, 0.1, 0.3], q))
        pose = np.array([*rng.uniform(-1, 1, 2), rng.uniform(-math.pi, math.pi)])
        a, r = rng.uniform(-math.pi, math.pi), rng.uniform(1.0, 4.0)
        lm, exact, _ = fuse_one(cfg, pose, [r], [a], mount)
        d = Rotation.from_euler("ZYX", [yaw, 0.0, math.pi]).apply([math.cos(exact[0]), math.sin(exact[0]), 0.0])
        c, s = math.cos(pose[2]), math.sin(pose[2])
        sensor = pose[:2] + np.array([c * 0.2 - s * 0.1, s * 0.2 + c * 0.1])
        world_dir = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
        world_dir /= np.linalg.norm(world_dir)
        hx, hy = sensor + r * world_dir
        ox, oy = lm.origin_cell
        assert lm.log_odds[math.floor(hy / 0.1) - oy, math.floor(hx / 0.1) - ox] > 0
        assert (lm.log_odds > 0).sum() == 1


def test_a_returns_own_ray_never_clears_the_returns_cell() -> None:
    """'Free space up to (not including) each return': with one beam on a fresh map, the
    return's cell holds exactly one hit, at every beam angle, and is occupied after one scan.
    Found by the oracles (session 10): the ray was sampled up to range - resolution, and on a
    diagonal beam the last sample can still lie in the return's cell (a cell's diagonal is 1.41
    cells), so about 2 % of them (32 of 1400 over 0-90 deg and 1.0-1.1 m) got hit + miss = 0.5 =
    occupied_log_odds: not occupied after their first scan, while an axis-aligned one is."""
    cfg = LocalMapConfig(size=12.0, resolution=0.1)
    bad = []
    for a in np.linspace(0.01, math.pi / 2 - 0.01, 60):
        for r in np.linspace(1.0, 1.1, 7):
            lm = RollingCostmap(cfg)
            lm.update(np.array([0.05, 0.05, 0.0]), np.array([r]), float(a), 0.01, 0.15, 10.0, 0.0)
            hx, hy = 0.05 + r * math.cos(a), 0.05 + r * math.sin(a)
            ox, oy = lm.origin_cell
            cell = (math.floor(hy / 0.1) - oy, math.floor(hx / 0.1) - ox)
            if not (lm.log_odds[cell] == pytest.approx(cfg.hit_log_odds) and lm.occupied[cell]):
                bad.append((round(float(a), 4), round(float(r), 4)))
    assert bad == []
