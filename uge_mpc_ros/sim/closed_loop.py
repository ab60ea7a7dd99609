"""ROS-free closed loop: world, simulated LiDAR and odometry, the deployed ``Navigator``, a plant.

The loop the truck runs, without ROS: each control period (0.1 s, 10 Hz) the LiDAR scans the
true world at the plant's pose, odometry and scan go to the same :class:`Navigator` the node
runs, with their stamps (input gate, scan fusion into the rolling costmap, controller, command
stage with its rate limits and collision monitor), and the published command is held
(zero-order hold, as a ROS command topic would be) for the plant steps of the period. The plant
(``plant.py``) follows it through its actuator lag and rate limits.

The referee is the world: after every plant step the exact footprint is tested for collision
and the rear axle's swept segment for entering the goal region. A run ends at the goal, at a
collision, or at the time limit. The plant does not wait for the controller: compute time is
measured and reported, not simulated. ``SimConfig.cycle_delay`` / ``command_delay`` (default 0)
give the loop the DDS demo's timing: the cycle runs after the scan, the command reaches the
plant later still, and the plant follows the previous command until then. The plant's ESC
reverses (``plant_vehicle``) whatever the controller's ``allow_reverse``: only a recovery asks it to.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..controllers import Controller, Plan
from ..cost import CostConfig
from ..dynamics import VehicleConfig
from ..geometry import segment_point_distance
from ..lidar import LidarConfig, simulate_scan
from ..local_map import LocalMapConfig
from ..navigator import Navigator, NavigatorConfig, NavigatorSettings, Scan
from ..plant import ActuatorPlant, PlantConfig
from ..world import World

REASONS = ("goal", "collision", "time_limit", "invalid_command")


@dataclass(frozen=True)
class SimConfig:
    control_period: float = 0.1  # s between controller updates (10 Hz)
    model_dt: float = 0.05  # plant integration step; must divide control_period
    time_limit: float = 60.0  # simulated seconds before a run counts as failed
    lidar: LidarConfig = LidarConfig()
    local_map: LocalMapConfig = LocalMapConfig()
    plant: PlantConfig = PlantConfig()  # the truck's actuators; PlantConfig.ideal(): the paper's
    safety_time: float = 0.0  # the navigator's collision monitor (off: the paper's method alone)
    # The DDS demo's timing (0 = the ideal loop of the paper's tables): the navigator cycles
    # cycle_delay s after the odometry and scan of the tick, and its command reaches the plant
    # command_delay s after the cycle; until then the plant follows the previous command.
    cycle_delay: float = 0.0
    command_delay: float = 0.0
    keep_plans: bool = False  # keep every Plan (memory heavy; for pictures of single runs)

    def __post_init__(self) -> None:
        if not (self.model_dt > 0 and math.isfinite(self.model_dt)):
            raise ValueError(f"model_dt={self.model_dt!r} must be > 0")
        ratio = self.control_period / self.model_dt
        if not (ratio >= 1 - 1e-9 and abs(ratio - round(ratio)) < 1e-6):
            raise ValueError(f"control_period={self.control_period} must be a whole multiple of "
                             f"model_dt={self.model_dt}")
        if not (self.time_limit > 0 and math.isfinite(self.time_limit)):
            raise ValueError(f"time_limit={self.time_limit!r} must be a positive number of seconds")
        delays = (self.cycle_delay, self.command_delay)
        if not (all(math.isfinite(d) and d >= 0.0 for d in delays) and sum(delays) < self.control_period):
            raise ValueError(f"cycle_delay={self.cycle_delay!r} s + command_delay={self.command_delay!r} s must be "
                             f">= 0 and shorter than the control period {self.control_period} s")

    @property
    def substeps(self) -> int:
        return int(round(self.control_period / self.model_dt))


@dataclass
class SimResult:
    success: bool
    reason: str  # one of REASONS
    sim_time_s: float  # simulated time at the end (arrival time on success)
    wall_s: float  # wall clock of the whole run
    control_steps: int
    states: np.ndarray  # (N, 3) plant states, one per model step, from the start
    commands: np.ndarray  # (M, 2) the command published at each control step
    compute_s: np.ndarray  # (M,) navigator cycle time per control step
    goal_distance: float  # rear axle to goal at the end
    statuses: list[str] = field(default_factory=list)  # the navigator's status per control step
    emergency_stops: int = 0  # cycles braking at emergency_decel
    plans: list[Plan] = field(default_factory=list)


def plant_vehicle(vehicle: VehicleConfig) -> VehicleConfig:
    """The simulated truck's range: its ESC reverses (to -v_max) whatever the controller's
    ``allow_reverse`` says; what is commanded is the navigator's business (a forward-only
    planner never commands reverse; a recovery with ``recovery_reverse`` may; allow_reverse with
    v_min 0 plans forward only, so it counts as forward-only here)."""
    if vehicle.speed_low < 0.0:
        return vehicle
    return replace(vehicle, allow_reverse=True, v_min=min(vehicle.v_min, -vehicle.v_max))


def navigator_settings(method: str, controller_settings: dict, vehicle: VehicleConfig = VehicleConfig(),
                       cost: CostConfig = CostConfig(), config: SimConfig = SimConfig()) -> NavigatorSettings:
    """The navigator the simulator runs: the method, and the sim's map, LiDAR mount and rate."""
    from ..controllers import make_config

    nav = NavigatorConfig(control_rate=1.0 / config.control_period, lidar_offset=config.lidar.mount_x,
                          safety_time=config.safety_time, latency_compensation=False)
    settings = {**controller_settings, "dt": config.model_dt}
    return NavigatorSettings(method=method, controller=make_config(method, **settings), vehicle=vehicle,
                             cost=cost, local_map=config.local_map, navigator=nav)


