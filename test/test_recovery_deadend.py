"""Issue 11 / issue 9 dead end: a truck stopped by the collision monitor facing an obstacle stays.

The demo's seed 13 (docs/results/demo_runs/s5_monitor_fix.md): the monitor stopped the truck
0.12 m from the outer side of mpc_1's left arm, facing it; the planner is forward-only
(vehicle.allow_reverse false in the vehicle file) and recovery needed allow_reverse, so it stood
there (no_solution / stuck) to the time limit. Further out (0.25-1.0 m, facing the arm) the plan
was a standstill: status "driving" at zero speed forever, which no recovery trigger covered.

The fix (recovery.py, command_stage.py, navigator.py): ``recovery_reverse`` lets the recovery of a
forward-only planner back up (checked on the local map with the footprint, rate limited, the
monitor rolling the reverse out backwards), and ``recovery_on_hold`` also triggers it when the
truck has stood still while driving to the goal and its plan cannot move it.
"""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.commands.tune import flatten
from uge_mpc_ros.controllers import MppiConfig, make_config
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import (DRIVING, RECOVERING, STUCK, Navigator, NavigatorConfig, NavigatorSettings,
                                   Scan)
from uge_mpc_ros.recovery import Recovery, RecoveryConfig, leaves_contact, reverse_command
from uge_mpc_ros.ros.params import settings_from_values
from uge_mpc_ros.sim.closed_loop import SimConfig, plant_vehicle, simulate
from uge_mpc_ros.world import World, resolve_world_path

from constant_controller import ConstantCommand

ROOT = Path(__file__).resolve().parents[1]
VEHICLE = VehicleConfig()  # forward-only: allow_reverse false, as in the vehicle file
MS, NS = 1_000_000, 1_000_000_000
FACE = np.array([7.0, 12.657])  # a point on the outer face of mpc_1's left arm (x - y = -5.657)
OUT = np.array([-1.0, 1.0]) / math.sqrt(2.0)  # the face's outward normal


def costmap_with(occupied_x) -> Costmap:
    """Cells occupied where ``occupied_x(x)`` (the truck at the origin faces +x)."""
    res = 0.05
    xs = -4.0 + res * (np.arange(160) + 0.5)
    return Costmap(np.tile(occupied_x(xs), (80, 1)), res, (-4.0, -2.0), CircleFootprint.covering(VEHICLE),
                   outside_cost=0.0)


# -- pieces ---------------------------------------------------------------------------------------
def test_the_reverse_command_of_a_forward_only_truck_needs_recovery_reverse():
    assert reverse_command(RecoveryConfig(speed=0.5), VEHICLE).tolist() == [0.0, 0.0]
    assert reverse_command(RecoveryConfig(speed=0.5, reverse=True), VEHICLE).tolist() == [-0.5, 0.0]
    may = VehicleConfig(allow_reverse=True, v_min=-0.2)  # a vehicle that may reverse: v_min bounds it
    assert reverse_command(RecoveryConfig(speed=0.5, reverse=True), may).tolist() == [-0.2, 0.0]
    with pytest.raises(ValueError, match="recovery_reverse"):
        RecoveryConfig(reverse="yes")


