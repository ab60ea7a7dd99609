"""The command stage: rate limits relative to the last published command on every path, ordinary
stops at max_decel on the arc driven, emergency braking (monitor, e-stop) at emergency_decel only,
and a monitor that accounts for the braking distance."""

import math

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig

VEHICLE = VehicleConfig()  # 3 m/s^2 up, 4 m/s^2 down, 3 rad/s, 8 m/s^2 emergency
PERIOD, DT = 0.1, 0.05
FRONT = VEHICLE.footprint_offset + VEHICLE.length / 2  # footprint front ahead of the rear axle


def wall_map(x_wall: float) -> Costmap:
    """Free space with a wall at x >= x_wall (the robot at the origin faces +x)."""
    res = 0.05
    xs = -2.0 + res * (np.arange(240) + 0.5)
    occupied = np.tile(xs >= x_wall, (80, 1))
    return Costmap(occupied, res, (-2.0, -2.0), CircleFootprint.covering(VEHICLE), outside_cost=0.0)


def stage(safety_time: float = 0.0, previous=(0.0, 0.0), vehicle: VehicleConfig = VEHICLE) -> CommandStage:
    s = CommandStage(vehicle, PERIOD, DT, safety_time)
    s.reset(np.array(previous, float))
    return s


def test_speed_and_steering_change_at_most_the_limits_per_period():
    s = stage()
    out = s.shape(np.array([4.0, 0.5]))
    assert out.command.tolist() == pytest.approx([0.3, 0.3]) and not out.emergency
    assert out.acceleration == VEHICLE.max_accel and out.steering_rate == VEHICLE.max_steer_rate
    s = stage(previous=(4.0, -0.5))
    out = s.shape(np.array([1.0, 0.5]))
    assert out.command.tolist() == pytest.approx([3.6, -0.2])  # 4 m/s^2 x 0.1 s, 3 rad/s x 0.1 s
    assert out.acceleration == VEHICLE.max_decel


def test_an_ordinary_stop_brakes_at_max_decel_holding_the_steering_until_standstill():
    s = stage(previous=(2.0, 0.3))
    speeds = []
    for _ in range(8):
        out = s.shape(np.zeros(2), stop=True)
        assert out.command[1] == 0.3 and not out.emergency
        speeds.append(out.command[0])
    np.testing.assert_allclose(speeds, [1.6, 1.2, 0.8, 0.4, 0.0, 0.0, 0.0, 0.0], atol=1e-12)


def test_a_non_finite_request_becomes_an_ordinary_stop():
    s = stage(previous=(2.0, 0.1))
    out = s.shape(np.array([math.nan, 0.0]))
    assert out.command.tolist() == pytest.approx([1.6, 0.1]) and "non-finite" in out.reason


def test_the_e_stop_brakes_at_emergency_decel():
    s = stage(previous=(4.0, 0.2))
    out = s.shape(np.array([4.0, 0.0]), e_stop=True)
    assert out.emergency and out.command.tolist() == pytest.approx([3.2, 0.2])
    assert out.acceleration == VEHICLE.emergency_decel


def test_the_monitor_counts_the_braking_distance_not_only_the_reaction():
    """At 4 m/s: 0.3 s of reaction covers 1.2 m and braking at max_decel (4 m/s^2) another 2.0 m.
    A wall 1.6 m ahead of the footprint is clear of the reaction alone, but not of the stop; one
    2.6 m ahead is clear of a stop at emergency_decel (1.0 m of braking) but not of the braking the
    truck is known to reach (issue 11: the monitor counts on max_decel); 3.6 m is clear."""
    for gap, expect_emergency in ((1.6, True), (2.6, True), (3.6, False)):
        s = stage(safety_time=0.3, previous=(4.0, 0.0))
        out = s.shape(np.array([4.0, 0.0]), np.zeros(3), wall_map(FRONT + gap))
        assert out.emergency == expect_emergency, gap
        assert out.command[0] == pytest.approx(3.2 if expect_emergency else 4.0)
    off = stage(safety_time=0.0, previous=(4.0, 0.0))
    assert not off.shape(np.array([4.0, 0.0]), np.zeros(3), wall_map(FRONT + 0.5)).emergency


