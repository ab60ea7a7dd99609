"""The ROS-free control cycle behind the controller node and bag replay."""

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import (DRIVING, NO_GOAL, REACHED, STALE_ODOM, STALE_SCAN, WAITING, Navigator,
                                   NavigatorConfig, NavigatorSettings, Scan, with_method)

MS = 1_000_000
INC = 2 * math.pi / 360
SMALL = NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60))


def scan(wall_at: float | None = None) -> Scan:
    """360 beams from -pi; beam 180 points straight ahead."""
    ranges = np.full(360, np.inf)
    if wall_at is not None:
        ranges[170:191] = wall_at
    return Scan(ranges, -math.pi, INC, 0.15, 10.0)


def feed(nav: Navigator, t_ms: int, pose=(0.0, 0.0, 0.0), wall_at=None) -> None:
    nav.on_odom(t_ms * MS, np.array(pose, float))
    nav.on_scan(t_ms * MS, scan(wall_at))


def assert_safe(command: np.ndarray, vehicle: VehicleConfig = VehicleConfig()) -> None:
    assert command.shape == (2,) and np.isfinite(command).all()
    assert vehicle.speed_low <= command[0] <= vehicle.v_max
    assert abs(command[1]) <= vehicle.max_steer


def test_no_data_no_goal_and_stale_data_give_zero():
    nav = Navigator(SMALL)
    assert nav.cycle(0).status == WAITING
    feed(nav, 0)
    c = nav.cycle(10 * MS)
    assert c.status == NO_GOAL and c.requested.tolist() == [0.0, 0.0]
    nav.set_goal(np.array([5.0, 0.0]))
    assert nav.cycle(20 * MS).status == DRIVING
    assert nav.cycle(600 * MS).status == STALE_ODOM  # 0.6 s > stale_timeout 0.5 s
    nav.on_odom(600 * MS, np.zeros(3))
    c = nav.cycle(610 * MS)
    assert c.status == STALE_SCAN and c.requested.tolist() == [0.0, 0.0]


def test_drives_towards_the_goal_within_limits():
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    for k in range(5):
        feed(nav, 100 * k)
        c = nav.cycle(100 * k * MS + 20 * MS)
        assert c.status == DRIVING
        assert_safe(c.command)
    assert c.command[0] > 0.5 and c.plan is not None
    assert c.rollouts <= SMALL.controller.sample_budget
    assert c.goal_distance == pytest.approx(5.0)
    assert c.clearance == math.inf  # nothing mapped


def test_goal_margin_narrows_only_the_plans_goal_not_the_arrival_test():
    """cost.goal_margin makes plans aim inside the disk; the truck 0.22 m from the goal is still
    inside the 0.25 m goal_radius and has arrived."""
    from uge_mpc_ros.cost import CostConfig
    nav = Navigator(replace(SMALL, cost=CostConfig(goal_radius=0.25, goal_margin=0.2)))
    nav.set_goal(np.array([1.0, 0.22]))
    feed(nav, 0, (0.0, 0.0, 0.0))
    assert nav.cycle(10 * MS).status == DRIVING
    feed(nav, 100, (1.0, 0.0, 0.0))
    assert nav.cycle(110 * MS).status == REACHED


def test_goal_between_two_odometry_samples_counts_as_reached_and_latches():
    nav = Navigator(SMALL)
    nav.set_goal(np.array([1.0, 0.0]))
    feed(nav, 0, (0.5, 0.0, 0.0))
    assert nav.cycle(10 * MS).status == DRIVING
    feed(nav, 100, (1.4, 0.05, 0.0))  # jumped over the 0.25 m goal circle: 0.4 m past it
    c = nav.cycle(110 * MS)
    assert c.status == REACHED and c.requested.tolist() == [0.0, 0.0]
    feed(nav, 200, (2.0, 0.0, 0.0))
    assert nav.cycle(210 * MS).status == REACHED  # latched until a new goal
    nav.set_goal(np.array([1.0, 0.0]))  # the same goal again keeps the latch
    assert nav.cycle(220 * MS).status == REACHED
    nav.set_goal(np.array([6.0, 0.0]))
    feed(nav, 300, (2.0, 0.0, 0.0))
    assert nav.cycle(310 * MS).status == DRIVING


def test_bad_inputs_never_give_a_bad_command():
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    feed(nav, 0)
    nav.on_odom(50 * MS, np.array([np.nan, 0.0, 0.0]))  # ignored
    nav.on_scan(60 * MS, Scan(np.full(360, np.nan), -math.pi, INC, 0.15, 10.0))
    nav.on_scan(70 * MS, Scan(np.ones(360), -math.pi, -INC, 0.15, 10.0))  # bad header: dropped
    c = nav.cycle(80 * MS)
    assert_safe(c.command)
    assert nav.dropped_scans == 1
    with pytest.raises(ValueError):
        nav.set_goal(np.array([np.inf, 0.0]))