@pytest.mark.parametrize("wall_behind, kind", [(-0.6, "stuck"), (-2.5, "reverse")])
def test_the_way_back_of_a_forward_only_truck_is_checked_with_the_footprint(wall_behind, kind):
    """1 s at 0.5 m/s backs the rear of the footprint (0.15 m behind the axle) to -0.65 m: a wall
    at -0.6 m blocks it, one at -2.5 m does not. Rolled out with the vehicle's own range the
    reverse command would be clipped to a standstill and every way back would look free."""
    config = RecoveryConfig(after_s=0.2, reverse_s=1.0, speed=0.5, reverse=True)
    costmap = costmap_with(lambda x: x <= wall_behind)
    recovery = Recovery()
    assert recovery.no_solution(0, config, VEHICLE, 0.05, np.zeros(3), costmap).kind == "wait"
    action = recovery.no_solution(NS // 5, config, VEHICLE, 0.05, np.zeros(3), costmap)
    assert action.kind == kind, action.note
    assert action.command[0] == (-0.5 if kind == "reverse" else 0.0)


def test_leaving_a_contact_is_allowed_entering_one_is_not():
    assert leaves_contact(np.array([True, True, False, False]))
    assert not leaves_contact(np.array([False, True, False]))
    assert not leaves_contact(np.array([True, False, True]))
    assert not leaves_contact(np.array([False, False, True]))
    assert leaves_contact(np.zeros(4, bool))
    assert not leaves_contact(np.ones(3, bool)) and leaves_contact(np.ones(3, bool), end_free=False)


def test_the_stage_publishes_a_recovery_reverse_within_the_rate_limits_and_nothing_else_reverses():
    stage = CommandStage(VEHICLE, 0.1, 0.05, safety_time=0.3, reverse_speed=0.5)
    free = costmap_with(lambda x: x > 100.0)
    # Not recovering: a negative request of a forward-only vehicle is clipped to a standstill.
    assert stage.shape(np.array([-0.5, 0.0]), np.zeros(3), free).command.tolist() == [0.0, 0.0]
    first = stage.shape(np.array([-0.5, 0.0]), np.zeros(3), free, recovering=True)
    assert first.command[0] == pytest.approx(-0.3) and not first.emergency  # 3 m/s^2 x 0.1 s from rest
    assert stage.shape(np.array([-0.5, 0.0]), np.zeros(3), free, recovering=True).command[0] == pytest.approx(-0.5)
    # The recovery over: a planner's command brakes the reverse out at max_decel (0.4 m/s per period).
    assert stage.shape(np.array([1.0, 0.0]), np.zeros(3), free).command[0] == pytest.approx(-0.1)
    assert 0.0 < stage.shape(np.array([1.0, 0.0]), np.zeros(3), free).command[0] <= 0.3  # through zero, limited
    # Without reverse_speed the stage never reverses, recovering or not.
    plain = CommandStage(VEHICLE, 0.1, 0.05, safety_time=0.3)
    assert plain.shape(np.array([-0.5, 0.0]), np.zeros(3), free, recovering=True).command.tolist() == [0.0, 0.0]


def test_the_monitor_checks_a_recovery_reverse_backwards():
    """A wall 0.35 m behind the rear axle: reversing at 0.3 m/s for the 0.3 s reaction and braking
    (0.1 m) puts the rear covering circle (reaching 0.30 m behind the axle) into it, so the monitor
    brakes. A truck touching a wall in front may back out of that contact (the 0.1 m stopping path does
    not leave it: the monitor accepts that it never enters one)."""
    stage = CommandStage(VEHICLE, 0.1, 0.05, safety_time=0.3, reverse_speed=0.3)
    stage.reset(np.array([-0.3, 0.0]))
    behind = stage.shape(np.array([-0.3, 0.0]), np.zeros(3), costmap_with(lambda x: x <= -0.35), recovering=True)
    assert behind.emergency and behind.command[0] > -0.3
    stage = CommandStage(VEHICLE, 0.1, 0.05, safety_time=0.3, reverse_speed=0.3)
    touching = costmap_with(lambda x: x >= 0.62)  # the front circle (0.517 m ahead, r 0.283) is in it
    assert touching.collides(np.zeros((1, 3)))[0]
    out = stage.shape(np.array([-0.3, 0.0]), np.zeros(3), touching, recovering=True)
    assert not out.emergency and out.command[0] == pytest.approx(-0.3)


# -- the hold trigger in the navigator -------------------------------------------------------------
class Scripted(ConstantCommand):
    """Always the same command and no cost: the navigator's decisions alone are under test."""

    name = "scripted"
    command = (0.0, 0.0)


def wall_scan(distance: float | None) -> Scan:
    """A flat wall ``distance`` m ahead of the LiDAR, across +-60 deg (None: nothing)."""
    angles = -math.pi + (2 * math.pi / 360) * np.arange(360)
    ranges = np.full(360, np.inf)
    if distance is not None:
        ahead = np.abs(angles) < math.radians(60)
        ranges[ahead] = distance / np.cos(angles[ahead])
    return Scan(ranges, -math.pi, 2 * math.pi / 360, 0.15, 10.0)


def held_navigator(command, wall: float | None, **navigator) -> tuple[Navigator, list]:
    """The truck at the origin (odometry never moves), goal 5 m ahead, a scripted plan: 5.5 s of cycles."""
    settings = NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=8, horizon=10),
                                 vehicle=VEHICLE, navigator=NavigatorConfig(safety_time=0.3, **navigator))
    nav = Navigator(settings)
    scripted = Scripted(MppiConfig(horizon=10, sample_budget=1), VEHICLE)
    scripted.command = command
    nav.controller = scripted
    nav.set_goal(np.array([5.0, 0.0]))
    cycles = []
    for t in range(100, 5600, 100):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, wall_scan(wall))
        cycles.append(nav.cycle((t + 10) * MS))
    return nav, cycles