def test_only_the_monitor_and_the_e_stop_use_emergency_decel():
    """Every path but those two keeps the speed change within max_decel x period."""
    s = stage(safety_time=0.3, previous=(4.0, 0.0))
    free = wall_map(50.0)
    for request, stop in ((np.zeros(2), True), (np.array([0.0, 0.0]), False), (np.array([math.inf, 0.0]), False)):
        before = s.previous[0]
        out = s.shape(request, np.zeros(3), free, stop=stop)
        assert not out.emergency and before - out.command[0] <= VEHICLE.max_decel * PERIOD + 1e-12


def test_the_ideal_actuator_publishes_the_request_within_range():
    s = stage(vehicle=VehicleConfig(actuator_limits=False))
    assert s.shape(np.array([9.0, 0.1])).command.tolist() == pytest.approx([4.0, 0.1])


def test_command_figures_from_hand_computed_changes():
    from uge_mpc_ros.command_stage import command_figures

    figures = command_figures(np.array([[0.3, 0.1], [0.6, 0.0], [0.2, 0.0]]), 0.1)
    # from standstill: +0.3, +0.3, -0.4 m/s; steering +0.1, -0.1, 0 rad per 0.1 s
    assert figures == pytest.approx({"peak_accel": 3.0, "peak_decel": 4.0, "peak_steer_rate": 1.0,
                                     "mean_steer_change_deg": math.degrees(0.05)}, abs=1e-3)


def test_a_stop_ends_at_exactly_zero():
    """1.2 - 3 x 0.4 leaves a 1e-16 residue in floating point; the published speed must be 0.0."""
    s = stage(previous=(1.2, 0.1))
    speeds = [s.shape(np.zeros(2), stop=True).command[0] for _ in range(3)]
    assert speeds[-1] == 0.0, speeds


def test_a_limit_lowered_live_is_a_ramp_at_the_rate_limits_not_a_step():
    """v_max 4 -> 1 and max_steer 0.52 -> 0.1 while the truck drives at 4 m/s on full lock (the
    node rebuilds the stage with the new vehicle, reset to the command in force): the speed comes
    down 0.4 m/s a period (max_decel 4) and the steering 0.3 rad (max_steer_rate 3), never
    further out than before, and settles on the new limits; the drive is told max_decel.
    Clipping the command in force into the new range first gave [1.0, 0.1] at once (30 m/s^2)."""
    lowered = VehicleConfig(v_max=1.0, max_steer=0.1)
    s = stage(previous=(4.0, 0.52), vehicle=lowered)
    first = s.shape(np.array([1.0, 0.1]))
    np.testing.assert_allclose(first.command, [3.6, 0.22], atol=1e-12)
    assert first.acceleration == pytest.approx(VEHICLE.max_decel) and not first.emergency
    speeds, steering = [first.command[0]], [first.command[1]]
    for _ in range(10):
        c = s.shape(np.array([1.0, 0.1])).command
        speeds.append(c[0])
        steering.append(c[1])
    np.testing.assert_allclose(speeds[:8], [3.6, 3.2, 2.8, 2.4, 2.0, 1.6, 1.2, 1.0], atol=1e-9)
    np.testing.assert_allclose(steering[:3], [0.22, 0.1, 0.1], atol=1e-9)
    assert speeds[-1] == pytest.approx(1.0) and steering[-1] == pytest.approx(0.1)
    # an e-stop meanwhile brakes from the speed in force at emergency_decel, not from the new v_max
    s = stage(previous=(4.0, 0.0), vehicle=lowered)
    np.testing.assert_allclose(s.shape(np.array([1.0, 0.0]), e_stop=True).command, [3.2, 0.0], atol=1e-12)
