"""``uge-mpc bench mpc --set progress.<field>=V``: the settable names, types and ranges come from
the progress config's field metadata (param_meta.flat_settings), not from a list in bench."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import pytest

from uge_mpc_ros import cli
from uge_mpc_ros.bench import mpc
from uge_mpc_ros.navigator import NavigatorConfig
from uge_mpc_ros.param_meta import (Param, check_setting, flat_settings, group, meta_of, param,
                                    with_settings)
from uge_mpc_ros.progress import ProgressConfig


def _in_range_non_default(f) -> object:
    meta = meta_of(ProgressConfig, f.name)
    if isinstance(f.default, bool):
        return not f.default
    low, high = meta.range
    return low + 0.5 * (high - low)  # differs from every default


def test_every_progress_field_is_routed_to_the_navigator_under_the_groups_prefix():
    prefix = meta_of(NavigatorConfig, "progress").prefix
    assert prefix == "progress."
    values = {prefix + f.name: _in_range_non_default(f) for f in fields(ProgressConfig)}
    controller, progress = mpc.split_overrides({**values, "temperature": 0.01})
    assert controller == {"temperature": 0.01}
    for f in fields(ProgressConfig):
        assert getattr(progress, f.name) == values[prefix + f.name] != f.default, f.name
    spec = mpc.specs(mpc.MpcBenchConfig(worlds=("mpc_3",), methods=("mppi",), runs=1, budget=64, overrides=values))[0]
    assert mpc.trial_setup(spec)[0].settings.navigator.progress == progress


def test_a_new_progress_field_is_settable_without_editing_bench(monkeypatch):
    @dataclass(frozen=True)
    class Extended(ProgressConfig):
        window_growth: float = field(default=1.0, metadata=param("a field bench has never heard of", range=(1.0, 5.0)))
        strategy: str = field(default="wait", metadata=param("a text field", choices=("wait", "wiggle")))
        retries: int = field(default=1, metadata=param("an integer field", range=(0, 3)))

    monkeypatch.setattr(mpc, "ProgressConfig", Extended)
    _, progress = mpc.split_overrides({"progress.window_growth": 2, "progress.time_allowance": 4.0,
                                       "progress.strategy": "wiggle", "progress.retries": 3})
    assert isinstance(progress, Extended)
    assert (progress.window_growth, progress.time_allowance, progress.strategy, progress.retries) == (2.0, 4.0,
                                                                                                    "wiggle", 3)
    assert isinstance(progress.window_growth, float)  # the YAML integer taken as the field's float
    for bad, message in (({"progress.window_growth": 6.0}, r"progress.window_growth=6.0 must be in \[1, 5\]"),
                         ({"progress.strategy": "run"}, "progress.strategy='run': use 'wait' or 'wiggle'"),
                         ({"progress.retries": 1.5}, "progress.retries=1.5: expected an integer")):
        with pytest.raises(ValueError, match=message):
            mpc.split_overrides(bad)


@pytest.mark.parametrize("value, message", [
    (0.05, r"--set: progress.time_allowance=0.05 s must be in \[0.1, 600\]"),
    (float("nan"), r"--set: progress.time_allowance=nan s must be in \[0.1, 600\]"),
    ("soon", r"--set: progress.time_allowance='soon': expected a number"),
    (True, r"--set: progress.time_allowance=True: expected a number"),
])
def test_bad_progress_values_are_refused_with_the_metadata_range(value, message):
    with pytest.raises(ValueError, match=message):
        mpc.split_overrides({"progress.time_allowance": value})


def test_an_unknown_progress_key_exits_2_with_one_line_naming_the_valid_keys(tmp_path, capsys):
    code = cli.main(["bench", "mpc", "--worlds", "mpc_3", "--methods", "mppi", "--runs", "1", "--budget", "64",
                     "--out", str(tmp_path / "out"), "--set", "progress.time_allowence=5"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "progress.time_allowence" in err
    valid = sorted("progress." + f.name for f in fields(ProgressConfig))
    assert err.rstrip().endswith("choose from " + ", ".join(valid))
    assert not (tmp_path / "out").exists()  # refused before any trial ran


# -- the helpers themselves ------------------------------------------------------------------------
@dataclass(frozen=True)
class _Inner:
    rate: float = field(default=10.0, metadata=param("rate", unit="Hz", range=(0.1, 100.0)))
    mode: str = field(default="a", metadata=param("mode", choices=("a", "b", "c")))


@dataclass(frozen=True)
class _Outer:
    count: int = field(default=3, metadata=param("count", range=(1, 9)))
    flag: bool = field(default=False, metadata=param("flag"))
    renamed: float = field(default=0.0, metadata=param("renamed", name="other_name"))
    inner: _Inner = field(default=_Inner(), metadata=group("inner."))


def test_flat_settings_walk_nested_groups_with_their_prefixes_and_paths():
    table = flat_settings(_Outer, "top.")
    assert list(table) == ["top.count", "top.flag", "other_name", "top.inner.rate", "top.inner.mode"]
    assert table["top.inner.rate"].path == ("inner", "rate") and table["top.inner.rate"].default == 10.0
    assert isinstance(table["top.count"].meta, Param) and table["top.count"].meta.range == (1, 9)


def test_with_settings_replaces_nested_fields_and_checks_each_value():
    out = with_settings(_Outer(), {"inner.rate": 5, "count": 4, "other_name": 1.5, "inner.mode": "c"})
    assert out == _Outer(count=4, renamed=1.5, inner=_Inner(rate=5.0, mode="c"))
    assert with_settings(_Outer(), {}) == _Outer()
    for values, message in (({"count": 2.0}, "count=2.0: expected an integer"),
                            ({"count": True}, "count=True: expected an integer"),
                            ({"count": 10}, r"count=10 must be in \[1, 9\]"),
                            ({"flag": 1}, "flag=1: expected true or false"),
                            ({"inner.rate": 0.0}, r"inner.rate=0.0 Hz must be in \[0.1, 100\]"),
                            ({"inner.mode": "d"}, "inner.mode='d': use 'a', 'b' or 'c'"),
                            ({"inner.mode": 1}, "inner.mode=1: expected a str"),
                            ({"inner.rat": 1.0}, "unknown setting.*inner.rat; choose from count, flag, inner.mode, "
                                                 "inner.rate, other_name")):
        with pytest.raises(ValueError, match=message):
            with_settings(_Outer(), values)


def test_check_setting_at_the_range_ends():
    rate = flat_settings(_Inner)["rate"]
    assert check_setting(rate, 0.1) == 0.1 and check_setting(rate, 100) == 100.0
    with pytest.raises(ValueError):
        check_setting(rate, 100.0001)
