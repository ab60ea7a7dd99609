"""Paper Table I: trajectory optimisation from the straight warm start to each goal of a world.

Per trial: the true world as a lethal-outside costmap, ``CostConfig(lambda_obs=50)``, the
straight 0.5 m/s nominal, up to ``max_iters`` iterations at the full budget without moving
the robot (``trajopt.optimise_to_goal``). Success: the noise-free nominal reaches the goal
region without collision. The same trial seed is used for every method and goal.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
import numpy as np

from ..controllers import METHODS, make_controller
from ..cost import CostConfig
from ..costmap import Costmap
from ..dynamics import VehicleConfig
from ..trajopt import TO_SETTINGS, TO_VEHICLE, optimise_to_goal
from ..world import World, resolve_world_path
from .settings import describe, method_settings

TO_LAMBDA_OBS = 50.0  # the paper's trajectory-optimisation weight (MPC uses 1e3)
KEY_FIELDS = ("method", "world", "goal", "seed")
DEFAULT_WORLDS = ("to_open", "to_cluttered")


@dataclass(frozen=True)
class ToBenchConfig:
    worlds: tuple[str, ...] = DEFAULT_WORLDS  # names or paths
    methods: tuple[str, ...] = METHODS
    trials: int = 10
    budget: int = 2048
    max_iters: int = 100
    seed: int = 0
    overrides: dict = field(default_factory=dict)  # --set KEY=VALUE for every method
    goals: tuple[int, ...] = ()  # only these goal indices of each world (default all)

    def __post_init__(self) -> None:
        if self.trials < 1 or self.max_iters < 1:
            raise ValueError(f"trials ({self.trials}) and max-iters ({self.max_iters}) must be >= 1")
        for m in self.methods:
            method_settings(m, self.budget, overrides=self.overrides)  # unknown method or impossible budget: fail now

    def meta(self) -> dict:
        return {
            "benchmark": "to", "budget": self.budget, "max_iters": self.max_iters,
            "trials": self.trials, "seed": self.seed, "lambda_obs": TO_LAMBDA_OBS,
            "vehicle": TO_VEHICLE.__dict__, "to_settings": TO_SETTINGS,
            "overrides": self.overrides,
            "methods": {m: describe(m, self.budget, self.overrides) for m in self.methods},
        }


def trial_seed(base: int, trial: int) -> int:
    return base + trial


def specs(config: ToBenchConfig) -> list[dict]:
    out = []
    from .runner import world_entries

    entries = [(path, world_set, World.load(path)) for path, world_set in world_entries(config.worlds)]
    most = max(len(w.goals) for _, _, w in entries)
    unknown = sorted(g for g in set(config.goals) if not 0 <= g < most)
    if unknown:  # before: no trial for them, exit 0 and an empty table
        counts = ", ".join(f"{w.name} 0-{len(w.goals) - 1}" for _, _, w in entries)
        raise ValueError(f"--goals {' '.join(map(str, unknown))}: no world has such a goal (0-based indices: {counts})")
    for path, world_set, world in entries:
        for goal_index, goal in enumerate(world.goals):
            if config.goals and goal_index not in config.goals:
                continue
            for method in config.methods:
                for trial in range(config.trials):
                    out.append({
                        "method": method, "world": world.name, "world_file": str(path.resolve()),
                        "goal": [float(goal[0]), float(goal[1])], "goal_index": goal_index,
                        "trial": trial, "seed": trial_seed(config.seed, trial),
                        "budget": config.budget, "max_iters": config.max_iters,
                        "overrides": config.overrides,
                        **({"world_set": world_set} if world_set else {}),
                    })
    return out


@lru_cache(maxsize=8)
def _world_and_map(world_file: str) -> tuple[World, Costmap]:
    world = World.load(world_file)
    return world, Costmap.from_world(world, VehicleConfig())


def run_trial(spec: dict) -> dict:
    """One trial (module-level so worker processes can run it)."""
    world, costmap = _world_and_map(spec["world_file"])
    vehicle = TO_VEHICLE
    settings = {**TO_SETTINGS, **method_settings(spec["method"], spec["budget"], seed=spec["seed"],
                                                 overrides=spec.get("overrides"))}
    controller = make_controller(spec["method"], vehicle, CostConfig(lambda_obs=TO_LAMBDA_OBS), **settings)
    cpu_start = time.process_time()  # CPU time: far less sensitive than wall time to a shared machine
    result = optimise_to_goal(controller, costmap, world.start, np.asarray(spec["goal"]), spec["max_iters"])
    cpu_s = time.process_time() - cpu_start
    plan = result.plan
    return {
        **{k: spec[k] for k in ("method", "world", "world_file", "goal", "goal_index", "trial", "seed",
                                "budget")},
        **({"world_set": spec["world_set"]} if "world_set" in spec else {}),  # pooled in the table
        "success": bool(result.success),
        "iterations": int(result.iterations),
        "wall_s": round(float(result.wall_s), 4),
        "cpu_s": round(float(cpu_s), 4),
        "reason": "goal" if result.success else ("collision" if plan.collided else "max_iters"),
        "rollouts_max": int(result.rollouts_max),
        "final_cost": round(float(plan.cost), 2),
        "path": np.round(plan.states[:, :2], 3).tolist(),  # the solution (or last nominal)
    }


def summarise(trials: list[dict]) -> dict:
    """(world, goal, method) -> {n, sr, time, iters}: times and iterations over successes only.

    The worlds of one ``--worlds`` folder are pooled under their set's name (``<folder>/*``)."""
    groups: dict = {}
    for t in trials:
        groups.setdefault((t.get("world_set") or t["world"], tuple(t["goal"]), t["method"]), []).append(t)
    out = {}
    for key, rows in sorted(groups.items(), key=lambda kv: kv[1][0]["goal_index"]):
        ok = [r for r in rows if r["success"]]
        out[key] = {
            "goal_index": rows[0]["goal_index"], "n": len(rows), "sr": len(ok) / len(rows),
            "wall": float(np.mean([r["wall_s"] for r in ok])) if ok else None,
            # the table's time: CPU seconds of the trial's process (wall time on an unloaded core)
            "time": float(np.mean([r.get("cpu_s", r["wall_s"]) for r in ok])) if ok else None,
            "times": [r.get("cpu_s", r["wall_s"]) for r in ok],  # the table's median and IQR
            "iters": float(np.mean([r["iterations"] for r in ok])) if ok else None,
        }
    return out



