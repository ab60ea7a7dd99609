"""Replay gives each recorded cycle the inputs the node's gate was given (issue 15, item 7).

The node's subscriptions are best effort and the recorder's deep, so under load the node can lose
an odometry message or a scan the bag holds (the closed-loop DDS test once replayed 90 of 124
cycles differently). Each cycle record names, by stamp and in arrival order, the odometry and the
scans given to the input gate since the previous cycle (after a flood: their stamp range), and
replay gives exactly those. A Navigator stands in for the node and is fed a scripted stream; its
records go through ``diagnostics_msg`` and ``parse_diagnostics`` as on /diagnostics, and
``load_bag`` is replaced by the data it would have returned. The gate's inputs are logged in
both runs (each scan carries its stamp in beam 0), so a test compares what the node and the
replay were given, cycle by cycle, and then the commands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest
from scripted_inputs import MS, hold_back, per_cycle, scan_at, stamp_of

from uge_mpc_ros.input_gate import MAX_RECORDED_STAMPS, InputGate
from uge_mpc_ros.navigator import Navigator
from uge_mpc_ros.ros import conversions as cv
from uge_mpc_ros.ros import replay
from uge_mpc_ros.ros.params import default_values, settings_from_values
from uge_mpc_ros.scan_fusion import ScanFusion

GOAL = np.array([3.0, 1.0])


def arc(t_ms: float) -> np.ndarray:
    """A truck turning at 1 m/s and 0.5 rad/s: a lost odometry sample moves the scans' poses."""
    t = t_ms * 1e-3
    return np.array([math.sin(0.5 * t) / 0.5, (1 - math.cos(0.5 * t)) / 0.5, 0.5 * t])


@dataclass
class Script:
    odom_ms: list[int] = field(default_factory=lambda: list(range(0, 1200, 50)))
    scan_ms: list[int] = field(default_factory=lambda: list(range(0, 1200, 50)))
    lost_odom: set[int] = field(default_factory=set)  # lost on the way to the node, not to the recorder
    lost_scans: set[int] = field(default_factory=set)
    held_cycle: int | None = None  # this cycle's scans arrive with the next one
    odom_frames: dict[int, str] = field(default_factory=dict)  # stamp -> header frame ("odom" else)
    repeated_odom: set[int] = field(default_factory=set)  # sent twice with the same stamp
    late_odom: set[int] = field(default_factory=set)  # arrives after the next one (a second publisher, a queue)
    cycles: int = 11


