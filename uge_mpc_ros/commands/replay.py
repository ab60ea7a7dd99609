"""``uge-mpc replay BAG``: re-run the controller on a recorded bag, offline and deterministic
(default), or publish the bag over DDS at its recorded pace (``--dds``)."""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np

from ..controllers import METHODS
from . import _threads


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("bag", type=Path, help="rosbag2 folder (mcap or sqlite3), its .mcap / .db3 file, or a ROS 1 .bag")
    p.add_argument("--scan-topic", default=None,
                   help="LaserScan topic (default /scan, else the bag's only LaserScan topic)")
    p.add_argument("--odom-topic", default=None,
                   help="Odometry topic (default /odom, else the only one; none: the pose from /tf)")
    p.add_argument("--odom-frame", default=None, help="odometry frame (default: the odometry's, else odom)")
    p.add_argument("--base-frame", default=None,
                   help="vehicle frame (default: the odometry's child frame, else base_link or base_footprint)")
    p.add_argument("--method", choices=METHODS, default=None, help="controller (default: the recorded one)")
    p.add_argument("--params", type=Path, default=None, metavar="FILE",
                   help="offline: the node's parameters from this ROS params file (what --ros-args --params-file "
                        "gives it, e.g. config/uge_mpc.yaml) in place of the recorded ones or the defaults; "
                        "--set on top")
    p.add_argument("--set", action="append", default=[], metavar="NAME:=VALUE",
                   help="override a recorded controller parameter (repeatable)")
    p.add_argument("--goal", type=float, nargs=2, default=None, metavar=("X", "Y"), help="replace the recorded goal")
    p.add_argument("--rate", type=float, default=None,
                   help="offline: cycle on a fixed grid at this rate (Hz) instead of the recorded cycles; "
                        "--dds: playback speed factor (default 1)")
    p.add_argument("--world", default=None, help="world to draw under the path (e.g. mpc_1)")
    p.add_argument("--out", type=Path, default=None, help="output folder (default out/replay/<bag name>)")
    p.add_argument("--per-cycle", action="store_true", help="print one line per cycle")
    p.add_argument("--dds", action="store_true", help="publish the bag's messages over DDS at the recorded pace")
    p.add_argument("--topics", nargs="+", default=None, help="--dds: only these topics")
    p.add_argument("--start", type=float, default=0.0, help="--dds: skip this many seconds of the bag")
    p.add_argument("--duration", type=float, default=None, help="--dds: stop after this many seconds of bag time")
    p.add_argument("--wait", type=float, default=0.0, help="--dds: wait up to this long for subscribers first")
    p.add_argument("--domain-id", type=int, default=None, help="--dds: ROS_DOMAIN_ID (default: the environment's, else 0)")
    _threads.add_argument(p)


def run(args: argparse.Namespace) -> int:
    _threads.apply(args)
    if not args.bag.exists():
        raise ValueError(f"bag {args.bag} not found")
    if args.dds and args.params is not None:
        raise ValueError("--params is for the offline replay; with --dds give the file to the controller node "
                         "(--ros-args --params-file FILE)")
    return play(args) if args.dds else offline(args)


