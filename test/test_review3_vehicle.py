"""Third review, another truck: a LiDAR that sees the vehicle's own body (mounted behind the rear
axle, or with a cab or roll cage in its field of view). ROS-free, through the Navigator."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from navigator_fixtures import MS, SMALL, scan
from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.navigator import DRIVING, NO_SOLUTION, STUCK, Navigator

# The truck's footprint: x in [-0.15, 0.65] from the rear axle, y in [-0.25, 0.25].
BEHIND_AXLE = -0.1  # LiDAR 0.1 m behind the rear axle, facing forward, 360 degrees


def _drive(settings, ranges, cycles: int = 25):
    nav = Navigator(settings)
    nav.set_goal(np.array([6.0, 0.0]))
    statuses = []
    for k in range(cycles):
        t = k * 100 * MS
        nav.on_odom(t, np.zeros(3), "odom")
        nav.on_scan(t, scan(ranges, frame="laser"))
        out = nav.cycle(t + 10 * MS)
        statuses.append((out.status, out.faults))
    return nav, statuses


def _behind_axle(ignore: bool = True):
    return replace(SMALL, navigator=replace(SMALL.navigator, lidar_offset=BEHIND_AXLE),
                   local_map=replace(SMALL.local_map, ignore_footprint_returns=ignore))


def _own_cab() -> np.ndarray:
    r = np.full(360, np.inf)
    r[170:191] = 0.4  # the beams ahead (+-10 deg) end on the cab, 0.3 m ahead of the rear axle
    return r


def test_a_lidar_behind_the_axle_seeing_its_own_cab_still_drives():
    """Before: the cab was mapped under the footprint, every plan collided at t = 0: no_solution,
    then stuck for good (a forward-only truck). Now those returns are ignored, named once."""
    nav, statuses = _drive(_behind_axle(), _own_cab())
    assert all(s == DRIVING for s, _ in statuses[2:]), [s for s, _ in statuses]
    assert not nav.map.occupied.any()  # nothing of the cab in the map
    named = [f for _, faults in statuses for f in faults if "inside the footprint" in f]
    assert len(named) == 1 and "21 of 360 beams" in named[0] and "laser" in named[0], named
    assert nav.fusion.body_returns == 21 * 25
    assert nav.invalid_beams == 21 * 25  # ignored beams: no mark, no clearing


def test_with_the_filter_off_the_cab_is_an_obstacle_under_the_truck():
    """What the parameter turns off: the old behaviour (for a footprint padded beyond the body)."""
    _, statuses = _drive(_behind_axle(ignore=False), _own_cab())
    assert statuses[-1][0] in (NO_SOLUTION, STUCK)


def test_an_obstacle_just_beyond_the_bumper_is_still_mapped():
    """Only returns inside the rectangle are ignored: 5 cm past the front bumper is an obstacle."""
    r = np.full(360, np.inf)
    r[170:191] = 0.8  # x = 0.7, the bumper is at 0.65
    nav, _ = _drive(_behind_axle(), r, cycles=3)
    assert nav.map.occupied.any()
    assert nav.fusion.body_returns == 0


def test_footprint_returns_follow_the_mount_yaw_and_mirroring():
    m = RollingCostmap(LocalMapConfig())  # the default truck
    inc = math.pi / 2
    ranges = np.array([0.1, 0.1, 0.1, 0.1])  # beams at -90, 0, 90, 180 deg in the sensor frame
    left_of_centre = PlanarMount(x=0.25, y=0.2)  # 0.05 m inside the left side
    got = m.footprint_returns(ranges, -math.pi / 2, inc, left_of_centre)
    assert got.tolist() == [True, True, False, True]  # the beam to the left leaves the body (y = 0.3)
    mirrored = PlanarMount(x=0.25, y=0.2, mirrored=True)  # upside down: sensor +90 deg is base -90 deg
    assert m.footprint_returns(ranges, -math.pi / 2, inc, mirrored).tolist() == [False, True, True, True]
    # facing backwards at the front bumper: a beam straight "ahead" of the sensor runs into the body
    rear_facing = PlanarMount(x=0.6, yaw=math.pi)
    assert m.footprint_returns(np.array([0.3, np.inf, np.nan]), 0.0, 0.1, rear_facing).tolist() == [True, False, False]
    front_facing = PlanarMount(x=0.6)
    assert not m.footprint_returns(np.array([0.3]), 0.0, 0.1, front_facing).any()


def test_a_reversing_truck_arrives_slow_enough_to_stop_at_a_goal_behind():
    """goal_approach capped only forward speeds: a truck that may reverse (v_min -2 m/s) backed
    into a goal 4 m behind at -2 m/s and came to rest 0.32 m past it, outside goal_radius 0.25."""
    from uge_mpc_ros.dynamics import BicycleModel

    vehicle = replace(SMALL.vehicle, allow_reverse=True, v_min=-2.0)
    nav = Navigator(replace(SMALL, vehicle=vehicle))
    goal = np.array([-4.0, 0.0])
    nav.set_goal(goal)
    plant, pose, reached = BicycleModel(vehicle, 0.01), np.zeros(3), None
    for k in range(60):
        t = k * 100 * MS
        nav.on_odom(t, pose.copy(), "odom")
        nav.on_scan(t, scan())
        out = nav.cycle(t + MS)
        if out.status == DRIVING:
            d = float(np.hypot(*(out.pose[:2] - goal)))
            assert abs(out.requested[0]) <= math.sqrt(2 * vehicle.max_decel * d) + 1e-9, (k, out.requested, d)
        elif out.status == "reached" and reached is None:
            reached = k
        for _ in range(10):  # the published command, held for the period
            pose = plant.step(pose, out.command)
        if reached is not None and k > reached + 10:
            break
    assert reached is not None and out.command[0] == 0.0
    assert float(np.hypot(*(pose[:2] - goal))) < nav.settings.cost.goal_radius


def test_allow_reverse_with_v_min_zero_keeps_the_recovery_of_recovery_reverse():
    """The vehicle file has recovery_reverse true and v_min 0.0; a team whose truck can reverse
    sets allow_reverse true and leaves v_min. The recovery then asked -max(v_min, -speed) = 0:
    'stuck ... reversing is not allowed (vehicle.allow_reverse and recovery_reverse are false)'
    with both true, and the command stage and the simulated plant clipped any reverse to 0."""
    from uge_mpc_ros.command_stage import CommandStage
    from uge_mpc_ros.recovery import RecoveryConfig, reverse_command, reversing_vehicle
    from uge_mpc_ros.sim.closed_loop import plant_vehicle

    vehicle = replace(SMALL.vehicle, allow_reverse=True)  # v_min stays 0.0: the planner stays forward-only
    assert vehicle.speed_low == 0.0
    assert reverse_command(RecoveryConfig(speed=0.5, reverse=True), vehicle).tolist() == [-0.5, 0.0]
    assert reverse_command(RecoveryConfig(speed=0.5), vehicle).tolist() == [0.0, 0.0]  # no way to reverse
    assert reversing_vehicle(vehicle, 0.5).speed_low == -0.5 and plant_vehicle(vehicle).speed_low < 0.0
    stage = CommandStage(vehicle, 0.1, 0.05, reverse_speed=0.5)
    assert stage.shape(np.array([-0.5, 0.0]), recovering=True).command[0] < 0.0
    # a vehicle that reverses in its plans (v_min < 0) is still bounded by v_min
    may = replace(vehicle, v_min=-0.2)
    assert reverse_command(RecoveryConfig(speed=0.5, reverse=True), may).tolist() == [-0.2, 0.0]
    assert reversing_vehicle(may, 0.5) is may


def test_a_truck_with_allow_reverse_and_v_min_zero_backs_out_of_no_solution(monkeypatch):
    from uge_mpc_ros.navigator import RECOVERING

    vehicle = replace(SMALL.vehicle, allow_reverse=True)
    settings = replace(SMALL, vehicle=vehicle, navigator=replace(SMALL.navigator, recovery_reverse=True))
    nav = Navigator(settings)
    nav.set_goal(np.array([6.0, 0.0]))
    monkeypatch.setattr(nav, "_no_solution", lambda plan, costmap: "no solution: test")
    outs = []
    for k in range(25):
        t = k * 100 * MS
        nav.on_odom(t, np.zeros(3), "odom")
        nav.on_scan(t, scan())
        outs.append(nav.cycle(t + 10 * MS))
    recovering = [o for o in outs if o.status == RECOVERING]
    assert recovering, [o.status for o in outs]
    assert all(o.requested[0] == -settings.navigator.recovery_speed for o in recovering)
    assert min(o.command[0] for o in recovering) < 0.0  # published backwards, not clipped to 0
