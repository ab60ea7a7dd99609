"""Compiled inner loops for the controller's hot path (numba), with numpy fallbacks.

Each kernel fuses work that numpy would spread over many full-size temporaries: the
footprint lookup of every state, and the Bhattacharyya sum of every (candidate, particle) pair.
The numpy implementations in costmap.py / gaussian.py stay the reference; test_kernels.py
checks that both agree. Set UGE_MPC_NO_NUMBA=1 to force the numpy paths.

Threads. The per-sample kernels (rollout, actuator projection, footprint cost, covariance,
pairwise Bhattacharyya) come in two compiled variants of one per-sample body: a plain loop and
a ``prange`` loop over the samples (``parallel=True``). Each sample writes only its own outputs
and no sum runs across samples, so the result is bit-identical for any thread count. The public
functions below (same signatures as before) pick the parallel variant when ``set_threads(n)``
asked for more than one thread, the call's estimated work is big enough to pay for a thread
launch, and (``adaptive``, the default) the parallel variant has measured faster than the plain
one for calls of that kernel and size in this process (docs/performance.md, "Threads").
"""

from __future__ import annotations

import math
import os
import threading
import time
from dataclasses import dataclass, field

import numpy as np

# GNU OpenMP (numba's "omp" threading layer here) spins ~6 ms at every barrier by default (its
# GOMP_SPINCOUNT of 300,000 at ~25 ns a spin on this VM): on a core shared with other processes a
# spinning thread waits for a descheduled one, and a 2-thread step measured 10-20x slower than one
# thread. Sleeping at once (PASSIVE) instead makes every launch wake a halted vCPU (~70-90 us,
# 20 launches a step). So: passive, but spin for DEFAULT_SPINCOUNT (~0.5 ms here: longer than the
# gaps between a step's kernels, mostly 10-600 us, far shorter than the gap between steps); the adaptive
# choice below keeps a loaded machine's launches rare. Read once, when the OpenMP runtime loads
# (numba's first parallel launch); a policy or spin count from the environment is kept as given.
DEFAULT_SPINCOUNT = 20000
if "OMP_WAIT_POLICY" not in os.environ and "GOMP_SPINCOUNT" not in os.environ:
    os.environ["GOMP_SPINCOUNT"] = str(DEFAULT_SPINCOUNT)
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

try:  # numba is optional: without it the numpy paths run (slower, same results)
    if os.environ.get("UGE_MPC_NO_NUMBA"):
        raise ImportError("disabled by UGE_MPC_NO_NUMBA")
    import numba
    from numba import njit, prange

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    numba = None
    HAVE_NUMBA = False
    prange = range

    def njit(*_args, **_kwargs):
        return lambda func: func


# Float division by zero gives inf / NaN instead of raising (numpy's rule): without the
# per-division check LLVM schedules the 3x3 algebra freely (pairwise: 13 % faster). No kernel
# divides by zero on valid input (det > 0 for Q >= 1e-6, wheelbase and rates > 0), so every value
# is the same as under Python's rule.
ERRORS = "numpy"


# -- threads -----------------------------------------------------------------------------------
# A call's work is estimated in microseconds of one thread (per-item costs measured on the
# development machine, 1 thread, each kernel alone; tools/profile_step.py --launches prints the
# estimate of every call of a step). Below MIN_PARALLEL_ITEMS of it a call stays on the calling
# thread: waking the pool's sleeping worker measured ~70-90 us here, so a plan's footprint
# (81 states, ~2 us) never pays for a launch.
MIN_PARALLEL_ITEMS = 32
US_PER_ROLLOUT_STEP = 0.019  # rollout_flat, per sample and model step
US_PER_COVARIANCE_STEP = 0.011  # covariance_recursion
US_PER_PROJECTION_STEP = 0.006  # project_controls
US_PER_PIPELINE_STEP = 0.034  # sample_pipeline with covariances (0.027 without)
US_PER_FOOTPRINT_CIRCLE = 0.009  # footprint_cost_flat, per state and footprint circle
US_PER_PAIR_STEP = 0.0048  # pairwise_log_bc, per (candidate, particle) pair and step (0.0107 before 2026-12-17 s7)
_threads = 1  # what set_threads asked for; the library default is one thread
_pool_pid: int | None = None  # the process that started numba's thread pool
_thread_state = threading.local()  # .threads: what this thread last gave numba.set_num_threads


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, not the machine's core count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def max_threads() -> int:
    """The most threads the kernels can use in this process (numba's pool size)."""
    return int(numba.config.NUMBA_NUM_THREADS) if HAVE_NUMBA else 1


