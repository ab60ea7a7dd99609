"""MoG-MPPI: a mixture of Gaussian components, each updated as an MPPI.

Component weights are the log-mean-exp of -J/lambda over its samples; the best component is
executed. Components are independent apart from sharing the warm start. Initial components
cover the control range (``init: range``, the default): the warm start and constant sequences
on a grid of speeds x steering angles; ``init: spread`` draws them from N(nominal, Sigma_u)
instead (the narrow tube issue 10 measured).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..costmap import Costmap
from .base import Controller, SamplerConfig, _shifted, log_mean_exp, softmax_weights
from ..param_meta import param


MOG_INITS = ("range", "spread")


@dataclass(frozen=True)
class MogMppiConfig(SamplerConfig):
    # Each component is an MPPI update; no reference code was found (docs/algorithms-notes.md),
    # so its samples are all perturbed, as pytorch_mppi and Nav2 do.
    include_nominal: bool = False
    num_components: int = field(default=16, metadata=param("mixture components", range=(1, 1000)))
    # 0: fill the budget, (budget - 1) // components
    samples_per_component: int = field(default=0, metadata=param(
        "samples per component; 0 fills the budget", unit="samples", range=(0, 100000)))
    init: str = field(default="range", metadata=param(
        "initial components: 'range' (cover the control range) or 'spread' (N(nominal, Sigma_u))", choices=MOG_INITS))

    @property
    def per_component(self) -> int:
        return self.samples_per_component or (self.sample_budget - 1) // self.num_components

    def rollouts_per_step(self) -> tuple[int, str]:
        if self.init not in MOG_INITS:
            raise ValueError(f"init={self.init!r} must be one of {', '.join(MOG_INITS)}")
        if self.num_components < 1 or self.samples_per_component < 0:
            raise ValueError(f"num_components={self.num_components} must be >= 1, samples >= 0")
        if self.per_component < 1:
            raise ValueError(f"sample_budget={self.sample_budget} leaves no sample for {self.num_components} components")
        c, s = self.num_components, self.per_component
        return c * s + 1, f"{c} components x {s} samples + 1 plan"


def spread_around(controller: Controller, nominal: np.ndarray, count: int) -> np.ndarray:
    """``count`` sequences: the nominal and count - 1 draws from N(nominal, Sigma_u).

    Identical initial components would receive identical updates in expectation (and SVGD
    particles would never repel); drawing them from the sampling distribution breaks the tie.
    """
    out = np.repeat(nominal[None], count, axis=0)
    out[1:] = controller.feasible(nominal + controller.noise((count - 1,)))
    return out


def cover_range(controller: Controller, nominal: np.ndarray, count: int) -> np.ndarray:
    """``count`` sequences: the nominal and count - 1 constant controls on a grid over the
    control range (speeds above the lowest, steering from full left to full right), projected
    onto the actuator limits like every other sequence."""
    out = np.repeat(nominal[None], count, axis=0)
    others = count - 1
    if others < 1:
        return out
    lower, upper = controller.model.lower, controller.model.upper  # the motion model's control range
    v_lo, v_hi, s_lo, s_hi = float(lower[0]), float(upper[0]), float(lower[1]), float(upper[1])
    n_v = max(1, int(math.sqrt(others / 2)))
    n_s = math.ceil(others / n_v)
    speeds = v_lo + (v_hi - v_lo) * np.arange(1, n_v + 1) / n_v  # never standing still
    steers = np.linspace(s_lo, s_hi, n_s) if n_s > 1 else np.zeros(1)
    grid = np.array([(v, s) for v in speeds for s in steers])
    grid = grid[np.round(np.linspace(0, len(grid) - 1, others)).astype(int)]  # drop spread-out extras
    out[1:] = controller.feasible(np.broadcast_to(grid[:, None, :], (others,) + nominal.shape).copy())
    return out


def sample_groups(controller: Controller, means: np.ndarray, per_group: int) -> np.ndarray:
    """Clipped samples (G, S, T, 2) around each of the means (G, T, 2)."""
    noise = controller.noise((means.shape[0], per_group))
    if controller.config.include_nominal:
        noise[:, 0] = 0.0
    return controller.feasible(means[:, None] + noise)


def score_groups(controller: Controller, state: np.ndarray, samples: np.ndarray, costmap: Costmap,
                 goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Roll out and cost (G, S, T, 2) samples: states (G, S, T+1, 3) and costs (G, S)."""
    groups, per_group = samples.shape[:2]
    flat = samples.reshape((groups * per_group,) + samples.shape[2:])
    states = controller.rollout(state, flat)
    costs = controller.evaluate(states, flat, costmap, goal).total
    return states.reshape((groups, per_group) + states.shape[1:]), costs.reshape(groups, per_group)


def best_of_groups(states: np.ndarray, costs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cheapest sample of each group, for drawing."""
    idx = costs.argmin(axis=1)
    rows = np.arange(costs.shape[0])
    return states[rows, idx], costs[rows, idx]


class MogMppi(Controller):
    name = "mog_mppi"
    config_type = MogMppiConfig

    def _reset_method(self) -> None:
        init = cover_range if self.config.init == "range" else spread_around
        self.means = init(self, self.nominal, self.config.num_components)

    def _shift_method(self) -> None:
        self.means = _shifted(self.means)

    def _iterate(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> dict:
        cfg: MogMppiConfig = self.config
        samples = sample_groups(self, self.means, cfg.per_component)
        states, costs = score_groups(self, state, samples, costmap, goal)
        weights = softmax_weights(costs, cfg.temperature, axis=1)
        self.means = self.feasible(np.einsum("gs,gstk->gtk", weights, samples))
        log_weights = log_mean_exp(-(costs - costs.min()) / cfg.temperature, axis=1)
        best = int(np.argmax(log_weights))
        self.nominal = self.means[best].copy()
        drawn, drawn_costs = best_of_groups(states, costs)
        return {"candidates": drawn, "candidate_costs": drawn_costs, "best_component": best}
