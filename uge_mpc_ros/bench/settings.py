"""Per-method controller settings for a given sample budget: the one place the benchmarks
take them from, recorded with every result so a table says what produced it.

The same rule for every method: the paper's structure (16 MoG components, 16 SV-MPC particles,
MPPI / log-MPPI spend everything on samples), the per-group sample counts filled automatically
from the budget. UGE keeps the vehicle default's proportions at small budgets (6 particles,
8 separation iterations, a quarter of the budget as MPPI samples) and 16 particles at >= 2048,
the budget of the paper's simulation benchmarks. Each method's rule is its line in the method
registry (``controllers.REGISTRY``). See docs/results.md for the measurements.
"""

from __future__ import annotations

from dataclasses import fields

from ..controllers import REGISTRY, make_config, method as registered


def method_settings(method: str, budget: int, seed: int = 0, overrides: dict | None = None) -> dict:
    """Keyword settings for ``make_controller(method, ...)`` at ``budget`` rollouts per step.

    ``overrides`` (the benchmarks' ``--set``) replace settings for every method alike, which
    is how the tuning study changes one knob for all methods at once; a key ``METHOD.KEY``
    (``uge.selection``, ``mppi.include_nominal``) changes that method only. Every other
    setting is the method's config default, which is its reference implementation's
    (docs/algorithms-notes.md)."""
    if method not in REGISTRY:
        raise ValueError(f"unknown method {method!r}; choose from {', '.join(REGISTRY)}")
    settings: dict = {"sample_budget": int(budget), "seed": int(seed)}
    settings.update(registered(method).bench_settings(int(budget)))
    for key, value in (overrides or {}).items():
        target, dot, name = key.partition(".")
        if dot:
            if target not in REGISTRY:
                raise ValueError(f"--set {key}: {target!r} is not a method; choose from {', '.join(REGISTRY)}")
            if name not in registered(target).config.__dataclass_fields__:
                # checked even when that method is not run: a typo must not pass silently
                raise ValueError(f"--set {key}: {target} has no setting {name!r}")
            if target != method:
                continue
            key = name
        settings[key] = tuple(value) if isinstance(value, list) else value
    make_config(method, **settings)  # validate now: a bad budget fails before any trial runs
    return settings


def describe(method: str, budget: int, overrides: dict | None = None) -> dict:
    """Settings plus the rollout arithmetic, for results.json; ``config`` is every field the
    method ran with (defaults included), so a table records e.g. its include_nominal."""
    settings = method_settings(method, budget, overrides=overrides)
    config = make_config(method, **settings)
    used, arithmetic = config.rollouts_per_step()
    settings.pop("seed")
    plain = lambda v: list(v) if isinstance(v, tuple) else v  # noqa: E731 (JSON has no tuples)
    settings = {k: plain(v) for k, v in settings.items()}
    full = {f.name: plain(getattr(config, f.name)) for f in fields(config) if f.name != "seed"}
    return {"settings": settings, "config": full, "rollouts_per_step": used, "arithmetic": arithmetic}


def parse_overrides(items: list[str] | None) -> dict:
    """``["temperature=0.01", "noise_std=[1.0, 0.35]"]`` -> dict (values parsed as YAML)."""
    import yaml

    out: dict = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ValueError(f"--set {item!r}: expected KEY=VALUE")
        try:
            out[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ValueError(f"--set {item!r}: cannot parse the value ({exc})") from exc
    return out
