#!/usr/bin/env python3
"""How far off a wall is mapped when odometry stalls while the truck turns (docs/reliability.md,
"Fourth review"). A truck at 2 m/s on full lock (30 deg, wheelbase 0.5 m) beside a straight wall
y = 1.5 m; 20 Hz odometry up to 0.2 s, then none; three instantaneous scans at 0.5 s taken from the
true pose, i.e. 0.3 s after the newest odometry (still inside stale_timeout 0.5 s). Prints how far
the occupied cells lie from the wall.

    .venv/bin/python tools/odom_stall_mapping.py            # this checkout
    PYTHONPATH=<other checkout> .venv/bin/python tools/odom_stall_mapping.py
"""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.navigator import Navigator, Scan
from uge_mpc_ros.ros.params import default_values, settings_from_values

N, V, L, STEER = 360, 2.0, 0.5, math.radians(30)
W = V * math.tan(STEER) / L


def true_pose(t: float) -> np.ndarray:
    return np.array([V / W * math.sin(W * t), V / W * (1 - math.cos(W * t)), W * t])


def wall_ranges(pose: np.ndarray) -> np.ndarray:
    angles = pose[2] + (-math.pi + 2 * math.pi / N * np.arange(N))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (1.5 - pose[1]) / np.sin(angles)
    return np.where((r > 0.15) & (r < 10.0), r, np.inf)


def main() -> None:
    nav = Navigator(settings_from_values({**default_values(), "lidar_offset": 0.0}))  # LiDAR on the rear axle
    for k in range(11):
        nav.on_odom(int(k * 0.02 * 1e9), true_pose(k * 0.02), "odom")
    t_scan = 0.5
    scan = Scan(wall_ranges(true_pose(t_scan)), -math.pi, 2 * math.pi / N, 0.15, 10.0, -math.pi + (N - 1) * 2 * math.pi / N)
    for _ in range(3):
        nav.on_scan(int(t_scan * 1e9), scan)
    nav.cycle(int((t_scan + 0.01) * 1e9))
    costmap = nav.map.costmap()
    rows, cols = np.nonzero(costmap.occupied)
    y = costmap.origin[1] + (rows + 0.5) * costmap.resolution
    off = np.abs(y - 1.5)
    print(f"odometry 0.3 s stale, 2 m/s at full lock: {len(off)} occupied cells, off the wall by median "
          f"{np.median(off):.2f} m, max {off.max():.2f} m; {int((off > 0.3).sum())} cells more than 0.3 m off")


if __name__ == "__main__":
    main()