def test_a_truck_held_by_the_monitor_backs_up_after_recovery_after_and_says_why():
    """The plan asks 2 m/s at a wall 0.6 m ahead of the LiDAR: the monitor refuses every cycle
    (the truck stands still, status driving). After recovery_after (1 s) of that the recovery
    backs up; the plan stays "feasible" to the planner, which does not end this escape: it runs
    its whole recovery_time (1 s = 10 cycles)."""
    nav, cycles = held_navigator((2.0, 0.0), 0.6, recovery_reverse=True)
    statuses = [c.status for c in cycles]
    first = statuses.index(RECOVERING)
    assert set(statuses[:first]) == {DRIVING} and all(c.command[0] == 0.0 for c in cycles[:first])
    assert 10 <= first <= 12  # 1 s after the truck first stood still
    assert statuses[first:first + 10] == [RECOVERING] * 10
    assert all(c.command[0] < 0.0 for c in cycles[first + 1:first + 10])
    started = " ".join(cycles[first].faults)
    assert "recovery 1/2" in started and "held by the collision monitor" in started
    assert nav.recoveries == {"no_solution": 0, "hold": 2}  # and the second after the next second
    assert statuses[-1] == STUCK and "after 2 recoveries" in " ".join(cycles[-1].faults)


def test_a_standstill_plan_is_a_hold_too_and_diagnostics_say_so():
    nav, cycles = held_navigator((0.0, 0.0), None, recovery_reverse=True)
    start = next(c for c in cycles if c.status == RECOVERING)
    assert "standing still: the plan does not move" in " ".join(start.faults)


def test_without_any_way_to_reverse_a_hold_changes_nothing():
    """The core defaults (the paper's tables): recovery_reverse off, a forward-only vehicle."""
    nav, cycles = held_navigator((2.0, 0.0), 0.6)
    assert {c.status for c in cycles} == {DRIVING} and all(c.command[0] == 0.0 for c in cycles)
    assert nav.recoveries == {"no_solution": 0, "hold": 0}
    nav, cycles = held_navigator((2.0, 0.0), 0.6, recovery_reverse=True, recovery_on_hold=False)
    assert {c.status for c in cycles} == {DRIVING}


def test_a_plan_the_monitor_lets_through_is_no_hold():
    nav, cycles = held_navigator((1.0, 0.0), None, recovery_reverse=True)
    assert {c.status for c in cycles} == {DRIVING} and cycles[-1].command[0] == pytest.approx(1.0)


# -- closed loop: the dead end of seed 13 ----------------------------------------------------------
def vehicle_file_settings(**overrides) -> NavigatorSettings:
    """config/uge_mpc.yaml as the node loads it, for the ROS-free simulator (no latency there)."""
    values = flatten(yaml.safe_load((ROOT / "config/uge_mpc.yaml").read_text())["/**"]["ros__parameters"])
    settings = settings_from_values({**values, **overrides})
    return replace(settings, navigator=replace(settings.navigator, latency_compensation=False))


def facing_the_arm(world: World, clearance: float, heading_deg: float) -> np.ndarray:
    """A pose facing the outer side of the left arm with the footprint ``clearance`` m from it."""
    for d in np.arange(0.3, 3.0, 0.005):
        pose = np.array([*(FACE + OUT * d), math.radians(heading_deg)])
        if float(world.clearance(pose[None], VEHICLE)[0]) >= clearance:
            return pose
    raise AssertionError("no such pose")


