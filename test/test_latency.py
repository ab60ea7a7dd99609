"""The latency benchmark runs on a tiny setting and writes the documented JSON layout."""

import json

import pytest

from uge_mpc_ros.cli import main


def test_latency_command_writes_figures_per_method_and_budget(tmp_path, capsys):
    out = tmp_path / "lat.json"
    rc = main(["latency", "--methods", "mppi,uge", "--budgets", "64,128", "--horizon", "20",
               "--repeat", "4", "--warmup", "1", "--json", str(out),
               "--horizon-sweep", "10,20", "--plot", str(tmp_path / "lat.png")])
    assert rc == 0
    report = json.loads(out.read_text())
    for method in ("mppi", "uge"):
        for budget in ("64", "128"):
            entry = report["results"][method][budget]
            assert set(entry) >= {"median_ms", "p90_ms", "p99_ms", "max_ms"}
            assert 0 < entry["median_ms"] <= entry["p90_ms"] <= entry["p99_ms"] <= entry["max_ms"]
    for budget in ("64", "128"):  # each method's median over MPPI's at the same budget
        uge, mppi = report["results"]["uge"][budget], report["results"]["mppi"][budget]
        assert uge["ratio_to_mppi"] == pytest.approx(uge["median_ms"] / mppi["median_ms"], rel=1e-9)
    assert report["config"]["horizon"] == 20
    assert set(report["horizon_scaling"]["medians"]["uge"]) == {"10", "20"}
    assert (tmp_path / "lat.png").stat().st_size > 1000
    printed = capsys.readouterr().out
    assert "uge" in printed and "x MPPI" in printed


def test_latency_rejects_unknown_method(capsys):
    import pytest

    with pytest.raises(SystemExit):
        main(["latency", "--methods", "nope"])
    assert "unknown method" in capsys.readouterr().err


class _FakeTime:
    """A clock that advances only when the pacer sleeps or a 'step' runs."""

    def __init__(self) -> None:
        self.now, self.sleeps = 100.0, []

    def clock(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.sleeps.append(seconds)
        self.now += seconds


def test_the_pacer_starts_each_step_one_period_after_the_previous_start():
    from uge_mpc_ros.bench.latency import Pacer

    fake = _FakeTime()
    pacer = Pacer(0.1, fake.clock, fake.sleep)
    starts = []
    for step_s in (0.03, 0.04, 0.25, 0.02, 0.0):  # the third step overruns its period
        pacer.wait()
        starts.append(fake.now)
        fake.now += step_s
    assert fake.sleeps == pytest.approx([0.07, 0.06, 0.08])  # none before the first, none after the overrun
    assert [b - a for a, b in zip(starts, starts[1:])] == pytest.approx([0.1, 0.1, 0.25, 0.1])


def test_the_pacer_with_period_zero_never_waits():
    from uge_mpc_ros.bench.latency import Pacer

    fake = _FakeTime()
    pacer = Pacer(0.0, fake.clock, fake.sleep)
    for _ in range(3):
        pacer.wait()
        fake.now += 0.01
    assert fake.sleeps == []


@pytest.mark.parametrize("period", ["-0.1", "nan", "inf", "11"])
def test_latency_refuses_a_period_outside_0_to_10_s(period, capsys):
    assert main(["latency", "--methods", "mppi", "--budgets", "64", "--period", period]) == 2
    err = capsys.readouterr().err
    assert "period" in err and "[0, 10]" in err


def test_latency_paced_steps_are_timed_and_recorded(tmp_path, capsys, monkeypatch):
    from uge_mpc_ros.bench import latency

    waits = []
    real_wait = latency.Pacer.wait

    def counted(self):
        waits.append(self.period)
        return real_wait(self)

    monkeypatch.setattr(latency.Pacer, "wait", counted)
    out = tmp_path / "lat.json"
    rc = main(["latency", "--methods", "mppi", "--budgets", "64", "--horizon", "20", "--repeat", "4",
               "--warmup", "1", "--period", "0.02", "--json", str(out)])
    assert rc == 0
    report = json.loads(out.read_text())
    assert report["config"]["period"] == 0.02
    # one wait before every step, warm-up steps included (4 scenes x 1 warm-up + 4 timed): so the
    # first timed step of a scene follows a gap too
    assert waits == [0.02] * 8
    assert "started every 0.02 s" in capsys.readouterr().out
