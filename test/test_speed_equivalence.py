"""The speed work of issue 13 changes no result: fixed-seed UGE-MPC and MPPI steps plan exactly
(bit for bit) what the implementation before it planned, on 1 and 2 threads.

The reference is that implementation, kept here: its per-sample kernels (copied unchanged from
kernels.py before the change: Python's division rule, one kernel per stage) and its controller
code (UGE's separation and selection, the MPPI update: project, then roll out, then log_det in
numpy). The optimised code replaces it with one pass per sample (projection, perturbation,
rollout, covariance and determinant), reused log dets, skipped masked pairs and numpy's division
rule; any change of a last bit anywhere in a plan fails these tests.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from uge_mpc_ros import kernels
from uge_mpc_ros.controllers import make_controller
from uge_mpc_ros.controllers.mppi import Mppi
from uge_mpc_ros.controllers.uge import UgeMpc, overlap_score
from uge_mpc_ros.bench.settings import method_settings
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.gaussian import hellinger_sq, log_det
from uge_mpc_ros.world import World, resolve_world_path

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="the optimised paths are the numba ones")


# -- the kernels before the change (verbatim bodies) ---------------------------------------------
@njit(cache=False, nogil=True, fastmath=False)
def _ref_rollout(state, controls, dt, wheelbase, out):
    for b in range(controls.shape[0]):
        x, y, th = state[0], state[1], state[2]
        out[b, 0, 0], out[b, 0, 1], out[b, 0, 2] = x, y, th
        for t in range(controls.shape[1]):
            v = controls[b, t, 0]
            vdt = v * dt
            x += vdt * math.cos(th)
            y += vdt * math.sin(th)
            th += v * math.tan(controls[b, t, 1]) * (dt / wheelbase)
            out[b, t + 1, 0], out[b, t + 1, 1], out[b, t + 1, 2] = x, y, th
    return out


@njit(cache=False, nogil=True, fastmath=False)
def _ref_covariance(states, controls, dt, qx, qy, qth, out):
    for b in range(controls.shape[0]):
        xx, yy, tt, xy, xt, yt = qx, qy, qth, 0.0, 0.0, 0.0
        out[b, 0, 0], out[b, 0, 1], out[b, 0, 2] = xx, yy, tt
        out[b, 0, 3], out[b, 0, 4], out[b, 0, 5] = xy, xt, yt
        for t in range(controls.shape[1]):
            vdt = controls[b, t, 0] * dt
            a = -vdt * math.sin(states[b, t, 2])
            c = vdt * math.cos(states[b, t, 2])
            xx, yy, xy, xt, yt = (
                xx + 2.0 * a * xt + a * a * tt + qx,
                yy + 2.0 * c * yt + c * c * tt + qy,
                xy + a * yt + c * xt + a * c * tt,
                xt + a * tt,
                yt + c * tt,
            )
            tt = tt + qth
            out[b, t + 1, 0], out[b, t + 1, 1], out[b, t + 1, 2] = xx, yy, tt
            out[b, t + 1, 3], out[b, t + 1, 4], out[b, t + 1, 5] = xy, xt, yt
    return out


@njit(cache=False, nogil=True, fastmath=False)
def _ref_speed_bounds(pv, accel_dv, decel_dv):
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


@njit(cache=False, nogil=True, fastmath=False)
def _ref_project(controls, start, hold, rates, step_rates, lower, upper, out):
    horizon = controls.shape[1]
    for b in range(controls.shape[0]):
        pv = start[0]
        pd = start[1]
        k = 0
        while k < horizon:
            width = hold if k == 0 else 1
            r = rates if k == 0 else step_rates
            down, up = _ref_speed_bounds(pv, r[0], r[1])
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
    return out


@njit(cache=False, nogil=True, fastmath=False)
def _ref_pairs(c_means, c_covs, c_logdet, means, covs, logdet, out):
    cands, steps = c_means.shape[1], c_means.shape[2]
    parts = means.shape[0]
    two_pi = 2.0 * math.pi
    pi = math.pi
    for i in range(c_means.shape[0] * cands * parts):
        g = i // (cands * parts)
        m = (i // parts) % cands
        n = i % parts
        total = 0.0
        det_product = 1.0
        for t in range(steps):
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
            if t % 8 == 7:
                total -= 0.5 * math.log(det_product)
                det_product = 1.0
        out[g, m, n] = total - 0.5 * math.log(det_product)
    return out


# -- the controller code before the change ------------------------------------------------------
class _Reference:
    """The stages as the controllers called them before: project, roll out, covariances, log_det."""

    def feasible(self, controls):
        actuator = self.model.actuator
        controls = np.asarray(controls, dtype=float)
        command = self.command_in_effect
        start = np.clip(np.asarray(command, float), actuator.lower, actuator.upper)
        flat = np.ascontiguousarray(controls.reshape((-1,) + controls.shape[-2:]))
        out = np.empty_like(flat)
        _ref_project(flat, start, actuator.hold, actuator.rates, actuator.step_rates, actuator.lower,
                     actuator.upper, out)
        return out.reshape(controls.shape)

    def noise(self, shape):
        horizon = self.config.horizon
        white = self.rng.standard_normal(shape + (horizon, 2))
        if self.config.noise_space == "control":
            return white * self.noise_std
        return np.cumsum(white * (self.noise_std / math.sqrt(horizon)), axis=-2)

    def rollout(self, state, controls):
        self.rollouts += controls.shape[0]
        controls = np.ascontiguousarray(controls, dtype=float)
        out = np.empty((controls.shape[0], controls.shape[1] + 1, 3))
        return _ref_rollout(np.asarray(state, float), controls, self.model.dt, self.vehicle.wheelbase, out)

    def feasible_rollout(self, state, controls):
        samples = self.feasible(controls)
        return samples, self.rollout(state, samples)


class ReferenceUge(_Reference, UgeMpc):
    def distributions(self, state, controls):
        states = self.rollout(state, controls)
        out = np.empty(states.shape[:-1] + (6,))
        q = self._q
        return states, _ref_covariance(states, np.ascontiguousarray(controls), self.model.dt,
                                       float(q[0]), float(q[1]), float(q[2]), out)

    def select(self, c_means, c_covs, means, covs, c_logdet=None, logdet=None):
        cfg = self.config
        n, m = means.shape[0], c_means.shape[1]
        mask = ~np.eye(n, dtype=bool)[1:][:, None, :]
        if cfg.selection != "hellinger" and cfg.selection != "hellinger_sum":
            return super().select(c_means, c_covs, means, covs)
        out = np.empty(c_means.shape[:2] + (means.shape[0],))
        log_bc = _ref_pairs(np.ascontiguousarray(c_means), np.ascontiguousarray(c_covs), log_det(c_covs),
                            means, covs, log_det(covs), out)
        if cfg.selection == "hellinger_sum":
            score = np.where(mask, hellinger_sq(log_bc), 0.0).sum(axis=-1)
            tie_break = np.where(mask, -log_bc, 0.0).sum(axis=-1)
            return np.lexsort((tie_break, score), axis=-1)[:, -1]
        return np.argmax(overlap_score(log_bc, mask), axis=-1)

    def separate(self, state):
        cfg = self.config
        n, m = cfg.num_particles, cfg.candidates
        particles = np.empty((n, cfg.horizon, 2))
        particles[0] = self.nominal
        if cfg.persistent and self._kept is not None and self._kept.shape == (n - 1, cfg.horizon, 2):
            particles[1:] = self.feasible(self._kept)
        else:
            particles[1:] = self.feasible(self.nominal + self.noise((n - 1,)))
        means, covs = self.distributions(state, particles)
        if not cfg.separation:
            return particles, means, covs
        for _ in range(cfg.iterations):
            cands = self.feasible(particles[1:, None] + self.noise((n - 1, m)))
            c_means, c_covs = self.distributions(state, cands.reshape(-1, cfg.horizon, 2))
            c_means = c_means.reshape(n - 1, m, -1, 3)
            c_covs = c_covs.reshape(n - 1, m, -1, 6)
            best = self.select(c_means, c_covs, means, covs)
            rows = np.arange(n - 1)
            particles[1:] = cands[rows, best]
            means = np.concatenate([means[:1], c_means[rows, best]])
            covs = np.concatenate([covs[:1], c_covs[rows, best]])
        return particles, means, covs


class ReferenceMppi(_Reference, Mppi):
    pass


# -- the comparison -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def cluttered() -> tuple[Costmap, np.ndarray, np.ndarray]:
    world = World.load(resolve_world_path("to_cluttered"))
    return Costmap.from_world(world, VehicleConfig()), np.asarray(world.start, float), np.asarray(world.goals[0], float)


def _uge(budget: int, seed: int, horizon: int) -> UgeMpc:
    return make_controller("uge", VehicleConfig(), CostConfig(),
                           **{**method_settings("uge", budget, seed=seed), "horizon": horizon})


def _run(controller, scene, steps: int = 4) -> list[np.ndarray]:
    """Warm-started MPC steps from a moving command in effect: everything a plan reports."""
    costmap, start, goal = scene
    controller.set_command_in_effect(np.array([1.2, -0.1]))
    out = []
    state = start.copy()
    for _ in range(steps):
        plan = controller.step(state, costmap, goal[:2])
        out += [plan.controls, plan.states, np.array([plan.cost, plan.rollouts]), controller.nominal]
        for extra in (plan.candidates, plan.candidate_costs, plan.candidate_covariances):
            if extra is not None:
                out.append(extra)
        state = plan.states[2]
    # Same draws: the stream continues at the same variate (taken as the controller takes it, so
    # what a threaded controller drew ahead for its next step counts as not yet drawn).
    out.append(controller.white_noise((2,)))
    return out


def _assert_identical(new: list[np.ndarray], old: list[np.ndarray]) -> None:
    assert len(new) == len(old)
    for i, (a, b) in enumerate(zip(new, old)):
        assert a.shape == b.shape, i
        assert np.array_equal(a, b), f"item {i} differs"


UGE_VARIANTS = [
    {},
    {"persistent": True},
    {"refine": "best_and_nominal"},
    {"selection": "hellinger_sum"},
    {"selection": "euclidean"},
    {"noise_space": "rate"},
]


@pytest.fixture(params=[1, 2], ids=["1-thread", "2-threads"])
def thread_count(request, monkeypatch):
    if request.param > kernels.max_threads():
        pytest.skip("numba has one thread only")
    monkeypatch.setattr(kernels, "MIN_PARALLEL_ITEMS", 1)  # the prange variants even for small batches
    kernels.set_threads(request.param)
    yield request.param
    kernels.set_threads(1)


@pytest.mark.parametrize("budget", [512, 2048])
@pytest.mark.parametrize("variant", UGE_VARIANTS, ids=lambda v: ",".join(f"{k}={x}" for k, x in v.items()) or "bench")
def test_uge_plans_are_those_of_the_implementation_before(cluttered, thread_count, budget, variant):
    settings = {**method_settings("uge", budget, seed=7), "horizon": 60, **variant}
    new = make_controller("uge", VehicleConfig(), CostConfig(), **settings)
    old = ReferenceUge(new.config, VehicleConfig(), CostConfig())
    assert type(new) is UgeMpc
    _assert_identical(_run(new, cluttered), _run(old, cluttered))


@pytest.mark.parametrize("vehicle", [VehicleConfig(), VehicleConfig(actuator_limits=False)], ids=["truck", "ideal"])
def test_uge_and_mppi_plans_match_with_either_actuator(cluttered, thread_count, vehicle):
    """The ideal actuator (infinite rates) goes through the same kernels: also unchanged."""
    for method, reference in (("uge", ReferenceUge), ("mppi", ReferenceMppi)):
        new = make_controller(method, vehicle, CostConfig(), **{**method_settings(method, 512, seed=2), "horizon": 50})
        old = reference(new.config, vehicle, CostConfig())
        _assert_identical(_run(new, cluttered), _run(old, cluttered))


def test_the_fast_path_is_the_one_taken(cluttered, monkeypatch):
    """The comparison above compares something: the optimised controller runs the one-pass kernel
    and never the separate stage kernels in its separation."""
    calls = {"pipeline": 0, "stages": 0}
    real = kernels.sample_pipeline
    def counted(name, inner):
        def wrapper(*args, **kwargs):
            calls[name] += 1
            return inner(*args, **kwargs)
        return wrapper

    monkeypatch.setattr(kernels, "sample_pipeline", counted("pipeline", real))
    for name in ("rollout_flat", "covariance_recursion"):
        inner = getattr(kernels, name)
        monkeypatch.setattr(kernels, name, counted("stages", inner))
    controller = _uge(512, seed=1, horizon=40)
    costmap, start, goal = cluttered
    controller.step(start, costmap, goal[:2])
    assert calls["pipeline"] == 1 + 8 + 1  # the particles, 8 iterations of candidates, the MPPI samples
    assert calls["stages"] == 1  # only the plan's own rollout


def test_pipeline_kernel_equals_the_stage_kernels_it_replaces():
    """Per sample, on random controls with NaN-free extremes: projection, rollout, covariance and
    determinant of the one-pass kernel are the old kernels' bits; the perturbed form equals
    numpy's base + white * std."""
    rng = np.random.default_rng(4)
    vehicle = VehicleConfig()
    controller = make_controller("uge", vehicle, CostConfig(), horizon=30, seed=0)
    model, actuator = controller.model, controller.model.actuator
    bases = rng.normal([1.5, 0.0], [2.0, 0.6], size=(7, 30, 2))
    white = rng.standard_normal((7, 5, 30, 2))
    std = np.array([1.3, 0.21])
    q = np.array([0.2, 0.2, 0.01])
    command = np.array([2.5, 0.3])
    state = np.array([0.4, -1.0, 2.9])
    feasible, means, covs, logdet = model.feasible_distributions(state, bases, q, command, True, white, std)
    raw = (bases[:, None] + white * std).reshape(-1, 30, 2)
    start = np.clip(command, actuator.lower, actuator.upper)
    ref_feasible = _ref_project(raw, start, actuator.hold, actuator.rates, actuator.step_rates, actuator.lower,
                                actuator.upper, np.empty_like(raw))
    ref_means = _ref_rollout(state, ref_feasible, model.dt, vehicle.wheelbase, np.empty((35, 31, 3)))
    ref_covs = _ref_covariance(ref_means, ref_feasible, model.dt, *q, np.empty((35, 31, 6)))
    for new, old in ((feasible, ref_feasible), (means, ref_means), (covs, ref_covs), (logdet, log_det(ref_covs))):
        assert np.array_equal(new, old)
    # The unperturbed form, with and without the projection.
    for project in (True, False):
        f2, m2, c2, l2 = model.feasible_distributions(state, raw, q, command, project)
        expected = ref_feasible if project else raw
        assert np.array_equal(f2, expected)
        assert np.array_equal(m2, _ref_rollout(state, expected, model.dt, vehicle.wheelbase, np.empty((35, 31, 3))))


