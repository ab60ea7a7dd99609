"""ROS-free closed-loop simulation (world + LiDAR + rolling costmap + controller + plant)."""

from .closed_loop import REASONS, SimConfig, SimResult, segment_point_distance, simulate

__all__ = ["REASONS", "SimConfig", "SimResult", "segment_point_distance", "simulate"]