def offline(args: argparse.Namespace) -> int:
    from ..params_file import load_node_params
    from ..ros.params import parse_assignment
    from ..ros.replay import Inputs, draw_replay, replay_bag

    # A log recorded without the node (someone else's) replays on the defaults unless told:
    # --params gives it the vehicle's file, as the node would have had.
    overrides = load_node_params(args.params) if args.params is not None else {}
    overrides.update(parse_assignment(a) for a in args.set)
    goal = None if args.goal is None else np.asarray(args.goal, float)
    if goal is not None and not np.isfinite(goal).all():
        raise ValueError(f"--goal {args.goal[0]} {args.goal[1]}: must be finite")
    world = None
    if args.world:  # before the replay (minutes for a long log) and before anything is written
        from ..world import World, resolve_world_path

        world = World.load(resolve_world_path(args.world))
    inputs = Inputs(args.scan_topic, args.odom_topic, args.odom_frame, args.base_frame)
    result = replay_bag(args.bag, args.method, overrides, goal, args.rate, inputs=inputs)
    for note in result.notes:  # what replay chose or assumed about the bag
        print(f"note: {note}")
    out = args.out or Path("out/replay") / args.bag.resolve().name
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for c in result.cycles:
        rec = c.recorded if c.recorded is not None else (np.nan, np.nan)
        rows.append({"t_s": (c.stamp_ns - result.cycles[0].stamp_ns) * 1e-9, "status": c.status,
                     "v": c.command[0], "delta": c.command[1], "recorded_v": rec[0], "recorded_delta": rec[1],
                     "compute_ms": c.compute_s * 1e3, "deadline_miss": int(c.deadline_miss),
                     "clearance_m": c.clearance, "rollouts": c.rollouts, "best_cost": c.best_cost,
                     "goal_distance_m": c.goal_distance})
        if args.per_cycle:
            r = rows[-1]
            print(f"{r['t_s']:7.2f} s {c.status:10s} v {r['v']:6.3f} delta {r['delta']:+.3f} | recorded "
                  f"v {r['recorded_v']:6.3f} delta {r['recorded_delta']:+.3f} | {r['compute_ms']:5.1f} ms "
                  f"clearance {r['clearance_m']:.2f} m")
    with open(out / "cycles.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    summary = result.summary()
    figure = draw_replay(result, out / "replay.png", world)
    summary["figure"] = str(figure)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(_format(summary))
    print(f"per cycle: {out / 'cycles.csv'}\nfigure: {figure}\nsummary: {out / 'summary.json'}")
    return 0


def _format(s: dict) -> str:
    def f(value, fmt="{:.3f}"):
        return "-" if value is None else fmt.format(value)

    return "\n".join([
        f"replay of {s['bag']} ({s['mode']}, {s['method']}): {s['cycles']} cycles "
        + ", ".join(f"{k} {v}" for k, v in s["statuses"].items()),
        f"commands: mean speed {f(s['speed_mean'])} m/s, max {f(s['speed_max'])} m/s, "
        f"max |steer| {f(s['steer_abs_max'])} rad",
        f"compute: median {f(s['compute_median_ms'], '{:.1f}')} ms, p99 {f(s['compute_p99_ms'], '{:.1f}')} ms, "
        f"max {f(s['compute_max_ms'], '{:.1f}')} ms; deadline misses {s['deadline_misses']}",
        f"min clearance (local costmap): {f(s['min_clearance_m'])} m",
        f"actuation: peak accel {f(s['peak_accel'], '{:.2f}')} m/s^2, decel {f(s['peak_decel'], '{:.2f}')} m/s^2, "
        f"steering rate {f(s['peak_steer_rate'], '{:.2f}')} rad/s, mean |steering change| "
        f"{f(s['mean_steer_change_deg'], '{:.2f}')} deg per cycle",
        f"scans fused {s['scans_fused']}; refusals: "
        + ("; ".join(f"{n} x {reason}" for reason, n in s["faults"].items()) or "none"),
        f"vs recorded ({s['compared_cycles']} cycles): |dv| max {f(s['speed_diff_max'], '{:.3g}')} "
        f"mean {f(s['speed_diff_mean'], '{:.3g}')} m/s, |ddelta| max {f(s['steer_diff_max'], '{:.3g}')} "
        f"mean {f(s['steer_diff_mean'], '{:.3g}')} rad; identical {s['identical_commands']}",
    ])


def play(args: argparse.Namespace) -> int:
    import os

    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from ..ros import dds_env
    from ..ros.bag import BagPlayer

    domain = args.domain_id if args.domain_id is not None else int(os.environ.get("ROS_DOMAIN_ID", "0") or 0)
    dds_env.force_here(domain)
    rclpy.init(domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("uge_mpc_bag_player")
    try:
        player = BagPlayer(node, args.bag, rate=args.rate or 1.0, topics=args.topics, duration=args.duration,
                            start=args.start)
        if args.wait > 0 and not player.wait_for_subscribers(args.wait):
            print(f"replay --dds: not every topic has a subscriber after {args.wait:g} s; playing anyway")
        print(f"playing {args.bag} on domain {domain}: {', '.join(player.publishers)}", flush=True)
        total = player.play()
        print(f"published {total} messages: " + ", ".join(f"{k} {v}" for k, v in player.published.items()))
    except KeyboardInterrupt:
        print("interrupted")
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
