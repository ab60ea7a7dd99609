"""Runner of the blind mutation check (tools/mutants_blind.py): one planted bug per copy.

For each mutant: copy the repository (without .venv and .git) to a temporary directory, apply
the mutant (refused, reported "does not apply", unless its old text occurs exactly once), run
the non-DDS suite there with ``-x``, and for a survivor the DDS tests (test/ros) too. The
worktree's .venv is reused by path; PYTHONPATH points at the copy so that the tests and every
node they start import the mutated package (checked before the first mutant). Results go to
docs/results/mutation_blind.json after every mutant, so an interrupted run keeps what it did.

    .venv/bin/python tools/mutation_blind.py                 # every mutant but RESERVE, 2 at a time
    .venv/bin/python tools/mutation_blind.py --all --resume  # also the reserve, skipping those recorded
    .venv/bin/python tools/mutation_blind.py --only ID ...   # some (merged into the json)
    .venv/bin/python tools/mutation_blind.py --baseline      # the unmutated copy must pass
    .venv/bin/python tools/mutation_blind.py --no-dds        # skip the DDS stage for survivors
    .venv/bin/python tools/mutation_blind.py --check         # only: does each mutant apply?
    .venv/bin/python tools/mutation_blind.py --dds-only      # DDS stage of the recorded survivors
    .venv/bin/python tools/mutation_blind.py --all --tests test/test_pinned_blind.py   # "after"
    .venv/bin/python tools/mutation_blind.py --totals        # counts over both into the json
    .venv/bin/python tools/mutation_blind.py --all --resume --ignore test/test_pinned_blind.py
        # the reserve against the suite without the tests written after the list was seen
    .venv/bin/python tools/mutation_blind.py --list blind2 ...   # the second blind list
        # (tools/mutants_blind2.py), results in docs/results/mutation_blind2.json
    .venv/bin/python tools/mutation_blind.py --list blind3 ...   # the third blind list
        # (tools/mutants_blind3.py), results in docs/results/mutation_blind3.json
    .venv/bin/python tools/mutation_blind.py --list blind4a ...  # the fourth round: core numerics
    .venv/bin/python tools/mutation_blind.py --list blind4b ...  # the fourth round: navigator path
    .venv/bin/python tools/mutation_blind.py --list blind5a|blind5b ...  # the fifth round (session 9)
    .venv/bin/python tools/mutation_blind.py --list blind6 ...   # the sixth round (session 10)
    .venv/bin/python tools/mutation_blind.py --list blind7 ...   # the seventh round (session 11)
    .venv/bin/python tools/mutation_blind.py --list blind8 ...   # the eighth round (session 12)
    .venv/bin/python tools/mutation_blind.py --list blind9 ...   # the ninth round (session 13)
    .venv/bin/python tools/mutation_blind.py --list blind10 ...  # the tenth round (session 14)
    .venv/bin/python tools/mutation_blind.py --list blind11 ...  # the eleventh round (session 15)
    .venv/bin/python tools/mutation_blind.py --list blind12 ...  # the twelfth round (session 16)
    .venv/bin/python tools/mutation_blind.py --list blind13 ...  # the thirteenth round (session 17)
    .venv/bin/python tools/mutation_blind.py --list blind14 ...  # the fourteenth round (session 19)
    .venv/bin/python tools/mutation_blind.py --list blind15 ...  # the fifteenth round (session 19)
    .venv/bin/python tools/mutation_blind.py --list blind16 ...  # the sixteenth round (session 20)
    .venv/bin/python tools/mutation_blind.py --list blind17 ...  # the seventeenth round (session 20)
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import fcntl
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from mutants_blind import MUTANTS, RESERVE, Mutant  # noqa: E402

OUT = ROOT / "docs" / "results" / "mutation_blind.json"
# --list: which mutant list (module in tools/) and where its results go.
LISTS = {"blind": ("mutants_blind", "mutation_blind.json"), "blind2": ("mutants_blind2", "mutation_blind2.json"),
         "blind3": ("mutants_blind3", "mutation_blind3.json"),
         # the fourth round, written blind by two people at once: core numerics (a), navigator path (b)
         "blind4a": ("mutants_blind4a", "mutation_blind4a.json"),
         "blind4b": ("mutants_blind4b", "mutation_blind4b.json"),
         "blind5a": ("mutants_blind5a", "mutation_blind5a.json"),
         "blind5b": ("mutants_blind5b", "mutation_blind5b.json"),
         # the sixth round (session 10): core and navigator path, the scope of issue 15's "done when"
         "blind6": ("mutants_blind6", "mutation_blind6.json"),
         # the seventh round (session 11): core and navigator path, written blind by a helper
         "blind7": ("mutants_blind7", "mutation_blind7.json"),
         # the eighth round (session 12): core and navigator path, written blind by a helper
         "blind8": ("mutants_blind8", "mutation_blind8.json"),
         # the ninth round (session 13): core and navigator path, written blind by a helper
         "blind9": ("mutants_blind9", "mutation_blind9.json"),
         "blind10": ("mutants_blind10", "mutation_blind10.json"),
         # the eleventh round (session 15): core and navigator path, written blind by a helper
         "blind11": ("mutants_blind11", "mutation_blind11.json"),
         # the twelfth round (session 16): core and navigator path, written blind by a helper
         "blind12": ("mutants_blind12", "mutation_blind12.json"),
         # the thirteenth round (session 17): core and navigator path, written blind by a helper
         "blind13": ("mutants_blind13", "mutation_blind13.json"),
         # the fourteenth round (session 19): core and navigator path, written blind by a helper
         "blind14": ("mutants_blind14", "mutation_blind14.json"),
         # the fifteenth round (session 19): core and navigator path, written blind by a helper
         "blind15": ("mutants_blind15", "mutation_blind15.json"),
         # the sixteenth round (session 20): core and navigator path, written blind by a helper
         "blind16": ("mutants_blind16", "mutation_blind16.json"),
         # the seventeenth round (session 20): core and navigator path, written blind by a helper
         "blind17": ("mutants_blind17", "mutation_blind17.json")}
LIST_NAME = "blind"


def use_list(name: str) -> None:
    """Point MUTANTS, RESERVE and OUT at list ``name`` (the functions below read these globals)."""
    global MUTANTS, RESERVE, OUT, LIST_NAME
    import importlib

    module_name, out_name = LISTS[name]
    module = importlib.import_module(module_name)
    MUTANTS, RESERVE = module.MUTANTS, getattr(module, "RESERVE", set())
    OUT = ROOT / "docs" / "results" / out_name
    LIST_NAME = name
PYTEST = ["-m", "pytest", "-x", "-q", "-p", "no:cacheprovider"]
NON_DDS = ["test", "--ignore=test/ros"]
DDS = ["test/ros"]
_IGNORE = shutil.ignore_patterns(".venv", ".git", ".pytest_cache", "*.egg-info", "build", "install", "log")
_lock = threading.Lock()


def dds_env(copy: Path) -> dict[str, str]:
    """The environment of common.md (shared memory only), importing from ``copy``."""
    env = dict(os.environ)
    for name in ("ROS_STATIC_PEERS", "ROS_LOCALHOST_ONLY", "RMW_IMPLEMENTATION"):
        env.pop(name, None)
    env.update(FASTDDS_BUILTIN_TRANSPORTS="SHM", ROS_AUTOMATIC_DISCOVERY_RANGE="SYSTEM_DEFAULT",
               PYTHONPATH=str(copy) + os.pathsep + env.get("PYTHONPATH", ""), PYTHONDONTWRITEBYTECODE="1")
    return env


def apply(root: Path, mutant: Mutant) -> str | None:
    """Plant ``mutant`` under ``root``; returns why it does not apply (None: applied)."""
    path = root / mutant.file
    if not path.is_file():
        return f"{mutant.file} does not exist"
    text = path.read_text()
    count = text.count(mutant.old)
    if count != 1:
        return f"old text found {count} times in {mutant.file} (needs exactly 1)"
    path.write_text(text.replace(mutant.old, mutant.new))
    return None


def first_failure(output: str) -> str:
    """The first FAILED/ERROR line of pytest's short summary (or the last line)."""
    for line in output.splitlines():
        if re.match(r"^(FAILED|ERROR) ", line):
            return line[:300]
    tail = [line for line in output.splitlines() if line.strip()]
    return tail[-1][:300] if tail else ""


