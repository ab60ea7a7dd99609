"""Safety settings changed on a running node: never silently off or ineffective.

The node in this process, unconfigured (autostart false: no warm-up), its parameters set through
rclpy's own set_parameters (the path of the SetParameters service); the log is read from fd 2."""

from __future__ import annotations

import array

import pytest
from rclpy.parameter import Parameter
from ros_helpers import controller_in_process

from uge_mpc_ros.ros.params import check_node_values, safety_notes

pytestmark = pytest.mark.dds


@pytest.fixture
def node(domain_id, tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("/**:\n  ros__parameters:\n    autostart: false\n    safety_time: 0.3\n")
    with controller_in_process(domain_id, ["p", "--ros-args", "--params-file", str(f)]) as n:
        yield n


def _set(node, **values):
    return node.set_parameters_atomically([Parameter(k.replace("__", "."), value=v) for k, v in values.items()])


def test_turning_the_collision_monitor_off_live_is_an_error_in_the_log(node, capfd):
    capfd.readouterr()
    assert _set(node, safety_time=0.0).successful
    err = capfd.readouterr().err
    assert "safety parameter(s) changed while unconfigured: safety_time 0.3 -> 0.0" in err, err
    assert "[ERROR]" in err and "collision monitor is OFF (safety_time 0)" in err, err
    assert _set(node, safety_time=0.4).successful  # back on: a warning, no new error
    err = capfd.readouterr().err
    assert "safety_time 0.0 -> 0.4" in err and "[ERROR]" not in err, err


def test_a_shrunk_footprint_and_a_longer_watchdog_are_announced(node, capfd):
    capfd.readouterr()
    assert _set(node, vehicle__length=0.01, vehicle__width=0.01).successful
    err = capfd.readouterr().err
    assert "[WARN]" in err and "vehicle.length 0.8 -> 0.01" in err and "vehicle.width 0.5 -> 0.01" in err, err
    assert _set(node, watchdog_timeout=2.0).successful
    err = capfd.readouterr().err
    assert "[ERROR]" in err and "watchdog_timeout 2 s is longer than safety_time 0.3 s" in err, err
    assert _set(node, scan_deskew=False).successful  # the map is built differently: a warning
    err = capfd.readouterr().err
    assert "[WARN]" in err and "scan_deskew True -> False" in err, err
    assert _set(node, visualize=True).successful  # not a safety setting: info only
    err = capfd.readouterr().err
    assert "parameter(s) changed: visualize False -> True" in err and "[WARN]" not in err, err
    same = list(node.get_parameter("uge.process_noise").value)  # an array re-set to its value: no change
    assert _set(node, uge__process_noise=array.array("d", same)).successful  # as the service delivers it
    assert "changed" not in capfd.readouterr().err


def test_a_watchdog_shorter_than_the_control_period_is_refused(node):
    """It would send a zero between ordinary cycles: at 2 Hz with the default 0.3 s watchdog
    every cycle's command was followed by a zero 0.3 s later (accepted before)."""
    result = _set(node, control_rate=2.0, safety_time=0.0)  # (the monitor would refuse 2 Hz itself)
    assert not result.successful and "watchdog_timeout=0.3 s is shorter than 1.5 control periods" in result.reason
    assert node.get_parameter("control_rate").value == 10.0  # the old value kept
    result = _set(node, watchdog_timeout=0.1)  # at 10 Hz
    assert not result.successful and "0.150 s at control_rate=10 Hz" in result.reason, result.reason
    assert node.get_parameter("safety_time").value == 0.3
    assert _set(node, control_rate=2.0, safety_time=0.0, watchdog_timeout=0.75).successful  # together: fine


def test_a_local_map_of_more_cells_than_memory_and_the_cycle_allow_is_refused(node):
    """size 200 m at 0.01 m: 20,000 x 20,000 cells (1.6 GB a layer) was accepted and built at
    the next cycle."""
    result = _set(node, local_map__size=200.0, local_map__resolution=0.01)
    assert not result.successful and "is 20000 x 20000 cells, more than 2000 per side" in result.reason, result.reason
    assert node.get_parameter("local_map.resolution").value == 0.1
    assert _set(node, local_map__size=40.0, local_map__resolution=0.05).successful  # 800 x 800


def test_the_combination_checks_without_ros():
    check_node_values({"control_rate": 10.0, "watchdog_timeout": 0.15})
    with pytest.raises(ValueError, match="between ordinary cycles"):
        check_node_values({"control_rate": 5.0, "watchdog_timeout": 0.29})
    assert safety_notes({"safety_time": 0.3, "watchdog_timeout": 0.3}) == []
    assert any("OFF" in n for n in safety_notes({"safety_time": 0.0}))
    assert any("actuator_limits is false" in n for n in safety_notes({"safety_time": 0.3, "vehicle.actuator_limits": False}))


def test_a_release_on_an_e_stop_topic_with_two_publishers_is_warned(node, capfd):
    """std_msgs/Bool names no sender: one button's false releases another's stop. Said loudly."""
    import time

    from std_msgs.msg import Bool

    pubs = [node.create_publisher(Bool, "e_stop", 10) for _ in range(2)]
    deadline = time.monotonic() + 30.0
    while node._estop_sub.get_publisher_count() < 2 and time.monotonic() < deadline:
        time.sleep(0.05)  # graph discovery of our own publishers: a condition, with a timeout
    assert node._estop_sub.get_publisher_count() == 2
    capfd.readouterr()
    node._on_estop("topic", True)
    node._on_estop("topic", False)
    err = capfd.readouterr().err
    assert "e_stop has 2 publishers: a false from any of them releases a stop another holds" in err, err
    for p in pubs:
        node.destroy_publisher(p)
