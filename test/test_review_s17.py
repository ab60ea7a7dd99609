"""Review s17: the node's behaviour on bad input found wanting (each test failed before its fix).

Seeded, ROS-free; they assert the specified behaviour (a clear refusal, a safe stop), not values
the code happened to produce."""

from __future__ import annotations

import math

import numpy as np
import pytest

from navigator_fixtures import INC, MS, SMALL, scan, wall
from uge_mpc_ros.local_map import RollingCostmap
from uge_mpc_ros.navigator import ERROR, WAITING, Navigator


def test_a_scan_with_a_tiny_angle_increment_is_fused_not_padded_to_billions_of_beams():
    """A header consistent with its 360 beams but angle_increment 1e-12 rad (every beam in one
    direction): the pooling asked for groups of ~7e9 beams and padded the scan to that size
    (MemoryError out of Navigator.cycle). Pooled, the beams are one beam: its nearest return."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    ranges = np.full(360, np.inf)
    ranges[100] = 3.0
    tiny = scan(ranges, angle_min=0.0, angle_increment=1e-12, angle_max=359e-12)
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, tiny)
    cycle = nav.cycle(10 * MS)  # no exception
    assert cycle.status != ERROR and np.isfinite(cycle.command).all()
    assert cycle.scans_fused == 1
    mount = SMALL.navigator.lidar_mount
    x, y = mount.origin(np.zeros(3))
    angle = mount.world_angles(0.0, np.array([0.0]))[0]
    assert _occupied_at(nav.map, x + 3.0 * math.cos(angle), y + 3.0 * math.sin(angle))  # the return, mapped


def _occupied_at(grid: RollingCostmap, x: float, y: float) -> bool:
    res = grid.config.resolution
    col = math.floor(x / res) - int(grid.origin_cell[0])
    row = math.floor(y / res) - int(grid.origin_cell[1])
    return bool(grid.occupied[row, col])


@pytest.mark.parametrize("x", [2e9, 1e18, 1e300])
def test_odometry_beyond_any_frame_is_refused_with_a_reason_not_a_crash(x):
    """A finite odometry pose at 1e18 m was accepted; fusing the next scan there overflowed the
    map's int64 cell indices (OverflowError out of Navigator.cycle); far below that float64 no
    longer resolves a centimetre. It is refused, named, and the vehicle waits standing."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    reason = nav.on_odom(0, np.array([x, 0.0, 0.0]), "odom")
    assert reason is not None and "refused" in reason
    nav.on_scan(0, scan(wall()))
    cycle = nav.cycle(10 * MS)  # no exception
    assert cycle.status == WAITING and np.array_equal(cycle.command, np.zeros(2))
    assert nav.odom_refused == 1


@pytest.mark.parametrize("yaw", [1e17, -1e300])
def test_odometry_with_an_absurd_yaw_is_refused(yaw):
    """At yaw 1e17 rad the rollouts' heading changes (~0.01 rad a step) were lost in rounding:
    every plan went straight, and the navigator drove a standstill plan where the same heading
    wrapped to [-pi, pi] gave a turning one. Refused with a reason; the vehicle waits standing."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    reason = nav.on_odom(0, np.array([0.0, 0.0, yaw]), "odom")
    assert reason is not None and "yaw" in reason
    nav.on_scan(0, scan(wall()))
    cycle = nav.cycle(10 * MS)
    assert cycle.status == WAITING and np.array_equal(cycle.command, np.zeros(2))


def test_an_unwrapped_yaw_many_turns_on_is_taken():
    nav = Navigator(SMALL)
    assert nav.on_odom(0, np.array([0.0, 0.0, 2 * math.pi * 1e6]), "odom") is None


@pytest.mark.parametrize("compiled", [True, False])
def test_the_map_refuses_a_scan_pose_whose_cells_overflow(compiled):
    """Both clearing paths raised a different non-ValueError there (OverflowError, IndexError),
    which the scan fusion does not take as a refused scan: a clear ValueError."""
    grid = RollingCostmap()
    if not compiled:
        grid._cleared = grid._cleared_numpy
    with pytest.raises(ValueError, match="beyond"):
        grid.update(np.array([1e18, 1e18, 0.3]), np.full(360, 5.0), -math.pi, INC, 0.05, 10.0)


@pytest.mark.parametrize("goal", [(1e100, 0.0), (0.0, -1e12)])
def test_a_goal_no_odometry_can_reach_is_refused(goal):
    """A goal at 1e100 m was taken: the goal term then swamps every cost difference in rounding
    and the plan drives an arbitrary command (the same scene gave another command than a goal
    1e6 m away in the same direction). Refused like a non-finite goal."""
    nav = Navigator(SMALL)
    with pytest.raises(ValueError, match="beyond"):
        nav.set_goal(np.array(goal))
    assert nav.goal is None


def test_reconfigured_settings_that_build_no_controller_are_refused_not_raised():
    """seed=-1 makes a valid config (only the node's parameter ranges refuse it) but no
    controller: numpy's ValueError came out of Navigator.cycle. The settings are refused and
    named in the cycle's faults; the navigator drives on with the settings in force."""
    import dataclasses

    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, scan())
    bad = dataclasses.replace(SMALL, controller=dataclasses.replace(SMALL.controller, seed=-1))
    nav.reconfigure(bad)
    cycle = nav.cycle(10 * MS)  # no exception
    assert cycle.status != ERROR and np.isfinite(cycle.command).all()
    assert any("settings refused" in f for f in cycle.faults)
    assert nav.settings == SMALL
    good = dataclasses.replace(SMALL, controller=dataclasses.replace(SMALL.controller, seed=3))
    nav.reconfigure(good)
    nav.on_odom(100 * MS, np.zeros(3), "odom")
    nav.on_scan(100 * MS, scan())
    nav.cycle(110 * MS)
    assert nav.settings == good  # a later valid change still applies


def test_a_failing_scan_fusion_stops_the_vehicle_through_the_stage_instead_of_raising(monkeypatch):
    """Any exception of the map fusion (a bug, not a refused scan) ends the cycle in ERROR with
    the reason in its faults and a command the stage brings down within the actuator limits; the
    next cycle fuses again. It raised out of Navigator.cycle (the fusion ran outside its guard)."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, scan())
    assert nav.cycle(10 * MS).status != ERROR
    nav.stage.previous = np.array([2.0, 0.1])  # driving: the stop must respect max_decel

    def broken(*args):
        raise RuntimeError("fusion bug")

    monkeypatch.setattr(nav.fusion, "fuse", broken)
    nav.on_odom(100 * MS, np.array([0.2, 0.0, 0.0]), "odom")
    nav.on_scan(100 * MS, scan())
    c = nav.cycle(110 * MS)
    assert c.status == ERROR and any("scan fusion failed" in f and "fusion bug" in f for f in c.faults)
    decel = SMALL.vehicle.max_decel * SMALL.navigator.period
    assert c.command[0] == pytest.approx(2.0 - decel) and np.isfinite(c.command).all()
    monkeypatch.undo()
    nav.on_odom(200 * MS, np.array([0.4, 0.0, 0.0]), "odom")
    nav.on_scan(200 * MS, scan())
    assert nav.cycle(210 * MS).scans_fused == 1
