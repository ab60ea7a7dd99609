"""The five controllers behind one interface, selected by name everywhere (CLI, params, results)."""

from __future__ import annotations

from ..cost import CostConfig
from ..dynamics import VehicleConfig
from ..motion_model import MotionModel
from .base import BudgetError, Controller, Plan, SamplerConfig
from .log_mppi import LogMppi, LogMppiConfig
from .mog_mppi import MogMppi, MogMppiConfig
from .mppi import Mppi, MppiConfig
from .svmpc import Svmpc, SvmpcConfig
from .uge import UgeConfig, UgeMpc

CONTROLLERS: dict[str, type[Controller]] = {
    cls.name: cls for cls in (Mppi, LogMppi, MogMppi, Svmpc, UgeMpc)
}
METHODS: tuple[str, ...] = tuple(CONTROLLERS)  # ("mppi", "log_mppi", "mog_mppi", "svmpc", "uge")


def controller_class(name: str) -> type[Controller]:
    try:
        return CONTROLLERS[name]
    except KeyError:
        raise ValueError(f"unknown controller {name!r}; choose one of {', '.join(METHODS)}") from None


def make_config(name: str, **settings) -> SamplerConfig:
    """The validated config of method ``name``; unknown settings are an error, not ignored."""
    config_type = controller_class(name).config_type
    known = set(config_type.__dataclass_fields__)
    unknown = sorted(set(settings) - known)
    if unknown:
        raise ValueError(f"{name}: unknown setting(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    return config_type(**settings)


def make_controller(name: str, vehicle: VehicleConfig = VehicleConfig(), cost: CostConfig = CostConfig(),
                    model: MotionModel | None = None, **settings) -> Controller:
    """Method ``name`` with its settings; ``model`` replaces the truck's bicycle (motion_model.py)."""
    return controller_class(name)(make_config(name, **settings), vehicle, cost, model)


__all__ = [
    "BudgetError", "CONTROLLERS", "Controller", "LogMppi", "LogMppiConfig", "METHODS", "MogMppi",
    "MogMppiConfig", "Mppi", "MppiConfig", "Plan", "SamplerConfig", "Svmpc", "SvmpcConfig",
    "UgeConfig", "UgeMpc", "controller_class", "make_config", "make_controller",
]
