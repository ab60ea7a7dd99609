"""Deskew: a LaserScan's beams are measured over its sweep (``time_increment`` apart, the stamp
the first beam's time); a truck at speed moves and turns meanwhile. Each part of the sweep must
be fused from the pose of its own time, or the whole map is shifted and rotated by the motion.

Hand-made inputs (no Navigator, no ROS): exact raycast sweeps of posts from a truck on an arc,
odometry at 100 Hz into the input gate, the admitted scans through scan fusion into the map."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.input_gate import MAX_SEGMENTS, GateConfig, InputGate, Scan
from uge_mpc_ros.lidar import raycast
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.scan_fusion import ScanFusion
from uge_mpc_ros.world import World

MS = 1_000_000
N = 360
INC = 2 * math.pi / N
SWEEP_S = 0.1  # a 10 Hz LiDAR
MOUNT = PlanarMount(0.25, 0.0, math.pi)  # the Slamtec mount: the first beam points forward
POSTS = np.array([[3.0, 1.5, 0.2], [4.0, -2.0, 0.2], [-2.5, 3.0, 0.2], [1.0, -4.0, 0.2], [-4.0, -1.0, 0.2]])
WORLD = World("posts", (-50.0, -50.0, 50.0, 50.0), np.zeros(3), np.zeros((0, 2)), circles=POSTS)


def pose(t: float, v: float, w: float) -> np.ndarray:
    """On an arc from the origin at speed v, yaw rate w."""
    if abs(w) < 1e-9:
        return np.array([v * t, 0.0, 0.0])
    th = w * t
    return np.array([v / w * math.sin(th), v / w * (1 - math.cos(th)), th])


def sweep(t0: float, v: float, w: float) -> np.ndarray:
    """Ranges as a rotating LiDAR measures them: beam i from the pose at t0 + i * SWEEP_S / N."""
    angles = -math.pi + INC * np.arange(N)
    out = np.empty(N)
    for i, a in enumerate(angles):
        p = pose(t0 + i * SWEEP_S / N, v, w)
        out[i] = raycast(WORLD, np.array(MOUNT.origin(p)), MOUNT.world_angles(p[2], np.array([a])))[0]
    out[out > 10.0] = np.inf
    return out


def mapped(v: float, w: float, deskew: bool) -> tuple[RollingCostmap, list[str]]:
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    fusion = ScanFusion(faults)
    m = RollingCostmap(LocalMapConfig(size=20.0, resolution=0.05))
    for k in range(0, 31):  # odometry at 100 Hz over 0.3 s
        gate.on_odom(k * 10 * MS, pose(k * 0.01, v, w))
    ti = SWEEP_S / N if deskew else 0.0
    ranges = sweep(0.1, v, w)
    scan = Scan(ranges, -math.pi, INC, 0.15, 10.0, math.pi - INC, time_increment=ti)
    gate.begin_cycle(250 * MS)
    gate.on_scan(100 * MS, scan)
    assert fusion.fuse(gate.take_scans(250 * MS), 250 * MS, m, MOUNT) == 1, faults
    return m, faults


def worst_error(m: RollingCostmap) -> float:
    """Largest distance (m) from an occupied cell to the nearest post's surface."""
    rows, cols = np.nonzero(m.occupied)
    res = m.config.resolution
    x, y = m.origin[0] + (cols + 0.5) * res, m.origin[1] + (rows + 0.5) * res
    d = np.hypot(x[:, None] - POSTS[:, 0], y[:, None] - POSTS[:, 1]) - POSTS[:, 2]
    assert x.size > 0
    return float(np.abs(d).min(axis=1).max())


@pytest.mark.parametrize("v, w", [(4.0, 0.0), (4.0, 4.0), (2.0, -3.0)])
def test_a_sweep_at_speed_is_mapped_where_the_posts_are(v, w):
    skewed, _ = mapped(v, w, deskew=False)
    fixed, faults = mapped(v, w, deskew=True)
    # from the first beam's pose the posts are mapped off by up to the sweep's motion (0.4 m,
    # or 0.4 rad at 4-5 m); each segment from its own pose, within a cell and a half
    assert worst_error(skewed) > 0.25, worst_error(skewed)
    assert worst_error(fixed) <= 0.08, (worst_error(fixed), faults)


def test_standing_still_a_sweep_is_one_segment_and_the_same_map():
    a, _ = mapped(0.0, 0.0, deskew=False)
    b, _ = mapped(0.0, 0.0, deskew=True)
    assert np.array_equal(a.log_odds, b.log_odds)


def test_segments_are_bounded_and_follow_the_motion():
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    for k in range(31):
        gate.on_odom(k * 10 * MS, pose(k * 0.01, 4.0, 4.6))
    scan = Scan(np.full(N, np.inf), -math.pi, INC, 0.15, 10.0, time_increment=SWEEP_S / N)
    poses = gate._sweep_poses(100 * MS, scan, gate.pose_at(100 * MS))
    assert poses.shape == (MAX_SEGMENTS, 3)
    # the first segment's pose is at the start of the sweep, the last at its end
    assert np.allclose(poses[0], pose(0.1 + 2.5 / N * SWEEP_S, 4.0, 4.6), atol=2e-3)
    assert np.allclose(poses[-1], pose(0.1 + (N - 3.5) / N * SWEEP_S, 4.0, 4.6), atol=2e-3)
    # a reversed listing (negative time_increment): the first entry was measured last
    rev = gate._sweep_poses(100 * MS, replace(scan, time_increment=-SWEEP_S / N), gate.pose_at(100 * MS))
    assert np.allclose(rev[0], poses[-1], atol=2e-3) and np.allclose(rev[-1], poses[0], atol=2e-3)


