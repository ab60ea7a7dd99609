"""SV-MPC (Lambert et al. 2020): Stein variational gradient descent over control sequences.

Per particle a score-function estimate of grad log E[exp(-J/lambda)] from its own samples (every
sample perturbed, as in the reference code); optionally (``prior: mixture``) the gradient of a
Gaussian-mixture prior centred on the shifted particles of the previous step; an SVGD step with
an RBF kernel (median-heuristic bandwidth) couples the particles. The updated particles are then
rolled out and scored, and the cheapest is executed: the plan is always a sequence whose cost
was evaluated (the reference, lubaroli/dust ``SVMPC.forward``, picks the best particle by its
weight after the SVGD loop).

``prior`` defaults to "none": with one SVGD step per control cycle the particles sit exactly on
the centres of the mixture when its gradient is taken, so it is ~1e-27 of the likelihood's
(issue 10) and does nothing; "mixture" keeps it as an option.

Choices the paper leaves open (documented in docs/algorithms-notes.md):
- everything is computed in whitened coordinates z = u / sigma_u (the gradient is
  preconditioned by Sigma_u), so with one particle and step size 1 the likelihood step is
  exactly the MPPI update;
- the kernel-weighted driving term is normalised by the kernel row sum instead of 1/P, so a
  particle far from the others still takes a full step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..costmap import Costmap
from .base import Controller, SamplerConfig, _shifted, softmax_weights
from .mog_mppi import best_of_groups, sample_groups, score_groups, spread_around
from ..param_meta import param


SVMPC_PRIORS = ("none", "mixture")


@dataclass(frozen=True)
class SvmpcConfig(SamplerConfig):
    # dust's CostLikelihood.sample draws every sample from N(theta_i, Sigma): no unperturbed one.
    include_nominal: bool = False
    num_particles: int = field(default=16, metadata=param("SVGD particles", range=(1, 1000)))
    # 0: fill the budget, (budget - 1 - particles) // particles
    samples_per_particle: int = field(default=0, metadata=param(
        "samples per particle; 0 fills the budget", unit="samples", range=(0, 100000)))
    # epsilon of the SVGD update
    step_size: float = field(default=1.0, metadata=param("SVGD step size epsilon", range=(0.0, 100.0)))
    # "none" | "mixture" (Gaussian mixture on the shifted particles)
    prior: str = field(default="none", metadata=param(
        "SVGD prior: 'none' or 'mixture' (on the shifted particles)", choices=SVMPC_PRIORS))
    # prior component std = scale * sigma_u
    prior_std_scale: float = field(default=1.0, metadata=param(
        "prior component std as a multiple of the sampling noise", range=(1e-06, 100.0)))

    @property
    def per_particle(self) -> int:
        return self.samples_per_particle or (self.sample_budget - 1 - self.num_particles) // self.num_particles

    def rollouts_per_step(self) -> tuple[int, str]:
        if self.num_particles < 1 or self.samples_per_particle < 0:
            raise ValueError(f"num_particles={self.num_particles} must be >= 1, samples >= 0")
        if not (self.step_size > 0 and self.prior_std_scale > 0):
            raise ValueError("step_size and prior_std_scale must be > 0")
        if self.prior not in SVMPC_PRIORS:
            raise ValueError(f"prior={self.prior!r} must be one of {', '.join(SVMPC_PRIORS)}")
        if self.per_particle < 1:
            raise ValueError(f"sample_budget={self.sample_budget} leaves no sample for {self.num_particles} particles")
        p, s = self.num_particles, self.per_particle
        return p * s + p + 1, f"{p} particles x {s} samples + {p} updated particles scored + 1 plan"


def rbf_kernel(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """RBF kernel K (P, P) on flattened particles z (P, D), the differences, and the bandwidth."""
    diff = z[:, None, :] - z[None, :, :]  # diff[i, k] = z_i - z_k
    sq = np.einsum("ikd,ikd->ik", diff, diff)
    count = z.shape[0]
    med = np.median(sq[np.triu_indices(count, 1)]) if count > 1 else 1.0
    bandwidth = max(med / np.log(count + 1.0), 1e-8)
    return np.exp(-sq / bandwidth), diff, bandwidth


class Svmpc(Controller):
    name = "svmpc"
    config_type = SvmpcConfig

    def _reset_method(self) -> None:
        self.particles = spread_around(self, self.nominal, self.config.num_particles)

    def _shift_method(self) -> None:
        self.particles = _shifted(self.particles)

    def _iterate(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> dict:
        cfg: SvmpcConfig = self.config
        count, horizon = cfg.num_particles, cfg.horizon
        samples = sample_groups(self, self.particles, cfg.per_particle)
        states, costs = score_groups(self, state, samples, costmap, goal)

        scale = self.noise_std
        z = (self.particles / scale).reshape(count, -1)
        z_samples = (samples / scale).reshape(count, cfg.per_particle, -1)
        weights = softmax_weights(costs, cfg.temperature, axis=1)
        grad = np.einsum("ps,psd->pd", weights, z_samples) - z
        if cfg.prior == "mixture":
            # Gaussian mixture centred on the particles as they stand before this update (the
            # previous iteration's, shifted in MPC mode), in whitened units.
            var = cfg.prior_std_scale**2
            d_prior = z[None, :, :] - z[:, None, :]  # (P, K, D)
            log_resp = -0.5 * np.einsum("pkd,pkd->pk", d_prior, d_prior) / var
            resp = softmax_weights(-log_resp, 1.0, axis=1)
            grad = grad + np.einsum("pk,pkd->pd", resp, d_prior) / var
        kernel, diff, bandwidth = rbf_kernel(z)
        norm = kernel.sum(axis=0)  # row sums (symmetric kernel)
        drive = kernel.T @ grad
        repulse = 2.0 / bandwidth * np.einsum("ik,ikd->id", kernel, diff)
        z = z + cfg.step_size * (drive + repulse) / norm[:, None]
        self.particles = self.feasible(z.reshape(count, horizon, 2) * scale)

        # Execute an evaluated sequence: roll the updated particles out, keep the cheapest.
        particle_states = self.rollout(state, self.particles)
        particle_costs = self.evaluate(particle_states, self.particles, costmap, goal).total
        best = int(np.argmin(particle_costs))
        self.nominal = self.particles[best].copy()
        drawn, drawn_costs = best_of_groups(states, costs)
        return {"candidates": drawn, "candidate_costs": drawn_costs, "best_particle": best,
                "best_particle_cost": float(particle_costs[best]), "bandwidth": float(bandwidth)}
