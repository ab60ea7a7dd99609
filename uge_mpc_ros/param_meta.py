"""Parameter metadata carried by the config dataclass fields (no ROS).

A config field says what it is as a tunable in its own ``field(metadata=...)``:

    v_max: float = field(default=4.0, metadata=param("highest commanded speed (m/s)", unit="m/s",
                                                     range=(0.01, 20.0)))

``ros/params.py`` generates the node's parameter table, the ROS descriptors and the offline
checks from these, and ``uge-mpc param table`` the docs table (docs/parameters.md), so a
description or a range is written once, next to the field it describes. Three kinds:

* :func:`param`: the field is a parameter named ``<group prefix><field>`` (or ``name``);
* :func:`group`: the field holds a nested config whose fields are parameters under ``prefix``;
* :func:`internal`: the field is no parameter (``reason`` says who sets it).

A subclass that redefines a field only to change its default inherits the base field's
metadata (:func:`meta_of` walks the MRO), so e.g. every method's ``include_nominal`` shares one
description.

For a plain config tree (no per-method group, no split field), :func:`flat_settings` lists the
parameters by flat name, :func:`check_setting` checks a value against its type, range and choices,
and :func:`with_settings` returns a copy with some set: the benchmark's ``--set progress.*`` and
the simulator node's parameters use them.
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, fields, replace
from typing import Callable, Mapping, Union, get_type_hints

KEY = "uge_mpc_ros.param"  # the key of the field metadata mapping


@dataclass(frozen=True)
class Param:
    description: str  # "{choices}" is replaced by the choices, joined by ", "
    unit: str = ""
    range: tuple[float, float] | None = None  # inclusive; for int and float fields
    choices: tuple[str, ...] | Callable[[], tuple[str, ...]] | None = None  # for str fields
    rebuild: bool | None = None  # a change builds a new controller; None: the group's
    name: str | None = None  # the parameter's full name when it is not prefix + field name
    parts: tuple["Param", ...] = ()  # a vector field declared as one scalar parameter per component
    per_method: bool = False  # a common controller field named "<method>.<field>" (its default differs)
    read_only: bool = False  # taken at startup (or configure) only
    doc_default: str | None = None  # the docs table's default when the value depends on the machine

    def __post_init__(self) -> None:
        if not self.description.strip():
            raise ValueError("a parameter needs a description")
        if self.range is not None and not (len(self.range) == 2 and self.range[0] <= self.range[1]):
            raise ValueError(f"range {self.range!r} must be (low, high) with low <= high")
        if self.range is not None and self.choices is not None:
            raise ValueError("a parameter has a range or choices, not both")
        if any(p.name is None for p in self.parts):
            raise ValueError("each part of a split parameter needs its own name")

    def choice_list(self) -> tuple[str, ...] | None:
        return self.choices() if callable(self.choices) else self.choices

    def text(self) -> str:
        choices = self.choice_list()
        return self.description.replace("{choices}", ", ".join(choices or ()))


@dataclass(frozen=True)
class Group:
    prefix: str  # prepended to the nested fields' names ("" keeps them at the top level)
    rebuild: bool = False  # default of the nested parameters' ``rebuild``
    per_method: bool = False  # the nested config's type is the selected method's (controllers)


@dataclass(frozen=True)
class Internal:
    reason: str


Meta = Union[Param, Group, Internal]


def param(description: str, *, unit: str = "", range: tuple[float, float] | None = None,
          choices: tuple[str, ...] | Callable[[], tuple[str, ...]] | None = None, rebuild: bool | None = None,
          name: str | None = None, parts: tuple[Param, ...] = (), per_method: bool = False,
          read_only: bool = False, doc_default: str | None = None) -> dict:
    """Metadata of a field that is one parameter (or, with ``parts``, one per component)."""
    return {KEY: Param(description, unit, None if range is None else tuple(range), choices, rebuild, name,
                       tuple(parts), per_method, read_only, doc_default)}


def part(name: str, description: str, *, unit: str = "", range: tuple[float, float] | None = None) -> Param:
    """One component of a split vector field (see ``parts``)."""
    return Param(description, unit, None if range is None else tuple(range), name=name)


def group(prefix: str, *, rebuild: bool = False, per_method: bool = False) -> dict:
    """Metadata of a field holding a nested config."""
    return {KEY: Group(prefix, rebuild, per_method)}


def internal(reason: str) -> dict:
    """Metadata of a field that is no parameter."""
    return {KEY: Internal(reason)}


def meta_of(cls: type, name: str) -> Meta | None:
    """The metadata of field ``name`` of dataclass ``cls``, from the nearest class that has it."""
    for klass in cls.__mro__:
        own = klass.__dict__.get("__dataclass_fields__", {}).get(name)
        if own is not None and KEY in own.metadata:
            return own.metadata[KEY]
    return None


def missing(cls: type) -> list[str]:
    """Fields of ``cls`` without metadata (for the coverage test)."""
    return [f.name for f in fields(cls) if meta_of(cls, f.name) is None]


# -- flat settings of a config tree (the benchmark's --set, the simulator node) ------------------
@dataclass(frozen=True)
class Setting:
    """One parameter of a config tree, by its flat name (``prefix`` + group prefixes + field)."""

    name: str
    path: tuple[str, ...]  # the field names from the root config down to it
    meta: Param
    default: object  # its type is the parameter's (bool, int, float or str)


def flat_settings(cls: type, prefix: str = "") -> dict[str, Setting]:
    """The :func:`param` fields of ``cls`` and of its nested :func:`group` configs, by name.

    For plain trees only: a per-method group or a split vector field is the controller node's
    table (``ros/params.py``) and is refused here."""
    out: dict[str, Setting] = {}
    for f in fields(cls):
        meta = meta_of(cls, f.name)
        if isinstance(meta, Group):
            if meta.per_method:
                raise ValueError(f"{cls.__name__}.{f.name}: a per-method group is not a flat setting")
            nested = get_type_hints(cls)[f.name]
            for name, s in flat_settings(nested, prefix + meta.prefix).items():
                out[name] = Setting(name, (f.name, *s.path), s.meta, s.default)
        elif isinstance(meta, Param):
            if meta.parts:
                raise ValueError(f"{cls.__name__}.{f.name}: a split vector field is not a flat setting")
            name = meta.name if meta.name is not None else prefix + f.name
            default = f.default_factory() if f.default is MISSING else f.default
            out[name] = Setting(name, (f.name,), meta, default)
    return out


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() and abs(value) < 1e15 else f"{value:g}"


def check_setting(setting: Setting, value: object) -> object:
    """``value`` as the setting's type, within its range and choices; else a one-line ValueError
    naming the setting. An int is taken for a float setting; a bool never for a number."""
    kind, name, meta = type(setting.default), setting.name, setting.meta
    if kind is bool:
        ok = isinstance(value, bool)
        expected = "true or false"
    elif kind is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
        expected = "an integer"
    elif kind is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        value = float(value) if ok else value
        expected = "a number"
    else:
        ok = isinstance(value, kind)
        expected = f"a {kind.__name__}"
    if not ok:
        raise ValueError(f"{name}={value!r}: expected {expected}")
    if meta.range is not None and not (meta.range[0] <= value <= meta.range[1]):  # also refuses NaN
        unit = f" {meta.unit}" if meta.unit else ""
        raise ValueError(f"{name}={value!r}{unit} must be in [{_number(meta.range[0])}, {_number(meta.range[1])}]")
    choices = meta.choice_list()
    if choices and value not in choices:
        listed = ", ".join(map(repr, choices[:-1])) + (" or " if len(choices) > 1 else "") + repr(choices[-1])
        raise ValueError(f"{name}={value!r}: use {listed}")
    return value


def with_settings(config: object, values: Mapping[str, object], prefix: str = "") -> object:
    """A copy of dataclass ``config`` with flat-named ``values`` set (each checked by
    :func:`check_setting`, then the configs' own validation on construction). An unknown name is
    refused with the valid ones."""
    table = flat_settings(type(config), prefix)
    unknown = sorted(set(values) - set(table))
    if unknown:
        raise ValueError(f"unknown setting(s) {', '.join(unknown)}; choose from {', '.join(sorted(table))}")
    changes: dict[tuple[str, ...], object] = {table[n].path: check_setting(table[n], v) for n, v in values.items()}
    return _replaced(config, changes)


def _replaced(config: object, changes: Mapping[tuple[str, ...], object]) -> object:
    own = {path[0]: value for path, value in changes.items() if len(path) == 1}
    nested: dict[str, dict[tuple[str, ...], object]] = {}
    for path, value in changes.items():
        if len(path) > 1:
            nested.setdefault(path[0], {})[path[1:]] = value
    for name, sub in nested.items():
        own[name] = _replaced(getattr(config, name), sub)
    return replace(config, **own) if own else config
