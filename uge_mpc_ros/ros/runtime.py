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

import difflib
import signal
import sys
import threading
from pathlib import Path
from typing import Callable

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from ..params_file import matches, sections

SPIN_TIMEOUT = 0.1  # s; the wait returns at least this often so a signal is handled promptly


class StartupError(RuntimeError):
    """A node cannot start (bad parameters, missing world file): exit 2 with the message."""


class UnknownParameterError(StartupError):
    """A parameter given to the node that it does not declare (the message names the files)."""


_STOP = threading.Event()


def _request_stop(signum, frame) -> None:  # noqa: ARG001 - signal handler signature
    _STOP.set()


def _first_line(exc: BaseException) -> str:
    return str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__


def _params_files(args: list[str]) -> str:
    """`` in FILE`` for the --params-file arguments, so the error names the file to fix."""
    files = [args[i + 1] for i, a in enumerate(args[:-1]) if a == "--params-file"]
    return f" (params file {', '.join(files)})" if files else ""


# -- parameter sources: a misspelt name or a file keyed for another node is an error -----------------
def refuse_unknown_parameters(node: Node) -> None:
    """StartupError naming every parameter given to ``node`` (params file or ``-p``) that it does
    not declare: rcl drops those silently, so a misspelt ``safty_time`` would leave the collision
    monitor off without a word. Call after the declarations."""
    overrides = getattr(node, "_parameter_overrides", {})  # rclpy keeps no public accessor
    declared = [name for name in node._parameters]
    unknown = sorted(name for name in overrides if not node.has_parameter(name))
    if not unknown:
        return
    hints = []
    for name in unknown:
        close = difflib.get_close_matches(name, declared, n=1, cutoff=0.6)
        hints.append(f"{name!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
    raise UnknownParameterError(f"unknown parameter(s) {', '.join(hints)}: {node.get_name()} does not declare "
                       f"them (`uge-mpc param table` lists those it does)")


def _ros_args(args: list[str]) -> list[str]:
    """The arguments after ``--ros-args`` up to ``--`` (rcl's own)."""
    out, inside = [], False
    for a in args:
        if a == "--ros-args":
            inside = True
        elif a == "--":
            inside = False
        elif inside:
            out.append(a)
    return out


def node_fqn(name: str, args: list[str]) -> str:
    """The node's fully qualified name after the ``-r __ns:=`` / ``-r __node:=`` remaps in ``args``."""
    ns, ros = "/", _ros_args(args)
    for flag, value in zip(ros, ros[1:]):
        if flag in ("-r", "--remap"):
            key, _, val = value.partition(":=")
            if key == "__ns":
                ns = "/" + val.strip("/")
            elif key in ("__node", "__name"):
                name = val
    return ns.rstrip("/") + "/" + name


def params_files(args: list[str]) -> list[str]:
    ros = _ros_args(args)
    return [v for flag, v in zip(ros, ros[1:]) if flag == "--params-file"]


def refuse_foreign_params_files(name: str, args: list[str]) -> None:
    """StartupError for a params file with no section for this node (keyed by a misspelt or an
    old node name): rcl would ignore the whole file, and the node run on its defaults."""
    import yaml

    fqn = node_fqn(name, args)
    for path in params_files(args):
        try:
            tree = yaml.safe_load(Path(path).read_text())
        except (OSError, yaml.YAMLError):
            continue  # rcl reports those itself
        keys = [key for key, _ in sections(tree)]
        if keys and not any(matches(k, fqn) for k in keys):
            raise StartupError(f"params file {path}: no section applies to {fqn} (sections: {', '.join(keys)}); "
                               f"key it '/**:' or by this node's name")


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
        refuse_foreign_params_files(name, args)
        node = factory()
        executor = executor_factory()
        executor.add_node(node)
        while rclpy.ok() and not _STOP.is_set() and not getattr(node, "finished", False):
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except ExternalShutdownException:
        pass
    except StartupError as exc:
        where = _params_files(args) if isinstance(exc, UnknownParameterError) else ""
        print(f"[{name}] cannot start: {exc}{where}", file=sys.stderr)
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
