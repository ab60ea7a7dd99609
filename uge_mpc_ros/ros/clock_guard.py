"""Drop a ``/clock`` message rclpy cannot turn into a time, instead of ending the process.

``builtin_interfaces/Time.sec`` is an int32. rclpy's ``TimeSource.clock_callback``
(rclpy/time_source.py, Jazzy) hands every ``/clock`` message to ``Time.from_msg``, which raises
ValueError ("Seconds value must not be negative") for ``sec < 0``; raised out of the executor, it
ends a node that runs on ``use_sim_time`` (a simulator or bag tool that subtracts an offset is
enough; its clean-up sends a zero, then nothing controls the truck). Such a message is dropped with a warning: the ROS
clock keeps its last time (the node's steady-clock watchdog stops the vehicle if no good
``/clock`` follows).
"""

from __future__ import annotations

from rclpy.node import Node


def refuse_negative_clock(node: Node) -> None:
    """Guard ``node``'s ``/clock`` subscription, the present one (``use_sim_time`` given at start)
    and any created later (``use_sim_time`` set at run time)."""
    # Private in rclpy 7.1.6 (Jazzy), with no public replacement: the node's TimeSource, and its
    # subscription, which TimeSource creates with its own clock_callback when sim time starts.
    source = node._time_source
    handle = source.clock_callback
    logger = node.get_logger()  # not the node: see parameter_guard (no cycle through the node)

    def guarded(msg) -> None:
        if msg.clock.sec < 0:
            logger.warning(f"/clock refused: time {msg.clock.sec} s {msg.clock.nanosec} ns is negative; "
                                      f"the ROS clock stays at its last time", throttle_duration_sec=2.0)
            return
        handle(msg)

    source.clock_callback = guarded  # TimeSource subscribes with self.clock_callback when sim time starts
    if source._clock_sub is not None:
        source._clock_sub.callback = guarded
