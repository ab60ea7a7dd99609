"""PNG figures of the benchmarks: trajectories per method over each world (paper Figs. 4 and 6)
and success-rate / time bar charts. Everything is drawn from results.json records alone."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from ..world import World, resolve_world_path
from .plots import METHOD_COLOURS, draw_world, save
from .tables import METHOD_NAMES

GOAL_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def load_world(trials: list[dict], name: str) -> World | None:
    """The shipped world of that name, else the file recorded with the trials."""
    for candidate in [name] + [t.get("world_file") for t in trials if t["world"] == name]:
        if not candidate:
            continue
        try:
            return World.load(resolve_world_path(candidate))
        except ValueError:
            continue
    return None


def _worlds(trials: list[dict]) -> list[str]:
    return list(dict.fromkeys(t["world"] for t in trials))


def _methods(trials: list[dict], methods: Sequence[str]) -> list[str]:
    present = {t["method"] for t in trials}
    return [m for m in methods if m in present]


def to_trajectories(trials: list[dict], methods: Sequence[str], out_dir: Path) -> list[Path]:
    """Per world: one panel per method, each goal's solutions in a colour, failures dashed."""
    import matplotlib.pyplot as plt

    paths = []
    for name in _worlds(trials):
        world = load_world(trials, name)
        ms = _methods([t for t in trials if t["world"] == name], methods)
        if world is None or not ms:
            continue
        fig, axes = plt.subplots(1, len(ms), figsize=(4.2 * len(ms), 3.6), squeeze=False)
        for ax, m in zip(axes[0], ms):
            draw_world(ax, world)
            rows = [t for t in trials if t["world"] == name and t["method"] == m]
            for t in rows:
                xy = np.asarray(t["path"])
                colour = GOAL_COLOURS[t["goal_index"] % len(GOAL_COLOURS)]
                ax.plot(xy[:, 0], xy[:, 1], color=colour, linewidth=0.9,
                        linestyle="-" if t["success"] else "--", alpha=0.8 if t["success"] else 0.45)
            sr = np.mean([t["success"] for t in rows]) if rows else 0.0
            ax.set_title(f"{METHOD_NAMES.get(m, m)}: success {sr:.2f}", fontsize=10)
            ax.tick_params(labelsize=7)
        fig.suptitle(f"Trajectory optimisation in {name} (solid: success, dashed: failure; colour = goal)")
        paths.append(save(fig, Path(out_dir) / f"to_trajectories_{name}.png"))
    return paths


def mpc_trajectories(trials: list[dict], methods: Sequence[str], out_dir: Path) -> list[Path]:
    """Per world: one panel per method with the driven paths; x = collision, o = time limit."""
    import matplotlib.pyplot as plt

    paths = []
    for name in _worlds(trials):
        world = load_world(trials, name)
        ms = _methods([t for t in trials if t["world"] == name], methods)
        if world is None or not ms:
            continue
        fig, axes = plt.subplots(1, len(ms), figsize=(3.6 * len(ms), 3.8), squeeze=False)
        for ax, m in zip(axes[0], ms):
            draw_world(ax, world)
            rows = [t for t in trials if t["world"] == name and t["method"] == m]
            colour = METHOD_COLOURS.get(m, "k")
            for t in rows:
                xy = np.asarray(t["path"]).reshape(-1, 2)
                if not len(xy):
                    continue
                ax.plot(xy[:, 0], xy[:, 1], color=colour, linewidth=0.9,
                        linestyle="-" if t["success"] else "--", alpha=0.8)
                if t["reason"] == "collision":
                    ax.plot(*xy[-1], marker="x", color="red", markersize=7, mew=2)
                elif t["reason"] == "time_limit":
                    ax.plot(*xy[-1], marker="o", color="black", markersize=4)
            ok = [t for t in rows if t["success"]]
            mean_t = f", {np.mean([t['sim_time_s'] for t in ok]):.1f} s" if ok else ""
            ax.set_title(f"{METHOD_NAMES.get(m, m)}: {len(ok)}/{len(rows)}{mean_t}", fontsize=10)
            ax.tick_params(labelsize=7)
        fig.suptitle(f"MPC in {name}, unknown map (dashed: failure; x collision, o time limit)")
        paths.append(save(fig, Path(out_dir) / f"mpc_trajectories_{name}.png"))
    return paths


def _bars(ax, groups: list[str], methods: list[str], values: dict, ylabel: str) -> None:
    width = 0.8 / max(len(methods), 1)
    x = np.arange(len(groups))
    for k, m in enumerate(methods):
        ys = [values.get((g, m)) for g in groups]
        ax.bar(x + (k - (len(methods) - 1) / 2) * width, [np.nan if y is None else y for y in ys], width,
               color=METHOD_COLOURS.get(m, "k"), label=METHOD_NAMES.get(m, m))
    ax.set_xticks(x, groups, fontsize=8)
    ax.set_ylabel(ylabel)


