"""``uge-mpc tune``: equal-budget tuning of any subset of methods with Optuna, then a held-out test.

Per method one Optuna study (``<study>/<method>``) with the SAME number of trials, over the
method's own knobs (``tune_space.py``). A trial is the closed-loop MPC of ``bench mpc`` (the same
``mpc.run_trial``: actuator, cost-to-go, seeds run k = seed + k) on every training world; its value
is the success rate, tie-broken by SPL: ``rate + mean SPL / (n + 1)`` (the SPL term is below one
success's step 1/n, so a higher rate always wins). The default setting is trial 0 of each study.

Reproducible and resumable: the TPE sampler is re-seeded before each trial from (seed, method,
number of completed trials), so a study continued from its SQLite storage proposes exactly what
an uninterrupted one would; a trial left running by a killed process is marked failed and asked
again. The study's user attrs hold the fingerprint of the search space and the objective's
settings; a study written by another space or objective is refused.

Then the best setting of each method (ties: the earliest trial, so the default wins a tie) and
the default are run on the disjoint test worlds (``runner.run_trials``: resumable, any backend),
with Wilson intervals and an exact McNemar test on the pairs of (world, seed).
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import yaml

from ..controllers import METHODS
from ..stats import mcnemar, paired_counts, success_cell, wilson
from . import backends, mpc, tune_space
from .runner import RESULTS_FILE, load_results, progress_bar, settings_differ, world_entries

STORAGE_FILE = "study.db"
STARTUP_TRIALS = 4  # random trials (the default first) before TPE models the history; fixed, so --trials N+k extends N
KEPT = ("method", "world", "seed", "success", "reason", "spl", "sim_time_s", "path_length", "loops")


class TuneError(ValueError):
    """Bad input for ``uge-mpc tune`` (one line; the CLI exits 2)."""


@dataclass(frozen=True)
class TuneConfig:
    methods: tuple[str, ...]
    train_worlds: tuple[str, ...]
    test_worlds: tuple[str, ...]
    trials: int = 12
    runs_per_world: int = 1
    test_runs: int | None = None  # runs per test world (None: runs_per_world)
    budget: int = 512
    seed: int = 0
    time_limit: float = 60.0
    actuator: str = "truck"  # the vehicle setting: truck actuator + geodesic cost-to-go
    goal_distance: str = "geodesic"
    study: str = "tune"
    extra: dict = field(default_factory=dict)  # --set KEY=VALUE fixed for every trial (not tuned)

    def __post_init__(self) -> None:
        if not isinstance(self.trials, int) or self.trials < 1:
            raise TuneError(f"--trials must be >= 1 (got {self.trials}): every method gets that many Optuna trials")
        if self.runs_per_world < 1 or (self.test_runs is not None and self.test_runs < 1):
            raise TuneError("--runs-per-world and --test-runs must be >= 1")
        if not self.methods or any(m not in METHODS for m in self.methods):
            raise TuneError(f"--methods {','.join(self.methods)}: choose from {','.join(METHODS)}")
        if len(set(self.methods)) != len(self.methods):
            raise TuneError(f"--methods {','.join(self.methods)}: a method is named twice")
        if not self.study or "/" in self.study:
            raise TuneError(f"--study {self.study!r}: a non-empty name without '/'")
        for m in self.methods:  # budget, actuator, cost, time limit and --set, as bench mpc checks them
            mpc.MpcBenchConfig(worlds=self.train_worlds, methods=(m,), budget=self.budget,
                               time_limit=self.time_limit, actuator=self.actuator,
                               goal_distance=self.goal_distance, overrides=self.extra)
            tune_space.space(m, self.budget)

    def bench(self, method: str, worlds: tuple[str, ...], runs: int, overrides: dict) -> mpc.MpcBenchConfig:
        return mpc.MpcBenchConfig(worlds=worlds, methods=(method,), runs=runs, budget=self.budget,
                                  time_limit=self.time_limit, seed=self.seed,
                                  overrides={**self.extra, **overrides}, actuator=self.actuator,
                                  goal_distance=self.goal_distance)

    def objective_attrs(self, method: str) -> dict:
        """What a trial's value depends on besides the parameters (a resumed study must match)."""
        return {"method": method, "budget": self.budget, "train_worlds": world_digests(self.train_worlds),
                "runs_per_world": self.runs_per_world, "seed": self.seed, "time_limit": self.time_limit,
                "actuator": self.actuator, "goal_distance": self.goal_distance, "extra": self.extra}


