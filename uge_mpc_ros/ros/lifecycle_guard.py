"""Answer a lifecycle transition the current state does not offer with success=false; log the
exception of a lifecycle callback (:func:`logs_exceptions`).

rclpy's ``~/change_state`` (``LifecycleNodeMixin.__on_change_state`` in rclpy/lifecycle/node.py,
Jazzy) hands such a request id to rcl_lifecycle, whose "Transition is not registered" error is
raised out of the executor and ends the process; rclcpp's ``LifecycleNode`` answers
``success=false`` instead. A repeated configure is what a lifecycle manager re-sends when an
answer was lost, so the controller must survive it.
"""

from __future__ import annotations

import functools
import traceback
from typing import Any, Callable

from lifecycle_msgs.srv import ChangeState
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn


def refuse_unavailable_transitions(node: LifecycleNode) -> None:
    """Wrap ``node``'s ``~/change_state`` callback: an id the current state does not offer is
    refused (logged, success=false). Requests by label are left to rclpy, which already refuses
    an unknown label."""
    # The service through the public ``Node.services`` (the lifecycle services are among them);
    # the state machine stays private: rclpy 7.1.6 (Jazzy) has no public accessor for the current
    # state or its transitions (the ~/get_* services' handlers are name-mangled).
    service = next(s for s in node.services if s.srv_type is ChangeState)
    handle = service.callback
    machine, logger = node._state_machine, node.get_logger()  # not the node (see parameter_guard)

    def guarded(request, response):
        if not request.transition.label:
            offered = {t[0] for t in machine.available_transitions}
            if request.transition.id not in offered:
                state = machine.current_state[1]
                logger.warning(
                    f"refused transition {request.transition.id}: not offered in state {state}"
                    f" (offered: {sorted(offered)})")
                response.success = False
                return response
        return handle(request, response)

    service.callback = guarded


def logs_exceptions(callback: Callable[[Any, LifecycleState], TransitionCallbackReturn]):
    """A lifecycle callback (``on_configure`` ... ``on_error``) whose exception is logged.

    rclpy's ``LifecycleNodeMixin.__execute_callback`` (rclpy/lifecycle/node.py, Jazzy 7.1.6) turns an
    exception into ERROR without a word (``# TODO(ivanpauno): log sth here``): the transition failed
    and the node went through ``on_error`` while the log gave no reason. rclcpp logs it. Here one
    error line names the callback, the exception and where it was raised, ``node._transition_error``
    keeps the text (the start-up error says it), and the state machine goes on as rclpy's would:
    ERROR, so error processing, ``on_error``, unconfigured. An exception in ``on_error`` itself
    ends in finalized, and the process ends as after the shutdown transition."""
    @functools.wraps(callback)
    def logged(node, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            return callback(node, state)
        except Exception as exc:  # noqa: BLE001 - logged, then the transition errs as rclpy's would
            frame = traceback.extract_tb(exc.__traceback__)[-1]
            where = f"{frame.filename.rsplit('/', 1)[-1]}:{frame.lineno} in {frame.name}"
            node._transition_error = f"{callback.__name__} raised {exc!r} ({where})"
            failed_error = callback.__name__ == "on_error"  # rcl_lifecycle: error processing failed, finalized
            node.get_logger().error(f"{node._transition_error} in state {state.label}: the transition failed"
                                    + ("; finalized, exiting" if failed_error else ", error processing"))
            if failed_error:
                node.finished = True  # as after the shutdown transition: run_node ends the process
            return TransitionCallbackReturn.ERROR
    return logged
