import os, sys, time, collections
os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np
from uge_mpc_ros import kernels
from uge_mpc_ros.bench.latency import scene
from uge_mpc_ros.bench.settings import method_settings
from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.dynamics import VehicleConfig
budget = int(sys.argv[1])
world, scenes = scene("mpc_1"); goal = world.goals[0]
times = collections.defaultdict(list)
orig = kernels._dispatch
def disp(name, work, serial, parallel, *args):
    t = time.perf_counter(); out = orig(name, work, serial, parallel, *args)
    times[(name, int(work).bit_length(), kernels.get_threads())].append(time.perf_counter() - t); return out
kernels._dispatch = disp
kernels.set_adaptive(False)
steps = {}
for thr in (1, 2, 1, 2):
    kernels.set_threads(thr)
    c = make_controller("uge", VehicleConfig(), CostConfig(), **{**method_settings("uge", budget, 0), "horizon": 80})
    st = []
    for pose, cm in scenes:
        c.reset()
        for _ in range(5): c.step(pose, cm, goal)
        for _ in range(20):
            t = time.perf_counter(); c.step(pose, cm, goal); st.append(time.perf_counter() - t)
    steps.setdefault(thr, []).append(1e3*np.median(st))
print("step medians", steps)
for k in sorted(times):
    if k[2] == 1 and (k[0], k[1], 2) in times:
        a, b = np.median(times[k])*1e6, np.median(times[(k[0], k[1], 2)])*1e6
        print(f"{k[0]:16s} class {k[1]:2d}: 1 thr {a:8.1f} us  2 thr {b:8.1f} us  x{a/b:.2f}  calls/step {len(times[k])/160:.1f}")
