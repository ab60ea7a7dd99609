"""The controller node's parameters, generated from the metadata of the core's config fields.

Every tunable is a field of a config dataclass (``NavigatorSettings`` and what it holds, the
selected method's config from the method registry, and :class:`NodeParams` below) whose
``field(metadata=param(...))`` (``uge_mpc_ros/param_meta.py``) gives its description, unit,
range or choices and whether a change rebuilds the controller. The table (names, defaults,
ranges), the ROS descriptors, the offline checks and the docs table (``uge-mpc param table``,
docs/parameters.md) are generated from it, so nothing is written twice.

The table is plain Python so that bag replay can rebuild a navigator from the parameter values a
node published, without rclpy. Validation is the core's: :func:`settings_from_values` builds the
configs and lets their ``ValueError`` (including the budget arithmetic of ``BudgetError``)
through, and the node returns that text as the reason.
"""

from __future__ import annotations

import math
from dataclasses import MISSING, Field, dataclass, field, fields
from functools import lru_cache
from typing import Any, Iterator, Mapping, get_type_hints

import numpy as np

from ..controllers import REGISTRY, SamplerConfig, make_config, methods
from ..kernels import available_cores
from ..navigator import NavigatorSettings
from ..param_meta import Group, Internal, Param, meta_of, param

Value = bool | int | float | str | tuple

_BIG = 1e6


@dataclass(frozen=True)
class NodeParams:
    """Parameters of the node itself (not part of the navigator settings)."""

    goal_x: float = field(default=0.0, metadata=param(
        "goal x in the odom frame (m); used when goal_enabled", unit="m", range=(-_BIG, _BIG)))
    goal_y: float = field(default=0.0, metadata=param(
        "goal y in the odom frame (m); used when goal_enabled", unit="m", range=(-_BIG, _BIG)))
    goal_enabled: bool = field(default=False, metadata=param(
        "drive to (goal_x, goal_y); /goal_pose sets all three"))
    visualize: bool = field(default=False, metadata=param("publish ~/candidates (MarkerArray) and ~/plan (Path)"))
    publish_costmap: bool = field(default=False, metadata=param("publish ~/costmap (OccupancyGrid)"))
    costmap_every: int = field(default=5, metadata=param(
        "publish the costmap every N cycles", unit="cycles", range=(1, 1000)))
    diagnostics: bool = field(default=True, metadata=param(
        "publish per-cycle diagnostics on /diagnostics (the 1 Hz summary always)"))
    autostart: bool = field(default=True, metadata=param(
        "configure and activate at startup (false: wait for a lifecycle manager)", read_only=True))
    watchdog_timeout: float = field(default=0.3, metadata=param(
        "steady-clock time (s) without a control cycle after which zero commands are sent until cycles resume "
        "(ROS clock stopped, cycle stalled)", unit="s", range=(0.05, 10.0)))
    threads: int = field(default=available_cores(), metadata=param(
        "threads of the compiled kernels (default: the cores available to the process; capped at those); plans "
        "are identical for any value; applied at configure", range=(1, 1024), read_only=True,
        doc_default="the cores available"))
    scan_deskew: bool = field(default=True, metadata=param(
        "fuse each part of a scan from the pose at its time (LaserScan.time_increment; the stamp is the first "
        "beam's); false: from the pose at the stamp (a driver whose time_increment is wrong)"))
    scan_time_reversed: bool = field(default=False, metadata=param(
        "the driver lists each scan's beams last measured first although its time_increment is positive "
        "(Slamtec sllidar_ros2 / rplidar_ros with inverted false): deskew runs their times backwards"))
    base_frame: str = field(default="base_link", metadata=param(
        "frame of the odometry pose (rear axle): the LiDAR mount is looked up in TF as base_frame -> scan frame",
        read_only=True))


@dataclass(frozen=True)
class ParamSpec:
    name: str
    default: Value
    description: str
    low: float | None = None  # inclusive range for int / float parameters
    high: float | None = None
    read_only: bool = False
    unit: str = ""
    choices: tuple[str, ...] = ()  # the values a str parameter takes (descriptor and docs; the core checks)
    rebuild: bool = False  # a change builds a new controller (warm start kept where the shapes allow)
    section: str = ""  # the config it belongs to (docs table)
    doc_default: str | None = None


# -- the walk over the config tree ------------------------------------------------------------------
@dataclass(frozen=True)
class _Entry:
    """One parameter-bearing field of a config class, as named in the table."""

    field: Field
    meta: Param
    name: str
    description: str


