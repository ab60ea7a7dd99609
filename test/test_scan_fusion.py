"""Scan fusion on hand-made inputs (no Navigator): what reaches the map, what counts as fresh,
and that a scan whose fusion raises is gone while the next one fuses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.scan_fusion import ScanFusion

MS = 1_000_000
INC = 2 * math.pi / 360
MOUNT = PlanarMount.forward(0.0)


def scan(ranges: np.ndarray | None = None, marker: float = 2.0) -> Scan:
    if ranges is None:
        ranges = np.full(360, np.inf)
        ranges[170:191] = marker  # a wall straight ahead (+-10 deg), the rest no return
    return Scan(ranges, -math.pi, INC, 0.1, 10.0)


def local_map() -> RollingCostmap:
    return RollingCostmap(LocalMapConfig(), VehicleConfig())


def test_a_scan_is_fused_at_its_pose_and_its_stamp_keeps_the_scans_fresh():
    faults: list[str] = []
    fusion, m = ScanFusion(faults), local_map()
    pose = np.array([1.0, 0.0, 0.0])
    assert fusion.fuse([(50 * MS, scan(marker=2.0), pose)], 60 * MS, m, MOUNT) == 1
    assert fusion.last_scan_ns == 50 * MS and faults == []
    costmap = m.costmap()
    assert costmap.point_cost(3.05, 0.05) >= 1.0  # the wall, 2 m ahead of the pose
    assert costmap.point_cost(2.05, 0.05) < 1.0 and costmap.point_cost(1.05, 2.05) < 1.0  # 2 m ahead of the origin


def test_a_scan_stamped_ahead_of_the_clock_freshens_only_up_to_the_cycle_time():
    fusion = ScanFusion([])
    fusion.fuse([(150 * MS, scan(), np.zeros(3))], 100 * MS, local_map(), MOUNT)
    assert fusion.last_scan_ns == 100 * MS
    fusion.fuse([(120 * MS, scan(), np.zeros(3))], 200 * MS, local_map(), MOUNT)
    assert fusion.last_scan_ns == 120 * MS
    fusion.fuse([(110 * MS, scan(), np.zeros(3))], 300 * MS, local_map(), MOUNT)
    assert fusion.last_scan_ns == 120 * MS  # an older scan never takes freshness back


def test_a_scan_without_a_valid_beam_is_counted_and_does_not_count_as_fresh():
    faults: list[str] = []
    fusion = ScanFusion(faults)
    ranges = np.array([np.nan, -1.0, 0.0, 0.05] * 90)  # 360 beams, none usable
    assert fusion.fuse([(0, scan(ranges), np.zeros(3))], 10 * MS, local_map(), MOUNT) == 0
    assert fusion.last_scan_ns == -1 and fusion.empty_scans == 1 and fusion.invalid_beams == 360
    assert faults == ["scan without a valid beam (360 beams)"]


def test_a_scan_of_only_no_returns_is_fused_and_fresh():
    """Open space (every beam inf) clears the map along the beams: it is evidence, not an empty scan."""
    faults: list[str] = []
    fusion, m = ScanFusion(faults), local_map()
    m.update(np.zeros(3), scan(marker=2.0).ranges, -math.pi, INC, 0.1, 10.0, MOUNT)  # a wall 2 m ahead
    before = float(m.log_odds.sum())
    assert fusion.fuse([(0, scan(np.full(360, np.inf)), np.zeros(3))], 10 * MS, m, MOUNT) == 1
    assert fusion.last_scan_ns == 0 and fusion.empty_scans == 0 and faults == []
    assert float(m.log_odds.sum()) < before  # cleared


def test_a_header_the_map_rejects_is_refused_and_the_next_scan_fuses():
    faults: list[str] = []
    fusion = ScanFusion(faults)
    bad = Scan(np.full(360, 2.0), -math.pi, INC, 0.1, math.nan)  # range_max: the map's check
    n = fusion.fuse([(0, bad, np.zeros(3)), (5 * MS, scan(), np.zeros(3))], 10 * MS, local_map(), MOUNT)
    assert n == 1 and fusion.refused == 1 and fusion.last_scan_ns == 5 * MS
    assert len(faults) == 1 and faults[0].startswith("scan refused: ")


def test_a_scan_whose_fusion_raises_is_dropped_and_the_next_scan_fuses():
    """The gate takes the queue before fusion starts, so a scan that makes the map raise is not
    offered again (else every later cycle would raise on it)."""
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), faults, lambda: None)
    fusion, m = ScanFusion(faults), local_map()
    seen: list[float] = []
    real = m.update

    def update(pose, ranges, *args):
        seen.append(float(ranges[180]))
        if ranges[180] == 7.5:
            raise RuntimeError("planted map failure")
        return real(pose, ranges, *args)

    m.update = update
    gate.on_odom(0, np.zeros(3))
    gate.on_scan(0, scan(marker=7.5))
    with pytest.raises(RuntimeError, match="planted"):
        fusion.fuse(gate.take_scans(10 * MS), 10 * MS, m, MOUNT)
    gate.on_odom(100 * MS, np.zeros(3))
    gate.on_scan(100 * MS, scan(marker=3.0))
    assert fusion.fuse(gate.take_scans(110 * MS), 110 * MS, m, MOUNT) == 1
    assert seen == [7.5, 3.0] and fusion.last_scan_ns == 100 * MS


def test_the_scan_mount_from_tf_wins_over_the_configured_one():
    fusion, m = ScanFusion([]), local_map()
    turned = Scan(scan(marker=2.0).ranges, -math.pi, INC, 0.1, 10.0, mount=PlanarMount(0.0, 0.0, math.pi / 2))
    fusion.fuse([(0, turned, np.zeros(3))], 10 * MS, m, MOUNT)
    costmap = m.costmap()
    assert costmap.point_cost(0.05, 2.05) >= 1.0 and costmap.point_cost(2.05, 0.05) < 1.0  # to the left, not ahead


def test_reset_forgets_the_newest_scan():
    fusion = ScanFusion([])
    fusion.fuse([(0, scan(), np.zeros(3))], 10 * MS, local_map(), MOUNT)
    fusion.reset()
    assert fusion.last_scan_ns == -1
