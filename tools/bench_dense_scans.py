"""Fusion time of one dense scan, before (map.update on every beam) and after (ScanFusion pooling)."""
# .venv/bin/python tools/bench_dense_scans.py  (docs/reliability.md quotes it)
import sys; from pathlib import Path; sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import time, math, numpy as np
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.scan_fusion import ScanFusion
from uge_mpc_ros.input_gate import Scan
m = RollingCostmap(LocalMapConfig())
mount = PlanarMount.forward(0.25)
for n in (360, 3600, 20000):
    r = np.full(n, np.inf); r[::7] = 3.0
    inc = 2 * math.pi / n
    def best(f):
        out = 9.0
        for _ in range(3):
            t = time.perf_counter(); f(); out = min(out, time.perf_counter() - t)
        return out * 1e3
    before = best(lambda: m.update(np.zeros(3), r, -math.pi, inc, 0.1, 10.0, mount))
    after = best(lambda: ScanFusion._update(m, np.zeros(3), Scan(r, -math.pi, inc, 0.1, 10.0), mount))
    print(f"{n} beams: every beam traced {before:.0f} ms, pooled {after:.0f} ms")
for rmax in (10.0, 30.0, 100.0):  # a long-range LiDAR (1081 beams over 270 deg) through the 20 m window
    r = np.full(1081, np.inf); r[::5] = 25.0
    def best(f):
        out = 9.0
        for _ in range(3):
            t = time.perf_counter(); f(); out = min(out, time.perf_counter() - t)
        return out * 1e3
    before = best(lambda: m.update(np.zeros(3), r, -2.35, 4.7 / 1080, 0.1, rmax, mount))
    after = best(lambda: ScanFusion._update(m, np.zeros(3), Scan(r, -2.35, 4.7 / 1080, 0.1, rmax), mount))
    print(f"1081 beams, range_max {rmax:g} m: traced to range_max {before:.0f} ms, to the window {after:.0f} ms")