def test_pairs_left_out_are_exactly_the_masked_ones():
    """skip=1 leaves out (NaN) the candidate-vs-own-particle pairs only; every other pair is the old
    kernel's value, and the selection does not change."""
    rng = np.random.default_rng(8)
    controller = make_controller("uge", VehicleConfig(), CostConfig(), horizon=24, seed=0)
    n, m = 5, 4
    controls = controller.model.clip(rng.normal([1.5, 0.0], [1.0, 0.4], size=(n + (n - 1) * m, 24, 2)))
    states, covs = controller.distributions(np.zeros(3), controls)
    means, c_means = states[:n], states[n:].reshape(n - 1, m, 25, 3)
    p_covs, c_covs = covs[:n], covs[n:].reshape(n - 1, m, 25, 6)
    from uge_mpc_ros.gaussian import pairwise_log_bhattacharyya

    skipped = pairwise_log_bhattacharyya(c_means, c_covs, means, p_covs, skip=1)
    full = _ref_pairs(c_means, c_covs, log_det(c_covs), means, p_covs, log_det(p_covs), np.empty((n - 1, m, n)))
    own = np.zeros((n - 1, m, n), dtype=bool)
    for g in range(n - 1):
        own[g, :, g + 1] = True
    assert np.isnan(skipped[own]).all() and np.isfinite(skipped[~own]).all()
    assert np.array_equal(skipped[~own], full[~own])
    assert np.array_equal(pairwise_log_bhattacharyya(c_means, c_covs, means, p_covs), full)
    assert np.array_equal(controller.select(c_means, c_covs, means, p_covs),
                          np.argmax(overlap_score(full, ~own), axis=-1))