def check_threads(n: object) -> int:
    """``n`` as a thread count: an integer >= 1, else ValueError (bad input, one clear line)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"threads must be an integer >= 1, got {n!r}")
    return int(n)


def set_threads(n: int) -> int:
    """Use ``n`` threads in the kernels of this process; returns the count in effect (``n``
    capped at :func:`max_threads`). Only recorded here: numba's pool is started at the first
    parallel call, so a process that forks workers before then does not fork a live pool."""
    global _threads
    _threads = min(check_threads(n), max_threads())
    return _threads


def get_threads() -> int:
    return _threads


def _parallel(items: float) -> bool:
    """More than one thread asked for, ``items`` (the estimated work, us) worth a launch, and a
    pool usable in this process."""
    global _pool_pid
    if _threads <= 1 or items < MIN_PARALLEL_ITEMS:
        return False
    pid = os.getpid()
    if _pool_pid is None:
        _pool_pid = pid
    elif _pool_pid != pid:
        # Forked from a process whose pool was running: a thread pool does not survive fork()
        # (GNU OpenMP aborts the child), so this process stays on the plain variants (same results).
        return False
    # numba's thread count is per calling thread (a ROS executor thread starts at the default).
    # Remembered per thread: asking numba costs ~10 us a call, ~0.4 ms of a 512-sample step.
    if getattr(_thread_state, "threads", None) != _threads:
        numba.set_num_threads(_threads)
        _thread_state.threads = _threads
    return True


@dataclass
class ClassStats:
    """What AdaptiveChoice knows of one (kernel, size class): per variant (index 0 plain,
    1 parallel) the moving average of seconds per unit of work and how many calls were timed,
    the calls so far, the current re-try interval and the call count at which to re-try next
    (0: not scheduled yet)."""

    rate: list = field(default_factory=lambda: [None, None])
    timed: list = field(default_factory=lambda: [0, 0])
    calls: int = 0
    interval: int = 0
    next_retry: int = 0


class AdaptiveChoice:
    """Plain or parallel variant per kernel and size class (work within a factor of 2): the one
    measured faster per unit of work in this process (a moving average), the other re-tried now
    and then: after ``explore`` calls, then after twice as many each time it loses again (up to
    ``max_explore``), and again after ``explore`` once a re-try beats the variant in use.

    Why: whether a second thread pays depends on the moment, not on the code: on an idle core a
    parallel pairwise kernel at 2048 takes ~0.55x the plain one, but when other processes hold the
    cores the worker waits for one and a launch costs more than the kernel (docs/performance.md).
    Both variants give the same bits, so choosing by the clock changes no result. The first call
    of each variant per class is not counted (it may compile or load the kernel). Re-tries back
    off because on a loaded machine each costs a slow launch."""

    def __init__(self, explore: int = 32, alpha: float = 0.25, clock=time.perf_counter,
                 max_explore: int = 256) -> None:
        self.explore, self.alpha, self.clock, self.max_explore = explore, alpha, clock, max_explore
        self.stats: dict[tuple[str, int], ClassStats] = {}

    def run(self, name: str, work: float, serial, parallel, args: tuple):
        key = (name, max(0, int(work)).bit_length())
        entry = self.stats.get(key)
        if entry is None:
            entry = self.stats[key] = ClassStats(interval=self.explore)
        rate, timed = entry.rate, entry.timed
        entry.calls += 1
        best = retry = None
        if timed[1] < 2:
            use = 1  # the parallel variant first (a warm-up compiles it)
        elif timed[0] < 2:
            use = 0
        else:
            if not entry.next_retry:
                entry.next_retry = entry.calls + entry.interval
            best = use = 1 if rate[1] <= rate[0] else 0
            if entry.calls >= entry.next_retry:
                use, retry = 1 - best, True
        start = self.clock()
        out = (parallel if use else serial)(*args)
        elapsed = (self.clock() - start) / max(work, 1e-9)
        if retry:  # a re-try that beats the variant in use is repeated soon, else later and later
            entry.interval = self.explore if elapsed < rate[best] else min(2 * entry.interval, self.max_explore)
            entry.next_retry = entry.calls + entry.interval
        if timed[use]:
            old = rate[use]
            rate[use] = elapsed if old is None else old + self.alpha * (elapsed - old)
        timed[use] += 1
        return out

    def parallel_share(self) -> dict[tuple[str, int], bool]:
        """Per (kernel, size class) measured on both variants: whether the parallel one is in use."""
        return {k: v.rate[1] <= v.rate[0] for k, v in self.stats.items() if None not in v.rate}


# set_adaptive(False) or UGE_MPC_ADAPTIVE_THREADS=0: the parallel variant whenever _parallel allows it.
adaptive = os.environ.get("UGE_MPC_ADAPTIVE_THREADS", "1").strip() not in ("0", "false", "no", "off")
_choice = AdaptiveChoice()


def set_adaptive(on: bool) -> None:
    """Choose between the variants by measured time (True, the default) or always take the
    parallel one above the work threshold (False; what `--threads` did before)."""
    global adaptive
    adaptive = bool(on)


def _dispatch(name: str, work: float, serial, parallel, *args):
    if not _parallel(work):
        return serial(*args)
    if not adaptive:
        return parallel(*args)
    return _choice.run(name, work, serial, parallel, args)


# -- footprint cost ----------------------------------------------------------------------------
@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _footprint_one(s, states, padded, x0, y0, resolution, offsets, out):
    height = padded.shape[0] - 2
    width = padded.shape[1] - 2
    x = states[s, 0]
    y = states[s, 1]
    c = math.cos(states[s, 2])
    sn = math.sin(states[s, 2])
    best = 0.0
    for k in range(offsets.shape[0]):
        fc = math.floor((x + c * offsets[k] - x0) / resolution)
        fr = math.floor((y + sn * offsets[k] - y0) / resolution)
        # NaN goes to the outside border, like the numpy path.
        if fc != fc:
            fc = -1.0
        if fr != fr:
            fr = -1.0
        col = int(min(max(fc, -1.0), float(width))) + 1
        row = int(min(max(fr, -1.0), float(height))) + 1
        v = padded[row, col]
        if v > best or k == 0:
            best = v
    out[s] = best


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _footprint_serial(states, padded, x0, y0, resolution, offsets, out):
    for s in range(states.shape[0]):
        _footprint_one(s, states, padded, x0, y0, resolution, offsets, out)
    return out


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS, parallel=True)
def _footprint_parallel(states, padded, x0, y0, resolution, offsets, out):
    for s in prange(states.shape[0]):
        _footprint_one(s, states, padded, x0, y0, resolution, offsets, out)
    return out


def footprint_cost_flat(states, padded, x0, y0, resolution, offsets, out):
    """max over circles of padded[row, col] at each circle centre; states (S, 3) -> out (S,)."""
    work = states.shape[0] * offsets.shape[0] * US_PER_FOOTPRINT_CIRCLE
    return _dispatch("footprint", work, _footprint_serial, _footprint_parallel,
                     states, padded, x0, y0, resolution, offsets, out)


# Products of 8 consecutive 3x3 determinants stay far inside float64 range for any
# covariance this controller builds (each det is ~1e-6 .. 1e3), and save 7 of 8 logs.
DET_CHUNK = 8


# -- rollout -----------------------------------------------------------------------------------
@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _rollout_one(b, state, controls, dt, wheelbase, out):
    x, y, th = state[0], state[1], state[2]
    out[b, 0, 0], out[b, 0, 1], out[b, 0, 2] = x, y, th
    for t in range(controls.shape[1]):
        v = controls[b, t, 0]
        vdt = v * dt
        x += vdt * math.cos(th)
        y += vdt * math.sin(th)
        th += v * math.tan(controls[b, t, 1]) * (dt / wheelbase)
        out[b, t + 1, 0], out[b, t + 1, 1], out[b, t + 1, 2] = x, y, th


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _rollout_serial(state, controls, dt, wheelbase, out):
    for b in range(controls.shape[0]):
        _rollout_one(b, state, controls, dt, wheelbase, out)
    return out


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS, parallel=True)
def _rollout_parallel(state, controls, dt, wheelbase, out):
    for b in prange(controls.shape[0]):
        _rollout_one(b, state, controls, dt, wheelbase, out)
    return out


def rollout_flat(state, controls, dt, wheelbase, out):
    """Euler rollout of controls (B, T, 2) from state (3,) into out (B, T+1, 3)."""
    work = controls.shape[0] * controls.shape[1] * US_PER_ROLLOUT_STEP
    return _dispatch("rollout", work, _rollout_serial, _rollout_parallel, state, controls, dt, wheelbase, out)


# -- covariance --------------------------------------------------------------------------------
@njit(inline="always", fastmath=False, error_model=ERRORS)
def _covariance_step(xx, yy, tt, xy, xt, yt, a, c, qx, qy, qth):
    """One step of Sigma' = A Sigma A^T + Q on the six distinct entries (A: the bicycle's
    Jacobian, a = -v dt sin(theta), c = v dt cos(theta)); the one formula both covariance kernels use."""
    return (xx + 2.0 * a * xt + a * a * tt + qx,
            yy + 2.0 * c * yt + c * c * tt + qy,
            tt + qth,
            xy + a * yt + c * xt + a * c * tt,
            xt + a * tt,
            yt + c * tt)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _covariance_one(b, states, controls, dt, qx, qy, qth, out):
    xx, yy, tt, xy, xt, yt = qx, qy, qth, 0.0, 0.0, 0.0
    out[b, 0, 0], out[b, 0, 1], out[b, 0, 2] = xx, yy, tt
    out[b, 0, 3], out[b, 0, 4], out[b, 0, 5] = xy, xt, yt
    for t in range(controls.shape[1]):
        vdt = controls[b, t, 0] * dt
        a = -vdt * math.sin(states[b, t, 2])
        c = vdt * math.cos(states[b, t, 2])
        xx, yy, tt, xy, xt, yt = _covariance_step(xx, yy, tt, xy, xt, yt, a, c, qx, qy, qth)
        out[b, t + 1, 0], out[b, t + 1, 1], out[b, t + 1, 2] = xx, yy, tt
        out[b, t + 1, 3], out[b, t + 1, 4], out[b, t + 1, 5] = xy, xt, yt


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _covariance_serial(states, controls, dt, qx, qy, qth, out):
    for b in range(controls.shape[0]):
        _covariance_one(b, states, controls, dt, qx, qy, qth, out)
    return out


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS, parallel=True)
def _covariance_parallel(states, controls, dt, qx, qy, qth, out):
    for b in prange(controls.shape[0]):
        _covariance_one(b, states, controls, dt, qx, qy, qth, out)
    return out


def covariance_recursion(states, controls, dt, qx, qy, qth, out):
    """Sigma_{t+1} = A_t Sigma_t A_t^T + Q with A_t = I + (a, b, 0)^T e_theta^T, on the six
    entries [xx, yy, tt, xy, xt, yt]: states (B, T+1, 3), controls (B, T, 2) -> out (B, T+1, 6)."""
    work = controls.shape[0] * controls.shape[1] * US_PER_COVARIANCE_STEP
    return _dispatch("covariance", work, _covariance_serial, _covariance_parallel,
                     states, controls, dt, qx, qy, qth, out)


# -- pairwise Bhattacharyya --------------------------------------------------------------------
# Per pair (candidate, particle) the kernel runs two loops over the steps: a branch-free one that
# LLVM vectorises (4 steps per AVX2 instruction: the mean covariance, its cofactors, determinant
# and quadratic form, i.e. every per-step term) and the sequential sum of those terms with one
# log per DET_CHUNK steps, in the order the scalar formula always had (so the same bits: the sum is
# not reassociated, no fused multiply-add). The operands are packed component-major, steps
# contiguous (unit-stride loads), and pre-scaled: 0.5 * (a + b) == 0.5 a + 0.5 b and
# 0.25 * (a + b) == 0.25 a + 0.25 b exactly when the halves are normal numbers (a power-of-two
# scaling commutes with rounding), which _packed_normal checks; inputs outside that range, and
# heading differences beyond the in-range angle wrap, take the scalar formula (_pair_scalar).
PACKED = 10  # rows of a packed trajectory: 0.5 * covariance (6), mean (3), 0.25 * log det
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_WRAP_LIMIT = 2.0 * _TWO_PI  # |pi - dth| below it: the wrap of Python's % without fmod


@njit(inline="always", fastmath=False, error_model=ERRORS)
def _packed_normal(v):
    """v may be halved and summed in place of 0.5 * (a + b): zero or a normal, not huge number."""
    return v == 0.0 or 1e-300 <= abs(v) <= 1e300


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pack_trajectory(means, covs, logdet, out):
    """One trajectory's means (T1, 3), covariances (T1, 6), log dets (T1,) -> out (PACKED, T1);
    False if a value is outside the range where the pre-scaled sums are exact (or not finite)."""
    ok = True
    for t in range(means.shape[0]):
        for k in range(6):
            v = covs[t, k]
            ok &= _packed_normal(v)
            out[k, t] = 0.5 * v
        for k in range(3):
            out[6 + k, t] = means[t, k]
        v = logdet[t]
        ok &= abs(v) <= 1e300
        out[9, t] = 0.25 * v
    return ok


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pack_particles(means, covs, logdet, out):
    ok = True
    for n in range(means.shape[0]):
        ok &= _pack_trajectory(means[n], covs[n], logdet[n], out[n])
    return ok


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pair_terms(a, b, term, dets):
    """Steps of one pair of packed trajectories: term[t] = 1/4 (log|S_a| + log|S_b|) - 1/8 dmu^T
    S^-1 dmu and dets[t] = |S| (S = (S_a + S_b) / 2), each by the scalar formula's expressions.
    Branch-free (vectorised); returns how many steps need the general angle wrap (then the
    caller takes the scalar formula)."""
    bad = 0
    for t in range(a.shape[1]):
        xx = a[0, t] + b[0, t]
        yy = a[1, t] + b[1, t]
        tt = a[2, t] + b[2, t]
        xy = a[3, t] + b[3, t]
        xt = a[4, t] + b[4, t]
        yt = a[5, t] + b[5, t]
        k_xx = yy * tt - yt * yt
        k_yy = xx * tt - xt * xt
        k_tt = xx * yy - xy * xy
        k_xy = xt * yt - xy * tt
        k_xt = xy * yt - xt * yy
        k_yt = xy * xt - xx * yt
        det = xx * k_xx + xy * k_xy + xt * k_xt
        dx = a[6, t] - b[6, t]
        dy = a[7, t] - b[7, t]
        d = a[8, t] - b[8, t]
        # pi - ((pi - d) % 2 pi) as numba computes it (fmod, then + 2 pi if negative) for
        # |pi - d| < 4 pi, where fmod is one exact subtraction (Sterbenz); beyond: counted.
        x = _PI - d
        f = x - _TWO_PI if x >= _TWO_PI else (x + _TWO_PI if x <= -_TWO_PI else x)
        mod = f + _TWO_PI if f < 0.0 else f
        dth = _PI - mod if (d > _PI or d <= -_PI) else d
        bad += 1 if abs(x) >= _WRAP_LIMIT else 0
        quad = (k_xx * dx * dx + k_yy * dy * dy + k_tt * dth * dth
                + 2.0 * (k_xy * dx * dy + k_xt * dx * dth + k_yt * dy * dth)) / det
        term[t] = (a[9, t] + b[9, t]) - 0.125 * quad
        dets[t] = det
    return bad


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pair_sum(term, dets):
    """The scalar formula's sum over steps of _pair_terms' output: the same order, the same logs."""
    total = 0.0
    det_product = 1.0  # one log per DET_CHUNK steps instead of one per step
    for t in range(term.shape[0]):
        total += term[t]
        det_product *= dets[t]
        if t % DET_CHUNK == DET_CHUNK - 1:
            total -= 0.5 * math.log(det_product)
            det_product = 1.0
    return total - 0.5 * math.log(det_product)  # the last, partial chunk


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pair_scalar(g, m, n, c_means, c_covs, c_logdet, means, covs, logdet):
    """log BC of candidate (g, m) and particle n by the scalar formula (any input: the reference)."""
    two_pi = 2.0 * math.pi
    pi = math.pi
    total = 0.0
    det_product = 1.0
    for t in range(c_means.shape[2]):
        xx = 0.5 * (c_covs[g, m, t, 0] + covs[n, t, 0])
        yy = 0.5 * (c_covs[g, m, t, 1] + covs[n, t, 1])
        tt = 0.5 * (c_covs[g, m, t, 2] + covs[n, t, 2])
        xy = 0.5 * (c_covs[g, m, t, 3] + covs[n, t, 3])
        xt = 0.5 * (c_covs[g, m, t, 4] + covs[n, t, 4])
        yt = 0.5 * (c_covs[g, m, t, 5] + covs[n, t, 5])
        k_xx = yy * tt - yt * yt
        k_yy = xx * tt - xt * xt
        k_tt = xx * yy - xy * xy
        k_xy = xt * yt - xy * tt
        k_xt = xy * yt - xt * yy
        k_yt = xy * xt - xx * yt
        det = xx * k_xx + xy * k_xy + xt * k_xt
        dx = c_means[g, m, t, 0] - means[n, t, 0]
        dy = c_means[g, m, t, 1] - means[n, t, 1]
        dth = c_means[g, m, t, 2] - means[n, t, 2]
        if dth > pi or dth <= -pi:
            dth = pi - ((pi - dth) % two_pi)
        quad = (k_xx * dx * dx + k_yy * dy * dy + k_tt * dth * dth
                + 2.0 * (k_xy * dx * dy + k_xt * dx * dth + k_yt * dy * dth)) / det
        total += 0.25 * (c_logdet[g, m, t] + logdet[n, t]) - 0.125 * quad
        det_product *= det
        if t % DET_CHUNK == DET_CHUNK - 1:
            total -= 0.5 * math.log(det_product)
            det_product = 1.0
    return total - 0.5 * math.log(det_product)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pair_row(r, c_means, c_covs, c_logdet, means, covs, logdet, packed, packed_ok, skip, out):
    """Candidate r of the flattened (G, M) grid against every particle: one item of the kernel.
    ``skip`` >= 0: the pairs n == g + skip are not computed (NaN), the caller masks them."""
    cands, steps = c_means.shape[1], c_means.shape[2]
    g = r // cands
    m = r % cands
    own = np.empty((PACKED, steps))
    fast = _pack_trajectory(c_means[g, m], c_covs[g, m], c_logdet[g, m], own) and packed_ok
    term = np.empty(steps)
    dets = np.empty(steps)
    for n in range(means.shape[0]):
        if skip >= 0 and n == g + skip:
            out[g, m, n] = np.nan
        elif fast and _pair_terms(own, packed[n], term, dets) == 0:
            out[g, m, n] = _pair_sum(term, dets)
        else:
            out[g, m, n] = _pair_scalar(g, m, n, c_means, c_covs, c_logdet, means, covs, logdet)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pairs_serial(c_means, c_covs, c_logdet, means, covs, logdet, packed, packed_ok, skip, out):
    for r in range(c_means.shape[0] * c_means.shape[1]):
        _pair_row(r, c_means, c_covs, c_logdet, means, covs, logdet, packed, packed_ok, skip, out)
    return out


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS, parallel=True)
def _pairs_parallel(c_means, c_covs, c_logdet, means, covs, logdet, packed, packed_ok, skip, out):
    for r in prange(c_means.shape[0] * c_means.shape[1]):
        _pair_row(r, c_means, c_covs, c_logdet, means, covs, logdet, packed, packed_ok, skip, out)
    return out


def pairwise_log_bc(c_means, c_covs, c_logdet, means, covs, logdet, out, skip=-1):
    """log BC between every candidate (G, M) and every particle (N,), summed over steps.

    c_means (G, M, T1, 3), c_covs (G, M, T1, 6), c_logdet (G, M, T1); means (N, T1, 3),
    covs (N, T1, 6), logdet (N, T1) -> out (G, M, N). Same formula as gaussian.log_bhattacharyya,
    the same bits as the scalar kernel (_pair_scalar) for every pair.
    ``skip`` >= 0 leaves out (NaN) the pairs n == g + skip: UGE's candidates of particle g + 1
    against that particle itself, which its selection masks (1/N of the work).
    """
    packed = np.empty((means.shape[0], PACKED, means.shape[1]))
    packed_ok = bool(_pack_particles(means, covs, logdet, packed))  # once per call, shared by every candidate
    work = c_means.shape[0] * c_means.shape[1] * means.shape[0] * c_means.shape[2] * US_PER_PAIR_STEP
    return _dispatch("pairwise", work, _pairs_serial, _pairs_parallel,
                     c_means, c_covs, c_logdet, means, covs, logdet, packed, packed_ok, int(skip), out)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def speed_bounds(pv, accel_dv, decel_dv):
    """Speeds reachable from pv in one span: |v| grows by at most accel_dv and shrinks by at most
    decel_dv (the speed changes of accel and decel over the span); crossing zero, the part down
    to 0 uses decel and the rest accel, pro rata of the span."""
    if pv >= 0:
        up = pv + accel_dv
        down = pv - decel_dv
        if down < 0:
            down = -accel_dv * (1.0 - pv / decel_dv)
    else:
        down = pv - accel_dv
        up = pv + decel_dv
        if up > 0:
            up = accel_dv * (1.0 + pv / decel_dv)
    return down, up


# -- actuator projection -----------------------------------------------------------------------
@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _project_one(b, controls, start, hold, rates, step_rates, lower, upper, out):
    horizon = controls.shape[1]
    pv = start[0]
    pd = start[1]
    k = 0
    while k < horizon:
        width = hold if k == 0 else 1
        r = rates if k == 0 else step_rates
        down, up = speed_bounds(pv, r[0], r[1])
        v = min(max(controls[b, k, 0], down), up)
        v = min(max(v, lower[0]), upper[0])
        d = min(max(controls[b, k, 1], pd - r[2]), pd + r[2])
        d = min(max(d, lower[1]), upper[1])
        for j in range(k, min(k + width, horizon)):
            out[b, j, 0] = v
            out[b, j, 1] = d
        pv = v
        pd = d
        k += width


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _project_serial(controls, start, hold, rates, step_rates, lower, upper, out):
    for b in range(controls.shape[0]):
        _project_one(b, controls, start, hold, rates, step_rates, lower, upper, out)
    return out


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS, parallel=True)
def _project_parallel(controls, start, hold, rates, step_rates, lower, upper, out):
    for b in prange(controls.shape[0]):
        _project_one(b, controls, start, hold, rates, step_rates, lower, upper, out)
    return out


def project_controls(controls, start, hold, rates, step_rates, lower, upper, out):
    """First block held, rate limits from ``start``, range limits: see actuator.ActuatorModel.project."""
    work = controls.shape[0] * controls.shape[1] * US_PER_PROJECTION_STEP
    return _dispatch("projection", work, _project_serial, _project_parallel,
                     controls, start, hold, rates, step_rates, lower, upper, out)


# -- fused per-sample pipelines ----------------------------------------------------------------
# The controllers' hot path is projection -> rollout (-> covariance -> determinant) of every
# sample. One pass per sample instead of one kernel each: one thread launch instead of three,
# the samples stay in cache, and the covariance reuses the rollout's sin / cos of the heading.
# Every value is computed by the same expression, in the same order, as in the separate kernels
# above (no fused multiply-add without fastmath), so the results are bit-identical to them
# (test_speed_equivalence.py).
@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _rollout_cov_one(b, state, controls, dt, wheelbase, qx, qy, qth, states, covs, dets):
    """_rollout_one, _covariance_one and gaussian.log_det's determinant of sample b in one loop."""
    x, y, th = state[0], state[1], state[2]
    states[b, 0, 0], states[b, 0, 1], states[b, 0, 2] = x, y, th
    xx, yy, tt, xy, xt, yt = qx, qy, qth, 0.0, 0.0, 0.0
    covs[b, 0, 0], covs[b, 0, 1], covs[b, 0, 2] = xx, yy, tt
    covs[b, 0, 3], covs[b, 0, 4], covs[b, 0, 5] = xy, xt, yt
    dets[b, 0] = xx * (yy * tt - yt * yt) - xy * (xy * tt - yt * xt) + xt * (xy * yt - yy * xt)
    for t in range(controls.shape[1]):
        v = controls[b, t, 0]
        vdt = v * dt
        cos_th = math.cos(th)
        sin_th = math.sin(th)
        x += vdt * cos_th
        y += vdt * sin_th
        th += v * math.tan(controls[b, t, 1]) * (dt / wheelbase)
        states[b, t + 1, 0], states[b, t + 1, 1], states[b, t + 1, 2] = x, y, th
        a = -vdt * sin_th
        c = vdt * cos_th
        xx, yy, tt, xy, xt, yt = _covariance_step(xx, yy, tt, xy, xt, yt, a, c, qx, qy, qth)
        covs[b, t + 1, 0], covs[b, t + 1, 1], covs[b, t + 1, 2] = xx, yy, tt
        covs[b, t + 1, 3], covs[b, t + 1, 4], covs[b, t + 1, 5] = xy, xt, yt
        dets[b, t + 1] = xx * (yy * tt - yt * yt) - xy * (xy * tt - yt * xt) + xt * (xy * yt - yy * xt)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pipeline_one(b, controls, project, start, hold, rates, step_rates, lower, upper, state, dt, wheelbase,
                  covariance, qx, qy, qth, feasible, states, covs, dets, white, std):
    if white.shape[0]:
        # Perturbed: controls (G, T, 2) are the bases, sample b = controls[b // M] + white[b] * std
        # (numpy's ``base + white * std``); projected in place (a step is read before it is written).
        g = b // (white.shape[0] // controls.shape[0])
        for t in range(white.shape[1]):
            feasible[b, t, 0] = controls[g, t, 0] + white[b, t, 0] * std[0]
            feasible[b, t, 1] = controls[g, t, 1] + white[b, t, 1] * std[1]
        _project_one(b, feasible, start, hold, rates, step_rates, lower, upper, feasible)
    elif project:
        _project_one(b, controls, start, hold, rates, step_rates, lower, upper, feasible)
    else:
        for t in range(controls.shape[1]):
            feasible[b, t, 0] = controls[b, t, 0]
            feasible[b, t, 1] = controls[b, t, 1]
    if covariance:
        _rollout_cov_one(b, state, feasible, dt, wheelbase, qx, qy, qth, states, covs, dets)
    else:
        _rollout_one(b, state, feasible, dt, wheelbase, states)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS)
