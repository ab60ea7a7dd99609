"""Shared fixtures: the default vehicle and the open trajectory-optimisation world, built once."""

from __future__ import annotations

import pytest

from uge_mpc_ros.costmap import Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.world import World, resolve_world_path


@pytest.fixture(scope="session")
def vehicle() -> VehicleConfig:
    return VehicleConfig()


@pytest.fixture(scope="session")
def open_world() -> World:
    return World.load(resolve_world_path("to_open"))


@pytest.fixture(scope="session")
def open_costmap(open_world: World, vehicle: VehicleConfig) -> Costmap:
    """The obstacle-free 16 x 12 m world (walls outside the bounds) at 5 cm. Treat as read-only."""
    return Costmap.from_world(open_world, vehicle)