def test_noise_drawn_ahead_is_the_generators_own_stream():
    """Whatever the chunks and the takes, the read-ahead hands out the generator's stream in order,
    and beyond what was scheduled it draws directly (same numbers again)."""
    from uge_mpc_ros.controllers.noise_ahead import NoiseAhead

    ahead = NoiseAhead(np.random.default_rng(21))
    ahead.schedule([5, 7, 0, 3])
    taken = [ahead.take(k) for k in (4, 8, 5)]  # across chunk borders; the last one past the end
    assert ahead.idle()
    expected = np.random.default_rng(21).standard_normal(17)
    assert np.array_equal(np.concatenate(taken), expected)
    exact = NoiseAhead(np.random.default_rng(3))
    exact.schedule([6])
    assert np.array_equal(exact.take(6), np.random.default_rng(3).standard_normal(6))


def test_a_threaded_uge_step_draws_its_noise_ahead_and_consumes_exactly_it(cluttered, monkeypatch):
    """With 2 threads the first step's helper draws every noise chunk but the first iteration's,
    one ahead of its use; at the end of each step it draws the next step's chunks, which that step
    consumes instead of drawing (the comparison with the reference above covers the numbers); a
    reseed drops the read-ahead."""
    import threading

    from uge_mpc_ros.controllers import noise_ahead, uge

    if kernels.max_threads() < 2:
        pytest.skip("numba has one thread only")
    drawn = []
    real = noise_ahead.NoiseAhead.schedule
    def recorded(self, counts, here=0):
        drawn.append((list(counts), here))
        return real(self, counts, here)

    monkeypatch.setattr(noise_ahead.NoiseAhead, "schedule", recorded)
    kernels.set_threads(2)
    try:
        controller = _uge(2048, seed=1, horizon=80)
        costmap, start, goal = cluttered
        controller.step(start, costmap, goal[:2])
        noise_ahead._drain_before_fork()  # the helper done: the next step takes no chunk back
        controller.step(start, costmap, goal[:2])
        small = _uge(512, seed=1, horizon=40)
        small.step(start, costmap, goal[:2])  # per draw below READ_AHEAD_MIN, per step above it
    finally:
        kernels.set_threads(1)
    cfg, small_cfg = controller.config, small.config
    chunk = (cfg.num_particles - 1) * cfg.candidates * 80 * 2
    next_step = [(cfg.num_particles - 1) * 160] + [chunk] * cfg.iterations + [cfg.mppi_samples * 160]
    small_step = ([(small_cfg.num_particles - 1) * 80] + [(small_cfg.num_particles - 1) * small_cfg.candidates * 80]
                  * small_cfg.iterations + [small_cfg.mppi_samples * 80])
    assert small_step[1] < uge.READ_AHEAD_MIN <= sum(small_step) and chunk >= uge.READ_AHEAD_MIN
    assert controller.step_draws() == next_step and small.step_draws() == small_step
    one_ahead = [([chunk], 0)] * (cfg.iterations - 1) + [([cfg.mppi_samples * 160], 0)]
    assert drawn == one_ahead + [(next_step, 1), (next_step, 1), (small_step, 1)]  # the first draw here
    assert not controller._noise_ahead.idle()  # the third step's noise, drawn ahead
    assert any(t.name.startswith("uge-noise-ahead") for t in threading.enumerate())
    controller.reset(seed=4)
    assert controller._noise_ahead is None


