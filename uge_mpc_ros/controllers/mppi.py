"""MPPI (Williams et al.): Gaussian perturbations around the nominal, softmax-weighted average."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..costmap import Costmap
from .base import Controller, SamplerConfig, mppi_update
from ..param_meta import param

# Trajectories drawn for visualisation: the cheapest few, not all of them.
DRAWN = 32


@dataclass(frozen=True)
class MppiConfig(SamplerConfig):
    # pytorch_mppi (MPPI._compute_total_cost_batch) and Nav2 (NoiseGenerator::setNoisedControls)
    # perturb every sample; neither averages the unperturbed mean with them.
    include_nominal: bool = False
    # 0: the whole budget minus the plan rollout
    num_samples: int = field(default=0, metadata=param(
        "MPPI samples per cycle; 0 fills the budget", unit="samples", range=(0, 100000)))

    @property
    def samples(self) -> int:
        return self.num_samples or self.sample_budget - 1

    def rollouts_per_step(self) -> tuple[int, str]:
        if self.num_samples < 0:
            raise ValueError(f"num_samples={self.num_samples} must be >= 0")
        return self.samples + 1, f"{self.samples} samples + 1 plan"


class Mppi(Controller):
    name = "mppi"
    config_type = MppiConfig

    def sample_noise(self, count: int) -> np.ndarray:
        return self.noise((count,))

    def _iterate(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> dict:
        cfg: MppiConfig = self.config
        out = mppi_update(self, state, self.nominal, costmap, goal, cfg.samples, self.sample_noise(cfg.samples))
        self.nominal = self.feasible(out["mean"])
        order = np.argsort(out["rolled_costs"])[:DRAWN]
        return {"candidates": out["states"][order], "candidate_costs": out["rolled_costs"][order],
                "best_sample_cost": float(out["rolled_costs"].min())}