def _pipeline_serial(controls, project, start, hold, rates, step_rates, lower, upper, state, dt, wheelbase,
                     covariance, qx, qy, qth, feasible, states, covs, dets, white, std):
    for b in range(feasible.shape[0]):
        _pipeline_one(b, controls, project, start, hold, rates, step_rates, lower, upper, state, dt, wheelbase,
                      covariance, qx, qy, qth, feasible, states, covs, dets, white, std)


@njit(cache=True, nogil=True, fastmath=False, error_model=ERRORS, parallel=True)
def _pipeline_parallel(controls, project, start, hold, rates, step_rates, lower, upper, state, dt, wheelbase,
                       covariance, qx, qy, qth, feasible, states, covs, dets, white, std):
    for b in prange(feasible.shape[0]):
        _pipeline_one(b, controls, project, start, hold, rates, step_rates, lower, upper, state, dt, wheelbase,
                      covariance, qx, qy, qth, feasible, states, covs, dets, white, std)


def sample_pipeline(controls, project, start, hold, rates, step_rates, lower, upper, state, dt, wheelbase,
                    q, feasible, states, covs=None, dets=None, white=None, std=None):
    """Per sample b of controls (B, T, 2): feasible[b] = its projection (``project``; else a copy),
    states[b] (T+1, 3) its rollout from ``state`` and, when ``covs`` is given, covs[b] (T+1, 6)
    its covariances with Q = diag(q) and dets[b] (T+1,) their determinants. Equal to
    project_controls, rollout_flat, covariance_recursion and gaussian.log_det's determinant.
    With ``white`` (B, T, 2) and ``std`` (2,), controls (G, T, 2) are G bases with B / G samples
    each: sample b is controls[b // (B / G)] + white[b] * std, then projected."""
    covariance = covs is not None
    if not covariance:  # typed placeholders: the kernel does not touch them
        covs = np.empty((0, 0, 6))
        dets = np.empty((0, 0))
    if white is None:
        white, std = np.empty((0, 0, 2)), np.ones(2)
    elif white.shape[0] % controls.shape[0] or white.shape[1:] != controls.shape[1:]:
        raise ValueError(f"white noise {white.shape} does not split over the bases {controls.shape}")
    work = feasible.shape[0] * feasible.shape[1] * US_PER_PIPELINE_STEP
    _dispatch("pipeline" if covariance else "pipeline-states", work, _pipeline_serial, _pipeline_parallel,
              controls, bool(project), start, hold, rates, step_rates, lower, upper, state, float(dt),
              float(wheelbase), covariance, float(q[0]), float(q[1]), float(q[2]), feasible, states, covs, dets,
              white, np.asarray(std, dtype=float))
    return feasible, states, covs, dets


