"""Every field of the simulator's ``SimConfig`` changes what a simulated run does (issue 15).

The sixth blind round's survivor ``b6_sim_safety_time_not_passed`` was a ``SimConfig`` field read
and never handed on (the collision monitor of every simulated run off, whatever was asked), a
config the tables of ``test_config_reach.py`` do not enumerate. Same scheme: per field a
non-default value and a probe (a short simulated run of a scripted controller, or the navigator
the simulator builds); the probe must differ between the default and the changed value, and equal
a hand value where one is given. A meta-test fails when a field has no entry."""

from __future__ import annotations

from dataclasses import fields, replace

import pytest

from uge_mpc_ros.controllers import MppiConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.local_map import LocalMapConfig
from uge_mpc_ros.plant import PlantConfig
from uge_mpc_ros.sim.closed_loop import SimConfig, navigator_settings, simulate
from uge_mpc_ros.world import World

from constant_controller import ConstantCommand

VEHICLE = VehicleConfig()
# Open 20 x 20 m, the truck at (2, 10) facing +x, a disc 3 m ahead on its line.
WORLD = World.from_dict({"name": "disc_ahead", "bounds": [0.0, 0.0, 20.0, 20.0], "start": [2.0, 10.0, 0.0],
                         "goals": [[18.0, 10.0]], "goal_radius": 0.25,
                         "obstacles": {"circles": [[5.5, 10.0, 0.5]], "polygons": []}})
BASE = SimConfig(time_limit=1.0)  # ten control periods


class Straight(ConstantCommand):
    """1 m/s straight ahead, whatever the map says: what the simulator does with it is under test."""

    name = "straight"
    command = (1.0, 0.0)


def _run(config: SimConfig, time_limit: float | None = None):
    config = config if time_limit is None else replace(config, time_limit=time_limit)
    controller = Straight(MppiConfig(horizon=10, sample_budget=1, dt=config.model_dt), VEHICLE)
    return simulate(WORLD, controller, config=config, seed=0)


def _timing(config: SimConfig) -> tuple:
    result = _run(config)
    return result.control_steps, len(result.states)


def _end(config: SimConfig) -> float:
    return round(float(_run(config).states[-1, 0]), 9)


def _first_steps(config: SimConfig) -> tuple:
    states = _run(config).states
    return tuple(round(float(x), 9) for x in states[:4, 0])


def _monitor(config: SimConfig) -> tuple:
    """Towards the disc for 4 s: does the run end in a collision, and did the monitor brake?"""
    result = _run(config, time_limit=4.0)
    return result.reason, result.emergency_stops > 0


def _navigator(config: SimConfig) -> tuple:
    settings = navigator_settings("mppi", {}, VEHICLE, config=config)
    nav = settings.navigator
    return nav.control_rate, nav.lidar_offset, nav.safety_time, settings.controller.dt, settings.local_map


def _kept(config: SimConfig) -> int:
    return len(_run(config).plans)


def _timing_by_hand(config: SimConfig) -> tuple:
    periods = round(config.time_limit / config.control_period)
    return periods, periods * config.substeps + 1  # one state per model step, and the start


REACH = {
    "control_period": (0.2, _timing, _timing_by_hand),
    "model_dt": (0.025, _timing, _timing_by_hand),
    "time_limit": (0.5, _timing, None),
    "lidar": (LidarConfig(mount_x=0.1), _navigator, None),
    "local_map": (LocalMapConfig(size=6.0, resolution=0.1), _navigator, None),
    "plant": (PlantConfig.ideal(), _end, None),
    "safety_time": (1.0, _monitor, lambda c: ("collision", False) if c.safety_time == 0.0 else ("time_limit", True)),
    "cycle_delay": (0.05, _first_steps, None),
    "command_delay": (0.03, _first_steps, None),
    "keep_plans": (True, _kept, lambda c: round(c.time_limit / c.control_period) if c.keep_plans else 0),
}


@pytest.mark.parametrize("name", list(REACH))
def test_every_sim_config_field_changes_what_a_run_does(name: str) -> None:
    value, probe, hand = REACH[name]
    changed = replace(BASE, **{name: value})
    before, after = probe(BASE), probe(changed)
    assert before != after, f"SimConfig.{name}={value!r} changed nothing: {before}"
    if hand is not None:
        assert before == hand(BASE) and after == hand(changed), (before, after)


def test_the_navigator_holds_what_the_sim_config_says() -> None:
    config = replace(BASE, control_period=0.2, model_dt=0.025, safety_time=0.7,
                     lidar=LidarConfig(mount_x=0.1), local_map=LocalMapConfig(size=6.0, resolution=0.1))
    assert _navigator(config) == (5.0, 0.1, 0.7, 0.025, LocalMapConfig(size=6.0, resolution=0.1))


def test_every_sim_config_field_has_an_entry() -> None:
    names = {f.name for f in fields(SimConfig)}
    assert names - set(REACH) == set(), f"SimConfig fields without a reach test: {names - set(REACH)}"
    assert set(REACH) - names == set(), f"entries for fields that no longer exist: {set(REACH) - names}"
