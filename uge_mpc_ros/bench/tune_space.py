"""The declared search space of ``uge-mpc tune``: per method, its own knobs, in one table.

Every knob maps onto the controller settings of ``settings.method_settings`` (the ``--set`` keys of
``bench mpc``), so a tuned setting is a plain override dict and runs on the same trial machinery.
Each space contains the method's default setting at the budget (``default_params``): the tuner
evaluates it first, so its best setting is never worse than the default on the training worlds.

UGE's particle / iteration / MPPI split is one categorical of splits that fit the budget exactly
as ``UgeConfig.rollouts_per_step`` spends it: N particles + K iterations x (N - 1) x M candidates
+ L MPPI samples + 1 plan <= budget, with M (candidates per particle) filled from what is left.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from typing import Any

from ..controllers import METHODS, SamplerConfig, make_config
from ..controllers.uge import DEFAULT_Q
from .settings import method_settings

_NOISE_V, _NOISE_STEER = SamplerConfig.noise_std  # the shared sampling-noise defaults (1 m/s, 10 deg)
_TEMPERATURE = SamplerConfig.temperature
_HORIZON = SamplerConfig.horizon


@dataclass(frozen=True)
class Knob:
    """One dimension: ``float`` / ``int`` (``low``..``high``, ``log``) or ``categorical`` (``choices``)."""

    name: str
    kind: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    step: int | None = None
    choices: tuple | None = None

    def suggest(self, trial: Any) -> Any:
        if self.kind == "float":
            return trial.suggest_float(self.name, self.low, self.high, log=self.log)
        if self.kind == "int":
            return trial.suggest_int(self.name, int(self.low), int(self.high), step=self.step or 1)
        return trial.suggest_categorical(self.name, list(self.choices))


def _temperature() -> Knob:
    return Knob("temperature", "float", 1e-4, 1e-1, log=True)


def _horizon() -> Knob:  # 2-6 s at 0.05 s; the default 80 (4 s) is on the grid
    return Knob("horizon", "int", 40, 120, step=10)


def _noise() -> list[Knob]:
    return [Knob("noise_std_v", "float", 0.3, 2.0), Knob("noise_std_steer", "float", 0.05, 0.35)]


def uge_splits(budget: int) -> tuple[str, ...]:
    """Labels ``"N/K/L"`` (particles incl. the nominal / separation iterations / MPPI samples) of the
    splits that fit ``budget`` with at least one candidate per particle, the default split first."""
    default = method_settings("uge", budget)
    labels = [f"{default['num_particles']}/{default['iterations']}/{default['mppi_samples']}"]
    for n in (4, 6, 10):
        for k in (4, 8):
            for frac in (0.125, 0.25, 0.5):
                labels.append(f"{n}/{k}/{max(1, round(budget * frac))}")
    valid = []
    for label in dict.fromkeys(labels):
        n, k, l = _split(label)
        spare = budget - n - l - 1
        if spare >= k * (n - 1):  # M >= 1 candidate per particle and iteration
            valid.append(label)
    return tuple(valid)


def _split(label: str) -> tuple[int, int, int]:
    n, k, l = (int(x) for x in label.split("/"))
    return n, k, l


def space(method: str, budget: int) -> tuple[Knob, ...]:
    """The knobs tuned for ``method`` at ``budget`` (the same horizon and temperature knobs for all)."""
    if method == "uge":
        return (Knob("split", "categorical", choices=uge_splits(budget)), _horizon(),
                Knob("q_scale", "float", 0.1, 10.0, log=True), _temperature())
    if method in ("mppi", "log_mppi"):
        return (_temperature(), *_noise(), _horizon())
    if method == "mog_mppi":
        comps = tuple(c for c in (4, 8, 16, 32) if (budget - 1) // c >= 2)
        return (Knob("num_components", "categorical", choices=comps), _temperature(), *_noise(), _horizon())
    if method == "svmpc":
        parts = tuple(p for p in (8, 16, 32) if (budget - 1 - p) // p >= 2)
        return (Knob("num_particles", "categorical", choices=parts),
                Knob("step_size", "float", 0.1, 10.0, log=True), _temperature(), _horizon())
    raise ValueError(f"unknown method {method!r}; choose from {', '.join(METHODS)}")


def default_params(method: str, budget: int) -> dict:
    """The point of the space that is the method's default setting at ``budget``."""
    settings = method_settings(method, budget)
    config = make_config(method, **settings)
    out: dict = {}
    for knob in space(method, budget):
        if knob.name == "split":
            out["split"] = f"{config.num_particles}/{config.iterations}/{config.mppi_samples}"
        elif knob.name == "q_scale":
            out["q_scale"] = 1.0
        elif knob.name == "noise_std_v":
            out[knob.name] = float(config.noise_std[0])
        elif knob.name == "noise_std_steer":
            out[knob.name] = float(config.noise_std[1])
        else:
            out[knob.name] = getattr(config, knob.name)
    return out


def to_overrides(method: str, params: dict) -> dict:
    """Optuna's parameters -> controller settings (``method_settings`` overrides)."""
    out: dict = {}
    for name, value in params.items():
        if name == "split":
            out["num_particles"], out["iterations"], out["mppi_samples"] = _split(value)
        elif name == "q_scale":
            out["process_noise"] = [q * float(value) for q in DEFAULT_Q]
        elif name in ("noise_std_v", "noise_std_steer"):
            continue
        else:
            out[name] = value
    if "noise_std_v" in params or "noise_std_steer" in params:
        out["noise_std"] = [float(params.get("noise_std_v", _NOISE_V)),
                            float(params.get("noise_std_steer", _NOISE_STEER))]
    return out


def fingerprint(method: str, budget: int) -> str:
    """A digest of the space's declaration: a study written by another space is refused."""
    text = json.dumps([method, budget, [asdict(k) for k in space(method, budget)]], sort_keys=True, default=list)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def contains(method: str, budget: int, params: dict) -> bool:
    """Whether ``params`` is a point of the space (used to enqueue the default)."""
    for knob in space(method, budget):
        v = params.get(knob.name)
        if knob.kind == "categorical":
            if v not in knob.choices:
                return False
        elif v is None or not (knob.low <= v <= knob.high) or (knob.kind == "int" and (v - knob.low) % (knob.step or 1)):
            return False
    return not math.isnan(sum(v for v in params.values() if isinstance(v, (int, float))))
