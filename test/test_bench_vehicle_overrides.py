"""``uge-mpc bench mpc --set vehicle.<field>=V``: another vehicle's geometry and limits reach the
planner's model, the plant, the start check and the SPL reference (the node's parameter names)."""

from __future__ import annotations

import pytest

from uge_mpc_ros import cli
from uge_mpc_ros.bench import mpc
from uge_mpc_ros.world import World, resolve_world_path


def _spec(**overrides) -> dict:
    config = mpc.MpcBenchConfig(worlds=("mpc_3",), methods=("mppi",), runs=1, budget=64, overrides=overrides)
    return mpc.specs(config)[0]


def test_a_vehicle_setting_reaches_the_planner_the_plant_and_the_meta():
    big = {"vehicle.wheelbase": 0.9, "vehicle.width": 0.8, "vehicle.max_steer_rate": 1.5}
    navigator, plant_vehicle, _ = mpc.trial_setup(_spec(**big))
    for vehicle in (navigator.settings.vehicle, plant_vehicle):
        assert (vehicle.wheelbase, vehicle.width, vehicle.max_steer_rate) == (0.9, 0.8, 1.5)
    assert navigator.controller.model.vehicle.wheelbase == 0.9  # the planner's bicycle, not only the config
    meta = mpc.MpcBenchConfig(worlds=("mpc_3",), methods=("mppi",), runs=1, budget=64, overrides=big).meta()
    assert meta["vehicle"]["wheelbase"] == 0.9
    # the controller settings do not see them (mppi has no 'vehicle.wheelbase')
    assert "vehicle.wheelbase" not in mpc.split_overrides(big)[0]
    # the ideal actuator keeps its own limits off under the same overrides
    assert mpc.actuator_setup("ideal", big)[0].actuator_limits is False
    assert mpc.actuator_setup("ideal", big)[0].wheelbase == 0.9


def test_the_spl_reference_is_the_given_vehicles():
    world_file = str(resolve_world_path("mpc_3"))
    truck = mpc._reference(world_file, 0, mpc.actuator_setup("truck")[0])
    wide = mpc._reference(world_file, 0, mpc.actuator_setup("truck", {"vehicle.width": 1.6, "vehicle.length": 2.0})[0])
    assert truck is not None and (wide is None or wide > truck + 0.05), (truck, wide)


@pytest.mark.parametrize("key, value, words", [
    ("vehicle.wheelbase", -0.5, "vehicle.wheelbase"),
    ("vehicle.wheelbse", 0.5, "unknown setting(s) vehicle.wheelbse"),
    ("vehicle.max_decel", float("nan"), "vehicle.max_decel"),
])
def test_a_bad_vehicle_setting_is_refused_before_any_trial(tmp_path, capsys, key, value, words):
    code = cli.main(["bench", "mpc", "--worlds", "mpc_3", "--methods", "mppi", "--runs", "1", "--budget", "64",
                     "--out", str(tmp_path / "out"), "--set", f"{key}={value}"])
    err = capsys.readouterr().err
    assert code == 2 and words in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()


def test_a_vehicle_too_big_for_the_start_is_refused_naming_its_footprint(tmp_path):
    world = World.load(resolve_world_path("mpc_3"))
    with pytest.raises(Exception, match="6 x 6 m"):
        mpc.specs(mpc.MpcBenchConfig(worlds=("mpc_3",), methods=("mppi",), runs=1, budget=64,
                                     overrides={"vehicle.length": 6.0, "vehicle.width": 6.0}))
    assert world.start_problem(mpc.actuator_setup("truck")[0]) is None
