"""The ROS 2 layer: thin nodes around the ROS-free core, message conversions, bags.

Only this package imports rclpy and message types (``params`` and ``dds_env`` need neither).
"""
