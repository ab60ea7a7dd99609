"""The input gate on hand-made inputs (no Navigator): scan admission, the flood cap, the
odometry held back for the next cycle, staleness, and the new-track hook."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.input_gate import (MAX_CLOCK_SKEW_NS, MAX_DEFERRED_ODOM, MAX_SCANS_PER_CYCLE, STALE_ODOM,
                                    STALE_SCAN, WAITING, GateConfig, InputGate, Scan)
from uge_mpc_ros.odometry import TrackConfig

MS = 1_000_000
INC = 2 * math.pi / 360


def scan(marker: float = 2.0, n: int = 360, **kw) -> Scan:
    ranges = np.full(n, np.inf)
    ranges[0] = marker  # names the scan
    return Scan(ranges, -math.pi, INC, 0.1, 10.0, **kw)


def gate(stale_timeout: float = 0.5, period: float = 0.1) -> tuple[InputGate, list[str], list[int]]:
    faults: list[str] = []
    restarts: list[int] = []
    g = InputGate(GateConfig(TrackConfig(gap_s=stale_timeout), stale_timeout, period), faults,
                  lambda: restarts.append(len(faults)))
    return g, faults, restarts


def admitted(g: InputGate, now_ns: int) -> list[tuple[int, float]]:
    return [(stamp, float(s.ranges[0])) for stamp, s, _ in g.take_scans(now_ns)]


# -- scans ----------------------------------------------------------------------------------------
def test_a_scan_stamped_beyond_the_skew_allowance_is_refused_with_the_reason():
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    now = 100 * MS
    g.on_scan(now + MAX_CLOCK_SKEW_NS + 50 * MS, scan(3.0))  # 0.25 s ahead
    g.on_scan(now + MAX_CLOCK_SKEW_NS, scan(4.0))  # at the allowance: admitted
    assert admitted(g, now) == [(now + MAX_CLOCK_SKEW_NS, 4.0)]
    assert faults == ["scan refused: stamp 0.250 s in the future"] and g.scans_refused == 1


def test_a_scan_older_than_stale_timeout_is_refused_and_one_just_inside_is_admitted():
    g, faults, _ = gate(stale_timeout=0.5)
    for k in range(7):
        g.on_odom(k * 100 * MS, np.zeros(3))
    g.on_scan(99 * MS, scan(3.0))  # 0.501 s old at 600 ms
    g.on_scan(100 * MS, scan(4.0))  # exactly stale_timeout old
    assert admitted(g, 600 * MS) == [(100 * MS, 4.0)]
    assert faults == ["scan refused: 0.501 s old (stale_timeout 0.5 s)"]


@pytest.mark.parametrize("bad, words", [
    (Scan(np.array([]), -math.pi, INC, 0.1, 10.0), "empty ranges"),
    (scan(n=20_001), "20001 beams"),
    (Scan(np.full(360, 2.0), -math.pi, 0.0, 0.1, 10.0), "angle_increment=0.0 must be > 0"),
    (Scan(np.full(360, 2.0), -math.pi, math.nan, 0.1, 10.0), "angle_increment=nan"),
    (scan(angle_max=0.0), "360 ranges but the angles give 181 beams"),
])
def test_a_malformed_header_is_refused_with_the_reason(bad, words):
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    g.on_scan(0, bad)
    assert admitted(g, 10 * MS) == []
    assert len(faults) == 1 and words in faults[0] and g.scans_refused == 1


def test_the_beam_count_may_differ_by_one_from_the_angles():
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    g.on_scan(0, scan(angle_max=-math.pi + 358 * INC))  # 359 beams by the angles, 360 given
    g.on_scan(1, scan(angle_max=-math.pi + 360 * INC))  # 361 by the angles
    assert len(admitted(g, 10 * MS)) == 2 and faults == []


def test_the_flood_cap_keeps_the_newest_arrivals():
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    for k in range(MAX_SCANS_PER_CYCLE + 4):
        g.on_scan(k * MS, scan(1.0 + k))
    got = admitted(g, 20 * MS)
    assert [m for _, m in got] == [1.0 + k for k in range(4, MAX_SCANS_PER_CYCLE + 4)]
    assert faults == [f"4 scans skipped: more than {MAX_SCANS_PER_CYCLE} arrived in one cycle"]
    assert g.scans_refused == 4


def test_the_flood_cap_counts_arrivals_not_stamps():
    """The newest arrivals are kept even when their stamps are older (a driver replaying a burst)."""
    g, _, _ = gate()
    g.on_odom(0, np.zeros(3))
    for k in range(MAX_SCANS_PER_CYCLE + 2):
        g.on_scan((100 - k) * MS, scan(1.0 + k))  # arrivals with falling stamps
    got = admitted(g, 110 * MS)
    assert sorted(m for _, m in got) == [1.0 + k for k in range(2, MAX_SCANS_PER_CYCLE + 2)]
    assert [t for t, _ in got] == sorted(t for t, _ in got)  # handed over in stamp order


def test_take_scans_empties_the_queue_even_if_the_consumer_raises():
    g, _, _ = gate()
    g.on_odom(0, np.zeros(3))
    g.on_scan(0, scan(7.5))
    g.on_scan(1 * MS, scan(8.5))
    with pytest.raises(RuntimeError):
        for _ in g.take_scans(10 * MS):
            raise RuntimeError("planted fusion failure")
    g.on_scan(100 * MS, scan(3.0))
    assert admitted(g, 110 * MS) == [(100 * MS, 3.0)]  # neither earlier scan is offered again


def test_refusals_are_named_in_the_order_the_scans_are_reached():
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    g.on_scan(3 * MS, Scan(np.array([]), -math.pi, INC, 0.1, 10.0))
    g.on_scan(2 * MS, scan(2.0))
    g.on_scan(1 * MS, scan(angle_max=0.0))
    for stamp, _, _ in g.take_scans(10 * MS):
        faults.append(f"fused {stamp // MS}")  # what the fusion would report meanwhile
    assert faults == ["scan refused: 360 ranges but the angles give 181 beams", "fused 2", "scan refused: empty ranges"]


def test_a_scan_gets_the_pose_at_its_stamp_or_is_refused_without_one():
    g, faults, _ = gate()
    g.on_odom(200 * MS, np.array([0.0, 0.0, 0.0]))
    g.on_odom(300 * MS, np.array([1.0, 0.0, 0.0]))
    g.on_scan(250 * MS, scan())
    g.on_scan(90 * MS, scan())  # before the first odometry by more than one period (0.1 s)
    [(stamp, _, pose)] = list(g.take_scans(310 * MS))
    assert stamp == 250 * MS and pose == pytest.approx([0.5, 0.0, 0.0])
    assert faults == ["scan refused: no odometry at its stamp"]


def test_a_scan_after_an_unconfirmed_jump_waits_for_the_jump_to_be_decided():
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    assert "jump" in g.on_odom(100 * MS, np.array([5.0, 0.0, 0.0]))
    g.on_scan(150 * MS, scan())
    assert list(g.take_scans(160 * MS)) == []
    assert faults[-1] == "scan refused: odometry jump not yet confirmed"


# -- odometry -------------------------------------------------------------------------------------
def test_odometry_refusals_name_the_reason_and_are_counted():
    g, faults, _ = gate()
    assert "non-finite pose" in g.on_odom(0, np.array([np.nan, 0.0, 0.0]))
    assert g.on_odom(0, np.zeros(3), "odom") is None
    assert g.on_odom(10 * MS, np.zeros(3), "map") == "odom refused: frame 'map' differs from the odometry frame 'odom'"
    assert g.on_odom(20 * MS, np.zeros(3), "") is None  # no frame given: not checked
    assert g.odom_refused == 2 and len(faults) == 2 and g.odom.newest[0] == 20 * MS


def test_odometry_beyond_the_horizon_waits_for_the_next_cycle():
    g, faults, _ = gate(period=0.1)
    g.on_odom(0, np.zeros(3))
    g.begin_cycle(0)  # horizon: 0 + 100 ms + skew = 300 ms
    assert g.on_odom(300 * MS, np.array([0.1, 0.0, 0.0])) is None  # at the horizon: taken now
    assert g.on_odom(350 * MS, np.array([0.2, 0.0, 0.0])) is None  # beyond: held back
    assert g.on_odom(900 * MS, np.array([0.3, 0.0, 0.0])) is None
    assert g.odom.newest[0] == 300 * MS
    g.begin_cycle(200 * MS)  # 350 ms is within the skew of 200 ms; 900 ms is not
    assert g.odom.newest[0] == 350 * MS
    assert faults == ["odom dropped: stamp 0.700 s in the future"] and g.odom_refused == 1


def test_the_held_back_odometry_is_bounded():
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    g.begin_cycle(0)
    for k in range(MAX_DEFERRED_ODOM):
        assert g.on_odom((400 + k) * MS, np.zeros(3)) is None
    reason = g.on_odom(500 * MS, np.zeros(3))
    assert reason == f"odom refused: more than {MAX_DEFERRED_ODOM} messages stamped after the last cycle"
    assert g.odom_refused == 1


def test_a_gap_starts_a_new_track_through_the_hook_after_naming_it():
    g, faults, restarts = gate(stale_timeout=0.5)
    g.on_odom(0, np.zeros(3))
    g.on_odom(100 * MS, np.zeros(3))
    assert restarts == [] and g.tracks_restarted == 0
    g.on_odom(700 * MS, np.zeros(3))  # 0.6 s without odometry
    assert g.tracks_restarted == 1 and restarts == [1]  # called once, the fault already appended
    assert faults[0].startswith("odom gap of 0.600 s")


# -- freshness ------------------------------------------------------------------------------------
def test_freshness_waits_for_both_inputs_then_reports_the_stale_one():
    g, _, _ = gate(stale_timeout=0.5)
    assert g.freshness(0, -1).status == WAITING
    g.on_odom(0, np.array([1.0, 2.0, 0.5]))
    assert g.freshness(10 * MS, -1).status == WAITING  # no scan fused yet
    assert g.freshness(500 * MS, 0).status is None  # exactly stale_timeout old: still fresh
    odom = g.freshness(501 * MS, 400 * MS)
    assert (odom.status, odom.odom_ns) == (STALE_ODOM, 0)
    g.on_odom(450 * MS, np.array([1.0, 2.0, 0.5]))
    assert g.freshness(501 * MS, 0).status == STALE_SCAN
    fresh = g.freshness(501 * MS, 400 * MS)
    assert fresh.status is None and fresh.odom_ns == 450 * MS and fresh.pose.tolist() == [1.0, 2.0, 0.5]
    fresh.pose[0] = 99.0  # the caller's copy: the history is untouched
    assert g.odom.newest[1][0] == 1.0


def test_freshness_drops_odometry_stamped_beyond_the_skew():
    """Odometry taken at arrival (before the first cycle) but stamped in the future must not keep
    itself fresh: it is dropped when the time is known, and the older pose is used."""
    g, faults, _ = gate()
    g.on_odom(0, np.zeros(3))
    g.on_odom(100 * MS, np.array([0.1, 0.0, 0.0]))
    g.on_odom(600 * MS, np.array([0.2, 0.0, 0.0]))  # no cycle yet: no horizon to hold it back
    fresh = g.freshness(100 * MS + 10 * MS, 100 * MS)
    assert fresh.odom_ns == 100 * MS and g.odom_refused == 1
    assert faults == ["odom dropped: stamp 0.490 s in the future"]
