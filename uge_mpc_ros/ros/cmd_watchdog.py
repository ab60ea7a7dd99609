"""``cmd_watchdog``: between the controller and the drive, zero when the commands stop.

A stalled controller (stopped process, a hung cycle, a crash the drive cannot see) would leave
a drive that holds its last command driving blind: ``/cmd_vel`` has no stamp, and nothing else
tells the drive that commands stopped. This node relays ``/cmd_vel_in`` -> ``/cmd_vel``
(Twist) and ``/drive_in`` -> ``/drive`` (AckermannDriveStamped) as they arrive, and publishes
zero on an output whose input has been silent for longer than ``timeout`` (default 0.25 s),
again every ``1 / zero_rate`` s while it stays silent (also before the first command); the zero
on ``/drive`` keeps the steering angle last relayed (a stop on the arc being driven, as the
controller's own stops: a steering snap to straight at speed changes the path) and says
``acceleration`` = ``stop_decel`` (default 8 m/s^2, the vehicle file's ``emergency_decel``):
AckermannDrive reads 0 there as "as fast as possible", harder than the truck is known to brake
without skidding. Time is
the steady clock: a ROS-time jump neither starts nor hides a stall. A non-finite command is
replaced by zero.

Insert it by remapping the controller's outputs::

    uge_mpc_node --ros-args -r cmd_vel:=cmd_vel_in -r drive:=drive_in ...
    cmd_watchdog --ros-args -p timeout:=0.25

The names are relative, so both follow a namespace (``-r __ns:=/truck1``: ``/truck1/drive_in``
-> ``/truck1/drive``); relative remap rules are expanded in the node's namespace, absolute ones
(``-r /drive:=/drive_in``) match only a node without one.
"""

from __future__ import annotations

import math

from ackermann_msgs.msg import AckermannDriveStamped
from geometry_msgs.msg import Twist
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from .clock_guard import refuse_negative_clock
from .parameter_guard import guard_parameter_requests
from .runtime import StartupError, refuse_unknown_parameters, run_node

NAME = "cmd_watchdog"


class Gate:
    """When was the last command seen (steady ns), and is the input silent now?"""

    def __init__(self, timeout_s: float) -> None:
        self.timeout_ns = int(timeout_s * 1e9)
        self.last_ns: int | None = None
        self.stalled = True  # nothing yet counts as silence: the output starts at zero

    def arrived(self, now_ns: int) -> bool:
        """A command came; True if it ends a stall."""
        self.last_ns = now_ns
        ended, self.stalled = self.stalled, False
        return ended

    def expired(self, now_ns: int) -> bool:
        """Is the input silent (for longer than the timeout, or since the start)?"""
        if self.last_ns is None or now_ns - self.last_ns > self.timeout_ns:
            self.stalled = True
        return self.stalled


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


