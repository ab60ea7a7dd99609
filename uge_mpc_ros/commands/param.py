"""``uge-mpc param``: ``ros2 param list/get/set/describe`` for machines without the ros2 CLI,
through the same ``/<node>/*_parameters`` services. A value is read as YAML, as by ros2 param;
an integer given for a double parameter is taken as a double. ``uge-mpc param table`` prints
the docs table of every parameter (docs/parameters.md), generated offline from the config
metadata: no node, no DDS."""

from __future__ import annotations

import argparse
import math
import os


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("verb", choices=("list", "get", "set", "describe", "table"),
                   help="table: print the markdown table of the parameters (docs/parameters.md), no node needed")
    p.add_argument("node", nargs="?", help="node name, e.g. /uge_mpc_node")
    p.add_argument("name", nargs="?", help="parameter name (get, set, describe)")
    p.add_argument("value", nargs="?", help="value for set (YAML: 4.0, true, mppi, [0.1, 0.1, 0.01])")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the node's services")
    p.add_argument("--domain-id", type=int, default=None, help="ROS_DOMAIN_ID (default: the environment's, else 0)")


def run(args: argparse.Namespace) -> int:
    if args.verb == "table":
        from ..ros.params import markdown_table

        print(markdown_table(), end="")
        return 0
    if not args.node:
        raise ValueError(f"param {args.verb} needs a node name, e.g. /uge_mpc_node")
    import rclpy
    import yaml
    from rcl_interfaces.msg import ParameterType
    from rclpy.parameter import Parameter, parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient
    from rclpy.signals import SignalHandlerOptions

    from ..ros import dds_env
    from ..ros.service_call import RESEND_AFTER, first_answer

    if args.verb != "list" and not args.name:
        raise ValueError(f"param {args.verb} needs a parameter name")
    if args.verb == "set" and args.value is None:
        raise ValueError("param set needs a value")
    domain = args.domain_id if args.domain_id is not None else int(os.environ.get("ROS_DOMAIN_ID", "0") or 0)
    dds_env.force_here(domain)
    rclpy.init(domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("uge_mpc_param_client")
    client = AsyncParameterClient(node, args.node.lstrip("/"))

    def call(send, resend_after: float = RESEND_AFTER):
        """The answer to ``send()``, resent after ``resend_after`` s without one (an idempotent
        request; math.inf: sent once)."""
        answer = first_answer(send, lambda seconds: rclpy.spin_once(node, timeout_sec=seconds), args.timeout,
                              resend_after)
        if answer is None:
            raise OSError(f"no answer from {args.node} within {args.timeout:g} s")
        return answer

    try:
        if not client.wait_for_services(timeout_sec=args.timeout):
            raise OSError(f"node {args.node} not found on domain {domain} (no parameter services)")
        if args.verb == "list":
            for name in sorted(call(client.list_parameters).result.names):
                print(f"  {name}")
            return 0
        if args.verb == "get":
            value = call(lambda: client.get_parameters([args.name])).values[0]
            if value.type == ParameterType.PARAMETER_NOT_SET:
                print(f"parameter {args.name} not set")
                return 1
            print(f"{args.name}: {parameter_value_to_python(value)!r}")
            return 0
        descriptor = call(lambda: client.describe_parameters([args.name])).descriptors[0]
        if args.verb == "describe":
            print(f"parameter {args.name}\n  type: {Parameter.Type(descriptor.type).name}\n"
                  f"  description: {descriptor.description}\n  read only: {descriptor.read_only}")
            for r in list(descriptor.floating_point_range) + list(descriptor.integer_range):
                print(f"  range: [{r.from_value}, {r.to_value}]")
            if descriptor.additional_constraints:
                print(f"  constraints: {descriptor.additional_constraints}")
            return 0
        value = yaml.safe_load(args.value)
        if descriptor.type == ParameterType.PARAMETER_DOUBLE and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        call(lambda: client.set_parameters([]))  # a harmless probe: a set is sent once
        result = call(lambda: client.set_parameters([Parameter(args.name, value=value)]), math.inf).results[0]
        if result.successful:
            print("Set parameter successful")
            return 0
        print(f"Setting parameter failed: {result.reason}")
        return 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
