"""Small versions of ``uge-mpc bench to`` and ``bench mpc``: files, fields, resume, seeds, and
the hard case the paper is about (UGE-MPC reaches the goal behind the robot where MPPI cannot)."""

import json

import numpy as np
import pytest

from uge_mpc_ros import cli
from uge_mpc_ros.bench import mpc as bench_mpc
from uge_mpc_ros.bench import to as bench_to
from uge_mpc_ros.bench.settings import method_settings
from uge_mpc_ros.controllers import BudgetError
from uge_mpc_ros.sim import REASONS
from uge_mpc_ros.world import World, resolve_world_path

TO_FIELDS = {"method", "world", "goal", "seed", "success", "iterations", "wall_s", "reason", "path"}
MPC_FIELDS = {"method", "world", "seed", "success", "sim_time_s", "wall_s", "reason", "path"}


def results(out):
    return json.loads((out / "results.json").read_text())


@pytest.fixture(scope="module")
def to_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("to")
    code = cli.main(["bench", "to", "--worlds", "to_open", "--methods", "mppi,uge", "--trials", "2",
                     "--budget", "256", "--max-iters", "8", "--jobs", "1", "--out", str(out)])
    return code, out


def test_bench_to_writes_results_table_and_figures(to_run):
    code, out = to_run
    assert code == 0
    data = results(out)
    trials = data["trials"]
    assert len(trials) == 6 * 2 * 2  # goals x methods x trials
    for t in trials:
        assert TO_FIELDS <= set(t)
        assert t["world"] == "to_open" and t["method"] in ("mppi", "uge") and t["seed"] in (0, 1)
        assert 1 <= t["iterations"] <= 8 and t["wall_s"] >= 0
        # a success is a solution whose path (rounded to mm) enters the 0.25 m goal circle
        reach = float(np.hypot(*(np.array(t["path"]) - t["goal"]).T).min())
        assert (reach <= 0.25 + 2e-3) if t["success"] else (t["reason"] != "goal")
    assert any(t["success"] for t in trials) and not all(t["success"] for t in trials)
    assert {tuple(t["goal"]) for t in trials} == {(6, 0), (6, -4), (-6, -4), (-6, 0), (-6, 4), (6, 4)}
    assert data["meta"]["budget"] == 256
    assert data["meta"]["methods"]["uge"]["rollouts_per_step"] <= 256
    table = (out / "table.md").read_text()
    assert "UGE-MPC" in table and "MPPI" in table and "(0.00 / --)" in table  # paper: MPPI fails (-6, 0)
    for png in ("to_trajectories_to_open.png", "to_bars.png"):
        assert (out / png).stat().st_size > 10_000


def test_bench_to_resume_skips_done_trials(to_run, monkeypatch):
    _, out = to_run
    before = {json.dumps([t["method"], t["goal"], t["seed"]]): t["wall_s"] for t in results(out)["trials"]}
    ran = []
    real = bench_to.run_trial

    def counting(spec):
        ran.append(spec)
        return real(spec)

    monkeypatch.setattr(bench_to, "run_trial", counting)
    code = cli.main(["bench", "to", "--worlds", "to_open", "--methods", "mppi,uge", "--trials", "3",
                     "--budget", "256", "--max-iters", "8", "--jobs", "1", "--out", str(out), "--resume",
                     "--no-figures"])
    assert code == 0
    assert len(ran) == 12 and {s["seed"] for s in ran} == {2}  # only the new third trial of each pair
    after = results(out)["trials"]
    assert len(after) == 36
    kept = {json.dumps([t["method"], t["goal"], t["seed"]]): t["wall_s"] for t in after if t["seed"] < 2}
    assert kept == before  # done trials are kept as they were, not re-run


def test_resume_with_another_budget_is_refused(to_run, capsys):
    _, out = to_run
    code = cli.main(["bench", "to", "--worlds", "to_open", "--methods", "mppi", "--trials", "1",
                     "--budget", "512", "--max-iters", "8", "--jobs", "1", "--out", str(out), "--resume"])
    assert code == 2 and "budget" in capsys.readouterr().err


def test_same_seed_same_trial_and_parallel_jobs_agree(tmp_path):
    spec = bench_to.specs(bench_to.ToBenchConfig(worlds=("to_cluttered",), methods=("svmpc",), trials=1,
                                                 budget=128, max_iters=5))[3]
    a, b = bench_to.run_trial(spec), bench_to.run_trial(spec)
    assert a["path"] == b["path"] and a["iterations"] == b["iterations"]
    config = bench_to.ToBenchConfig(worlds=("to_open",), methods=("mppi",), trials=2, budget=64, max_iters=3)
    one = bench_to.main(config, tmp_path / "j1", jobs=1, figures=False)["trials"]
    two = bench_to.main(config, tmp_path / "j2", jobs=2, figures=False)["trials"]
    assert [t["path"] for t in one] == [t["path"] for t in two]


