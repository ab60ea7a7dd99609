"""Every ROS parameter and every ``bench mpc --set`` key reaches its field (issue 15, session 10).

Generated from the parameter table (``ros/params.py``, itself generated from the config fields'
metadata): each parameter is set to a non-default valid value through the node's own loader
(``settings_from_values``, what ``controller_node.py`` and replay call), and the settings must
differ from the defaults in exactly one place, the field the parameter names. Where the field
lives is worked out here from the naming rules (groups' prefixes, ``<method>.<field>``), not read
back from the table. Then the navigator built from the settings must hand the value to the unit
that uses it (controller, cost, map, progress checker, command stage, input gate). The bench's
``--set`` keys are checked the same way on the navigator of a trial spec (``bench/mpc.py``)."""

from __future__ import annotations

import math
import re
from dataclasses import fields, is_dataclass
from pathlib import Path

import pytest

from uge_mpc_ros.controllers import REGISTRY, SamplerConfig
from uge_mpc_ros.costmap import InflationConfig
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import Navigator, NavigatorConfig
from uge_mpc_ros.param_meta import Internal, meta_of
from uge_mpc_ros.progress import ProgressConfig
from uge_mpc_ros.ros.params import NodeParams, default_values, goal_from_values, param_specs, settings_from_values

NODE_SOURCE = Path(__file__).resolve().parents[1] / "uge_mpc_ros" / "ros" / "controller_node.py"

# Values that the generic rule below would pick but that break a rule between parameters (the
# control period must be a whole number of model steps and not outlive stale_timeout, ...).
VALUES: dict[str, object] = {
    "control_rate": 20.0, "model_dt": 0.025, "stale_timeout": 1.0, "odom_history": 5.0, "safety_time": 0.5,
    "horizon": 40, "local_map.size": 30.0, "local_map.resolution": 0.2, "local_map.min_log_odds": -3.0,
    "local_map.max_log_odds": 5.0, "local_map.occupied_log_odds": 1.0, "goal_yaw_tolerance": 0.5,
    "vehicle.v_min": -0.5, "vehicle.footprint_offset": 0.1, "lidar_y": 0.1, "lidar_yaw": 0.3,
    "progress.explore_gain": 2.0, "threads": 1, "cost.goal_margin": 0.1, "goal_x": 3.0, "goal_y": -2.0, "base_frame": "chassis",
}

# A parameter whose only valid non-default values need another one set: set in both runs.
COMPANIONS: dict[str, dict[str, object]] = {"vehicle.v_min": {"vehicle.allow_reverse": True}}  # v_min <= 0


def _values(spec) -> list:
    """Non-default valid values of a parameter: every other choice, the other bool, else a number."""
    if spec.name in VALUES:
        return [VALUES[spec.name]]
    default = spec.default
    if spec.choices:
        return [c for c in spec.choices if c != default]
    if isinstance(default, bool):
        return [not default]
    if isinstance(default, tuple):
        return [tuple(2.0 * v for v in default)]
    if isinstance(default, int):
        return [default + 1 if spec.high is None or default + 1 <= spec.high else default - 1]
    if isinstance(default, float):
        value = default * 1.5 if default else 0.5
        if spec.high is not None and value > spec.high:
            value = default * 0.5
        return [value]
    raise AssertionError(f"no value rule for {spec.name}={default!r}")


# -- where a parameter lives, from the naming rules ------------------------------------------------
_INFLATION = {f.name for f in fields(InflationConfig)}
_SPLIT = {"noise_std_v": ("controller", "noise_std", 0), "noise_std_steer": ("controller", "noise_std", 1)}
_RENAMED = {"model_dt": ("controller", "dt"), "goal_radius": ("cost", "goal_radius")}


def expected_path(name: str) -> tuple | None:
    """The settings field of parameter ``name`` (None: a parameter of the node itself)."""
    if name in _SPLIT:
        return _SPLIT[name]
    if name in _RENAMED:
        return _RENAMED[name]
    if name == "method":
        return ("method",)
    head, dot, tail = name.partition(".")
    if dot and head in REGISTRY:
        return ("controller", tail)
    if head == "vehicle" or head == "cost":
        return (head, tail)
    if head == "local_map":
        return ("local_map", "inflation", tail) if tail in _INFLATION else ("local_map", tail)
    if head == "progress":
        return ("navigator", "progress", tail)
    if name in {f.name for f in fields(SamplerConfig)}:
        return ("controller", name)
    if name in {f.name for f in fields(NavigatorConfig)}:
        return ("navigator", name)
    if name in {f.name for f in fields(NodeParams)}:
        return None
    raise AssertionError(f"parameter {name} follows no naming rule")