def test_a_scan_is_fused_at_the_pose_of_its_stamp():
    nav = Navigator(SMALL)
    nav.on_odom(0, np.zeros(3))
    nav.on_odom(100 * MS, np.array([2.0, 0.0, math.pi / 2]))
    nav.on_scan(0, scan(wall_at=3.0))  # taken at the first pose, arrives after the second
    nav.cycle(110 * MS)
    cm = nav.map.costmap()
    offset = SMALL.navigator.lidar_offset
    assert cm.point_cost(3.0 + offset + 0.02, 0.0) == 1.0
    assert cm.point_cost(2.0, 3.0 + offset + 0.02) == 0.0


def test_same_inputs_same_commands():
    def run():
        nav = Navigator(SMALL)
        nav.set_goal(np.array([4.0, 2.0]))
        out = []
        for k in range(6):
            feed(nav, 100 * k, (0.2 * k, 0.0, 0.0), wall_at=2.0)
            out.append(nav.cycle(100 * k * MS + 30 * MS).command)
        return np.array(out)

    assert np.array_equal(run(), run())


def test_reconfiguration_takes_effect_at_the_next_cycle():
    nav = Navigator(SMALL)
    nav.set_goal(np.array([8.0, 0.0]))
    feed(nav, 0)
    first = nav.cycle(10 * MS).command[0]
    assert 0.0 < first <= VehicleConfig().max_accel * 0.1 + 1e-12  # from standstill: one period at max_accel
    slow = replace(SMALL, vehicle=VehicleConfig(v_max=0.8))
    nav.reconfigure(slow)
    assert nav.settings.vehicle.v_max == 4.0  # not in the middle of anything
    for k in range(1, 4):
        feed(nav, 100 * k, (0.08 * k, 0.0, 0.0))
        c = nav.cycle(100 * k * MS + 10 * MS)
        assert c.status == DRIVING and 0.0 <= c.command[0] <= 0.8
    nav.reconfigure(with_method(slow, "mppi"))
    feed(nav, 400)
    c = nav.cycle(410 * MS)
    assert nav.controller.name == "mppi" and c.rollouts == SMALL.controller.sample_budget


def test_latency_compensation_plans_from_the_predicted_pose():
    for compensate in (True, False):
        settings = replace(SMALL, navigator=NavigatorConfig(latency_compensation=compensate))
        nav = Navigator(settings)
        nav.set_goal(np.array([8.0, 0.0]))
        feed(nav, 0)
        first = nav.cycle(0)
        feed(nav, 100, (0.2, 0.0, 0.0))
        c = nav.cycle(180 * MS)  # odometry 80 ms old
        v, delta = first.command  # published at 0 ms, so executing since the odometry stamp
        turn = v * math.tan(delta) / settings.vehicle.wheelbase * 0.08 if compensate else 0.0
        travel = v * 0.08 if compensate else 0.0
        assert v > 0.1  # the prediction moves the pose by centimetres: the tolerances below are mm
        # the constant-curvature arc (its chord at half the turn); the Euler steps agree within 1 mm
        assert c.pose[0] == pytest.approx(0.2 + travel * math.cos(turn / 2), abs=1e-3)
        assert c.pose[1] == pytest.approx(travel * math.sin(turn / 2), abs=1e-3)
        assert c.pose[2] == pytest.approx(turn, abs=1e-6)


def test_settings_refuse_a_model_step_longer_than_the_period():
    with pytest.raises(ValueError, match="control period"):
        NavigatorSettings(controller=make_config("uge", dt=0.2))
    with pytest.raises(ValueError, match="needs a"):
        NavigatorSettings(method="mppi")  # with the default UGE config


def test_collision_monitor_brakes_at_emergency_decel_before_a_mapped_obstacle(monkeypatch):
    """At 4 m/s with a wall 1.2 m ahead of the footprint the held command hits it within
    safety_time: the stage brakes at emergency_decel (8 m/s^2: 4.0 -> 3.2 in 0.1 s), steering held."""
    for safety_time, expected in ((0.0, [4.0, 0.1]), (0.3, [3.2, 0.1])):
        settings = replace(SMALL, navigator=NavigatorConfig(safety_time=safety_time, latency_compensation=False))
        nav = Navigator(settings)
        nav.set_goal(np.array([8.0, 0.0]))
        nav.stage.reset(np.array([4.0, 0.1]))  # the truck is already at full speed
        feed(nav, 0, wall_at=1.85)  # footprint front at +0.65 m: 1.2 m of free space
        real_step = nav.controller.step

        def full_speed(state, costmap, goal):
            plan = real_step(state, costmap, goal)
            plan.command = np.array([4.0, 0.1])
            return plan

        monkeypatch.setattr(nav.controller, "step", full_speed)
        c = nav.cycle(10 * MS)
        assert c.status == DRIVING and c.command == pytest.approx(expected)
        assert c.emergency == (safety_time > 0) and nav.safety_stops == (safety_time > 0)