def _default(f: Field) -> Any:
    return f.default_factory() if f.default is MISSING else f.default


def _nested(cls: type, f: Field) -> type:
    return get_type_hints(cls)[f.name]


def _where(cls: type) -> str:
    return f"`{cls.__name__}` ({cls.__module__.replace('.', '/')}.py)"


def _common_names() -> set[str]:
    """Controller fields named at the top level (the same parameter whatever the method)."""
    return {f.name for f in fields(SamplerConfig)
            if isinstance(meta_of(SamplerConfig, f.name), Param) and not meta_of(SamplerConfig, f.name).per_method}


def _entries(cls: type, prefix: str, method: str | None = None) -> Iterator[_Entry]:
    """The Param fields of ``cls`` (groups excluded); ``method``: cls is that method's config,
    whose own and per-method fields are named "<method>.<field>"."""
    common = _common_names() if method is not None else set()
    for f in fields(cls):
        meta = meta_of(cls, f.name)
        if not isinstance(meta, Param):
            continue
        if meta.name is not None:
            name, text = meta.name, meta.text()
        elif method is not None and f.name not in common:
            name, text = f"{method}.{f.name}", f"{method}: {meta.text()}"
        else:
            name, text = prefix + f.name, meta.text()
        yield _Entry(f, meta, name, text)


def _specs_of(cls: type, prefix: str, rebuild: bool, section: str) -> Iterator[ParamSpec]:
    entries = {e.field.name: e for e in _entries(cls, prefix)}
    for f in fields(cls):  # in field order
        meta = meta_of(cls, f.name)
        if isinstance(meta, Group) and meta.per_method:
            yield from _controller_specs(prefix + meta.prefix, meta.rebuild)
        elif isinstance(meta, Group):
            yield from _specs_of(_nested(cls, f), prefix + meta.prefix, meta.rebuild, _where(_nested(cls, f)))
        elif f.name in entries:
            yield from _spec(entries[f.name], _default(f), rebuild, section)


def _controller_specs(prefix: str, rebuild: bool) -> Iterator[ParamSpec]:
    common = _common_names()
    for e in _entries(SamplerConfig, prefix):
        if e.field.name in common:
            yield from _spec(e, _default(e.field), rebuild, _where(SamplerConfig) + ": every method")
    for name, entry in REGISTRY.items():
        cls = entry.config
        for e in _entries(cls, prefix, method=name):
            if e.field.name not in common:
                yield from _spec(e, _default(cls.__dataclass_fields__[e.field.name]), rebuild,
                                 f"{_where(cls)}: method {name}")


def _spec(e: _Entry, default: Any, rebuild: bool, section: str) -> Iterator[ParamSpec]:
    meta = e.meta
    rebuild = rebuild if meta.rebuild is None else meta.rebuild
    if meta.parts:  # one scalar parameter per component
        for i, part in enumerate(meta.parts):
            yield ParamSpec(part.name, default[i], part.text(), *(part.range or (None, None)), meta.read_only,
                            part.unit, (), rebuild, section)
        return
    low, high = meta.range or (None, None)
    yield ParamSpec(e.name, default, e.description, low, high, meta.read_only, meta.unit,
                    tuple(meta.choice_list() or ()), rebuild, section, meta.doc_default)


@lru_cache(maxsize=4)
def _table_for(registry: tuple) -> tuple[tuple[ParamSpec, ...], dict[str, ParamSpec]]:
    specs = (*_specs_of(NavigatorSettings, "", False, _where(NavigatorSettings)),
             *_specs_of(NodeParams, "", False, _where(NodeParams) + ": the node itself"))
    by_name: dict[str, ParamSpec] = {}
    for s in specs:
        if s.name in by_name:
            raise RuntimeError(f"parameter {s.name} is generated twice ({by_name[s.name].section}, {s.section})")
        by_name[s.name] = s
    return specs, by_name


def _table() -> tuple[tuple[ParamSpec, ...], dict[str, ParamSpec]]:
    return _table_for(tuple(REGISTRY.items()))  # a method registered later is picked up


def param_specs() -> tuple[ParamSpec, ...]:
    """Every parameter of the node, generated from the config metadata and the method registry."""
    return _table()[0]


def __getattr__(name: str):
    # SPECS and SPEC_BY_NAME are read from the current registry.
    if name == "SPECS":
        return _table()[0]
    if name == "SPEC_BY_NAME":
        return _table()[1]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def default_values() -> dict[str, Value]:
    return {s.name: s.default for s in _table()[0]}