@pytest.mark.parametrize("clearance, heading_deg", [(0.12, -45.0), (0.5, -45.0)])
def test_the_truck_stopped_facing_the_arm_leaves_the_dead_end_and_arrives(clearance, heading_deg):
    """The vehicle file's settings (UGE-MPC at 512, forward-only planner, monitor 0.3 s), the
    truck standing 0.12 m (seed 13's true clearance: no_solution) or 0.5 m (a standstill plan)
    from the arm, facing it head on. Before the fix it stood there to the time limit (stuck /
    driving at zero); now it backs up and arrives, without touching anything."""
    world = World.load(resolve_world_path("mpc_1"))
    start = facing_the_arm(world, clearance, heading_deg)
    nav = Navigator(vehicle_file_settings())
    result = simulate(world, nav, config=SimConfig(time_limit=30.0, safety_time=0.3), seed=13, start=start)
    assert result.reason == "goal", (result.reason, result.statuses[-5:], result.states[-1])
    assert RECOVERING in result.statuses and sum(nav.recoveries.values()) >= 1
    assert result.commands[:, 0].min() >= -0.5  # no faster back than recovery_speed


def test_the_same_dead_end_without_recovery_reverse_stays_as_before():
    """The ablation: the same start with recovery_reverse off stands still to the time limit."""
    world = World.load(resolve_world_path("mpc_1"))
    start = facing_the_arm(world, 0.12, -45.0)
    result = simulate(world, Navigator(vehicle_file_settings(recovery_reverse=False)),
                      config=SimConfig(time_limit=6.0, safety_time=0.3), seed=13, start=start)
    assert result.reason == "time_limit" and np.abs(result.states[-1, :2] - start[:2]).max() < 0.05
    assert STUCK in result.statuses and RECOVERING not in result.statuses


def test_a_truck_boxed_in_front_and_behind_reports_stuck_and_touches_nothing():
    """A wall 0.12 m in front and one 0.2 m behind the footprint: no way back either. The
    recovery must not reverse into the wall behind; the truck is reported stuck honestly."""
    world = World.from_dict({
        "name": "boxed", "bounds": [0.0, 0.0, 10.0, 10.0], "start": [3.0, 5.0, 0.0], "goals": [[8.0, 5.0]],
        "goal_radius": 0.25, "obstacles": {"circles": [], "polygons": [
            [[3.77, 3.0], [4.27, 3.0], [4.27, 7.0], [3.77, 7.0]],  # front: footprint ends at 3.65
            [[2.15, 3.0], [2.65, 3.0], [2.65, 7.0], [2.15, 7.0]]]}})  # behind: footprint starts at 2.85
    result = simulate(world, Navigator(vehicle_file_settings()), config=SimConfig(time_limit=8.0, safety_time=0.3),
                      seed=0)
    assert result.reason == "time_limit"  # not a collision
    assert result.statuses[-1] == STUCK
    assert np.abs(result.states[:, 0] - 3.0).max() < 0.2


def test_the_simulated_plant_can_reverse_and_forward_commands_are_unchanged():
    wide = plant_vehicle(VEHICLE)
    assert wide.speed_low == -VEHICLE.v_max and replace(wide, allow_reverse=False, v_min=0.0) == VEHICLE
    assert plant_vehicle(VehicleConfig(allow_reverse=True, v_min=-1.0)).v_min == -1.0


