"""Helpers of the DDS tests (imported by conftest.py and the tests)."""

from __future__ import annotations

import subprocess
import time
from pathlib import Path
from typing import Callable

from uge_mpc_ros.ros.closed_loop import package_file

PARAMS_FILE = package_file("config/uge_mpc.yaml")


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

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.02)

    def spin_until(self, predicate: Callable[[], bool], timeout: float, what: str = "condition") -> None:
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.02)

    def call(self, client, request, timeout: float = 10.0):
        assert client.wait_for_service(timeout_sec=timeout), f"service {client.srv_name} not available"
        future = client.call_async(request)
        self.spin_until(future.done, timeout, f"{client.srv_name} answer")
        return future.result()

    def close(self) -> None:
        import rclpy

        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)



def assert_running(*procs: subprocess.Popen) -> None:
    for p in procs:
        if p.poll() is not None:
            raise AssertionError(f"{p.args[2]} exited with {p.returncode}:\n{Path(p.log).read_text()[-2000:]}")