@pytest.mark.parametrize("ti", [1.0, -1.0, math.inf])
def test_a_time_increment_beyond_any_lidar_is_refused_with_the_reason(ti):
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    gate.on_odom(0, np.zeros(3))
    gate.begin_cycle(0)
    gate.on_scan(0, Scan(np.full(N, 2.0), -math.pi, INC, 0.15, 10.0, time_increment=ti))
    assert list(gate.take_scans(10 * MS)) == []
    assert "sweep (more than 1 s): set scan_deskew false" in faults[-1], faults


def test_the_end_of_a_sweep_after_the_newest_odometry_follows_its_velocity():
    """The scan arrives when its sweep ends; odometry up to the sweep's start only (20 Hz)."""
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    for k in range(3):  # 0, 50, 100 ms
        gate.on_odom(k * 50 * MS, pose(k * 0.05, 4.0, 2.0))
    ahead = gate._beam_pose(190 * MS)
    assert np.allclose(ahead, pose(0.19, 4.0, 2.0), atol=1e-9)  # on the arc it was driving
    assert np.allclose(gate._beam_pose(500 * MS), gate._beam_pose(300 * MS))  # capped at 0.2 s ahead
    assert gate._beam_pose(600 * MS) is not None and gate._beam_pose(600 * MS + 1) is None  # held until stale


# -- dense scans -----------------------------------------------------------------------------------
class CountingMap(RollingCostmap):
    traced = 0

    def update(self, pose, ranges, *args, **kw):
        self.traced += np.asarray(ranges).size
        return super().update(pose, ranges, *args, **kw)


@pytest.mark.parametrize("n", [3600, 20_000])
def test_a_scan_denser_than_the_map_is_pooled_and_still_maps_every_post(n):
    """20,000 beams (the most the gate admits) took 1.7 s to fuse on the shared machine (8 of
    them per cycle: a 13 s cycle); beams closer than a cell at range_max are pooled, keeping
    each group's nearest return."""
    inc = 2 * math.pi / n
    angles = -math.pi + inc * np.arange(n)
    ranges = raycast(WORLD, np.array(MOUNT.origin(np.zeros(3))), MOUNT.world_angles(0.0, angles))
    ranges[ranges > 10.0] = np.inf
    ranges[::97] = np.nan  # a few invalid beams, counted as the scan's own
    faults: list[str] = []
    fusion = ScanFusion(faults)
    m = CountingMap(LocalMapConfig(size=20.0, resolution=0.1))
    fusion._update(m, np.zeros(3), Scan(ranges, -math.pi, inc, 0.15, 10.0), MOUNT)
    assert m.traced <= 2 * (2 * math.pi * 10.0 / 0.1), m.traced  # at most two beams per cell at range_max
    assert worst_error(m) <= 0.08
    for x, y, r in POSTS:  # the face towards the sensor of every post is mapped
        sx, sy = MOUNT.origin(np.zeros(3))
        d = math.hypot(x - sx, y - sy)
        fx, fy = x - r * (x - sx) / d, y - r * (y - sy) / d
        rows, cols = np.nonzero(m.occupied)
        cx, cy = m.origin[0] + (cols + 0.5) * 0.1, m.origin[1] + (rows + 0.5) * 0.1
        assert np.hypot(cx - fx, cy - fy).min() <= 0.08, (x, y)
    stats = fusion._update(CountingMap(LocalMapConfig()), np.zeros(3), Scan(ranges, -math.pi, inc, 0.15, 10.0), MOUNT)
    assert stats.beams == n and stats.invalid == len(ranges[::97]) and stats.hits + stats.no_return == n - stats.invalid


def test_a_scan_the_map_resolves_is_fused_beam_for_beam():
    m = CountingMap(LocalMapConfig(size=20.0, resolution=0.1))
    ScanFusion([])._update(m, np.zeros(3), Scan(sweep(0.0, 0.0, 0.0), -math.pi, INC, 0.15, 10.0), MOUNT)
    assert m.traced == N


def test_a_long_range_lidar_is_traced_only_as_far_as_the_window_reaches():
    """A 30 m / 100 m LiDAR (range_max) was traced to range_max through a 20 m window: 2.2x / 5x
    the work of a 10 m one for cells that do not exist. Now to the window's farthest cell; the
    map is the same inside the window, and a return beyond it clears the ray to the edge."""
    n = 1081
    inc = 4.7 / (n - 1)
    angles = -2.35 + inc * np.arange(n)
    ranges = raycast(WORLD, np.array(MOUNT.origin(np.zeros(3))), MOUNT.world_angles(0.0, angles))
    ranges[ranges > 10.0] = 25.0  # a far wall all round, outside the window
    maps = {}
    for rmax in (30.0, 100.0):
        m = CountingMap(LocalMapConfig(size=20.0, resolution=0.1))
        calls = []
        original = m.update
        m.update = lambda pose, r, amin, ainc, rmin, rm, mount, _c=calls, _o=original: (_c.append(rm), _o(
            pose, r, amin, ainc, rmin, rm, mount))[1]
        stats = ScanFusion._update(m, np.zeros(3), Scan(ranges, -2.35, inc, 0.15, rmax), MOUNT)
        assert max(calls) <= 20.0 / math.sqrt(2) + 0.25 + 0.2 + 1e-9, calls
        assert stats.hits == n  # every return still counts as one
        maps[rmax] = m
    # reference: the same beams traced in full (the map's own update, every beam to range_max)
    full = RollingCostmap(LocalMapConfig(size=20.0, resolution=0.1))
    full.update(np.zeros(3), ranges, -2.35, inc, 0.15, 100.0, MOUNT)
    assert np.array_equal(maps[30.0].occupied, full.occupied) and np.array_equal(maps[100.0].occupied, full.occupied)
    assert worst_error(maps[100.0]) <= 0.08
