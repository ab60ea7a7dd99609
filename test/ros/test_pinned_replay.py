"""Replay feeds each recorded cycle exactly the inputs the node had (issue 15, items 6 and 7).

The first test is a record of an older node (scan counts only): a Navigator stands in for the
node and is fed a scripted stream of 50 Hz scans: it subscribed late (the bag holds scans it
never saw), two scans are lost on the way to it (not to the recorder), and one cycle gets
nothing, its scans arriving with the next one (over the flood cap: the node keeps the newest 8).
The bag holds every scan and the node's cycle records; replay must fuse, cycle by cycle, the very
scans the node fused. The later tests: records that name the odometry offered and the scans fused
by stamp, where the counts alone would give replay the wrong ones. Each scan carries its stamp
in beam 0, so the map updates name the scan. No DDS, no bag file: ``load_bag`` is replaced by the
data it would have returned.
"""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.local_map import RollingCostmap
from uge_mpc_ros.navigator import Navigator, Scan
from uge_mpc_ros.ros import replay
from uge_mpc_ros.ros.params import default_values, settings_from_values

MS = 1_000_000
INC = 2 * math.pi / 360


def scan_at(stamp_ms: int) -> Scan:
    ranges = np.full(360, np.inf)
    ranges[0] = 1.0 + stamp_ms / 1000.0  # names the scan (a valid return behind the truck)
    return Scan(ranges, -math.pi, INC, 0.15, 10.0)


def fused_log(monkeypatch) -> list:
    """Every map update's scan (ms), with "|" for every cycle, as the Navigators run."""
    log: list = []
    real_update, real_cycle = RollingCostmap.update, Navigator.cycle

    def update(self, pose, ranges, *args, **kwargs):
        if math.isfinite(ranges[0]):  # not the warm-up's synthetic scan
            log.append(round((float(ranges[0]) - 1.0) * 1000.0))
        return real_update(self, pose, ranges, *args, **kwargs)

    def cycle(self, now_ns):
        out = real_cycle(self, now_ns)
        log.append("|")
        return out

    monkeypatch.setattr(RollingCostmap, "update", update)
    monkeypatch.setattr(Navigator, "cycle", cycle)
    return log


def per_cycle(log: list) -> list[list[int]]:
    out, current = [], []
    for item in log:
        if item == "|":
            out.append(current)
            current = []
        else:
            current.append(item)
    return out


def test_replay_fuses_exactly_the_scans_the_node_fused(monkeypatch):
    log = fused_log(monkeypatch)
    settings = settings_from_values(default_values())
    node = Navigator(settings)
    data = replay.BagData()
    data.odom = [(t * MS, np.zeros(3)) for t in range(0, 1000, 20)]
    data.scans = [(t * MS, scan_at(t)) for t in range(0, 1000, 20)]
    held: list[int] = []  # scans the transport holds back (cycle 5 gets none of its own)
    previous = -1
    for k in range(1, 10):
        now = 100 * k + 5
        for t, pose in data.odom:
            if previous * MS < t <= now * MS:
                node.on_odom(t, pose)
        new = [t for t in range(60, 1000, 20) if previous < t <= now]  # subscribed at 60 ms
        if k == 3:
            new = new[2:]  # the two oldest lost on the way to the node (the recorder has them)
        if k == 5:
            held, new = new, []
        else:
            new, held = held + new, []
        for t in new:
            node.on_scan(t * MS, scan_at(t))
        previous = now
        c = node.cycle(now * MS)
        data.cycles.append({"stamp_ns": c.stamp_ns, "odom_stamp_ns": c.odom_stamp_ns,
                            "scan_stamp_ns": c.scan_stamp_ns, "scans_fused": c.scans_fused,
                            "v": float(c.command[0]), "delta": float(c.command[1]), "status": c.status})
    node_fused = per_cycle(log)
    log.clear()
    # what the script did to the node: late subscription, the flood cap, the empty cycle 5
    assert node_fused[0] == [60, 80, 100]  # the bag also has 0, 20, 40
    assert node_fused[2] == [260, 280, 300]  # the bag also has 220, 240
    assert node_fused[4] == [] and node_fused[5] == list(range(460, 620, 20))  # 10 arrived, the newest 8 kept
    assert data.cycles[4]["scans_fused"] == 0

    monkeypatch.setattr(replay, "load_bag", lambda path, inputs=None: data)
    result = replay.replay_bag("scripted")
    assert result.mode == "recorded cycles" and len(result.cycles) == 9
    assert per_cycle(log) == node_fused


