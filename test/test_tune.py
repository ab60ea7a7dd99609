"""``uge-mpc tune``: the search space, seeding, resuming, equal trial counts, the params file the
node loads, bad input, and a run on a local Ray.

Most tests replace ``mpc.run_trial`` (the closed-loop simulation) by a fast deterministic function of
the trial's settings, so the tuner's own logic runs in a second; one test and the Ray test run the
real closed loop on a tiny world with a short time limit.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from uge_mpc_ros import cli
from uge_mpc_ros.bench import backends, mpc, tune, tune_space
from uge_mpc_ros.bench.settings import method_settings
from uge_mpc_ros.commands.tune import flatten, validate_params
from uge_mpc_ros.controllers import METHODS, make_config
from uge_mpc_ros.ros.params import settings_from_values

HAVE_RAY = importlib.util.find_spec("ray") is not None
WORLD = """name: {name}
bounds: [0.0, 0.0, 8.0, 8.0]
start: [1.0, 1.0, 1.5707963]
goals: [[{gx}, 4.0]]
goal_radius: 0.25
obstacles:
  circles: [[4.0, 2.0, 0.4]]
  polygons: []
"""


@pytest.fixture
def worlds(tmp_path) -> dict:
    """Two training worlds and one test world, tiny (the goal 3 m ahead)."""
    folder = tmp_path / "worlds"
    folder.mkdir()
    paths = {}
    for name, gx in (("tiny_a", 1.0), ("tiny_b", 1.5), ("tiny_t", 2.0)):
        paths[name] = folder / f"{name}.yaml"
        paths[name].write_text(WORLD.format(name=name, gx=gx))
    return {"train": (str(paths["tiny_a"]), str(paths["tiny_b"])), "test": (str(paths["tiny_t"]),)}


def fake_trial(spec: dict) -> dict:
    """A deterministic stand-in for the closed loop: arrives when the temperature is below a
    threshold that depends on the world and seed; SPL peaks at temperature 0.01 and horizon 80."""
    o = {**method_settings(spec["method"], spec["budget"]), **spec["overrides"]}
    t, h = float(o.get("temperature", 1e-3)), int(o.get("horizon", 80))
    threshold = 0.02 * (1 + (spec["world"] == "tiny_b") + spec["seed"])
    success = t < threshold
    spl = 1.0 / (1.0 + abs(math.log10(t / 0.01)) + abs(h - 80) / 100) if success else 0.0
    return {"method": spec["method"], "world": spec["world"], "world_file": spec["world_file"], "run": spec["run"],
            "seed": spec["seed"], "budget": spec["budget"], "success": success,
            "reason": "goal" if success else "time_limit", "spl": round(spl, 6), "sim_time_s": 1.0,
            "path_length": 1.0, "loops": 0, "compute_mean_s": 0.0, "compute_max_s": 0.0}


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(mpc, "run_trial", fake_trial)


def config(worlds, **kw) -> tune.TuneConfig:
    base = dict(methods=("mppi",), train_worlds=worlds["train"], test_worlds=worlds["test"], trials=4,
                budget=64, time_limit=3.0, seed=0)
    return tune.TuneConfig(**{**base, **kw})


def history(data: dict, method: str) -> list:
    return [(h["number"], h["params"], h["value"]) for h in data["methods"][method]["history"]]


# -- the search space --------------------------------------------------------------------------------

@pytest.mark.parametrize("budget", [64, 512, 2048])
def test_every_uge_split_spends_the_budget_and_fits_it(budget):
    splits = tune_space.uge_splits(budget)
    assert len(splits) >= 6 and len(set(splits)) == len(splits)
    for label in splits:
        overrides = tune_space.to_overrides("uge", {"split": label})
        cfg = make_config("uge", **method_settings("uge", budget, overrides=overrides))
        used, _ = cfg.rollouts_per_step()
        assert cfg.candidates >= 1 and used <= budget, label
        # the candidates fill what is left: one more candidate per particle would exceed the budget
        assert used + cfg.separation_iterations * (cfg.num_particles - 1) > budget, label


@pytest.mark.parametrize("method", METHODS)
def test_the_default_is_a_point_of_each_space_and_maps_back_to_the_default(method):
    for budget in (64, 512):
        params = tune_space.default_params(method, budget)
        assert tune_space.contains(method, budget, params)
        tuned = make_config(method, **method_settings(method, budget, overrides=tune_space.to_overrides(method, params)))
        assert tuned == make_config(method, **method_settings(method, budget))


def test_fingerprint_names_the_space():
    a = tune_space.fingerprint("uge", 512)
    assert a == tune_space.fingerprint("uge", 512)
    assert a != tune_space.fingerprint("uge", 256)  # other splits
    assert tune_space.fingerprint("mppi", 512) != tune_space.fingerprint("log_mppi", 512)


def test_objective_is_the_rate_then_spl():
    two = [{"success": True, "spl": 0.1}, {"success": True, "spl": 0.1}, {"success": False, "spl": 0.0}]
    one = [{"success": True, "spl": 1.0}, {"success": False, "spl": 0.0}, {"success": False, "spl": 0.0}]
    assert tune.objective_value(two) > tune.objective_value(one)  # a higher rate wins, whatever the SPL
    better = [{"success": True, "spl": 0.9}, *two[1:]]
    assert tune.objective_value(better) > tune.objective_value(two)  # same rate: the SPL decides
    assert tune.objective_value([{"success": False, "spl": None}]) == 0.0


# -- seeding, resuming, equal trial counts ---------------------------------------------------------------

def test_same_seed_same_trials_and_best_another_seed_differs(fake, worlds, tmp_path):
    a = tune.main(config(worlds, trials=6), tmp_path / "a")
    b = tune.main(config(worlds, trials=6), tmp_path / "b")
    c = tune.main(config(worlds, trials=6, seed=5), tmp_path / "c")
    assert history(a, "mppi") == history(b, "mppi")
    assert a["methods"]["mppi"]["best"] == b["methods"]["mppi"]["best"]
    values = [v for _n, _p, v in history(a, "mppi")]
    assert len(set(values)) > 2  # the fake objective separates the settings: the best is a real choice
    assert [p for _n, p, _v in history(a, "mppi")][1:] != [p for _n, p, _v in history(c, "mppi")][1:]
    assert history(a, "mppi")[0][1] == tune_space.default_params("mppi", 64)  # trial 0 is the default
    best = max(history(a, "mppi"), key=lambda h: (h[2], -h[0]))
    assert a["methods"]["mppi"]["best"]["number"] == best[0]


def test_resume_continues_the_study_as_an_uninterrupted_run(fake, worlds, tmp_path):
    straight = tune.main(config(worlds, trials=5), tmp_path / "straight")
    out = tmp_path / "resumed"
    first = tune.main(config(worlds, trials=2), out)
    assert len(history(first, "mppi")) == 2
    again = tune.main(config(worlds, trials=2), out)  # nothing more to do: no new trial
    assert history(again, "mppi") == history(first, "mppi")
    resumed = tune.main(config(worlds, trials=5), out)
    numbers = [n for n, _p, _v in history(resumed, "mppi")]
    assert numbers == sorted(set(numbers)) and len(numbers) == 5  # grows, no duplicates
    assert history(resumed, "mppi")[:2] == history(first, "mppi")
    assert [(p, v) for _n, p, v in history(resumed, "mppi")] == [(p, v) for _n, p, v in history(straight, "mppi")]


def test_a_trial_left_running_by_a_killed_run_is_asked_again(fake, worlds, tmp_path):
    import optuna

    straight = tune.main(config(worlds, trials=3), tmp_path / "straight")
    out = tmp_path / "killed"
    tune.main(config(worlds, trials=1), out)
    storage = f"sqlite:///{out / tune.STORAGE_FILE}"
    study = optuna.load_study(study_name="tune/mppi", storage=storage)
    study.ask()  # a trial the killed process never told
    resumed = tune.main(config(worlds, trials=3), out)
    states = [t.state for t in optuna.load_study(study_name="tune/mppi", storage=storage).trials]
    assert states.count(optuna.trial.TrialState.FAIL) == 1 and states.count(optuna.trial.TrialState.COMPLETE) == 3
    assert [(p, v) for _n, p, v in history(resumed, "mppi")] == [(p, v) for _n, p, v in history(straight, "mppi")]


def test_the_default_is_evaluated_even_when_its_trial_was_killed(fake, worlds, tmp_path):
    cfg = config(worlds, trials=2)
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    study = tune.open_study(cfg, "mppi", storage)
    study.enqueue_trial(tune_space.default_params("mppi", 64), user_attrs={"default": True})
    study.ask()  # the default trial, killed before it was told
    data = tune.main(cfg, tmp_path / "out", storage=storage)
    s = data["methods"]["mppi"]
    assert s["default"]["number"] == 1 and s["history"][0]["number"] == 1
    assert s["default"]["params"] == tune_space.default_params("mppi", 64)


def test_every_method_gets_the_same_number_of_trials(fake, worlds, tmp_path):
    data = tune.main(config(worlds, methods=("uge", "mppi", "svmpc"), trials=3), tmp_path / "out")
    counts = {m: len(s["history"]) for m, s in data["methods"].items()}
    assert counts == {"uge": 3, "mppi": 3, "svmpc": 3}
    for m, s in data["methods"].items():  # each over its own knobs
        assert set(s["history"][1]["params"]) == {k.name for k in tune_space.space(m, 64)}
        assert s["test"]["best"]["runs"] == s["test"]["default"]["runs"] == 1
    table = (tmp_path / "out" / "table.md").read_text()
    assert "UGE-MPC" in table and "SV-MPC" in table


def test_test_set_compares_best_and_default_on_the_same_runs(fake, worlds, tmp_path):
    data = tune.main(config(worlds, trials=6, test_runs=3), tmp_path / "out")
    s = data["methods"]["mppi"]
    assert not s["best"]["is_default"]  # the fake prefers temperature ~0.01 over the default 1e-3
    # run k of the test world: the fake arrives iff temperature < 0.02 (1 + k)
    t = s["best"]["params"]["temperature"]
    assert s["test"]["best"]["successes"] == sum(t < 0.02 * (1 + k) for k in range(3))
    assert s["test"]["default"]["successes"] == 3
    assert s["test"]["paired"]["shared"] == 3
    low, high = s["test"]["default"]["wilson95"]
    assert 0 < low < high == 1.0
    stored = json.loads((tmp_path / "out" / "results.json").read_text())
    assert stored["methods"]["mppi"]["best"]["params"] == s["best"]["params"]


# -- the params file -------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_params_file_round_trips_through_the_node_loader(method, worlds, tmp_path):
    """A non-default point of each space, written and read back by the node's loader."""
    import optuna

    cfg = config(worlds, methods=(method,), budget=512)
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=3))
    trial = study.ask()
    params = {k.name: k.suggest(trial) for k in tune_space.space(method, 512)}
    assert params != tune_space.default_params(method, 512)
    overrides = tune_space.to_overrides(method, params)
    path = tune.write_params(tmp_path / f"{method}.yaml", tune.params_tree(method, cfg, overrides), "test\nfile")
    tree = yaml.safe_load(path.read_text())
    assert list(tree) == ["/**"]
    validate_params(tree)
    settings = settings_from_values(flatten(tree["/**"]["ros__parameters"]))
    want = make_config(method, **method_settings(method, 512, overrides=overrides))
    assert settings.method == method and settings.controller == want
    assert settings.cost.goal_distance == "geodesic" and settings.vehicle.actuator_limits


