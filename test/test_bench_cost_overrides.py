"""``uge-mpc bench mpc --set cost.<field>=V`` (without --params): a cost setting of every method,
with the node's parameter names; the two cost fields with their own flags are refused there."""

from __future__ import annotations

import pytest

from uge_mpc_ros import cli
from uge_mpc_ros.bench import mpc


def _spec(goal_distance: str = "geodesic", **overrides) -> dict:
    config = mpc.MpcBenchConfig(worlds=("mpc_3",), methods=("mppi", "uge"), runs=1, budget=64,
                                goal_distance=goal_distance, overrides=overrides)
    return mpc.specs(config)


def test_a_cost_setting_reaches_every_methods_controller_with_the_flags_kept():
    for spec in _spec(**{"cost.geodesic_clearance": 0.4, "cost.lambda_obs": 500.0}):
        navigator, _, _ = mpc.trial_setup(spec)
        cost = navigator.controller.cost_config
        assert (cost.geodesic_clearance, cost.lambda_obs, cost.goal_distance) == (0.4, 500.0, "geodesic")
    assert "cost.geodesic_clearance" not in mpc.split_overrides({"cost.geodesic_clearance": 0.4})[0]
    plain, _, _ = mpc.trial_setup(_spec()[0])
    assert plain.controller.cost_config.geodesic_clearance == 0.0


@pytest.mark.parametrize("key, value, words", [
    ("cost.geodesic_clearance", -1.0, "geodesic_clearance"),
    ("cost.lambda_obss", 1.0, "unknown setting(s) cost.lambda_obss"),
    ("cost.goal_distance", "geodesic", "use --goal-distance"),
    ("cost.lambda_u", 5.0, "use --lambda-u"),
])
def test_a_bad_cost_setting_is_refused_before_any_trial(tmp_path, capsys, key, value, words):
    code = cli.main(["bench", "mpc", "--worlds", "mpc_3", "--methods", "mppi", "--runs", "1", "--budget", "64",
                     "--out", str(tmp_path / "out"), "--set", f"{key}={value}"])
    err = capsys.readouterr().err
    assert code == 2 and words in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()
