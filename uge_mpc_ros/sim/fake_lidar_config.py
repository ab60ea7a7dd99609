"""The parameters of ``fake_lidar_node`` (ros/fake_lidar_node.py), the simulator over DDS.

Each parameter is a field of the dataclasses below with its ``field(metadata=param(...))``
(param_meta.py); the node declares one read-only parameter per field (``flat_settings``), checks
the values against the metadata (type, range, choices) and builds the core configs from them
with :func:`setup`, whose ``ValueError`` is the reason the node refuses to start. ``uge-mpc param
table`` prints them in docs/parameters.md. No ROS here.

The groups repeat the subset of ``LidarConfig`` / ``VehicleConfig`` / ``PlantConfig`` the
simulator exposes, with those defaults; those configs validate the values (their messages are
the refusal reasons), so the fields there carry no range of their own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Mapping

from ..dynamics import BicycleModel, VehicleConfig
from ..lidar import LidarConfig
from ..param_meta import group, param, with_settings
from ..plant import PlantConfig
from ..world import World, resolve_world_path

COMMAND_SOURCES = ("drive", "cmd_vel")


def _core(params: object, cls: type, skip: tuple[str, ...] = ()) -> object:
    """``cls`` (a core config) from the same-named fields of ``params``: validated there."""
    return cls(**{f.name: getattr(params, f.name) for f in fields(params) if f.name not in skip})


@dataclass(frozen=True)
class SimLidarParams:
    num_beams: int = field(default=LidarConfig.num_beams, metadata=param("beams per scan", unit="beams"))
    range_max: float = field(default=LidarConfig.range_max, metadata=param("maximum range (m)", unit="m"))
    range_min: float = field(default=LidarConfig.range_min, metadata=param("minimum range (m)", unit="m"))
    noise_std: float = field(default=LidarConfig.noise_std, metadata=param("Gaussian range noise (m)", unit="m"))
    dropout_prob: float = field(default=LidarConfig.dropout_prob, metadata=param(
        "probability that a beam returns nothing"))
    mount_x: float = field(default=LidarConfig.mount_x, metadata=param("LiDAR ahead of the rear axle (m)", unit="m"))
    mount_y: float = field(default=LidarConfig.mount_y, metadata=param("LiDAR left of the rear axle (m)", unit="m"))
    # Not part of the planar scan model: only published in TF.
    mount_z: float = field(default=0.2, metadata=param("LiDAR above the rear axle (m); only published in TF", unit="m"))
    mount_yaw: float = field(default=LidarConfig.mount_yaw, metadata=param(
        "LiDAR heading in the vehicle frame (rad); the Slamtec mount is pi", unit="rad"))
    upside_down: bool = field(default=LidarConfig.upside_down, metadata=param(
        "LiDAR mounted upside down (roll pi): its beams run clockwise"))

    def __post_init__(self) -> None:
        if not math.isfinite(self.mount_z):
            raise ValueError(f"lidar.mount_z={self.mount_z} must be finite")

    def config(self) -> LidarConfig:
        return _core(self, LidarConfig, skip=("mount_z",))


@dataclass(frozen=True)
class SimVehicleParams:
    wheelbase: float = field(default=VehicleConfig.wheelbase, metadata=param("plant wheelbase (m)", unit="m"))
    length: float = field(default=VehicleConfig.length, metadata=param("plant footprint length (m)", unit="m"))
    width: float = field(default=VehicleConfig.width, metadata=param("plant footprint width (m)", unit="m"))
    footprint_offset: float = field(default=VehicleConfig.footprint_offset, metadata=param(
        "footprint centre ahead of the rear axle (m)", unit="m"))
    v_max: float = field(default=VehicleConfig.v_max, metadata=param(
        "plant speed limit (m/s); commands are clipped", unit="m/s"))
    max_steer: float = field(default=VehicleConfig.max_steer, metadata=param("plant steering limit (rad)", unit="rad"))
    max_accel: float = field(default=VehicleConfig.max_accel, metadata=param(
        "plant ESC: largest speed increase (m/s^2)", unit="m/s^2"))
    max_decel: float = field(default=VehicleConfig.max_decel, metadata=param(
        "plant ESC: largest speed decrease (m/s^2)", unit="m/s^2"))
    max_steer_rate: float = field(default=VehicleConfig.max_steer_rate, metadata=param(
        "plant servo: largest steering rate (rad/s)", unit="rad/s"))

    def config(self) -> VehicleConfig:
        return _core(self, VehicleConfig)


@dataclass(frozen=True)
class SimPlantParams:
    speed_tau: float = field(default=PlantConfig.speed_tau, metadata=param(
        "first-order lag of the speed (s); 0 = none", unit="s"))
    steer_tau: float = field(default=PlantConfig.steer_tau, metadata=param(
        "first-order lag of the steering (s); 0 = none", unit="s"))
    rate_limits: bool = field(default=PlantConfig.rate_limits, metadata=param(
        "the plant obeys the vehicle's rate limits"))
    limit_scale: float = field(default=PlantConfig.limit_scale, metadata=param(
        "plant limits = scale x vehicle.* (mismatch when != 1)"))

    def config(self) -> PlantConfig:
        return _core(self, PlantConfig)


@dataclass(frozen=True)
class FakeLidarParams:
    world: str = field(default="mpc_1", metadata=param("world file, or the name of a shipped world (config/worlds)"))
    goal_index: int = field(default=0, metadata=param("which of the world's goals arrival is reported for"))
    command_source: str = field(default="drive", metadata=param(
        "'drive' (AckermannDriveStamped on drive) or 'cmd_vel' (Twist)", choices=COMMAND_SOURCES))
    rate: float = field(default=10.0, metadata=param("odometry and scan rate (Hz)", unit="Hz", range=(0.1, 100.0)))
    model_dt: float = field(default=0.05, metadata=param("longest integration sub-step (s)", unit="s"))
    # A NaN timeout would never expire (every comparison with it is false): refused, as is a
    # negative one; inf is "never" on purpose.
    command_timeout: float = field(default=0.5, metadata=param(
        "a command older than this (s) is replaced by standstill", unit="s", range=(0.0, math.inf)))
    stop_on_collision: bool = field(default=True, metadata=param("freeze the vehicle at the first collision"))
    seed: int = field(default=0, metadata=param("seed of the LiDAR noise and dropouts", range=(0, 2**31 - 1)))
    odom_frame: str = field(default="odom", metadata=param("frame of /odom"))
    base_frame: str = field(default="base_link", metadata=param("child frame of /odom"))
    laser_frame: str = field(default="laser", metadata=param("frame of /scan"))
    publish_tf: bool = field(default=True, metadata=param(
        "publish odom -> base on /tf with each odometry, base -> laser on /tf_static"))
    publish_clock: bool = field(default=False, metadata=param(
        "publish the simulator's time on /clock (for use_sim_time)"))
    clock_rate: float = field(default=100.0, metadata=param(
        "/clock messages per second", unit="Hz", range=(1.0, 1000.0)))
    lidar: SimLidarParams = field(default=SimLidarParams(), metadata=group("lidar."))
    vehicle: SimVehicleParams = field(default=SimVehicleParams(), metadata=group("vehicle."))
    plant: SimPlantParams = field(default=SimPlantParams(), metadata=group("plant."))


@dataclass(frozen=True)
class FakeLidarSetup:
    """What the node runs with, validated."""

    params: FakeLidarParams
    world: World
    vehicle: VehicleConfig
    lidar: LidarConfig
    plant: PlantConfig
    model: BicycleModel


def setup(values: Mapping[str, object]) -> FakeLidarSetup:
    """The simulator from its flat parameter values (names as declared; missing ones default).
    Raises ValueError (a WorldError is one) or OSError with the reason."""
    params = with_settings(FakeLidarParams(), values)
    world = World.load(resolve_world_path(params.world))
    from .closed_loop import plant_vehicle  # the simulated ESC reverses when told to (a recovery)

    vehicle = plant_vehicle(params.vehicle.config())
    lidar = params.lidar.config()
    model = BicycleModel(vehicle, params.model_dt)
    plant = params.plant.config()
    if not 0 <= params.goal_index < len(world.goals):
        raise ValueError(f"goal_index={params.goal_index} but the world has {len(world.goals)} goal(s)")
    problem = world.start_problem(vehicle)  # a lab's world: the truck would start in a collision
    if problem:
        raise ValueError(problem)
    return FakeLidarSetup(params, world, vehicle, lidar, plant, model)
