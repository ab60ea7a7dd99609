"""Issue 11, the demo collision: the collision monitor must stop the truck's plant (actuator lag,
braking no harder than max_decel) inside the path it checked, also with the DDS timing of the
demo (scans and odometry stamped before the cycle, the command arriving after it).

Until the fix the monitor predicted the stop at emergency_decel (8 m/s^2) while the plant brakes
at max_decel (4 m/s^2) behind a 0.2 s lag: from 4 m/s it stopped 0.31 m beyond the checked path,
and a truck driven blindly at the cup's arm tip of mpc_1 hit it after the monitor had fired 6 to
10 times (as the demo's seed 0 did after 6).
"""

import math

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.controllers import MppiConfig, make_config
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.geometry import segment_point_distance
from uge_mpc_ros.lidar import LidarConfig, simulate_scan
from uge_mpc_ros.navigator import Navigator, NavigatorConfig, NavigatorSettings, Scan
from uge_mpc_ros.plant import ActuatorPlant, PlantConfig
from uge_mpc_ros.world import World, resolve_world_path

from constant_controller import ConstantCommand

VEHICLE = VehicleConfig()  # 4 m/s, max_decel 4 m/s^2, emergency_decel 8 m/s^2
PERIOD, DT, SAFETY = 0.1, 0.05, 0.3  # the vehicle params file's rate, model step and safety_time
MS = 1_000_000
ARM_TIP = np.array([11.03, 5.73])  # middle of the end face of the cup's right arm in mpc_1


def wall_ahead(x_wall: float) -> Costmap:
    """A mapped wall at x >= x_wall across the truck's way (the truck faces +x from the origin)."""
    res = 0.05
    xs = -2.0 + res * (np.arange(400) + 0.5)
    return Costmap(np.tile(xs >= x_wall, (80, 1)), res, (-2.0, -2.0), CircleFootprint.covering(VEHICLE),
                   outside_cost=0.0)