def world_digests(worlds: Sequence[str]) -> list[list[str]]:
    """[name, sha256 of the file] of each world, sorted: the identity of a world set."""
    from ..world import World

    out = []
    for path, _set in world_entries(worlds):
        out.append([World.load(path).name, hashlib.sha256(path.read_bytes()).hexdigest()[:16]])
    return sorted(out)


def world_layout(path: Path) -> tuple[str, str]:
    """(name, sha256 of the parsed file without its name) of a world file: the digest is the same
    for a copy that was renamed (its ``name`` changed), re-commented or re-indented, which a file
    digest tells apart."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    layout = {k: v for k, v in data.items() if k != "name"}
    return str(data["name"]), hashlib.sha256(json.dumps(layout, sort_keys=True, default=str).encode()).hexdigest()[:16]


def check_disjoint(train: Sequence[str], test: Sequence[str]) -> None:
    """Train and test share no world: not the same file, name nor layout (a training world
    copied under another name is the same world)."""
    a, b = world_digests(train), world_digests(test)  # also: each file is a valid world
    names = sorted({n for n, _ in a} & {n for n, _ in b})
    trained = {digest: name for name, digest in (world_layout(p) for p, _set in world_entries(train))}
    tested = [world_layout(p) for p, _set in world_entries(test)]
    same = sorted({name if name == trained[d] else f"{name} (= {trained[d]})"
                   for name, d in tested if d in trained and name not in names})
    if names or same:
        listed = names + same
        shared = ", ".join(listed[:5]) + (" ..." if len(listed) > 5 else "")
        raise TuneError(f"--train-worlds and --test-worlds overlap ({len(listed)} world(s): "
                        f"{shared}); the test set must be disjoint from the worlds tuned on")


def objective_value(records: Sequence[dict]) -> float:
    """Success rate, tie-broken by mean SPL (a failure counts 0): rate + SPL / (n + 1)."""
    n = len(records)
    rate = sum(bool(r["success"]) for r in records) / n
    spl = sum(r.get("spl") or 0.0 for r in records) / n
    return rate + spl / (n + 1)


def sampler_seed(seed: int, method: str, completed: int) -> int:
    return int(hashlib.sha256(f"{seed}/{method}/{completed}".encode()).hexdigest()[:8], 16)


def _optuna():
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def study_name(config: TuneConfig, method: str) -> str:
    return f"{config.study}/{method}"


def check_storage(config: TuneConfig, storage: str, out_dir: Path) -> None:
    """Refuse (before anything is written) a storage whose study was written by another search
    space or objective; a SQLite file that does not exist yet is fine (its folder must, or be --out)."""
    if storage.startswith("sqlite:///"):
        path = Path(storage.removeprefix("sqlite:///"))
        if not path.exists():
            if not path.parent.is_dir() and path.parent.resolve() != out_dir.resolve():
                raise TuneError(f"--storage {storage}: folder {path.parent} does not exist")
            return
    optuna = _optuna()
    try:
        summaries = {s.study_name: s for s in optuna.get_all_study_summaries(storage, include_best_trial=False)}
    except Exception as exc:  # sqlalchemy / optuna raise many types; the user wants one line
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise TuneError(f"--storage {storage}: cannot open the Optuna storage ({first})") from None
    for m in config.methods:
        s = summaries.get(study_name(config, m))
        if s is None:
            continue
        attrs = s.user_attrs
        want = tune_space.fingerprint(m, config.budget)
        if attrs.get("space") != want:
            raise TuneError(f"--storage {storage}: study {study_name(config, m)!r} was written by another search "
                            f"space (fingerprint {attrs.get('space')}, this run {want}); use another --study "
                            "or --storage")
        objective = json.loads(json.dumps(config.objective_attrs(m)))
        if attrs.get("objective") != objective:
            differ = [k for k in objective if (attrs.get("objective") or {}).get(k) != objective[k]]
            raise TuneError(f"--storage {storage}: study {study_name(config, m)!r} was run with other objective "
                            f"settings ({', '.join(differ) or 'all'} differ); use another --study or the same settings")


def evaluate(specs: list[dict], jobs: int = 1) -> list[dict]:
    """``mpc.run_trial`` of every spec: on the current backend (Ray tasks) or ``jobs`` processes."""
    results: list[dict] = []
    remote = backends.current()
    if remote is not None:
        remote.run(specs, mpc.run_trial, results.append)
    elif jobs == 1 or len(specs) <= 1:
        results = [mpc.run_trial(s) for s in specs]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        from .runner import _init_worker

        context = multiprocessing.get_context("fork" if sys.platform == "linux" else "spawn")
        with ProcessPoolExecutor(max_workers=jobs, mp_context=context, initializer=_init_worker) as pool:
            results = list(pool.map(mpc.run_trial, specs))
    return sorted(results, key=lambda r: (r["world"], r["seed"]))


def open_study(config: TuneConfig, method: str, storage: str):
    """The method's study (created with its fingerprints, or loaded); stale RUNNING trials -> FAIL."""
    optuna = _optuna()
    study = optuna.create_study(storage=storage, study_name=study_name(config, method), direction="maximize",
                                load_if_exists=True)
    if "space" not in study.user_attrs:
        study.set_user_attr("space", tune_space.fingerprint(method, config.budget))
        study.set_user_attr("objective", json.loads(json.dumps(config.objective_attrs(method))))
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        study.tell(t.number, state=optuna.trial.TrialState.FAIL)  # left by a killed run: asked again
    return study


