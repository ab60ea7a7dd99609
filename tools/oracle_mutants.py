#!/usr/bin/env python3
"""Self-check of the oracle tests (session 10): plant one edge-of-geometry / numerics bug at a
time in a scratch copy of the repository and run only the oracle test file that covers it.

Not collected by pytest (no ``test_`` prefix). The list was written by the author of the
oracles, so it says that the oracles react to the bug classes they were built for, not that a
blind list finds no survivor. Run from the repository root:

    .venv/bin/python tools/oracle_mutants.py --copy /tmp/oracle_mut          # all
    .venv/bin/python tools/oracle_mutants.py --copy /tmp/oracle_mut g3 s2    # some
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

G, F, S, D, C = (f"test/test_oracle_{n}.py" for n in ("geometry", "frames", "sensing", "dynamics", "stats_cost"))

# id: (file, old text (must occur exactly once), new text, test file)
MUTANTS: dict[str, tuple[str, str, str, str]] = {
    "g1": ("uge_mpc_ros/geometry.py", "min(max(float((p - a) @ ab) / denom, 0.0), 1.0)",
           "min(float((p - a) @ ab) / denom, 1.0)", G),
    "g2": ("uge_mpc_ros/world.py", "np.any(d2 <= c[:, 2] ** 2, axis=-1)", "np.any(d2 < c[:, 2] ** 2, axis=-1)", G),
    "g3": ("uge_mpc_ros/world.py", "return (x > xmin) & (x < xmax)", "return (x >= xmin) & (x < xmax)", G),
    "g4": ("uge_mpc_ros/world.py", "dy = np.maximum(np.abs(by) - vehicle.width / 2, 0.0)",
           "dy = np.maximum(np.abs(by) - vehicle.length / 2, 0.0)", G),
    "g5": ("uge_mpc_ros/world.py", "np.minimum(y - ymin, ymax - y))\n        return gaps",
           "np.minimum(y - ymin, ymax - x))\n        return gaps", G),
    "g6": ("uge_mpc_ros/costmap.py", "np.hypot(gx - cx, gy - cy) <= r + half_diag",
           "np.hypot(gx - cx, gy - cy) < r + half_diag", G),
    "g7": ("uge_mpc_ros/costmap.py", "half_diag = 0.5 * math.sqrt(2.0) * resolution",
           "half_diag = 0.5 * resolution", G),
    "g8": ("uge_mpc_ros/costmap.py", "shapely.dwithin(union, points, half_diag)",
           "shapely.dwithin(union, points, 0.5 * resolution)", G),
    "g9": ("uge_mpc_ros/costmap.py", "np.maximum(centre_dist - 0.5 * self.resolution, 0.0)",
           "np.maximum(centre_dist - 0.7 * self.resolution, 0.0)", G),
    "p1": ("uge_mpc_ros/path_metrics.py", "i = np.arange(start, min(start + _CHUNK, n - 2))[:, None]",
           "i = np.arange(start, min(start + _CHUNK, n - 3))[:, None]", G),
    "p2": ("uge_mpc_ros/path_metrics.py", "(u >= 0) & (u < 1)", "(u >= 0) & (u <= 1)", G),
    "p3": ("uge_mpc_ros/path_metrics.py", "(t >= 0) & (t < 1)", "(t > 0) & (t < 1)", G),
    # p4 is equivalent: adjacent segments meet only at their shared vertex, which is the first
    # one's excluded end (t = 1 exactly, as r_i is the same float difference), or overlap collinearly.
    "p4": ("uge_mpc_ros/path_metrics.py", "later = j >= i + 2", "later = j >= i + 1", G),
    "p5": ("uge_mpc_ros/path_metrics.py", "return float(shortest / max(driven, shortest))",
           "return float(shortest / driven)", G),
    "p6": ("uge_mpc_ros/path_metrics.py", ">= min_spacing:", "> min_spacing:", G),
    "p7": ("uge_mpc_ros/odometry.py", "    beta = 0.5 * turn\n", "    beta = turn\n", G),
    "g10": ("uge_mpc_ros/costmap.py", "clearance < infl.inflation_radius,", "clearance <= infl.inflation_radius,", G),
    "g11": ("uge_mpc_ros/costmap.py", "(row >= 1) & (row <= self.height)", "(row >= 1) & (row < self.height)", G),
    "g12": ("uge_mpc_ros/world_check.py", "need = max(inner + margin - res * math.sqrt(0.5), 0.0)",
            "need = max(inner - res * math.sqrt(0.5), 0.0)", G),
    "g13": ("uge_mpc_ros/world_check.py", "dy = np.where(kappa == 0, 0.0, (1 - np.cos(ks)) / safe)",
            "dy = np.where(kappa == 0, 0.0, (1 - np.cos(ks)) / (2 * safe))", G),
    "g14": ("uge_mpc_ros/costmap.py", "return cls(offsets, math.hypot(spacing / 2, vehicle.width / 2))",
            "return cls(offsets, math.hypot(spacing / 2, vehicle.width / 2) * 0.99)", G),
    "f1": ("uge_mpc_ros/ros/conversions.py", "1.0 - 2.0 * (y * y + z * z))", "1.0 - 2.0 * (x * x + z * z))", F),
    "f2": ("uge_mpc_ros/frames.py", "cr * cp * sy - sr * sp * cy", "cr * cp * sy + sr * sp * cy", F),
    "f3": ("uge_mpc_ros/frames.py", "[2 * (x * z - y * w), 2 * (y * z + x * w)",
           "[2 * (x * z + y * w), 2 * (y * z + x * w)", F),
    "f4": ("uge_mpc_ros/frames.py", "return Transform(-rt @ self.translation, rt)",
           "return Transform(-self.translation, rt)", F),
    "f5": ("uge_mpc_ros/frames.py", "yaw = math.atan2(r[1, 0], r[0, 0])", "yaw = math.atan2(-r[0, 1], r[1, 1])", F),
    "f6": ("uge_mpc_ros/frames.py", "y + s * offset.x + c * offset.y, th + offset.yaw",
           "y + s * offset.x - c * offset.y, th + offset.yaw", F),
    "f7": ("uge_mpc_ros/odometry.py", "wrap(p0[2] + w * wrap(p1[2] - p0[2]))", "wrap(p0[2] + w * (p1[2] - p0[2]))", F),
    "f8": ("uge_mpc_ros/odometry.py", "return (angle + math.pi) % (2 * math.pi) - math.pi",
           "return (angle + math.pi) % (2 * math.pi) - math.pi if abs(angle) > math.pi else angle", F),
    "f9": ("uge_mpc_ros/odometry.py", "if stamp_ns < max(last_ns, self._pending[-1][0] if self._pending else last_ns):",
           "if stamp_ns < last_ns:", F),
    "f10": ("uge_mpc_ros/odometry.py", "if dist <= c.speed_max * dt + c.jump_margin_m and",
            "if dist < c.speed_max * dt + c.jump_margin_m and", F),
    "f11": ("uge_mpc_ros/odometry.py", "if gap > self.config.gap_s:", "if gap >= self.config.gap_s:", F),
    "f12": ("uge_mpc_ros/odometry.py", "if self._pending and self._jump(*self._pending[-1], stamp_ns, pose) is None:",
            "if self._pending and self._jump(*self._pending[0], stamp_ns, pose) is None:", F),
    "s1": ("uge_mpc_ros/lidar.py", "(t >= 0) & (s >= 0) & (s <= 1)", "(t >= 0) & (s > 0) & (s < 1)", S),
    "s2": ("uge_mpc_ros/lidar.py", "np.where(near >= 0, near, np.where(far >= 0, far, np.inf))",
           "np.where(near >= 0, near, np.inf)", S),
    "s3": ("uge_mpc_ros/lidar.py", "ranges[(ranges > config.range_max)", "ranges[(ranges >= config.range_max)", S),
    "s4": ("uge_mpc_ros/local_map.py", "steps = np.arange(0.0, range_max, 0.5 * res)",
           "steps = np.arange(0.0, range_max, res)", S),
    "s5": ("uge_mpc_ros/local_map.py", "free_len = np.where(hit, ranges - res,", "free_len = np.where(hit, ranges,", S),
    "s6": ("uge_mpc_ros/local_map.py", "along = (steps[None, :] <= free_len[:, None])",
           "along = (steps[None, :] < free_len[:, None] - 0.5 * res)", S),
    "s7": ("uge_mpc_ros/frames.py", "sign = -1.0 if self.mirrored else 1.0", "sign = 1.0", S),
    "s8": ("uge_mpc_ros/local_map.py", "        along[b[own], k[own]] = False\n", "", S),
    "d1": ("uge_mpc_ros/kernels.py", "        x += vdt * math.cos(th)\n        y += vdt * math.sin(th)\n"
           "        th += v * math.tan(controls[b, t, 1]) * (dt / wheelbase)\n        out[b, t + 1, 0]",
           "        th += v * math.tan(controls[b, t, 1]) * (dt / wheelbase)\n        x += vdt * math.cos(th)\n"
           "        y += vdt * math.sin(th)\n        out[b, t + 1, 0]", D),
    "d2": ("uge_mpc_ros/dynamics.py", "heading = states[:, :-1, 2]\n        vdt = v * dt",
           "heading = states[:, 1:, 2]\n        vdt = v * dt", D),
    "d3": ("uge_mpc_ros/motion_model.py", "v * (dt / wheelbase) / np.cos(delta) ** 2",
           "v * (dt / wheelbase) / np.cos(delta)", D),
    "d4": ("uge_mpc_ros/kernels.py", "xx + 2.0 * a * xt + a * a * tt + qx", "xx + a * xt + a * a * tt + qx", D),
    "d5": ("uge_mpc_ros/gaussian.py", "cov[..., XX] = (t + 1) * qx", "cov[..., XX] = t * qx + qx * (t == 0)", D),
    "d6": ("uge_mpc_ros/kernels.py", "            down = -accel_dv * (1.0 - pv / decel_dv)",
           "            down = -decel_dv * (1.0 - pv / decel_dv)", D),
    "d7": ("uge_mpc_ros/actuator.py", "self.step_rates = self.rates / hold", "self.step_rates = self.rates", D),
    "d8": ("uge_mpc_ros/actuator.py", "np.clip(_limited(previous, target, rates), np.minimum(self.lower, previous),",
           "np.clip(_limited(previous, target, rates), self.lower,", D),
    "d9": ("uge_mpc_ros/kernels.py", "            up = accel_dv * (1.0 + pv / decel_dv)",
           "            up = accel_dv * (1.0 - pv / decel_dv)", D),
    "d10": ("uge_mpc_ros/plant.py", "return error if tau == 0.0 else error * (1.0 - math.exp(-dt / tau))",
            "return error if tau == 0.0 else error * dt / tau", D),
    "c1": ("uge_mpc_ros/stats.py", "centre = (p + z * z / (2 * n))", "centre = (p + z * z / n)", C),
    "c2": ("uge_mpc_ros/stats.py", "for i in range(k + 1)) / 2**n", "for i in range(k)) / 2**n", C),
    "c3": ("uge_mpc_ros/stats.py", "return min(1.0, 2 * tail)", "return 2 * tail", C),
    "c4": ("uge_mpc_ros/gaussian.py", "return np.pi - np.mod(np.pi - angle, 2 * np.pi)", "return angle", C),
    "c5": ("uge_mpc_ros/kernels.py", "dth = _PI - mod if (d > _PI or d <= -_PI) else d", "dth = d", C),
    "c6": ("uge_mpc_ros/cost.py", "latched = first_hit[:, None] <= t", "latched = first_hit[:, None] < t", C),
    "c7": ("uge_mpc_ros/cost.py", "reached = first_goal < first_hit", "reached = first_goal <= first_hit", C),
    "c8": ("uge_mpc_ros/cost.py", "in_goal = inputs.straight <= goal_radius", "in_goal = inputs.straight < goal_radius", C),
    "c9": ("uge_mpc_ros/cost.py", "first = controls[:, :1] if previous is None else",
           "first = np.zeros_like(controls[:, :1]) if previous is None else", C),
    "c11": ("uge_mpc_ros/cost.py", "reach = np.sign(speed) * speed ** 2 / (2.0 * self.decel)",
            "reach = speed ** 2 / (2.0 * self.decel)", C),
    "c10": ("uge_mpc_ros/stats.py", "shared = [key for key in a if key in b]", "shared = list(a)", C),
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--copy", required=True, help="scratch directory (recreated)")
    ap.add_argument("ids", nargs="*")
    args = ap.parse_args()
    root = Path(__file__).resolve().parent.parent
    copy = Path(args.copy)
    if copy.exists():
        shutil.rmtree(copy)
    shutil.copytree(root, copy, ignore=shutil.ignore_patterns(".venv", ".git", "__pycache__", "build", "*.egg-info"))
    env = dict(os.environ, PYTHONPATH=str(copy), NUMBA_CACHE_DIR=str(copy / ".numba_cache"))
    python = str(root / ".venv" / "bin" / "python")
    probe = subprocess.run([python, "-c", "import uge_mpc_ros; print(uge_mpc_ros.__file__)"], env=env, cwd=copy,
                           capture_output=True, text=True)
    if not probe.stdout.startswith(str(copy)):
        print(f"the copy is not the one imported: {probe.stdout.strip()}", file=sys.stderr)
        return 2
    survivors = []
    for mid in args.ids or list(MUTANTS):
        path, old, new, test = MUTANTS[mid]
        target = copy / path
        text = target.read_text()
        if text.count(old) != 1:
            print(f"{mid}: does not apply ({text.count(old)} matches)")
            continue
        target.write_text(text.replace(old, new))
        t0 = time.monotonic()
        run = subprocess.run([python, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", test], env=env, cwd=copy,
                             capture_output=True, text=True)
        target.write_text(text)
        failed = [ln.split(" ")[1] for ln in run.stdout.splitlines() if ln.startswith("FAILED ")]
        verdict = f"killed by {failed[0] if failed else '(error)'}" if run.returncode else "SURVIVED"
        if not run.returncode:
            survivors.append(mid)
        print(f"{mid}: {verdict} ({time.monotonic() - t0:.0f} s)", flush=True)
    print(f"{len(survivors)} survived: {' '.join(survivors)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
