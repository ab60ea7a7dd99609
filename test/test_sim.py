"""The closed-loop simulator: how runs end (wall, goal, time limit), the swept goal test, seeds."""

import numpy as np
import pytest

from uge_mpc_ros.controllers import Controller, MppiConfig, make_controller
from uge_mpc_ros.cost import CostConfig, CostResult
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.plant import PlantConfig
from uge_mpc_ros.sim import SimConfig, segment_point_distance, simulate
from uge_mpc_ros.world import World

IDEAL_VEHICLE = VehicleConfig(actuator_limits=False)


def ideal(**changes) -> SimConfig:
    """The paper's plant: the referee's arithmetic below assumes commands followed instantly."""
    return SimConfig(plant=PlantConfig.ideal(), **changes)


class Constant(Controller):
    """Always the same command, blind (no cost, no collision): drives the plant, to test the referee."""

    name = "constant"
    config_type = MppiConfig
    command = (2.0, 0.0)

    def _iterate(self, state, costmap, goal):
        self.nominal = np.tile(self.command, (self.config.horizon, 1))
        return {}

    def evaluate(self, states, controls, costmap, goal, breakdown=False):
        batch = states.shape[0]
        none = np.zeros(batch, dtype=bool)
        return CostResult(np.zeros(batch), none, none, np.full(batch, states.shape[1] - 1), np.zeros(batch))


def constant(v: float, delta: float = 0.0, vehicle: VehicleConfig = IDEAL_VEHICLE) -> Constant:
    c = Constant(MppiConfig(horizon=10, sample_budget=1), vehicle)
    c.command = (v, delta)
    return c


def box_world(goal=(9.0, 9.0), goal_radius=0.25, circles=()) -> World:
    return World.from_dict({"name": "box", "bounds": [0, 0, 10, 10], "start": [2.0, 5.0, 0.0],
                            "goals": [list(goal)], "goal_radius": goal_radius,
                            "obstacles": {"circles": [list(c) for c in circles]}})


VEHICLE_FRONT = 0.65  # footprint front ahead of the rear axle (offset 0.25 + length / 2)


def test_driving_into_a_wall_ends_at_the_first_colliding_step():
    world = box_world()
    result = simulate(world, constant(2.0), config=ideal(time_limit=20.0))
    assert result.reason == "collision" and not result.success
    # The front reaches x = 10 after (10 - 0.65 - 2) / 2 m/s = 3.675 s: the step at 3.7 s.
    assert result.sim_time_s == pytest.approx(3.7)
    assert result.states[-1, 0] + VEHICLE_FRONT >= 10.0 > result.states[-2, 0] + VEHICLE_FRONT
    assert len(result.states) == 75  # start + 74 plant steps of 0.05 s


def test_reaching_the_goal_ends_the_run_with_success():
    world = box_world(goal=(8.0, 5.0))
    result = simulate(world, constant(2.0), config=ideal(time_limit=20.0))
    assert result.success and result.reason == "goal"
    # The rear axle enters the 0.25 m region at x = 7.75, after 2.875 s: the step at 2.9 s.
    assert result.sim_time_s == pytest.approx(2.9)
    assert result.goal_distance <= 0.25
    assert result.control_steps == 29  # 10 Hz: two plant steps (58 in all) per control step
    assert len(result.states) == 59


def test_goal_between_two_plant_states_is_caught_on_the_swept_segment():
    # 4 m/s moves 0.2 m per step; a 5 cm goal centred between two states is never *at* a state.
    world = box_world(goal=(5.1, 5.0), goal_radius=0.05)
    result = simulate(world, constant(4.0), config=ideal(time_limit=5.0))
    assert result.success
    assert np.min(np.hypot(result.states[:, 0] - 5.1, result.states[:, 1] - 5.0)) > 0.05
    assert segment_point_distance(np.zeros(2), np.array([1.0, 0.0]), np.array([0.5, 0.3])) == pytest.approx(0.3)


def test_standing_still_ends_at_the_time_limit():
    result = simulate(box_world(), constant(0.0), config=ideal(time_limit=2.0))
    assert result.reason == "time_limit" and not result.success
    assert result.sim_time_s == pytest.approx(2.0)
    assert result.control_steps == 20
    assert np.allclose(result.states[-1], [2.0, 5.0, 0.0])


def test_the_controller_avoids_what_the_lidar_shows():
    # A post 3 m ahead on the line to the goal: the MPC must steer round it on the local map.
    # (UGE: plain MPPI from standing still tends to stop in front of it, a local minimum.)
    # The truck's actuators (rate-limited plans, a lagged plant): seeds 0-3 measured 3 arrivals
    # (seed 0 circles the goal after a wide miss) and no collision.
    world = box_world(goal=(8.0, 5.0), circles=[(5.0, 5.0, 0.4)])
    reasons = []
    for seed in range(4):
        controller = make_controller("uge", cost=CostConfig(), sample_budget=256, seed=seed)
        reasons.append(simulate(world, controller, config=SimConfig(time_limit=15.0), seed=seed).reason)
    assert reasons.count("goal") >= 3 and "collision" not in reasons, reasons
    assert simulate(world, constant(2.0), config=ideal()).reason == "collision"  # driven blind, it hits the post