def test_goal_behind_the_robot_uge_solves_and_mppi_only_without_the_nominal_in_its_average():
    """to_open, goal (-6, 0) (a U-turn), budget 512, seed 0, 100 iterations: the paper's hard case.
    MPPI with the unperturbed mean among its samples stalls for all 100 iterations (the paper's
    MPPI 0.00); as its references run it (every sample perturbed, the default since issue 10) it
    solves it. This test used to pin MPPI's failure at the old default."""
    world_file = str(resolve_world_path("to_open").resolve())
    outcome = {}
    for name, method, overrides in (("mppi+nominal", "mppi", {"include_nominal": True}), ("mppi", "mppi", {}),
                                    ("uge", "uge", {})):
        spec = {"method": method, "world": "to_open", "world_file": world_file, "goal": [-6.0, 0.0],
                "goal_index": 3, "trial": 0, "seed": 0, "budget": 512, "max_iters": 100, "overrides": overrides}
        outcome[name] = bench_to.run_trial(spec)
    assert not outcome["mppi+nominal"]["success"] and outcome["mppi+nominal"]["iterations"] == 100
    for name in ("mppi", "uge"):
        assert outcome[name]["success"], name
        end = np.asarray(outcome[name]["path"])
        assert np.min(np.hypot(end[:, 0] + 6.0, end[:, 1])) <= 0.25


def test_bench_mpc_writes_results_table_and_figures(tmp_path):
    out = tmp_path / "mpc"
    code = cli.main(["bench", "mpc", "--worlds", "mpc_1", "--methods", "mppi,uge", "--runs", "1",
                     "--budget", "128", "--time-limit", "2", "--jobs", "1", "--out", str(out)])
    assert code == 0
    data = results(out)
    assert len(data["trials"]) == 2
    for t in data["trials"]:
        assert MPC_FIELDS <= set(t)
        assert t["reason"] in REASONS
        if t["success"]:  # the driven path (rounded to cm) ends inside the world's goal circle
            world = World.load(resolve_world_path("mpc_1"))
            end = np.array(t["path"][-1])
            assert min(np.hypot(*(world.goals - end).T)) <= world.goal_radius + 0.01
        else:
            assert t["reason"] != "goal"
        assert 0 < t["sim_time_s"] <= 2.0 and t["wall_s"] > 0
        assert np.allclose(t["path"][0], [2.0, 2.0])
    assert data["meta"]["time_limit"] == 2.0 and data["meta"]["control_period"] == 0.1
    assert "Table II" in (out / "table.md").read_text()
    for png in ("mpc_trajectories_mpc_1.png", "mpc_bars.png"):
        assert (out / png).stat().st_size > 10_000
    # run-major order: an interrupted run has every world and method at run 0 first
    specs = bench_mpc.specs(bench_mpc.MpcBenchConfig(worlds=("mpc_1", "mpc_2"), methods=("mppi", "uge"), runs=2))
    assert [s["run"] for s in specs[:4]] == [0, 0, 0, 0]


def test_bad_arguments_fail_cleanly(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["bench", "to", "--methods", "mppi,nope", "--out", str(tmp_path)])
    assert exc.value.code == 2 and "nope" in capsys.readouterr().err
    assert cli.main(["bench", "mpc", "--worlds", "no_such_world", "--out", str(tmp_path)]) == 2
    assert cli.main(["bench", "mpc", "--time-limit", "-1", "--out", str(tmp_path)]) == 2
    with pytest.raises(BudgetError):
        method_settings("uge", 8)


def test_a_method_setting_typo_is_refused_even_when_that_method_is_not_run(tmp_path, capsys):
    # before: "--set uge.num_particel=3" with --methods mppi ran every trial and ignored the typo
    with pytest.raises(ValueError, match="uge has no setting 'num_particel'"):
        method_settings("mppi", 512, overrides={"uge.num_particel": 3})
    assert "num_particles" not in method_settings("mppi", 512, overrides={"uge.num_particles": 3})
    code = cli.main(["bench", "to", "--methods", "mppi", "--set", "uge.num_particel=3", "--trials", "1",
                     "--goals", "0", "--worlds", "to_open", "--no-figures", "--out", str(tmp_path / "t")])
    assert code == 2 and "num_particel" in capsys.readouterr().err
    assert not (tmp_path / "t" / "results.json").exists()


def test_the_action_regulariser_flag_reaches_every_trial_and_the_resume_check(tmp_path):
    import json

    import pytest

    from uge_mpc_ros.bench import mpc

    config = mpc.MpcBenchConfig(worlds=("mpc_1",), methods=("mppi",), runs=1, lambda_u=10.0)
    assert config.meta()["lambda_u"] == 10.0 and all(s["lambda_u"] == 10.0 for s in mpc.specs(config))
    with pytest.raises(ValueError, match="lambda_u"):
        mpc.MpcBenchConfig(lambda_u=-1.0)
    (tmp_path / "results.json").write_text(json.dumps({"meta": config.meta() | {"lambda_u": 0.0}, "trials": []}))
    with pytest.raises(ValueError, match="lambda_u"):
        mpc.main(config, tmp_path, resume=True, figures=False)
