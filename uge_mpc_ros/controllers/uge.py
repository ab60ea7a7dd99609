"""UGE-TO (Alg. 1) and UGE-MPC (Alg. 2): uncertainty-guided exploratory trajectory optimisation.

N particles (particle 1 is the nominal itself) are represented as Gaussian trajectory
distributions: noise-free rollout as the mean, covariance propagated through the linearised
motion model (motion_model.py). For K iterations each particle i >= 2 draws M perturbed candidates and keeps the
one whose distribution overlaps least (max summed squared Hellinger distance) with the other
particles of the previous iteration. UGE-MPC then takes the cheapest particle as the nominal
and runs one MPPI update with L samples around it.

The candidates are ranked by -logsumexp_n(log BC_in) over the other particles n: the same
arg-max as sum_n H^2 = sum_n (1 - BC_in), without its saturation at H^2 = 1 in float64.
``selection`` replaces that choice for the equal-budget ablations (same candidates, same
rollouts): "random" keeps a random candidate, "euclidean" the one whose mean trajectory is
farthest (summed Euclidean distance of the positions) from the other particles' means.
"""

from __future__ import annotations

import functools
import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from .. import kernels
from ..costmap import Costmap
from ..gaussian import hellinger_sq, log_det, pairwise_log_bhattacharyya
from .base import Controller, SamplerConfig, _shifted as _shift_rows, mppi_update
from .noise_ahead import NoiseAhead
from .shaped_noise import SHAPES, shaped_noise
from ..param_meta import param

# Diagonal of the process noise Q ([m^2, m^2, rad^2]). Large enough that the H^2 between the
# initial particles stays well below 1 in float64 over 81 steps (median 0.32), so the score is
# informative, while separated particles still reach H^2 ~ 1 (test_uge.py checks both). Against
# diag(0.05, 0.05, 0.002): 38/40 vs 34/40 seeds solve the goal behind the robot at 512
# (docs/algorithms-notes.md).
DEFAULT_Q = (0.2, 0.2, 0.01)
# "hellinger_sum": the ranking before issue 10 (sum H^2, ties at H^2 = 1 broken by the summed
# Bhattacharyya distance), kept so that bags recorded with it replay exactly.
SELECTIONS = ("hellinger", "random", "euclidean", "hellinger_sum")
# Where UGE-MPC's MPPI samples go: "best" (Alg. 2: all around the cheapest particle) or
# "best_and_nominal" (when an explored particle is the cheapest, half of them around it and half
# around the warm start, and the cheaper update wins; docs/algorithms-notes.md, "Loops").
REFINES = ("best", "best_and_nominal")
# Smaller noise draws are made on the calling thread: below ~0.2 ms of drawing, handing a draw to
# the helper thread (queue, wake-up, the GIL) measured no gain (docs/performance.md).
READ_AHEAD_MIN = 16384
# The separation's perturbations (Alg. 1's eta): "method" = the controller's own noise (noise_space,
# noise_std: the paper), or a shape of shaped_noise.py; the final MPPI update keeps the method's.
SEPARATION_NOISES = ("method",) + SHAPES


def _numbers(values) -> bool:
    """``values`` is a sequence of real numbers (not bools, not strings)."""
    try:
        return all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in values)
    except TypeError:
        return False


@functools.lru_cache(maxsize=16)
def _other_particles(n: int) -> np.ndarray:
    """(N-1, 1, N) mask: candidate of particle i+1 vs particle n != i+1 (read-only, cached)."""
    mask = ~np.eye(n, dtype=bool)[1:][:, None, :]
    mask.flags.writeable = False
    return mask


