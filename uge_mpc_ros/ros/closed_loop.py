"""A closed-loop run over DDS: fake-LiDAR node and controller node as separate processes.

This process supervises: it starts both nodes (``--ros-args``, the parameter file), records
the run to a bag, follows the fake LiDAR's ``~/status`` and the controller's diagnostics, and
stops both with SIGINT at arrival, collision, time limit or when one of them dies. Used by
``uge-mpc demo``, ``tools/record_bags.py`` and the DDS tests. It runs its own rclpy context,
so it works whether or not the caller has initialised rclpy.
"""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import dds_env

CONTROLLER_MODULE = "uge_mpc_ros.ros.controller_node"
FAKE_LIDAR_MODULE = "uge_mpc_ros.ros.fake_lidar_node"


def package_file(relative: str) -> Path:
    """A file of the package's share (config/...): source tree first, then the ament index."""
    here = Path(__file__).resolve().parents[2] / relative
    if here.exists():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory("uge_mpc_ros")) / relative
    except Exception:  # noqa: BLE001 - no ament index: report the source-tree path
        return here


def ros_arg(name: str, value: Any) -> list[str]:
    """``-p name:=value`` with the value written so that ROS parses the intended type."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, float):
        text = _float_text(value)
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(_float_text(float(v)) for v in value) + "]"
    else:
        text = str(value)
    return ["-p", f"{name}:={text}"]


def _float_text(value: float) -> str:
    """YAML reads 1e-05 as a string: keep a decimal point in every float."""
    text = repr(value)
    if not math.isfinite(value) or "." in text:
        return text if math.isfinite(value) else (".nan" if math.isnan(value) else ("-.inf" if value < 0 else ".inf"))
    mantissa, e, exponent = text.partition("e")
    return f"{mantissa}.0{e}{exponent}"


def node_command(module: str, params_file: Path | None, params: dict[str, Any],
                 ros_args: list[str] | tuple[str, ...] = ()) -> list[str]:
    """``python -m module --ros-args [--params-file F] [-r/-p ... from ros_args] -p name:=value ...``"""
    cmd = [sys.executable, "-m", module, "--ros-args"]
    if params_file is not None:
        cmd += ["--params-file", str(params_file)]
    cmd += list(ros_args)
    for name, value in params.items():
        cmd += ros_arg(name, value)
    return cmd


def start_process(cmd: list[str], env: dict[str, str], log: Path) -> subprocess.Popen:
    """A node in its own session (so a stray child can be killed as a group), output to ``log``."""
    log.parent.mkdir(parents=True, exist_ok=True)
    out = open(log, "wb")  # noqa: SIM115 - handed to the child, closed with it
    try:
        return subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    finally:
        out.close()


def stop_process(proc: subprocess.Popen, sig: int = signal.SIGINT, timeout: float = 10.0) -> int:
    """Signal, wait, and kill the whole process group if it does not exit; returns the code."""
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            _kill_group(proc)
    else:
        _kill_group(proc)  # exited already; its children (if any) must not outlive it
    return proc.returncode


def _kill_group(proc: subprocess.Popen) -> None:
    import os

    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.wait(5.0)
    except subprocess.TimeoutExpired:
        pass


@dataclass
class ClosedLoopConfig:
    world: str = "mpc_1"
    params_file: Path | None = field(default_factory=lambda: package_file("config/uge_mpc.yaml"))
    controller_params: dict[str, Any] = field(default_factory=dict)  # -p overrides
    lidar_params: dict[str, Any] = field(default_factory=dict)
    goal_index: int = 0
    time_limit: float = 120.0  # s of wall time after the goal was sent
    startup_timeout: float = 30.0  # s until the controller's first cycle
    linger: float = 0.5  # s of recording after the outcome (the zero commands)
    bag: Path | None = None
    storage: str = "mcap"
    log_dir: Path = Path("out/logs")
    domain_id: int | None = None
    progress: bool = False


@dataclass
class ClosedLoopResult:
    outcome: str  # arrived | collided | timeout | node_exited | no_start | interrupted
    status: dict  # the fake LiDAR's last ~/status
    cycles: list[dict]  # the controller's per-cycle diagnostics records
    poses: np.ndarray  # (K, 3) odometry received
    exit_codes: dict[str, int | None]
    wall_s: float
    domain_id: int
    bag: Path | None
    bag_counts: dict[str, int]
    logs: dict[str, Path]

    @property
    def clean_exit(self) -> bool:
        return all(code == 0 for code in self.exit_codes.values())

    @property
    def success(self) -> bool:
        return self.outcome == "arrived" and self.clean_exit

    def path_figures(self, world, goal_index: int = 0) -> dict[str, Any]:
        """SPL and loop count of the run (path_metrics.py): the driven length is the simulator's
        (``travelled_m``, every plant step), the loops are counted on the odometry received."""
        from ..path_metrics import loop_count, path_length, shortest_reference, spl

        driven = self.status.get("travelled_m")
        driven = path_length(self.poses) if driven is None else float(driven)
        shortest = shortest_reference(world, goal_index)
        score = spl(self.outcome == "arrived", driven, shortest)
        return {"path_m": round(driven, 3), "shortest_path_m": None if shortest is None else round(shortest, 3),
                "spl": None if score is None else round(score, 4), "loops": loop_count(self.poses)}

    def timing(self) -> dict[str, float]:
        """Compute time figures over the cycles that ran the controller."""
        driving = [c for c in self.cycles if c.get("status") == "driving"]
        ms = np.array([c["compute_ms"] for c in driving]) if driving else np.zeros(0)
        last = self.cycles[-1] if self.cycles else {}
        return {
            "cycles": len(self.cycles), "driving_cycles": len(driving),
            "median_ms": float(np.median(ms)) if ms.size else math.nan,
            "p99_ms": float(np.percentile(ms, 99)) if ms.size else math.nan,
            "max_ms": float(ms.max()) if ms.size else math.nan,
            "deadline_misses": int(last.get("deadline_misses", 0)),
            "late_cycles": int(last.get("late_cycles", 0)),
            "safety_stops": int(last.get("safety_stops", 0)),
        }


_EXPECTED = ("/scan", "/odom", "/cmd_vel", "/drive", "/diagnostics", "/fake_lidar_node/status")


def _ready(node, status: dict, poses: list, cycles: list, goal_pub) -> bool:
    return (bool(status) and bool(poses) and bool(cycles) and goal_pub.get_subscription_count() > 0
            and all(node.count_publishers(t) > 0 for t in _EXPECTED))


class Supervisor:
    """The in-process node that starts, drives and watches a fake-LiDAR + controller pair: its
    own rclpy context on ``domain``, a single-threaded executor, and the simulator's latched
    ``~/status`` (JSON) in ``status``. Used by ``run_closed_loop`` and ``tools/soak.py``."""

    def __init__(self, domain: int, name: str) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import String

        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain,
                   signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.status: dict = {}
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node.create_subscription(String, "fake_lidar_node/status",
                                      lambda m: self.status.update(json.loads(m.data)), latched)
        self.goal_status: dict = {}  # the controller's latched ~/goal_status
        self.node.create_subscription(String, "uge_mpc_node/goal_status",
                                      lambda m: self.goal_status.update(json.loads(m.data)), latched)

    def close(self) -> None:
        import rclpy

        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def run_closed_loop(cfg: ClosedLoopConfig) -> ClosedLoopResult:
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from sensor_msgs.msg import LaserScan

    from ..world import World, resolve_world_path
    from .bag import BagRecorder
    from geometry_msgs.msg import PoseStamped

    from .conversions import goal_pose_msg, parse_diagnostics, pose_of_odom

    world_path = resolve_world_path(cfg.world)
    world = World.load(world_path)  # fail here, with the file's message, not in a child
    goal = world.goals[cfg.goal_index]
    domain = dds_env.force_here(cfg.domain_id)  # None: one reserved for this run, released at its end
    env = dds_env.child_env(domain)
    # The goal is sent on /goal_pose once everything is connected (see below).
    controller_params = {"goal_enabled": False, "goal_radius": float(world.goal_radius), **cfg.controller_params}
    lidar_params = {"world": str(world_path), "goal_index": cfg.goal_index, **cfg.lidar_params}
    logs = {"fake_lidar_node": cfg.log_dir / "fake_lidar_node.log", "uge_mpc_node": cfg.log_dir / "uge_mpc_node.log"}

    supervisor = Supervisor(domain, "uge_mpc_supervisor")
    node, executor, status = supervisor.node, supervisor.executor, supervisor.status
    cycles: list[dict] = []
    poses: list[np.ndarray] = []
    node.create_subscription(Odometry, "odom", lambda m: poses.append(pose_of_odom(m)), 100)
    scans: list[int] = []
    node.create_subscription(LaserScan, "scan", lambda raw: scans.append(len(raw)), qos_profile_sensor_data, raw=True)

    def on_diag(msg) -> None:
        rec = parse_diagnostics(msg)
        if rec is not None:
            cycles.append(rec)

    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 100)
    recorder = None
    if cfg.bag is not None:
        cfg.bag.parent.mkdir(parents=True, exist_ok=True)
        recorder = BagRecorder(node, cfg.bag, storage=cfg.storage)

    goal_pub = node.create_publisher(PoseStamped, "goal_pose", QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
    procs: dict[str, subprocess.Popen] = {}
    outcome = "timeout"
    start = time.monotonic()
    goal_sent = None
    goal_acked = False
    last_goal_pub = -math.inf
    try:
        procs["fake_lidar_node"] = start_process(node_command(FAKE_LIDAR_MODULE, None, lidar_params), env,
                                                 logs["fake_lidar_node"])
        next_report = start + 5.0
        while True:
            executor.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            if any(p.poll() is not None for p in procs.values()):
                outcome = "node_exited"
                break
            if "uge_mpc_node" not in procs:
                # The controller starts once this process hears the fake LiDAR, so that the bag
                # holds every scan the controller fuses (replay then reproduces it exactly).
                if status and poses and scans:
                    procs["uge_mpc_node"] = start_process(
                        node_command(CONTROLLER_MODULE, cfg.params_file, controller_params), env, logs["uge_mpc_node"])
                elif now - start > cfg.startup_timeout:
                    outcome = "no_start"
                    break
                continue
            if goal_sent is None:
                # Discovery between processes occasionally takes one announcement period (~3 s):
                # the goal goes out only once this process hears both nodes on every topic, so
                # the bag holds the whole run from standstill.
                if _ready(node, status, poses, cycles, goal_pub):
                    goal_sent = now
                elif now - start > cfg.startup_timeout:
                    outcome = "no_start"
                    break
                continue
            if not goal_acked:
                # A reliable writer can lose its first message right after matching: re-send the
                # (identical, so harmless) goal until the controller's ~/goal_status has it.
                sent = supervisor.goal_status
                goal_acked = sent.get("state") in ("active", "reached") and sent.get("goal") == [float(g) for g in goal]
                if not goal_acked and now - last_goal_pub > 0.5:
                    goal_pub.publish(goal_pose_msg(goal, node.get_clock().now().nanoseconds))
                    last_goal_pub = now
            if status.get("state") in ("arrived", "collided"):
                outcome = status["state"]
                break
            if now - goal_sent > cfg.time_limit:
                break
            if cfg.progress and now >= next_report:
                next_report += 5.0
                pose = status.get("pose", [math.nan] * 3)
                print(f"  t={now - goal_sent:5.1f} s  pose ({pose[0]:.2f}, {pose[1]:.2f})  cycles {len(cycles)}",
                      flush=True)
        linger_end = time.monotonic() + cfg.linger
        while time.monotonic() < linger_end:
            executor.spin_once(timeout_sec=0.05)
    except KeyboardInterrupt:
        outcome = "interrupted"
    finally:
        exit_codes: dict[str, int | None] = {}
        # Controller first: its last act is a zero command, which the recorder still gets.
        for name in ("uge_mpc_node", "fake_lidar_node"):
            if name in procs:
                exit_codes[name] = stop_process(procs[name], signal.SIGINT)
        end = time.monotonic() + 0.3
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        counts = {}
        if recorder is not None:
            recorder.close()
            counts = dict(recorder.counts)
        supervisor.close()
        if cfg.domain_id is None:
            dds_env.release_domain_id(domain)
    return ClosedLoopResult(outcome, status, cycles, np.array(poses).reshape(-1, 3), exit_codes,
                            time.monotonic() - start, domain, cfg.bag, counts, logs)
