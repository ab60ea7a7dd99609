"""TF over DDS: the simulator publishes its frames and LiDAR mount; the controller maps scans
with the mount from /tf_static, falls back to its parameters without one, refuses a bad one,
and takes goals in any frame TF connects to odom."""

import math
from pathlib import Path

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from rcl_interfaces.srv import GetParameters
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage
from ros_helpers import assert_running

from uge_mpc_ros.frames import Transform, planar_mount, quaternion_of
from uge_mpc_ros.lidar import LidarConfig, simulate_scan
from uge_mpc_ros.world import World, resolve_world_path
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros.tf_listener import TF_QOS, TF_STATIC_PUB_QOS, TF_STATIC_QOS, transform_msg

pytestmark = pytest.mark.dds
NODE = "/uge_mpc_node"


def test_fake_lidar_publishes_its_frames_mount_and_clock(launch, client):
    lidar = launch("fake_lidar", world="mpc_1", publish_clock=True, **{
        "lidar.mount_x": 0.3, "lidar.mount_y": -0.1, "lidar.mount_yaw": math.pi, "lidar.upside_down": True})
    got = {"static": [], "tf": [], "scan": [], "odom": [], "clock": []}
    client.node.create_subscription(TFMessage, "/tf_static", got["static"].append, TF_STATIC_QOS)
    client.node.create_subscription(TFMessage, "/tf", got["tf"].append, TF_QOS)
    client.node.create_subscription(LaserScan, "/scan", got["scan"].append, qos_profile_sensor_data)
    client.node.create_subscription(Odometry, "/odom", got["odom"].append, 10)
    client.node.create_subscription(Clock, "/clock", got["clock"].append, 10)
    client.spin_until(lambda: all(len(v) >= 2 for k, v in got.items() if k != "static") and got["static"], 30.0,
                      "static and dynamic TF, scans, odometry and the clock")
    assert_running(lidar)
    (mount,) = got["static"][0].transforms
    assert (mount.header.frame_id, mount.child_frame_id) == ("base_link", "laser")
    t, q = mount.transform.translation, mount.transform.rotation
    m = planar_mount(Transform.from_msg_values((t.x, t.y, t.z), (q.x, q.y, q.z, q.w)))
    assert m.mirrored and abs(abs(m.yaw) - math.pi) < 1e-9 and (m.x, m.y) == pytest.approx((0.3, -0.1))
    assert all(s.header.frame_id == "laser" for s in got["scan"])
    (base,) = got["tf"][-1].transforms
    assert (base.header.frame_id, base.child_frame_id) == ("odom", "base_link")
    stamp = cv.stamp_ns(base.header.stamp)
    # /tf and /odom are separate topics: the odometry of the newest transform's instant may still be
    # on its way when the transform has arrived; wait for it (it never comes if the stamps differ).
    client.spin_until(lambda: any(cv.stamp_ns(o.header.stamp) == stamp for o in got["odom"]), 10.0,
                      "the odometry of the last transform's instant")
    odom = {cv.stamp_ns(o.header.stamp): cv.pose_of_odom(o) for o in got["odom"]}
    assert stamp in odom  # published with the odometry of the same instant, the same pose
    assert base.transform.translation.x == pytest.approx(odom[stamp][0])
    assert cv.yaw_of(base.transform.rotation) == pytest.approx(odom[stamp][2])
    assert cv.stamp_ns(got["clock"][-1].clock) > cv.stamp_ns(got["clock"][0].clock)
    # the scans are simulated from that mount: the same ranges as the core's LiDAR mounted so
    world = World.load(resolve_world_path("mpc_1"))
    mounted = LidarConfig(mount_x=0.3, mount_y=-0.1, mount_yaw=math.pi, upside_down=True)
    scan = next(s for s in got["scan"] if cv.stamp_ns(s.header.stamp) in odom)
    pose = odom[cv.stamp_ns(scan.header.stamp)]
    ranges = np.array(scan.ranges, dtype=float)
    expected = simulate_scan(world, pose, mounted)
    assert np.isfinite(expected).sum() > 100
    np.testing.assert_allclose(ranges, expected, rtol=1e-6)
    assert not np.allclose(ranges, simulate_scan(world, pose, LidarConfig(mount_x=0.3, mount_y=-0.1)), rtol=1e-3)