def overlap_score(log_bc: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """-logsumexp over the masked last axis of log BC: larger = less overlap. Monotone in
    sum H^2 (= count - sum BC) but finite and graded where every H^2 rounds to 1."""
    masked = np.where(mask, log_bc, -np.inf)
    top = masked.max(axis=-1, keepdims=True)
    top = np.where(np.isfinite(top), top, 0.0)
    return -(top[..., 0] + np.log(np.exp(masked - top).sum(axis=-1)))


def euclidean_score(c_means: np.ndarray, means: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Summed Euclidean distance between the candidates' mean positions (N-1, M, T+1, 3) and the
    other particles' (N, T+1, 3), over the masked particles: (N-1, M)."""
    diff = c_means[:, :, None, :, :2] - means[None, None, :, :, :2]
    dist = np.sqrt(np.einsum("imntk,imntk->imn", diff, diff))
    return np.where(mask, dist, 0.0).sum(axis=-1)


@dataclass(frozen=True)
class UgeConfig(SamplerConfig):
    num_particles: int = field(default=6, metadata=param("particles N, including the nominal", range=(1, 1000)))
    iterations: int = field(default=8, metadata=param("separation iterations K per cycle", range=(0, 100)))
    # M; 0: the most that fits the budget
    candidates_per_particle: int = field(default=0, metadata=param(
        "candidates per particle and iteration; 0 fits the budget", range=(0, 100000)))
    mppi_samples: int = field(default=126, metadata=param(
        "samples of the final MPPI update around the best particle", unit="samples", range=(1, 100000)))  # L
    process_noise: tuple[float, float, float] = field(default=DEFAULT_Q, metadata=param(
        "diagonal of the process noise Q [m^2, m^2, rad^2] for the covariances", unit="m^2, m^2, rad^2"))
    separation: bool = field(default=True, metadata=param(
        "run the uncertainty-guided separation (False: ablation)"))  # False: the ablation "UGE without separation"
    # Which candidate each particle keeps: "hellinger" (the method), "random" or "euclidean"
    # (equal-budget ablations: the same candidates are rolled out, only the choice differs).
    selection: str = field(default="hellinger", metadata=param(
        "candidate kept per particle: 'hellinger' (the method), 'random' or 'euclidean' (equal-budget ablations), "
        "'hellinger_sum' (the ranking before issue 10)", choices=SELECTIONS))
    # Issue 11 item 1: the last cycle's separated particles, shifted, start the next cycle's
    # separation (instead of fresh perturbations of the nominal): exploration that persists.
    persistent: bool = field(default=False, metadata=param(
        "UGE: the last cycle's separated particles, shifted, start the next separation"))
    refine: str = field(default="best", metadata=param(
        "UGE: MPPI samples around the cheapest particle ('best', Alg. 2) or, when an explored particle is "
        "the cheapest, split with the warm start ('best_and_nominal'; with the geodesic cost)", choices=REFINES))
    # Issues 10/11: white per-step noise rarely makes a sustained full-lock turn (the heading after
    # the horizon follows the mean steering); correlated noise for the separation only.
    separation_noise: str = field(default="method", metadata=param(
        "UGE: shape of the separation's perturbations: 'method' (noise_space and noise_std, the paper), "
        "'control' (i.i.d. per step), 'rate' (random walk ending at its std) or 'lowpass' "
        "(AR(1), correlation time separation_tau)", choices=SEPARATION_NOISES))
    separation_gain: tuple[float, float] = field(default=(1.0, 1.0), metadata=param(
        "UGE: the separation's perturbation std as multiples of noise_std [speed, steering]"))
    separation_tau: float = field(default=1.0, metadata=param(
        "UGE: correlation time of separation_noise=lowpass (s)", unit="s", range=(1e-3, 100.0)))

    @property
    def separation_iterations(self) -> int:
        """K as spent: the ablation without separation runs none (and rolls out no candidate)."""
        return self.iterations if self.separation else 0

    @property
    def candidates(self) -> int:
        if self.candidates_per_particle:
            return self.candidates_per_particle
        spare = self.sample_budget - self.num_particles - self.mppi_samples - 1
        per = self.separation_iterations * (self.num_particles - 1)
        return max(spare // per, 1) if per > 0 else 0

    def rollouts_per_step(self) -> tuple[int, str]:
        n, k, l = self.num_particles, self.separation_iterations, self.mppi_samples
        if self.selection not in SELECTIONS:
            raise ValueError(f"selection={self.selection!r} must be one of {', '.join(SELECTIONS)}")
        if self.refine not in REFINES:
            raise ValueError(f"refine={self.refine!r} must be one of {', '.join(REFINES)}")
        if self.refine == "best_and_nominal" and self.mppi_samples < 2:
            raise ValueError(f"refine=best_and_nominal splits the MPPI samples in two: need mppi_samples >= 2 "
                             f"(got {self.mppi_samples})")
        if n < 2 or k < 0 or l < 1 or self.candidates_per_particle < 0:
            raise ValueError(
                f"need num_particles >= 2 (got {n}), iterations >= 0 (got {k}), mppi_samples >= 1 (got {l})"
            )
        if self.separation_noise not in SEPARATION_NOISES:
            raise ValueError(f"separation_noise={self.separation_noise!r} must be one of {', '.join(SEPARATION_NOISES)}")
        gain, tau = self.separation_gain, self.separation_tau
        if not (_numbers(gain) and len(gain) == 2 and all(math.isfinite(g) and 0 < g <= 100 for g in gain)):
            raise ValueError(f"separation_gain={gain!r} must be two multiples of noise_std in (0, 100]")
        if not (_numbers((tau,)) and math.isfinite(tau) and tau > 0):
            raise ValueError(f"separation_tau={tau!r} must be a positive number of seconds")
        # Below 1e-6 the 3x3 determinants of the kernel's 8-step products leave float64's normal range.
        if len(self.process_noise) != 3 or not all(1e-6 <= q <= 1e3 for q in self.process_noise):
            raise ValueError(f"process_noise={self.process_noise!r} must be three variances in [1e-6, 1e3]")
        m = self.candidates
        used = n + k * (n - 1) * m + l + 1
        return used, f"{n} particles + {k} iterations x {n - 1} particles x {m} candidates + {l} MPPI samples + 1 plan"


class UgeMpc(Controller):
    name = "uge"
    config_type = UgeConfig

    def _reset_method(self) -> None:
        self._q = np.asarray(self.config.process_noise, dtype=float)
        # The random ablation draws its choices from a child generator: the perturbations stay
        # the same stream as Hellinger selection's for the same seed (spawn draws nothing).
        self._select_rng = self.rng.spawn(1)[0]
        self._kept: np.ndarray | None = None  # (N-1, T, 2): last cycle's separated particles

    def select(self, c_means: np.ndarray, c_covs: np.ndarray, means: np.ndarray,
               covs: np.ndarray, c_logdet: np.ndarray | None = None,
               logdet: np.ndarray | None = None) -> np.ndarray:
        """Index (N-1,) of the candidate each particle i >= 2 keeps (``c_logdet`` / ``logdet``:
        the covariances' log dets when the caller has them)."""
        cfg: UgeConfig = self.config
        n, m = means.shape[0], c_means.shape[1]
        mask = _other_particles(n)
        if cfg.selection == "random":
            return self._select_rng.integers(0, m, size=n - 1)
        if cfg.selection == "euclidean":
            return np.argmax(euclidean_score(c_means, means, mask), axis=-1)
        # The masked pairs (a candidate against its own particle) are not computed (skip=1).
        log_bc = pairwise_log_bhattacharyya(c_means, c_covs, means, covs, c_logdet, logdet, skip=1)  # (N-1, M, N)
        if cfg.selection == "hellinger_sum":
            score = np.where(mask, hellinger_sq(log_bc), 0.0).sum(axis=-1)
            tie_break = np.where(mask, -log_bc, 0.0).sum(axis=-1)
            return np.lexsort((tie_break, score), axis=-1)[:, -1]
        return np.argmax(overlap_score(log_bc, mask), axis=-1)

    def _shift_method(self) -> None:
        if self._kept is not None:
            self._kept = _shift_rows(self._kept)

    def distributions(self, state: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Means (B, T+1, 3) and covariances (B, T+1, 6) of controls (B, T, 2)."""
        states = self.rollout(state, controls)
        return states, self.model.covariances(states, controls, self._q)

    def _feasible_distributions(self, state: np.ndarray, controls: np.ndarray, project: bool = True
                                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Counted: (feasible controls, means, covariances, log dets) of controls (B, T, 2), in one
        pass per sample on the truck's model (the values of ``feasible``, ``distributions`` and
        ``log_det``; any other MotionModel takes that path)."""
        fused = getattr(self.model, "feasible_distributions", None)
        if fused is None:
            feasible = self.feasible(controls) if project else controls
            means, covs = self.distributions(state, feasible)
            return feasible, means, covs, log_det(covs)
        self.rollouts += controls.shape[0]
        return fused(state, controls, self._q, self.command_in_effect, project)

    def _read_ahead(self, count: int) -> None:
        """With kernel threads, the next draw of ``count`` variates (the next iteration's
        candidates, or the MPPI samples after the last one) is made on a helper thread while this
        one runs the kernels: the same numbers in the same order (noise_ahead.py), so the plans do
        not change. One draw ahead at most: the helper's work is spread over the iterations."""
        if kernels.get_threads() <= 1 or count < READ_AHEAD_MIN or not self._own_noise():
            return
        if self._noise_ahead is None or self._noise_ahead.rng is not self.rng:
            self._noise_ahead = NoiseAhead(self.rng)
        if self._noise_ahead.idle():
            self._noise_ahead.schedule([count])

    def step_draws(self) -> list[int]:
        """The sizes of one step's standard-normal draws, in order: the initial particles' (unless
        persistent particles replace them), each iteration's candidates, the MPPI samples (one
        draw or, refining two ways, two of the same total)."""
        cfg: UgeConfig = self.config
        per_sample = cfg.horizon * 2
        n, kept = cfg.num_particles, self._kept
        draws = [] if cfg.persistent and kept is not None and kept.shape == (n - 1, cfg.horizon, 2) \
            else [(n - 1) * per_sample]
        draws += [(n - 1) * cfg.candidates * per_sample] * cfg.separation_iterations
        return draws + [cfg.mppi_samples * per_sample]

    def _draw_next_step_ahead(self) -> None:
        """With kernel threads, the next step's noise is drawn on the helper thread between steps
        (in the node, during the rest of the control period; back to back, while this thread
        starts the next step): the same numbers in the same order (noise_ahead.py). Its first draw
        (the initial particles', small) is made here, so that a step that follows at once does not
        find the helper still waking up and take every chunk back."""
        if kernels.get_threads() <= 1 or not self._own_noise():
            return
        draws = self.step_draws()
        if sum(draws) < READ_AHEAD_MIN:
            return
        if self._noise_ahead is None or self._noise_ahead.rng is not self.rng:
            self._noise_ahead = NoiseAhead(self.rng)
        if self._noise_ahead.idle():
            self._noise_ahead.schedule(draws, here=1)

    def _separation_shape(self) -> tuple[str, np.ndarray]:
        """(shape, std) of the separation's perturbations: std = separation_gain x noise_std (the
        progress boost's noise_std included); the defaults are the method's own (shape, std)."""
        cfg: UgeConfig = self.config
        shape = cfg.noise_space if cfg.separation_noise == "method" else cfg.separation_noise
        if tuple(cfg.separation_gain) == (1.0, 1.0):
            return shape, self.noise_std
        return shape, self.noise_std * np.asarray(cfg.separation_gain, dtype=float)

    def separation_noise(self, shape: tuple[int, ...]) -> np.ndarray:
        """Alg. 1's eta (..., T, 2): ``noise`` itself with the default settings (the same call,
        the same stream), else the configured shape of the same standard-normal draw."""
        kind, std = self._separation_shape()
        if kind == self.config.noise_space and std is self.noise_std:
            return self.noise(shape)
        return shaped_noise(self.white_noise(shape), kind, std, self.config.dt, self.config.separation_tau)

    def _candidate_distributions(self, state: np.ndarray, bases: np.ndarray, m: int, next_draw: int
                                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``_feasible_distributions`` of the (G * M, T, 2) candidates ``bases[:, None] +
        noise((G, m))``: on the truck's model with control-space noise the perturbation is
        added inside the one pass (the same values as numpy's ``base + white * std``).
        ``next_draw``: the size of the step's next noise draw, read ahead with threads. The noise
        is the separation's (``separation_noise``)."""
        fused = getattr(self.model, "feasible_distributions", None)
        kind, std = self._separation_shape()
        if fused is None or kind != "control" or not self._own_noise():
            raw = bases[:, None] + self.separation_noise((bases.shape[0], m))
            self._read_ahead(next_draw)
            return self._feasible_distributions(state, raw.reshape((-1,) + bases.shape[1:]))
        white = self.white_noise((bases.shape[0], m))
        self._read_ahead(next_draw)
        self.rollouts += bases.shape[0] * m
        return fused(state, bases, self._q, self.command_in_effect, True, white, std)

    def separate(self, state: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """UGE-TO around ``self.nominal``: particles (N, T, 2), their means and covariances."""
        cfg: UgeConfig = self.config
        n, m, horizon = cfg.num_particles, cfg.candidates, cfg.horizon
        particles = np.empty((n, horizon, 2))
        particles[0] = self.nominal
        if cfg.persistent and self._kept is not None and self._kept.shape == (n - 1, horizon, 2):
            particles[1:] = self.feasible(self._kept)
        else:
            particles[1:] = self.feasible(self.nominal + self.separation_noise((n - 1,)))
        _, means, covs, logdet = self._feasible_distributions(state, particles, project=False)
        if not cfg.separation:
            return particles, means, covs
        rows = np.arange(n - 1)
        per_iteration, mppi = (n - 1) * m * horizon * 2, cfg.mppi_samples * horizon * 2
        for k in range(cfg.iterations):
            next_draw = per_iteration if k + 1 < cfg.iterations else mppi
            cands, c_means, c_covs, c_logdet = self._candidate_distributions(state, particles[1:], m, next_draw)
            cands = cands.reshape(n - 1, m, horizon, 2)
            c_means = c_means.reshape(n - 1, m, -1, 3)
            c_covs = c_covs.reshape(n - 1, m, -1, 6)
            c_logdet = c_logdet.reshape(n - 1, m, -1)
            best = self.select(c_means, c_covs, means, covs, c_logdet, logdet)
            # In place: these arrays are this call's own (the values of concatenating row 0 and the kept rows).
            particles[1:] = cands[rows, best]
            means[1:] = c_means[rows, best]
            covs[1:] = c_covs[rows, best]
            logdet[1:] = c_logdet[rows, best]  # log_det of the new covs
        return particles, means, covs

    def _iterate(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> dict:
        cfg: UgeConfig = self.config
        particles, means, covs = self.separate(state)
        if cfg.persistent:
            self._kept = particles[1:].copy()
        costs = self.evaluate(means, particles, costmap, goal).total
        best = int(np.argmin(costs))
        refined = best
        if cfg.refine == "best_and_nominal" and best != 0:
            out, refined = self._refine_both(state, particles, costs, best, costmap, goal)
        else:
            out = mppi_update(self, state, particles[best], costmap, goal, cfg.mppi_samples,
                              nominal_cost=float(costs[best]))
        self.nominal = self.feasible(out["mean"])
        self._draw_next_step_ahead()
        return {"candidates": means, "candidate_costs": costs, "candidate_covariances": covs,
                "best_particle": best, "refined_particle": refined, "particle_controls": particles}

    def _refine_both(self, state: np.ndarray, particles: np.ndarray, costs: np.ndarray, best: int,
                     costmap: Costmap, goal: np.ndarray) -> tuple[dict, int]:
        """MPPI updates around the cheapest particle and around the warm start (particle 0), the
        samples split between them; the update whose best sample is cheaper wins. A warm start that
        turned bad this cycle (a newly mapped obstacle, a missed goal disk) is then repaired
        locally when a small change suffices, instead of being replaced by a far explored particle
        (a U-turn or a loop) that only happens to be cheaper than the broken warm start."""
        half = self.config.mppi_samples // 2
        around_best = mppi_update(self, state, particles[best], costmap, goal, self.config.mppi_samples - half,
                                  nominal_cost=float(costs[best]))
        around_nominal = mppi_update(self, state, particles[0], costmap, goal, half,
                                     nominal_cost=float(costs[0]))
        if np.min(around_nominal["costs"]) < np.min(around_best["costs"]):
            return around_nominal, 0
        return around_best, best
