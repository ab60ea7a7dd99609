"""run_node leaves the process's signal handlers as it found them (a test or tool that runs a
node in-process kept a SIGTERM handler that only sets a flag, so a multiprocessing pool forked
later could not terminate its workers: the suite hung in Pool.terminate)."""

from __future__ import annotations

import signal

from uge_mpc_ros.ros import runtime


def _fails_at_startup():
    raise runtime.StartupError("planted: no node")


def test_run_node_restores_the_sigint_and_sigterm_handlers():
    before = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    assert runtime.run_node(_fails_at_startup, "probe", args=["probe"]) == 2
    after = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    assert after == before
    assert after[signal.SIGTERM] is not runtime._request_stop