def test_fixed_settings_go_into_the_params_file(worlds, tmp_path):
    cfg = config(worlds, methods=("uge",), extra={"progress.explore_gain": 2.0, "uge.persistent": True})
    tree = tune.params_tree("uge", cfg, tune_space.to_overrides("uge", {"split": "4/4/16", "temperature": 0.01}))
    validate_params(tree)
    s = settings_from_values(flatten(tree["/**"]["ros__parameters"]))
    assert s.navigator.progress.explore_gain == 2.0 and s.controller.persistent
    assert (s.controller.num_particles, s.controller.iterations, s.controller.mppi_samples) == (4, 4, 16)
    assert s.controller.temperature == 0.01 and s.controller.sample_budget == 64


# -- bad input: one line, exit 2, nothing written ----------------------------------------------------------

def args(worlds, out, *extra) -> list[str]:
    return ["tune", "--methods", "mppi", "--trials", "1", "--train-worlds", *worlds["train"],
            "--test-worlds", *worlds["test"], "--budget", "64", "--time-limit", "2", "--jobs", "1",
            "--threads", "1", "--out", str(out), *extra]


def one_error_line(capsys, *needles: str) -> str:
    err = [line for line in capsys.readouterr().err.strip().splitlines() if line.strip()]
    assert len(err) == 1, err
    for needle in needles:
        assert needle in err[0], err[0]
    return err[0]