def _method_of(name: str) -> str:
    head = name.partition(".")[0]
    return head if head in REGISTRY else "uge"


def flatten(value, path: tuple = ()) -> dict[tuple, object]:
    """Every leaf of a settings tree by its path (tuples by index; the controller's type kept)."""
    if is_dataclass(value):
        out = {path + ("<type>",): type(value).__name__}
        for f in fields(value):
            out.update(flatten(getattr(value, f.name), path + (f.name,)))
        return out
    if isinstance(value, tuple):
        return {path + (i,): v for i, v in enumerate(value)}
    return {path: value}


def _setting_cases():
    for spec in param_specs():
        for value in _values(spec):
            yield pytest.param(spec.name, value, id=f"{spec.name}={value!r}")


@pytest.mark.parametrize("name, value", list(_setting_cases()))
def test_every_parameter_reaches_exactly_its_field(name: str, value) -> None:
    path = expected_path(name)
    method = value if name == "method" else _method_of(name)
    base = {"method": method, **COMPANIONS.get(name, {})}
    changed = {**base, name: value}
    if path is None:  # the node's own: checked below
        settings_from_values(changed)
        return
    before, after = flatten(settings_from_values(base)), flatten(settings_from_values(changed))
    diff = {k: after[k] for k in after if before.get(k, object()) != after[k]}
    if name == "method":  # also the controller's type and every default of the other method
        assert after[("method",)] == value and after[("controller", "<type>")] == type(REGISTRY[value].config()).__name__
        return
    if isinstance(value, tuple):
        expected_diff = {path + (i,): v for i, v in enumerate(value) if v != before[path + (i,)]}
    else:
        expected_diff = {path: value}
    assert diff == expected_diff, f"{name}={value!r} set {diff}, expected {expected_diff}"


def test_a_method_parameter_of_another_method_changes_nothing_of_the_running_one() -> None:
    base = flatten(settings_from_values({"method": "uge"}))
    for spec in param_specs():
        head = spec.name.partition(".")[0]
        if head in REGISTRY and head != "uge":
            for value in _values(spec):
                assert flatten(settings_from_values({"method": "uge", spec.name: value})) == base, spec.name


# -- the navigator hands each value to its unit ---------------------------------------------------------
def _unit_value(nav: Navigator, path: tuple):
    """The value a navigator's unit holds for the settings field at ``path``."""
    head = path[0]
    if head == "controller":
        value = getattr(nav.controller.config, path[1])
    elif head == "cost":
        value = getattr(nav.controller.cost_config, path[1])
    elif head == "vehicle":
        value = getattr(nav.controller.vehicle, path[1])
        assert getattr(nav.stage.vehicle, path[1]) == value  # the command stage limits with the same truck
    elif head == "local_map":
        value = getattr(nav.map.config, path[1]) if len(path) == 2 else getattr(nav.map.config.inflation, path[2])
    elif path[:2] == ("navigator", "progress"):
        value = getattr(nav.progress.config, path[2])
    else:
        return None
    return value[path[-1]] if isinstance(path[-1], int) else value  # a split vector's component


@pytest.mark.parametrize("name, value", [p for p in _setting_cases() if expected_path(p.values[0]) not in (None, ("method",))])
def test_the_navigator_hands_every_parameter_to_its_unit(name: str, value) -> None:
    path = expected_path(name)
    nav = Navigator(settings_from_values({"method": _method_of(name), **COMPANIONS.get(name, {}), name: value}))
    held = _unit_value(nav, path)
    if held is None:  # NavigatorConfig fields: the navigator reads them from its settings each cycle
        assert getattr(nav.settings.navigator, path[1]) == value
        return
    assert held == value, (name, held)


