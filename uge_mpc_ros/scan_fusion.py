"""Scan fusion: the admitted scans of a cycle -> the rolling local map.

The input gate (``input_gate.py``) has already taken the scans off its queue, so a scan whose
fusion raises is gone: the exception reaches the navigator's cycle, and the next cycle's scans
fuse. A header the map rejects (``ValueError``) is refused and counted; a scan without a single
valid beam teaches nothing and is counted, but neither may keep the scans "fresh". The newest
fused stamp, capped at the cycle time (a scan stamped ahead of the clock within the skew
allowance must not extend its own freshness), is what the staleness check reads.
"""

from __future__ import annotations

from typing import Iterable

import numpy as np

from .frames import PlanarMount
from .input_gate import Admitted
from .local_map import RollingCostmap, ScanStats


class ScanFusion:
    def __init__(self, faults: list[str]) -> None:
        self.faults = faults
        self.last_scan_ns = -1  # the newest scan fused so far (-1: none)
        self.refused = 0  # headers the map rejected
        self.empty_scans = 0  # fused but without a single valid beam
        self.invalid_beams = 0  # NaN / negative / zero / below range_min values ignored

    def reset(self) -> None:
        """No scan fused yet (the clock jumped back)."""
        self.last_scan_ns = -1

    def fuse(self, scans: Iterable[Admitted], now_ns: int, local_map: RollingCostmap, mount: PlanarMount) -> int:
        """Fuse ``scans`` (stamp order, each with the base pose at its stamp) into ``local_map``
        with their own mount or ``mount``; returns how many taught the map something."""
        fused = 0
        for stamp, scan, pose in scans:
            try:
                stats = self._update(local_map, pose, scan, scan.mount or mount)
            except ValueError as exc:  # malformed header
                self.refused += 1
                self.faults.append(f"scan refused: {exc}")
                continue
            self.invalid_beams += stats.invalid
            if stats.hits + stats.no_return == 0:  # nothing learnt: must not keep the scan "fresh"
                self.empty_scans += 1
                self.faults.append(f"scan without a valid beam ({stats.beams} beams)")
                continue
            self.last_scan_ns = max(self.last_scan_ns, min(stamp, now_ns))
            fused += 1
        return fused

    @staticmethod
    def _update(local_map: RollingCostmap, pose: np.ndarray, scan, mount: PlanarMount) -> ScanStats:
        """One scan into the map: from one pose (3,), or deskewed, each of the S contiguous beam
        segments from its own pose (S, 3) (the input gate's ``Admitted``)."""
        poses = np.asarray(pose, dtype=float)
        if poses.ndim == 1:
            return local_map.update(poses, scan.ranges, scan.angle_min, scan.angle_increment,
                                    scan.range_min, scan.range_max, mount)
        ranges = np.asarray(scan.ranges, dtype=float).ravel()
        total = ScanStats(beams=ranges.size)
        for p, idx in zip(poses, np.array_split(np.arange(ranges.size), len(poses))):
            if idx.size == 0:
                continue
            s = local_map.update(p, ranges[idx], scan.angle_min + scan.angle_increment * int(idx[0]),
                                 scan.angle_increment, scan.range_min, scan.range_max, mount)
            total.hits, total.no_return, total.invalid = (total.hits + s.hits, total.no_return + s.no_return,
                                                          total.invalid + s.invalid)
        return total
