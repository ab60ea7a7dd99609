"""The rolling costmap built from scans: marking, clearing, scrolling, bad beams."""

import math

import numpy as np
import pytest

from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap

INC = 2 * math.pi / 360


def scan_with_wall(distance: float) -> np.ndarray:
    """360 beams: a return at ``distance`` straight ahead (beam 180 points along +x), else none."""
    ranges = np.full(360, np.inf)
    ranges[178:183] = distance
    return ranges


def update(lm, pose, ranges):
    return lm.update(np.asarray(pose, float), ranges, -math.pi, INC, 0.15, 10.0)


def test_return_marks_its_cell_and_ray_is_free():
    lm = RollingCostmap(LocalMapConfig(size=20.0, resolution=0.1))
    update(lm, (0, 0, 0), scan_with_wall(3.0))
    cm = lm.costmap()
    assert cm.point_cost(3.02, 0.0) == 1.0
    assert cm.point_cost(1.5, 0.0) == 0.0
    assert cm.collides(np.array([2.6, 0.0, 0.0]))  # footprint reaches to x + 0.65
    assert not cm.collides(np.array([1.0, 0.0, 0.0]))


def test_clearing_removes_an_obstacle_that_moved_away():
    lm = RollingCostmap()
    for _ in range(3):
        update(lm, (0, 0, 0), scan_with_wall(3.0))
    assert lm.costmap().point_cost(3.02, 0.0) == 1.0
    for _ in range(15):
        update(lm, (0, 0, 0), scan_with_wall(6.0))
    cm = lm.costmap()
    assert cm.point_cost(3.02, 0.0) == 0.0
    assert cm.point_cost(6.02, 0.0) == 1.0


def test_window_scrolls_and_keeps_evidence_in_odom_frame():
    lm = RollingCostmap(LocalMapConfig(size=20.0, resolution=0.1))
    update(lm, (0, 0, 0), scan_with_wall(3.0))
    update(lm, (4.0, 2.0, math.pi / 2), np.full(360, np.nan))  # moved, scan with nothing valid
    cm = lm.costmap()
    assert cm.origin[0] == pytest.approx(4.0 - 10.0)
    assert cm.point_cost(3.02, 0.0) == 1.0  # same world cell, new window position
    update(lm, (30.0, 0.0, 0.0), np.full(360, np.nan))  # far away: everything forgotten
    assert not lm.occupied.any()


def test_bad_beams_are_counted_not_fused():
    lm = RollingCostmap()
    ranges = scan_with_wall(3.0)
    ranges[:10] = np.nan
    ranges[10:20] = -1.0
    ranges[20:30] = 0.0
    ranges[30:40] = 50.0  # beyond range_max: treated as no return
    stats = update(lm, (0, 0, 0), ranges)
    assert (stats.invalid, stats.hits) == (30, 5)
    assert stats.no_return == 360 - 35
    assert np.isfinite(lm.log_odds).all()


@pytest.mark.parametrize("increment", [0.0, -0.01, float("nan")])
def test_invalid_angle_increment_is_refused(increment):
    lm = RollingCostmap()
    with pytest.raises(ValueError, match="angle_increment"):
        lm.update(np.zeros(3), np.ones(360), -math.pi, increment, 0.15, 10.0)


def test_simulated_scan_marks_only_obstacle_surfaces():
    shapely = pytest.importorskip("shapely")
    from uge_mpc_ros.lidar import LidarConfig, simulate_scan
    from uge_mpc_ros.world import World, resolve_world_path

    world = World.load(resolve_world_path("mpc_1"))
    cfg = LidarConfig()
    lm = RollingCostmap()
    lm.update(world.start, simulate_scan(world, world.start, cfg, None), cfg.angle_min,
              cfg.angle_increment, cfg.range_min, cfg.range_max, cfg.mount_x)
    cm = lm.costmap()
    rows, cols = np.nonzero(cm.occupied)
    assert rows.size > 50
    xs = cm.origin[0] + (cols + 0.5) * cm.resolution
    ys = cm.origin[1] + (rows + 0.5) * cm.resolution
    obstacles = [shapely.Polygon(p) for p in world.polygons]
    obstacles += [shapely.Point(c[0], c[1]).buffer(c[2]) for c in world.circles]
    b = world.bounds
    obstacles.append(shapely.box(b[0] - 5, b[1] - 5, b[2] + 5, b[3] + 5).difference(shapely.box(*b)))
    dist = shapely.distance(shapely.union_all(obstacles), shapely.points(xs, ys))
    assert dist.max() <= cm.resolution * math.sqrt(2) / 2 + 1e-9