class CmdWatchdog(Node):
    def __init__(self, **node_options) -> None:
        super().__init__(NAME, **node_options)
        guard_parameter_requests(self)  # rclpy would end the process on an unknown ParameterValue.type
        refuse_negative_clock(self)  # and on a /clock before 1970 with use_sim_time
        self.declare_parameter("timeout", 0.25, ParameterDescriptor(
            description="s without an input command after which zero is published", read_only=True,
            floating_point_range=[FloatingPointRange(from_value=0.01, to_value=10.0, step=0.0)]))
        self.declare_parameter("zero_rate", 20.0, ParameterDescriptor(
            description="zero commands per second while the input is silent (the check rate too)", read_only=True,
            floating_point_range=[FloatingPointRange(from_value=1.0, to_value=1000.0, step=0.0)]))
        self.declare_parameter("stop_decel", 8.0, ParameterDescriptor(
            description="m/s^2 the zero /drive asks for in its acceleration field (0 would mean as fast as "
                        "possible); the vehicle's emergency_decel", read_only=True,
            floating_point_range=[FloatingPointRange(from_value=0.1, to_value=100.0, step=0.0)]))
        refuse_unknown_parameters(self)  # a misspelt "timout" would leave the default unseen
        timeout = float(self.get_parameter("timeout").value)
        rate = float(self.get_parameter("zero_rate").value)
        self.stop_decel = float(self.get_parameter("stop_decel").value)
        if not (0.01 <= timeout <= 10.0 and 1.0 <= rate <= 1000.0 and 0.1 <= self.stop_decel <= 100.0):
            raise StartupError(f"timeout={timeout} s must be in [0.01, 10], zero_rate={rate} Hz in [1, 1000] and "
                               f"stop_decel={self.stop_decel} m/s^2 in [0.1, 100]")
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.gates = {"cmd_vel": Gate(timeout), "drive": Gate(timeout)}
        self.relayed = self.zeros = self.stalls = self.refused = 0
        self.steering = 0.0  # the steering angle last relayed on /drive (held by its zeros)
        qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)  # as the controller publishes
        # relative, as the controller's: both move with -r __ns:=/truck (absolute names stayed
        # global, so a namespaced controller's commands reached the drive unwatched)
        self.twist_pub = self.create_publisher(Twist, "cmd_vel", qos)
        self.drive_pub = self.create_publisher(AckermannDriveStamped, "drive", qos)
        self.create_subscription(Twist, "cmd_vel_in", self._on_twist, qos)
        self.create_subscription(AckermannDriveStamped, "drive_in", self._on_drive, qos)
        self.timer = self.create_timer(1.0 / rate, self._check, clock=self.steady)
        ns = self.get_namespace().rstrip("/")
        self.get_logger().info(f"relaying {ns}/cmd_vel_in -> {ns}/cmd_vel and {ns}/drive_in -> {ns}/drive; zero "
                               f"after {timeout:g} s of silence, braking at {self.stop_decel:g} m/s^2")

    def _now(self) -> int:
        return self.steady.now().nanoseconds

    def _arrived(self, which: str) -> None:
        if self.gates[which].arrived(self._now()) and self.relayed:
            self.get_logger().info(f"/{which}_in back: relaying again")

    def _on_twist(self, msg: Twist) -> None:
        self._arrived("cmd_vel")
        if not _finite(msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z):
            self.refused += 1
            msg = Twist()
        self.twist_pub.publish(msg)
        self.relayed += 1

    def _on_drive(self, msg: AckermannDriveStamped) -> None:
        self._arrived("drive")
        d = msg.drive
        if not _finite(d.speed, d.steering_angle, d.steering_angle_velocity, d.acceleration, d.jerk):
            self.refused += 1
            msg = self._zero_drive()
        else:
            self.steering = float(d.steering_angle)
        self.drive_pub.publish(msg)
        self.relayed += 1

    def _zero_drive(self) -> AckermannDriveStamped:
        msg = AckermannDriveStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.drive.steering_angle = self.steering
        msg.drive.acceleration = self.stop_decel  # a magnitude, as the controller's own stops
        return msg

    def _check(self) -> None:
        now = self._now()
        for which, gate in self.gates.items():
            was = gate.stalled
            if not gate.expired(now):
                continue
            if not was and gate.last_ns is not None:
                self.stalls += 1
                self.get_logger().warning(f"no /{which}_in for {(now - gate.last_ns) * 1e-9:.2f} s: "
                                          f"publishing zero ({self.stalls} stalls)")
            self.publish_zero(which)

    def publish_zero(self, which: str) -> None:
        if which == "cmd_vel":
            self.twist_pub.publish(Twist())
        else:
            self.drive_pub.publish(self._zero_drive())
        self.zeros += 1

    def shutdown(self) -> None:
        """Last words: zero on both outputs."""
        for which in self.gates:
            self.publish_zero(which)
        for pub in (self.twist_pub, self.drive_pub):
            pub.wait_for_all_acked(Duration(seconds=1.0))
        self.get_logger().info(f"stopping: {self.relayed} relayed, {self.zeros} zeros, {self.stalls} stalls")


def main(args: list[str] | None = None) -> int:
    return run_node(CmdWatchdog, NAME, args)


if __name__ == "__main__":
    raise SystemExit(main())
