"""Simulated LiDAR: exact ranges against known geometry, inf for no return, seeded noise."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from uge_mpc_ros.lidar import LidarConfig, beam_angles, raycast, sensor_origin, simulate_scan
from uge_mpc_ros.world import World, resolve_world_path


def _world(circles=(), polygons=(), bounds=(-50.0, -50.0, 50.0, 50.0)) -> World:
    return World.from_dict(
        {
            "name": "lidar_test",
            "bounds": list(bounds),
            "start": [0.0, 0.0, 0.0],
            "goals": [[1.0, 1.0]],
            "obstacles": {"circles": [*map(list, circles)], "polygons": [*map(list, polygons)]},
        }
    )


def _beam(config: LidarConfig, angle: float) -> int:
    return int(np.argmin(np.abs(np.angle(np.exp(1j * (beam_angles(config) - angle))))))


def test_beam_angles_full_circle_and_partial_fov() -> None:
    full = LidarConfig()
    a = beam_angles(full)
    assert a.shape == (360,) and a[0] == -math.pi and a[-1] < math.pi
    np.testing.assert_allclose(np.diff(a), 2 * math.pi / 360)
    assert math.isclose(full.angle_max, a[-1])
    part = LidarConfig(num_beams=181, fov=math.pi, angle_min=-math.pi / 2)
    b = beam_angles(part)
    np.testing.assert_allclose([b[0], b[90], b[-1]], [-math.pi / 2, 0.0, math.pi / 2], atol=1e-12)


def test_circle_straight_ahead_gives_d_minus_r() -> None:
    world = _world(circles=[(7.0, 0.0, 0.5)])
    config = LidarConfig()
    ranges = simulate_scan(world, np.array([1.0, 0.0, 0.0]), config)
    i = _beam(config, 0.0)
    assert abs(beam_angles(config)[i]) < 1e-12
    d = 7.0 - (1.0 + config.mount_x)
    assert abs(ranges[i] - (d - 0.5)) < 1e-9


def test_circle_hit_at_an_angle_and_a_rotated_pose() -> None:
    world = _world(circles=[(3.0, 4.0, 1.0)])
    config = LidarConfig(mount_x=0.0)
    heading = 0.3
    ranges = simulate_scan(world, np.array([0.0, 0.0, heading]), config)
    i = _beam(config, math.atan2(4.0, 3.0) - heading)
    angle = heading + beam_angles(config)[i]
    # exact ray-circle distance for that beam's direction
    b = -(3.0 * math.cos(angle) + 4.0 * math.sin(angle))
    expected = -b - math.sqrt(b * b - (25.0 - 1.0))
    assert abs(ranges[i] - expected) < 1e-9


def test_walls_at_known_distance() -> None:
    world = _world(bounds=(-2.0, -3.0, 6.0, 3.0))
    config = LidarConfig(mount_x=0.0)
    ranges = simulate_scan(world, np.array([0.0, 0.0, 0.0]), config)
    for angle, expected in [(0.0, 6.0), (math.pi / 2, 3.0), (-math.pi / 2, 3.0), (-math.pi, 2.0)]:
        assert abs(ranges[_beam(config, angle)] - expected) < 1e-9
    i = _beam(config, math.radians(30))
    assert abs(ranges[i] - 3.0 / math.sin(beam_angles(config)[i])) < 1e-9  # top wall, oblique


def test_polygon_edge_and_mount_offset() -> None:
    world = _world(polygons=[[(4.0, -1.0), (5.0, -1.0), (5.0, 1.0), (4.0, 1.0)]])
    ranges = simulate_scan(world, np.array([0.0, 0.0, 0.0]), LidarConfig(mount_x=0.25))
    assert abs(ranges[_beam(LidarConfig(), 0.0)] - 3.75) < 1e-9
    behind = simulate_scan(world, np.array([8.0, 0.0, math.pi]), LidarConfig(mount_x=0.25))
    assert abs(behind[_beam(LidarConfig(), 0.0)] - 2.75) < 1e-9


def test_beyond_range_and_below_range_min_read_inf() -> None:
    world = _world(circles=[(12.0, 0.0, 0.5)])
    config = LidarConfig(mount_x=0.0)
    ranges = simulate_scan(world, np.array([0.0, 0.0, 0.0]), config)
    assert np.all(np.isinf(ranges))  # circle at 11.5 m, walls at 50 m: nothing within 10 m
    near = simulate_scan(_world(circles=[(0.6, 0.0, 0.5)]), np.zeros(3), config)
    assert np.isinf(near[_beam(config, 0.0)])  # 0.1 m < range_min
    assert np.isfinite(near[_beam(config, math.radians(50))])  # grazing hit at 0.19 m


def test_matches_shapely_ray_intersection_in_a_shipped_world() -> None:
    world = World.load(resolve_world_path("mpc_3"))
    config = LidarConfig(num_beams=90)
    union = shapely.union_all(
        [shapely.Polygon(p) for p in world.polygons] + [shapely.box(*world.bounds).exterior]
    )
    checked = 0
    for pose in [[2.0, 2.0, 1.57], [11.5, 6.0, 0.4], [15.0, 11.0, 2.0], [18.0, 18.0, -1.0]]:
        ranges = simulate_scan(world, np.array(pose), config)
        origin = sensor_origin(np.array(pose), config)
        for angle, r in zip(pose[2] + beam_angles(config), ranges, strict=True):
            tip = origin + config.range_max * np.array([math.cos(angle), math.sin(angle)])
            ray = shapely.LineString([origin, tip])
            hit = shapely.intersection(ray, union)
            expected = math.inf if hit.is_empty else shapely.distance(shapely.Point(origin), hit)
            if expected < config.range_min:
                expected = math.inf
            assert (math.isinf(r) and math.isinf(expected)) or abs(r - expected) < 1e-9
            checked += math.isfinite(r)
    assert checked > 100


def test_origin_inside_a_circle_reads_the_exit_distance() -> None:
    world = World("inside", (-5, -5, 5, 5), np.zeros(3), np.ones((1, 2)), circles=[[0.0, 0.0, 2.0]])
    ranges = raycast(world, np.array([0.5, 0.0]), np.array([0.0, math.pi]))
    np.testing.assert_allclose(ranges, [1.5, 2.5], atol=1e-12)


def test_noise_is_seeded_reproducible_and_has_the_configured_spread() -> None:
    world = _world(bounds=(-5.0, -5.0, 5.0, 5.0))
    config = LidarConfig(num_beams=3600, noise_std=0.02)
    pose = np.array([0.3, -0.2, 0.1])
    clean = simulate_scan(world, pose, LidarConfig(num_beams=3600))
    a = simulate_scan(world, pose, config, np.random.default_rng(7))
    b = simulate_scan(world, pose, config, np.random.default_rng(7))
    c = simulate_scan(world, pose, config, np.random.default_rng(8))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert np.all(np.isfinite(a))
    assert abs(np.std(a - clean) - 0.02) < 0.002 and abs(np.mean(a - clean)) < 0.002


def test_dropout_fraction_close_to_the_probability() -> None:
    world = _world(bounds=(-5.0, -5.0, 5.0, 5.0))
    config = LidarConfig(num_beams=3600, dropout_prob=0.3)
    ranges = simulate_scan(world, np.zeros(3), config, np.random.default_rng(11))
    assert abs(np.mean(np.isinf(ranges)) - 0.3) < 0.03
    again = simulate_scan(world, np.zeros(3), config, np.random.default_rng(11))
    np.testing.assert_array_equal(ranges, again)


def test_noise_without_rng_is_refused() -> None:
    with pytest.raises(ValueError, match="explicit rng"):
        simulate_scan(_world(), np.zeros(3), LidarConfig(noise_std=0.01))


def test_rotating_the_pose_by_one_increment_shifts_the_scan() -> None:
    world = World.load(resolve_world_path("to_cluttered"))
    config = LidarConfig(mount_x=0.0)
    pose = np.array([0.0, 0.0, 0.0])
    a = simulate_scan(world, pose, config)
    b = simulate_scan(world, pose + [0.0, 0.0, config.angle_increment], config)
    np.testing.assert_allclose(b[:-1], a[1:], atol=1e-9)


@pytest.mark.parametrize(
    "kwargs",
    [{"num_beams": 1}, {"range_min": 11.0}, {"noise_std": -1}, {"dropout_prob": 1.5}, {"fov": 0.0}],
)
def test_invalid_config_is_refused(kwargs: dict) -> None:
    with pytest.raises(ValueError, match="LidarConfig"):
        LidarConfig(**kwargs)
