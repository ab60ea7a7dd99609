"""The five controllers behind one interface, selected by name everywhere (CLI, params, results).

:data:`REGISTRY` is the one list of methods: the controllers, the benchmarks' settings
(``bench/settings.py``) and the node's parameters (``ros/params.py``, from the config fields'
metadata) all read it, so adding a method is its module plus one line here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ..cost import CostConfig
from ..dynamics import VehicleConfig
from ..motion_model import MotionModel
from .base import BudgetError, Controller, Plan, SamplerConfig
from .log_mppi import LogMppi, LogMppiConfig
from .mog_mppi import MogMppi, MogMppiConfig
from .mppi import Mppi, MppiConfig
from .svmpc import Svmpc, SvmpcConfig
from .uge import UgeConfig, UgeMpc


def _fill_budget(budget: int) -> dict:
    return {}  # every group size at its default, sample counts filled from the budget


@dataclass(frozen=True)
class Method:
    controller: type[Controller]
    # The benchmarks' settings at a sample budget (beyond sample_budget and seed): the paper's
    # structure for the method; sample counts left at 0 fill the rest of the budget.
    bench_settings: Callable[[int], dict] = _fill_budget

    @property
    def config(self) -> type[SamplerConfig]:
        return self.controller.config_type


def _uge_bench(budget: int) -> dict:
    # The vehicle default's proportions at small budgets (6 particles, 8 iterations, a quarter of
    # the budget as MPPI samples), 16 particles at the paper's simulation budget (>= 2048).
    if budget >= 2048:
        return {"num_particles": 16, "iterations": 8, "mppi_samples": budget // 4}
    return {"num_particles": 6, "iterations": 8, "mppi_samples": max(1, round(budget * 126 / 512))}


REGISTRY: dict[str, Method] = {
    "mppi": Method(Mppi),
    "log_mppi": Method(LogMppi),
    "mog_mppi": Method(MogMppi, lambda budget: {"num_components": 16}),
    "svmpc": Method(Svmpc, lambda budget: {"num_particles": 16}),
    "uge": Method(UgeMpc, _uge_bench),
}


def methods() -> tuple[str, ...]:
    """The registered method names, in registry order (read at call time)."""
    return tuple(REGISTRY)


def method(name: str) -> Method:
    try:
        return REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown controller {name!r}; choose one of {', '.join(REGISTRY)}") from None


def controller_class(name: str) -> type[Controller]:
    return method(name).controller


def make_config(name: str, **settings) -> SamplerConfig:
    """The validated config of method ``name``; unknown settings are an error, not ignored."""
    config_type = method(name).config
    known = set(config_type.__dataclass_fields__)
    unknown = sorted(set(settings) - known)
    if unknown:
        raise ValueError(f"{name}: unknown setting(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    return config_type(**settings)


def make_controller(name: str, vehicle: VehicleConfig = VehicleConfig(), cost: CostConfig = CostConfig(),
                    model: MotionModel | None = None, **settings) -> Controller:
    """Method ``name`` with its settings; ``model`` replaces the truck's bicycle (motion_model.py)."""
    return controller_class(name)(make_config(name, **settings), vehicle, cost, model)


def __getattr__(name: str):
    # CONTROLLERS and METHODS are views of the registry, computed when read.
    if name == "CONTROLLERS":
        return {n: m.controller for n, m in REGISTRY.items()}
    if name == "METHODS":
        return methods()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BudgetError", "CONTROLLERS", "Controller", "LogMppi", "LogMppiConfig", "METHODS", "Method", "MogMppi",
    "MogMppiConfig", "Mppi", "MppiConfig", "Plan", "REGISTRY", "SamplerConfig", "Svmpc", "SvmpcConfig",
    "UgeConfig", "UgeMpc", "controller_class", "make_config", "make_controller", "method", "methods",
]
