"""Odometry as tracks, ROS-free: a time-span pose history, gaps and jumps, poses at a stamp.

A *track* is a run of odometry that can be trusted to be continuous. A gap longer than
``gap_s`` (the navigator's ``stale_timeout``) ends it: the vehicle was stopped by staleness and
may have been moved, so the next pose starts a new track. A step in position or yaw that the
vehicle cannot make in the time between two messages is a jump: refused until ``confirm``
consistent messages agree on the new place, which then start a new track. Whatever looks at
motion (the goal test, the pose of a scan) stays inside one track, so it never spans a gap or a
jump.

The history holds ``span_s`` of poses, not a message count, so its meaning does not change with
the odometry rate, and at most ``capacity`` samples, so its memory does not either: samples
closer than ``span_s / capacity`` are merged (the newest kept). One message costs a few scalar
writes into preallocated arrays; lookups are a binary search.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_NS = 1_000_000_000


def wrap(angle: float) -> float:
    """``angle`` in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class TrackConfig:
    span_s: float = 2.0  # s of poses kept for lookups
    gap_s: float = 0.5  # s without odometry after which the next pose starts a new track
    speed_max: float = 4.0  # m/s the vehicle can drive (either way)
    yaw_rate_max: float = 4.6  # rad/s it can turn
    jump_margin_m: float = 1.0  # noise and small relocations that are not a jump
    jump_margin_rad: float = 0.35  # 20 deg
    confirm: int = 3  # consistent messages that make a jump believed
    capacity: int = 4096  # samples kept at most (2 s at 2 kHz)

    def __post_init__(self) -> None:
        for name in ("span_s", "gap_s", "speed_max", "yaw_rate_max"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"TrackConfig.{name}={value!r} must be finite and > 0")
        if not (self.jump_margin_m >= 0 and self.jump_margin_rad >= 0):
            raise ValueError("TrackConfig jump margins must be >= 0")
        if self.confirm < 1 or self.capacity < 4:
            raise ValueError(f"TrackConfig confirm={self.confirm} must be >= 1 and capacity={self.capacity} >= 4")


@dataclass(frozen=True)
class Verdict:
    """What one odometry message did: refused (why), and/or started a new track (why)."""

    refused: str | None = None
    new_track: str | None = None


_ACCEPTED = Verdict()


