"""Process life cycle shared by the nodes: init, spin, clean exit on SIGINT and SIGTERM.

rclpy's own signal handlers shut the context down before our code runs, so a node could not
send its last (zero) command. We take the signals ourselves instead, and only set a flag that
the spin loop checks every ``SPIN_TIMEOUT``: an exception raised at an arbitrary point (a
KeyboardInterrupt in the middle of a callback) can leave rclpy handles half-used, and the
clean-up then fails (seen once in about 30 stops: exit 1). The node's ``shutdown()`` runs while
the context is still valid, and the process exits 0. A managed node that went through its
``shutdown`` transition sets ``finished``; the process then exits 0 as well.
"""

from __future__ import annotations

import signal
import sys
import threading
from typing import Callable

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

SPIN_TIMEOUT = 0.1  # s; the wait returns at least this often so a signal is handled promptly


class StartupError(RuntimeError):
    """A node cannot start (bad parameters, missing world file): exit 2 with the message."""


_STOP = threading.Event()


def _request_stop(signum, frame) -> None:  # noqa: ARG001 - signal handler signature
    _STOP.set()


def _first_line(exc: BaseException) -> str:
    return str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__


def _params_files(args: list[str]) -> str:
    """`` in FILE`` for the --params-file arguments, so the error names the file to fix."""
    files = [args[i + 1] for i, a in enumerate(args[:-1]) if a == "--params-file"]
    return f" (params file {', '.join(files)})" if files else ""


def run_node(factory: Callable[[], Node], name: str, args: list[str] | None = None,
             executor_factory: Callable[[], Executor] = SingleThreadedExecutor) -> int:
    args = sys.argv if args is None else args
    # Restored on return: a process that runs a node in-process (tests, tools) must not keep a
    # handler that ignores SIGTERM, or its forked children (multiprocessing pools) cannot be stopped.
    previous = {sig: signal.signal(sig, _request_stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as exc:  # RCLError: e.g. a params file that does not parse or exist
        print(f"[{name}] cannot start: {_first_line(exc)}", file=sys.stderr)
        return 2
    node: Node | None = None
    executor: Executor | None = None
    code = 0
    try:
        node = factory()
        executor = executor_factory()
        executor.add_node(node)
        while rclpy.ok() and not _STOP.is_set() and not getattr(node, "finished", False):
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except ExternalShutdownException:
        pass
    except StartupError as exc:
        print(f"[{name}] cannot start: {exc}", file=sys.stderr)
        code = 2
    except ParameterException as exc:  # a value of the wrong type or out of range at declaration
        print(f"[{name}] cannot start: invalid parameter{_params_files(args)}: {_first_line(exc)}", file=sys.stderr)
        code = 2
    finally:
        if executor is not None:  # single-threaded: no callback is running while we are here
            executor.shutdown(timeout_sec=5.0)
        if node is not None:
            shutdown = getattr(node, "shutdown", None)
            if shutdown is not None:
                try:
                    shutdown()
                except Exception as exc:  # noqa: BLE001 - report, still exit cleanly
                    print(f"shutdown: {exc}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code
