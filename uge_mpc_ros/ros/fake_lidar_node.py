"""``fake_lidar_node``: a world, the bicycle plant and the simulated LiDAR, over DDS.

The plant (``plant.py``: actuator lag and rate limits, ``plant.*`` parameters) is integrated
event by event: each received command takes effect when it arrives
(like a motor controller), and the state is advanced to each publishing tick, in sub-steps no
longer than the model dt. Collision (exact footprint vs world) and arrival (every sub-step's
path segment against the goal circle, so 0.2 m per step at 4 m/s cannot jump over a 0.25 m
goal) are checked on every sub-step. The LiDAR sits at a configurable mount (``lidar.mount_*``,
``lidar.upside_down``), published on ``/tf_static`` as ``base -> laser``, with ``odom -> base``
on ``/tf`` beside each odometry, and the scans are simulated from that mount; ``publish_clock``
adds ``/clock``. ``~/status`` (std_msgs/String, JSON, transient local)
reports ``driving`` / ``arrived`` / ``collided`` with times; the log says the same.
The parameters (all read-only) are declared from the fields of ``sim/fake_lidar_config.py`` and
checked there at startup; a bad value makes the node exit 2 with the reason.
"""

from __future__ import annotations

import json
import math

import numpy as np
from ackermann_msgs.msg import AckermannDriveStamped
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from ..frames import quaternion_of
from ..lidar import simulate_scan
from ..param_meta import flat_settings
from ..plant import ActuatorPlant
from ..sim.fake_lidar_config import FakeLidarParams, setup
from ..world import WorldError
from . import conversions as cv
from .clock_guard import refuse_negative_clock
from .parameter_guard import guard_parameter_requests
from .runtime import StartupError, refuse_unknown_parameters, run_node
from .tf_listener import TF_QOS, TF_STATIC_PUB_QOS, transform_msg

NAME = "fake_lidar_node"
# name -> Setting: one read-only parameter per field of the simulator's config (its metadata).
_PARAMS = flat_settings(FakeLidarParams)


class FakeLidarNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        guard_parameter_requests(self)  # rclpy would end the process on an unknown ParameterValue.type
        refuse_negative_clock(self)  # and on a /clock before 1970 with use_sim_time
        for name, s in _PARAMS.items():
            self.declare_parameter(name, s.default, ParameterDescriptor(description=s.meta.text(), read_only=True))
        refuse_unknown_parameters(self)
        p = {name: self.get_parameter(name).value for name in _PARAMS}
        try:
            sim = setup(p)  # checked against the metadata, then by the core configs
        except (WorldError, ValueError, OSError) as exc:
            raise StartupError(str(exc)) from exc
        self.world, self.vehicle, self.lidar = sim.world, sim.vehicle, sim.lidar
        self.model, self.plant_config = sim.model, sim.plant
        self.p = p
        self.goal = self.world.goals[p["goal_index"]]
        self.rng = np.random.default_rng(p["seed"])
        self.plant = ActuatorPlant(self.vehicle, p["model_dt"], self.plant_config, self.world.start.astype(float))
        self.state = self.plant.state.copy()
        self.command = np.zeros(2)
        self.command_ns = -1  # when the current command arrived
        self.sim_ns = self._now()  # the plant has been integrated up to here
        self.start_ns = self.sim_ns
        self.motion_ns: int | None = None  # first non-zero command
        self.outcome = "driving"
        self.event_ns: int | None = None
        self.travelled = 0.0
        self.min_clearance = math.inf

        self.odom_pub = self.create_publisher(Odometry, "odom", 10)
        self.scan_pub = self.create_publisher(LaserScan, "scan", qos_profile_sensor_data)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.status_pub = self.create_publisher(String, "~/status", latched)
        if p["command_source"] == "drive":
            self.create_subscription(AckermannDriveStamped, "drive",
                                     lambda m: self._on_command(cv.command_of_drive(m)), 10)
        else:
            self.create_subscription(
                Twist, "cmd_vel",
                lambda m: self._on_command(cv.command_of_twist(m, self.vehicle.wheelbase, self.vehicle.max_steer)), 10)
        self.timer = self.create_timer(1.0 / p["rate"], self._tick)
        self.tf_pub = self.create_publisher(TFMessage, "/tf", TF_QOS)
        if p["publish_tf"]:  # the mount the scans are simulated with, once, latched
            mount = transform_msg(p["base_frame"], p["laser_frame"],
                                  (p["lidar.mount_x"], p["lidar.mount_y"], p["lidar.mount_z"]),
                                  quaternion_of(roll=math.pi if p["lidar.upside_down"] else 0.0,
                                                yaw=p["lidar.mount_yaw"]), self.sim_ns)
            self.tf_static_pub = self.create_publisher(TFMessage, "/tf_static", TF_STATIC_PUB_QOS)
            self.tf_static_pub.publish(TFMessage(transforms=[mount]))
        if p["publish_clock"]:
            self.clock_pub = self.create_publisher(Clock, "/clock", 10)
            self.clock_timer = self.create_timer(1.0 / p["clock_rate"],
                                                 lambda: self.clock_pub.publish(Clock(clock=cv.to_stamp(self._now()))))
        self.get_logger().info(
            f"world {self.world.name} ({self.world.source}), start {np.round(self.state, 3).tolist()}, "
            f"goal {self.goal.tolist()} r={self.world.goal_radius}, commands from /{p['command_source']}")
        self._publish(self.sim_ns)

    def _now(self) -> int:
        return self.get_clock().now().nanoseconds

    def _on_command(self, command: np.ndarray) -> None:
        now = self._now()
        self._advance(now)  # the old command up to now, the new one from now on
        self.command = self.model.clip(command)
        self.command_ns = now
        if self.motion_ns is None and self.command[0] != 0.0:
            self.motion_ns = now

    def _advance(self, until_ns: int) -> None:
        """Integrate the plant from ``sim_ns`` to ``until_ns`` with the current command."""
        span = (until_ns - self.sim_ns) * 1e-9
        self.sim_ns = max(self.sim_ns, until_ns)
        if span <= 0 or (self.outcome == "collided" and self.p["stop_on_collision"]):
            return
        stale = self.command_ns < 0 or until_ns - self.command_ns > self.p["command_timeout"] * 1e9
        u = np.zeros(2) if stale else self.command
        if self.plant.at_rest_with(u):
            return
        steps = max(1, math.ceil(span / self.model.dt - 1e-9))
        states = [self.state]
        for _ in range(steps):  # the actuators lag and are rate limited (plant.py)
            states.append(self.plant.step(u, span / steps).copy())
        states = np.array(states)
        hits = self.world.footprint_collides(states[1:], self.vehicle)
        if hits.any():
            k = int(np.argmax(hits)) + 1
            states = states[: k + 1]
            if self.outcome != "collided":
                self._event("collided", until_ns, f"collision at {np.round(states[-1], 3).tolist()}")
        if self.outcome == "driving" and _path_reaches(states[:, :2], self.goal, self.world.goal_radius):
            self._event("arrived", until_ns, "arrived at the goal")
        self.travelled += float(np.hypot(*np.diff(states[:, :2], axis=0).T).sum())
        self.min_clearance = min(self.min_clearance, float(self.world.clearance(states[1:], self.vehicle).min()))
        self.state = states[-1]
        self.plant.state = self.state.copy()
        if len(states) < steps + 1:  # stopped by the collision: the actuators stop with it
            self.plant.actual = np.zeros(2)

    def _event(self, outcome: str, ns: int, text: str) -> None:
        self.outcome, self.event_ns = outcome, ns
        since = (ns - (self.motion_ns or self.start_ns)) * 1e-9
        log = self.get_logger().warning if outcome == "collided" else self.get_logger().info
        log(f"{text} after {since:.2f} s, {self.travelled:.1f} m travelled")
        self._publish_status(ns)

    def _tick(self) -> None:
        now = self._now()
        self._advance(now)
        self._publish(now)

    def _publish(self, ns: int) -> None:
        v, delta = (float(self.plant.actual[0]), float(self.plant.actual[1]))  # what the wheels do
        if self.outcome == "collided" and self.p["stop_on_collision"]:
            v = 0.0
        yaw_rate = v * math.tan(delta) / self.vehicle.wheelbase
        p = self.p
        self.odom_pub.publish(cv.odom_msg(self.state, v, yaw_rate, ns, p["odom_frame"], p["base_frame"]))
        if p["publish_tf"]:
            self.tf_pub.publish(TFMessage(transforms=[transform_msg(
                p["odom_frame"], p["base_frame"], (self.state[0], self.state[1], 0.0),
                quaternion_of(yaw=float(self.state[2])), ns)]))
        ranges = simulate_scan(self.world, self.state, self.lidar, self.rng)
        self.scan_pub.publish(cv.scan_msg(ranges, self.lidar, ns, p["laser_frame"], p["rate"]))
        self._publish_status(ns)

    def _publish_status(self, ns: int) -> None:
        since_motion = None if self.motion_ns is None else ((self.event_ns or ns) - self.motion_ns) * 1e-9
        status = {
            "state": self.outcome, "world": self.world.name, "stamp_ns": ns,
            "pose": [round(float(v), 4) for v in self.state], "goal": self.goal.tolist(),
            "time_since_start_s": round(((self.event_ns or ns) - self.start_ns) * 1e-9, 3),
            "time_since_motion_s": None if since_motion is None else round(since_motion, 3),
            "travelled_m": round(self.travelled, 3),
            "min_clearance_m": None if not math.isfinite(self.min_clearance) else round(self.min_clearance, 4),
        }
        self.status_pub.publish(String(data=json.dumps(status)))

    def shutdown(self) -> None:
        self.get_logger().info(f"stopping: {self.outcome}, pose {np.round(self.state, 3).tolist()}")


def _path_reaches(xy: np.ndarray, goal: np.ndarray, radius: float) -> bool:
    """Does the polyline ``xy`` (K, 2) pass within ``radius`` of ``goal``?"""
    a, b = xy[:-1], xy[1:]
    ab = b - a
    denom = np.maximum((ab * ab).sum(axis=1), 1e-18)
    t = np.clip(((goal - a) * ab).sum(axis=1) / denom, 0.0, 1.0)
    closest = a + t[:, None] * ab
    return bool((np.hypot(*(closest - goal).T) <= radius).any())


def main(args: list[str] | None = None) -> int:
    return run_node(FakeLidarNode, NAME, args)


if __name__ == "__main__":
    raise SystemExit(main())