# -- the simulator's demo timing (tools/demo_runs.py --ros-free) ----------------------------------
def test_the_simulator_holds_the_previous_command_for_the_demo_latency():
    """Cycle 50 ms after the scan, command 30 ms after the cycle: in the first period the plant
    follows the previous command (standstill) for 80 ms, so it has not moved after the first
    model step (0.05 s) and trails the loop without latency after the period."""
    world = World.from_dict({"name": "open", "bounds": [0.0, 0.0, 20.0, 20.0], "start": [2.0, 10.0, 0.0],
                             "goals": [[18.0, 10.0]], "goal_radius": 0.25,
                             "obstacles": {"circles": [], "polygons": []}})
    runs = {}
    for delays in ((0.0, 0.0), (0.05, 0.03)):
        scripted = Scripted(MppiConfig(horizon=10, sample_budget=1), VEHICLE)
        scripted.command = (1.0, 0.0)
        config = SimConfig(time_limit=1.0, cycle_delay=delays[0], command_delay=delays[1])
        runs[delays] = simulate(world, scripted, config=config, seed=0)
    ideal, late = runs[(0.0, 0.0)].states, runs[(0.05, 0.03)].states
    assert ideal[1, 0] > 2.0 and late[1, 0] == 2.0
    assert 2.0 < late[2, 0] < ideal[2, 0]
    assert late[-1, 0] < ideal[-1, 0]
    for bad in ((-0.01, 0.0), (0.06, 0.05), (math.nan, 0.0)):
        with pytest.raises(ValueError, match="shorter than the control period"):
            SimConfig(cycle_delay=bad[0], command_delay=bad[1])


def test_the_fake_lidar_nodes_plant_follows_a_recovery_reverse():
    """The DDS demo's simulator (fake_lidar_node) builds its plant and command clip from setup():
    a reverse command of the controller's recovery must move the plant backwards there too."""
    from uge_mpc_ros.plant import ActuatorPlant
    from uge_mpc_ros.sim.fake_lidar_config import setup

    sim = setup({})
    assert sim.model.clip(np.array([-0.5, 0.0]))[0] == -0.5
    plant = ActuatorPlant(sim.vehicle, 0.05, sim.plant, np.zeros(3))
    for _ in range(20):
        plant.step(np.array([-0.5, 0.0]))
    assert plant.state[0] < -0.3


def test_a_new_goal_restarts_the_hold_clock():
    """0.8 s held, then a new goal: the recovery waits a full recovery_after from the new goal."""
    settings = NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=8, horizon=10),
                                 vehicle=VEHICLE, navigator=NavigatorConfig(safety_time=0.3, recovery_reverse=True))
    nav = Navigator(settings)
    scripted = Scripted(MppiConfig(horizon=10, sample_budget=1), VEHICLE)
    nav.controller = scripted
    nav.set_goal(np.array([5.0, 0.0]))
    statuses = []
    for t in range(100, 2500, 100):
        if t == 900:
            nav.set_goal(np.array([5.0, 2.0]))
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, wall_scan(None))
        statuses.append((t, nav.cycle((t + 10) * MS).status))
    first = next(t for t, status in statuses if status == RECOVERING)
    assert first >= 1900, statuses


def test_creeping_below_the_hold_speed_is_a_hold():
    """Measured in mpc_1: backed up from the arm, the truck crept back toward it at 0.04 m/s for
    15 s, never quite standing still. A plan asking 0.1 m/s is a hold; one asking 0.3 m/s is not."""
    nav, cycles = held_navigator((0.1, 0.0), None, recovery_reverse=True)
    start = next(c for c in cycles if c.status == RECOVERING)
    assert "the plan does not move the truck" in " ".join(start.faults)
    assert any(c.command[0] == pytest.approx(0.1) for c in cycles)  # it was creeping, not stopped
    nav, cycles = held_navigator((0.3, 0.0), None, recovery_reverse=True)
    assert {c.status for c in cycles} == {DRIVING}


def test_recovery_reverse_is_settable_live():
    """Held with recovery_reverse off (no escape), then switched on through reconfigure (as a
    ROS parameter change is): the next cycle backs up, and the stage publishes the reverse."""
    settings = NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=8, horizon=10),
                                 vehicle=VEHICLE, navigator=NavigatorConfig(safety_time=0.3))
    nav = Navigator(settings)
    nav.controller = Scripted(MppiConfig(horizon=10, sample_budget=1), VEHICLE)
    nav.set_goal(np.array([5.0, 0.0]))
    cycles = []
    for t in range(100, 3000, 100):
        if t == 1500:
            nav.reconfigure(replace(settings, navigator=replace(settings.navigator, recovery_reverse=True)))
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, wall_scan(None))
        cycles.append(nav.cycle((t + 10) * MS))
    assert {c.status for c in cycles[:14]} == {DRIVING}
    assert cycles[14].status == RECOVERING and cycles[15].command[0] < 0.0