def test_same_seed_same_run_and_noise_follows_the_seed():
    world = box_world(goal=(8.0, 8.0), circles=[(5.0, 6.0, 0.5)])
    noisy = SimConfig(time_limit=1.5, lidar=LidarConfig(num_beams=90, noise_std=0.05, dropout_prob=0.1))

    def run(seed):
        controller = make_controller("mppi", cost=CostConfig(), sample_budget=64, seed=seed)
        return simulate(world, controller, config=noisy, seed=seed)

    a, b, c = run(3), run(3), run(4)
    assert np.array_equal(a.states, b.states) and np.array_equal(a.commands, b.commands)
    assert not np.array_equal(a.states, c.states)


def test_bad_configuration_is_refused():
    with pytest.raises(ValueError, match="whole multiple"):
        SimConfig(control_period=0.07)
    with pytest.raises(ValueError, match="time_limit"):
        SimConfig(time_limit=0.0)
    controller = make_controller("mppi", sample_budget=16, dt=0.1)
    with pytest.raises(ValueError, match="model_dt"):
        simulate(box_world(), controller)


def test_starting_in_collision_ends_at_once():
    world = World.from_dict({"name": "tight", "bounds": [0, 0, 10, 10], "start": [0.1, 5.0, 0.0],
                             "goals": [[9.0, 9.0]]})
    result = simulate(world, constant(1.0), config=ideal())
    assert result.reason == "collision" and result.sim_time_s == 0.0 and result.control_steps == 0


def published_rates(commands: np.ndarray, period: float = 0.1) -> tuple[float, float, float]:
    """Peak acceleration, deceleration and steering rate between consecutive published commands."""
    change = np.diff(np.vstack([np.zeros((1, 2)), commands]), axis=0) / period
    return float(change[:, 0].max()), float(-change[:, 0].min()), float(np.abs(change[:, 1]).max())


def test_every_published_command_keeps_the_rate_limits_through_arrival_and_the_stop():
    """The navigator the node runs, on the truck plant: driving, then the goal is reached and the
    stop decelerates at max_decel to standstill; no command anywhere breaks a limit."""
    from uge_mpc_ros.lidar import simulate_scan
    from uge_mpc_ros.navigator import REACHED, Navigator, Scan
    from uge_mpc_ros.plant import ActuatorPlant
    from uge_mpc_ros.sim import navigator_settings

    world, config, vehicle = box_world(goal=(7.0, 5.0)), SimConfig(), VehicleConfig()
    navigator = Navigator(navigator_settings("mppi", {"sample_budget": 128, "seed": 1}, vehicle, CostConfig(), config))
    navigator.set_goal(np.array([7.0, 5.0]))
    plant = ActuatorPlant(vehicle, 0.05, config.plant, np.array(world.start))
    lidar, rng = config.lidar, np.random.default_rng(0)
    commands, statuses = [], []
    for k in range(120):
        now = k * 100_000_000
        navigator.on_odom(now, plant.state.copy())
        navigator.on_scan(now, Scan(simulate_scan(world, plant.state, lidar, rng), lidar.angle_min,
                                    lidar.angle_increment, lidar.range_min, lidar.range_max))
        cycle = navigator.cycle(now)
        commands.append(cycle.command)
        statuses.append(cycle.status)
        assert not cycle.emergency  # the monitor is off: nothing else brakes at emergency_decel
        for _ in range(2):
            plant.step(cycle.command)
    accel, decel, steer = published_rates(np.array(commands))
    assert REACHED in statuses and max(c[0] for c in commands) > 1.0
    assert accel <= vehicle.max_accel + 1e-9 and decel <= vehicle.max_decel + 1e-9
    assert steer <= vehicle.max_steer_rate + 1e-9
    assert commands[-1][0] == 0.0 and np.hypot(*(plant.state[:2] - [7.0, 5.0])) < 1.5


def test_the_ideal_setting_reproduces_the_papers_instant_actuator():
    """The same loop with the ideal actuator jumps (the paper's setting): what the limits prevent."""
    world = box_world(goal=(8.0, 5.0))
    controller = make_controller("mppi", IDEAL_VEHICLE, CostConfig(), sample_budget=128, seed=1)
    result = simulate(world, controller, config=ideal(time_limit=15.0))
    assert result.success and published_rates(result.commands)[0] > 10.0