def check_value(spec: ParamSpec, value: Any) -> Value:
    """Type and range check of one value as the ROS descriptors do it (for offline use)."""
    default = spec.default
    if isinstance(default, bool):
        ok = isinstance(value, (bool, np.bool_))
    elif isinstance(default, int):
        ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    elif isinstance(default, float):
        ok = isinstance(value, (int, float, np.floating)) and not isinstance(value, bool)
        value = float(value) if ok else value
    elif isinstance(default, str):
        ok = isinstance(value, str)
    else:
        ok = isinstance(value, (list, tuple, np.ndarray)) and all(isinstance(v, (int, float)) for v in value)
        value = tuple(float(v) for v in value) if ok else value
    if not ok:
        raise ValueError(f"parameter {spec.name}: expected {type(default).__name__}, got {value!r}")
    if spec.low is not None and not (spec.low <= value <= spec.high):  # also refuses NaN
        raise ValueError(f"parameter {spec.name}={value!r} is outside [{spec.low}, {spec.high}]")
    return value


def settings_from_values(values: Mapping[str, Any]) -> NavigatorSettings:
    """Build and validate the navigator settings; missing names take their defaults."""
    values = _upgrade_legacy(values)
    specs, by_name = _table()
    v = {**{s.name: s.default for s in specs}, **values}
    unknown = sorted(set(values) - set(by_name))
    if unknown:
        raise ValueError(f"unknown parameter(s): {', '.join(unknown)}")
    method = v["method"]
    if method not in REGISTRY:
        raise ValueError(f"method={method!r}: choose one of {', '.join(methods())}")
    return _build(NavigatorSettings, "", v, method)


def _build(cls: type, prefix: str, v: Mapping[str, Any], method: str, controller: bool = False) -> Any:
    """An instance of config ``cls`` from the flat values (its validation runs on construction)."""
    kwargs: dict[str, Any] = {}
    entries = {e.field.name: e for e in _entries(cls, prefix, method if controller else None)}
    for f in fields(cls):  # in field order: a nested config is validated where it stands
        meta = meta_of(cls, f.name)
        if isinstance(meta, Group) and meta.per_method:
            kwargs[f.name] = _build(REGISTRY[method].config, prefix + meta.prefix, v, method, controller=True)
        elif isinstance(meta, Group):
            kwargs[f.name] = _build(_nested(cls, f), prefix + meta.prefix, v, method)
        elif f.name in entries and entries[f.name].meta.parts:
            kwargs[f.name] = tuple(float(v[p.name]) for p in entries[f.name].meta.parts)
        elif f.name in entries:
            kwargs[f.name] = _coerce(entries[f.name].name, v[entries[f.name].name], _default(f))
    if controller:
        return make_config(method, **kwargs)
    return cls(**kwargs)


def _coerce(name: str, value: Any, default: Any) -> Any:
    value = _plain(value)
    if isinstance(default, float) and not isinstance(default, bool):
        if isinstance(value, str) or value is None:
            raise ValueError(f"parameter {name}: expected a number, got {value!r}")
        if isinstance(value, int) and not isinstance(value, bool):
            value = float(value)  # YAML and ROS integers given for a double
    return value


# What the controllers did before issue 10 changed their defaults (replay of older bags).
_LEGACY_DEFAULTS = {"log_mppi.lognormal": "textbook", "mog_mppi.init": "spread", "svmpc.prior": "mixture",
                    "uge.selection": "hellinger_sum"}


def _upgrade_legacy(values: Mapping[str, Any]) -> dict[str, Any]:
    """Bags recorded before issue 10 carry ``include_nominal`` as one parameter for every method:
    it becomes ``<method>.include_nominal`` of the method they ran, and the settings those bags
    cannot name take their old behaviour, so replay reproduces them (SV-MPC's executed plan
    changed too and cannot be restored: its old bags replay with the scored particle)."""
    values = dict(values)
    if "include_nominal" in values:
        legacy = values.pop("include_nominal")
        method = values.get("method", _table()[1]["method"].default)
        values.setdefault(f"{method}.include_nominal", legacy)
        for name, old in _LEGACY_DEFAULTS.items():
            values.setdefault(name, old)
    return values


