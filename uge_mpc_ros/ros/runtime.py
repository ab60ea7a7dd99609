"""Process life cycle shared by the nodes: init, spin, clean exit on SIGINT and SIGTERM.

rclpy's own signal handlers shut the context down before our code runs, so a node could not
send its last (zero) command. We take the signals ourselves instead: both raise
KeyboardInterrupt in the spinning thread, the node's ``shutdown()`` runs while the context is
still valid, and the process exits 0.
"""

from __future__ import annotations

import signal
import sys
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

SPIN_TIMEOUT = 0.1  # s; the wait returns at least this often so a signal is handled promptly


class StartupError(RuntimeError):
    """A node cannot start (bad parameters, missing world file): exit 2 with the message."""


def _interrupt(signum, frame) -> None:  # noqa: ARG001 - signal handler signature
    raise KeyboardInterrupt


def run_node(factory: Callable[[], Node], name: str, args: list[str] | None = None) -> int:
    args = sys.argv if args is None else args
    signal.signal(signal.SIGINT, _interrupt)
    signal.signal(signal.SIGTERM, _interrupt)
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node: Node | None = None
    code = 0
    try:
        node = factory()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while rclpy.ok():
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except StartupError as exc:
        print(f"[{name}] cannot start: {exc}", file=sys.stderr)
        code = 2
    finally:
        # A second signal during clean-up must not turn the exit into a traceback.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        if node is not None:
            shutdown = getattr(node, "shutdown", None)
            if shutdown is not None:
                try:
                    shutdown()
                except Exception as exc:  # noqa: BLE001 - report, still exit cleanly
                    print(f"shutdown: {exc}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