def failed_tests(output: str) -> list[str]:
    return [line.split()[1] for line in output.splitlines() if re.match(r"^(FAILED|ERROR) ", line)]


def run_pytest(python: str, copy: Path, targets: list[str], timeout: float,
               stop_first: bool = True) -> tuple[int, str, float]:
    start = time.monotonic()
    args = PYTEST if stop_first else [a for a in PYTEST if a != "-x"]
    try:
        proc = subprocess.run(["nice", "-n", "10", python, *args, *targets], cwd=copy, env=dds_env(copy),
                              capture_output=True, text=True, timeout=timeout)
        rc, out = proc.returncode, proc.stdout + proc.stderr
    except subprocess.TimeoutExpired as exc:
        rc, out = -9, f"timeout after {timeout:.0f} s\n{(exc.stdout or b'')[-2000:]!r}"
    return rc, out, time.monotonic() - start


def make_copy(tmp: Path) -> Path:
    copy = tmp / "repo"
    shutil.copytree(ROOT, copy, ignore=_IGNORE, symlinks=True)
    return copy


def check_imports(python: str, copy: Path) -> None:
    """The copy, not the worktree, must be what ``import uge_mpc_ros`` finds."""
    out = subprocess.run([python, "-c", "import uge_mpc_ros; print(uge_mpc_ros.__file__)"], cwd=copy,
                         env=dds_env(copy), capture_output=True, text=True, check=True).stdout.strip()
    if not Path(out).resolve().is_relative_to(copy.resolve()):
        raise SystemExit(f"the copy's package is not the one imported ({out}): mutants would not be tested")