def test_the_navigator_gives_the_gate_and_the_stage_their_timing_parameters() -> None:
    nav = Navigator(settings_from_values({"stale_timeout": 1.0, "control_rate": 20.0, "safety_time": 0.5,
                                          "odom_history": 5.0, "recovery_speed": 0.7, "recovery_reverse": True}))
    assert nav.gate.config.stale_timeout == 1.0 and nav.gate.config.period == pytest.approx(0.05)
    assert nav.gate.config.track.span_s == 5.0 and nav.gate.config.track.gap_s == 1.0
    assert nav.stage.period == pytest.approx(0.05) and nav.stage.safety_time == 0.5
    assert nav.controller.config.hold_steps == 1  # 0.05 s period over the 0.05 s model step


# -- the node's own parameters ---------------------------------------------------------------------------
def test_every_node_parameter_is_read_by_the_node() -> None:
    source = NODE_SOURCE.read_text()
    unread = [f.name for f in fields(NodeParams) if f'values["{f.name}"]' not in source
              and f"values['{f.name}']" not in source and f.name not in ("goal_x", "goal_y", "goal_enabled")]
    assert not unread, f"node parameters the node never reads: {unread}"


def test_the_goal_parameters_reach_the_goal() -> None:
    assert goal_from_values({}) is None
    assert goal_from_values({"goal_x": 3.0, "goal_y": -2.0}) is None  # not enabled
    assert goal_from_values({"goal_enabled": True, "goal_x": 3.0, "goal_y": -2.0}).tolist() == [3.0, -2.0]


def test_every_parameter_has_a_value_rule_and_a_naming_rule() -> None:
    for spec in param_specs():
        values = _values(spec)
        assert values and all(v != spec.default for v in values), spec.name
        expected_path(spec.name)
    assert set(default_values()) == {s.name for s in param_specs()}


# -- bench mpc --set ---------------------------------------------------------------------------------------
def _trial_navigator(method: str, overrides: dict, **spec) -> Navigator:
    from uge_mpc_ros.bench.mpc import trial_setup

    base = {"method": method, "budget": 256, "seed": 4, "time_limit": 5.0, "overrides": overrides}
    return trial_setup({**base, **spec})[0]


# Set by the trial itself (the simulator's model step, the hold from the control rate): refused.
_BENCH_OWN = ("dt", "hold_steps")


def _bench_value(method: str, name: str):
    """A non-default value of controller setting ``name`` through the parameter table's rule."""
    if name == "dt":
        return 0.025
    if name == "noise_std":
        return (1.5, 0.3)
    specs = {s.name: s for s in param_specs()}
    spec = specs.get(f"{method}.{name}", specs.get(name))
    return _values(spec)[0]


def _bench_cases():
    for method, reg in REGISTRY.items():
        for f in fields(reg.config):
            if isinstance(meta_of(reg.config, f.name), Internal) or f.name in _BENCH_OWN:
                continue  # hold_steps (internal) and dt: refused, below
            value = _bench_value(method, f.name)
            for key in (f.name, f"{method}.{f.name}"):
                yield pytest.param(method, key, f.name, value, id=f"{method}:{key}={value!r}")


@pytest.mark.parametrize("method, key, name, value", list(_bench_cases()))
def test_every_bench_set_key_reaches_the_controller_of_the_trial(method: str, key: str, name: str, value) -> None:
    nav = _trial_navigator(method, {key: list(value) if isinstance(value, tuple) else value})
    assert getattr(nav.controller.config, name) == value
    assert getattr(nav.settings.controller, name) == value


@pytest.mark.parametrize("key", ["dt", "uge.dt", "hold_steps", "mppi.hold_steps"])
def test_a_bench_set_of_what_the_trial_sets_itself_is_refused(key: str) -> None:
    # Found here: --set dt=0.025 was accepted and then replaced by the simulator's 0.05 s model
    # step (sim/closed_loop.navigator_settings), a setting that reached nothing.
    from uge_mpc_ros.bench.mpc import MpcBenchConfig

    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        MpcBenchConfig(methods=("uge", "mppi"), budget=256, overrides={key: 0.025 if "dt" in key else 4})
    with pytest.raises(ValueError, match="set by the simulator"):
        _trial_navigator("uge", {key: 0.025 if "dt" in key else 4})


def test_a_method_key_of_another_method_leaves_the_trial_at_its_defaults() -> None:
    base = flatten(_trial_navigator("mppi", {}).settings)
    assert flatten(_trial_navigator("mppi", {"uge.iterations": 3, "svmpc.step_size": 0.5}).settings) == base


