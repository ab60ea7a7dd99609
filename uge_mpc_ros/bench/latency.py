"""Latency of one full control step per method and budget, in a realistic scene.

The scene is the rolling LiDAR costmap of an MPC world at a few poses along the way to the
goal; each controller is warm-started by a few MPC steps before timing, then every timed call
is a full ``step`` (rollouts, costmap queries, covariance propagation, separation, update).
"""

from __future__ import annotations

import gc
import math
import platform
import time
from dataclasses import dataclass

import numpy as np

from ..controllers import METHODS, make_controller
from ..cost import CostConfig
from ..dynamics import VehicleConfig
from ..lidar import LidarConfig, simulate_scan
from ..local_map import RollingCostmap
from ..world import World, resolve_world_path
from .settings import method_settings

# Poses along mpc_1 where the scene has obstacles in view (x, y, theta).
SCENE_POSES = ((2.0, 2.0, np.pi / 2), (5.0, 6.0, np.pi / 4), (9.0, 9.5, np.pi / 4), (14.0, 13.0, np.pi / 3))


@dataclass(frozen=True)
class LatencyConfig:
    methods: tuple[str, ...] = METHODS
    budgets: tuple[int, ...] = (512, 1024, 2048, 4096)
    horizon: int = 80
    repeat: int = 50
    warmup: int = 5
    world: str = "mpc_1"
    seed: int = 0
    # Seconds from the start of one timed step to the start of the next, as the node's control
    # timer spaces them (0.1 at 10 Hz); 0: back to back. A step that follows an idle gap can take
    # longer than one that follows another step (caches, idle vCPUs; docs/performance.md).
    period: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.period) and 0.0 <= self.period <= 10.0):
            raise ValueError(f"period={self.period!r} must be a number of seconds in [0, 10] (0: back to back)")


class Pacer:
    """Starts each timed step ``period`` seconds after the previous one started (a timer's spacing;
    a step longer than the period is followed at once). ``period`` 0: no waiting."""

    def __init__(self, period: float, clock=time.perf_counter, sleep=time.sleep) -> None:
        self.period, self.clock, self.sleep = period, clock, sleep
        self._next: float | None = None

    def wait(self) -> None:
        if self.period <= 0.0:
            return
        now = self.clock()
        if self._next is not None and now < self._next:
            self.sleep(self._next - now)
            now = self.clock()
        self._next = now + self.period


def scene(world_name: str) -> tuple[World, list[tuple[np.ndarray, object]]]:
    """(world, [(pose, costmap)]) with the rolling costmap built from simulated scans."""
    world = World.load(resolve_world_path(world_name))
    lidar = LidarConfig()
    scenes = []
    for pose in SCENE_POSES:
        pose = np.asarray(pose, float)
        local = RollingCostmap()
        local.update(pose, simulate_scan(world, pose, lidar, None), lidar.angle_min, lidar.angle_increment,
                     lidar.range_min, lidar.range_max, lidar.mount)
        scenes.append((pose, local.costmap()))
    return world, scenes


def summarise(samples_s: list[float]) -> dict[str, float]:
    ms = np.asarray(samples_s) * 1e3
    return {"median_ms": float(np.median(ms)), "p90_ms": float(np.percentile(ms, 90)),
            "p99_ms": float(np.percentile(ms, 99)), "max_ms": float(ms.max()), "n": int(ms.size)}


