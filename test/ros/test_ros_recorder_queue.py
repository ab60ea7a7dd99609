"""The bag recorder keeps every scan that reaches it while its process is busy: replay is exact
only if the bag holds each scan the node fused. Found by the 20-runs check (issue 15, item 7):
with the sensor profile's queue of 5, the closed-loop run's recorder lost 40 of 179 scans on a
loaded machine, 29 of them fused by the node, and offline replay differed from cycle 60 on."""

import numpy as np
import pytest
from rclpy.qos import qos_profile_sensor_data
from ros_helpers import Client
from sensor_msgs.msg import LaserScan

from uge_mpc_ros.lidar import LidarConfig
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros.bag import BagRecorder, read_messages


PROBE = 1  # ns: the stamp of the scans that only establish the match


@pytest.mark.dds
def test_scans_sent_while_the_recorder_does_not_spin_are_all_recorded(domain_id, tmp_path):
    from rclpy.serialization import deserialize_message

    sensor, recorder_side = Client(domain_id), Client(domain_id)  # two participants, as two processes
    try:
        pub = sensor.node.create_publisher(LaserScan, "/scan", qos_profile_sensor_data)
        recorder = BagRecorder(recorder_side.node, tmp_path / "bag", topics={"/scan": "sensor_msgs/msg/LaserScan"})
        written: list[int] = []
        write = recorder._write

        def spy(topic: str, raw: bytes) -> None:
            write(topic, raw)
            written.append(cv.stamp_ns(deserialize_message(raw, LaserScan).header.stamp))

        recorder._write = spy
        lidar = LidarConfig()

        def scan(stamp: int, r: float = 2.0) -> LaserScan:
            return cv.scan_msg(np.full(lidar.num_beams, r), lidar, stamp)

        # matched both ways: a probe scan has been written (best effort drops while matching)
        recorder_side.spin_until(lambda: (pub.publish(scan(PROBE)), bool(written))[1], 30.0, "a probe scan recorded")
        sent = []
        for k in range(30):  # 3 s of a 10 Hz LiDAR while the recorder's executor is busy elsewhere
            sent.append(1_000_000_000 + k * 100_000_000)
            pub.publish(scan(sent[-1], 2.0 + 0.01 * k))
        recorder_side.spin_until(lambda: sent[-1] in written, 30.0, "the last scan recorded",
                                 lambda: f"recorded {[t for t in written if t != PROBE]}")
        recorder.close()
    finally:
        sensor.close()
        recorder_side.close()
    assert [t for t in written if t != PROBE] == sent
    got = [cv.stamp_ns(m.msg.header.stamp) for m in read_messages(tmp_path / "bag", ["/scan"])]
    assert [t for t in got if t != PROBE] == sent
