"""The input gate: which odometry and scans a cycle may use, and why the rest is refused.

It owns the odometry tracker (``odometry.py``: tracks, gaps, jumps, the pose history), the
odometry frame, the odometry held back for the next cycle and the scan queue. It never reads a
clock: stamps are compared with the cycle time the navigator passes in. A stamp from further
ahead than the clock-skew allowance would keep stale data "fresh", so it is refused; odometry
stamped after the last cycle time + period + skew waits for the next cycle (where the time is
known) instead of entering the track, as a far-future stamp must not end the track as a "gap".
Every refusal is counted and appended to the ``faults`` list it shares with the navigator
(the cycle reports them in arrival order).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterator

import numpy as np

from .frames import MAX_POSITION_M, MAX_YAW_RAD, PlanarMount
from .odometry import OdometryTracker, TrackConfig, wrap

MAX_CLOCK_SKEW_NS = 200_000_000
MAX_DEFERRED_ODOM = 64
# A cycle records the stamps of the odometry and scans offered since the previous one (replay
# offers the same); beyond this many of one kind (a flood) only their count and stamp range.
MAX_RECORDED_STAMPS = 64
MAX_BEAMS = 20_000  # more than any 2D LiDAR; bounds the cost of one map update
MAX_SCANS_PER_CYCLE = 8  # a flood of scans (a driver gone mad) must not stretch the cycle
# Deskew: a sweep is fused in up to this many beam segments, each from the pose at its middle
# beam's time; as many as keep each segment's motion within DESKEW_STEP_M / DESKEW_STEP_RAD.
MAX_SWEEP_S = 1.0  # longer than any 2D LiDAR's revolution: a time_increment beyond is wrong
MAX_SEGMENTS = 64
DESKEW_STEP_M, DESKEW_STEP_RAD = 0.01, 0.004
# The end of a sweep is often newer than the newest odometry (the scan is published when the
# sweep ends): its poses follow the newest velocity for at most this long, then are held.
MAX_EXTRAPOLATION_NS = 200_000_000
VELOCITY_SPAN_NS = 20_000_000  # odometry noise over a shorter span would dominate the velocity

# The cycle statuses the gate decides (navigator.py has the rest).
WAITING, STALE_ODOM, STALE_SCAN = "waiting", "stale_odom", "stale_scan"


@dataclass(frozen=True)
class Scan:
    """The fields of a sensor_msgs/LaserScan the map needs (ranges in m, inf = no return)."""

    ranges: np.ndarray
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    angle_max: float = math.nan  # when known, the beam count must agree with the angles
    mount: PlanarMount | None = None  # the LiDAR in the base frame (from TF); None: the configured one
    # s between consecutive entries of ``ranges`` (LaserScan.time_increment: the stamp is the
    # first beam's time); negative: the entries run backwards in time (a reversed listing).
    # 0: an instantaneous scan (simulators), fused from the pose at its stamp.
    time_increment: float = 0.0
    frame: str = ""  # header.frame_id (each LiDAR's mount is tracked by its frame)
    # TF gives this LiDAR's mount but it cannot be used (frames.lidar_mount): the scan is refused
    mount_problem: str = ""

    def beam_times(self) -> np.ndarray:
        """Seconds after the stamp at which each entry of ``ranges`` was measured."""
        n, ti = np.asarray(self.ranges).size, self.time_increment
        order = np.arange(n) if ti >= 0 else np.arange(n)[::-1]
        return order * abs(ti)


@dataclass(frozen=True)
class Offered:
    """The stamps of the messages of one kind given to the gate since the previous cycle, in
    arrival order, refused ones too (``stamps``; None after a flood of more than
    ``MAX_RECORDED_STAMPS``: then only ``count`` and the range ``low`` .. ``high``)."""

    stamps: tuple[int, ...] | None = ()
    count: int = 0
    low: int = -1
    high: int = -1


class _OfferLog:
    def __init__(self) -> None:
        self._clear()

    def _clear(self) -> None:
        self._stamps: list[int] = []
        self._count, self._low, self._high = 0, -1, -1

    def add(self, stamp_ns: int) -> None:
        self._low = stamp_ns if self._count == 0 else min(self._low, stamp_ns)
        self._high = stamp_ns if self._count == 0 else max(self._high, stamp_ns)
        self._count += 1
        if self._count <= MAX_RECORDED_STAMPS:  # memory stays bounded in a flood
            self._stamps.append(stamp_ns)

    def take(self) -> Offered:
        out = Offered(tuple(self._stamps) if self._count <= MAX_RECORDED_STAMPS else None,
                      self._count, self._low, self._high)
        self._clear()
        return out


@dataclass(frozen=True)
class GateConfig:
    track: TrackConfig  # the odometry tracker's gap and jump limits
    stale_timeout: float  # s: older data may not be planned from
    period: float  # s: the control period

    @property
    def stale_ns(self) -> int:
        return int(self.stale_timeout * 1e9)

    @property
    def period_ns(self) -> int:
        return int(self.period * 1e9)


@dataclass(frozen=True)
class Freshness:
    """The newest odometry a cycle may plan from (``status`` None), or the status that stops it."""

    status: str | None
    odom_ns: int = -1
    pose: np.ndarray | None = None


Queued = tuple[int, Scan]
# (stamp, scan, the base pose at its stamp (3,) or, for a sweep the vehicle moved during, the poses
# (S, 3) of its S equal contiguous beam segments (np.array_split order): scan_fusion.py deskews)
Admitted = tuple[int, Scan, np.ndarray]


# Stamps this far from the cycle time are no latency: the publisher runs on another clock.
OTHER_CLOCK_NS = 60_000_000_000


def _clock_hint(delta_ns: int) -> str:
    return (" (stamped on another clock: system time against /clock, use_sim_time set on one node only?)"
            if abs(delta_ns) > OTHER_CLOCK_NS else "")


def _arc_ahead(p0: np.ndarray, p1: np.ndarray, dt: float, ahead: float) -> np.ndarray:
    """The pose ``ahead`` s after ``p1`` on the arc of constant speed and yaw rate that took
    ``p0`` to ``p1`` in ``dt`` s (a straight line when the heading did not change)."""
    turn = wrap(float(p1[2] - p0[2]))
    chord = np.array([p1[0] - p0[0], p1[1] - p0[1]])
    mid = float(p0[2]) + 0.5 * turn  # an arc's chord runs along its mean heading
    sign = 1.0 if float(np.dot(chord, [math.cos(mid), math.sin(mid)])) >= 0 else -1.0
    half = 0.5 * turn
    length = float(np.hypot(*chord)) * (half / math.sin(half) if abs(half) > 1e-9 else 1.0)  # arc from chord
    v, w = sign * length / dt, turn / dt
    th0, th1 = float(p1[2]), float(p1[2]) + w * ahead
    if abs(w) < 1e-9:
        dx, dy = v * ahead * math.cos(th0), v * ahead * math.sin(th0)
    else:
        dx, dy = v / w * (math.sin(th1) - math.sin(th0)), -v / w * (math.cos(th1) - math.cos(th0))
    return np.array([float(p1[0]) + dx, float(p1[1]) + dy, wrap(th1)])


class InputGate:
    """Odometry and scans in; per cycle, the admitted scans with their poses and the fresh pose."""

    def __init__(self, config: GateConfig, faults: list[str], on_new_track: Callable[[], None]) -> None:
        self.config = config
        self.faults = faults
        self._on_new_track = on_new_track  # a gap or a confirmed jump: the navigator voids its state
        self.odom = OdometryTracker(config.track)
        self._deferred: list[tuple[int, np.ndarray]] = []  # odometry stamped beyond _odom_horizon_ns
        self._odom_horizon_ns: int | None = None  # last cycle + period + skew (None before the first)
        self._scans: list[Queued] = []
        self.odom_frame = ""  # the first frame seen; odometry in another frame is refused
        self.odom_refused = 0
        self.scans_refused = 0  # flood-capped, bad header, bad stamp, no pose
        self.tracks_restarted = 0  # odometry gaps and confirmed jumps
        # what was given since the last cycle, for its record (replay gives the same: a message the
        # node's transport lost, but the recorder kept, is then not given)
        self.odom_offered, self.scans_offered = _OfferLog(), _OfferLog()

    def configure(self, config: GateConfig) -> None:
        self.config = config
        self.odom.configure(config.track)

    def reset(self) -> None:
        """Forget the odometry and the queued scans (the clock jumped back)."""
        self.odom = OdometryTracker(self.config.track)
        self._deferred, self._scans = [], []

    # -- odometry ---------------------------------------------------------------------------------
    def on_odom(self, stamp_ns: int, pose: np.ndarray, frame: str = "") -> str | None:
        """Take one odometry message; returns why it was refused (None: accepted, or held for
        the next cycle)."""
        stamp_ns = int(stamp_ns)
        self.odom_offered.add(stamp_ns)
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (3,) or not np.isfinite(pose).all():
            return self.refuse_odom(f"odom refused: non-finite pose {np.round(pose, 3).tolist()}")
        if not np.abs(pose[:2]).max() <= MAX_POSITION_M:
            return self.refuse_odom(f"odom refused: position ({pose[0]:.6g}, {pose[1]:.6g}) m is beyond "
                                    f"+-{MAX_POSITION_M:g} m")
        if not abs(pose[2]) <= MAX_YAW_RAD:
            return self.refuse_odom(f"odom refused: yaw {pose[2]:.6g} rad is beyond +-{MAX_YAW_RAD:g} rad")
        if frame and self.odom_frame and frame != self.odom_frame:
            return self.refuse_odom(f"odom refused: frame {frame!r} differs from the odometry frame {self.odom_frame!r}")
        if self._odom_horizon_ns is not None and stamp_ns > self._odom_horizon_ns:
            if len(self._deferred) >= MAX_DEFERRED_ODOM:
                return self.refuse_odom(f"odom refused: more than {MAX_DEFERRED_ODOM} messages stamped "
                                         f"after the last cycle")
            self._deferred.append((stamp_ns, pose))  # decided at the next cycle, when the time is known
            return None
        return self._accept_odom(stamp_ns, pose, frame)

    def _accept_odom(self, stamp_ns: int, pose: np.ndarray, frame: str) -> str | None:
        verdict = self.odom.accept(stamp_ns, pose)
        if verdict.refused is not None:
            return self.refuse_odom(verdict.refused)
        self.odom_frame = self.odom_frame or frame
        if verdict.new_track is not None:
            self.tracks_restarted += 1
            self.faults.append(verdict.new_track)
            self._on_new_track()
        return None

    def refuse_odom(self, reason: str) -> str:
        """Count and name refused odometry (also the node's frame checks, before the gate)."""
        self.odom_refused += 1
        self.faults.append(reason)
        return reason

    def begin_cycle(self, now_ns: int) -> None:
        """At the start of a cycle: the held-back odometry is refused if still in the future,
        else taken in stamp order; later arrivals are held back beyond now + period + skew."""
        deferred, self._deferred = sorted(self._deferred, key=lambda d: d[0]), []
        for stamp, pose in deferred:
            if stamp > now_ns + MAX_CLOCK_SKEW_NS:
                self.refuse_odom(f"odom dropped: stamp {(stamp - now_ns) * 1e-9:.3f} s in the future"
                                  f"{_clock_hint(stamp - now_ns)}")
            else:
                self._accept_odom(stamp, pose, "")  # the frame was checked at arrival
        self._odom_horizon_ns = now_ns + self.config.period_ns + MAX_CLOCK_SKEW_NS

    def freshness(self, now_ns: int, last_scan_ns: int) -> Freshness:
        """The newest odometry, if it and the newest fused scan (``last_scan_ns``, -1: none) are
        fresh at ``now_ns``. Odometry from beyond the skew is dropped here, where the time is
        known: it must not keep the odometry "fresh"."""
        newest = self.odom.newest
        if newest is not None and newest[0] > now_ns + MAX_CLOCK_SKEW_NS:
            self.faults.append(f"odom dropped: stamp {(newest[0] - now_ns) * 1e-9:.3f} s in the future"
                               f"{_clock_hint(newest[0] - now_ns)}")
            self.odom_refused += self.odom.drop_newer_than(now_ns + MAX_CLOCK_SKEW_NS)
            newest = self.odom.newest
        if newest is None or last_scan_ns < 0:
            return Freshness(WAITING)
        odom_ns, pose = newest
        if now_ns - odom_ns > self.config.stale_ns:
            return Freshness(STALE_ODOM, odom_ns)
        if now_ns - last_scan_ns > self.config.stale_ns:
            return Freshness(STALE_SCAN, odom_ns)
        return Freshness(None, odom_ns, pose.copy())

    # -- scans ------------------------------------------------------------------------------------
    def on_scan(self, stamp_ns: int, scan: Scan) -> None:
        """Queue a scan; it is checked at the next cycle, when the time and its pose are known."""
        self.scans_offered.add(int(stamp_ns))
        self._scans.append((int(stamp_ns), scan))

    def take_scans(self, now_ns: int) -> Iterator[Admitted]:
        """Empty the queue now, whatever happens next (a scan whose fusion raises must not stick),
        keeping the newest ``MAX_SCANS_PER_CYCLE``; yields the admitted ones in stamp order with
        their poses. A refused one is counted and named when the iteration reaches it, so the
        faults stay in the scans' order."""
        if len(self._scans) > MAX_SCANS_PER_CYCLE:  # keep the newest arrivals
            skipped = len(self._scans) - MAX_SCANS_PER_CYCLE
            self.scans_refused += skipped
            self.faults.append(f"{skipped} scans skipped: more than {MAX_SCANS_PER_CYCLE} arrived in one cycle")
            del self._scans[:skipped]
        queued, self._scans = self._scans, []
        return self._admit(sorted(queued, key=lambda s: s[0]), now_ns)

    def _admit(self, queued: list[Queued], now_ns: int) -> Iterator[Admitted]:
        for stamp, scan in queued:
            reason = self.scan_problem(stamp, scan, now_ns)
            # an instantaneous scan past the newest odometry: moved on at its velocity (capped), not held
            pose = None if reason is not None else self._beam_pose(stamp) if scan.time_increment == 0.0 \
                else self.pose_at(stamp)
            if pose is not None and scan.time_increment != 0.0:
                pose = self._sweep_poses(stamp, scan, pose)
            if reason is None and pose is None:
                pending = self.odom.jump_pending_since is not None
                reason = "scan refused: " + ("odometry jump not yet confirmed" if pending else "no odometry at its stamp"
                                             + self._odom_offset(stamp))
            if reason is not None:
                self.scans_refused += 1
                self.faults.append(reason)
                continue
            yield stamp, scan, pose

    def _odom_offset(self, stamp: int) -> str:
        """Where the newest odometry lies from a scan stamp that has none, when farther than
        stale_timeout (a driver lagging by seconds, or on another clock)."""
        newest = self.odom.newest
        d = 0 if newest is None else stamp - int(newest[0])
        if abs(d) <= self.config.stale_ns:  # beside the history by less: the usual start-up order
            return ""
        return f" (the newest odometry is {abs(d) * 1e-9:.3f} s {'older' if d > 0 else 'newer'}{_clock_hint(d)})"

    def _sweep_poses(self, stamp: int, scan: Scan, pose: np.ndarray) -> np.ndarray:
        """The poses of the beam segments of a sweep (one pose if the vehicle did not move):
        each segment's beams are fused from where the vehicle was when they were measured, not
        from where it was at the first beam (4 m/s over a 0.1 s sweep: 0.4 m; a 4.6 rad/s turn:
        0.46 rad, 2.3 m at 5 m)."""
        times = scan.beam_times()
        n = times.size
        first, last = (self._beam_pose(stamp + int(t * 1e9)) for t in (times.min(), times.max()))
        if first is None or last is None:
            return pose
        moved, turned = float(np.hypot(*(last[:2] - first[:2]))), abs(wrap(float(last[2] - first[2])))
        segments = min(n, MAX_SEGMENTS, max(math.ceil(moved / DESKEW_STEP_M), math.ceil(turned / DESKEW_STEP_RAD), 1))
        if segments == 1:  # no motion over the sweep; past the newest odometry, the prediction, not the held pose
            return first
        poses = []
        for idx in np.array_split(np.arange(n), segments):
            p = self._beam_pose(stamp + int(float(times[idx[len(idx) // 2]]) * 1e9))
            poses.append(pose if p is None else p)
        return np.array(poses)

    def _beam_pose(self, stamp_ns: int) -> np.ndarray | None:
        """``pose_at``, but for up to MAX_EXTRAPOLATION_NS after the newest odometry the pose
        moves on at the newest velocity (over the last VELOCITY_SPAN_NS of samples; held after)."""
        history = self.odom.history
        if len(history) >= 2 and self.odom.jump_pending_since is None:
            t, p = history.stamps, history.poses
            ahead = stamp_ns - int(t[-1])
            k = max(0, int(np.searchsorted(t, int(t[-1]) - VELOCITY_SPAN_NS, side="right")) - 1)
            k = min(k, len(t) - 2)  # at least the sample before the newest
            if 0 < ahead and int(t[-1]) > int(t[k]) and self.pose_at(stamp_ns) is not None:
                return _arc_ahead(p[k], p[-1], (int(t[-1]) - int(t[k])) * 1e-9, min(ahead, MAX_EXTRAPOLATION_NS) * 1e-9)
        return self.pose_at(stamp_ns)

    def scan_problem(self, stamp: int, scan: Scan, now_ns: int) -> str | None:
        """Why a scan's header or stamp is unusable at ``now_ns`` (None: it is usable)."""
        if scan.mount_problem:
            return f"scan refused: {scan.mount_problem}"
        n = np.asarray(scan.ranges).size
        if n == 0:
            return "scan refused: empty ranges"
        if n > MAX_BEAMS:
            return f"scan refused: {n} beams (more than {MAX_BEAMS})"
        if not (math.isfinite(scan.angle_increment) and scan.angle_increment > 0):
            return f"scan refused: angle_increment={scan.angle_increment!r} must be > 0"
        if math.isfinite(scan.angle_max) and math.isfinite(scan.angle_min):
            expected = round((scan.angle_max - scan.angle_min) / scan.angle_increment) + 1
            if abs(n - expected) > 1:  # drivers differ by one on whether angle_max is included
                return f"scan refused: {n} ranges but the angles give {expected} beams"
        sweep = abs(scan.time_increment) * (n - 1)
        if not (math.isfinite(sweep) and sweep <= MAX_SWEEP_S):
            return (f"scan refused: time_increment={scan.time_increment!r} s gives a {sweep:.3g} s sweep (more than "
                    f"{MAX_SWEEP_S:g} s): set scan_deskew false if the driver's time_increment is wrong")
        if stamp > now_ns + MAX_CLOCK_SKEW_NS:
            return f"scan refused: stamp {(stamp - now_ns) * 1e-9:.3f} s in the future{_clock_hint(stamp - now_ns)}"
        if now_ns - stamp > self.config.stale_ns:
            return (f"scan refused: {(now_ns - stamp) * 1e-9:.3f} s old (stale_timeout {self.config.stale_timeout} s)"
                    f"{_clock_hint(now_ns - stamp)}")
        return None

    def pose_at(self, stamp_ns: int) -> np.ndarray | None:
        """The pose at a scan's stamp, interpolated in the odometry history; the newest pose is
        held for stamps after it (until stale), the first one for scans just before it."""
        return self.odom.pose_at(stamp_ns, hold_ns=self.config.stale_ns, slack_ns=self.config.period_ns)
