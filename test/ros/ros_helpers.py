"""Helpers of the DDS tests (imported by conftest.py and the tests)."""

from __future__ import annotations

import contextlib
import subprocess
import time
import weakref
from pathlib import Path
from typing import Callable, Iterator

from uge_mpc_ros.ros.closed_loop import package_file
from uge_mpc_ros.ros.service_call import first_answer

PARAMS_FILE = package_file("config/uge_mpc.yaml")


@contextlib.contextmanager
def controller_in_process(domain_id: int, args: list[str] | None = None) -> Iterator:
    """The controller node in this process, on the default context initialised with ``args``
    (e.g. a --params-file), destroyed and shut down afterwards."""
    import rclpy

    from uge_mpc_ros.ros.controller_node import ControllerNode

    rclpy.init(args=args, domain_id=domain_id)
    n = None
    try:
        n = ControllerNode()
        yield n
    finally:
        if n is not None:
            n.destroy_node()
        rclpy.try_shutdown()


class Client:
    """The test process as a ROS participant: a node on its own context, spun on demand."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("test_client", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._answered: weakref.WeakSet = weakref.WeakSet()  # clients whose response path is matched

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.02)

    def spin_until(self, predicate: Callable[[], bool], timeout: float, what: str = "condition",
                   evidence: Callable[[], str] | None = None) -> None:
        """Spin until ``predicate()`` holds; on timeout the error names ``what`` and, if given,
        ``evidence()`` (what was seen: enough to diagnose without a re-run)."""
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                raise AssertionError(f"timed out after {timeout:g} s waiting for {what}"
                                     + (f"\n{evidence()}" if evidence is not None else ""))
            self.executor.spin_once(timeout_sec=0.02)

    def call(self, client, request, timeout: float = 10.0, probe=None):
        """Send ``request`` through ``client`` and return the answer. A client's first exchange is
        resent until answered (an answer can be lost just after discovery: ros/service_call.py),
        and resending must be harmless: ``request`` itself when ``probe`` is None (it is
        idempotent: gets, the e-stop's on/off over one client), else ``probe``, a request without
        effect, until answered, then ``request`` once."""
        assert client.wait_for_service(timeout_sec=timeout), f"service {client.srv_name} not available"
        end = time.monotonic() + timeout
        if client not in self._answered:
            first = first_answer(lambda: client.call_async(request if probe is None else probe),
                                 lambda seconds: self.executor.spin_once(timeout_sec=seconds), timeout)
            assert first is not None, f"timed out after {timeout:g} s waiting for {client.srv_name} answer (resent)"
            self._answered.add(client)
            if probe is None:
                return first
        future = client.call_async(request)
        self.spin_until(future.done, max(end - time.monotonic(), 0.0), f"{client.srv_name} answer")
        return future.result()

    def close(self) -> None:
        import rclpy

        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


NOT_A_TRANSITION = 255  # no lifecycle state offers it: the node answers success=false (lifecycle_guard)


def change_state(client: Client, node: str, transition: int | None = None, label: str = "",
                 timeout: float = 30.0) -> bool:
    """Ask ``node``'s ``~/change_state`` for a transition by id or label; whether it was taken.
    A transition is not harmless to resend, so the response path is probed first."""
    from lifecycle_msgs.srv import ChangeState

    srv = client.node.create_client(ChangeState, f"{node}/change_state")
    req, probe = ChangeState.Request(), ChangeState.Request()
    req.transition.id, req.transition.label = transition or 0, label
    probe.transition.id = NOT_A_TRANSITION
    return client.call(srv, req, timeout=timeout, probe=probe).success


def set_parameters(client: Client, node: str, params: list, timeout: float = 10.0) -> list:
    """``node``'s ``~/set_parameters``; the results (the empty request probes the response path)."""
    from rcl_interfaces.srv import SetParameters

    srv = client.node.create_client(SetParameters, f"{node}/set_parameters")
    return client.call(srv, SetParameters.Request(parameters=params), timeout=timeout,
                       probe=SetParameters.Request()).results


def assert_running(*procs: subprocess.Popen) -> None:
    for p in procs:
        if p.poll() is not None:
            raise AssertionError(f"{p.args[2]} exited with {p.returncode}:\n{Path(p.log).read_text()[-2000:]}")


def wait_for_log(proc: subprocess.Popen, words: str, timeout: float = 30.0) -> str:
    """The node's log once it contains ``words`` (polled: the node writes it as it goes)."""
    end = time.monotonic() + timeout
    while True:
        text = Path(proc.log).read_text()
        if words in text:
            return text
        if time.monotonic() > end or proc.poll() is not None:
            raise AssertionError(f"{words!r} not in the log after {timeout:g} s:\n{text[-3000:]}")
        time.sleep(0.05)  # polling a file, not synchronising with the node


class Rig:
    """This process as the vehicle's sensors (and, with ``sim_clock``, the ``/clock``), and a
    listener to everything the controller sends. The sensors are published at 10 Hz while the
    test waits for a condition: every wait is on an observed condition, never a fixed time."""

    def __init__(self, client: Client, ns: str = "", odom_qos=None, sim_clock: bool = False,
                 sim_start_s: float = 1000.0) -> None:
        import numpy as np
        from ackermann_msgs.msg import AckermannDriveStamped
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import LaserScan

        from uge_mpc_ros.lidar import LidarConfig
        from uge_mpc_ros.ros import conversions as cv

        self.cv, self.np, self.lidar = cv, np, LidarConfig()
        self.client = client
        node = client.node
        odom_qos = odom_qos or QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.scan_pub = node.create_publisher(LaserScan, f"{ns}/scan", qos_profile_sensor_data)
        self.odom_pub = node.create_publisher(Odometry, f"{ns}/odom", odom_qos)
        self.clock_pub = node.create_publisher(Clock, "/clock", 10) if sim_clock else None
        self.sim_ns = int(sim_start_s * 1e9) if sim_clock else None
        self.drives, self.twists, self.cycles, self.summaries = [], [], [], []
        self.drive_topic = f"{ns}/drive"
        node.create_subscription(AckermannDriveStamped, self.drive_topic, self.drives.append, 50)
        node.create_subscription(Twist, f"{ns}/cmd_vel", self.twists.append, 50)
        node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 50)
        self.pose = np.zeros(3)
        self.scans = self.odom = True  # what tick() publishes
        self.clock_running = True

    def _on_diag(self, msg) -> None:
        rec = self.cv.parse_diagnostics(msg)
        if rec is not None:
            self.cycles.append(rec)
        summary = self.cv.parse_summary(msg)
        if summary is not None:
            self.summaries.append(summary)

    def now(self) -> int:
        return self.sim_ns if self.sim_ns is not None else self.client.node.get_clock().now().nanoseconds

    def good_scan(self):
        ranges = self.np.full(self.lidar.num_beams, self.np.inf)
        ranges[160:200] = 4.0
        return self.cv.scan_msg(ranges, self.lidar, self.now())

    def good_odom(self):
        return self.cv.odom_msg(self.pose, 0.0, 0.0, self.now())

    def tick(self, extra: Callable[[], None] | None = None) -> None:
        if self.clock_pub is not None and self.clock_running:
            from rosgraph_msgs.msg import Clock

            self.sim_ns += 100_000_000
            self.clock_pub.publish(Clock(clock=self.cv.to_stamp(self.sim_ns)))
        if self.odom:
            self.odom_pub.publish(self.good_odom())
        if self.scans:
            self.scan_pub.publish(self.good_scan())
        if extra is not None:
            extra()

    def feed_until(self, predicate: Callable[[], bool], timeout: float = 30.0, what: str = "condition",
                   extra: Callable[[], None] | None = None) -> None:
        """Publish a tick every 0.1 s (the sensors' rate) until ``predicate()`` holds."""
        end = time.monotonic() + timeout
        next_tick = 0.0
        while not predicate():
            now = time.monotonic()
            if now > end:
                raise AssertionError(f"timed out after {timeout:g} s waiting for {what}\n{self.evidence()}")
            if now >= next_tick:
                self.tick(extra)
                next_tick = now + 0.1
            self.client.executor.spin_once(timeout_sec=0.01)

    def feed_cycles(self, n: int, timeout: float = 30.0, extra: Callable[[], None] | None = None) -> list[dict]:
        """Feed until ``n`` more cycle records arrived; returns them."""
        k = len(self.cycles)
        self.feed_until(lambda: len(self.cycles) >= k + n, timeout, f"{n} more cycles", extra)
        return self.cycles[k:]

    def evidence(self, n: int = 12) -> str:
        """What the controller sent lately: for a failure message (a timeout says what was seen)."""
        lines = [f"{len(self.cycles)} cycle records, {len(self.drives)} /drive, {len(self.twists)} /cmd_vel, "
                 f"{len(self.summaries)} summaries; scan subscribers {self.scan_pub.get_subscription_count()}, "
                 f"odom subscribers {self.odom_pub.get_subscription_count()}, /drive publishers "
                 f"{self.client.node.count_publishers(self.drive_topic)} (more than one: another run on this domain?)"]
        lines.append(f"nodes on this domain: {self.graph()}")
        lines.append("last cycles: " + ", ".join(
            f"{c.get('status')} v={c.get('v', float('nan')):.3f}" + (f" [{c['fault']}]" if c.get("fault") else "")
            for c in self.cycles[-n:]))
        lines.append("last /drive speeds: " + ", ".join(f"{m.drive.speed:.3f}" for m in self.drives[-n:]))
        if self.summaries:
            lines.append(f"last summary: {self.summaries[-1].get('message', self.summaries[-1])}")
        return "\n".join(lines)

    def graph(self) -> list[str]:
        """The nodes on this domain: a second controller is another run that drew the same id."""
        return sorted(f"{ns.rstrip('/')}/{name}" for name, ns in self.client.node.get_node_names_and_namespaces())

    def status(self) -> str:
        return self.cycles[-1]["status"] if self.cycles else ""

    def wait_connected(self, timeout: float = 30.0) -> None:
        self.feed_until(lambda: self.cycles and self.scan_pub.get_subscription_count() > 0
                        and self.odom_pub.get_subscription_count() > 0, timeout, "the node")

    def wait_driving(self, timeout: float = 40.0) -> None:
        self.feed_until(lambda: self.status() == "driving" and self.drives and self.drives[-1].drive.speed > 0.05,
                        timeout, "a driving cycle with a moving command")
