"""Second bring-up review, ROS-free: scans as a Slamtec LiDAR (sllidar_ros2 / rplidar_ros) sends them.

Its driver turns every invalid measurement (distance 0) into inf, "no return", and when all of
a scan's data is invalid it publishes that scan anyway: every beam inf. Such scans used to be
fused as free space up to range_max, and counted as fresh."""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.navigator import DRIVING, STALE_SCAN, Navigator, Scan
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.scan_fusion import ScanFusion

from navigator_fixtures import INC, MS, SMALL, scan, wall







def test_a_blinded_lidar_neither_erases_the_obstacles_nor_keeps_the_truck_driving():
    nav = Navigator(SMALL)
    nav.set_goal(np.array([8.0, 0.0]))
    for t in range(0, 500, 100):  # the truck stands 3 m before a wall
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(wall()))
        assert nav.cycle((t + 10) * MS).status == DRIVING
    assert nav.map.costmap().point_cost(3.25, 0.05) >= 1.0
    statuses, faults = [], []
    for t in range(500, 2500, 100):  # then the LiDAR's data is all invalid: inf everywhere
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan())
        c = nav.cycle((t + 10) * MS)
        statuses.append(c.status)
        faults += c.faults
    assert nav.map.costmap().point_cost(3.25, 0.05) >= 1.0, "the wall was cleared by scans without a return"
    assert statuses[-1] == STALE_SCAN and statuses.count(DRIVING) <= 5, statuses  # stale_timeout 0.5 s
    assert nav.dropped_scans == 20 and any("no return in any of its 360 beams" in f for f in faults), faults
    nav.on_odom(2500 * MS, np.zeros(3))
    nav.on_scan(2500 * MS, scan(wall()))  # data again: fused, driving
    assert nav.cycle(2510 * MS).status == DRIVING


def test_scans_without_returns_are_fused_in_an_empty_world_and_after_the_map_was_cleared():
    fusion, m = ScanFusion([]), RollingCostmap(LocalMapConfig(), VehicleConfig())
    mount = PlanarMount.forward(0.0)
    assert fusion.fuse([(0, scan(), np.zeros(3))], 10 * MS, m, mount) == 1  # open ground from the start
    assert fusion.fuse([(k * MS, scan(wall()), np.zeros(3)) for k in range(1, 4)], 10 * MS, m, mount) == 3
    assert fusion.fuse([(5 * MS, scan(), np.zeros(3))], 10 * MS, m, mount) == 0  # blind: refused
    assert fusion.fuse([(6 * MS, scan(frame="rear"), np.zeros(3))], 10 * MS, m, mount) == 1  # another LiDAR
    m.clear()  # a new odometry track: the obstacles the scan contradicted are gone anyway
    assert fusion.fuse([(7 * MS, scan(), np.zeros(3))], 10 * MS, m, mount) == 1
    # a far return only (9.5 m of range_max 10) may leave the range by the next scan: not blind
    fusion, m = ScanFusion([]), RollingCostmap(LocalMapConfig(), VehicleConfig())
    for k in range(3):
        fusion.fuse([(k * MS, scan(wall(9.5)), np.zeros(3))], 10 * MS, m, mount)
    assert m.occupied.any() and fusion.fuse([(5 * MS, scan(), np.zeros(3))], 10 * MS, m, mount) == 1



def test_a_bad_header_is_refused_for_its_header_not_as_blind():
    faults: list[str] = []
    fusion, m = ScanFusion(faults), RollingCostmap(LocalMapConfig(), VehicleConfig())
    mount = PlanarMount.forward(0.0)
    fusion.fuse([(k * MS, scan(wall()), np.zeros(3)) for k in range(3)], 10 * MS, m, mount)
    bad = Scan(np.full(360, np.inf), -math.pi, INC, 0.15, math.nan, frame="laser")
    assert fusion.fuse([(5 * MS, bad, np.zeros(3))], 10 * MS, m, mount) == 0
    assert fusion.blind_scans == 0 and "range limits" in faults[-1], faults


if __name__ == "__main__":  # the figures of docs/reliability.md: .venv/bin/python test/test_bringup2_scans.py
    nav = Navigator(SMALL)
    nav.set_goal(np.array([8.0, 0.0]))
    for t in range(0, 500, 100):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(wall()))
        nav.cycle((t + 10) * MS)
    for k, t in enumerate(range(500, 2500, 100), 1):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan())
        c = nav.cycle((t + 10) * MS)
        wall_kept = nav.map.costmap().point_cost(3.25, 0.05) >= 1.0
        print(f"blind scan {k:2d}: {c.status:10s} v {c.command[0]:.2f} m/s, wall {'kept' if wall_kept else 'erased'}")