@pytest.mark.parametrize("field_name", [f.name for f in fields(VehicleConfig)])
def test_every_bench_vehicle_key_reaches_the_trial(field_name: str) -> None:
    spec = {s.name: s for s in param_specs()}[f"vehicle.{field_name}"]
    value = _values(spec)[0]
    companions = {k.removeprefix("vehicle."): v for k, v in COMPANIONS.get(f"vehicle.{field_name}", {}).items()}
    nav = _trial_navigator("mppi", {f"vehicle.{field_name}": value, **{f"vehicle.{k}": v for k, v in companions.items()}})
    assert getattr(nav.settings.vehicle, field_name) == value
    assert getattr(nav.controller.vehicle, field_name) == value and getattr(nav.stage.vehicle, field_name) == value
    others = {f.name for f in fields(VehicleConfig)} - {field_name} - set(companions)
    assert all(getattr(nav.settings.vehicle, o) == getattr(VehicleConfig(), o) for o in others)


@pytest.mark.parametrize("field_name", [f.name for f in fields(ProgressConfig)])
def test_every_bench_progress_key_reaches_the_progress_checker(field_name: str) -> None:
    spec = {s.name: s for s in param_specs()}[f"progress.{field_name}"]
    value = _values(spec)[0]
    nav = _trial_navigator("uge", {f"progress.{field_name}": value})
    assert getattr(nav.progress.config, field_name) == value
    others = {f.name for f in fields(ProgressConfig)} - {field_name}
    assert all(getattr(nav.progress.config, o) == getattr(ProgressConfig(), o) for o in others)


def test_the_bench_cost_options_reach_the_controller_of_the_trial() -> None:
    nav = _trial_navigator("svmpc", {}, lambda_u=3.5, goal_distance="geodesic")
    assert nav.controller.cost_config.lambda_u == 3.5 and nav.controller.cost_config.goal_distance == "geodesic"
    assert nav.settings.cost.lambda_u == 3.5
    default = _trial_navigator("svmpc", {})
    assert default.controller.cost_config.lambda_u == 0.0 and default.controller.cost_config.goal_distance == "euclidean"


def test_the_bench_seed_and_budget_reach_the_controller_of_the_trial() -> None:
    nav = _trial_navigator("mppi", {}, seed=11, budget=300)
    assert nav.controller.config.seed == 11 and nav.controller.config.sample_budget == 300
    assert nav.controller.config.samples == 299  # MPPI fills the budget, less the plan rollout


# -- fake_lidar_node's parameters (the simulator over DDS) -----------------------------------------------
_SIM_VALUES = {"world": "mpc_2", "goal_index": 0, "lidar.num_beams": 180, "lidar.dropout_prob": 0.1,
               "lidar.upside_down": True, "lidar.mount_yaw": 0.5, "lidar.range_min": 0.3, "vehicle.max_steer": 0.4,
               "plant.limit_scale": 0.5, "command_timeout": 1.5}


def _sim_cases():
    from uge_mpc_ros.param_meta import flat_settings
    from uge_mpc_ros.sim.fake_lidar_config import FakeLidarParams

    for name, s in flat_settings(FakeLidarParams).items():
        if name == "goal_index":
            continue  # mpc_1 has one goal: only 0 is valid (a wrong index is refused: test_fake_lidar_params.py)
        default = s.default
        if name in _SIM_VALUES:
            value = _SIM_VALUES[name]
        elif isinstance(default, bool):
            value = not default
        elif isinstance(default, str):
            value = [c for c in s.meta.choice_list() or () if c != default][0] if s.meta.choices else default + "_2"
        elif isinstance(default, int):
            value = default + 1
        else:
            value = default * 1.5 if default else 0.05
        yield pytest.param(name, s.path, value, id=f"{name}={value!r}")


@pytest.mark.parametrize("name, path, value", list(_sim_cases()))
def test_every_simulator_parameter_reaches_what_the_simulator_runs_with(name: str, path: tuple, value) -> None:
    from uge_mpc_ros.sim.fake_lidar_config import setup

    sim = setup({name: value})
    before, after = flatten(setup({}).params), flatten(sim.params)
    assert {k: v for k, v in after.items() if before[k] != v} == {path: value}
    if path[0] in ("lidar", "vehicle", "plant") and path[1] != "mount_z":  # mount_z: TF only
        assert getattr(getattr(sim, path[0]), path[1]) == value  # the core config the node builds
    if name == "world":
        assert sim.world.name == value