# -- geodesic cost-to-go (one serial search: not parallel) ---------------------------------------
@njit(cache=True, nogil=True, fastmath=False)
def grid_dijkstra(blocked, seed_cells, seed_dist, steps, via, step_cost, out):
    """Shortest path lengths on a flat grid from seeds with initial distances (exact Dijkstra).

    blocked (N,) bool, the grid padded with a blocked border of 2 cells so that no move leaves
    it; seed_cells (S,) flat indices, seed_dist (S,); steps (M,) flat offsets of the moves, via
    (M, 2) the flat offsets of the cells a move passes (both must be free), step_cost (M,);
    out (N,) gets the distance, inf where unreached.

    The queue is a bucket queue (Dial) of width just under the cheapest move: a cell popped from
    the current bucket cannot be improved by another cell of that bucket, so its distance is
    final and no heap is needed (each queue operation O(1) instead of O(log N)).
    """
    n = blocked.shape[0]
    out[:] = np.inf
    if seed_cells.shape[0] == 0:
        return out
    width = step_cost.min() * (1.0 - 1e-9)
    base = seed_dist.min()
    spread = seed_dist.max() - base
    buckets = int(spread / width) + int(n * step_cost.max() / width) + 2
    head = np.full(buckets, -1, dtype=np.int64)
    cap = n * steps.shape[0] + seed_cells.shape[0] + 1
    nxt = np.empty(cap, dtype=np.int64)
    node = np.empty(cap, dtype=np.int64)
    used = 0
    for s in range(seed_cells.shape[0]):
        cell, d = seed_cells[s], seed_dist[s]
        if d < out[cell]:
            out[cell] = d
            b = int((d - base) / width)
            node[used], nxt[used] = cell, head[b]
            head[b] = used
            used += 1
    for b in range(buckets):
        while head[b] >= 0:
            e = head[b]
            head[b] = nxt[e]
            cell = node[e]
            d = out[cell]
            if int((d - base) / width) != b:
                continue  # stale entry: the cell was improved into an earlier bucket
            for m in range(steps.shape[0]):
                target = cell + steps[m]
                if blocked[target] or blocked[cell + via[m, 0]] or blocked[cell + via[m, 1]]:
                    continue
                nd = d + step_cost[m]
                if nd < out[target]:
                    out[target] = nd
                    nb = int((nd - base) / width)
                    node[used], nxt[used] = target, head[nb]
                    head[nb] = used
                    used += 1
    return out