def completed(study) -> list:
    import optuna

    return sorted(study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)),
                  key=lambda t: t.number)


def run_study(config: TuneConfig, method: str, storage: str, jobs: int = 1,
              on_trial: Callable[[dict], None] | None = None) -> object:
    """Complete the method's study up to ``config.trials`` trials; return the study."""
    optuna = _optuna()
    study = open_study(config, method, storage)
    knobs = tune_space.space(method, config.budget)
    done = completed(study)
    if not done and not study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.WAITING,)):
        study.enqueue_trial(tune_space.default_params(method, config.budget), user_attrs={"default": True})
    while len(done) < config.trials:
        study.sampler = optuna.samplers.TPESampler(seed=sampler_seed(config.seed, method, len(done)),
                                                   n_startup_trials=STARTUP_TRIALS)
        trial = study.ask()
        params = {k.name: k.suggest(trial) for k in knobs}
        overrides = tune_space.to_overrides(method, params)
        try:
            specs = mpc.specs(config.bench(method, config.train_worlds, config.runs_per_world, overrides))
            records = evaluate(specs, jobs)
        except BaseException:
            study.tell(trial, state=optuna.trial.TrialState.FAIL)
            raise
        value = objective_value(records)
        trial.set_user_attr("runs", [{k: r.get(k) for k in KEPT} for r in records])
        trial.set_user_attr("overrides", overrides)
        study.tell(trial, value)
        done = completed(study)
        if on_trial:
            on_trial({"method": method, "number": trial.number, "value": value,
                      "successes": sum(r["success"] for r in records), "runs": len(records)})
    return study


def best_trial(study, trials: int):
    """The best of the first ``trials`` completed trials; ties go to the earlier (the default)."""
    done = completed(study)[:trials]
    return max(done, key=lambda t: (t.value, -t.number))


def _test_run(config: TuneConfig, method: str, overrides: dict, out_dir: Path, jobs: int) -> list[dict]:
    from .runner import run_trials

    bench = config.bench(method, config.test_worlds, config.test_runs or config.runs_per_world, overrides)
    meta = {**bench.meta(), "tune_overrides": overrides}
    path = out_dir / RESULTS_FILE
    resume = path.exists() and not settings_differ(load_results(path).get("meta", {}), meta)
    data = run_trials(mpc.specs(bench), mpc.run_trial, out_dir, mpc.KEY_FIELDS, meta, jobs=jobs, resume=resume,
                      desc=f"test {method}")
    return data["trials"]


def _rate(records: Sequence[dict]) -> dict:
    k, n = sum(bool(r["success"]) for r in records), len(records)
    spl = [r.get("spl") or 0.0 for r in records]
    low, high = wilson(k, n)
    return {"successes": k, "runs": n, "rate": k / n if n else None, "wilson95": [low, high],
            "spl": sum(spl) / n if n else None}


def summarise(config: TuneConfig, method: str, study, test_best: list[dict], test_default: list[dict]) -> dict:
    best = best_trial(study, config.trials)
    done = completed(study)[: config.trials]
    default = next(t for t in done if t.user_attrs.get("default"))
    only_best, only_default, shared = paired_counts(_by_run(test_best), _by_run(test_default))
    return {
        "trials": len(done),
        "space": [k.__dict__ for k in tune_space.space(method, config.budget)],
        "space_fingerprint": tune_space.fingerprint(method, config.budget),
        "best": {"number": best.number, "params": best.params, "overrides": best.user_attrs["overrides"],
                 "train_value": best.value, "train": _rate(best.user_attrs["runs"]),
                 "is_default": best.number == default.number},
        "default": {"number": default.number, "params": default.params, "train_value": default.value,
                    "train": _rate(default.user_attrs["runs"])},
        "history": [{"number": t.number, "value": t.value, "params": t.params} for t in done],
        "test": {"best": _rate(test_best), "default": _rate(test_default),
                 "paired": {"shared": shared, "only_best": only_best, "only_default": only_default,
                            "mcnemar_p": mcnemar(only_best, only_default)}},
    }


