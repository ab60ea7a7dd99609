"""Findings of the session-19 review (a vehicle team's reading), each fixed: live changes of the
local map's settings keep the obstacles it saw, a live model_dt change reaches the collision
monitor, and a speed floor above 0 (which no stop could get below) is refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.navigator import Navigator, Scan
from uge_mpc_ros.ros.params import default_values, settings_from_values

MS = 1_000_000
INC = 2 * math.pi / 360
BASE = {**default_values(), "safety_time": 0.3}


def wall_scan(distance: float = 1.6) -> Scan:
    ranges = np.full(360, np.inf)
    ranges[160:201] = distance  # 40 degrees straight ahead
    return Scan(ranges, -math.pi, INC, 0.15, 10.0, -math.pi + 359 * INC)


def mapped_navigator() -> tuple[Navigator, int]:
    """A navigator that has seen a wall 1.6 m ahead for 0.6 s, standing at the origin."""
    nav = Navigator(settings_from_values(BASE))
    nav.set_goal(np.array([8.0, 0.0]))
    t = 0
    for _ in range(6):
        t += 100 * MS
        nav.on_odom(t, np.zeros(3), "odom")
        nav.on_scan(t, wall_scan())
        nav.cycle(t + MS)
    return nav, t


def occupied_points(costmap) -> np.ndarray:
    rows, cols = np.nonzero(costmap.occupied)
    return np.stack([costmap.origin[0] + (cols + 0.5) * costmap.resolution,
                     costmap.origin[1] + (rows + 0.5) * costmap.resolution], axis=1)


@pytest.mark.parametrize("change", [{"local_map.inflation_radius": 0.7}, {"local_map.occupied_log_odds": 0.4},
                                    {"local_map.resolution": 0.05}, {"local_map.size": 16.0}])
def test_a_live_change_of_the_map_settings_keeps_the_obstacles_it_saw(change):
    """The change used to build an empty map while the last fused scan still counted as fresh: a
    cycle without a new scan (a 5.5 Hz LiDAR against the 10 Hz cycle) planned on no obstacle."""
    nav, t = mapped_navigator()
    wall = occupied_points(nav.map.costmap())
    assert len(wall) >= 5 and np.all(np.abs(wall[:, 0] - 1.85) < 0.3)  # 1.6 m ahead of the LiDAR (0.25 m)
    nav.reconfigure(settings_from_values({**BASE, **change}))
    t += 100 * MS
    nav.on_odom(t, np.zeros(3), "odom")  # no scan this cycle
    out = nav.cycle(t + MS)
    assert out.status == "driving", (out.status, out.faults)
    assert nav.settings.local_map == settings_from_values({**BASE, **change}).local_map
    kept = occupied_points(nav.map.costmap())
    # every wall point is still marked within one cell of the coarser grid
    nearest = np.min(np.hypot(*(wall[:, None, :] - kept[None, :, :]).transpose(2, 0, 1)), axis=1)
    assert len(kept) and nearest.max() <= 0.1 * math.sqrt(2) + 1e-9, nearest.max()


def test_adopting_a_map_resamples_its_cells_and_clamps_them_to_the_new_bounds():
    old = RollingCostmap(LocalMapConfig(size=4.0, resolution=0.1), VehicleConfig())
    old._recentre(0.0, 0.0)  # window [-2, 2) x [-2, 2)
    col, row = 2 - old.origin_cell[0], 1 - old.origin_cell[1]  # the cell [0.2, 0.3) x [0.1, 0.2)
    old.log_odds[row, col] = 3.0
    old.log_odds[0, 0] = -2.0  # the cell [-2, -1.9) x [-2, -1.9)
    new = RollingCostmap(LocalMapConfig(size=2.0, resolution=0.05, max_log_odds=2.0), VehicleConfig())
    new.adopt(old)
    assert new.origin_cell.tolist() == [-20, -20]  # centred where the old window was
    marked = np.argwhere(new.log_odds != 0.0)
    # the 0.1 m cell becomes four 0.05 m cells, clamped to the new upper bound; the corner is outside
    assert sorted(map(tuple, marked.tolist())) == [(22, 24), (22, 25), (23, 24), (23, 25)]
    assert np.all(new.log_odds[22:24, 24:26] == 2.0)


def test_adopting_a_map_with_no_scan_leaves_the_new_one_without_a_window():
    new = RollingCostmap(LocalMapConfig(), VehicleConfig())
    new.adopt(RollingCostmap(LocalMapConfig(resolution=0.2), VehicleConfig()))
    assert new.origin_cell is None and not new.log_odds.any()


def test_a_live_model_dt_change_reaches_the_collision_monitor():
    """The stage (collision monitor, the planner's stopping rule) was rebuilt only for vehicle and
    navigator changes and kept rolling out at the old model step."""
    base = {**BASE, "model_dt": 0.1}
    live = Navigator(settings_from_values(base))
    new = {**base, "model_dt": 0.02}
    live.reconfigure(settings_from_values(new))
    live.cycle(0)
    fresh = Navigator(settings_from_values(new))
    assert live.stage.model_dt == fresh.stage.model_dt == 0.02
    assert live.controller.stopping_rule.dt == fresh.controller.stopping_rule.dt
    command = np.array([4.0, 0.0])
    assert len(live.stage.stopping_path(np.zeros(3), command)) == len(fresh.stage.stopping_path(np.zeros(3), command))


@pytest.mark.parametrize("v_min", [0.5, 1e-6])
def test_a_speed_floor_above_zero_is_refused_because_no_stop_could_reach_zero(v_min):
    with pytest.raises(ValueError, match="must be able to stop"):
        settings_from_values({"vehicle.v_min": v_min})
    with pytest.raises(ValueError, match="must be able to stop"):
        VehicleConfig(v_min=v_min, allow_reverse=True)


def test_a_forward_only_trucks_recovery_never_reverses_faster_than_v_max():
    """recovery_speed is range-checked alone (up to 5 m/s); with v_max 1 m/s a recovery published
    -5 m/s on a truck whose only speed limit is v_max."""
    from uge_mpc_ros.command_stage import CommandStage
    from uge_mpc_ros.recovery import RecoveryConfig, reverse_command, reversing_vehicle

    slow = VehicleConfig(v_max=1.0)
    config = RecoveryConfig(speed=5.0, reverse=True)
    assert reverse_command(config, slow).tolist() == [-1.0, 0.0]
    assert reversing_vehicle(slow, 5.0).v_min == -1.0
    assert CommandStage(slow, 0.1, 0.05, 0.3, reverse_speed=5.0).motion_vehicle.v_min == -1.0
    assert reverse_command(RecoveryConfig(speed=0.3, reverse=True), slow).tolist() == [-0.3, 0.0]  # below: as set
    # a truck that may reverse is bounded by its own v_min, not by v_max
    reversing = VehicleConfig(v_max=1.0, v_min=-3.0, allow_reverse=True)
    assert reverse_command(config, reversing).tolist() == [-3.0, 0.0]
    nav = Navigator(settings_from_values({**BASE, "vehicle.v_max": 1.0, "recovery_speed": 5.0, "recovery_reverse": True}))
    assert nav.stage.motion_vehicle.v_min == -1.0


def test_changes_that_weaken_safety_are_announced():
    from uge_mpc_ros.ros.params import is_safety_parameter, safety_notes

    for name in ("recovery_speed", "recovery_reverse", "latency_compensation", "cost.lambda_obs", "cost.c_collided"):
        assert is_safety_parameter(name), name
    assert not is_safety_parameter("cost.lambda_dist")  # a goal weight: not a safety check
    vehicle_file = {"safety_time": 0.3, "watchdog_timeout": 0.3}
    assert safety_notes(vehicle_file) == []
    for off in ({"cost.lambda_obs": 0.0}, {"cost.c_collided": 0.0}):
        [note] = safety_notes({**vehicle_file, **off})
        assert "obstacle cost is OFF" in note


def test_a_sweep_wholly_past_the_extrapolation_cap_uses_the_prediction_not_the_held_pose():
    """Beams measured after the newest odometry move on at its velocity for up to 0.2 s
    (input_gate.MAX_EXTRAPOLATION_NS); a sweep lying wholly beyond that had first and last beam
    poses equal (one segment) and was fused from the pose held at the newest odometry instead."""
    from uge_mpc_ros.input_gate import MAX_EXTRAPOLATION_NS, GateConfig, InputGate
    from uge_mpc_ros.odometry import TrackConfig

    gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), [], lambda: None)
    for k in range(6):  # 2 m/s along x every 10 ms up to 50 ms (x = 0.1 m)
        gate.on_odom(k * 10 * MS, np.array([0.02 * k, 0.0, 0.0]))
    sweep = Scan(np.full(100, 3.0), -math.pi, 2 * math.pi / 100, 0.1, 10.0, time_increment=1e-5)
    gate.on_scan(300 * MS, sweep)  # 0.25 s after the newest odometry, within stale_timeout
    [(_, _, pose)] = list(gate.take_scans(310 * MS))
    expected = 0.1 + 2.0 * MAX_EXTRAPOLATION_NS * 1e-9
    np.testing.assert_allclose(np.atleast_2d(pose)[:, :2], [[expected, 0.0]], atol=1e-9)


@pytest.mark.parametrize("after_ms, moved", [(30, 0.06), (100, 0.2), (300, 0.4)])
def test_an_instantaneous_scan_past_the_newest_odometry_is_fused_from_the_predicted_pose(after_ms, moved):
    """A scan stamped after the newest odometry (a driver late by a few samples) was fused from
    the pose held at the newest odometry; it is now moved on at the newest velocity, for up to
    0.2 s (MAX_EXTRAPOLATION_NS, as the beams of a sweep are), then held."""
    from uge_mpc_ros.input_gate import GateConfig, InputGate
    from uge_mpc_ros.odometry import TrackConfig

    gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), [], lambda: None)
    for k in range(6):  # 2 m/s along x every 10 ms up to 50 ms (x = 0.1 m)
        gate.on_odom(k * 10 * MS, np.array([0.02 * k, 0.0, 0.0]))
    gate.on_scan((50 + after_ms) * MS, wall_scan())
    [(_, _, pose)] = list(gate.take_scans((60 + after_ms) * MS))
    np.testing.assert_allclose(pose, [0.1 + moved, 0.0, 0.0], atol=1e-9)
