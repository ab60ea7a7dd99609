"""Run benchmark trials in parallel processes, with progress, saving and resuming results.json.

Every finished trial is written to ``results.json`` at once (atomically), so a run that is
interrupted keeps what it did and ``--resume`` continues from there. A trial is identified by
its ``key`` fields (e.g. method, world, goal, seed); the run's ``meta`` (budget, limits,
settings: everything but the run bookkeeping of ``RUN_KEYS``) must match the file's when resuming,
so one table never mixes two configurations; a refusal names every setting that differs.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Callable, Iterable, Sequence

from . import backends

RESULTS_FILE = "results.json"


def world_entries(worlds: Iterable[str | Path], vehicle: "VehicleConfig | None" = None) -> list[tuple[Path, str | None]]:
    """The world files of ``--worlds`` (files, shipped names, or folders: every ``*.yaml``, sorted),
    each with its set: ``<folder name>/*`` for a folder's worlds (the tables pool a set into one
    column), None for a world given alone. World names identify trials: two files of one ``name:``
    are refused. ``vehicle``: whose footprint must fit at each start (default: the truck's).
    """
    from ..dynamics import VehicleConfig
    from ..world import World, WorldError, resolve_world_path

    entries: list[tuple[Path, str | None]] = []
    for arg in worlds:
        folder = Path(arg)
        if folder.is_dir():
            found = sorted(folder.glob("*.yaml"))
            if not found:
                raise WorldError(f"{folder}: folder holds no world files (*.yaml)")
            entries.extend((p, f"{folder.resolve().name}/*") for p in found)
        else:
            entries.append((resolve_world_path(arg), None))
    seen: dict[str, Path] = {}
    out: dict[Path, str | None] = {}
    for path, world_set in entries:
        world = World.load(path)
        name = world.name
        problem = world.start_problem(vehicle or VehicleConfig())  # the benchmarks' truck (its geometry)
        if problem:
            raise WorldError(problem)
        if name in seen and seen[name].resolve() != path.resolve():
            raise WorldError(f"{path}: world name {name!r} is also the name of {seen[name]} "
                             "(trials are keyed by world name)")
        seen[name] = path
        out.setdefault(path, world_set)
    return list(out.items())


def world_files(worlds: Iterable[str | Path]) -> list[Path]:
    """The files of :func:`world_entries`."""
    return [path for path, _ in world_entries(worlds)]


def trial_key(record: dict, key_fields: Sequence[str]) -> str:
    return json.dumps([record[k] for k in key_fields])


def load_results(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: cannot read results to resume from ({exc})") from exc
    if not isinstance(data, dict) or not isinstance(data.get("trials"), list):
        raise ValueError(f"{path}: not a results file (no 'trials' list)")
    return data


def save_results(path: Path, data: dict) -> None:
    """Write atomically: a kill mid-write leaves the previous file intact."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.tmp")
    # One trial per line: compact (paths are long) yet diffable.
    head = {k: v for k, v in data.items() if k != "trials"}
    lines = ",\n".join(json.dumps(t, separators=(",", ":")) for t in data["trials"])
    opening = json.dumps(head, indent=1)[:-2] + "," if head else "{"
    text = opening + '\n "trials": [\n' + lines + "\n ]\n}\n"
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


# Meta keys that say how or where a run went, or which trials it asked for (trials are keyed, so
# more trials or seeds extend a table): everything else is a setting a resume must match. The
# backend and the kernel threads give identical trials (test_backends.py, test_threads.py).
RUN_KEYS = frozenset({"command", "jobs", "machine", "code", "date", "started", "finished", "trials", "runs",
                      "seed", "backend", "address", "threads"})


def _leaves(value: object, prefix: str) -> dict[str, object]:
    if isinstance(value, dict) and value:
        out: dict[str, object] = {}
        for k, v in value.items():
            out.update(_leaves(v, f"{prefix}.{k}"))
        return out
    return {prefix: value}


def settings_differ(old: dict, new: dict, also: Sequence[str] = ()) -> list[str]:
    """Every setting of ``new`` whose value differs from ``old`` (a results file's meta), named.

    Compares every meta key but :data:`RUN_KEYS` (and always the ``also`` keys), down to the
    leaves (``methods.mppi.settings.temperature``); methods only where both runs have them, so
    a resume may add or drop methods. Values are compared as JSON reads them back.
    """
    new = json.loads(json.dumps(new))
    keys = [k for k in dict.fromkeys([*new, *old]) if k not in RUN_KEYS or k in also]
    out = []
    for key in keys:
        a, b = old.get(key, _ABSENT), new.get(key, _ABSENT)
        if key == "methods" and isinstance(a, dict) and isinstance(b, dict):
            a = {m: v for m, v in a.items() if m in b}
            b = {m: v for m, v in b.items() if m in a}
        if a == b:
            continue
        la, lb = _leaves(a, key), _leaves(b, key)
        for leaf in dict.fromkeys([*la, *lb]):
            if la.get(leaf, _ABSENT) != lb.get(leaf, _ABSENT):
                out.append(f"{leaf} was {_short(la.get(leaf, _ABSENT))}, this run {_short(lb.get(leaf, _ABSENT))}")
    return out


class _Absent:
    def __repr__(self) -> str:
        return "(absent)"


_ABSENT = _Absent()


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def progress_bar(total: int, desc: str, initial: int = 0):
    """A tqdm bar on stderr (sparse when not a terminal), or plain lines without tqdm."""
    try:
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, desc=desc, unit="trial", file=sys.stderr, dynamic_ncols=True,
                    mininterval=0.5 if sys.stderr.isatty() else 30.0)
    except ImportError:  # tqdm is optional: a line per trial instead
        class _Lines:
            n = initial

            def update(self, k: int = 1) -> None:
                self.n += k
                print(f"{desc}: {self.n}/{total}", file=sys.stderr, flush=True)

            def set_postfix_str(self, s: str, refresh: bool = True) -> None:
                pass

            def close(self) -> None:
                pass

        return _Lines()


def _init_worker() -> None:
    # One process per trial already uses the cores; nested BLAS threads would only contend.
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"


def run_trials(
    specs: Iterable[dict],
    run_one: Callable[[dict], dict],
    out_dir: Path,
    key_fields: Sequence[str],
    meta: dict,
    jobs: int = 1,
    resume: bool = False,
    desc: str = "trials",
    compare_meta: Sequence[str] = (),
) -> dict:
    """Run ``run_one(spec)`` for every spec not already done; return the results data.

    ``run_one`` must be a module-level function (it is pickled to worker processes) returning
    a JSON-serialisable record that contains the ``key_fields``.
    """
    if jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {jobs}")
    out_dir = Path(out_dir)
    path = out_dir / RESULTS_FILE
    data = {"meta": meta, "trials": []}
    if resume and path.exists():
        old = load_results(path)
        differ = settings_differ(old.get("meta", {}), meta, compare_meta)
        if differ:
            raise ValueError(f"{path}: cannot resume: settings differ from the file's: {'; '.join(differ)} "
                             "(use another --out, or the file's settings)")
        data = {"meta": {**old.get("meta", {}), **meta}, "trials": old["trials"]}
    elif path.exists() and not resume:
        print(f"{path} exists: overwriting (pass --resume to continue it)", file=sys.stderr)
    done = {trial_key(t, key_fields) for t in data["trials"]}
    todo = [s for s in specs if trial_key(s, key_fields) not in done]
    skipped = len(done)
    data["meta"]["started"] = data["meta"].get("started") or time.strftime("%Y-%m-%d %H:%M:%S")
    save_results(path, data)
    if skipped and resume:
        print(f"resume: {skipped} trials already in {path}, {len(todo)} to run", file=sys.stderr)

    bar = progress_bar(len(todo), desc)
    succeeded = 0

    def record(result: dict) -> None:
        nonlocal succeeded
        data["trials"].append(result)
        succeeded += bool(result.get("success"))
        save_results(path, data)
        bar.update(1)
        bar.set_postfix_str(f"{result.get('method')} {result.get('world')} ok={succeeded}", refresh=False)

    try:
        remote = backends.current()  # --backend ray (backends.py); None: the processes below
        if remote is not None:
            remote.run(todo, run_one, record)
        elif jobs == 1 or len(todo) <= 1:
            for spec in todo:
                record(run_one(spec))
        else:
            context = multiprocessing.get_context("fork" if sys.platform == "linux" else "spawn")
            with ProcessPoolExecutor(max_workers=jobs, mp_context=context, initializer=_init_worker) as pool:
                pending = {pool.submit(run_one, spec) for spec in todo}
                while pending:
                    finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for future in finished:
                        record(future.result())
    finally:
        bar.close()
        data["trials"].sort(key=lambda t: trial_key(t, key_fields))  # stable order whatever --jobs
        data["meta"]["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
        save_results(path, data)
    return data


def write_report(out_dir: Path, lines: list[str], figures: Callable[[Path], list[Path]] | None) -> list[Path]:
    """table.md from ``lines``, then the figures (``figures(out_dir)`` returns their paths)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = out_dir / "table.md"
    table.write_text("\n".join(lines), encoding="utf-8")
    return [table] + (figures(out_dir) if figures else [])


def run_and_report(specs: list[dict], run_trial: Callable[[dict], dict], out_dir: Path, key_fields: Sequence[str],
                   meta: dict, report: Callable[..., list[Path]], methods: Sequence[str], jobs: int, resume: bool,
                   figures: bool, desc: str, compare_meta: Sequence[str]) -> dict:
    """The shared body of ``bench to`` and ``bench mpc``: run (or resume) every trial, then report."""
    data = run_trials(specs, run_trial, out_dir, key_fields, meta, jobs=jobs, resume=resume,
                      desc=desc, compare_meta=tuple(compare_meta))
    for path in report(data, out_dir, methods, figures):
        print(f"wrote {path}")
    return data
