"""Snapshot of ``fake_lidar_node``'s parameters as ROS sees them: for every declared parameter its
default, type, description, read-only flag and descriptor range, and the outcome of starting the
node with each of a fixed set of probe values (``ok`` or the reason it refuses to start).

The node is built in this process, once per probe (``rclpy.init`` with ``-p name:=value``), on a
shared-memory domain of its own, so what is recorded is what a user sees, whatever the code
behind the declarations. test/ros/data/fake_lidar_params_before.json was written once by this
script from the hand-written ``_PARAMS`` table (commit 3f3d009: `git archive 3f3d009 | tar -x -C
/tmp/old`, copy this file to /tmp/old/tools, then `python tools/fake_lidar_param_snapshot.py >
test/ros/data/fake_lidar_params_before.json` there, with the DDS environment of `make test`).
test/test_fake_lidar_params.py compares the generated table and its validation with it offline;
running this script on the current code and diffing is the end-to-end check (about a minute).
Do not regenerate the file from the current code: a deliberate change is edited in by hand.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TYPES = {1: "bool", 2: "int", 3: "float", 4: "str"}  # rcl_interfaces ParameterType
RCLPY_OWN = ("use_sim_time", "start_type_description_service")  # declared by every rclpy node


def probes(kind: str) -> dict[str, object]:
    """Values to start the node with: range ends of the checks the node had, odd values and one
    of a wrong type."""
    if kind == "bool":
        return {"true": True, "false": False, "wrong_type": 1}
    if kind == "int":
        return {"minus_one": -1, "zero": 0, "one": 1, "two": 2, "big": 1_000_000, "wrong_type": 1.5}
    if kind == "float":
        values = {"zero": 0.0, "minus_one": -1.0, "tiny": 1e-3, "0.09": 0.09, "0.1": 0.1, "0.5": 0.5, "one": 1.0,
                  "two": 2.0, "100": 100.0, "100.5": 100.5, "1000": 1000.0, "1000.5": 1000.5, "huge": 1e9,
                  "nan": math.nan, "inf": math.inf, "minus_inf": -math.inf, "wrong_type": "x"}
        return values
    return {"bogus": "bogus", "empty": "", "drive": "drive", "cmd_vel": "cmd_vel", "mpc_2": "mpc_2", "wrong_type": 3}


def _yaml(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, str):
        return "'" + value + "'"
    return str(value)


def _start(overrides: list[str]):
    """(node or None, outcome) of building the node with ``overrides`` ("name:=value")."""
    import rclpy
    from rclpy.exceptions import ParameterException

    from uge_mpc_ros.ros.fake_lidar_node import FakeLidarNode
    from uge_mpc_ros.ros.runtime import StartupError

    args = ["fake_lidar_node", "--ros-args", *[a for o in overrides for a in ("-p", o)]]
    rclpy.init(args=args)
    node = None
    try:
        node = FakeLidarNode()
        return node, "ok"
    except StartupError as exc:
        return None, f"StartupError: {exc}".replace(str(ROOT), "<root>")
    except ParameterException as exc:
        return None, f"{type(exc).__name__}: {str(exc).splitlines()[0]}"
    except Exception as exc:  # noqa: BLE001 - recorded: a crash is an outcome too
        return None, f"crash {type(exc).__name__}: {exc}".replace(str(ROOT), "<root>")
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.shutdown()


def table() -> dict:
    import rclpy

    from uge_mpc_ros.ros import dds_env

    dds_env.force_here(dds_env.random_domain_id())
    rclpy.init(args=["fake_lidar_node"])
    from uge_mpc_ros.ros.fake_lidar_node import FakeLidarNode

    node = FakeLidarNode()
    out = {}
    try:
        names = [n for n in node.list_parameters([], 0).names if n not in RCLPY_OWN]
        for name, d in zip(names, node.describe_parameters(names)):
            low = high = None
            if d.floating_point_range:
                low, high = d.floating_point_range[0].from_value, d.floating_point_range[0].to_value
            elif d.integer_range:
                low, high = d.integer_range[0].from_value, d.integer_range[0].to_value
            out[name] = {"default": node.get_parameter(name).value, "type": TYPES[d.type], "low": low, "high": high,
                         "read_only": d.read_only, "description": d.description, "refusals": {}}
    finally:
        node.destroy_node()
        rclpy.shutdown()
    return out


def snapshot() -> dict:
    entries = table()
    for name, entry in entries.items():
        for label, value in probes(entry["type"]).items():
            _, outcome = _start([f"{name}:={_yaml(value)}"])
            entry["refusals"][label] = {"value": value, "outcome": outcome}
    return entries


if __name__ == "__main__":
    json.dump(snapshot(), sys.stdout, indent=1, allow_nan=True)
    sys.stdout.write("\n")
