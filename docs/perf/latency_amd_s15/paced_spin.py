import sys, time, json
from uge_mpc_ros.bench import latency
mode = sys.argv[1]
if mode == "spin":
    def spin(s):
        end = time.perf_counter() + s
        while time.perf_counter() < end: pass
    orig = latency.Pacer.__init__
    def init(self, period, clock=time.perf_counter, sleep=spin): orig(self, period, clock, spin)
    latency.Pacer.__init__ = init
cfg = latency.LatencyConfig(methods=("uge",), budgets=(512, 2048), repeat=60, period=0.1)
r = latency.run_latency(cfg)
print(mode, {b: round(v["median_ms"], 2) for b, v in r["results"]["uge"].items()})
