"""A rolling, robot-centred local costmap built only from 2D laser scans (unknown map).

The grid is fixed in the odom frame and scrolls by whole cells as the robot moves, so a cell
keeps its evidence while it stays in the window. Each scan clears the cells along every ray
(log-odds miss) and marks the cell of every return (log-odds hit); cells leaving the window are
forgotten and new ones start unknown, which the controller treats as free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .costmap import CircleFootprint, Costmap, InflationConfig
from .dynamics import VehicleConfig
from .frames import MAX_POSITION_M, PlanarMount
from .param_meta import group, param


@dataclass(frozen=True)
class LocalMapConfig:
    # window edge (m); the LiDAR sees 10 m, so +-10 m around the robot
    size: float = field(default=20.0, metadata=param(
        "edge of the robot-centred window (m)", unit="m", range=(1.0, 200.0)))
    resolution: float = field(default=0.1, metadata=param("cell size (m)", unit="m", range=(0.01, 1.0)))
    hit_log_odds: float = field(default=0.9, metadata=param("log-odds added for a return", range=(0.001, 10.0)))
    miss_log_odds: float = field(default=-0.4, metadata=param(
        "log-odds added along a ray (negative)", range=(-10.0, -0.001)))
    min_log_odds: float = field(default=-2.0, metadata=param("lower clamp of the evidence", range=(-100.0, 0.0)))
    max_log_odds: float = field(default=3.5, metadata=param("upper clamp of the evidence", range=(0.0, 100.0)))
    occupied_log_odds: float = field(default=0.5, metadata=param(
        "evidence above which a cell is an obstacle", range=(-100.0, 100.0)))
    clear_on_no_return: bool = field(default=True, metadata=param(
        "a beam without return clears its ray up to range_max"))
    # A LiDAR behind the rear axle, or one whose field of view takes in part of the truck (a cab,
    # a roll cage), returns from its own body: mapped, they sat under the footprint, so every plan
    # collided at t = 0 and the truck stood "stuck" for good. Nav2 clears the footprint for this.
    ignore_footprint_returns: bool = field(default=True, metadata=param(
        "a return inside the footprint rectangle (the vehicle's own body) is ignored: no mark, no clearing"))
    inflation: InflationConfig = field(default=InflationConfig(), metadata=group(""))

    def __post_init__(self) -> None:
        if not (self.resolution > 0 and self.size >= 4 * self.resolution):
            raise ValueError(f"local map size={self.size} / resolution={self.resolution} are invalid")
        if not (self.hit_log_odds > 0 > self.miss_log_odds):
            raise ValueError("hit_log_odds must be > 0 and miss_log_odds < 0")
        if not (self.min_log_odds < self.occupied_log_odds < self.max_log_odds):
            raise ValueError("need min_log_odds < occupied_log_odds < max_log_odds")

    @property
    def cells(self) -> int:
        return int(math.ceil(self.size / self.resolution))


@dataclass
class ScanStats:
    """What one update did with the beams it was given."""

    beams: int = 0
    hits: int = 0
    no_return: int = 0
    invalid: int = 0  # NaN, negative, zero or below range_min


class RollingCostmap:
    def __init__(self, config: LocalMapConfig = LocalMapConfig(), vehicle: VehicleConfig = VehicleConfig()) -> None:
        self.config = config
        self.footprint = CircleFootprint.covering(vehicle)
        self._body = (vehicle.footprint_offset, vehicle.length / 2, vehicle.width / 2)  # centre x, half sides
        n = config.cells
        self.log_odds = np.zeros((n, n), dtype=np.float32)
        self.origin_cell = None  # (col, row) of the window's lower-left cell in the global cell lattice
        self._cached: Costmap | None = None

    # -- window ---------------------------------------------------------------------------------
    def _recentre(self, x: float, y: float) -> None:
        res, n = self.config.resolution, self.config.cells
        target = np.array([math.floor(x / res) - n // 2, math.floor(y / res) - n // 2])
        if self.origin_cell is None:
            self.origin_cell = target
            return
        shift = target - self.origin_cell
        if not shift.any():
            return
        dc, dr = int(shift[0]), int(shift[1])
        moved = np.zeros_like(self.log_odds)
        if abs(dc) < n and abs(dr) < n:
            src_r = slice(max(dr, 0), n + min(dr, 0))
            dst_r = slice(max(-dr, 0), n + min(-dr, 0))
            src_c = slice(max(dc, 0), n + min(dc, 0))
            dst_c = slice(max(-dc, 0), n + min(-dc, 0))
            moved[dst_r, dst_c] = self.log_odds[src_r, src_c]
        self.log_odds = moved
        self.origin_cell = target
        self._cached = None

    @property
    def origin(self) -> np.ndarray:
        return self.origin_cell * self.config.resolution

    def adopt(self, other: RollingCostmap) -> None:
        """Take over ``other``'s evidence (a live change of the map's settings must not forget the
        obstacles it saw): the window centred where ``other``'s was, each cell given the value of
        ``other``'s cell under its centre, clamped to this map's log-odds bounds."""
        if other.origin_cell is None:
            return
        res, n = self.config.resolution, self.config.cells
        if (res, n) == (other.config.resolution, other.config.cells):
            self.origin_cell, self.log_odds = other.origin_cell.copy(), other.log_odds.copy()
        else:
            centre = other.origin + 0.5 * other.config.cells * other.config.resolution
            self.origin_cell = None
            self._recentre(float(centre[0]), float(centre[1]))
            centres = (np.arange(n) + 0.5) * res
            cols = np.floor((self.origin_cell[0] * res + centres) / other.config.resolution).astype(np.int64)
            rows = np.floor((self.origin_cell[1] * res + centres) / other.config.resolution).astype(np.int64)
            cols, rows = cols - other.origin_cell[0], rows - other.origin_cell[1]
            m = other.config.cells
            keep_c, keep_r = (cols >= 0) & (cols < m), (rows >= 0) & (rows < m)
            self.log_odds[:] = 0.0
            self.log_odds[np.ix_(keep_r, keep_c)] = other.log_odds[np.ix_(rows[keep_r], cols[keep_c])]
        np.clip(self.log_odds, self.config.min_log_odds, self.config.max_log_odds, out=self.log_odds)
        self._cached = None

    # -- updates --------------------------------------------------------------------------------
    def update(
        self,
        pose: np.ndarray,
        ranges: np.ndarray,
        angle_min: float,
        angle_increment: float,
        range_min: float,
        range_max: float,
        sensor_offset: float | PlanarMount = 0.0,
    ) -> ScanStats:
        """Fuse one scan taken at ``pose`` (x, y, theta) of the base frame. ``sensor_offset`` is
        the LiDAR's planar mount in that frame (position, yaw, mirrored when upside down), or a
        plain number: the LiDAR that far ahead, facing forward."""
        mount = sensor_offset if isinstance(sensor_offset, PlanarMount) else PlanarMount.forward(sensor_offset)
        pose = np.asarray(pose, dtype=float)
        ranges = np.asarray(ranges, dtype=float).ravel()
        if pose.shape != (3,) or not np.isfinite(pose).all():
            raise ValueError(f"scan pose must be 3 finite numbers, got {pose!r}")
        if not np.abs(pose[:2]).max() <= MAX_POSITION_M:  # the cell indices would overflow (frames.py)
            raise ValueError(f"scan pose {pose.tolist()!r} is beyond +-{MAX_POSITION_M:g} m")
        if not (math.isfinite(angle_min) and math.isfinite(angle_increment) and angle_increment > 0):
            raise ValueError(f"angle_increment={angle_increment!r} must be a positive number")
        if not (math.isfinite(range_max) and range_max > 0 and 0 <= range_min < range_max):
            raise ValueError(f"range limits [{range_min!r}, {range_max!r}] are invalid")
        self._recentre(pose[0], pose[1])
        stats = ScanStats(beams=ranges.size)
        if ranges.size == 0:
            return stats
        cfg, res, n = self.config, self.config.resolution, self.config.cells
        sx, sy = mount.origin(pose)
        angles = mount.world_angles(pose[2], angle_min + angle_increment * np.arange(ranges.size))

        finite = np.isfinite(ranges)
        hit = finite & (ranges >= max(range_min, 1e-6)) & (ranges <= range_max)
        no_return = (np.isposinf(ranges) | (finite & (ranges > range_max)))
        stats.hits = int(hit.sum())
        stats.no_return = int(no_return.sum())
        stats.invalid = int(ranges.size - stats.hits - stats.no_return)

        # Clearing: free space up to (not including) each return, or to range_max for no return.
        free_len = np.where(hit, ranges - res, np.where(no_return & cfg.clear_on_no_return, range_max, 0.0))
        free_len = np.minimum(free_len, range_max)
        cos, sin = np.cos(angles), np.sin(angles)
        hit_range = np.where(hit, ranges, 0.0)  # the returns' end points (0 m for the other beams)
        end_x, end_y = sx + cos * hit_range, sy + sin * hit_range
        steps = np.arange(0.0, range_max, 0.5 * res)  # the samples along a ray
        cleared = (self._cleared_numpy if not kernels.HAVE_NUMBA else self._cleared)(
            sx, sy, cos, sin, free_len, hit, end_x, end_y, steps)
        self.log_odds[cleared] += cfg.miss_log_odds
        if stats.hits:
            self._add(end_x[hit], end_y[hit], cfg.hit_log_odds)  # applied after the misses, so a return wins
        np.clip(self.log_odds, cfg.min_log_odds, cfg.max_log_odds, out=self.log_odds)
        self._cached = None
        return stats

    def footprint_returns(self, ranges: np.ndarray, angle_min: float, angle_increment: float,
                          mount: PlanarMount) -> np.ndarray:
        """Beams whose return lies inside the footprint rectangle (bool, one per beam): the
        vehicle's own body. The rectangle is fixed in the base frame, so no pose is needed."""
        ranges = np.asarray(ranges, dtype=float).ravel()
        centre, half_l, half_w = self._body
        angles = mount.world_angles(0.0, angle_min + angle_increment * np.arange(ranges.size))
        with np.errstate(invalid="ignore"):
            bx = mount.x + ranges * np.cos(angles) - centre
            by = mount.y + ranges * np.sin(angles)
            return np.isfinite(ranges) & (np.abs(bx) < half_l) & (np.abs(by) < half_w)

    def _cleared(self, sx, sy, cos, sin, free_len, hit, end_x, end_y, steps) -> np.ndarray:
        """(n, n) bool: the window cells the rays clear (compiled; ``_cleared_numpy`` is the reference)."""
        res, n = self.config.resolution, self.config.cells
        touched = np.zeros(n * n, dtype=bool)
        kernels.mark_rays(float(sx), float(sy), cos, sin, free_len, hit, end_x, end_y, steps, res,
                          int(self.origin_cell[0]), int(self.origin_cell[1]), n, touched)
        return touched.reshape(n, n)

    def _cleared_numpy(self, sx, sy, cos, sin, free_len, hit, end_x, end_y, steps) -> np.ndarray:
        """(n, n) bool: the cells of every ray's samples (at ``steps`` along it) up to its free length,
        not a return's own cell."""
        res = self.config.resolution
        along = (steps[None, :] <= free_len[:, None]) & (free_len[:, None] > 0)  # no free length: no miss
        px = sx + cos[:, None] * steps[None, :]
        py = sy + sin[:, None] * steps[None, :]
        # Not the return's own cell: a diagonal ray's last sample can lie in it (a cell diagonal is
        # longer than the one-cell margin); only samples within 1.5 cells of the return can be.
        b, k = np.nonzero(along & hit[:, None] & (steps > free_len[:, None] - 0.5 * res))
        own = (np.floor(px[b, k] / res) == np.floor(end_x[b] / res)) & (
            np.floor(py[b, k] / res) == np.floor(end_y[b] / res))
        along[b[own], k[own]] = False
        return self._touched(px[along], py[along])

    def _touched(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(n, n) bool: the window cells the points (x, y) fall in."""
        res, n = self.config.resolution, self.config.cells
        col = np.floor(x / res).astype(np.int64) - self.origin_cell[0]
        row = np.floor(y / res).astype(np.int64) - self.origin_cell[1]
        inside = (col >= 0) & (col < n) & (row >= 0) & (row < n)
        touched = np.zeros((n, n), dtype=bool)  # a mark per cell, not np.unique's sort (~1 ms a scan)
        touched[row[inside], col[inside]] = True
        return touched

    def _add(self, x: np.ndarray, y: np.ndarray, amount: float) -> None:
        """Add ``amount`` once to every window cell touched by the points."""
        self.log_odds[self._touched(x, y)] += amount

    def clear(self) -> None:
        self.log_odds[:] = 0.0
        self._cached = None

    # -- queries --------------------------------------------------------------------------------
    @property
    def occupied(self) -> np.ndarray:
        return self.log_odds > self.config.occupied_log_odds

    def costmap(self) -> Costmap:
        """The current window as a Costmap (outside the window: unknown, treated as free)."""
        if self.origin_cell is None:
            raise RuntimeError("the local map has no scan yet")
        if self._cached is None:
            self._cached = Costmap(self.occupied, self.config.resolution, self.origin, self.footprint,
                                   self.config.inflation, outside_cost=0.0)
        return self._cached