def related_first(copy: Path, mutant: Mutant | None) -> list[str]:
    """Test files named after the mutated module first (a mechanical guess, so that -x stops
    early), then the whole non-DDS suite (pytest skips the files given twice)."""
    if mutant is None:
        return []
    stem = Path(mutant.file).stem
    named = sorted(str(p.relative_to(copy)) for p in (copy / "test").glob(f"test_{stem}*.py"))
    if LIST_NAME == "blind":
        return named  # the first list's runs: unchanged
    # Then the test files that import the module, smallest first (a faster -x stop only: the
    # whole suite still runs after them, so what kills a mutant is the same).
    uses = re.compile(rf"uge_mpc_ros(\.\w+)*\.{stem}\b|from uge_mpc_ros(\.\w+)* import [^\n]*\b{stem}\b")
    importers = sorted((p for p in (copy / "test").glob("test_*.py")
                        if str(p.relative_to(copy)) not in named and uses.search(p.read_text())),
                       key=lambda p: p.stat().st_size)
    return named + [str(p.relative_to(copy)) for p in importers]


def run_one(python: str, mutant: Mutant | None, dds: bool, timeout: float, previous: dict | None = None,
            baseline_dds_failures: list[str] | None = None, tests: list[str] | None = None,
            ignore: list[str] | None = None) -> dict:
    name = mutant.id if mutant else "baseline"
    record: dict = {"id": name}
    if ignore:
        record["ignored_tests"] = list(ignore)
    if mutant:
        record.update(file=mutant.file, old=mutant.old, new=mutant.new, why=mutant.why)
    with tempfile.TemporaryDirectory(prefix=f"mut_{name}_") as tmp:
        copy = make_copy(Path(tmp))
        if mutant:
            problem = apply(copy, mutant)
            if problem:
                record.update(status="does not apply", detail=problem)
                return record
        if previous is not None and previous.get("non_dds_rc") == 0 and previous.get("old") == record.get("old"):
            record.update({k: previous[k] for k in ("non_dds_rc", "non_dds_s") if k in previous})  # --dds-only
        else:
            skip = {str(Path(f)) for f in ignore or ()}
            targets = list(tests) if tests else ([f for f in related_first(copy, mutant) if f not in skip]
                                                 + NON_DDS + [f"--ignore={f}" for f in sorted(skip)])
            rc, out, secs = run_pytest(python, copy, targets, timeout)
            record.update(non_dds_rc=rc, non_dds_s=round(secs, 1))
            if rc != 0:
                record.update(status="killed" if mutant else "FAILED", stage="non-dds", first_failure=first_failure(out))
                if rc not in (1,):  # not an ordinary test failure: keep the tail for a look
                    record["tail"] = out[-1500:]
                return record
        if not dds:
            record.update(status="survived", stage="non-dds only (DDS not run)")
            return record
        # No -x here: the DDS tests are timing-sensitive on a loaded machine, so a mutant is
        # killed only by a DDS test that the baseline run (--baseline) passed.
        rc, out, secs = run_pytest(python, copy, DDS, timeout, stop_first=False)
        failures = failed_tests(out)
        record.update(dds_rc=rc, dds_s=round(secs, 1), dds_failures=failures)
        flaky = set(baseline_dds_failures or ())
        new = [f for f in failures if f not in flaky]
        if mutant is None:
            record.update(status="passed" if rc == 0 else "dds failures", stage="non-dds + dds")
        elif rc not in (0, 1) and not failures:
            record.update(status="error", stage="dds", tail=out[-1500:])
        elif new:
            record.update(status="killed", stage="dds", first_failure=new[0])
        else:
            record.update(status="survived", stage="non-dds + dds"
                          + (f" (DDS failures also failing on the baseline: {len(failures)})" if failures else ""))
    return record


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def data_rows(data: dict) -> dict:
    return {r["id"]: r for r in data["mutants"]}