def goal_from_values(values: Mapping[str, Any]) -> np.ndarray | None:
    v = {**default_values(), **values}
    if not v["goal_enabled"]:
        return None
    goal = np.array([v["goal_x"], v["goal_y"]], dtype=float)
    if not np.isfinite(goal).all():
        raise ValueError(f"goal ({v['goal_x']}, {v['goal_y']}) must be finite")
    return goal


# A cycle may start up to half a period late on a loaded machine (its timer does not queue):
# a watchdog shorter than this would zero the command between ordinary cycles.
WATCHDOG_PERIODS = 1.5


# The local map is rebuilt into a costmap every cycle: 1000 x 1000 cells took ~0.33 s per cycle on
# the shared development machine; 20,000 x 20,000 (size 200 m at 0.01 m) would be 1.6 GB per layer.
MAX_MAP_CELLS_PER_SIDE = 2000


def check_node_values(values: Mapping[str, Any]) -> None:
    """ValueError for node parameters that are invalid only together (with each other or with
    the navigator's)."""
    v = {**default_values(), **values}
    cells = math.ceil(float(v["local_map.size"]) / float(v["local_map.resolution"]))
    if cells > MAX_MAP_CELLS_PER_SIDE:
        raise ValueError(f"local_map.size={v['local_map.size']:g} m at local_map.resolution={v['local_map.resolution']:g} m "
                         f"is {cells} x {cells} cells, more than {MAX_MAP_CELLS_PER_SIDE} per side (memory and "
                         f"cycle time): use a coarser resolution or a smaller window")
    period = 1.0 / float(v["control_rate"])
    if float(v["watchdog_timeout"]) < WATCHDOG_PERIODS * period - 1e-9:
        raise ValueError(f"watchdog_timeout={v['watchdog_timeout']:g} s is shorter than {WATCHDOG_PERIODS:g} control "
                         f"periods ({WATCHDOG_PERIODS * period:.3f} s at control_rate={v['control_rate']:g} Hz): the "
                         f"watchdog would zero the command between ordinary cycles")


def safety_notes(values: Mapping[str, Any]) -> list[str]:
    """Settings that are valid but leave a safety check off or weaker than it looks."""
    v = {**default_values(), **values}
    notes = []
    if float(v["safety_time"]) <= 0.0:
        notes.append("collision monitor is OFF (safety_time 0): commands are not checked against the map")
    elif float(v["watchdog_timeout"]) > float(v["safety_time"]) + 1e-9:
        notes.append(f"watchdog_timeout {v['watchdog_timeout']:g} s is longer than safety_time {v['safety_time']:g} s: "
                     f"a command held through a stalled cycle outlives its collision check")
    if not v["vehicle.actuator_limits"]:
        notes.append("vehicle.actuator_limits is false: plans and commands ignore the actuator's rate limits")
    if float(v["cost.lambda_obs"]) == 0.0 or float(v["cost.c_collided"]) == 0.0:
        notes.append(f"obstacle cost is OFF or a collision is free (cost.lambda_obs {v['cost.lambda_obs']:g}, "
                     f"cost.c_collided {v['cost.c_collided']:g}): plans may drive into obstacles, only the "
                     f"collision monitor stops")
    return notes


# The parameters an operator must hear about when they change on a running vehicle.
SAFETY_PREFIXES = ("vehicle.", "local_map.")
SAFETY_NAMES = frozenset({"safety_time", "stale_timeout", "watchdog_timeout", "control_rate", "goal_approach",
                          "odom_history", "lidar_offset", "lidar_y", "lidar_yaw", "lidar_upside_down", "scan_deskew",
                          "scan_time_reversed", "latency_compensation", "recovery_reverse", "recovery_speed",
                          "recovery_time", "recovery_steer", "recovery_on_hold", "cost.lambda_obs", "cost.c_collided",
                          "cost.lambda_monitor"})


def is_safety_parameter(name: str) -> bool:
    return name in SAFETY_NAMES or name.startswith(SAFETY_PREFIXES)


def parse_assignment(text: str) -> tuple[str, Value]:
    """``name:=value`` or ``name=value`` (as on the command line) -> checked (name, value)."""
    import yaml

    sep = ":=" if ":=" in text else "="
    name, _, raw = text.partition(sep)
    name = name.strip()
    by_name = _table()[1]
    if name not in by_name:
        raise ValueError(f"unknown parameter {name!r}")
    return name, check_value(by_name[name], yaml.safe_load(raw))