def gate_log(monkeypatch) -> list:
    """("o", ms) per odometry and ("s", ms) per scan given to any input gate, "|" per cycle."""
    log: list = []
    real_odom, real_scan, real_cycle = InputGate.on_odom, InputGate.on_scan, Navigator.cycle

    def on_odom(self, stamp_ns, pose, frame=""):
        log.append(("o", int(stamp_ns) // MS, frame))
        return real_odom(self, stamp_ns, pose, frame)

    def on_scan(self, stamp_ns, scan):
        log.append(("s", stamp_of(scan.ranges)))
        return real_scan(self, stamp_ns, scan)

    def cycle(self, now_ns):
        log.append("|")
        return real_cycle(self, now_ns)

    monkeypatch.setattr(InputGate, "on_odom", on_odom)
    monkeypatch.setattr(InputGate, "on_scan", on_scan)
    monkeypatch.setattr(Navigator, "cycle", cycle)
    return log


def run_node(script: Script, log: list) -> tuple[replay.BagData, list, list]:
    """The node's run: its records (as parsed back from /diagnostics), the bag holding every
    message, what its gate was given per cycle and its cycles."""
    node = Navigator(settings_from_values(default_values()))
    node.set_goal(GOAL)
    node.warm_up()
    log.clear()
    data = replay.BagData()
    data.goals = [(0, GOAL)]
    sent = sorted([(t, arc(t)) for t in script.odom_ms] + [(t, arc(t) + 0.001) for t in script.repeated_odom],
                  key=lambda m: m[0])
    data.odom = [(t * MS, pose) for t, pose in sent]
    data.odom_frames = {t * MS: script.odom_frames.get(t, "odom") for t in script.odom_ms}
    data.scans = [(t * MS, scan_at(t)) for t in script.scan_ms]
    held: list[int] = []
    previous, cycles = -1, []
    for k in range(1, script.cycles + 1):
        now = 100 * k + 5
        due = [(t, pose) for t, pose in sent if previous < t <= now and t not in script.lost_odom]
        due = [m for m in due if m[0] not in script.late_odom] + [m for m in due if m[0] in script.late_odom]
        for t, pose in due:
            node.on_odom(t * MS, pose, script.odom_frames.get(t, "odom"))
        new = [t for t in script.scan_ms if previous < t <= now and t not in script.lost_scans]
        new, held = hold_back(new, held, late=k == script.held_cycle)
        for t in new:
            node.on_scan(t * MS, scan_at(t))
        previous = now
        c = node.cycle(now * MS)
        cycles.append(c)
        data.cycles.append(cv.parse_diagnostics(cv.diagnostics_msg(c, "uge", {}, "test")))
    return data, per_cycle(log), cycles


def run_replay(data: replay.BagData, log: list, monkeypatch) -> tuple[replay.ReplayResult, list]:
    log.clear()
    monkeypatch.setattr(replay, "load_bag", lambda path, inputs=None: data)
    result = replay.replay_bag("scripted")
    return result, per_cycle(log)


def test_lost_odometry_and_a_scan_lost_inside_a_two_cycle_batch(monkeypatch):
    log = gate_log(monkeypatch)
    # 350: a scan's stamp (its pose is then interpolated); 650 lost between 600 and 700, which
    # cycle 7 takes together with cycle 6's 550 and 600
    data, given, cycles = run_node(Script(lost_odom={350}, lost_scans={650}, held_cycle=6), log)
    assert [m for m in given[3] if m[0] == "o"] == [("o", 400, "odom")]
    assert [m for m in given[6] if m[0] == "s"] == [("s", 550), ("s", 600), ("s", 700)]
    assert data.cycles[6]["scans_offered_ns"] == [550 * MS, 600 * MS, 700 * MS]
    recorded = [(r["v"], r["delta"]) for r in data.cycles]
    assert sum(v != 0.0 for v, _ in recorded) >= 5, recorded  # it drove: the commands say something
    result, replayed = run_replay(data, log, monkeypatch)
    assert result.mode == "recorded cycles" and len(result.cycles) == 11
    assert replayed == given
    assert [tuple(c.command) for c in result.cycles] == recorded
    assert not any("lacks" in n for n in result.notes), result.notes


def test_odometry_the_gate_refused_for_its_frame_is_refused_again(monkeypatch):
    """A second publisher in frame "map": the node's gate refuses its message (the odometry frame
    is "odom"); replay gives it with its frame, and the gate refuses it again."""
    log = gate_log(monkeypatch)
    script = Script(odom_ms=sorted([*range(0, 1200, 50), 420]), odom_frames={420: "map"})
    data, given, cycles = run_node(script, log)
    assert ("o", 420, "map") in given[4] and any("frame 'map'" in f for f in cycles[4].faults)
    result, replayed = run_replay(data, log, monkeypatch)
    assert replayed == given
    assert [c.faults for c in result.cycles] == [tuple(dict.fromkeys(c.faults)) for c in cycles]
    assert [tuple(c.command) for c in result.cycles] == [tuple(map(float, c.command)) for c in cycles]


def test_a_cycle_whose_scan_fusion_raised_is_replayed_as_it_ran(monkeypatch):
    """Fusion raises on one scan: that cycle stops (error), the map may be half updated; replay
    gives the cycle the same scans, so it raises and stops there too."""
    real_update = ScanFusion._update

    def update(local_map, pose, scan, mount):
        if stamp_of(scan.ranges) == 450:
            raise RuntimeError("a driver's malformed scan")
        return real_update(local_map, pose, scan, mount)

    monkeypatch.setattr(ScanFusion, "_update", staticmethod(update))
    log = gate_log(monkeypatch)
    data, given, cycles = run_node(Script(held_cycle=4), log)  # cycle 5 fuses 350, 400, 450, 500
    assert cycles[4].status == "error" and [c.status for c in cycles].count("error") == 1
    result, replayed = run_replay(data, log, monkeypatch)
    assert replayed == given
    assert [c.status for c in result.cycles] == [c.status for c in cycles]
    assert [tuple(c.command) for c in result.cycles] == [tuple(map(float, c.command)) for c in cycles]


def test_odometry_is_given_in_its_arrival_order(monkeypatch):
    """400 arrives after 450: the node's gate refuses it (older than the previous); replay gives
    the two in the same order, not sorted by stamp, so it refuses it too."""
    log = gate_log(monkeypatch)
    data, given, cycles = run_node(Script(odom_ms=sorted([*range(0, 1200, 50), 420]), late_odom={420}), log)
    assert [m[1] for m in given[4] if m[0] == "o"] == [450, 500, 420] and cycles[4].faults
    result, replayed = run_replay(data, log, monkeypatch)
    assert replayed == given
    assert [c.faults for c in result.cycles] == [tuple(dict.fromkeys(c.faults)) for c in cycles]


def test_the_bag_reader_keeps_each_odometry_messages_frame(tmp_path):
    """What the frame check above needs from a real bag: each /odom message's header frame."""
    from foreign_bags import Spec, bag_path, write_bag

    spec = Spec(fmt="mcap", odom_frame="odom_ekf", duration=1.0)
    data = replay.load_bag(write_bag(bag_path(tmp_path, spec), spec))
    assert len(data.odom) >= 20 and sorted(data.odom_frames) == [t for t, _ in data.odom]
    assert set(data.odom_frames.values()) == {"odom_ekf"}


def test_a_flood_is_counted_with_its_range_and_bounded_memory():
    gate = Navigator(settings_from_values(default_values())).gate
    for k in (5, 3, *range(10, 10_010)):
        gate.on_odom(k * MS, np.zeros(3))
    flood = gate.odom_offered.take()
    assert (flood.stamps, flood.count, flood.low, flood.high) == (None, 10_002, 3 * MS, 10_009 * MS)
    assert len(gate.odom_offered._stamps) == 0  # taken: the next cycle starts empty
    for k in range(10_000):
        gate.on_scan(k, scan_at(0))
    assert len(gate.scans_offered._stamps) <= MAX_RECORDED_STAMPS  # a driver gone mad cannot fill the memory
    assert gate.scans_offered.take().count == 10_000


def test_a_stamp_sent_twice_is_given_twice(monkeypatch):
    log = gate_log(monkeypatch)
    data, given, _ = run_node(Script(repeated_odom={500}), log)
    assert given[4].count(("o", 500, "odom")) == 2
    result, replayed = run_replay(data, log, monkeypatch)
    assert replayed == given


def test_a_flood_of_odometry_is_recorded_as_a_range_and_replayed_whole(monkeypatch):
    """1 kHz odometry: more than MAX_RECORDED_STAMPS a cycle, so the records hold the stamp range
    and the count (bounded), and replay gives every message of the range."""
    log = gate_log(monkeypatch)
    data, given, _ = run_node(Script(odom_ms=list(range(0, 1200, 1)), cycles=6), log)
    assert all("odom_offered_ns" not in r for r in data.cycles[1:])
    assert data.cycles[2]["odom_offered_span_ns"] == [206 * MS, 305 * MS, 100]
    assert len(given[2]) > MAX_RECORDED_STAMPS
    result, replayed = run_replay(data, log, monkeypatch)
    assert replayed == given


def test_a_bag_whose_odometry_is_not_the_nodes_is_fed_by_time_and_says_so(monkeypatch):
    """Odometry from another source (here: stamps 1 ms off the node's): the named stamps are not
    in the bag, so replay gives the odometry by time (as for an older node's bag), not none."""
    log = gate_log(monkeypatch)
    data, _, _ = run_node(Script(), log)
    data.odom = [(t + MS, pose) for t, pose in data.odom]
    result, _ = run_replay(data, log, monkeypatch)
    assert any(n.startswith("the bag holds 0 of the 23 stamps of odometry messages") for n in result.notes), result.notes
    assert sum(c.scans_fused for c in result.cycles) >= 20


def test_inputs_the_bag_lacks_are_named(monkeypatch):
    """The recorder lost a message the node had: replay cannot give it, and says so."""
    log = gate_log(monkeypatch)
    data, _, _ = run_node(Script(), log)
    del data.odom[5]  # 250 ms
    del data.scans[7:9]  # 350, 400 ms
    notes = run_replay(data, log, monkeypatch)[0].notes
    assert any(n.startswith("the bag lacks 1 odometry messages the node was given (first stamp 250000000)")
               for n in notes), notes
    assert any(n.startswith("the bag lacks 2 scans the node was given (first stamp 350000000)") for n in notes), notes


@pytest.mark.parametrize("key, value", [("odom_offered_ns", "12abc"), ("scans_offered_ns", "1,,2"),
                                        ("odom_offered_span_ns", "nan"), ("scans_fused", "1.5")])
def test_a_malformed_record_value_is_an_error_naming_its_key(key, value):
    from uge_mpc_ros.navigator import Cycle

    msg = cv.diagnostics_msg(Cycle(7 * MS, "driving", np.zeros(2)), "uge", {}, "test")
    for kv in msg.status[0].values:
        if kv.key == key:
            kv.value = value
    if key not in {kv.key for kv in msg.status[0].values}:
        from diagnostic_msgs.msg import KeyValue
        msg.status[0].values.append(KeyValue(key=key, value=value))
    with pytest.raises(ValueError, match=f"key '{key}' has the malformed value"):
        cv.parse_diagnostics(msg)