def load() -> dict:
    if OUT.is_file():
        return json.loads(OUT.read_text())
    return {"mutants": []}


# Mutants judged equivalent (no input tells them from the code): id -> why.
EQUIVALENT: dict[str, str] = {
    "b12_stage_brake_out_forward_range": (
        "braking out a recovery's reverse with the forward actuator gives the same command: the target "
        "is already >= 0 there, ActuatorModel.feasible_step brings a previous command outside the range "
        "back at the rate limits (the lower clip is min(lower, previous)), and a vehicle that reverses "
        "itself has one actuator for both"),
    "b15_trajopt_success_with_collision": (
        "cost.trajectory_rules gives reached = first_goal < first_hit and collided = first_hit <= end with "
        "end = first_goal when reached: a reached plan never collided, so 'reached and not collided' is "
        "'reached'"),
}


def totals(data: dict) -> dict:
    """Over the whole list: applied, killed by the whole suite ("before", either stage), killed
    after (before, or by the 'after' tests), equivalent, and the ids of the rest."""
    rows = data_rows(data)
    after = data.get("after", {}).get("mutants", {})
    ids = [m.id for m in MUTANTS]
    ran = [i for i in ids if i in rows and rows[i].get("status") != "does not apply"]
    before = [i for i in ran if rows[i]["status"] == "killed"]
    killed_after = [i for i in ids if i in before or after.get(i, {}).get("status") == "killed"]
    return {"mutants": len(ids), "applied_and_run": len(ran), "killed_before": len(before),
            "killed_before_only_by_dds": [i for i in before if rows[i].get("stage") == "dds"],
            "killed_after": len(killed_after), "equivalent": sorted(EQUIVALENT),
            "survived_before": [i for i in ran if i not in before],
            "not_run_before": [i for i in ids if i not in rows],
            "not_killed_after": [i for i in ids if i not in killed_after and i not in EQUIVALENT]}


def save_after(data: dict, record: dict, tests: list[str]) -> None:
    """--tests: the mutant against the named tests only, kept apart from the whole-suite result."""
    with _lock, _file_lock():
        data.update({k: v for k, v in load().items() if k != "after"})  # rows another process wrote since
        after = data.setdefault("after", {})
        after["tests"] = tests
        after.setdefault("mutants", {})[record["id"]] = {k: record.get(k) for k in ("status", "first_failure", "non_dds_s")}
        OUT.write_text(json.dumps(data, indent=1) + "\n")


