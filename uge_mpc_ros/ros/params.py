"""The controller node's parameters: one table, mapped onto the core's dataclass configs.

The table (names, defaults, descriptions, ranges) is plain Python so that bag replay can rebuild
a navigator from the parameter values a node published, without rclpy. Defaults come from the
dataclasses themselves, so the core stays the single source of truth. Validation is the core's:
:func:`settings_from_values` builds the configs and lets their ``ValueError`` (including the
budget arithmetic of ``BudgetError``) through, and the node returns that text as the reason.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Mapping

import numpy as np

from ..controllers import METHODS, SamplerConfig, controller_class, make_config
from ..cost import GOAL_DISTANCES, CostConfig
from ..costmap import InflationConfig
from ..dynamics import VehicleConfig
from ..kernels import available_cores
from ..local_map import LocalMapConfig
from ..navigator import NavigatorConfig, NavigatorSettings
from ..progress import ProgressConfig

Value = bool | int | float | str | tuple


@dataclass(frozen=True)
class ParamSpec:
    name: str
    default: Value
    description: str
    low: float | None = None  # inclusive range for int / float parameters
    high: float | None = None
    read_only: bool = False


_BIG = 1e6
# Common controller fields: parameter name -> (field, description, low, high)
_COMMON = {
    "horizon": ("horizon", "planning horizon in model steps", 2, 400),
    "model_dt": ("dt", "model time step of the rollouts (s); the control period may be longer", 0.005, 1.0),
    "sample_budget": ("sample_budget", "rollouts the controller may spend per cycle", 1, 100000),
    "temperature": ("temperature", "softmax temperature lambda of the sample weights", 1e-9, _BIG),
    "noise_std_v": (None, "std of the speed perturbations (m/s)", 1e-6, 20.0),
    "noise_std_steer": (None, "std of the steering perturbations (rad)", 1e-6, 1.5),
    "noise_space": ("noise_space", "perturbations i.i.d. per step ('control') or a random walk ('rate')", None, None),
    "seed": ("seed", "seed of the controller's random generator (replay reproduces a run from it)", 0, 2**31 - 1),
}
# Method-specific fields: field -> (description, low, high); names are "<method>.<field>".
_METHOD_FIELDS = {
    "include_nominal": ("the unperturbed sequence is one of the weighted samples (default: as the "
                        "method's reference code does)", None, None),
    "lognormal": ("log-normal factor: 'authors' (log-MPPI_ros's effective parameters) or 'textbook'", None, None),
    "init": ("initial components: 'range' (cover the control range) or 'spread' (N(nominal, Sigma_u))", None, None),
    "prior": ("SVGD prior: 'none' or 'mixture' (on the shifted particles)", None, None),
    "selection": ("candidate kept per particle: 'hellinger' (the method), 'random' or 'euclidean' "
                  "(equal-budget ablations), 'hellinger_sum' (the ranking before issue 10)", None, None),
    "num_samples": ("MPPI samples per cycle; 0 fills the budget", 0, 100000),
    "ln_mean": ("mean of the log-normal noise factor", 1e-6, 100.0),
    "ln_variance": ("variance of the log-normal noise factor", 0.0, 100.0),
    "num_components": ("mixture components", 1, 1000),
    "samples_per_component": ("samples per component; 0 fills the budget", 0, 100000),
    "num_particles": ("particles (UGE: including the nominal)", 1, 1000),
    "samples_per_particle": ("samples per particle; 0 fills the budget", 0, 100000),
    "step_size": ("SVGD step size epsilon", 0.0, 100.0),
    "prior_std_scale": ("prior component std as a multiple of the sampling noise", 1e-6, 100.0),
    "iterations": ("separation iterations K per cycle", 0, 100),
    "candidates_per_particle": ("candidates per particle and iteration; 0 fits the budget", 0, 100000),
    "mppi_samples": ("samples of the final MPPI update around the best particle", 1, 100000),
    "process_noise": ("diagonal of the process noise Q [m^2, m^2, rad^2] for the covariances", None, None),
    "separation": ("run the uncertainty-guided separation (False: ablation)", None, None),
    "persistent": ("UGE: the last cycle's separated particles, shifted, start the next separation", None, None),
    "refine": ("UGE: MPPI samples around the cheapest particle ('best', Alg. 2) or, when an explored "
               "particle is the cheapest, split with the warm start ('best_and_nominal')", None, None),
}
_VEHICLE = {
    "wheelbase": ("wheelbase L (m); yaw rate = v tan(delta) / L", 0.01, 10.0),
    "length": ("footprint length (m)", 0.01, 20.0),
    "width": ("footprint width (m)", 0.01, 10.0),
    "footprint_offset": ("footprint centre ahead of the rear axle (m)", -10.0, 10.0),
    "v_min": ("lowest commanded speed (m/s); < 0 needs allow_reverse", -20.0, 20.0),
    "v_max": ("highest commanded speed (m/s)", 0.01, 20.0),
    "max_steer": ("steering limit (rad)", 0.01, 1.5),
    "allow_reverse": ("allow negative speeds", None, None),
    "max_accel": ("ESC: largest speed increase (m/s^2); every plan and command obeys it", 1e-3, 100.0),
    "max_decel": ("ESC: largest speed decrease of ordinary stops and plans (m/s^2)", 1e-3, 100.0),
    "max_steer_rate": ("steering servo: largest steering rate (rad/s)", 1e-3, 100.0),
    "emergency_decel": ("braking of the collision monitor and the e-stop only (m/s^2), >= max_decel", 1e-3, 100.0),
    "actuator_limits": ("apply the rate limits (False: the paper's ideal actuator; never on a vehicle)", None, None),
}
_COST = {
    "lambda_obs": ("weight of the obstacle cost (MPC: 1e3)", 0.0, 1e9),
    "lambda_dist": ("weight of the distance to the goal", 0.0, 1e9),
    "lambda_u": ("weight of the control-rate regulariser", 0.0, 1e9),
    "c_collided": ("obstacle cost of a collided state (latched)", 0.0, 1e9),
    "goal_distance": ("distance to the goal in the cost: 'euclidean' (the paper's) or 'geodesic' "
                      "(cost-to-go through the local costmap)", None, None),
}
_LOCAL_MAP = {
    "size": ("edge of the robot-centred window (m)", 1.0, 200.0),
    "resolution": ("cell size (m)", 0.01, 1.0),
    "hit_log_odds": ("log-odds added for a return", 1e-3, 10.0),
    "miss_log_odds": ("log-odds added along a ray (negative)", -10.0, -1e-3),
    "min_log_odds": ("lower clamp of the evidence", -100.0, 0.0),
    "max_log_odds": ("upper clamp of the evidence", 0.0, 100.0),
    "occupied_log_odds": ("evidence above which a cell is an obstacle", -100.0, 100.0),
    "clear_on_no_return": ("a beam without return clears its ray up to range_max", None, None),
}
_INFLATION = {
    "inflation_radius": ("clearance (m) beyond which the footprint cost is 0", 0.0, 10.0),
    "cost_scaling": ("decay rate (1/m) of the cost with clearance", 0.0, 100.0),
    "inscribed_cost": ("cost at zero clearance (collision is 1)", 0.0, 1.0),
}
_NAVIGATOR = {
    "control_rate": ("control cycles per second (Hz); a change restarts the timer; the period (the time a "
                     "command is held) must not exceed stale_timeout nor safety_time when > 0", 2.0, 100.0),
    "stale_timeout": ("odometry or scans older than this (s) give a zero command", 0.01, 10.0),
    "latency_compensation": ("predict the pose from the odometry stamp to the cycle time", None, None),
    "lidar_offset": ("LiDAR ahead of the rear axle (m); used only while TF gives no valid base -> laser", -10.0, 10.0),
    "lidar_y": ("LiDAR left of the rear axle (m); used only while TF gives no valid base -> laser", -10.0, 10.0),
    "lidar_yaw": ("LiDAR heading in the base frame (rad); used only while TF gives no valid base -> laser", -6.3, 6.3),
    "lidar_upside_down": ("LiDAR mounted upside down (mirrored beams); used only while TF gives no valid "
                          "base -> laser", None, None),
    "safety_time": ("collision monitor: brake at emergency_decel if the command held this long (s), then "
                    "braked to a stop, hits a mapped obstacle; 0 = off", 0.0, 5.0),
    "goal_approach": ("cap the speed at sqrt(2 max_decel d) so that a stop ends at the goal", None, None),
    "goal_tolerance": ("a goal moved less than this (m) is the same goal (goal in force and reached latch kept)", 0.0, 10.0),
    "goal_yaw_tolerance": ("a /goal_pose turned less than this (rad) is the same goal", 0.0, 3.14159),
    "odom_history": ("odometry kept (s) to look up the pose of each scan; >= stale_timeout", 0.01, 60.0),
    "recovery_after": ("s of persistent no_solution before backing up (or 'stuck'); 0 = never", 0.0, 60.0),
    "recovery_time": ("s of backing up per recovery (needs vehicle.allow_reverse)", 0.01, 10.0),
    "recovery_speed": ("backing-up speed of a recovery (m/s)", 0.01, 5.0),
    "recovery_attempts": ("recoveries per goal before the status is 'stuck'", 0, 100),
}
_PROGRESS = {  # progress.py; names "progress.<field>"
    "required_distance": ("progress checker: the distance to the goal (straight line) must fall by this (m) ...",
                          1e-3, 100.0),
    "time_allowance": ("... within this time (s), else the cycle reports no_progress", 0.1, 600.0),
    "explore_gain": ("while no_progress holds, the controller's sampling noise x this (1 = no reaction)", 1.0, 10.0),
    "switch_to_geodesic": ("from the first no_progress until the goal changes, the cost uses the geodesic "
                           "cost-to-go (when cost.goal_distance is euclidean)", None, None),
}
# Parameters of the node itself (not part of the navigator settings).
NODE_PARAMS = (
    ParamSpec("goal_x", 0.0, "goal x in the odom frame (m); used when goal_enabled", -_BIG, _BIG),
    ParamSpec("goal_y", 0.0, "goal y in the odom frame (m); used when goal_enabled", -_BIG, _BIG),
    ParamSpec("goal_enabled", False, "drive to (goal_x, goal_y); /goal_pose sets all three", None, None),
    ParamSpec("visualize", False, "publish ~/candidates (MarkerArray) and ~/plan (Path)"),
    ParamSpec("publish_costmap", False, "publish ~/costmap (OccupancyGrid)"),
    ParamSpec("costmap_every", 5, "publish the costmap every N cycles", 1, 1000),
    ParamSpec("diagnostics", True, "publish per-cycle diagnostics on /diagnostics (the 1 Hz summary always)"),
    ParamSpec("autostart", True, "configure and activate at startup (false: wait for a lifecycle manager)",
              read_only=True),
    ParamSpec("watchdog_timeout", 0.3, "steady-clock time (s) without a control cycle after which zero "
              "commands are sent until cycles resume (ROS clock stopped, cycle stalled)", 0.05, 10.0),
    ParamSpec("threads", available_cores(), "threads of the compiled kernels (default: the cores available "
              "to the process; capped at those); plans are identical for any value; applied at configure",
              1, 1024, read_only=True),
    ParamSpec("base_frame", "base_link", "frame of the odometry pose (rear axle): the LiDAR mount is "
              "looked up in TF as base_frame -> scan frame", read_only=True),
)


# Common fields whose default differs per method: one "<method>.<field>" parameter each.
_PER_METHOD_COMMON = ("include_nominal",)


def _method_field_types() -> dict[str, list[str]]:
    """method -> its own fields (beyond SamplerConfig, plus the per-method common ones)."""
    common = {f.name for f in fields(SamplerConfig)} - set(_PER_METHOD_COMMON)
    return {m: [f.name for f in fields(controller_class(m).config_type) if f.name not in common]
            for m in METHODS}


def _specs() -> tuple[ParamSpec, ...]:
    base = SamplerConfig.__dataclass_fields__
    specs = [ParamSpec("method", "uge", f"controller: one of {', '.join(METHODS)}")]
    for name, (field_name, desc, lo, hi) in _COMMON.items():
        if field_name is None:  # the two noise_std components
            default = base["noise_std"].default[0 if name.endswith("_v") else 1]
        else:
            default = base[field_name].default
        specs.append(ParamSpec(name, default, desc, lo, hi))
    for method, names in _method_field_types().items():
        cls = controller_class(method).config_type
        for f in names:
            desc, lo, hi = _METHOD_FIELDS[f]
            specs.append(ParamSpec(f"{method}.{f}", cls.__dataclass_fields__[f].default, f"{method}: {desc}", lo, hi))
    for group, table, cls in (("vehicle", _VEHICLE, VehicleConfig), ("cost", _COST, CostConfig),
                              ("local_map", _LOCAL_MAP, LocalMapConfig),
                              ("local_map", _INFLATION, InflationConfig), ("progress", _PROGRESS, ProgressConfig)):
        for f, (desc, lo, hi) in table.items():
            specs.append(ParamSpec(f"{group}.{f}", cls.__dataclass_fields__[f].default, desc, lo, hi))
    specs.append(ParamSpec("goal_radius", CostConfig.goal_radius, "goal reached within this distance (m)", 1e-3, 100.0))
    for f, (desc, lo, hi) in _NAVIGATOR.items():
        specs.append(ParamSpec(f, NavigatorConfig.__dataclass_fields__[f].default, desc, lo, hi))
    specs.extend(NODE_PARAMS)
    return tuple(specs)


SPECS: tuple[ParamSpec, ...] = _specs()
SPEC_BY_NAME: dict[str, ParamSpec] = {s.name: s for s in SPECS}


def default_values() -> dict[str, Value]:
    return {s.name: s.default for s in SPECS}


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
    v = {**default_values(), **values}
    unknown = sorted(set(values) - set(SPEC_BY_NAME))
    if unknown:
        raise ValueError(f"unknown parameter(s): {', '.join(unknown)}")
    method = v["method"]
    if method not in METHODS:
        raise ValueError(f"method={method!r}: choose one of {', '.join(METHODS)}")
    common = {f: _plain(v[n]) for n, (f, *_rest) in _COMMON.items() if f is not None}
    common["noise_std"] = (float(v["noise_std_v"]), float(v["noise_std_steer"]))
    own = {f: _plain(v[f"{method}.{f}"]) for f in _method_field_types()[method]}
    controller = make_config(method, **common, **own)
    vehicle = VehicleConfig(**{f: _plain(v[f"vehicle.{f}"]) for f in _VEHICLE})
    cost = CostConfig(**{f: v[f"cost.{f}"] if f == "goal_distance" else float(v[f"cost.{f}"]) for f in _COST},
                      goal_radius=float(v["goal_radius"]))
    inflation = InflationConfig(**{f: float(v[f"local_map.{f}"]) for f in _INFLATION})
    local_map = LocalMapConfig(**{f: _plain(v[f"local_map.{f}"]) for f in _LOCAL_MAP}, inflation=inflation)
    progress = ProgressConfig(**{f: _plain(v[f"progress.{f}"]) if f == "switch_to_geodesic"
                                 else float(v[f"progress.{f}"]) for f in _PROGRESS})
    navigator = NavigatorConfig(**{f: _plain(v[f]) for f in _NAVIGATOR}, progress=progress)
    return NavigatorSettings(method, controller, vehicle, cost, local_map, navigator)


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
        method = values.get("method", SPEC_BY_NAME["method"].default)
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


def parse_assignment(text: str) -> tuple[str, Value]:
    """``name:=value`` or ``name=value`` (as on the command line) -> checked (name, value)."""
    import yaml

    sep = ":=" if ":=" in text else "="
    name, _, raw = text.partition(sep)
    name = name.strip()
    if name not in SPEC_BY_NAME:
        raise ValueError(f"unknown parameter {name!r}")
    return name, check_value(SPEC_BY_NAME[name], yaml.safe_load(raw))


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
    if spec.name == "method":
        d.additional_constraints = f"one of: {', '.join(METHODS)}"
    if spec.name == "cost.goal_distance":
        d.additional_constraints = f"one of: {', '.join(GOAL_DISTANCES)}"
    return d


def ros_value(value: Value) -> Value:
    """A value as rclpy declares it (tuples become lists)."""
    return list(value) if isinstance(value, tuple) else value
