"""Second bring-up review: odometry stamped on another clock than the node's.

A node started with use_sim_time while the odometry driver stamps system time (or the reverse)
gets odometry at its full rate, every message stale or far in the future. The node said only
"no fresh odometry for more than stale_timeout", which reads as "no odometry arrives" while
the topic runs at 50 Hz; now it says how old the newest is, and that stamps minutes away are
from another clock."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
from uge_mpc_ros.odometry import TrackConfig
from uge_mpc_ros.ros import conversions as cv

S = 1_000_000_000
SYSTEM_NOW = 1_797_000_000 * S  # a system-clock stamp (2026)


def gate(faults: list[str]) -> InputGate:
    return InputGate(GateConfig(TrackConfig(gap_s=0.5), 0.5, 0.1), faults, lambda: None)


def test_the_gate_says_when_a_stamp_is_from_another_clock():
    faults: list[str] = []
    g = gate(faults)
    g.begin_cycle(100 * S)  # the node on /clock (100 s), the driver on system time
    g.on_odom(SYSTEM_NOW, np.zeros(3))
    g.begin_cycle(100 * S + S // 10)
    assert "s in the future (stamped on another clock" in faults[-1], faults
    scan = Scan(np.full(360, 2.0), -math.pi, 2 * math.pi / 360, 0.15, 10.0)
    assert "old (stale_timeout 0.5 s) (stamped on another clock" in g.scan_problem(100 * S, scan, SYSTEM_NOW)
    # an ordinary latency says nothing of clocks
    assert "another clock" not in g.scan_problem(100 * S, scan, 101 * S)
    assert "another clock" not in g.scan_problem(102 * S, scan, 101 * S)


@pytest.mark.dds
def test_the_node_says_where_the_odometry_is_when_its_stamps_are_from_another_clock(in_process_controller, capfd):
    from uge_mpc_ros.lidar import LidarConfig
    from uge_mpc_ros.navigator import Cycle

    node = in_process_controller  # on the system clock; the odometry driver stamps sim time
    node._on_odom(cv.odom_msg(np.zeros(3), 0.0, 0.0, 100 * S))
    now = node.get_clock().now().nanoseconds
    node._on_scan(cv.scan_msg(np.full(360, 2.0), LidarConfig(), now))
    capfd.readouterr()
    node._on_timer()
    err = capfd.readouterr().err
    assert "scan refused: no odometry at its stamp (the newest odometry is" in err, err
    assert "s older (stamped on another clock" in err, err
    # stale odometry: how old the newest is, on which clock
    node._report(Cycle(now, "stale_odom", np.zeros(2), odom_stamp_ns=now - 700_000_000))
    err = capfd.readouterr().err
    assert "no fresh odometry for more than stale_timeout (the newest is 0.700 s old on the system clock)" in err, err
