"""DDS test setup: forced shared-memory environment, a random domain per test, node processes
that never outlive their test, and an rclpy context for the test process as a client."""

from __future__ import annotations

import signal
import subprocess
from pathlib import Path
from typing import Any

import pytest

from ros_helpers import Client, controller_in_process

from uge_mpc_ros.ros import dds_env
from uge_mpc_ros.ros.closed_loop import CONTROLLER_MODULE, FAKE_LIDAR_MODULE, node_command, start_process, stop_process

dds_env.force_here()  # at import, before anything in this process can initialise rclpy

MODULES = {"controller": CONTROLLER_MODULE, "fake_lidar": FAKE_LIDAR_MODULE}


@pytest.fixture
def domain_id():
    """A domain of this test's own: reserved on the machine, released after the test."""
    domain = dds_env.force_here(dds_env.random_domain_id())
    yield domain
    dds_env.release_domain_id(domain)


@pytest.fixture
def in_process_controller(domain_id: int):
    """The controller node in this process (on the default context, shut down afterwards)."""
    with controller_in_process(domain_id) as n:
        yield n


@pytest.fixture
def launch(domain_id: int, tmp_path: Path):
    """``launch("controller" | "fake_lidar", params_file=None, ros_args=(), **params) -> Popen``
    (``ros_args``: e.g. ``["-r", "__ns:=/truck"]``); every process still running at teardown is
    stopped (SIGINT, then SIGKILL of its group)."""
    procs: list[subprocess.Popen] = []

    def start(which: str, params_file: Path | None = None, ros_args=(), **params: Any) -> subprocess.Popen:
        name = f"{which}_{len(procs)}"
        proc = start_process(node_command(MODULES[which], params_file, params, ros_args), dds_env.child_env(domain_id),
                             tmp_path / f"{name}.log")
        proc.log = tmp_path / f"{name}.log"  # type: ignore[attr-defined]
        procs.append(proc)
        return proc

    yield start
    for proc in procs:
        stop_process(proc, signal.SIGINT, timeout=5.0)


@pytest.fixture
def client(domain_id: int):
    c = Client(domain_id)
    yield c
    c.close()
