"""Paper Table II: closed-loop MPC in unknown worlds (LiDAR + rolling costmap), see ``sim``.

Per run: the controller with ``CostConfig()`` (lambda_obs = 1e3; ``--goal-distance geodesic``: the
cost-to-go through the local costmap instead of the straight line), the standing-still warm start,
control at 10 Hz over the 0.05 s model step, until the goal, a collision or the time limit.
Run k uses seed ``seed + k`` for the controller and the LiDAR, whatever the method.
``--set progress.<field>=V`` sets the navigator's progress checker (progress.py) instead of a
controller setting, ``--set cost.<field>=V`` a cost setting of every method (names as the node's;
``goal_distance`` and ``lambda_u`` have their own flags). Each trial records SPL against the feasibility search's shortest path and
the loop count (path_metrics.py).
``--params FILE`` (the node's params file, e.g. config/uge_mpc.yaml): every trial runs the
navigator the controller node builds from FILE (its own loader, ``settings_from_values``) with the
trial's method and seed, ``--set`` on top; the simulator keeps its model step, control rate and
LiDAR mount (a file that plans at another step or rate is refused), and the node-only parameters
(threads, diagnostics, watchdog, visualisation) play no part.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..controllers import METHODS
from ..command_stage import command_figures
from ..cost import CostConfig
from ..dynamics import VehicleConfig
from ..navigator import Navigator, NavigatorConfig, NavigatorSettings
from ..param_meta import meta_of, with_settings
from ..path_metrics import loop_count, path_length, shortest_reference, spl
from ..plant import PlantConfig
from ..progress import ProgressConfig
from ..sim import SimConfig, navigator_settings, simulate
from ..world import World, resolve_world_path
from .settings import describe, method_settings

KEY_FIELDS = ("method", "world", "seed")
DEFAULT_WORLDS = tuple(f"mpc_{k}" for k in range(1, 6))
# "truck": the vehicle's actuator limits in every controller and a plant with lag and rate limits;
# "ideal": the paper's setting, commands followed instantly and no limits in the controllers.
ACTUATORS = ("truck", "ideal")


# --set progress.<field>=V goes to the navigator's progress checker: the prefix is the progress
# group's (NavigatorConfig), the names, types and ranges are the ProgressConfig fields' metadata,
# so a new progress field is settable here without a change.
_PROGRESS = meta_of(NavigatorConfig, "progress").prefix
# --set vehicle.<field>=V changes the vehicle (another truck's geometry and limits: the planner's
# model, the plant, the footprint checks and the SPL reference alike), names as the node's.
_VEHICLE = meta_of(NavigatorSettings, "vehicle").prefix
# --set cost.<field>=V: a CostConfig field of every method (e.g. cost.geodesic_clearance=0.4).
_COST = meta_of(NavigatorSettings, "cost").prefix
_COST_FLAGS = {"goal_distance": "--goal-distance", "lambda_u": "--lambda-u"}


# Controller settings a trial sets itself (the simulator's model step; the hold from the control
# rate): a --set of them would be dropped silently, so it is refused.
_TRIAL_OWN = ("dt", "hold_steps")


def split_overrides(overrides: dict | None) -> tuple[dict, ProgressConfig]:
    """--set KEY=VALUE: (the controller settings, the navigator's ProgressConfig from progress.*);
    vehicle.* goes to :func:`actuator_setup`."""
    overrides = overrides or {}
    controller = {k: v for k, v in overrides.items() if not k.startswith((_PROGRESS, _VEHICLE, _COST))}
    own = sorted(k for k in controller if k.rpartition(".")[2] in _TRIAL_OWN)
    if own:
        raise ValueError(f"--set {', '.join(own)}: set by the simulator (model step {SimConfig().model_dt:g} s, "
                         f"each command held for the control period), not by --set")
    progress = {k: v for k, v in overrides.items() if k.startswith(_PROGRESS)}
    try:
        return controller, with_settings(ProgressConfig(), progress, _PROGRESS)
    except ValueError as exc:
        raise ValueError(f"--set: {exc}") from None


def cost_setup(goal_distance: str, lambda_u: float, overrides: dict | None = None) -> CostConfig:
    """Every method's CostConfig: the two flags' values, then the ``cost.*`` keys of ``overrides``."""
    values = {k: v for k, v in (overrides or {}).items() if k.startswith(_COST)}
    flagged = sorted(k for k in values if k[len(_COST):] in _COST_FLAGS)
    if flagged:
        raise ValueError(f"--set {', '.join(flagged)}: use {', '.join(_COST_FLAGS[k[len(_COST):]] for k in flagged)}")
    try:
        return with_settings(CostConfig(goal_distance=goal_distance, lambda_u=lambda_u), values, _COST)
    except ValueError as exc:
        raise ValueError(f"--set: {exc}") from None


def actuator_setup(actuator: str, overrides: dict | None = None) -> tuple[VehicleConfig, PlantConfig]:
    """(vehicle, plant) of ``actuator``, the vehicle with the ``vehicle.*`` keys of ``overrides``."""
    if actuator == "truck":
        vehicle, plant = VehicleConfig(), PlantConfig()
    elif actuator == "ideal":
        vehicle, plant = VehicleConfig(actuator_limits=False), PlantConfig.ideal()
    else:
        raise ValueError(f"actuator={actuator!r}: choose one of {', '.join(ACTUATORS)}")
    values = {k: v for k, v in (overrides or {}).items() if k.startswith(_VEHICLE)}
    try:
        return with_settings(vehicle, values, _VEHICLE), plant
    except ValueError as exc:
        raise ValueError(f"--set: {exc}") from None


@dataclass(frozen=True)
class MpcBenchConfig:
    worlds: tuple[str, ...] = DEFAULT_WORLDS
    methods: tuple[str, ...] = METHODS
    runs: int = 10
    budget: int = 2048
    time_limit: float = 60.0
    seed: int = 0
    overrides: dict = field(default_factory=dict)  # --set KEY=VALUE for every method
    actuator: str = "truck"
    goal_distance: str = "euclidean"  # CostConfig.goal_distance of every method (the paper's: euclidean)
    lambda_u: float = 0.0  # CostConfig.lambda_u of every method: the action regulariser (the paper's: 0)
    # --params FILE: the node's parameter values from FILE (params_file.load_node_params); every
    # trial then runs what the node builds from them (--set on top), and budget, goal_distance and
    # lambda_u must be the file's (from_params_file makes them so).
    params: dict | None = None
    params_file: str | None = None

    def __post_init__(self) -> None:
        if self.runs < 1:
            raise ValueError(f"runs ({self.runs}) must be >= 1")
        if self.params is not None:
            SimConfig(time_limit=self.time_limit)
            for m in self.methods:  # the node's loader: names, types, ranges, budget arithmetic
                nav = params_settings(self.params, self.overrides, m, 0, SimConfig())
            if (self.budget, self.goal_distance, self.lambda_u) != (
                    nav.controller.sample_budget, nav.cost.goal_distance, nav.cost.lambda_u):
                raise ValueError(f"budget {self.budget}, goal_distance {self.goal_distance!r}, lambda_u "
                                 f"{self.lambda_u:g} differ from the params file's (sample_budget "
                                 f"{nav.controller.sample_budget}, cost.goal_distance {nav.cost.goal_distance!r}, "
                                 f"cost.lambda_u {nav.cost.lambda_u:g}): set them in the file or with --set")
            _plant(self.actuator)  # validates the actuator
            return
        actuator_setup(self.actuator, self.overrides)  # validates the vehicle.* settings
        cost_setup(self.goal_distance, self.lambda_u, self.overrides)  # validates them and the cost.* settings
        SimConfig(time_limit=self.time_limit)  # validates the time limit
        controller, _progress = split_overrides(self.overrides)  # validates the progress.* settings
        for m in self.methods:
            method_settings(m, self.budget, overrides=controller)

    def meta(self) -> dict:
        sim = SimConfig(time_limit=self.time_limit)
        if self.params is not None:
            return self._params_meta(sim)
        return {
            "benchmark": "mpc", "budget": self.budget, "time_limit": self.time_limit, "runs": self.runs,
            "seed": self.seed, "lambda_obs": CostConfig().lambda_obs,
            "control_period": sim.control_period, "model_dt": sim.model_dt,
            "lidar": sim.lidar.__dict__, "local_map": {k: v for k, v in sim.local_map.__dict__.items()
                                                       if k != "inflation"},
            "inflation": sim.local_map.inflation.__dict__,
            "actuator": self.actuator,
            "goal_distance": self.goal_distance, "lambda_u": self.lambda_u,
            "vehicle": actuator_setup(self.actuator, self.overrides)[0].__dict__,
            "plant": actuator_setup(self.actuator, self.overrides)[1].__dict__,
            "overrides": self.overrides,
            "methods": {m: describe(m, self.budget, split_overrides(self.overrides)[0]) for m in self.methods},
            "progress": split_overrides(self.overrides)[1].__dict__,
        }

    def _params_meta(self, sim: SimConfig) -> dict:
        """What the trials ran with, from the params file: per method every config field."""
        from dataclasses import asdict

        built = {m: params_settings(self.params, self.overrides, m, 0, sim) for m in self.methods}
        first = built[self.methods[0]]
        plain = lambda v: list(v) if isinstance(v, tuple) else v  # noqa: E731 (JSON has no tuples)
        methods = {}
        for m, nav in built.items():
            used, arithmetic = nav.controller.rollouts_per_step()
            methods[m] = {"config": {k: plain(v) for k, v in asdict(nav.controller).items() if k != "seed"},
                          "rollouts_per_step": used, "arithmetic": arithmetic}
        return {
            "benchmark": "mpc", "budget": self.budget, "time_limit": self.time_limit, "runs": self.runs,
            "seed": self.seed, "params_file": self.params_file, "params": self.params,
            "control_period": sim.control_period, "model_dt": sim.model_dt, "lidar": sim.lidar.__dict__,
            "actuator": self.actuator, "goal_distance": self.goal_distance, "lambda_u": self.lambda_u,
            "navigator": asdict(first.navigator), "cost": asdict(first.cost), "local_map": asdict(first.local_map),
            "vehicle": asdict(first.vehicle), "plant": _plant(self.actuator).__dict__,
            "overrides": self.overrides, "methods": methods,
        }


def _plant(actuator: str) -> PlantConfig:
    return actuator_setup(actuator)[1]


# Navigator fields the simulator owns under --params: its LiDAR is mounted where SimConfig says,
# whatever the truck's file gives as the no-TF fallback mount.
def _sim_mount(sim: SimConfig) -> dict:
    return {"lidar_offset": sim.lidar.mount_x, "lidar_y": sim.lidar.mount_y, "lidar_yaw": sim.lidar.mount_yaw,
            "lidar_upside_down": False}


def params_settings(params: dict, overrides: dict | None, method: str, seed: int, sim: SimConfig) -> NavigatorSettings:
    """The navigator settings the node builds from ``params`` (a params file's values) with the
    ``--set`` ``overrides`` on top (the node's parameter names), running ``method`` with the
    controller seed ``seed``, in the simulator ``sim``; ValueError with the node's reason for a
    value it refuses, or for a model step or control rate that is not the simulator's."""
    from ..ros.params import settings_from_values

    values = {**params, **(overrides or {}), "method": method}
    try:
        nav = settings_from_values(values)
    except ValueError as exc:
        raise ValueError(f"--params: {exc}") from None
    if abs(nav.controller.dt - sim.model_dt) > 1e-12:
        raise ValueError(f"--params: model_dt={nav.controller.dt:g} s, but the simulator steps {sim.model_dt:g} s")
    if abs(nav.navigator.period - sim.control_period) > 1e-9:
        raise ValueError(f"--params: control_rate={nav.navigator.control_rate:g} Hz, but the simulator runs the "
                         f"controller every {sim.control_period:g} s ({1.0 / sim.control_period:g} Hz)")
    return replace(nav, controller=replace(nav.controller, seed=int(seed)),
                   navigator=replace(nav.navigator, **_sim_mount(sim)))


def from_params_file(path: str, **kwargs) -> MpcBenchConfig:
    """MpcBenchConfig of ``bench mpc --params FILE``: budget and cost from the file (with the
    ``overrides`` in ``kwargs`` on top)."""
    from ..params_file import load_node_params

    params = load_node_params(path)
    method = kwargs.get("methods", METHODS)[0]
    nav = params_settings(params, kwargs.get("overrides"), method, 0, SimConfig())
    return MpcBenchConfig(**kwargs, params=params, params_file=str(path), budget=nav.controller.sample_budget,
                          goal_distance=nav.cost.goal_distance, lambda_u=nav.cost.lambda_u)


def bench_vehicle(config: MpcBenchConfig) -> VehicleConfig:
    """The truck of every trial (plant geometry, SPL reference): the params file's, else the actuator's."""
    if config.params is not None:
        return params_settings(config.params, config.overrides, config.methods[0], 0, SimConfig()).vehicle
    return actuator_setup(config.actuator, config.overrides)[0]


def specs(config: MpcBenchConfig) -> list[dict]:
    """Ordered run-major, so an interrupted run leaves a balanced sample of every world and method."""
    from .runner import world_entries

    worlds = []
    vehicle = bench_vehicle(config)
    for path, world_set in world_entries(config.worlds, vehicle):  # files, names or folders of world files
        worlds.append((World.load(path).name, str(path.resolve()), {"world_set": world_set} if world_set else {}))
    return [{"method": method, "world": name, "world_file": file, "run": run, "seed": config.seed + run,
             "budget": config.budget, "time_limit": config.time_limit, "overrides": config.overrides,
             "actuator": config.actuator, "goal_distance": config.goal_distance, "lambda_u": config.lambda_u,
             **({"params": config.params} if config.params is not None else {}), **world_set}
            for run in range(config.runs) for name, file, world_set in worlds for method in config.methods]


@lru_cache(maxsize=8)
def _world(world_file: str) -> World:
    return World.load(world_file)


@lru_cache(maxsize=16)
def _reference(world_file: str, goal: int = 0, vehicle: VehicleConfig = VehicleConfig()) -> float | None:
    """SPL's l: the feasibility search's shortest path (the vehicle's geometry; ~0.1-0.7 s a world)."""
    return shortest_reference(_world(world_file), goal, vehicle)


def trial_setup(spec: dict) -> tuple[Navigator, VehicleConfig, SimConfig]:
    """The navigator, plant geometry and simulator settings of one trial."""
    if spec.get("params") is not None:
        sim = SimConfig(time_limit=spec["time_limit"], plant=_plant(spec.get("actuator", "truck")))
        nav = params_settings(spec["params"], spec.get("overrides"), spec["method"], spec["seed"], sim)
        return Navigator(nav), nav.vehicle, sim
    vehicle, plant = actuator_setup(spec.get("actuator", "truck"), spec.get("overrides"))
    controller, progress = split_overrides(spec.get("overrides"))
    settings = method_settings(spec["method"], spec["budget"], seed=spec["seed"], overrides=controller)
    sim = SimConfig(time_limit=spec["time_limit"], plant=plant)
    cost = cost_setup(spec.get("goal_distance", "euclidean"), spec.get("lambda_u", 0.0), spec.get("overrides"))
    nav = navigator_settings(spec["method"], settings, vehicle, cost, sim)
    return Navigator(replace(nav, navigator=replace(nav.navigator, progress=progress))), vehicle, sim


def run_trial(spec: dict) -> dict:
    world = _world(spec["world_file"])
    navigator, vehicle, sim = trial_setup(spec)
    result = simulate(world, navigator, vehicle, sim, seed=spec["seed"])
    # The driven path at the control rate (every substep-th plant state) plus the final state.
    xy = result.states[:: sim.substeps, :2]
    if len(result.states) % sim.substeps != 1:
        xy = np.vstack([xy, result.states[-1:, :2]])
    compute = result.compute_s
    driven = path_length(result.states)
    shortest = _reference(spec["world_file"], 0, vehicle)
    score = spl(result.success, driven, shortest)
    return {
        **{k: spec[k] for k in ("method", "world", "world_file", "run", "seed", "budget", "world_set") if k in spec},
        "success": bool(result.success),
        "reason": result.reason,
        "sim_time_s": round(result.sim_time_s, 3),
        "wall_s": round(result.wall_s, 3),
        "control_steps": result.control_steps,
        "compute_mean_s": round(float(compute.mean()), 4) if len(compute) else 0.0,
        "compute_max_s": round(float(compute.max()), 4) if len(compute) else 0.0,
        "goal_distance": round(result.goal_distance, 3),
        "path_length": round(driven, 3),
        "shortest_path_m": None if shortest is None else round(shortest, 3),
        "spl": None if score is None else round(score, 4),
        "loops": loop_count(result.states),  # times the driven path crosses itself
        "emergency_stops": result.emergency_stops,
        "no_progress_events": navigator.no_progress_events,
        **command_figures(result.commands, sim.control_period),
        "path": np.round(xy, 2).tolist(),
    }


def report(data: dict, out_dir: Path, methods: tuple[str, ...] = METHODS, figures: bool = True) -> list[Path]:
    from .paired import paired_table
    from .tables import METHOD_NAMES, mpc_path_table, mpc_summary, mpc_table

    trials = data["trials"]
    summary = mpc_summary(trials)
    meta = data.get("meta", {})
    compute = {}
    for m in methods:
        rows = [t for t in trials if t["method"] == m]
        if rows:
            compute[m] = (np.mean([t["compute_mean_s"] for t in rows]), max(t["compute_max_s"] for t in rows))
    text = [
        "# Table II: MPC in unknown worlds (ours, paper beside)",
        "",
        f"Budget {meta.get('budget')} rollouts per control step, time limit {meta.get('time_limit')} s, "
        f"{len(trials)} runs, goal distance {meta.get('goal_distance', 'euclidean')}. "
        "Cells: success rate [95 % Wilson interval] (successes/runs) / median arrival time (s, simulated; "
        "interquartile range), successes only; the paper's: rate / mean time.",
        "",
        mpc_table(summary, methods),
        "",
        "SPL (success weighted by path length, Anderson et al. 2018: S l / max(p, l), l the feasibility "
        "search's shortest forward path, world_check.py) is the mean over the n runs that have one (a "
        "failure counts 0). Loops: times the driven path crosses itself (path_metrics.py).",
        "",
        "Per world: SPL / loops per run / mean path length of the arrivals (m):",
        "",
        mpc_path_table(summary, methods),
        "",
        "Paired against UGE-MPC on the runs of the same world and seed (two-sided exact McNemar):",
        "",
        paired_table(trials, methods, names=METHOD_NAMES),
        "",
        "Controller compute per control step (mean / max over runs, s; the plant does not wait):",
        "",
        "| Method | mean | max |",
        "|---|---|---|",
        *[f"| {m} | {a:.3f} | {b:.3f} |" for m, (a, b) in compute.items()],
        "",
    ]
    from .runner import write_report

    def draw(folder: Path) -> list[Path]:
        from .figures import failure_pictures, mpc_bars, mpc_trajectories

        return (mpc_trajectories(trials, methods, folder) + [mpc_bars(summary, methods, folder)]
                + failure_pictures(trials, methods, folder, "mpc"))

    return write_report(out_dir, text, draw if figures else None)


def summary_json(summary: dict) -> dict:
    """``mpc_summary`` keyed "world/method" for results.json."""
    return {f"{world}/{method}": {k: v for k, v in row.items()} for (world, method), row in summary.items()}


def main(config: MpcBenchConfig, out_dir: Path, jobs: int = 1, resume: bool = False, figures: bool = True,
         run_meta: dict | None = None) -> dict:
    from .runner import RESULTS_FILE, run_and_report, save_results
    from .tables import mpc_summary

    meta = {**config.meta(), **(run_meta or {})}
    todo = specs(config)
    vehicle = bench_vehicle(config)
    for name, file in sorted({(s["world"], s["world_file"]) for s in todo}):
        if _reference(file, 0, vehicle) is None:  # a lab's own world: say so before its runs are scored as failures
            print(f"bench mpc: warning: {name} ({file}): the feasibility search (world_check.py) finds no forward "
                  f"path for the truck's footprint from the start to goal 0; every method may fail there, and its "
                  f"SPL is undefined", file=sys.stderr)
    data = run_and_report(todo, run_trial, out_dir, KEY_FIELDS, meta, report, config.methods, jobs, resume,
                          figures, desc="bench mpc",
                          compare_meta=("budget", "time_limit", "overrides", "actuator", "goal_distance", "lambda_u",
                                        "params"))
    data["summary"] = summary_json(mpc_summary(data["trials"]))  # the table's figures, beside the trials
    save_results(Path(out_dir) / RESULTS_FILE, data)
    return data