@contextlib.contextmanager
def _file_lock():
    """An exclusive lock beside the json, so that two runner processes never interleave a write."""
    with open(Path(tempfile.gettempdir()) / f"{OUT.name}.lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def save(data: dict, record: dict) -> None:
    with _lock, _file_lock():
        # Rows another process (a --baseline run beside the mutants) wrote since we loaded are kept.
        disk = load()
        for key, value in disk.items():  # e.g. "after", written by a --tests run
            data.setdefault(key, value)
        on_disk = {r["id"]: r for r in disk["mutants"]}
        mine = {r["id"]: r for r in data["mutants"]}
        rows = [r for i, r in {**mine, **on_disk}.items() if i != record["id"]]  # the file is never older
        rows.append(record)
        order = {m.id: k for k, m in enumerate(MUTANTS)}
        rows.sort(key=lambda r: order.get(r["id"], -1))
        data["mutants"] = rows
        counts: dict[str, int] = {}
        for r in rows:
            if r["id"] != "baseline":
                counts[r["status"]] = counts.get(r["status"], 0) + 1
        data["summary"] = counts
        data["updated"] = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
        data["commit"] = git_commit()
        data["list"] = f"tools/{LISTS[LIST_NAME][0]}.py"
        data["command"] = f"nice -n 10 .venv/bin/python tools/mutation_blind.py --list {LIST_NAME} (per mutant: pytest " \
                          + " ".join(PYTEST[2:] + NON_DDS) + "; survivors also " + " ".join(DDS) + ")"
        OUT.parent.mkdir(parents=True, exist_ok=True)
        OUT.write_text(json.dumps(data, indent=1) + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--list", choices=sorted(LISTS), default="blind",
                        help="mutant list: 'blind' (tools/mutants_blind.py, the default), 'blind2' "
                             "(tools/mutants_blind2.py -> docs/results/mutation_blind2.json), 'blind3', 'blind4a', "
                             "'blind4b', 'blind5a', 'blind5b' (tools/mutants_NAME.py -> docs/results/mutation_NAME.json)")
    parser.add_argument("--only", nargs="*", help="mutant ids to run")
    parser.add_argument("--all", action="store_true", help="include the reserve mutants (RESERVE)")
    parser.add_argument("--resume", action="store_true", help="skip mutants already recorded (same old text)")
    parser.add_argument("--jobs", type=int, default=2, help="mutants run at once (default 2; the machine is shared)")
    parser.add_argument("--no-dds", action="store_true", help="survivors: skip the DDS tests")
    parser.add_argument("--baseline", action="store_true", help="run the unmutated copy only")
    parser.add_argument("--check", action="store_true", help="only report whether each mutant applies")
    parser.add_argument("--dds-only", action="store_true",
                        help="only the DDS stage, for mutants recorded as surviving the non-DDS suite")
    parser.add_argument("--timeout", type=float, default=1800.0, help="s per pytest run")
    parser.add_argument("--python", default=str(ROOT / ".venv" / "bin" / "python"))
    parser.add_argument("--tests", nargs="*", help="run only these tests (no DDS stage); recorded under 'after'")
    parser.add_argument("--totals", action="store_true",
                        help="only: write the totals over the whole list into the json (after the runs)")
    parser.add_argument("--in-order", action="store_true",
                        help="run --only's mutants in the order given (default: round robin over the files)")
    parser.add_argument("--ignore", nargs="*", default=[],
                        help="non-DDS stage without these test files (recorded per mutant as ignored_tests)")
    args = parser.parse_args(argv)
    use_list(args.list)

    chosen = [m for m in MUTANTS if (m.id in args.only if args.only else args.all or m.id not in RESERVE)]
    if args.in_order and args.only:
        chosen.sort(key=lambda m: args.only.index(m.id))
    unknown = set(args.only or ()) - {m.id for m in MUTANTS}
    if unknown:
        parser.error(f"unknown mutant ids: {', '.join(sorted(unknown))}")
    if len({m.id for m in MUTANTS}) != len(MUTANTS):
        parser.error(f"duplicate mutant ids in tools/{LISTS[LIST_NAME][0]}.py")
    if args.totals:
        data = load()
        data["totals"] = totals(data)
        OUT.write_text(json.dumps(data, indent=1) + "\n")
        print(json.dumps(data["totals"], indent=1))
        return 0
    if args.check:
        bad = 0
        for m in chosen:
            text = (ROOT / m.file).read_text() if (ROOT / m.file).is_file() else ""
            n = text.count(m.old)
            bad += n != 1
            print(f"{m.id:28s} {'applies' if n == 1 else f'does not apply ({n} matches)'}")
        return 1 if bad else 0

    with tempfile.TemporaryDirectory(prefix="mut_check_") as tmp:
        check_imports(args.python, make_copy(Path(tmp)))
    data = load()
    if args.baseline:
        record = run_one(args.python, None, not args.no_dds, args.timeout,
                         data_rows(data).get("baseline") if args.dds_only else None)
        save(data, record)
        print(json.dumps(record, indent=1))
        return 0 if record["status"] in ("passed", "dds failures") else 1

    recorded = {r["id"]: r for r in data["mutants"]}
    if args.dds_only:
        chosen = [m for m in chosen if recorded.get(m.id, {}).get("status") == "survived"]
    if args.resume:
        chosen = [m for m in chosen if recorded.get(m.id, {}).get("old") != m.old]

    def job(m: Mutant) -> None:
        if args.tests:
            record = run_one(args.python, m, False, args.timeout, tests=args.tests)
            save_after(data, record, args.tests)
        else:
            record = run_one(args.python, m, not args.no_dds, args.timeout,
                             recorded.get(m.id) if args.dds_only else None,
                             recorded.get("baseline", {}).get("dds_failures"), ignore=args.ignore)
            save(data, record)
        secs = record.get("non_dds_s", 0) + record.get("dds_s", 0)
        print(f"{m.id:28s} {record['status']:15s} {secs:7.1f} s  {record.get('first_failure', record.get('detail', ''))}",
              flush=True)

    # Round robin over the files, so that an interrupted run has covered every module.
    rank: dict[str, int] = {}
    order = []
    for m in chosen:
        rank[m.file] = rank.get(m.file, -1) + 1
        order.append((rank[m.file], m))
    if not (args.in_order and args.only):
        chosen = [m for _, m in sorted(order, key=lambda rm: rm[0])]
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        list(pool.map(job, chosen))
    print(json.dumps(data["summary"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
