"""Answer a parameter of an unknown type, or with an empty name, on ``~/set_parameters`` with
successful=false.

``rcl_interfaces/ParameterValue.type`` is a uint8 of which 0-9 are defined. rclpy's parameter
service (``ParameterService._set_parameters_callback`` and ``_set_parameters_atomically_callback``
in rclpy/parameter_service.py, Jazzy) turns every request entry into ``Parameter.Type(type)``
without a guard: any other value raises ValueError out of the executor and ends the process (a
client built against another rcl_interfaces, a bridge or a fuzzer is enough). rclcpp refuses it.

An empty name: rclpy's ``Node._check_undeclared_parameters`` (rclpy/node.py, Jazzy 7.1.6) tests
``any(<the undeclared names>)``, and ``""`` is falsy, so an undeclared ``""`` passed as declared:
it was set (successful=true) and listed by ``~/list_parameters`` from then on. rclcpp's
``NodeParameters::set_parameters_atomically`` refuses it ("parameter name must not be empty").
The same check builds its refusal of an undeclared name from the generator ``any()`` used up:
``Invalid access to undeclared parameter(s): []``; that reason now names them (and the closest
declared name), as the node's start-up check does for a params file.
"""

from __future__ import annotations

import difflib
import weakref

from rcl_interfaces.msg import SetParametersResult
from rcl_interfaces.srv import SetParameters, SetParametersAtomically
from rclpy.node import Node
from rclpy.parameter import Parameter

KNOWN_TYPES = frozenset(t.value for t in Parameter.Type)
UNDECLARED = "Invalid access to undeclared parameter"  # rclpy's ParameterNotDeclaredException text


def _refusal(param) -> SetParametersResult | None:
    """The refusal of a request entry whose type rclpy cannot read or whose name is empty, or None."""
    if not param.name:
        return SetParametersResult(successful=False, reason="parameter name must not be empty (as rclcpp refuses it)")
    if param.value.type in KNOWN_TYPES:
        return None
    return SetParametersResult(successful=False, reason=f"parameter {param.name!r}: unknown type {param.value.type} "
                                                        f"(rcl_interfaces/ParameterType defines 0-9)")


def guard_parameter_requests(node: Node) -> None:
    """Wrap ``node``'s ``~/set_parameters`` and ``~/set_parameters_atomically`` callbacks: an entry
    of an unknown type or with an empty name is refused (logged, successful=false, nothing else of
    an atomic request set); the other entries of a ``set_parameters`` request are set one by one,
    as rclpy does. rclpy's refusal of an undeclared name gets the names (:func:`_named`)."""
    # The wrappers hold the logger and a weak reference, never the node: a node in a cycle with its
    # own services is not freed when its constructor fails, and a process that built such nodes did
    # not end (rclpy's own ParameterService holds its node by weakref too).
    logger, ref = node.get_logger(), weakref.ref(node)
    for service in node.services:  # rclpy keeps the parameter services' handles to itself
        if service.srv_type is SetParameters:
            service.callback = _guard_each(logger, ref, service.callback)
        elif service.srv_type is SetParametersAtomically:
            service.callback = _guard_all(logger, ref, service.callback)


def _named(result: SetParametersResult, params, ref) -> SetParametersResult:
    """rclpy's refusal of undeclared ``params`` with their names (it lists none), and the closest
    declared name of each; any other result as it is."""
    node = ref()
    if result.successful or not result.reason.startswith(UNDECLARED) or node is None:
        return result
    declared = node.list_parameters([], 0).names  # depth 0: every name
    hints = []
    for name in (p.name for p in params if not node.has_parameter(p.name)):
        close = difflib.get_close_matches(name, declared, n=1, cutoff=0.6)
        hints.append(f"{name!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
    return SetParametersResult(successful=False, reason=f"parameter(s) not declared: {', '.join(hints)}")


def _warn(logger, refusal: SetParametersResult) -> None:
    logger.warning(f"parameter refused: {refusal.reason}", throttle_duration_sec=2.0)


def _guard_each(logger, ref, handle):
    def guarded(request: SetParameters.Request, response: SetParameters.Response) -> SetParameters.Response:
        if all(_refusal(p) is None for p in request.parameters):
            response = handle(request, response)
            response.results = [_named(r, [p], ref) for p, r in zip(request.parameters, response.results)]
            return response
        for param in request.parameters:
            refusal = _refusal(param)
            if refusal is not None:
                _warn(logger, refusal)
                response.results.append(refusal)
            else:  # one entry at a time, as rclpy's own loop sets them
                one = handle(SetParameters.Request(parameters=[param]), SetParameters.Response())
                response.results.extend(_named(r, [param], ref) for r in one.results)
        return response
    return guarded


def _guard_all(logger, ref, handle):
    def guarded(request: SetParametersAtomically.Request,
                response: SetParametersAtomically.Response) -> SetParametersAtomically.Response:
        for param in request.parameters:
            refusal = _refusal(param)
            if refusal is not None:
                _warn(logger, refusal)
                response.result = refusal
                return response
        response = handle(request, response)
        response.result = _named(response.result, request.parameters, ref)
        return response
    return guarded
