"""Second bring-up review: a Slamtec LiDAR's scans at speed (sllidar_ros2 / rplidar_ros).

The sensor turns clockwise; with ``inverted`` false (the default) the driver lists the beams
counter-clockwise, from angle_min -pi, so the last beam listed was measured first, yet its
``time_increment`` is positive (``scan_duration / (node_count - 1)``). Deskewed as sent, each
beam was fused from the pose of the wrong end of the sweep: the posts were mapped as far off as
without deskew, farther when turning. ``scan_time_reversed`` runs the times backwards."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from sensor_msgs.msg import LaserScan

from uge_mpc_ros.input_gate import GateConfig, InputGate
from uge_mpc_ros.lidar import raycast
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.scan_fusion import ScanFusion

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from test_scan_deskew import INC, MOUNT, MS, N, SWEEP_S, WORLD, pose, worst_error  # noqa: E402


def slamtec_msg(t0: float, v: float, w: float) -> LaserScan:
    """As sllidar_node's publish_scan with inverted false: entry k (angle -pi + k * inc) is the
    node measured (N - 1 - k)-th; the stamp is taken when the grab of the sweep begins."""
    msg = LaserScan()
    msg.angle_min, msg.angle_increment = -math.pi, INC
    msg.angle_max = -math.pi + (N - 1) * INC
    msg.time_increment = SWEEP_S / N  # positive, as the driver sends it
    msg.range_min, msg.range_max = 0.15, 10.0
    ranges = np.empty(N)
    for k in range(N):
        p = pose(t0 + (N - 1 - k) * SWEEP_S / N, v, w)
        a = -math.pi + k * INC
        ranges[k] = raycast(WORLD, np.array(MOUNT.origin(p)), MOUNT.world_angles(p[2], np.array([a])))[0]
    ranges[ranges > 10.0] = np.inf  # the driver's inf for an invalid (0) measurement
    msg.ranges = ranges.astype(np.float32).tolist()
    return msg


def mapped_error(v: float, w: float, deskew: bool, reversed_: bool) -> float:
    faults: list[str] = []
    gate = InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)
    fusion = ScanFusion(faults)
    m = RollingCostmap(LocalMapConfig(size=20.0, resolution=0.05))
    for k in range(31):  # odometry at 100 Hz over 0.3 s
        gate.on_odom(k * 10 * MS, pose(k * 0.01, v, w))
    gate.begin_cycle(250 * MS)
    gate.on_scan(100 * MS, cv.scan_of_msg(slamtec_msg(0.1, v, w), deskew, reversed_))
    assert fusion.fuse(gate.take_scans(250 * MS), 250 * MS, m, MOUNT) == 1, faults
    return worst_error(m)


@pytest.mark.parametrize("v, w", [(4.0, 0.0), (4.0, 4.0), (2.0, -3.0)])
def test_a_slamtec_sweep_at_speed_is_mapped_where_the_posts_are_only_with_its_times_reversed(v, w):
    as_sent = mapped_error(v, w, deskew=True, reversed_=False)
    not_deskewed = mapped_error(v, w, deskew=False, reversed_=False)
    fixed = mapped_error(v, w, deskew=True, reversed_=True)
    assert as_sent > 0.25 and not_deskewed > 0.25, (as_sent, not_deskewed)  # measured 0.33-1.29 m
    assert fixed <= 0.08, fixed  # measured 0.023-0.026 m: half a cell
    assert mapped_error(v, w, deskew=False, reversed_=True) == pytest.approx(not_deskewed)  # no deskew: no effect


@pytest.mark.dds
def test_the_node_runs_a_scans_times_backwards_with_scan_time_reversed(in_process_controller):
    from rclpy.parameter import Parameter

    node = in_process_controller
    msg = slamtec_msg(0.0, 0.0, 0.0)
    node._on_scan(msg)
    assert node.navigator.gate._scans[-1][1].time_increment == pytest.approx(SWEEP_S / N)
    assert node.set_parameters([Parameter("scan_time_reversed", value=True)])[0].successful
    node._on_scan(msg)
    assert node.navigator.gate._scans[-1][1].time_increment == pytest.approx(-SWEEP_S / N)


if __name__ == "__main__":  # the figures of docs/reliability.md: .venv/bin/python test/ros/test_bringup2_slamtec.py
    for v, w in [(4.0, 0.0), (4.0, 4.0), (2.0, -3.0)]:
        print(f"v {v} m/s, w {w} rad/s: worst mapped error deskewed as sent {mapped_error(v, w, True, False):.3f} m, "
              f"not deskewed {mapped_error(v, w, False, False):.3f} m, "
              f"scan_time_reversed {mapped_error(v, w, True, True):.3f} m")