def time_method(method: str, budget: int, cfg: LatencyConfig, world: World, scenes) -> dict[str, float]:
    controller = make_controller(method, VehicleConfig(), CostConfig(),
                                 **{**method_settings(method, budget, cfg.seed), "horizon": cfg.horizon})
    goal = world.goals[0]
    samples: list[float] = []
    per_scene = max(1, cfg.repeat // len(scenes))
    pacer = Pacer(cfg.period)  # the warm-up steps too: each timed step then follows a period's gap
    for pose, costmap in scenes:
        controller.reset()
        for _ in range(cfg.warmup):
            pacer.wait()
            controller.step(pose, costmap, goal)
        gc.collect()
        for _ in range(per_scene):
            pacer.wait()
            start = time.perf_counter()
            plan = controller.step(pose, costmap, goal)
            samples.append(time.perf_counter() - start)
            assert plan.rollouts <= budget
    return summarise(samples)


def run_latency(cfg: LatencyConfig, progress=None) -> dict:
    world, scenes = scene(cfg.world)
    results: dict[str, dict[str, dict[str, float]]] = {}
    for method in cfg.methods:
        results[method] = {}
        for budget in cfg.budgets:
            results[method][str(budget)] = time_method(method, budget, cfg, world, scenes)
            if progress:
                progress(method, budget, results[method][str(budget)])
    for method in cfg.methods:
        for budget in cfg.budgets:
            entry = results[method][str(budget)]
            base = results.get("mppi", {}).get(str(budget))
            entry["ratio_to_mppi"] = entry["median_ms"] / base["median_ms"] if base else float("nan")
    from .. import kernels

    return {
        "config": {"methods": list(cfg.methods), "budgets": list(cfg.budgets), "horizon": cfg.horizon,
                   "repeat": cfg.repeat, "warmup": cfg.warmup, "world": cfg.world, "seed": cfg.seed,
                   "period": cfg.period},
        "machine": machine_description(),
        "numba": kernels.HAVE_NUMBA,
        "threading": threading_description(),
        "results": results,
    }


def horizon_scaling(cfg: LatencyConfig, horizons: tuple[int, ...], budget: int) -> dict:
    """Median step time per method and horizon at one budget: {method: {horizon: median_ms}}."""
    world, scenes = scene(cfg.world)
    out: dict[str, dict[str, float]] = {}
    for method in cfg.methods:
        out[method] = {}
        for horizon in horizons:
            sub = LatencyConfig(cfg.methods, (budget,), horizon, cfg.repeat, cfg.warmup, cfg.world, cfg.seed,
                                cfg.period)
            out[method][str(horizon)] = time_method(method, budget, sub, world, scenes)["median_ms"]
    return out


def plot_scaling(report: dict, path) -> None:
    """Median step time against budget (and against horizon when measured)."""
    import matplotlib.pyplot as plt

    from .plots import METHOD_COLOURS, save

    panels = 2 if "horizon_scaling" in report else 1
    fig, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4), squeeze=False)
    ax = axes[0, 0]
    for method, per_budget in report["results"].items():
        budgets = sorted(int(b) for b in per_budget)
        ax.plot(budgets, [per_budget[str(b)]["median_ms"] for b in budgets], "o-",
                color=METHOD_COLOURS.get(method), label=method)
    ax.axhline(100, color="red", linestyle=":", label="10 Hz period")
    ax.set(xlabel="sample budget (rollouts per step)", ylabel="median step time (ms)",
           title=f"horizon {report['config']['horizon']} steps", xscale="log", yscale="log")
    ax.legend(fontsize=8)
    if panels == 2:
        scaling = report["horizon_scaling"]
        ax = axes[0, 1]
        for method, per_h in scaling["medians"].items():
            hs = sorted(int(h) for h in per_h)
            ax.plot(hs, [per_h[str(h)] for h in hs], "o-", color=METHOD_COLOURS.get(method), label=method)
        ax.set(xlabel="horizon (steps of 0.05 s)", ylabel="median step time (ms)",
               title=f"budget {scaling['budget']}")
        ax.legend(fontsize=8)
    save(fig, path)


def threading_description() -> dict[str, object]:
    """What decides the kernels' thread launches in this process (docs/performance.md, "Threads")."""
    import os

    from .. import kernels

    layer = None
    if kernels.HAVE_NUMBA:
        try:
            layer = kernels.numba.threading_layer()
        except ValueError:  # no parallel region launched yet
            layer = None
    return {"threads": kernels.get_threads(), "adaptive": kernels.adaptive, "layer": layer,
            "OMP_WAIT_POLICY": os.environ.get("OMP_WAIT_POLICY"), "GOMP_SPINCOUNT": os.environ.get("GOMP_SPINCOUNT")}


def machine_description() -> dict[str, str]:
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    import os

    return {"cpu": model, "cores": str(os.cpu_count()), "python": platform.python_version(),
            "numpy": np.__version__, "date": time.strftime("%Y-%m-%d")}


def format_table(report: dict) -> str:
    lines = [f"{'method':<10} {'budget':>6} {'median':>8} {'p90':>8} {'p99':>8} {'max':>8} {'x MPPI':>7}"]
    for method, per_budget in report["results"].items():
        for budget, r in per_budget.items():
            lines.append(f"{method:<10} {budget:>6} {r['median_ms']:8.2f} {r['p90_ms']:8.2f} "
                         f"{r['p99_ms']:8.2f} {r['max_ms']:8.2f} {r['ratio_to_mppi']:7.2f}")
    return "\n".join(lines)
