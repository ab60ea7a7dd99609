"""fake_lidar_node's parameters come from the simulator's config dataclasses (sim/fake_lidar_config.py):
the generated table and its startup validation, offline, against the snapshot of the hand-written
table they replaced (test/ros/data/fake_lidar_params_before.json, tools/fake_lidar_param_snapshot.py;
test/ros/test_fake_lidar_params_snapshot.py runs the same comparison through the real node)."""

from __future__ import annotations

import json
import math
import re
from dataclasses import fields
from pathlib import Path

import pytest

from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.param_meta import Param, flat_settings, meta_of, missing
from uge_mpc_ros.plant import PlantConfig
from uge_mpc_ros.ros.params import markdown_table
from uge_mpc_ros.sim.fake_lidar_config import (FakeLidarParams, SimLidarParams, SimPlantParams, SimVehicleParams,
                                               setup)

ROOT = Path(__file__).resolve().parents[1]
SNAPSHOT = ROOT / "test/ros/data/fake_lidar_params_before.json"

# (parameter, probe) -> the outcome now, where it differs from the hand-written table on purpose:
# a NaN command timeout never expired (every comparison false) and a negative one held every
# command stale; a negative seed crashed the node (numpy's ValueError outside the checks).
_TIMEOUT = "StartupError: command_timeout={} s must be in [0, inf]"
DELIBERATE: dict[tuple[str, str], str] = {
    ("command_timeout", "minus_one"): _TIMEOUT.format(-1.0),
    ("command_timeout", "minus_inf"): _TIMEOUT.format(-math.inf),
    ("command_timeout", "nan"): _TIMEOUT.format(math.nan),
    ("seed", "minus_one"): "StartupError: seed=-1 must be in [0, 2147483647]",
    # An infinite wheelbase or footprint and a non-finite footprint offset planned and simulated
    # silently wrong (VehicleConfig now requires finite geometry).
    **{(f"vehicle.{name}", "inf"): f"StartupError: VehicleConfig.{name}=inf is invalid"
       for name in ("wheelbase", "length", "width", "footprint_offset")},
    **{("vehicle.footprint_offset", label): f"StartupError: VehicleConfig.footprint_offset={value} is invalid"
       for label, value in (("nan", "nan"), ("minus_inf", "-inf"))},
    # A footprint that cannot start in mpc_1 (100 m long, wide, or 100 m ahead of the rear axle)
    # was accepted and collided at once (third review: World.start_problem).
    **{(f"vehicle.{name}", label): (
        "StartupError: <root>/config/worlds/mpc_1.yaml: start: the footprint ("
        + {"length": f"{value:g} x 0.5", "width": f"0.8 x {value:g}", "footprint_offset": "0.8 x 0.5"}[name]
        + f" m, centre {value if name == 'footprint_offset' else 0.25:g} m ahead of the rear axle) at (2, 2, "
          "1.5708 rad) touches an obstacle or the bounds: every run would be a collision at t = 0")
       for name in ("length", "width", "footprint_offset")
       for label, value in (("100", 100.0), ("100.5", 100.5), ("1000", 1000.0), ("1000.5", 1000.5), ("huge", 1e9))},
}


def same_outcome(got: str, expected: str) -> bool:
    """Equal, but for the list of shipped worlds in a world error (it grows with the worlds)."""
    shipped = lambda text: re.sub(r"shipped: [^)]*", "shipped: ...", text)  # noqa: E731
    return shipped(got) == shipped(expected)


def _old() -> dict:
    return json.loads(SNAPSHOT.read_text())


def _outcome(values: dict) -> str:
    """What the node does with these values, as the snapshot tool words it (the node wraps
    setup's ValueError / OSError into the StartupError it exits with)."""
    try:
        setup(values)
    except (ValueError, OSError) as exc:
        return f"StartupError: {exc}".replace(str(ROOT), "<root>")
    return "ok"


def test_the_generated_table_has_the_old_names_defaults_types_and_descriptions():
    table, old = flat_settings(FakeLidarParams), _old()
    assert set(table) == set(old), (sorted(set(old) - set(table)), sorted(set(table) - set(old)))
    for name, was in old.items():
        s = table[name]
        assert s.default == was["default"] and type(s.default).__name__ == was["type"], name
        assert s.meta.text() == was["description"], name
        assert was["read_only"] and (was["low"], was["high"]) == (None, None), name  # declared without a range


def test_startup_validation_refuses_what_the_old_node_refused_with_the_same_reason():
    old = _old()
    assert sum(len(e["refusals"]) for e in old.values()) > 400  # the probes ran
    compared = 0
    for name, was in old.items():
        for label, probe in was["refusals"].items():
            if probe["outcome"].startswith("InvalidParameterTypeException"):
                continue  # rclpy's, at declaration: the declared type is compared above
            expected = DELIBERATE.get((name, label), probe["outcome"])
            assert same_outcome(_outcome({name: probe["value"]}), expected), (name, label, expected)
            compared += 1
    assert compared > 350


def test_a_wrong_type_is_refused_offline_too():
    for name, value in (("rate", "x"), ("seed", 1.5), ("publish_tf", 1), ("world", 3), ("lidar.num_beams", True)):
        assert "expected" in _outcome({name: value}), name


def test_every_field_has_metadata_and_the_groups_defaults_are_the_core_configs():
    for cls in (FakeLidarParams, SimLidarParams, SimVehicleParams, SimPlantParams):
        assert missing(cls) == [], cls
    assert SimLidarParams().config() == LidarConfig()
    assert SimVehicleParams().config() == VehicleConfig()
    assert SimPlantParams().config() == PlantConfig()


def _other(value):
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    return value * 1.1 if value else 0.1


@pytest.mark.parametrize("group, cls, core", [("lidar", SimLidarParams, "lidar"), ("vehicle", SimVehicleParams, "vehicle"),
                                              ("plant", SimPlantParams, "plant")])
def test_each_group_value_reaches_the_core_config(group, cls, core):
    for f in fields(cls):
        if f.name == "mount_z":  # not part of LidarConfig: published in TF only
            continue
        value = _other(f.default)
        sim = setup({f"{group}.{f.name}": value})
        assert getattr(getattr(sim, core), f.name) == value, f.name


def test_top_level_values_reach_the_setup():
    sim = setup({"world": "mpc_2", "model_dt": 0.02, "command_timeout": 1.5, "lidar.mount_z": 0.4,
                 "command_source": "cmd_vel", "clock_rate": 50.0})
    assert sim.world.name == "mpc_2" and sim.model.dt == 0.02
    assert (sim.params.command_timeout, sim.params.lidar.mount_z, sim.params.command_source) == (1.5, 0.4, "cmd_vel")
    assert setup({"command_timeout": math.inf}).params.command_timeout == math.inf  # "never" stays allowed


def test_the_docs_table_lists_the_simulator_parameters_as_read_only():
    table = markdown_table()
    sim = table[table.index("# Parameters of `fake_lidar_node`"):]
    for name in flat_settings(FakeLidarParams):
        (row,) = [line for line in sim.splitlines() if line.startswith(f"| `{name}` |")]
        assert "| read-only |" in row, row
    (rate,) = [line for line in sim.splitlines() if line.startswith("| `rate` |")]
    assert "[0.1, 100.0] | Hz" in rate
    assert isinstance(meta_of(FakeLidarParams, "rate"), Param)