@pytest.mark.parametrize("delay", [0.0, 0.05])
@pytest.mark.parametrize("speed", [1.0, 2.0, 3.0, 4.0])
def test_the_truck_stops_inside_the_stopping_path_the_monitor_approved(speed, delay):
    """The command approved at one cycle is held for a period (published ``delay`` late); from the
    next cycle on the monitor brakes. The truck plant must come to rest before the end of the
    stopping path that approval checked. Fails with the prediction at emergency_decel (at 4 m/s
    the truck ends 0.31 m beyond it without any delay, 0.54 m with 50 ms; with the fix it ends
    0.69 m and 0.46 m short of it, at 1 m/s 0.12 m and 0.06 m short)."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    stage.reset(np.array([speed, 0.0]))
    command = np.array([speed, 0.0])
    approved_end = stage.stopping_path(np.zeros(3), command)[-1, 0]
    plant = ActuatorPlant(VEHICLE, DT, PlantConfig(), np.zeros(3))
    plant.actual = command.copy()  # cruising at the approved speed
    blocked = wall_ahead(0.5)  # from here on every stopping path collides: the monitor brakes
    in_effect = command
    for _ in range(40):
        if delay:
            plant.step(in_effect, delay)
        for _ in range(2):
            plant.step(command, (PERIOD - delay) / 2)
        in_effect = command
        shaped = stage.shape(np.array([speed, 0.0]), plant.state.copy(), blocked)
        assert shaped.emergency
        command = shaped.command
    assert plant.actual[0] == 0.0
    assert plant.state[0] <= approved_end, (plant.state[0], approved_end)


class Blind(ConstantCommand):
    """Always the same command, blind to the map: only the monitor stands between it and a wall."""

    name = "blind"
    command = (4.0, 0.0)


def drive_like_the_demo(world: World, start, command, phase_ms: int, delay_ms: int, seconds: float = 6.0):
    """The demo's timing without DDS: every 100 ms the simulator publishes odometry and a scan of
    the plant; the navigator cycles ``phase_ms`` later; its command reaches the plant ``delay_ms``
    after the cycle (compute + transport). Returns (outcome, emergency cycles, min clearance)."""
    settings = NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=8, horizon=10),
                                 vehicle=VEHICLE, navigator=NavigatorConfig(safety_time=SAFETY))
    nav = Navigator(settings)
    blind = Blind(MppiConfig(horizon=10, sample_budget=1), VEHICLE)
    blind.command = command
    nav.controller = blind
    goal = np.asarray(world.goals[0], float)
    nav.set_goal(goal)
    lidar = LidarConfig()
    rng = np.random.default_rng(0)
    plant = ActuatorPlant(VEHICLE, DT, PlantConfig(), np.asarray(start, float))
    applied, queued = np.zeros(2), []  # the command the plant follows; (arrival ns, command)
    clock, fired, clearance = 0, 0, math.inf

    def advance(until: int) -> str | None:
        nonlocal clock, clearance
        span = (until - clock) * 1e-9
        clock = until
        steps = math.ceil(span / DT - 1e-9)
        for _ in range(steps):
            before = plant.state.copy()
            plant.step(applied, span / steps)
            clearance = min(clearance, float(world.clearance(plant.state[None], VEHICLE)[0]))
            if world.footprint_collides(plant.state, VEHICLE):
                return "collision"
            if segment_point_distance(before[:2], plant.state[:2], goal) <= world.goal_radius:
                return "goal"
        return None

    def deliver(until: int) -> str | None:
        nonlocal applied
        while queued and queued[0][0] <= until:
            arrival, cmd = queued.pop(0)
            if (end := advance(arrival)) is not None:
                return end
            applied = cmd
        return advance(until)

    for tick in range(0, int(seconds * 1e9), 100 * MS):
        if (end := deliver(tick)) is not None:
            return end, fired, clearance
        nav.on_odom(tick, plant.state.copy(), "odom")
        nav.on_scan(tick, Scan(simulate_scan(world, plant.state, lidar, rng), lidar.angle_min,
                               lidar.angle_increment, lidar.range_min, lidar.range_max, mount=lidar.mount))
        cycle_ns = tick + phase_ms * MS
        if (end := deliver(cycle_ns)) is not None:
            return end, fired, clearance
        cycle = nav.cycle(cycle_ns)
        fired += cycle.emergency
        queued.append((cycle_ns + delay_ms * MS, cycle.command.copy()))
    return "stopped" if plant.actual[0] == 0.0 else "driving", fired, clearance


@pytest.mark.parametrize("speed, heading_deg, steer, phase_ms, delay_ms", [
    (4.0, 45, 0.0, 50, 40),  # head on at the arm's end face, the demo's timing
    (4.0, 15, 0.15, 0, 0),  # on an arc, the ROS-free simulator's timing
    (3.0, 0, 0.0, 90, 60),  # a late cycle and a slow delivery
])
def test_a_truck_driven_blindly_at_the_arm_tip_is_stopped_by_the_monitor(speed, heading_deg, steer, phase_ms,
                                                                          delay_ms):
    """mpc_1, the cup's right arm: the truck starts 5 m from the tip, facing it, and the controller
    asks for full speed whatever the map says. The monitor must stop it short of the tip (each of
    these cases hit it before the fix)."""
    world = World.load(resolve_world_path("mpc_1"))
    heading = math.radians(heading_deg)
    start = np.array([*(ARM_TIP - 5.0 * np.array([math.cos(heading), math.sin(heading)])), heading])
    assert float(world.clearance(start[None], VEHICLE)[0]) > 0.3  # a free start
    outcome, fired, clearance = drive_like_the_demo(world, start, (speed, steer), phase_ms, delay_ms)
    assert outcome == "stopped", (outcome, fired)
    assert fired > 0 and clearance > 0.0


def approach_to_the_arm_tip(world: World, heading: float) -> tuple[np.ndarray, np.ndarray]:
    """Free poses (N, 3) 2 cm apart toward the arm tip at ``heading``, from as far as 8 m (or the
    world's border) to the last before contact, and the first pose whose exact footprint touches it."""
    direction = np.array([math.cos(heading), math.sin(heading)])
    distances = np.arange(0.0, 8.0, 0.02)  # from the tip outwards
    poses = np.array([[*(ARM_TIP - d * direction), heading] for d in distances])
    hits = world.footprint_collides(poses, VEHICLE)
    near = int(np.argmin(hits))  # the first free pose from the tip
    far = near + int(np.argmax(np.append(hits[near:], True)))  # the first touching something else
    return poses[near:far][::-1], poses[near - 1]


@pytest.mark.parametrize("heading_deg", [15, 45, 75])
def test_the_arm_tip_is_in_the_local_map_from_the_first_scan_and_stays_there(heading_deg):
    """Ruled out for issue 11: a tip missed by the 1 deg LiDAR or eroded by grazing rays. One scan
    from 4-8 m (beams 7-14 cm apart there) already maps the tip so that the first pose touching
    it is a costmap collision, and so it stays through the scans of the whole approach."""
    from uge_mpc_ros.local_map import RollingCostmap

    world = World.load(resolve_world_path("mpc_1"))
    approach, contact = approach_to_the_arm_tip(world, math.radians(heading_deg))
    assert np.hypot(*(approach[0, :2] - contact[:2])) > 4.0
    lidar, rng = LidarConfig(), np.random.default_rng(0)
    local = RollingCostmap()
    for k, pose in enumerate(approach[::10]):  # 20 cm between scans
        local.update(pose, simulate_scan(world, pose, lidar, rng), lidar.angle_min, lidar.angle_increment,
                     lidar.range_min, lidar.range_max, lidar.mount)
        assert local.costmap().collides(contact), (k, pose)


# -- the speed the truck may still have (session 11) ---------------------------------------------
def emergency_run(stage: CommandStage, wall: Costmap, cycles: int) -> list:
    """A truck cruising at 3.9 m/s toward ``wall``; its planner keeps asking for 4 m/s."""
    stage.reset(np.array([3.9, 0.0]))
    return [stage.shape(np.array([4.0, 0.0]), np.zeros(3), wall) for _ in range(cycles)]


def test_the_monitor_keeps_braking_while_the_truck_may_still_roll_faster_than_commanded():
    """Emergency braking commands the speed down at emergency_decel (0.8 m/s a cycle) while the
    truck is only known to slow at max_decel (0.4 m/s a cycle). After three such cycles the command
    is 1.5 m/s but the truck may still be at 2.7 m/s: a slower request (1.1 m/s) whose stopping
    path from 1.1 m/s clears the wall, but from the 2.3 m/s the truck may then have does not, must
    still be braked. Before the fix the monitor checked the commanded 1.1 m/s, released its brake,
    and published it (MPPI hit a wall of mpc_5 so, the planner steering back toward it)."""
    wall = wall_ahead(1.5)  # 1.1 m/s: the stop ends ~1.13 m ahead (front); 2.3 m/s: ~2.0 m
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    free = stage.stopping_path(np.zeros(3), np.array([1.1, 0.0]))
    assert not wall.collides(free).any()  # the commanded speed alone would pass
    shaped = emergency_run(stage, wall, 3)
    assert all(s.emergency for s in shaped)
    assert np.allclose([s.command[0] for s in shaped], [3.1, 2.3, 1.5])
    assert stage.rolling == pytest.approx(3.9 - 3 * VEHICLE.max_decel * PERIOD)  # 2.7: slowed at max_decel only
    braked = stage.shape(np.array([1.1, 0.0]), np.zeros(3), wall)
    assert braked.emergency and braked.command[0] == pytest.approx(0.7)


def test_ordinary_driving_checks_the_commanded_speed():
    """Commands that change within max_decel (every plan, every ordinary stop) are the truck's
    speed: the monitor then checks exactly what is commanded, as before."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    stage.reset(np.array([3.9, 0.0]))
    far = wall_ahead(50.0)
    for requested in (3.5, 3.1, 2.7, 3.0):
        shaped = stage.shape(np.array([requested, 0.0]), np.zeros(3), far)
        assert not shaped.emergency
        assert stage.rolling == shaped.command[0] == pytest.approx(requested)
    for expected in (2.6, 2.2, 1.8):  # an ordinary stop ramps at max_decel: the truck keeps up
        shaped = stage.shape(np.zeros(2), np.zeros(3), far, stop=True)
        assert stage.rolling == shaped.command[0] == pytest.approx(expected)
    # the ideal actuator (the paper's tables): the command is the speed, whatever it did before
    ideal = CommandStage(VehicleConfig(actuator_limits=False), PERIOD, DT, SAFETY)
    ideal.reset(np.array([4.0, 0.0]))
    assert ideal.rolling_speed(0.0) == 0.0


def test_a_command_published_outside_the_cycle_counts_as_published():
    """The node's watchdog zero (reset) leaves a truck that was at 3.9 m/s rolling at 3.5 m/s at
    least; the same command again (replay re-sets what it already has) changes nothing; a retune's
    new stage takes the old one's rolling speed."""
    stage = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    stage.reset(np.array([3.9, 0.1]))
    stage.reset(np.zeros(2))
    assert stage.rolling == pytest.approx(3.5)
    stage.reset(np.zeros(2))
    assert stage.rolling == pytest.approx(3.5)
    fresh = CommandStage(VEHICLE, PERIOD, DT, SAFETY)
    fresh.reset(stage.previous, stage.rolling)
    assert fresh.rolling == pytest.approx(3.5) and np.array_equal(fresh.previous, np.zeros(2))
    # reversing (a recovery): the same bound in the other direction
    stage.reset(np.array([-0.5, 0.0]), -0.5)
    assert stage.rolling_speed(0.0) == pytest.approx(-0.1)