class PoseHistory:
    """Stamped poses in stamp order, ``span`` of time and ``capacity`` samples at most."""

    def __init__(self, span_ns: int, capacity: int) -> None:
        self.span_ns = int(span_ns)
        self.capacity = int(capacity)
        self._min_step = max(1, self.span_ns // self.capacity)
        self._t = np.empty(2 * self.capacity, np.int64)
        self._p = np.empty((2 * self.capacity, 3))
        self._lo = self._hi = 0

    def __len__(self) -> int:
        return self._hi - self._lo

    def clear(self) -> None:
        self._lo = self._hi = 0

    @property
    def stamps(self) -> np.ndarray:
        return self._t[self._lo:self._hi]

    @property
    def poses(self) -> np.ndarray:
        return self._p[self._lo:self._hi]

    def newest(self) -> tuple[int, np.ndarray]:
        return int(self._t[self._hi - 1]), self._p[self._hi - 1]

    def oldest_ns(self) -> int:
        return int(self._t[self._lo])

    def append(self, stamp_ns: int, pose: np.ndarray) -> None:
        """Add a pose no older than the newest one (the caller checks the order)."""
        lo, hi = self._lo, self._hi
        if hi - lo >= 2 and stamp_ns - self._t[hi - 2] < self._min_step:
            hi -= 1  # too close to the one before the newest: replace the newest
        elif hi - lo >= 1 and stamp_ns == self._t[hi - 1]:
            hi -= 1  # same stamp: the newer message wins
        elif hi == self._t.size:  # no room at the end: move the kept samples to the front
            keep = min(hi - lo, self.capacity - 1)
            self._t[:keep] = self._t[hi - keep:hi]
            self._p[:keep] = self._p[hi - keep:hi]
            lo, hi = 0, keep
        self._t[hi] = stamp_ns
        self._p[hi] = pose
        hi += 1
        if hi - lo > self.capacity:
            lo += 1
        self._lo, self._hi = lo, hi

    def drop_newer_than(self, stamp_ns: int) -> int:
        """Remove the samples stamped after ``stamp_ns``; returns how many."""
        keep = int(np.searchsorted(self.stamps, stamp_ns, side="right"))
        dropped = len(self) - keep
        self._hi = self._lo + keep
        return dropped

    def at(self, stamp_ns: int) -> np.ndarray | None:
        """The pose at ``stamp_ns`` inside the history (linear in x, y, shortest arc in yaw);
        None outside it or older than ``span`` before the newest sample."""
        n = len(self)
        if n == 0:
            return None
        t = self.stamps
        if stamp_ns < t[0] or stamp_ns > t[-1] or t[-1] - stamp_ns > self.span_ns:
            return None
        i = int(np.searchsorted(t, stamp_ns, side="right"))  # t[i - 1] <= stamp < t[i]
        if i == n:
            return self._p[self._hi - 1].copy()
        return _interpolate(int(t[i - 1]), self._p[self._lo + i - 1], int(t[i]), self._p[self._lo + i], stamp_ns)

    def since(self, stamp_ns: int) -> np.ndarray:
        """(K, 3) the path from ``stamp_ns`` (interpolated; from the oldest sample if older) to
        the newest sample."""
        t, n = self.stamps, len(self)
        i = int(np.searchsorted(t, stamp_ns, side="right"))
        if i == 0:
            return self.poses.copy()
        if i == n:
            return self.poses[-1:].copy()
        start = _interpolate(int(t[i - 1]), self._p[self._lo + i - 1], int(t[i]), self._p[self._lo + i], stamp_ns)
        return np.vstack([start[None], self.poses[i:]])


def _interpolate(t0: int, p0: np.ndarray, t1: int, p1: np.ndarray, t: int) -> np.ndarray:
    if t == t0:
        return p0.copy()  # exactly the sample (bag replay reproduces the recorded map bit for bit)
    w = (t - t0) / (t1 - t0)
    return np.array([p0[0] + w * (p1[0] - p0[0]), p0[1] + w * (p1[1] - p0[1]),
                     wrap(p0[2] + w * wrap(p1[2] - p0[2]))])


class OdometryTracker:
    """Accepts odometry messages into tracks; see the module docstring."""

    def __init__(self, config: TrackConfig = TrackConfig()) -> None:
        self.config = config
        self.history = PoseHistory(int(config.span_s * _NS), config.capacity)
        self.track = 0  # 0: no odometry yet; then 1, 2, ... (one per track)
        self.track_start_ns = -1
        self._pending: list[tuple[int, np.ndarray]] = []  # messages after a jump, awaiting confirmation

    def configure(self, config: TrackConfig) -> None:
        """New limits; the history is kept (re-bounded if its span or capacity changed)."""
        if (config.span_s, config.capacity) != (self.config.span_s, self.config.capacity):
            old = self.history
            self.history = PoseHistory(int(config.span_s * _NS), config.capacity)
            for t, p in zip(old.stamps.tolist(), old.poses):
                self.history.append(t, p)
        self.config = config

    @property
    def newest(self) -> tuple[int, np.ndarray] | None:
        return self.history.newest() if len(self.history) else None

    @property
    def jump_pending_since(self) -> int | None:
        """Stamp of the first message of an unconfirmed jump (poses after it are unknown)."""
        return self._pending[0][0] if self._pending else None

    def accept(self, stamp_ns: int, pose: np.ndarray) -> Verdict:
        """Take one finite pose (the caller checks finiteness and frames)."""
        if not len(self.history):
            return self._start(stamp_ns, [(stamp_ns, pose)], None if self.track == 0 else "odom track restarted")
        last_ns, last = self.history.newest()
        newest_ns = self._pending[-1][0] if self._pending else last_ns  # a pending jump's newest counts too
        if stamp_ns < newest_ns:
            return Verdict(refused="odom refused: stamp older than the previous odometry (out of order)")
        gap = (stamp_ns - last_ns) / _NS
        if gap > self.config.gap_s:
            return self._start(stamp_ns, [(stamp_ns, pose)],
                               f"odom gap of {gap:.3f} s (> stale_timeout {self.config.gap_s:g} s): "
                               f"new track, local map cleared")
        step = self._jump(last_ns, last, stamp_ns, pose)
        if step is None:
            self._pending = []
            self.history.append(stamp_ns, pose)
            return _ACCEPTED
        if self._pending and self._jump(*self._pending[-1], stamp_ns, pose) is None:
            self._pending.append((stamp_ns, pose))
        else:
            self._pending = [(stamp_ns, pose)]
        if len(self._pending) < self.config.confirm:
            return Verdict(refused=f"odom refused: jump of {step} in {gap:.3f} s")
        return self._start(self._pending[0][0], self._pending, f"odom jump of {step} confirmed: local map cleared")

    def _jump(self, t0: int, p0: np.ndarray, t1: int, p1: np.ndarray) -> str | None:
        """None if the vehicle can go from p0 to p1 in t1 - t0, else the step as text."""
        dt = max(t1 - t0, 0) / _NS
        c = self.config
        dist = math.hypot(p1[0] - p0[0], p1[1] - p0[1])
        turn = abs(wrap(p1[2] - p0[2]))
        if dist <= c.speed_max * dt + c.jump_margin_m and turn <= c.yaw_rate_max * dt + c.jump_margin_rad:
            return None
        return f"{dist:.2f} m / {math.degrees(turn):.0f} deg"

    def _start(self, start_ns: int, samples: list[tuple[int, np.ndarray]], why: str | None) -> Verdict:
        self.history.clear()
        for t, p in samples:
            self.history.append(t, p)
        self._pending = []
        self.track += 1
        self.track_start_ns = start_ns
        return Verdict(new_track=why)

    def drop_newer_than(self, stamp_ns: int) -> int:
        return self.history.drop_newer_than(stamp_ns)

    def pose_at(self, stamp_ns: int, hold_ns: int, slack_ns: int = 0) -> np.ndarray | None:
        """The pose of the current track at ``stamp_ns``. Up to ``hold_ns`` after the newest
        sample the newest pose is held; before the very first track's start ``slack_ns`` is
        allowed (not across a restart: that pose belongs to another track). None: unknown."""
        if not len(self.history):
            return None
        pending = self.jump_pending_since
        if pending is not None and stamp_ns >= pending:
            return None  # the vehicle may have been moved: wait for the jump to be decided
        first, (last_ns, last) = self.history.oldest_ns(), self.history.newest()
        if stamp_ns > last_ns:
            return last.copy() if stamp_ns - last_ns <= hold_ns else None
        if stamp_ns < first:  # only before the very first odometry, and only just before it
            ok = self.track == 1 and first == self.track_start_ns and first - stamp_ns <= slack_ns
            return self.history.poses[0].copy() if ok else None
        return self.history.at(stamp_ns)

    def path_since(self, stamp_ns: int) -> np.ndarray:
        """(K, 3) the current track's poses from ``stamp_ns`` (or its oldest) to the newest."""
        return self.history.since(stamp_ns)


def path_distance(point: np.ndarray, poses: np.ndarray) -> float:
    """Distance from ``point`` (x, y) to the path through ``poses`` (K, 3), each pair of
    consecutive poses joined by the constant-curvature arc of their heading change (the path a
    vehicle sweeps at constant steering, not the chord across the turn)."""
    poses = np.asarray(poses, dtype=float)
    if len(poses) == 1:
        return float(math.hypot(*(poses[0, :2] - point)))
    p0, p1 = poses[:-1, :2], poses[1:, :2]
    chord = p1 - p0
    d = np.hypot(chord[:, 0], chord[:, 1])
    turn = np.clip((poses[1:, 2] - poses[:-1, 2] + math.pi) % (2 * math.pi) - math.pi,
                   -math.pi + 1e-6, math.pi - 1e-6)
    beta = 0.5 * turn
    # straight (or no motion): the segment
    denom = np.maximum(d * d, 1e-18)
    s = np.clip(((point - p0) * chord).sum(axis=1) / denom, 0.0, 1.0)
    near = p0 + s[:, None] * chord
    best = np.hypot(*(near - point).T)
    arc = (np.abs(beta) > 1e-6) & (d > 1e-9)
    if arc.any():
        b, dd, a0, a1, ch = beta[arc], d[arc], p0[arc], p1[arc], chord[arc]
        u = ch / dd[:, None]
        n = np.stack([-u[:, 1], u[:, 0]], axis=1)  # left normal of the chord
        mid = 0.5 * (a0 + a1)
        centre = mid + n * (0.5 * dd / np.tan(b))[:, None]
        radius = 0.5 * dd / np.abs(np.sin(b))
        rel = point - centre
        r = np.maximum(np.hypot(rel[:, 0], rel[:, 1]), 1e-12)
        q = centre + rel * (radius / r)[:, None]  # nearest point of the circle
        on_arc = ((q - mid) * n).sum(axis=1) * np.sign(b) <= 1e-12  # the arc bulges away from the centre
        ends = np.minimum(np.hypot(*(a0 - point).T), np.hypot(*(a1 - point).T))
        best[arc] = np.where(on_arc, np.abs(r - radius), ends)
    return float(best.min())