def report(data: dict, out_dir: Path, methods: tuple[str, ...] = METHODS, figures: bool = True) -> list[Path]:
    """table.md (and PNGs) from results data."""
    from .paired import paired_table
    from .tables import METHOD_NAMES, to_iterations_table, to_table

    trials = data["trials"]
    summary = summarise(trials)
    meta = data.get("meta", {})
    text = [
        "# Table I: trajectory optimisation (ours / paper in brackets)",
        "",
        f"Budget {meta.get('budget')} rollouts per iteration, at most {meta.get('max_iters')} iterations, "
        f"{len(trials)} trials. Cells: success rate [95 % Wilson interval] (successes/trials) / median time "
        "(s, interquartile range) to the first success, successes only; the paper's cells: rate / mean time; "
        "time = CPU time of the trial's process (single-threaded: the wall time on an unloaded core; the "
        "machine was shared, so wall times below are inflated by other load).",
        "",
        to_table(summary, methods),
        "",
        "Paired against UGE-MPC on the trials of the same world, goal and seed (two-sided exact McNemar):",
        "",
        paired_table(trials, methods, pair=("world", "goal", "seed"), by=("goal",), names=METHOD_NAMES),
        "",
        "Mean wall-clock time (s) to the first success (successes only):",
        "",
        to_iterations_table(summary, methods, field="wall", digits=2),
        "",
        "Mean iterations to the first success (successes only):",
        "",
        to_iterations_table(summary, methods),
        "",
    ]
    from .runner import write_report

    def draw(folder: Path) -> list[Path]:
        from .figures import failure_pictures, to_bars, to_trajectories

        return (to_trajectories(trials, methods, folder) + [to_bars(summary, methods, folder)]
                + failure_pictures(trials, methods, folder, "to"))

    return write_report(out_dir, text, draw if figures else None)


def main(config: ToBenchConfig, out_dir: Path, jobs: int = 1, resume: bool = False, figures: bool = True,
         run_meta: dict | None = None) -> dict:
    from .runner import run_and_report

    meta = {**config.meta(), **(run_meta or {})}
    return run_and_report(specs(config), run_trial, out_dir, KEY_FIELDS, meta, report, config.methods, jobs, resume,
                          figures, desc="bench to", compare_meta=("budget", "max_iters", "overrides"))