class FakeRobot:
    """The test process as driver: odometry at the origin and a scan with a wall 3 m straight
    ahead of the sensor (laser frame), at 10 Hz; the controller's costmap as received."""

    def __init__(self, client):
        self.client = client
        node = client.node
        self.odom_pub = node.create_publisher(Odometry, "/odom", 10)
        self.scan_pub = node.create_publisher(LaserScan, "/scan", qos_profile_sensor_data)
        self.static_pub = node.create_publisher(TFMessage, "/tf_static", TF_STATIC_PUB_QOS)
        self.tf_pub = node.create_publisher(TFMessage, "/tf", TF_QOS)
        self.goal_pub = node.create_publisher(PoseStamped, "/goal_pose", 1)
        self.grids: list[OccupancyGrid] = []
        node.create_subscription(OccupancyGrid, f"{NODE}/costmap", self.grids.append, 1)
        self.lidar = LidarConfig()
        self.ranges = np.full(self.lidar.num_beams, np.inf)
        self.ranges[175:186] = 3.0  # the beams around 0 rad in the sensor frame
        node.create_timer(0.1, self._tick)

    def _tick(self):
        ns = self.client.node.get_clock().now().nanoseconds
        self.odom_pub.publish(cv.odom_msg(np.zeros(3), 0.0, 0.0, ns))
        self.scan_pub.publish(cv.scan_msg(self.ranges, self.lidar, ns, "laser"))

    def wall_x(self, after: int = 0) -> float | None:
        """Mean x (odom) of the occupied cells in the newest costmap after the ``after``-th."""
        if len(self.grids) <= after:
            return None
        g = self.grids[-1]
        data = np.array(g.data, dtype=np.int8).reshape(g.info.height, g.info.width)
        rows, cols = np.nonzero(data == 100)
        if not len(cols):
            return None
        return float(g.info.origin.position.x + (cols.mean() + 0.5) * g.info.resolution)


def _param(client, name):
    srv = client.node.create_client(GetParameters, f"{NODE}/get_parameters")
    return parameter_value_to_python(client.call(srv, GetParameters.Request(names=[name])).values[0])


def test_the_mount_from_tf_static_moves_the_mapped_wall_and_map_goals_are_converted(launch, client):
    ctrl = launch("controller", goal_x=0.0, goal_y=8.0, goal_enabled=True, publish_costmap=True,
                  costmap_every=1, lidar_offset=0.25)
    robot = FakeRobot(client)
    # No TF: the parameters (0.25 m ahead, facing forward) put the wall ahead, at x = 3.25.
    client.spin_until(lambda: (x := robot.wall_x()) is not None and abs(x - 3.25) < 0.15, 40.0,
                      "the wall ahead with the parameter mount")
    # A refused transform (NaN quaternion) changes nothing.
    robot.static_pub.publish(TFMessage(transforms=[
        transform_msg("base_link", "laser", (0.25, 0, 0.2), (math.nan, 0, 0, 1), 0)]))
    seen = len(robot.grids)
    client.spin_until(lambda: len(robot.grids) > seen + 5, 20.0, "more costmaps")
    assert abs(robot.wall_x() - 3.25) < 0.15
    # The Slamtec mount, yaw pi, 0.1 m ahead: the same scan is a wall behind, at x = 0.1 - 3.
    robot.static_pub.publish(TFMessage(transforms=[
        transform_msg("base_link", "laser", (0.1, 0, 0.2), quaternion_of(yaw=math.pi), 0)]))
    client.spin_until(lambda: (x := robot.wall_x()) is not None and abs(x + 2.9) < 0.15, 40.0,
                      "the wall behind with the TF mount (the old map cleared); log:\n" + Path(ctrl.log).read_text()[-2000:])
    assert_running(ctrl)
    log = Path(ctrl.log).read_text()
    assert "refused" in log and "not finite" in log
    assert "LiDAR mount from TF 'base_link' -> 'laser'" in log and "yaw=180.0 deg" in log

    # A goal in map: converted with the latest map -> odom (odom at map (10, 0), turned +90 deg).
    robot.tf_pub.publish(TFMessage(transforms=[
        transform_msg("map", "odom", (10.0, 0.0, 0.0), quaternion_of(yaw=math.pi / 2), 0)]))
    # Re-sent until converted with the new transform (no fixed wait for the TF to arrive).
    client.spin_until(lambda: (robot.goal_pub.publish(cv.goal_pose_msg(np.array([10.0, 3.0]), 0, "map")),
                               abs(_param(client, "goal_x") - 3.0) < 1e-6)[1], 20.0, "the map goal as goal_x = 3")
    assert abs(_param(client, "goal_y")) < 1e-6
    # A goal in a frame TF does not know is refused: the goal stays.
    robot.goal_pub.publish(cv.goal_pose_msg(np.array([1.0, 1.0]), 0, "camera"))
    client.spin_until(lambda: "goal in frame 'camera' refused" in Path(ctrl.log).read_text(), 20.0,
                      "the refusal in the log")
    assert (_param(client, "goal_x"), _param(client, "goal_y")) == pytest.approx((3.0, 0.0))
