"""The node's parameter files (``config/uge_mpc.yaml`` and the like), read without ROS.

A ROS 2 params file maps node names (``/**``, ``uge_mpc_node``, ``/ns/uge_mpc_node``, with ``*``
and ``**`` wildcards) to ``ros__parameters`` trees; nested keys are the dotted parameter names
(``vehicle: {max_accel: 3.0}`` is ``vehicle.max_accel``). rcl applies every section whose name
matches the node, later sections over earlier ones. The node leaves the matching to rcl
(``ros/runtime.py`` only refuses a file with no section for it); the benchmarks read a file the
same way here, so ``bench mpc --params FILE`` runs what the node would run from FILE.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable

# The controller node's name (ros/controller_node.py NAME), in the root namespace.
NODE_FQN = "/uge_mpc_node"


def flatten(tree: dict, prefix: str = "") -> dict:
    """``{"vehicle": {"max_accel": 3.0}}`` -> ``{"vehicle.max_accel": 3.0}``."""
    out: dict = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(flatten(value, f"{prefix}{key}."))
        else:
            out[prefix + str(key)] = value
    return out


def sections(tree: Any, prefix: str = "") -> Iterable[tuple[str, Any]]:
    """(node-name key, its ``ros__parameters`` tree) of a params file, in file order (nested
    namespaces joined by '/')."""
    if not isinstance(tree, dict):
        return
    for key, value in tree.items():
        if key == "ros__parameters":
            yield prefix or "/", value
        elif isinstance(value, dict):
            yield from sections(value, f"{prefix}/{str(key).strip('/')}")


# A token of a node-name key as rcl's params-file parser takes it: '*', '**', or a name (rcl refuses
# any other, e.g. 'uge_*', with "node name must not contain characters other than alphanumerics or
# '_'", and with it the whole file: rclpy.init fails, the node cannot start).
_KEY_TOKEN = re.compile(r"\*\*?|[A-Za-z0-9_]+")


def key_problem(key: str) -> str | None:
    """Why rcl refuses the node-name key ``key`` of a params file, or None for a valid one."""
    for token in key.strip("/").split("/"):
        if token and not _KEY_TOKEN.fullmatch(token):
            return (f"node name key {key!r}: {token!r} is neither a name (alphanumerics or '_') nor '*' / '**' "
                    f"(a '*' inside a name is no wildcard: rcl refuses the file)")
    return None


def matches(pattern: str, fqn: str) -> bool:
    """rcl's node-name matching of a valid key (:func:`key_problem`): ``*`` one token, ``**`` any
    number of tokens (checked against rclpy itself: test/ros/test_ros_review_s15.py)."""
    parts = [p for p in pattern.strip("/").split("/") if p]
    regex = ""
    for p in parts:
        regex += "(/[^/]+)*" if p == "**" else "/" + re.escape(p).replace(r"\*", "[^/]+")
    return re.fullmatch(regex or "/", fqn) is not None


def load_node_params(path: str | Path, fqn: str = NODE_FQN) -> dict:
    """The flat parameter values FILE gives the node ``fqn``; ValueError (naming the file) if it
    cannot be read, is not a params file, or has no section for the node (rcl would ignore it)."""
    import yaml

    try:
        tree = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise ValueError(f"params file {path}: cannot read it ({exc.strerror or exc})") from None
    except yaml.YAMLError as exc:
        raise ValueError(f"params file {path}: not YAML ({str(exc).splitlines()[0]})") from None
    found = list(sections(tree))
    if not found:
        raise ValueError(f"params file {path}: no 'ros__parameters' section (expected '/**: ros__parameters: ...')")
    for key, _ in found:  # rcl checks every key, the other nodes' too, before applying any
        problem = key_problem(key)
        if problem is not None:
            raise ValueError(f"params file {path}: {problem}")
    values: dict = {}
    applied = False
    for key, params in found:
        if not matches(key, fqn):
            continue
        if not isinstance(params, dict):
            raise ValueError(f"params file {path}: section {key!r} has no parameters (ros__parameters is "
                             f"{type(params).__name__}, expected a mapping)")
        values.update(flatten(params))
        applied = True
    if not applied:
        raise ValueError(f"params file {path}: no section applies to {fqn} (sections: "
                         f"{', '.join(k for k, _ in found)}); key it '/**:' or by the node's name")
    return values
