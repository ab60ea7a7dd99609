"""Answer a lifecycle transition the current state does not offer with success=false.

rclpy's ``~/change_state`` (``LifecycleNodeMixin.__on_change_state`` in rclpy/lifecycle/node.py,
Jazzy) hands such a request id to rcl_lifecycle, whose "Transition is not registered" error is
raised out of the executor and ends the process; rclcpp's ``LifecycleNode`` answers
``success=false`` instead. A repeated configure is what a lifecycle manager re-sends when an
answer was lost, so the controller must survive it.
"""

from __future__ import annotations

from rclpy.lifecycle import LifecycleNode


def refuse_unavailable_transitions(node: LifecycleNode) -> None:
    """Wrap ``node``'s ``~/change_state`` callback: an id the current state does not offer is
    refused (logged, success=false). Requests by label are left to rclpy, which already refuses
    an unknown label."""
    # rclpy keeps the service and the state machine private; nothing public replaces either.
    service = node._service_change_state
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
