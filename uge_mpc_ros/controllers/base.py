"""The interface every controller implements, and what they share.

``optimise`` runs one iteration at a fixed state (trajectory-optimisation mode); ``step``
is an MPC step: one iteration, then the nominal sequence shifts by one control.
"""

from __future__ import annotations

import inspect
import math
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, fields
from typing import ClassVar

import numpy as np

from ..cost import CostConfig, CostResult, trajectory_cost
from ..costmap import Costmap
from ..dynamics import VehicleConfig
from ..heap import keep_freed_memory
from ..motion_model import BicycleActuatorModel, MotionModel
from ..param_meta import internal, param, part

NOISE_SPACES = ("control", "rate")


class BudgetError(ValueError):
    """A configuration would roll out more trajectories per step than ``sample_budget``."""


@dataclass(frozen=True)
class SamplerConfig:
    """Settings every sampling controller has. Subclasses add their own."""

    horizon: int = field(default=80, metadata=param(
        "planning horizon in model steps", unit="steps", range=(2, 400)))  # control steps (4 s at dt = 0.05)
    dt: float = field(default=0.05, metadata=param(
        "model time step of the rollouts (s); the control period may be longer", unit="s", range=(0.005, 1.0),
        name="model_dt"))
    sample_budget: int = field(default=512, metadata=param(
        "rollouts the controller may spend per cycle", unit="rollouts", range=(1, 100000)))
    # lambda of the softmax weights exp(-(J - J_min) / lambda)
    temperature: float = field(default=1e-3, metadata=param(
        "softmax temperature lambda of the sample weights", range=(1e-9, 1e6)))
    # Sigma_u = diag(std^2)
    noise_std: tuple[float, float] = field(default=(1.0, math.radians(10.0)), metadata=param(
        "std of the control perturbations [m/s, rad]",
        parts=(part("noise_std_v", "std of the speed perturbations (m/s)", unit="m/s", range=(1e-6, 20.0)),
        part("noise_std_steer", "std of the steering perturbations (rad)", unit="rad", range=(1e-6, 1.5)))))
    # The unperturbed sequence is one of the weighted samples. Each method's config sets the
    # default its reference code uses (docs/algorithms-notes.md); UGE-MPC keeps this one.
    include_nominal: bool = field(default=True, metadata=param(
        "the unperturbed sequence is one of the weighted samples (default: as the method's reference code does)",
        per_method=True))
    seed: int = field(default=0, metadata=param(
        "seed of the controller's random generator (replay reproduces a run from it)", range=(0, 2**31 - 1)))
    # Model steps per control period: the executed command is held that long, so the first
    # hold_steps controls of a plan are equal (actuator.py); the navigator sets it from its rate.
    hold_steps: int = field(default=2, metadata=internal("the navigator sets it from control_rate and model_dt"))
    # "control": perturbations i.i.d. per step with std noise_std (then projected onto the
    # actuator limits); "rate": a random walk over the steps whose std reaches noise_std at
    # the end of the horizon (docs/algorithms-notes.md compares the two).
    noise_space: str = field(default="control", metadata=param(
        "perturbations i.i.d. per step ('control') or a random walk ('rate')", choices=NOISE_SPACES))

    def __post_init__(self) -> None:
        if not (isinstance(self.horizon, int) and self.horizon >= 2):
            raise ValueError(f"horizon={self.horizon!r} must be an integer >= 2")
        if not (self.dt > 0 and math.isfinite(self.dt)):
            raise ValueError(f"dt={self.dt!r} must be > 0")
        if not (isinstance(self.sample_budget, int) and self.sample_budget >= 1):
            raise ValueError(f"sample_budget={self.sample_budget!r} must be a positive integer")
        if not (self.temperature > 0 and math.isfinite(self.temperature)):
            raise ValueError(f"temperature={self.temperature!r} must be > 0")
        if len(self.noise_std) != 2 or not all(s > 0 and math.isfinite(s) for s in self.noise_std):
            raise ValueError(f"noise_std={self.noise_std!r} must be two positive numbers")
        if not (isinstance(self.hold_steps, int) and 1 <= self.hold_steps <= self.horizon):
            raise ValueError(f"hold_steps={self.hold_steps!r} must be an integer in [1, horizon={self.horizon}]")
        if self.noise_space not in NOISE_SPACES:
            raise ValueError(f"noise_space={self.noise_space!r} must be one of {', '.join(NOISE_SPACES)}")
        used, arithmetic = self.rollouts_per_step()
        if used > self.sample_budget:
            raise BudgetError(
                f"{type(self).__name__}: {arithmetic} = {used} rollouts per step exceeds "
                f"sample_budget={self.sample_budget}"
            )

    def rollouts_per_step(self) -> tuple[int, str]:
        """(count, the arithmetic behind it). The +1 is the nominal rolled out for the plan."""
        raise NotImplementedError

    def replace(self, **changes) -> "SamplerConfig":
        """A validated copy with some fields changed."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return type(self)(**values)


@dataclass
class Plan:
    """What one controller iteration returns."""

    command: np.ndarray  # (2,) [v, delta] to apply now
    controls: np.ndarray  # (T, 2) the nominal sequence after the update (before any shift)
    states: np.ndarray  # (T+1, 3) that nominal rolled out without noise
    cost: float  # J of the nominal
    collided: bool  # the nominal hits an obstacle of the costmap before reaching the goal
    reached: bool  # the nominal enters the goal region before any collision
    rollouts: int  # trajectories rolled through the dynamics in this iteration
    compute_s: float = 0.0
    candidates: np.ndarray | None = None  # (K, T+1, 3) trajectories worth drawing
    candidate_costs: np.ndarray | None = None  # (K,)
    candidate_covariances: np.ndarray | None = None  # (K, T+1, 6) for uncertainty ellipses
    info: dict = field(default_factory=dict)
    cost_terms: dict[str, float] = field(default_factory=dict)  # {term: its share of ``cost``} (cost.py)


class Controller(ABC):
    """Base class: owns the model, the seeded generator, the nominal sequence and the count.

    ``model`` (motion_model.MotionModel) is everything the controller knows of the vehicle:
    rollouts, the feasibility projection and the covariance; default the truck's bicycle with
    its actuator limits, built from ``vehicle`` and the config's dt and hold_steps."""

    name: ClassVar[str]
    config_type: ClassVar[type[SamplerConfig]]

    def __init__(
        self,
        config: SamplerConfig | None = None,
        vehicle: VehicleConfig = VehicleConfig(),
        cost: CostConfig = CostConfig(),
        model: MotionModel | None = None,
    ) -> None:
        config = config if config is not None else self.config_type()
        if not isinstance(config, self.config_type):
            raise TypeError(f"{self.name} needs a {self.config_type.__name__}, got {type(config).__name__}")
        if model is None:
            model = BicycleActuatorModel(vehicle, config.dt, config.hold_steps)
        elif not isinstance(model, MotionModel):
            raise TypeError(f"{self.name}: model {type(model).__name__} lacks the MotionModel methods "
                            "(rollout, project, jacobians, covariances, dt, lower, upper)")
        elif not math.isclose(model.dt, config.dt, rel_tol=1e-12):
            raise ValueError(f"{self.name}: model dt={model.dt} differs from the config's dt={config.dt}")
        keep_freed_memory()  # a step's big temporaries reuse freed heap instead of faulting pages in (heap.py)
        self.config = config
        self.vehicle = vehicle
        self.cost_config = cost
        self.model = model
        self.noise_std = np.asarray(config.noise_std, dtype=float)
        self.rng = np.random.default_rng(config.seed)
        self._noise_ahead = None  # noise_ahead.NoiseAhead while a method draws ahead
        self.rollouts = 0
        # The command the vehicle executes now: every sequence starts from it (actuator.py).
        # The navigator sets it each cycle to the command it last published.
        self.command_in_effect = np.zeros(2)
        # The collision monitor's test for cost.lambda_monitor (cost.MonitorTerm); the navigator
        # sets it from its command stage (None: the monitor is off, the term adds nothing).
        self.stopping_rule = None
        self.nominal = np.zeros((config.horizon, 2))
        self.reset()

    # -- public API ---------------------------------------------------------------------------
    def reset(self, nominal: np.ndarray | None = None, seed: int | None = None) -> None:
        """Start over from a nominal sequence (default: standing still), optionally reseeded."""
        if seed is not None:
            self.rng = np.random.default_rng(seed)
            self._noise_ahead = None  # drawn from the old generator
        if nominal is None:
            nominal = np.zeros((self.config.horizon, 2))
        nominal = np.asarray(nominal, dtype=float)
        if nominal.shape != (self.config.horizon, 2) or not np.isfinite(nominal).all():
            raise ValueError(
                f"nominal must be a finite ({self.config.horizon}, 2) array, got shape {nominal.shape}"
            )
        self.nominal = self.feasible(nominal)
        self._reset_method()

    def optimise(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> Plan:
        """One iteration at ``state`` without shifting (trajectory-optimisation mode)."""
        state = np.asarray(state, dtype=float)
        goal = np.asarray(goal, dtype=float)[:2]
        if state.shape != (3,) or not np.isfinite(state).all():
            raise ValueError(f"state must be 3 finite numbers, got {state!r}")
        if not np.isfinite(goal).all():
            raise ValueError(f"goal must be finite, got {goal!r}")
        start = time.perf_counter()
        self.rollouts = 0
        self.nominal = self.feasible(self.nominal)  # the command in effect may have changed
        info = self._iterate(state, costmap, goal)
        plan = self._plan(state, costmap, goal, info)
        plan.compute_s = time.perf_counter() - start
        return plan

    def step(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> Plan:
        """One MPC step: optimise, then shift the warm start by one control. The returned command
        becomes the command in effect (a caller that publishes something else says so with
        ``set_command_in_effect`` before the next step, as the navigator does)."""
        plan = self.optimise(state, costmap, goal)
        self.command_in_effect = np.asarray(plan.command, dtype=float).copy()
        self.shift()
        return plan

    def shift(self) -> None:
        self.nominal = _shifted(self.nominal)
        self._shift_method()

    # -- for subclasses -----------------------------------------------------------------------
    @abstractmethod
    def _iterate(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray) -> dict:
        """Update ``self.nominal`` (and any method state); return drawing info for the plan."""

    def _reset_method(self) -> None:
        """Reset method-specific state after ``self.nominal`` changed."""

    def _shift_method(self) -> None:
        """Shift method-specific sequences (particles, components)."""

    def set_command_in_effect(self, command: np.ndarray) -> None:
        """The command executing now (2,), the start of every feasible sequence; the warm start
        is re-projected from it, so a plan never assumes a jump the actuators cannot make."""
        command = np.asarray(command, dtype=float)
        if command.shape != (2,) or not np.isfinite(command).all():
            raise ValueError(f"command in effect must be two finite numbers, got {command!r}")
        self.command_in_effect = command.copy()

    def set_speed_cap(self, cap: float | None) -> None:
        """|speed| <= ``cap`` in every sequence of the next steps (the navigator's goal approach
        inside the plan: navigator.goal_approach_in_plan); None: the vehicle's range. Needs a model
        with the truck's actuator projection (a cap of None is accepted by any model)."""
        actuator = getattr(self.model, "actuator", None)
        if actuator is None or not hasattr(actuator, "cap_speed"):
            if cap is not None:
                raise ValueError(f"{self.name}: the motion model {type(self.model).__name__} takes no speed cap")
            return
        actuator.cap_speed(cap)

    def feasible(self, controls: np.ndarray) -> np.ndarray:
        """Project controls (..., T, 2) onto the actuator limits from the command in effect."""
        return self.model.project(controls, self.command_in_effect)

    def noise(self, shape: tuple[int, ...]) -> np.ndarray:
        """Gaussian control perturbations (..., T, 2): i.i.d. per step with std ``noise_std``
        ("control"), or a random walk over the steps ending at that std ("rate")."""
        horizon = self.config.horizon
        white = self.white_noise(shape)
        if self.config.noise_space == "control":
            return white * self.noise_std
        return np.cumsum(white * (self.noise_std / math.sqrt(horizon)), axis=-2)

    def white_noise(self, shape: tuple[int, ...]) -> np.ndarray:
        """The standard normal draw (..., T, 2) behind ``noise``: from the generator, or the same
        numbers from what a method drew ahead of it (noise_ahead.py)."""
        full = shape + (self.config.horizon, 2)
        ahead = self._noise_ahead
        if ahead is not None:
            if ahead.rng is self.rng:
                return ahead.take(math.prod(full)).reshape(full)
            self._noise_ahead = None  # the generator was replaced: what was drawn ahead is void
        return self.rng.standard_normal(full)

    def _own_noise(self) -> bool:
        """``noise`` and ``white_noise`` are the base class's (not scripted on the instance by a test)."""
        return (not {"noise", "white_noise"} & vars(self).keys() and type(self).noise is Controller.noise
                and type(self).white_noise is Controller.white_noise)

    def rollout(self, state: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """Counted rollout of (already clipped) controls (B, T, 2)."""
        self.rollouts += controls.shape[0]
        return self.model.rollout(state, controls)

    def feasible_rollout(self, state: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``feasible(controls)`` and its counted rollout: one pass per sample on the truck's model
        (the same values), the two calls on any other MotionModel."""
        fused = getattr(self.model, "feasible_rollout", None)
        if fused is None:
            feasible = self.feasible(controls)
            return feasible, self.rollout(state, feasible)
        self.rollouts += controls.shape[0]
        return fused(state, controls, self.command_in_effect)

    def evaluate(self, states: np.ndarray, controls: np.ndarray, costmap: Costmap, goal: np.ndarray, *,
                 breakdown: bool = False) -> CostResult:
        """J of a batch (B, T+1, 3) / (B, T, 2). ``breakdown``: keep the per-term parts; only
        ``_plan`` asks for them (once per cycle), never a sample batch, whatever its size. A
        subclass that overrides this takes ``breakdown`` too (checked at class creation)."""
        return trajectory_cost(states, controls, costmap, goal, self.cost_config, self.noise_std,
                               self.command_in_effect, breakdown=breakdown, braking_decel=self.vehicle.max_decel,
                               stopping=self.stopping_rule)

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        override = cls.__dict__.get("evaluate")
        if override is not None and not _takes_keyword(override, "breakdown"):
            raise TypeError(f"{cls.__name__}.evaluate must accept breakdown= (the plan asks for its per-term "
                            "breakdown with it)")

    def _plan(self, state: np.ndarray, costmap: Costmap, goal: np.ndarray, info: dict) -> Plan:
        controls = self.nominal
        states = self.rollout(state, controls[None])
        result = self.evaluate(states, controls[None], costmap, goal, breakdown=True)
        terms = result.breakdown(0) if getattr(result, "parts", None) is not None else {}
        return Plan(
            command=controls[0].copy(),
            controls=controls.copy(),
            states=states[0],
            cost=float(result.total[0]),
            collided=bool(result.collided[0]),
            reached=bool(result.reached[0]),
            cost_terms=terms,
            rollouts=self.rollouts,
            candidates=info.pop("candidates", None),
            candidate_costs=info.pop("candidate_costs", None),
            candidate_covariances=info.pop("candidate_covariances", None),
            info=info,
        )

    def set_progress_boost(self, noise_gain: float = 1.0, geodesic: bool = False) -> None:
        """The navigator's reaction to no progress (progress.py): sampling noise x ``noise_gain``
        and, with ``geodesic``, the geodesic cost-to-go. State changes only when the boost does;
        (1, False) restores the noise and cost the controller had before the first boost, exactly."""
        from dataclasses import replace

        boost = (float(noise_gain), bool(geodesic))
        if not (math.isfinite(boost[0]) and boost[0] > 0):
            raise ValueError(f"noise_gain={noise_gain!r} must be a positive number")
        if boost == getattr(self, "_progress_boost", (1.0, False)):
            return
        if not hasattr(self, "_unboosted"):  # saved at the first boost
            self._unboosted = (self.noise_std.copy(), self.cost_config)
        noise, cost = self._unboosted
        self.noise_std = noise * boost[0] if boost[0] != 1.0 else noise.copy()
        self.cost_config = replace(cost, goal_distance="geodesic") if geodesic else cost
        self._progress_boost = boost


def _takes_keyword(function, name: str) -> bool:
    parameters = inspect.signature(function).parameters.values()
    return any(p.name == name and p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD) or p.kind is p.VAR_KEYWORD
               for p in parameters)


def _shifted(sequence: np.ndarray) -> np.ndarray:
    """Drop the first control along axis -2 and repeat the last one."""
    out = np.empty_like(sequence)
    out[..., :-1, :] = sequence[..., 1:, :]
    out[..., -1, :] = sequence[..., -1, :]
    return out


def softmax_weights(costs: np.ndarray, temperature: float, axis: int = -1) -> np.ndarray:
    """exp(-(J - J_min)/lambda), normalised; infinite costs get weight 0."""
    costs = np.where(np.isfinite(costs), costs, np.inf)
    j_min = np.min(costs, axis=axis, keepdims=True)
    if not np.isfinite(j_min).all():
        raise FloatingPointError("every sample has a non-finite cost")
    w = np.exp(-(costs - j_min) / temperature)
    return w / w.sum(axis=axis, keepdims=True)


def log_mean_exp(values: np.ndarray, axis: int = -1) -> np.ndarray:
    top = values.max(axis=axis, keepdims=True)
    return (top + np.log(np.mean(np.exp(values - top), axis=axis, keepdims=True))).squeeze(axis)


def mppi_update(
    controller: Controller,
    state: np.ndarray,
    mean: np.ndarray,
    costmap: Costmap,
    goal: np.ndarray,
    num_samples: int,
    noise: np.ndarray | None = None,
    nominal_cost: float | None = None,
) -> dict:
    """One MPPI update around ``mean`` (T, 2): returns the new mean and the samples.

    With ``include_nominal`` the unperturbed mean joins the weighted average: rolled out as
    one of the ``num_samples`` unless its cost is already known (``nominal_cost``).
    """
    cfg = controller.config
    if noise is None:
        noise = controller.noise((num_samples,))
    if cfg.include_nominal and nominal_cost is None:
        noise[0] = 0.0
    samples, states = controller.feasible_rollout(state, mean + noise)
    rolled_costs = controller.evaluate(states, samples, costmap, goal).total
    costs = rolled_costs
    if cfg.include_nominal and nominal_cost is not None:
        samples = np.concatenate([mean[None], samples])
        costs = np.concatenate([[nominal_cost], rolled_costs])
    weights = softmax_weights(costs, cfg.temperature)
    new_mean = np.tensordot(weights, samples, axes=1)
    # states / rolled_costs: the trajectories actually rolled out here, for drawing.
    return {"mean": new_mean, "costs": costs, "weights": weights,
            "states": states, "rolled_costs": rolled_costs}
