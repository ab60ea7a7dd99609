"""Scan fusion: the admitted scans of a cycle -> the rolling local map.

The input gate (``input_gate.py``) has already taken the scans off its queue, so a scan whose
fusion raises is gone: the exception reaches the navigator's cycle, and the next cycle's scans
fuse. A header the map rejects (``ValueError``) is refused and counted; a scan without a single
valid beam teaches nothing and is counted, but neither may keep the scans "fresh". The newest
fused stamp, capped at the cycle time (a scan stamped ahead of the clock within the skew
allowance must not extend its own freshness), is what the staleness check reads.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Iterable

import numpy as np

from .frames import PlanarMount
from .input_gate import Admitted
from .local_map import RollingCostmap, ScanStats


# A return nearer than range_max by this much cannot leave the range by the next scan (a truck
# moves < 0.5 m between two scans at 5 m/s and 10 Hz): a scan without any return after one is blind.
BLIND_MARGIN_M = 1.0


class ScanFusion:
    def __init__(self, faults: list[str]) -> None:
        self.faults = faults
        self.last_scan_ns = -1  # the newest scan fused so far (-1: none)
        self.refused = 0  # headers the map rejected, blind scans
        self.empty_scans = 0  # fused but without a single valid beam
        self.invalid_beams = 0  # NaN / negative / zero / below range_min values ignored
        self.blind_scans = 0  # refused: no return at all from a LiDAR that had near returns
        self._had_near: dict[str, bool] = {}  # scan frame -> its last fused scan had a near return
        self.body_returns = 0  # returns inside the footprint, ignored (also counted in invalid_beams)
        self._body_named: set[str] = set()  # scan frames whose body returns were reported

    def reset(self) -> None:
        """No scan fused yet (the clock jumped back)."""
        self.last_scan_ns = -1
        self._had_near.clear()

    def fuse(self, scans: Iterable[Admitted], now_ns: int, local_map: RollingCostmap, mount: PlanarMount) -> int:
        """Fuse ``scans`` (stamp order, each with the base pose at its stamp) into ``local_map``
        with their own mount or ``mount``; returns how many taught the map something."""
        fused = 0
        for stamp, scan, pose in scans:
            scan = self._without_body(scan, local_map, scan.mount or mount)
            near, blind = self._returns(scan, local_map)
            if blind:
                self.blind_scans += 1
                self.refused += 1
                self.faults.append(f"scan refused: no return in any of its {np.asarray(scan.ranges).size} beams, the "
                                   f"previous scan had returns within {scan.range_max - BLIND_MARGIN_M:g} m (LiDAR "
                                   f"blinded, stopped or its data invalid?): not used to clear the map nor as fresh")
                continue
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
            self._had_near[scan.frame] = near
            self.last_scan_ns = max(self.last_scan_ns, min(stamp, now_ns))
            fused += 1
        return fused

    def _without_body(self, scan, local_map: RollingCostmap, mount: PlanarMount):
        """``scan`` with the returns from inside the footprint made invalid (NaN), reported once
        per LiDAR frame; unchanged when ``local_map.ignore_footprint_returns`` is off."""
        if not local_map.config.ignore_footprint_returns:
            return scan
        try:
            ranges = np.asarray(scan.ranges, dtype=float).ravel()
            body = local_map.footprint_returns(ranges, scan.angle_min, scan.angle_increment, mount)
            body &= _classes(ranges, scan.range_min, scan.range_max)[0]  # returns only: the rest is invalid anyway
        except (TypeError, ValueError):  # a malformed header: the map refuses it with its reason
            return scan
        count = int(body.sum())
        if not count:
            return scan
        self.body_returns += count
        if scan.frame not in self._body_named:
            self._body_named.add(scan.frame)
            self.faults.append(f"scan {scan.frame or '(no frame)'}: {count} of {body.size} beams return from inside "
                               f"the footprint (the vehicle's own body, LiDAR at {mount.describe()}): ignored "
                               f"(local_map.ignore_footprint_returns)")
        return replace(scan, ranges=np.where(body, np.nan, ranges))

    def _returns(self, scan, local_map: RollingCostmap) -> tuple[bool, bool]:
        """Whether ``scan`` has a return nearer than range_max - BLIND_MARGIN_M, and whether it is
        blind: every valid beam reads "no return" although the previous scan of its LiDAR had a
        near return and the map still holds obstacles (it was not cleared since). Slamtec's driver turns every invalid measurement (0) into inf, and publishes
        a scan of them when all its data is invalid: fused, such scans cleared every obstacle
        within range_max in a few scans and kept the scans "fresh", so the truck drove on blind.
        A near obstacle does not leave the range of a 360-degree LiDAR from one scan to the next;
        scans without returns from the start (an empty world), or after the map was cleared (a new
        odometry track, a new mount), are fused as before."""
        if not (math.isfinite(scan.range_max) and scan.range_max > 0):
            return False, False  # the map refuses the header, with its own reason
        ranges = np.asarray(scan.ranges, dtype=float).ravel()
        hit, no_return = _classes(ranges, scan.range_min, scan.range_max)
        near = bool((hit & (ranges < scan.range_max - BLIND_MARGIN_M)).any())
        blind = (self._had_near.get(scan.frame, False) and not hit.any() and bool(no_return.any())
                 and bool(local_map.occupied.any()))
        return near, blind

    @staticmethod
    def _update(local_map: RollingCostmap, pose: np.ndarray, scan, mount: PlanarMount) -> ScanStats:
        """One scan into the map: from one pose (3,), or deskewed, each of the S contiguous beam
        segments from its own pose (S, 3) (the input gate's ``Admitted``). Beams denser than the
        map can tell apart are pooled first (``pool_factor``); the counts are the scan's own."""
        poses = np.asarray(pose, dtype=float)
        ranges = np.asarray(scan.ranges, dtype=float).ravel()
        cfg = local_map.config
        # no cell of the window lies farther from the sensor than this: tracing beyond is waste
        reach = cfg.size / math.sqrt(2.0) + math.hypot(mount.x, mount.y) + 2 * cfg.resolution
        range_max = min(scan.range_max, reach) if math.isfinite(scan.range_max) else scan.range_max
        # at most every beam in one group: a tiny angle_increment (1e-12 rad) asked for a group of
        # billions of beams, padded to that size (MemoryError, or gigabytes a scan)
        k = min(pool_factor(scan.angle_increment, range_max, cfg.resolution), max(ranges.size, 1))
        if poses.ndim == 1 and k == 1 and range_max == scan.range_max:
            return local_map.update(poses, ranges, scan.angle_min, scan.angle_increment,
                                    scan.range_min, scan.range_max, mount)
        n = ranges.size
        if poses.ndim == 1:
            poses, segment = poses[None], np.zeros(n, dtype=int)
        else:
            segment = np.repeat(np.arange(len(poses)), [len(a) for a in np.array_split(np.arange(n), len(poses))])
        total = ScanStats(beams=n)
        hit, no_return = _classes(ranges, scan.range_min, scan.range_max)
        total.hits, total.no_return = int(hit.sum()), int(no_return.sum())
        total.invalid = n - total.hits - total.no_return
        amin, inc = scan.angle_min, scan.angle_increment
        if range_max < scan.range_max:  # a return beyond the window: free space up to its edge
            beyond = hit & (ranges > range_max)
            ranges, hit, no_return = np.where(beyond, np.inf, ranges), hit & ~beyond, no_return | beyond
        if k > 1:
            ranges, segment = _pooled(ranges, hit, no_return, k), segment[np.minimum(np.arange(0, n, k) + k // 2, n - 1)]
            amin, inc = amin + 0.5 * (k - 1) * inc, k * inc
        for s_idx, p in enumerate(poses):
            idx = np.flatnonzero(segment == s_idx)  # contiguous: segments follow the beam order
            if idx.size:
                local_map.update(p, ranges[idx], amin + inc * int(idx[0]), inc, scan.range_min, range_max, mount)
        return total


# A scan denser than the map (a 0.1 deg LiDAR on a 0.1 m grid) costs a ray trace per beam for
# nothing: beams closer than POOL_SPACING cells apart at range_max are pooled into one.
POOL_SPACING = 1.0


def pool_factor(angle_increment: float, range_max: float, resolution: float) -> int:
    """How many consecutive beams make one traced beam (1: none pooled)."""
    if not (math.isfinite(angle_increment) and angle_increment > 0 and math.isfinite(range_max) and range_max > 0):
        return 1  # the map refuses the header
    return max(1, int(POOL_SPACING * resolution / range_max / angle_increment))


def _classes(ranges: np.ndarray, range_min: float, range_max: float) -> tuple[np.ndarray, np.ndarray]:
    """The map's classes of beams (local_map.RollingCostmap.update): returns, no returns."""
    finite = np.isfinite(ranges)
    with np.errstate(invalid="ignore"):
        hit = finite & (ranges >= max(range_min, 1e-6)) & (ranges <= range_max)
        return hit, np.isposinf(ranges) | (finite & (ranges > range_max))


def _pooled(ranges: np.ndarray, hit: np.ndarray, no_return: np.ndarray, k: int) -> np.ndarray:
    """Groups of ``k`` beams -> one: its nearest return (conservative), else no return (inf) if
    any beam had none, else invalid (NaN)."""
    groups = -(-ranges.size // k)
    pad = groups * k - ranges.size
    r = np.pad(np.where(hit, ranges, np.inf), (0, pad), constant_values=np.inf).reshape(groups, k)
    h = np.pad(hit, (0, pad)).reshape(groups, k).any(axis=1)
    nr = np.pad(no_return, (0, pad)).reshape(groups, k).any(axis=1)
    return np.where(h, r.min(axis=1), np.where(nr, np.inf, np.nan))