def test_zero_trials_is_refused(worlds, tmp_path, capsys):
    out = tmp_path / "out"
    a = args(worlds, out)
    a[a.index("--trials") + 1] = "0"
    assert cli.main(a) == 2
    one_error_line(capsys, "--trials must be >= 1")
    assert not out.exists()


@pytest.mark.parametrize("how", ["same file", "copy under another name", "same name", "renamed copy"])
def test_overlapping_train_and_test_worlds_are_refused(worlds, tmp_path, capsys, how):
    out = tmp_path / "out"
    train = Path(worlds["train"][0])
    if how == "same file":
        test = train
    elif how == "copy under another name":  # the same content: the same world, whatever its path
        test = tmp_path / "copy.yaml"
        test.write_text(train.read_text())
    elif how == "same name":  # another world that takes a training world's name (trials are keyed by name)
        test = tmp_path / "named.yaml"
        test.write_text(Path(worlds["test"][0]).read_text().replace("tiny_t", "tiny_a"))
    else:  # the training world with its name changed and a comment added: the same layout
        test = tmp_path / "renamed.yaml"
        test.write_text("# a copy\n" + train.read_text().replace("name: tiny_a", "name: tiny_c"))
        assert "tiny_c" in test.read_text()
    a = args({**worlds, "test": (str(test),)}, out)
    assert cli.main(a) == 2
    one_error_line(capsys, "--train-worlds and --test-worlds overlap", "tiny_a")
    assert not out.exists()