def _by_run(records: Sequence[dict]) -> dict:
    """Success per (world, seed): what two sets of test runs are paired on."""
    return {(r["world"], r["seed"]): r["success"] for r in records}


def between_methods(tests: dict[str, dict[str, list[dict]]], reference: str = "uge") -> dict:
    """Each method against ``reference`` on the test set, paired on (world, seed): tuned against
    tuned (``best``) and default against default, as discordant counts and the exact McNemar p.
    Empty when ``reference`` was not tuned."""
    if reference not in tests:
        return {}
    out: dict = {}
    for other, runs in tests.items():
        if other == reference:
            continue
        out[other] = {}
        for which in ("best", "default"):
            only_ref, only_other, shared = paired_counts(_by_run(tests[reference][which]), _by_run(runs[which]))
            out[other][which] = {"shared": shared, "only_reference": only_ref, "only_other": only_other,
                                 "mcnemar_p": mcnemar(only_ref, only_other)}
    return out


def table(config: TuneConfig, summary: dict, between: dict | None = None, reference: str = "uge") -> str:
    from .tables import METHOD_NAMES

    lines = [
        "# Equal-budget tuning (uge-mpc tune)",
        "",
        f"{config.trials} Optuna trials per method (TPE, seed {config.seed}), budget {config.budget}, actuator "
        f"{config.actuator}, goal distance {config.goal_distance}, time limit {config.time_limit} s; training: "
        f"{len(world_digests(config.train_worlds))} worlds x {config.runs_per_world} runs; test: "
        f"{len(world_digests(config.test_worlds))} worlds x {config.test_runs or config.runs_per_world} runs. "
        "Cells: success rate [95 % Wilson] (successes/runs), SPL.",
        "",
        "| Method | best trial | train: default | train: best | test: default | test: best | "
        "paired (only best / only default, McNemar p) |",
        "|---|---|---|---|---|---|---|",
    ]
    cell = lambda r: f"{success_cell(r['successes'], r['runs'])}, SPL {r['spl']:.2f}"  # noqa: E731
    for m, s in summary.items():
        b, d, t = s["best"], s["default"], s["test"]
        p = t["paired"]
        which = f"{b['number']}" + (" (= default)" if b["is_default"] else "")
        lines.append(f"| {METHOD_NAMES.get(m, m)} | {which} | {cell(d['train'])} | {cell(b['train'])} | "
                     f"{cell(t['default'])} | {cell(t['best'])} | {p['only_best']} / {p['only_default']}, "
                     f"p = {p['mcnemar_p']:.3g} |")
    if between:
        ref = METHOD_NAMES.get(reference, reference)
        lines += ["", f"{ref} against each method on the test set, paired on (world, seed): only {ref} / only the "
                  "other, exact McNemar p.", "",
                  f"| {ref} vs | tuned vs tuned | default vs default |", "|---|---|---|"]
        for other, pair in between.items():
            cells = [f"{pair[w]['only_reference']} / {pair[w]['only_other']}, p = {pair[w]['mcnemar_p']:.3g}"
                     for w in ("best", "default")]
            lines.append(f"| {METHOD_NAMES.get(other, other)} | {cells[0]} | {cells[1]} |")
    lines += ["", "Best settings (Optuna parameters):", ""]
    for m, s in summary.items():
        lines.append(f"- {METHOD_NAMES.get(m, m)}: `{json.dumps(s['best']['params'])}`")
    return "\n".join(lines) + "\n"


