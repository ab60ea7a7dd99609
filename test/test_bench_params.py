"""bench mpc --params FILE: the trials run what the controller node builds from the params file.

The specification is the node's own loader (``ros.params.settings_from_values``, what the node
builds from a file) and rcl's section matching; the simulator keeps its model step, control rate
and LiDAR mount, and refuses a file that plans at another step or rate.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from uge_mpc_ros import cli
from uge_mpc_ros.bench import mpc as bench_mpc
from uge_mpc_ros.bench.runner import settings_differ
from uge_mpc_ros.params_file import load_node_params
from uge_mpc_ros.ros.params import settings_from_values

ROOT = Path(__file__).resolve().parents[1]
VEHICLE_FILE = ROOT / "config" / "uge_mpc.yaml"


def write(tmp_path: Path, tree: dict, name: str = "p.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(tree))
    return path


# -- reading a params file the way rcl does -----------------------------------------------------
def test_sections_for_the_node_apply_in_file_order_and_others_are_skipped(tmp_path):
    path = write(tmp_path, {
        "/**": {"ros__parameters": {"safety_time": 0.2, "vehicle": {"max_accel": 2.0}}},
        "other_node": {"ros__parameters": {"safety_time": 4.0, "horizon": 10}},
        "uge_mpc_node": {"ros__parameters": {"safety_time": 0.4}},
    })
    values = load_node_params(path)
    assert values == {"safety_time": 0.4, "vehicle.max_accel": 2.0}  # nested keys dotted; the later section wins


def test_wildcard_and_namespaced_sections(tmp_path):
    assert load_node_params(write(tmp_path, {"/*": {"ros__parameters": {"horizon": 40}}})) == {"horizon": 40}
    # a node in a namespace of its own is not the root-namespace node
    with pytest.raises(ValueError, match="no section applies to /uge_mpc_node"):
        load_node_params(write(tmp_path, {"robot": {"uge_mpc_node": {"ros__parameters": {"horizon": 40}}}}))


@pytest.mark.parametrize("text, reason", [
    ("just: text\n", "no 'ros__parameters' section"),
    ("/**: {ros__parameters: [1, 2]}\n", "expected a mapping"),
    ("/**: {ros__parameters: {horizon: [\n", "not YAML"),
    ("other: {ros__parameters: {horizon: 40}}\n", "no section applies"),
])
def test_a_file_that_is_not_a_params_file_for_the_node_is_refused_with_the_reason(tmp_path, text, reason):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=reason) as exc:
        load_node_params(path)
    assert str(path) in str(exc.value)


def test_a_missing_file_is_refused():
    with pytest.raises(ValueError, match="cannot read it"):
        load_node_params("/nonexistent/uge_mpc.yaml")


# -- the trials run the node's settings ---------------------------------------------------------
def test_every_trial_runs_what_the_node_builds_from_the_vehicle_file():
    config = bench_mpc.from_params_file(str(VEHICLE_FILE), worlds=("mpc_4",), methods=("uge", "mppi"), runs=2)
    node = settings_from_values(load_node_params(VEHICLE_FILE))  # what the node builds (method uge)
    assert config.budget == node.controller.sample_budget == 512
    assert config.goal_distance == node.cost.goal_distance == "geodesic"
    specs = bench_mpc.specs(config)
    assert len(specs) == 4
    uge = next(s for s in specs if s["method"] == "uge" and s["run"] == 1)
    navigator, vehicle, sim = bench_mpc.trial_setup(uge)
    got = navigator.settings
    # the node's settings, but the trial's seed and the simulated LiDAR's mount
    assert got.controller == replace(node.controller, seed=uge["seed"])
    assert got.vehicle == node.vehicle == vehicle
    assert got.cost == node.cost and got.local_map == node.local_map
    assert got.navigator == replace(node.navigator, lidar_offset=sim.lidar.mount_x, lidar_y=sim.lidar.mount_y,
                                    lidar_yaw=sim.lidar.mount_yaw, lidar_upside_down=False)
    # the vehicle file's safety and recovery settings reach the simulated navigator
    assert got.navigator.safety_time == 0.3 and got.navigator.recovery_reverse
    assert got.controller.refine == "best_and_nominal"
    # another method: the file's navigator, vehicle and cost; its own controller defaults
    mppi, _, _ = bench_mpc.trial_setup(next(s for s in specs if s["method"] == "mppi"))
    assert mppi.settings.method == "mppi" and mppi.settings.navigator == got.navigator
    assert mppi.settings.controller.sample_budget == 512


def test_set_overrides_the_file_with_the_node_parameter_names(tmp_path):
    config = bench_mpc.from_params_file(str(VEHICLE_FILE), worlds=("mpc_4",), methods=("uge",), runs=1,
                                        overrides={"safety_time": 0.5, "uge.refine": "best",
                                                   "cost.goal_distance": "euclidean", "vehicle.max_accel": 2.0})
    assert config.goal_distance == "euclidean"
    navigator, vehicle, _ = bench_mpc.trial_setup(bench_mpc.specs(config)[0])
    assert navigator.settings.navigator.safety_time == 0.5
    assert navigator.settings.controller.refine == "best"
    assert vehicle.max_accel == 2.0 == navigator.settings.vehicle.max_accel


def test_the_simulated_lidar_mount_replaces_the_files_fallback_mount(tmp_path):
    tree = yaml.safe_load(VEHICLE_FILE.read_text())
    tree["/**"]["ros__parameters"]["lidar_offset"] = 0.6
    config = bench_mpc.from_params_file(str(write(tmp_path, tree)), worlds=("mpc_4",), methods=("uge",), runs=1)
    navigator, _, sim = bench_mpc.trial_setup(bench_mpc.specs(config)[0])
    assert navigator.settings.navigator.lidar_offset == sim.lidar.mount_x != 0.6


@pytest.mark.parametrize("name, value, reason", [
    ("model_dt", 0.1, "model_dt=0.1 s, but the simulator steps 0.05 s"),
    ("control_rate", 20.0, "control_rate=20 Hz"),
    ("safety_tme", 0.3, "unknown parameter"),
    ("safety_time", -1.0, "safety_time"),
    ("uge.num_particles", 60, "budget"),  # 60 particles x 8 iterations do not fit 512 rollouts
])
def test_a_file_the_simulator_cannot_run_is_refused_with_the_reason(tmp_path, name, value, reason):
    tree = yaml.safe_load(VEHICLE_FILE.read_text())
    params = tree["/**"]["ros__parameters"]
    head, dot, tail = name.partition(".")
    (params.setdefault(head, {}) if dot else params)[tail if dot else name] = value
    with pytest.raises(ValueError, match=reason):
        bench_mpc.from_params_file(str(write(tmp_path, tree)), worlds=("mpc_4",), methods=("uge",), runs=1)


def test_resume_with_another_params_file_is_refused(tmp_path):
    a = bench_mpc.from_params_file(str(VEHICLE_FILE), worlds=("mpc_4",), methods=("uge",), runs=1)
    b = bench_mpc.from_params_file(str(VEHICLE_FILE), worlds=("mpc_4",), methods=("uge",), runs=1,
                                   overrides={"recovery_reverse": False})
    old = json.loads(json.dumps(a.meta()))
    assert settings_differ(old, a.meta(), ("params",)) == []
    differ = settings_differ(old, b.meta(), ("params",))
    assert any("recovery_reverse" in d for d in differ), differ


def test_cli_refuses_flags_the_file_sets_and_runs_the_file(tmp_path, capsys):
    out = tmp_path / "p"
    assert cli.main(["bench", "mpc", "--params", str(VEHICLE_FILE), "--budget", "512", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--budget with --params" in err and "--set sample_budget=V" in err
    assert cli.main(["bench", "mpc", "--params", str(VEHICLE_FILE), "--goal-distance", "euclidean",
                     "--out", str(out)]) == 2
    assert "--set cost.goal_distance=V" in capsys.readouterr().err
    assert not (out / "results.json").exists()
    code = cli.main(["bench", "mpc", "--params", str(VEHICLE_FILE), "--worlds", "mpc_1", "--methods", "uge",
                     "--runs", "1", "--time-limit", "1", "--jobs", "1", "--no-figures", "--out", str(out)])
    assert code == 0
    data = json.loads((out / "results.json").read_text())
    assert data["meta"]["params_file"] == str(VEHICLE_FILE) and data["meta"]["budget"] == 512
    assert data["meta"]["navigator"]["recovery_reverse"] is True
    assert data["meta"]["methods"]["uge"]["config"]["refine"] == "best_and_nominal"
    assert len(data["trials"]) == 1 and data["trials"][0]["sim_time_s"] <= 1.0


def test_without_params_the_flags_keep_their_defaults(tmp_path):
    out = tmp_path / "d"
    code = cli.main(["bench", "mpc", "--worlds", "mpc_1", "--methods", "mppi", "--runs", "1", "--time-limit", "0.5",
                     "--jobs", "1", "--no-figures", "--out", str(out)])
    assert code == 0
    meta = json.loads((out / "results.json").read_text())["meta"]
    assert (meta["budget"], meta["goal_distance"], meta["lambda_u"]) == (2048, "euclidean", 0.0)
    assert "params" not in meta