# -- the local map's cleared cells (one serial pass over the beams) ------------------------------
@njit(cache=True, nogil=True, fastmath=False)
def mark_rays(sx, sy, cos, sin, free_len, hit, end_x, end_y, steps, res, origin_col, origin_row, n, touched):
    """Mark (touched, n*n bool, flat row-major) every window cell a ray's samples fall in: beam b
    samples sx + cos[b] * steps[k] for steps[k] <= free_len[b] (none if free_len[b] <= 0), skipping,
    on a return's beam within half a cell of its free length, a sample in the return's own cell.
    The arithmetic of local_map.RollingCostmap._cleared_numpy (the reference), operation for
    operation, so the cells are the same."""
    for b in range(cos.shape[0]):
        free = free_len[b]
        if not free > 0.0:
            continue
        near_end = free - 0.5 * res
        end_col = math.floor(end_x[b] / res)
        end_row = math.floor(end_y[b] / res)
        for k in range(steps.shape[0]):
            s = steps[k]
            if not s <= free:
                break  # steps increase
            fc = math.floor((sx + cos[b] * s) / res)
            fr = math.floor((sy + sin[b] * s) / res)
            if hit[b] and s > near_end and fc == end_col and fr == end_row:
                continue
            col = int(fc) - origin_col
            row = int(fr) - origin_row
            if 0 <= col < n and 0 <= row < n:
                touched[row * n + col] = True
    return touched