def test_replay_gives_the_node_its_own_inputs_when_its_transport_lost_some(monkeypatch):
    """The node's best-effort subscriptions lose an odometry message and a scan in the middle of
    a two-scan cycle that the (reliable, deep) recorder kept: "every odometry up to the stamp"
    and "the newest scans_fused" would give replay inputs the node never had (the closed-loop DDS
    test once replayed 90 of 124 cycles differently). The cycle records name the inputs by stamp
    (written and read back as on /diagnostics), and replay gives exactly those, the commands too."""
    from uge_mpc_ros.ros import conversions as cv

    scans, offered = fused_log(monkeypatch), []
    from uge_mpc_ros.input_gate import InputGate

    real_on_odom = InputGate.on_odom

    def on_odom(self, stamp_ns, pose, frame=""):
        offered.append(int(stamp_ns) // MS)
        return real_on_odom(self, stamp_ns, pose, frame)

    monkeypatch.setattr(InputGate, "on_odom", on_odom)
    node = Navigator(settings_from_values(default_values()))
    node.set_goal(np.array([3.0, 1.0]))
    node.warm_up()
    scans.clear()
    data = replay.BagData()
    data.goals = [(0, np.array([3.0, 1.0]))]  # a /goal_pose the bag holds
    # a vehicle turning at 1 m/s, 0.5 rad/s: a lost odometry sample moves the scans' poses
    data.odom = [(t * MS, np.array([math.sin(0.5e-3 * t) / 0.5, (1 - math.cos(0.5e-3 * t)) / 0.5, 0.5e-3 * t]))
                 for t in range(0, 1200, 50)]
    data.scans = [(t * MS, scan_at(t)) for t in range(0, 1200, 50)]
    lost_odom, lost_scan = {350}, {650}  # 350: the stamp of a scan, whose pose is then interpolated
    odom_at_cycle, previous = [], -1
    for k in range(1, 12):
        now = 100 * k + 5
        for t, pose in data.odom:
            if previous * MS < t <= now * MS and t // MS not in lost_odom:
                node.on_odom(t, pose)
        delivered = [t for t, _ in data.scans if previous * MS < t <= now * MS and t // MS not in lost_scan]
        if k == 6:  # the node is late: cycle 6's scans arrive with cycle 7's
            delivered, held = [], delivered
        elif k == 7:
            delivered = held + delivered
        for t in delivered:
            node.on_scan(t, scan_at(t // MS))
        previous = now
        offered.append("|")
        c = node.cycle(now * MS)
        # on the wire and back: the records replay reads
        data.cycles.append(cv.parse_diagnostics(cv.diagnostics_msg(c, "uge", {}, "test")))
    node_scans, node_odom = per_cycle(scans), per_cycle(offered)
    assert node_scans[6] == [550, 600, 700] and node_odom[3] == [400]  # what was lost
    assert data.cycles[6]["scans_fused_ns"] == [550 * MS, 600 * MS, 700 * MS]
    assert data.cycles[3]["odom_offered_ns"] == [400 * MS]
    recorded = [(r["v"], r["delta"]) for r in data.cycles]
    assert sum(v != 0.0 for v, _ in recorded) >= 5, recorded  # it drove: the commands say something

    scans.clear()
    offered.clear()
    monkeypatch.setattr(Navigator, "cycle", _logging_cycle(offered, Navigator.cycle))
    monkeypatch.setattr(replay, "load_bag", lambda path, inputs=None: data)
    result = replay.replay_bag("scripted")
    assert result.mode == "recorded cycles" and len(result.cycles) == 11
    assert per_cycle(scans) == node_scans
    assert per_cycle(offered) == node_odom
    assert [tuple(c.command) for c in result.cycles] == recorded
    assert not any("lacks" in n for n in result.notes), result.notes


def _logging_cycle(log: list, real_cycle):
    def cycle(self, now_ns):
        log.append("|")
        return real_cycle(self, now_ns)
    return cycle


def test_replay_names_inputs_the_node_used_that_the_bag_lacks(monkeypatch):
    """The other way round (the recorder lost a message the node had): replay cannot give it,
    and says so instead of reporting a mismatch without a cause."""
    settings = settings_from_values(default_values())
    node = Navigator(settings)
    data = replay.BagData()
    data.odom = [(t * MS, np.zeros(3)) for t in range(0, 600, 50)]
    data.scans = [(t * MS, scan_at(t)) for t in range(0, 600, 50)]
    for k in range(1, 6):
        for t, pose in data.odom:
            if (k - 1) * 100 * MS < t <= k * 100 * MS:
                node.on_odom(t, pose)
                node.on_scan(t, scan_at(t // MS))
        c = node.cycle(k * 100 * MS)
        data.cycles.append({"stamp_ns": c.stamp_ns, "odom_stamp_ns": c.odom_stamp_ns, "scan_stamp_ns": c.scan_stamp_ns,
                            "scans_fused": c.scans_fused, "scans_fused_ns": list(c.scans_fused_ns),
                            "odom_offered_ns": list(c.odom_offered_ns), "v": float(c.command[0]),
                            "delta": float(c.command[1]), "status": c.status})
    del data.odom[5]  # 250 ms
    del data.scans[7:9]  # 350, 400 ms
    monkeypatch.setattr(replay, "load_bag", lambda path, inputs=None: data)
    notes = replay.replay_bag("scripted").notes
    assert any(n.startswith("the bag lacks 1 odometry messages the node used (first stamp 250000000)") for n in notes), notes
    assert any(n.startswith("the bag lacks 2 scans the node used (first stamp 350000000)") for n in notes), notes


def test_a_flood_of_odometry_is_not_recorded_stamp_by_stamp():
    """More than MAX_RECORDED_ODOM offered in one cycle: the record leaves the list out (replay
    then gives every odometry up to the cycle's stamp) rather than growing without bound."""
    from uge_mpc_ros.input_gate import MAX_RECORDED_ODOM
    from uge_mpc_ros.ros import conversions as cv

    node = Navigator(settings_from_values(default_values()))
    for k in range(MAX_RECORDED_ODOM):
        node.on_odom(k * MS, np.zeros(3))
    c = node.cycle(MAX_RECORDED_ODOM * MS)
    assert c.odom_offered_ns == tuple(k * MS for k in range(MAX_RECORDED_ODOM))
    for k in range(MAX_RECORDED_ODOM + 1):
        node.on_odom((100 + k) * MS, np.zeros(3))
    flood = node.cycle(200 * MS)
    assert flood.odom_offered_ns is None
    assert "odom_offered_ns" not in cv.parse_diagnostics(cv.diagnostics_msg(flood, "uge", {}, "test"))
    node.on_odom(300 * MS, np.zeros(3))
    assert node.cycle(300 * MS).odom_offered_ns == (300 * MS,)  # the next cycle records again
