"""Replay feeds each recorded cycle of an older node's bag exactly the scans it fused (issue 15,
item 6; a newer node's records name their inputs by stamp: test_replay_exact_inputs.py).

The records hold scan counts only. A Navigator stands in for the node and is fed a scripted
stream of 50 Hz scans: it subscribed late (the bag holds scans it never saw), two scans are lost
on the way to it (not to the recorder), and one cycle gets nothing, its scans arriving with the
next one (over the flood cap: the node keeps the newest 8). The bag holds every scan and the
node's cycle records; replay must fuse, cycle by cycle, the very scans the node fused. Each scan
carries its stamp in beam 0, so the map updates name the scan. No DDS, no bag file: ``load_bag``
is replaced by the data it would have returned.
"""

from __future__ import annotations

import numpy as np
from scripted_inputs import MS, hold_back, per_cycle, scan_at, stamp_of

from uge_mpc_ros.local_map import RollingCostmap
from uge_mpc_ros.navigator import Navigator
from uge_mpc_ros.ros import replay
from uge_mpc_ros.ros.params import default_values, settings_from_values

def fused_log(monkeypatch) -> list:
    """Every map update's scan (ms), with "|" for every cycle, as the Navigators run."""
    log: list = []
    real_update, real_cycle = RollingCostmap.update, Navigator.cycle

    def update(self, pose, ranges, *args, **kwargs):
        if stamp_of(ranges) is not None:  # not the warm-up's synthetic scan
            log.append(stamp_of(ranges))
        return real_update(self, pose, ranges, *args, **kwargs)

    def cycle(self, now_ns):
        out = real_cycle(self, now_ns)
        log.append("|")
        return out

    monkeypatch.setattr(RollingCostmap, "update", update)
    monkeypatch.setattr(Navigator, "cycle", cycle)
    return log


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
        new, held = hold_back(new, held, late=k == 5)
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