def to_bars(summary: dict, methods: Sequence[str], out_dir: Path) -> Path:
    """Success rate and mean time per goal, one row of panels per world."""
    import matplotlib.pyplot as plt

    worlds = sorted({w for w, _, _ in summary}, key=lambda w: (w != "to_open", w))
    ms = [m for m in methods if any(k[2] == m for k in summary)]
    fig, axes = plt.subplots(len(worlds), 2, figsize=(13, 3.2 * len(worlds)), squeeze=False)
    for row, w in enumerate(worlds):
        goals = [g for (ww, g, _) in summary if ww == w]
        goals = list(dict.fromkeys(goals))
        labels = [f"({g[0]:g},{g[1]:g})" for g in goals]
        sr = {(lab, m): summary[(w, g, m)]["sr"] for lab, g in zip(labels, goals) for m in ms if (w, g, m) in summary}
        tm = {(lab, m): summary[(w, g, m)]["time"] for lab, g in zip(labels, goals) for m in ms if (w, g, m) in summary}
        _bars(axes[row, 0], labels, ms, sr, f"{w}: success rate")
        axes[row, 0].set_ylim(0, 1.05)
        _bars(axes[row, 1], labels, ms, tm, f"{w}: mean CPU time (s)")
    axes[0, 0].legend(fontsize=8, ncol=len(ms), loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)
    fig.suptitle("Trajectory optimisation: success rate and time to the first success (successes only)", y=1.02)
    return save(fig, Path(out_dir) / "to_bars.png")


def mpc_bars(summary: dict, methods: Sequence[str], out_dir: Path) -> Path:
    import matplotlib.pyplot as plt

    worlds = sorted({w for w, _ in summary if w != "all"}) + ["all"]
    ms = [m for m in methods if ("all", m) in summary]
    fig, axes = plt.subplots(1, 2, figsize=(13, 3.4))
    sr = {(w, m): summary[(w, m)]["sr"] for w in worlds for m in ms if (w, m) in summary}
    tm = {(w, m): summary[(w, m)]["time"] for w in worlds for m in ms if (w, m) in summary}
    _bars(axes[0], worlds, ms, sr, "success rate")
    axes[0].set_ylim(0, 1.05)
    _bars(axes[1], worlds, ms, tm, "mean arrival time (s)")
    axes[0].legend(fontsize=8, ncol=len(ms), loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)
    fig.suptitle("MPC in unknown worlds: success rate and arrival time (successes only)", y=1.04)
    return save(fig, Path(out_dir) / "mpc_bars.png")


def failure_pictures(trials: list[dict], methods: Sequence[str], out_dir: Path, kind: str) -> list[Path]:
    """One picture per failure mode (method x reason): every failed path of that mode, drawn over
    the world of its first occurrence; ``kind`` is 'to' or 'mpc' (file name prefix)."""
    import matplotlib.pyplot as plt

    modes: dict = {}
    for t in trials:
        if not t["success"]:
            modes.setdefault((t["method"], t["reason"]), []).append(t)
    paths = []
    for m in methods:
        for (method, reason), rows in sorted(modes.items()):
            if method != m:
                continue
            name = rows[0]["world"]
            world = load_world(trials, name)
            if world is None:
                continue
            same = [t for t in rows if t["world"] == name]
            fig, ax = plt.subplots(figsize=(5, 4.2))
            draw_world(ax, world, goals=kind == "mpc")
            for t in same:
                xy = np.asarray(t["path"]).reshape(-1, 2)
                ax.plot(xy[:, 0], xy[:, 1], color=METHOD_COLOURS.get(m, "k"), linewidth=0.9, alpha=0.7)
                ax.plot(*xy[-1], marker="x" if reason == "collision" else "o", color="red", markersize=6)
                if kind == "to":
                    ax.add_patch(plt.Circle(t["goal"], 0.25, color="tab:red", alpha=0.5))
            where = ", ".join(sorted({f"({t['goal'][0]:g},{t['goal'][1]:g})" for t in same})) if kind == "to" else ""
            ax.set_title(f"{METHOD_NAMES.get(m, m)}: {reason} in {name} {where}\n"
                         f"{len(same)} of the {len(rows)} '{reason}' failures shown", fontsize=9)
            paths.append(save(fig, Path(out_dir) / f"{kind}_failure_{m}_{reason}.png"))
    return paths
