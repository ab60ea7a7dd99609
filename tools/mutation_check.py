#!/usr/bin/env python3
"""Plant single bugs in the core and navigator one at a time and run the ROS-free suite.

Each mutant is a few exact text replacements in one file. The file is restored with
``git checkout -- <file>`` after every run, whatever happens, so nothing planted can be
committed. A mutant is "killed" when pytest fails (``-x``: it stops at the first failure, which
is named), "SURVIVED" when the whole ROS-free suite (``test/*.py``, not ``test/ros``) passes.
With ``--copy DIR`` the worktree (tracked and untracked files, not ``.venv``) is first copied to
DIR and the bugs are planted there (``PYTHONPATH=DIR`` puts the copy ahead of the editable
install), so the worktree itself is never touched; the planted file is restored from its text.

    tools/mutation_check.py            # all mutants
    tools/mutation_check.py S2 M7      # some of them
    tools/mutation_check.py --list

test/README.md ("Mutation check") keeps the table of the last full run.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NAV = "uge_mpc_ros/navigator.py"
GATE = "uge_mpc_ros/input_gate.py"
FUSION = "uge_mpc_ros/scan_fusion.py"


@dataclass(frozen=True)
class Mutant:
    ident: str
    path: str
    edits: tuple[tuple[str, str], ...]  # (exact old text, occurring once; new text)
    what: str


MUTANTS = [
    # -- the survivors of issue 15 --------------------------------------------------------------
    Mutant("S1", "uge_mpc_ros/controllers/uge.py",
           (("n, k, l = self.num_particles, self.separation_iterations, self.mppi_samples",
             "n, k, l = self.num_particles, self.iterations, self.mppi_samples"),
            ("per = self.separation_iterations * (self.num_particles - 1)",
             "per = self.iterations * (self.num_particles - 1)")),
           "no-separation ablation books the K x (N-1) x M candidates it never rolls out"),
    Mutant("S2", GATE, (("del self._scans[:skipped]", "del self._scans[MAX_SCANS_PER_CYCLE:]"),),
           "scan-flood cap keeps the oldest scans instead of the newest"),
    Mutant("S3", NAV, (("if abs(steps - round(steps)) > 1e-6:", "if abs(steps - round(steps)) > 0.5:"),),
           "a control period that is not a whole number of model steps is accepted"),
    Mutant("S4", FUSION, (("self.last_scan_ns = max(self.last_scan_ns, min(stamp, now_ns))",
                        "self.last_scan_ns = max(self.last_scan_ns, stamp)"),),
           "a scan stamped ahead of the clock (within the skew) extends freshness"),
    Mutant("S5", "uge_mpc_ros/controllers/uge.py",
           (("if len(self.process_noise) != 3 or not all(1e-6 <= q <= 1e3 for q in self.process_noise):",
             "if len(self.process_noise) != 3:"),),
           "process-noise range check removed"),
    Mutant("S6", NAV, (("command = self.stage.previous  # what was published last",
                        "command = self.controller.command_in_effect  # what was published last"),),
           "latency prediction uses the controller's last plan command, not the published one"),
    Mutant("S7", GATE, (("queued, self._scans = self._scans, []", "queued = list(self._scans)"),
                        ("            yield stamp, scan, pose\n", "            yield stamp, scan, pose\n        self._scans = []\n")),
           "a scan whose fusion raises stays queued (every later cycle raises)"),
    # -- further plausible single-line bugs ----------------------------------------------------
    Mutant("M1", NAV, (("for _ in range(self.settings.shifts_per_cycle - 1):",
                        "for _ in range(self.settings.shifts_per_cycle):"),),
           "warm start shifted one model step too many per cycle (horizon shift off by one)"),
    Mutant("M2", "uge_mpc_ros/dynamics.py",
           (("th + v * np.tan(delta) / self.vehicle.wheelbase * dt,",
             "th - v * np.tan(delta) / self.vehicle.wheelbase * dt,"),),
           "sign of the yaw rate in BicycleModel.step (latency prediction, collision monitor)"),
    Mutant("M3", "uge_mpc_ros/actuator.py",
           (("rates = np.array([vehicle.max_accel, vehicle.max_decel if decel is None else decel,",
             "rates = np.array([vehicle.max_decel if decel is None else decel, vehicle.max_accel,"),),
           "command stage: max_accel and max_decel swapped"),
    Mutant("M4", NAV, (("model = BicycleModel(self.settings.vehicle, latency_s / steps)",
                        "model = BicycleModel(self.settings.vehicle, self.settings.controller.dt)"),),
           "latency prediction advances whole model steps (over-predicts 80 ms as 100 ms)"),
    Mutant("M5", NAV, (("hits = costmap.collides(plan.states[1:steps + 1])",
                        "hits = costmap.collides(plan.states[1:])"),),
           "no-solution stop for a collision anywhere in the horizon, not only within 0.5 s"),
    Mutant("M6", "uge_mpc_ros/local_map.py",
           (("free_len = np.where(hit, ranges - res,", "free_len = np.where(hit, ranges,"),),
           "clearing runs into the return's own cell"),
    Mutant("M7", "uge_mpc_ros/local_map.py",
           (("np.clip(self.log_odds, cfg.min_log_odds, cfg.max_log_odds, out=self.log_odds)",
             "np.clip(self.log_odds, cfg.min_log_odds, None, out=self.log_odds)"),),
           "log-odds not clamped at max_log_odds"),
    Mutant("M8", "uge_mpc_ros/local_map.py",
           (("no_return = (np.isposinf(ranges) | (finite & (ranges > range_max)))",
             "no_return = np.isposinf(ranges)"),),
           "a range beyond range_max is counted invalid, not a no-return"),
    Mutant("M9", "uge_mpc_ros/cost.py",
           (("reached = first_goal < first_hit", "reached = first_goal <= first_hit"),),
           "a colliding state inside the goal region counts as reached"),
    Mutant("M10", "uge_mpc_ros/cost.py",
           (("return values[np.arange(values.shape[0]), first_hit]",
             "return values[np.arange(values.shape[0]), np.maximum(first_hit - 1, 0)]"),),
           "frozen collision distance taken one state before the collision"),
    Mutant("M11", "uge_mpc_ros/cost.py",
           (("out[:, 1:] = self.weight * change.sum(axis=-1)",
             "out[:, :-1] = self.weight * change.sum(axis=-1)"),),
           "smoothness regulariser counts the control after the goal state"),
    Mutant("M12", "uge_mpc_ros/command_stage.py",
           (("            requested = np.array([0.0, self.previous[1]])\n        emergency = e_stop",
             "            requested = np.zeros(2)\n        emergency = e_stop"),),
           "an ordinary stop also steers back to straight (not braking on the arc it is on)"),
    Mutant("M13", NAV, (("cap = math.sqrt(2.0 * self.settings.vehicle.max_decel *",
                         "cap = math.sqrt(2.0 * self.settings.vehicle.max_accel *"),),
           "goal approach cap from max_accel instead of max_decel"),
    Mutant("M14", "uge_mpc_ros/odometry.py",
           (("wrap(p0[2] + w * wrap(p1[2] - p0[2]))", "p0[2] + w * (p1[2] - p0[2])"),),
           "odometry yaw interpolated without wrapping (long way round across +-pi)"),
    Mutant("M15", "uge_mpc_ros/actuator.py",
           (("behind = np.where(pv + decel_dv > 0, accel_dv * (1.0 + pv / decel_dv), pv + decel_dv)",
             "behind = np.where(pv + decel_dv > 0, accel_dv * (1.0 - pv / decel_dv), pv + decel_dv)"),),
           "numpy speed bounds: sign in the reverse-to-forward crossing"),
    Mutant("M16", GATE, (("if stamp > now_ns + MAX_CLOCK_SKEW_NS:\n                self.refuse_odom",
                         "if stamp > now_ns:\n                self.refuse_odom"),),
           "deferred odometry refused without the clock-skew allowance"),
    Mutant("M17", "uge_mpc_ros/controllers/uge.py",
           (("score = np.where(mask, hellinger_sq(log_bc), 0.0).sum(axis=-1)",
             "score = np.where(mask, -log_bc, 0.0).sum(axis=-1)"),),
           "UGE scores candidates by the summed Bhattacharyya distance, not summed H^2"),
    Mutant("M18", "uge_mpc_ros/controllers/uge.py",
           (("        means, covs = self.distributions(state, particles)\n",
             "        means, covs = self.distributions(state, particles)\n        first = means, covs\n"),
            ("pairwise_log_bhattacharyya(c_means, c_covs, means, covs)",
             "pairwise_log_bhattacharyya(c_means, c_covs, *first)")),
           "UGE scores every iteration against the initial particles, not the previous iteration's"),
]


def run(mutant: Mutant, python: str, timeout: float, root: Path, tests: list[str]) -> tuple[str, str]:
    path = root / mutant.path
    original = path.read_text()
    text = original
    for old, new in mutant.edits:
        if text.count(old) != 1:
            raise SystemExit(f"{mutant.ident}: {old!r} occurs {text.count(old)} times in {mutant.path}")
        text = text.replace(old, new)
    try:
        path.write_text(text)
        cmd = [python, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "--ignore=test/ros", *tests]
        env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1", "PYTHONPATH": str(root)}
        try:
            proc = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return "killed", "timeout"
        if proc.returncode == 0:
            return "SURVIVED", ""
        first = next((line.split(" - ")[0] for line in proc.stdout.splitlines() if line.startswith("FAILED")),
                     f"pytest exit {proc.returncode}")
        return "killed", first.removeprefix("FAILED ")
    finally:
        if root == ROOT:
            subprocess.run(["git", "checkout", "--", mutant.path], cwd=ROOT, check=True)
        else:
            path.write_text(original)
        assert path.read_text() == original


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("ids", nargs="*")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--python", default=str(ROOT / ".venv/bin/python"))
    parser.add_argument("--timeout", type=float, default=1800.0)
    parser.add_argument("--tests", nargs="+", default=["test"], help="pytest targets (default: test)")
    parser.add_argument("--copy", type=Path, help="plant in a copy of the worktree made here")
    args = parser.parse_args()
    chosen = [m for m in MUTANTS if not args.ids or m.ident in args.ids]
    if args.list:
        for m in chosen:
            print(f"{m.ident:4} {m.path:34} {m.what}")
        return 0
    root = ROOT
    if args.copy:
        root = args.copy.resolve()
        root.mkdir(parents=True, exist_ok=True)
        files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True,
                               capture_output=True, text=True).stdout.split()
        for name in files:  # a plain copy (a removed file that git still lists is skipped)
            source, target = ROOT / name, root / name
            if source.is_file():
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(source, target)
    else:
        dirty = subprocess.run(["git", "status", "--porcelain", "--"] + sorted({m.path for m in chosen}),
                               cwd=ROOT, capture_output=True, text=True).stdout.strip()
        if dirty:
            raise SystemExit(f"refusing to run: uncommitted changes in\n{dirty}")
    survivors = 0
    for m in chosen:
        outcome, detail = run(m, args.python, args.timeout, root, args.tests)
        survivors += outcome == "SURVIVED"
        print(f"| {m.ident} | `{m.path}` | {m.what} | {outcome} | {detail} |", flush=True)
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
