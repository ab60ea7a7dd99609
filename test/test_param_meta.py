"""One source of parameter metadata (issue 15 item 4): the node's parameter table, the ROS
descriptors, the offline checks and docs/parameters.md are generated from the config fields'
``metadata=param(...)`` and the method registry. No ROS here (the descriptors:
test/ros/test_ros_param_meta.py)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields
from pathlib import Path

import pytest

from uge_mpc_ros import controllers
from uge_mpc_ros.bench.settings import describe, method_settings
from uge_mpc_ros.controllers import REGISTRY, Method, Mppi, MppiConfig, SamplerConfig
from uge_mpc_ros.navigator import Navigator, NavigatorSettings
from uge_mpc_ros.param_meta import Group, Internal, Param, meta_of, missing, param
from uge_mpc_ros.ros import params
from uge_mpc_ros.ros.params import (NodeParams, check_value, default_values, markdown_table, param_specs,
                                    settings_from_values)

ROOT = Path(__file__).resolve().parents[1]
SNAPSHOT = ROOT / "test/ros/data/params_before_issue15.json"
# Descriptions improved on purpose when the table moved into the fields (the rest are verbatim).
RETEXTED = {"svmpc.num_particles": "svmpc: SVGD particles", "uge.num_particles": "uge: particles N, including the nominal"}


def _load_snapshot_tool():
    from tool_module import load_tool

    return load_tool("param_snapshot")


# -- the generated table is the hand-written one it replaced ------------------------------------
def test_generated_table_has_the_old_names_defaults_ranges_and_flags():
    """tools/param_snapshot.py wrote the snapshot from the hand-written table (commit f1be2eb)."""
    old = json.loads(SNAPSHOT.read_text())
    new = json.loads(json.dumps(_load_snapshot_tool().snapshot()))
    assert set(new) == set(old), (sorted(set(old) - set(new)), sorted(set(new) - set(old)))
    for name, was in old.items():
        now = new[name]
        for key in ("default", "type", "low", "high", "read_only"):
            assert now[key] == was[key], (name, key, was[key], now[key])
        assert now["description"] == RETEXTED.get(name, was["description"]), name


def test_generated_table_refuses_what_the_old_one_refused_with_the_same_reason():
    """At and beyond every range end, and with odd strings/vectors: the offline check gives the
    same reason word for word, the settings build the same outcome (accepted, ValueError or
    BudgetError; the core's message texts belong to the core and may be improved there)."""
    old = json.loads(SNAPSHOT.read_text())
    new = json.loads(json.dumps(_load_snapshot_tool().snapshot()))
    assert sum(len(e["refusals"]) for e in old.values()) > 250  # the probes ran
    for name, was in old.items():
        assert new[name]["refusals"].keys() == was["refusals"].keys(), name
        for label, probe in was["refusals"].items():
            got = new[name]["refusals"][label]
            assert got["check_value"] == probe["check_value"], (name, label)
            assert got["settings"].split(":")[0] == probe["settings"].split(":")[0], (name, label, got["settings"])


def test_snapshot_probes_do_cover_refusals():
    """The comparison above is only as strong as its probes: they include real refusals of both
    kinds (range checks and core validation, a budget overrun among them)."""
    old = json.loads(SNAPSHOT.read_text())
    outcomes = [p for e in old.values() for p in e["refusals"].values()]
    assert sum(p["check_value"].startswith("ValueError: parameter") for p in outcomes) > 100
    assert any(p["settings"].startswith("BudgetError") for p in outcomes)
    assert any(p["settings"] == "ok" and p["check_value"] != "ok" for p in outcomes)  # ROS-only ranges


# -- every field reachable from the node says what it is ---------------------------------------
def _reachable(cls: type, seen: set) -> None:
    """Every config class the node's parameters reach, following the groups."""
    from typing import get_type_hints

    if cls in seen:
        return
    seen.add(cls)
    for f in fields(cls):
        meta = meta_of(cls, f.name)
        if isinstance(meta, Group) and meta.per_method:
            for entry in REGISTRY.values():
                _reachable(entry.config, seen)
        elif isinstance(meta, Group):
            _reachable(get_type_hints(cls)[f.name], seen)


def test_every_reachable_field_has_metadata():
    seen: set = set()
    _reachable(NavigatorSettings, seen)
    _reachable(NodeParams, seen)
    assert len(seen) >= 12  # settings, sampler/method configs, vehicle, cost, map, inflation, navigator, progress
    for cls in seen:
        assert missing(cls) == [], f"{cls.__name__}: fields without metadata=param(...)/group()/internal()"
        for f in fields(cls):
            meta = meta_of(cls, f.name)
            if isinstance(meta, Param) and meta.range is not None:
                assert isinstance(f.default, (int, float)) and not isinstance(f.default, bool), (cls, f.name)
            if isinstance(meta, Param) and meta.choices is not None:
                assert f.default in meta.choice_list(), (cls, f.name)  # the default is one of its choices


def test_a_field_without_metadata_is_found():
    @dataclass(frozen=True)
    class Bare(SamplerConfig):
        described: int = field(default=1, metadata=param("a described knob", range=(0, 9)))
        forgotten: int = 3

    assert missing(Bare) == ["forgotten"]


def test_internal_fields_are_no_parameters_and_groups_no_rows():
    names = {s.name for s in param_specs()}
    assert isinstance(meta_of(SamplerConfig, "hold_steps"), Internal)
    assert not any(n.endswith("hold_steps") for n in names)
    assert not any(n.endswith((".inflation", ".progress", "controller", "vehicle", "navigator")) for n in names)


def test_a_common_controller_field_has_one_default_for_every_method():
    """A top-level parameter (horizon, temperature, ...) has one default; a method that changes
    it must mark the field per_method (as include_nominal), else its default would be ignored."""
    for f in fields(SamplerConfig):
        meta = meta_of(SamplerConfig, f.name)
        if not isinstance(meta, Param) or meta.per_method:
            continue
        for name, entry in REGISTRY.items():
            assert entry.config.__dataclass_fields__[f.name].default == f.default, (name, f.name)


def test_subclass_redefinition_inherits_the_metadata():
    assert meta_of(MppiConfig, "include_nominal") is meta_of(SamplerConfig, "include_nominal")
    spec = params.SPEC_BY_NAME["mppi.include_nominal"]
    assert spec.default is False and spec.description.startswith("mppi: the unperturbed sequence")


@pytest.mark.parametrize("kwargs, words", [
    ({"description": " "}, "needs a description"),
    ({"description": "x", "range": (2, 1)}, "low <= high"),
    ({"description": "x", "range": (0, 1), "choices": ("a",)}, "not both"),
])
def test_param_metadata_is_checked(kwargs, words):
    with pytest.raises(ValueError, match=words):
        param(**kwargs)


# -- choices -------------------------------------------------------------------------------------
def test_every_choice_is_accepted_and_a_non_choice_refused_by_the_core():
    """The choices in the metadata are the ones the configs accept (each other string is refused)."""
    for spec in param_specs():
        for choice in spec.choices:
            values = {spec.name: choice}
            if spec.name.split(".")[0] in REGISTRY:
                values["method"] = spec.name.split(".")[0]
            settings_from_values(values)
        if spec.choices:
            with pytest.raises(ValueError):
                settings_from_values({spec.name: "no_such_choice"} | (
                    {"method": spec.name.split(".")[0]} if spec.name.split(".")[0] in REGISTRY else {}))


# -- "rebuild" says what the navigator does ------------------------------------------------------
def _other_value(spec):
    """A valid value different from the default (the core accepts it), or None."""
    d = spec.default
    if isinstance(d, bool):
        candidates = [not d]
    elif isinstance(d, str):
        candidates = [c for c in spec.choices if c != d]
    elif isinstance(d, tuple):
        candidates = [tuple(1.5 * x for x in d)]
    elif isinstance(d, int):
        candidates = [d + 1, d - 1, d + 10]
    else:
        candidates = [d * 2, d * 0.5, d + 0.1, d - 0.1, (spec.low + spec.high) / 2]
    for value in candidates:
        if spec.low is not None and not (spec.low <= value <= spec.high):
            continue
        try:
            settings = settings_from_values({spec.name: value, **COMPANION.get(spec.name, {})})
        except ValueError:
            continue
        if settings != NavigatorSettings():
            return settings
    return None


# A parameter whose non-default values all need another set with it (v_min < 0 needs reverse).
COMPANION = {"vehicle.v_min": {"vehicle.allow_reverse": True}}


# The navigator's parameters under the default method (uge): the node's own and other methods' are not its.
NAVIGATOR_SPECS = [s for s in param_specs() if s.name not in {f.name for f in fields(NodeParams)}
                   and s.name.split(".")[0] not in set(REGISTRY) - {"uge"}]


# control_rate was the one that failed (the controller kept its old hold_steps); fixed in _apply_pending.
@pytest.mark.parametrize("name", [s.name for s in NAVIGATOR_SPECS])
def test_rebuild_flag_is_what_the_navigator_does(name):
    spec = params.SPEC_BY_NAME[name]
    settings = _other_value(spec)
    assert settings is not None and settings != NavigatorSettings(), f"no valid other value for {name}"
    nav = Navigator(NavigatorSettings())
    before = nav.controller
    nav.reconfigure(settings)
    nav.cycle(1_000_000_000)  # settings are taken at the start of a cycle
    assert nav.settings == settings
    rebuilt = nav.controller is not before
    assert rebuilt == spec.rebuild
    if name == "control_rate":  # what the metadata promises: the controller holds each command one period
        assert nav.controller.config.hold_steps == settings.shifts_per_cycle


# -- one registry: adding a method is one module + one registry line ------------------------------
@dataclass(frozen=True)
class _DummyConfig(MppiConfig):
    gain: float = field(default=1.5, metadata=param("a dummy method's own knob", unit="1", range=(0.5, 4.0)))


class _Dummy(Mppi):
    name = "dummy"
    config_type = _DummyConfig


@pytest.fixture
def dummy(monkeypatch):
    monkeypatch.setitem(REGISTRY, "dummy", Method(_Dummy, lambda budget: {"num_samples": budget // 2}))
    yield "dummy"


def test_registered_method_reaches_the_controllers_and_the_bench(dummy):
    assert controllers.METHODS[-1] == "dummy" and controllers.CONTROLLERS["dummy"] is _Dummy
    assert isinstance(controllers.make_controller("dummy", gain=2.0), _Dummy)
    assert method_settings("dummy", 256, seed=3) == {"sample_budget": 256, "seed": 3, "num_samples": 128}
    assert method_settings("dummy", 256, overrides={"dummy.gain": 3.0})["gain"] == 3.0
    record = describe("dummy", 256)
    assert record["config"]["gain"] == 1.5 and record["rollouts_per_step"] == 129


def test_registered_method_reaches_the_ros_parameters(dummy):
    by_name = {s.name: s for s in param_specs()}
    spec = by_name["dummy.gain"]
    assert (spec.default, spec.low, spec.high, spec.unit) == (1.5, 0.5, 4.0, "1")
    assert spec.description == "dummy: a dummy method's own knob" and spec.rebuild
    assert by_name["dummy.include_nominal"].default is False and "dummy.num_samples" in by_name
    assert "dummy" in by_name["method"].description and "dummy" in by_name["method"].choices
    assert "dummy.gain" in default_values()
    with pytest.raises(ValueError, match="outside"):
        check_value(spec, 5.0)
    settings = settings_from_values({"method": "dummy", "dummy.gain": 2.5, "horizon": 40})
    assert isinstance(settings.controller, _DummyConfig)
    assert (settings.controller.gain, settings.controller.horizon) == (2.5, 40)
    assert "`dummy.gain`" in markdown_table()
    nav = Navigator(settings)
    assert isinstance(nav.controller, _Dummy)


def test_registry_names_match_the_controllers():
    for name, entry in REGISTRY.items():
        assert entry.controller.name == name and entry.config is entry.controller.config_type


def test_bench_settings_come_from_the_registry(monkeypatch):
    """The rules moved out of bench/settings.py unchanged (values at both sides of UGE's switch)."""
    assert method_settings("uge", 512) == {"sample_budget": 512, "seed": 0, "num_particles": 6, "iterations": 8,
                                           "mppi_samples": 126}
    assert method_settings("uge", 2048)["num_particles"] == 16 and method_settings("uge", 2048)["mppi_samples"] == 512
    assert method_settings("mog_mppi", 512)["num_components"] == 16
    assert method_settings("svmpc", 512)["num_particles"] == 16
    assert method_settings("mppi", 512) == {"sample_budget": 512, "seed": 0}
    monkeypatch.setitem(REGISTRY, "svmpc", Method(controllers.Svmpc, lambda budget: {"num_particles": 4}))
    assert method_settings("svmpc", 512)["num_particles"] == 4


# -- the docs table ------------------------------------------------------------------------------
def test_docs_table_is_current():
    """docs/parameters.md is `uge-mpc param table`'s output (regenerate it after editing metadata)."""
    assert (ROOT / "docs/parameters.md").read_text() == markdown_table()


def test_docs_table_rows():
    table = markdown_table()
    rows = [line for line in table.splitlines() if line.startswith("| `")]
    assert len(rows) == len(param_specs()) + len(params.simulator_specs())  # the controller's, the simulator's
    assert "| `vehicle.v_max` | float | 4.0 | [0.01, 20.0] | m/s | rebuild | highest commanded speed (m/s) |" in rows
    assert "| `local_map.resolution` | float | 0.1 | [0.01, 1.0] | m | live | cell size (m) |" in rows
    assert any(r.startswith("| `threads` | int | the cores available | [1, 1024] |") and "read-only" in r for r in rows)


def test_param_table_command_prints_the_table(capsys):
    from uge_mpc_ros import cli

    assert cli.main(["param", "table"]) == 0
    assert capsys.readouterr().out == markdown_table()
    assert cli.main(["param", "get"]) == 2  # the node verbs still need a node
    assert "needs a node name" in capsys.readouterr().err


def test_float_parameters_take_integers_and_refuse_strings():
    assert settings_from_values({"vehicle.v_max": 3}).vehicle.v_max == 3.0
    assert isinstance(settings_from_values({"cost.lambda_dist": 5}).cost.lambda_dist, float)
    with pytest.raises(ValueError, match="vehicle.v_max: expected a number"):
        settings_from_values({"vehicle.v_max": "fast"})
    assert math.isclose(settings_from_values({"noise_std_steer": 0.2}).controller.noise_std[1], 0.2)