def params_tree(method: str, config: TuneConfig, overrides: dict) -> dict:
    """The node's parameter file (``config/uge_mpc.yaml``'s ``/**: ros__parameters:`` layout) for
    the method with ``overrides``: controller fields common to every method at the top level,
    the method's own fields under ``<method>:``. The model step every trial ran with is written
    too, so the file keeps meaning what was tuned if the node's default step changes."""
    from ..sim.closed_loop import SimConfig
    from .settings import method_settings

    controller, progress = mpc.split_overrides({**config.extra, **overrides})  # refuses --set dt
    settings = method_settings(method, config.budget, overrides=controller)
    settings.pop("seed")
    top: dict = {"method": method, "model_dt": SimConfig().model_dt}
    own: dict = {}
    for key, value in settings.items():
        if key == "noise_std":
            top["noise_std_v"], top["noise_std_steer"] = float(value[0]), float(value[1])
        elif key in ("sample_budget", "horizon", "noise_space"):
            top[key] = value
        elif key == "temperature":
            top[key] = float(value)
        else:
            own[key] = [float(v) for v in value] if isinstance(value, (list, tuple)) else value
    if own:
        top[method] = own
    fixed = {k.removeprefix("progress."): getattr(progress, k.removeprefix("progress."))
             for k in config.extra if k.startswith("progress.")}
    if fixed:  # --set progress.<field>: the navigator's progress checker, as in the trials
        top["progress"] = fixed
    top["cost"] = {"goal_distance": config.goal_distance}
    top["vehicle"] = {"actuator_limits": config.actuator == "truck"}
    return {"/**": {"ros__parameters": top}}


def write_params(path: Path, tree: dict, header: str) -> Path:
    import yaml

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".yaml.tmp")
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    tmp.write_text(comment + yaml.safe_dump(tree, sort_keys=False, default_flow_style=None), encoding="utf-8")
    tmp.replace(path)
    return path


def main(config: TuneConfig, out_dir: Path, storage: str | None = None, jobs: int = 1,
         run_meta: dict | None = None, validate_params: Callable[[dict], None] | None = None) -> dict:
    """Tune every method, test the best settings, write results.json, table.md and params/."""
    out_dir = Path(out_dir)
    check_disjoint(config.train_worlds, config.test_worlds)
    storage = storage or f"sqlite:///{out_dir / STORAGE_FILE}"
    check_storage(config, storage, out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    studies = {}
    total = len(config.methods) * config.trials
    initial = 0
    for m in config.methods:  # the bar starts at what the storage already holds
        studies[m] = open_study(config, m, storage)
        initial += min(config.trials, len(completed(studies[m])))
    bar = progress_bar(total, "tune", initial)

    def tick(info: dict) -> None:
        bar.update(1)
        bar.set_postfix_str(f"{info['method']} #{info['number']} {info['successes']}/{info['runs']}", refresh=False)

    try:
        for m in config.methods:
            studies[m] = run_study(config, m, storage, jobs, on_trial=tick)
    finally:
        bar.close()
    summary = {}
    tests: dict[str, dict[str, list[dict]]] = {}
    for m in config.methods:
        study = studies[m]
        best = best_trial(study, config.trials)
        test_default = _test_run(config, m, {}, out_dir / "test" / f"{m}-default", jobs)
        if best.user_attrs.get("default"):
            test_best = test_default
        else:
            test_best = _test_run(config, m, best.user_attrs["overrides"], out_dir / "test" / f"{m}-best", jobs)
        summary[m] = summarise(config, m, study, test_best, test_default)
        tests[m] = {"best": test_best, "default": test_default}
    between = between_methods(tests)
    data = {"meta": {"benchmark": "tune", "storage": storage, "study": config.study, "methods": list(config.methods),
                     "trials": config.trials, "budget": config.budget, "seed": config.seed,
                     "runs_per_world": config.runs_per_world, "test_runs": config.test_runs or config.runs_per_world,
                     "time_limit": config.time_limit, "actuator": config.actuator,
                     "goal_distance": config.goal_distance, "extra": config.extra,
                     "train_worlds": world_digests(config.train_worlds),
                     "test_worlds": world_digests(config.test_worlds),
                     "finished": time.strftime("%Y-%m-%d %H:%M:%S"), **(run_meta or {})},
            "methods": summary, "against_uge": between}
    for m, s in summary.items():
        tree = params_tree(m, config, s["best"]["overrides"])
        if validate_params:
            validate_params(tree)
        header = (f"Best setting of {m} from `uge-mpc tune` (study {config.study!r}, trial {s['best']['number']}"
                  f"{', the default' if s['best']['is_default'] else ''}; {config.trials} trials, budget {config.budget}).\n"
                  f"Test: {success_cell(s['test']['best']['successes'], s['test']['best']['runs'])}; default "
                  f"{success_cell(s['test']['default']['successes'], s['test']['default']['runs'])} (docs/tuning.md).\n"
                  "Load with --params-file after config/uge_mpc.yaml (later files override).")
        s["params_file"] = str(write_params(out_dir / "params" / f"{m}.yaml", tree, header))
    tmp = out_dir / (RESULTS_FILE + ".tmp")
    tmp.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    tmp.replace(out_dir / RESULTS_FILE)
    (out_dir / "table.md").write_text(table(config, summary, between), encoding="utf-8")
    return data