def _blocked_helper():
    """Occupy the read-ahead's one helper thread until the returned event is set."""
    import threading

    from uge_mpc_ros.controllers import noise_ahead

    release = threading.Event()
    blocker = noise_ahead._executor().submit(release.wait, 30.0)
    return release, blocker


def test_a_take_never_waits_for_chunks_the_helper_has_not_started():
    """The helper busy elsewhere: the take withdraws the queued chunks and draws them itself,
    in the stream's order, without waiting."""
    from uge_mpc_ros.controllers.noise_ahead import NoiseAhead

    release, blocker = _blocked_helper()
    try:
        ahead = NoiseAhead(np.random.default_rng(5))
        ahead.schedule([4, 6, 3])
        taken = [ahead.take(k) for k in (5, 8)]
        assert not blocker.done()  # the take did not wait for the helper
        assert ahead.idle()
        ahead.schedule([3, 4], here=1)  # the first chunk drawn on this thread, the second queued
        assert ahead._chunks[0].done() and not ahead._chunks[1].done()
        taken.append(ahead.take(7))
        assert not blocker.done() and ahead.idle()
    finally:
        release.set()
    assert np.array_equal(np.concatenate(taken), np.random.default_rng(5).standard_normal(20))


def test_a_fork_waits_for_the_chunks_being_drawn():
    """A child forked while the helper has chunks queued inherits them drawn (its copy of the
    helper thread does not exist); the child takes the generator's stream from them."""
    import os
    import threading

    from uge_mpc_ros.controllers.noise_ahead import NoiseAhead

    release, _ = _blocked_helper()
    ahead = NoiseAhead(np.random.default_rng(8))
    ahead.schedule([5, 5])
    threading.Timer(0.3, release.set).start()  # the fork's wait ends when the helper is free
    pid = os.fork()
    if pid == 0:  # the child: exit code 0 only if the chunks arrived drawn and in order
        ok = all(f.done() for f in ahead._chunks)
        ok = ok and np.array_equal(ahead.take(10), np.random.default_rng(8).standard_normal(10))
        os._exit(0 if ok else 1)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