def _navigator_around(controller: Controller, config: SimConfig) -> Navigator:
    """A navigator whose controller is ``controller`` (any Controller subclass, e.g. a test's)."""
    from ..controllers import CONTROLLERS

    method = controller.name if controller.name in CONTROLLERS else "mppi"  # same config type
    base = navigator_settings(method, {}, controller.vehicle, controller.cost_config, config)
    navigator = Navigator(replace(base, controller=controller.config))
    navigator.controller = controller
    controller.stopping_rule = navigator.stage.planner_rule()  # as for the navigator's own controller
    return navigator


def simulate(
    world: World,
    agent: Navigator | Controller,
    vehicle: VehicleConfig | None = None,
    config: SimConfig = SimConfig(),
    seed: int = 0,
    goal_index: int = 0,
    start: np.ndarray | None = None,
) -> SimResult:
    """Run one closed-loop episode of ``agent`` (a Navigator, or a Controller wrapped in one);
    ``seed`` drives the LiDAR noise (the controller has its own)."""
    navigator = agent if isinstance(agent, Navigator) else _navigator_around(agent, config)
    vehicle = navigator.settings.vehicle if vehicle is None else vehicle  # the plant's geometry
    if navigator.settings.controller.dt != config.model_dt:
        raise ValueError(f"controller dt={navigator.settings.controller.dt} differs from the plant's "
                         f"model_dt={config.model_dt}")
    rng = np.random.default_rng(seed)
    lidar = config.lidar
    goal = np.asarray(world.goals[goal_index], float)
    radius = world.goal_radius
    plant = ActuatorPlant(plant_vehicle(vehicle), config.model_dt, config.plant,
                          np.asarray(world.start if start is None else start, float))
    navigator.set_goal(goal)
    states = [plant.state.copy()]
    commands: list[np.ndarray] = []
    compute: list[float] = []
    statuses: list[str] = []
    plans: list[Plan] = []
    emergency = 0
    applied = np.zeros(2)  # the command the plant follows until the new one arrives
    latency = config.cycle_delay + config.command_delay
    cycle_offset_ns = int(round(config.cycle_delay * 1e9))
    max_steps = int(math.floor(config.time_limit / config.model_dt + 1e-9))
    step_ns = int(round(config.model_dt * 1e9))
    step = 0
    reason = "time_limit"
    begin = time.perf_counter()
    if bool(world.footprint_collides(plant.state, vehicle)):
        reason, max_steps = "collision", 0
    elif float(np.hypot(*(plant.state[:2] - goal))) <= radius:
        reason, max_steps = "goal", 0
    while step < max_steps:
        now_ns = step * step_ns
        state = plant.state
        navigator.on_odom(now_ns, state.copy(), "odom")
        ranges = simulate_scan(world, state, lidar, rng)
        navigator.on_scan(now_ns, Scan(ranges, lidar.angle_min, lidar.angle_increment, lidar.range_min,
                                       lidar.range_max, mount=lidar.mount))  # the mount it was simulated from
        cycle = navigator.cycle(now_ns + cycle_offset_ns)
        compute.append(cycle.compute_s)
        statuses.append(cycle.status)
        emergency += cycle.emergency
        if config.keep_plans and cycle.plan is not None:
            plans.append(cycle.plan)
        command = np.asarray(cycle.command, float)
        if command.shape != (2,) or not np.isfinite(command).all():
            reason = "invalid_command"
            break
        commands.append(command)
        ended = False
        for k in range(config.substeps):
            if step >= max_steps:
                break
            previous = plant.state.copy()
            late = latency - k * config.model_dt  # of this step, the part the old command still holds
            if late >= config.model_dt:
                nxt = plant.step(applied)
            elif late > 0.0:
                plant.step(applied, late)
                nxt = plant.step(command, config.model_dt - late)
            else:
                nxt = plant.step(command)
            step += 1
            states.append(nxt.copy())
            if bool(world.footprint_collides(nxt, vehicle)):
                reason, ended = "collision", True
                break
            if segment_point_distance(previous[:2], nxt[:2], goal) <= radius:
                reason, ended = "goal", True
                break
        applied = command
        if ended:
            break
    final = states[-1]
    return SimResult(
        success=reason == "goal",
        reason=reason,
        sim_time_s=round(step * config.model_dt, 6),
        wall_s=time.perf_counter() - begin,
        control_steps=len(compute),
        states=np.asarray(states),
        commands=np.asarray(commands).reshape(-1, 2),
        compute_s=np.asarray(compute),
        goal_distance=float(np.hypot(*(final[:2] - goal))),
        statuses=statuses,
        emergency_stops=emergency,
        plans=plans,
    )
