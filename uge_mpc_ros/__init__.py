"""uge_mpc_ros: UGE-MPC and sampling-based MPC baselines for an Ackermann vehicle.

The numerical core (everything outside :mod:`uge_mpc_ros.ros`) imports neither rclpy nor
message types, so it serves the ROS nodes, the ROS-free simulator, the benchmarks and bag replay.
"""

__version__ = "0.1.0"
