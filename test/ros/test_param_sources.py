"""Parameter sources a vehicle team gets wrong: a misspelt name, a file keyed for another node.
rcl drops both silently; the nodes refuse to start instead (exit 2 over DDS: test_ros_faults)."""

from __future__ import annotations

import pytest

from uge_mpc_ros.params_file import matches
from uge_mpc_ros.ros.runtime import StartupError, node_fqn, params_files, refuse_foreign_params_files


@pytest.mark.parametrize("pattern, fqn, ok", [
    ("/**", "/uge_mpc_node", True),
    ("/**", "/truck/uge_mpc_node", True),
    ("uge_mpc_node", "/uge_mpc_node", True),
    ("/uge_mpc_node", "/truck/uge_mpc_node", False),
    ("/truck/uge_mpc_node", "/truck/uge_mpc_node", True),
    ("/*/uge_mpc_node", "/truck/uge_mpc_node", True),
    ("/*/uge_mpc_node", "/uge_mpc_node", False),
    ("/**/uge_mpc_node", "/a/b/uge_mpc_node", True),
    ("/**/uge_mpc_node", "/uge_mpc_node", True),
    ("uge_mpc", "/uge_mpc_node", False),
    ("/*", "/uge_mpc_node", True),  # ("/uge_*": rcl refuses the file, test_review_s15.py)
    ("fake_lidar_node", "/uge_mpc_node", False),
])
def test_node_name_keys_match_as_rcl_matches_them(pattern, fqn, ok):
    assert matches(pattern, fqn) is ok


def test_the_name_and_files_come_from_the_ros_arguments():
    args = ["prog", "--ros-args", "-r", "__ns:=/truck", "--params-file", "a.yaml", "-r", "__node:=ctl",
            "-p", "x:=1", "--params-file", "b.yaml", "--", "--params-file", "not_ros.yaml"]
    assert node_fqn("uge_mpc_node", args) == "/truck/ctl"
    assert params_files(args) == ["a.yaml", "b.yaml"]
    assert node_fqn("uge_mpc_node", ["prog"]) == "/uge_mpc_node"


def test_a_params_file_for_another_node_is_refused(tmp_path):
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text("uge_mpc:\n  ros__parameters:\n    safety_time: 0.3\n")
    right = tmp_path / "right.yaml"
    right.write_text("fake_lidar_node:\n  ros__parameters: {}\ntruck:\n  uge_mpc_node:\n    ros__parameters:\n"
                     "      safety_time: 0.3\n")
    with pytest.raises(StartupError, match=r"wrong.yaml: no section applies to /uge_mpc_node \(sections: /uge_mpc\)"):
        refuse_foreign_params_files("uge_mpc_node", ["p", "--ros-args", "--params-file", str(wrong)])
    # one section for this node (nested namespace) is enough; the other node's section is fine
    refuse_foreign_params_files("uge_mpc_node", ["p", "--ros-args", "-r", "__ns:=/truck", "--params-file", str(right)])
    with pytest.raises(StartupError, match="no section applies to /uge_mpc_node"):  # not in /truck
        refuse_foreign_params_files("uge_mpc_node", ["p", "--ros-args", "--params-file", str(right)])


def test_the_vehicle_params_file_applies_to_the_node_under_any_name(tmp_path):
    from uge_mpc_ros.ros.closed_loop import package_file

    path = str(package_file("config/uge_mpc.yaml"))
    for remap in ([], ["-r", "__ns:=/truck"], ["-r", "__node:=other"]):
        refuse_foreign_params_files("uge_mpc_node", ["p", "--ros-args", *remap, "--params-file", path])


@pytest.mark.dds
def test_a_misspelt_parameter_is_refused_before_the_node_configures(domain_id, tmp_path):
    import rclpy

    from uge_mpc_ros.ros.controller_node import ControllerNode

    f = tmp_path / "typo.yaml"
    f.write_text("/**:\n  ros__parameters:\n    safty_time: 0.3\n    vehicle:\n      v_maxx: 1.0\n"
                 "    stale_timeout: 0.4\n")
    rclpy.init(args=["p", "--ros-args", "--params-file", str(f)], domain_id=domain_id)
    try:
        with pytest.raises(StartupError) as err:
            ControllerNode()
        text = str(err.value)
        assert "'safty_time' (did you mean 'safety_time'?)" in text, text
        assert "'vehicle.v_maxx' (did you mean 'vehicle.v_max'?)" in text, text
        assert "stale_timeout" not in text  # a declared name is not named
    finally:
        rclpy.try_shutdown()