def _plain(value: Any) -> Any:
    """ROS arrays come as array.array / lists: the dataclasses want tuples of floats."""
    if isinstance(value, (list, tuple)) or type(value).__name__ == "array":
        return tuple(float(x) for x in value)
    if isinstance(value, np.generic):
        return value.item()
    return value


def descriptor(spec: ParamSpec):
    """The rcl_interfaces ParameterDescriptor of a spec (imported lazily: replay needs no ROS)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType

    types = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
             float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING,
             tuple: ParameterType.PARAMETER_DOUBLE_ARRAY}
    d = ParameterDescriptor(name=spec.name, type=types[type(spec.default)], description=spec.description,
                            read_only=spec.read_only)
    if spec.low is not None and isinstance(spec.default, float):
        d.floating_point_range = [FloatingPointRange(from_value=float(spec.low), to_value=float(spec.high), step=0.0)]
    elif spec.low is not None and isinstance(spec.default, int) and not isinstance(spec.default, bool):
        d.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=1)]
    if spec.choices:
        d.additional_constraints = f"one of: {', '.join(spec.choices)}"
    return d


def ros_value(value: Value) -> Value:
    """A value as rclpy declares it (tuples become lists)."""
    return list(value) if isinstance(value, tuple) else value


# -- the docs table ---------------------------------------------------------------------------------
_DOC_HEAD = """# Parameters of `uge_mpc_node`

Generated from the metadata of the config fields (`uge_mpc_ros/param_meta.py`; the method list from
`controllers.REGISTRY`) by `.venv/bin/uge-mpc param table > docs/parameters.md`: edit the field's
`metadata=param(...)`, not this file (`test/test_param_meta.py` fails while it is stale). Ranges are
inclusive and enforced by the ROS descriptors; every change is then validated by building the core
configuration (the node returns its `ValueError` as the refusal reason) and applied at the next cycle.
*rebuild*: the change builds a new controller (its warm start kept when the horizon and model_dt are
unchanged); *read-only*: taken at startup (`threads`: at configure). The vehicle values are in
`config/uge_mpc.yaml`.
"""


def _doc_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if len(repr(value)) <= 8 else f"{value:.6g}"
    if isinstance(value, tuple):
        return "[" + ", ".join(_doc_value(v) for v in value) + "]"
    if isinstance(value, str):
        return f"`{value}`" if value else '`""`'
    return str(value)


_SIM_DOC_HEAD = """
# Parameters of `fake_lidar_node`

The simulator (`ros/fake_lidar_node.py`), generated from the same kind of metadata on the fields of
`FakeLidarParams` and its groups (`uge_mpc_ros/sim/fake_lidar_config.py`). Every parameter is
read-only (taken at startup). Ranges and choices are checked by the node at startup, not by the ROS
descriptors (so that it refuses with its own reason and exits 2); the `lidar.*`, `vehicle.*` and
`plant.*` values are validated by `LidarConfig`, `VehicleConfig` and `PlantConfig`, whose limits
are not repeated here.
"""


def simulator_specs() -> tuple[ParamSpec, ...]:
    """fake_lidar_node's parameters (all read-only), for the docs table."""
    from dataclasses import replace

    from ..sim.fake_lidar_config import FakeLidarParams

    return tuple(replace(s, read_only=True) for s in _specs_of(FakeLidarParams, "", False, _where(FakeLidarParams)))


def markdown_table() -> str:
    """docs/parameters.md: one table per config, in declaration order; the controller node's, then the
    simulator's."""
    out = [_DOC_HEAD]
    _doc_tables(out, param_specs())
    out.append(_SIM_DOC_HEAD)
    _doc_tables(out, simulator_specs())
    return "\n".join(out) + "\n"


def _doc_tables(out: list[str], specs: tuple[ParamSpec, ...]) -> None:
    section = None
    for s in specs:
        if s.section != section:
            section = s.section
            out.append(f"\n## {section}\n\n| parameter | type | default | range / choices | unit | changes | description |"
                       "\n|---|---|---|---|---|---|---|")
        if s.choices:
            allowed = ", ".join(f"`{c}`" for c in s.choices)
        elif s.low is not None:
            allowed = f"[{_doc_value(s.low)}, {_doc_value(s.high)}]"
        else:
            allowed = ""
        changes = "read-only" if s.read_only else "rebuild" if s.rebuild else "live"
        default = s.doc_default if s.doc_default is not None else _doc_value(s.default)
        cells = (f"`{s.name}`", type(s.default).__name__, default, allowed, s.unit, changes, s.description)
        out.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