def test_a_folder_of_test_worlds_overlapping_training_is_refused(worlds, tmp_path, capsys):
    folder = Path(worlds["train"][0]).parent  # holds the training worlds and the test world
    assert cli.main(args({**worlds, "test": (str(folder),)}, tmp_path / "out")) == 2
    one_error_line(capsys, "overlap (2 world(s)")


def test_a_study_written_by_another_space_is_refused(fake, worlds, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    tune.main(config(worlds, trials=1), out)
    db = out / tune.STORAGE_FILE
    before = db.read_bytes(), sorted(p.name for p in out.rglob("*"))
    other = tune_space.space
    monkeypatch.setattr(tune_space, "space", lambda m, b: other(m, b)[:-1])  # the horizon knob dropped
    a = args(worlds, out)
    a[a.index("--time-limit") + 1] = "3"
    capsys.readouterr()
    assert cli.main(a) == 2
    one_error_line(capsys, "study 'tune/mppi' was written by another search space", "use another --study")
    assert (db.read_bytes(), sorted(p.name for p in out.rglob("*"))) == before


def test_a_study_run_with_other_objective_settings_is_refused(fake, worlds, tmp_path, capsys):
    out = tmp_path / "out"
    tune.main(config(worlds, trials=1), out)
    before = (out / tune.STORAGE_FILE).read_bytes()
    a = args(worlds, out, "--runs-per-world", "2")
    a[a.index("--time-limit") + 1] = "3"
    capsys.readouterr()
    assert cli.main(a) == 2
    one_error_line(capsys, "other objective settings (runs_per_world differ)")
    assert (out / tune.STORAGE_FILE).read_bytes() == before
    # another --study in the same storage is a new study: accepted
    assert cli.main([*a, "--study", "other"]) == 0


def test_a_storage_that_cannot_be_opened_is_refused(worlds, tmp_path, capsys):
    bad = tmp_path / "not_a_db.db"
    bad.write_text("this is not sqlite")
    out = tmp_path / "out"
    assert cli.main(args(worlds, out, "--storage", f"sqlite:///{bad}")) == 2
    one_error_line(capsys, "cannot open the Optuna storage")
    assert not out.exists() and bad.read_text() == "this is not sqlite"


def test_an_unreachable_ray_address_is_refused(worlds, tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(args(worlds, out, "--backend", "ray", "--address", "127.0.0.1:1")) == 2
    one_error_line(capsys, "ray is not installed" if not HAVE_RAY else "no Ray cluster reachable there")
    assert not out.exists()


# -- the real closed loop, locally and on Ray --------------------------------------------------------------

def run_cli(*a: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "RAY_DEDUP_LOGS": "0"}
    return subprocess.run([sys.executable, "-m", "uge_mpc_ros.cli", *a], capture_output=True, text=True,
                          timeout=900, env=env)


def real_args(worlds, out) -> list[str]:
    a = args(worlds, out)
    a[a.index("--trials") + 1] = "2"
    a[a.index("--budget") + 1] = "32"
    return a


def test_real_closed_loop_tuning_writes_a_loadable_params_file(worlds, tmp_path):
    out = tmp_path / "local"
    assert cli.main(real_args(worlds, out)) == 0
    data = json.loads((out / "results.json").read_text())
    s = data["methods"]["mppi"]
    assert len(s["history"]) == 2 and s["test"]["default"]["runs"] == 1
    runs = s["best"]["train"]["runs"]
    assert runs == 2 and {w for w, _d in data["meta"]["train_worlds"]} == {"tiny_a", "tiny_b"}
    tree = yaml.safe_load((out / "params" / "mppi.yaml").read_text())
    validate_params(tree)
    assert tree["/**"]["ros__parameters"]["sample_budget"] == 32


@pytest.mark.skipif(not HAVE_RAY, reason="ray not installed")
def test_tuning_on_a_local_ray_gives_the_local_trials(worlds, tmp_path):
    local, ray = tmp_path / "local", tmp_path / "ray"
    assert cli.main(real_args(worlds, local)) == 0
    run = run_cli(*real_args(worlds, ray), "--backend", "ray", "--jobs", "2")
    if run.returncode == 2 and backends.LOCAL_RAY_FAILED in run.stderr:
        pytest.skip(run.stderr.strip().splitlines()[-1])
    assert run.returncode == 0, run.stderr[-3000:]
    a = json.loads((local / "results.json").read_text())["methods"]["mppi"]
    b = json.loads((ray / "results.json").read_text())["methods"]["mppi"]
    assert a["history"] == b["history"] and a["test"] == b["test"]
    assert json.loads((ray / "results.json").read_text())["meta"]["backend"] == "ray"


# -- the methods against each other on the test set ---------------------------------------------------

def _runs(successes: dict) -> list[dict]:
    return [{"world": w, "seed": s, "success": ok} for (w, s), ok in successes.items()]


def test_methods_are_compared_with_uge_on_the_shared_test_runs():
    uge = _runs({("a", 0): True, ("a", 1): True, ("a", 2): True, ("a", 3): False, ("b", 0): True})
    mppi = _runs({("a", 0): True, ("a", 1): False, ("a", 2): False, ("a", 3): True, ("c", 0): True})
    svmpc = _runs({("a", 0): False, ("a", 1): False, ("a", 2): False, ("a", 3): False, ("b", 0): False})
    tests = {"uge": {"best": uge, "default": uge}, "mppi": {"best": mppi, "default": uge},
             "svmpc": {"best": svmpc, "default": svmpc}}
    between = tune.between_methods(tests)
    assert set(between) == {"mppi", "svmpc"}
    # (b, 0) and (c, 0) are not shared with MPPI; of (a, 0..3): only UGE on 1 and 2, only MPPI on 3
    assert between["mppi"]["best"] == {"shared": 4, "only_reference": 2, "only_other": 1, "mcnemar_p": 1.0}
    assert between["mppi"]["default"]["only_reference"] == between["mppi"]["default"]["only_other"] == 0
    # SV-MPC fails all five shared runs UGE arrives in four of: exact two-sided p = 2 * 0.5^4
    assert between["svmpc"]["best"]["only_reference"] == 4 and between["svmpc"]["best"]["only_other"] == 0
    assert between["svmpc"]["best"]["mcnemar_p"] == pytest.approx(0.125)
    assert tune.between_methods({"mppi": tests["mppi"]}) == {}


def test_the_table_and_results_compare_the_tuned_methods_with_uge(fake, worlds, tmp_path):
    data = tune.main(config(worlds, methods=("uge", "mppi"), trials=2, test_runs=2), tmp_path / "out")
    pair = data["against_uge"]["mppi"]
    assert pair["best"]["shared"] == pair["default"]["shared"] == 2
    stored = json.loads((tmp_path / "out" / "results.json").read_text())
    assert stored["against_uge"] == json.loads(json.dumps(data["against_uge"]))
    table = (tmp_path / "out" / "table.md").read_text()
    row = next(line for line in table.splitlines() if line.startswith("| MPPI | ") and "tuned" not in line
               and line.count("|") == 4)
    assert row == (f"| MPPI | {pair['best']['only_reference']} / {pair['best']['only_other']}, p = "
                   f"{pair['best']['mcnemar_p']:.3g} | {pair['default']['only_reference']} / "
                   f"{pair['default']['only_other']}, p = {pair['default']['mcnemar_p']:.3g} |")
