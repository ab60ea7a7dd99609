"""Occupancy grid with inflation and batched footprint queries.

The footprint rectangle is covered by a row of equal circles along the heading, so the cost
of a whole footprint is the maximum of a precomputed per-cell field at a few circle centres:
one integer lookup per circle per state, whatever the batch size (samples x steps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy import ndimage

from . import kernels
from .dynamics import VehicleConfig
from .param_meta import param


@dataclass(frozen=True)
class InflationConfig:
    """How cost decays with clearance (Nav2-style exponential inflation)."""

    inflation_radius: float = field(default=0.6, metadata=param(
        "clearance (m) beyond which the footprint cost is 0", unit="m", range=(0.0, 10.0)))
    cost_scaling: float = field(default=5.0, metadata=param(
        "decay rate (1/m) of the cost with clearance", unit="1/m", range=(0.0, 100.0)))
    inscribed_cost: float = field(default=0.99, metadata=param(
        "cost at zero clearance (collision is 1)", range=(0.0, 1.0)))

    def __post_init__(self) -> None:
        if not self.inflation_radius >= 0:
            raise ValueError(f"inflation_radius={self.inflation_radius!r} must be >= 0")
        if not self.cost_scaling >= 0:
            raise ValueError(f"cost_scaling={self.cost_scaling!r} must be >= 0")
        if not 0 <= self.inscribed_cost <= 1:
            raise ValueError(f"inscribed_cost={self.inscribed_cost!r} must be in [0, 1]")


@dataclass(frozen=True)
class CircleFootprint:
    """Circles of one radius centred at ``offsets`` along the body x axis."""

    offsets: tuple[float, ...]
    radius: float

    @classmethod
    def covering(cls, vehicle: VehicleConfig) -> "CircleFootprint":
        """A row of circles whose union covers the footprint rectangle.

        One more circle than the minimum ceil(length / width): for the 0.8 x 0.5 m truck, 3
        circles of 0.283 m over-approximate the long sides by 3.3 cm instead of 2 by 7 cm.
        """
        count = math.ceil(vehicle.length / vehicle.width) + 1
        spacing = vehicle.length / count
        start = vehicle.footprint_offset - vehicle.length / 2 + spacing / 2
        offsets = tuple(start + k * spacing for k in range(count))
        return cls(offsets, math.hypot(spacing / 2, vehicle.width / 2))

    def centres(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Circle centres for states (..., 3): two arrays (..., K)."""
        offsets = np.asarray(self.offsets)
        cos_t = np.cos(states[..., 2])[..., None]
        sin_t = np.sin(states[..., 2])[..., None]
        return states[..., 0, None] + cos_t * offsets, states[..., 1, None] + sin_t * offsets


class Costmap:
    """A 2D occupancy grid (row = y, column = x) and the footprint cost field derived from it.

    ``origin`` is the world position of the lower-left corner of cell (0, 0). Cells outside
    the grid cost ``outside_cost`` (1.0 = lethal for a known bounded world, 0.0 = free for a
    local window whose outside is simply unknown).
    """

    def __init__(
        self,
        occupied: np.ndarray,
        resolution: float,
        origin: Sequence[float],
        footprint: CircleFootprint,
        inflation: InflationConfig = InflationConfig(),
        outside_cost: float = 1.0,
    ) -> None:
        occupied = np.asarray(occupied, dtype=bool)
        if occupied.ndim != 2 or occupied.size == 0:
            raise ValueError(f"occupancy grid must be a non-empty 2D array, got shape {occupied.shape}")
        if not (resolution > 0 and math.isfinite(resolution)):
            raise ValueError(f"costmap resolution={resolution!r} must be positive")
        if not 0.0 <= outside_cost <= 1.0:
            raise ValueError(f"outside_cost={outside_cost!r} must be in [0, 1]")
        self.occupied = occupied
        self.resolution = float(resolution)
        self.origin = np.array(origin[:2], dtype=float)
        self.footprint = footprint
        self.inflation = inflation
        self.outside_cost = float(outside_cost)
        self.height, self.width = occupied.shape
        self.distance = self._distance_field(occupied)
        self._padded = self._padded_circle_cost()
        self._offsets = np.asarray(footprint.offsets, dtype=float)
        self._near_fields: dict[float, np.ndarray] = {}  # margin -> padded 0/1 field (near)
        # (goal key, cost_to_go.GoalField): the geodesic field, computed once per costmap and goal.
        self.cost_to_go_cache: tuple | None = None

    def _distance_field(self, occupied: np.ndarray) -> np.ndarray:
        """Metres from each cell centre to the nearest occupied cell's centre, less half a cell (0 inside
        obstacles): the edge of that cell's inscribed disc. Exact to the cell's side along the grid axes;
        towards a corner it is up to (sqrt 2 - 1) / 2 of a cell more than the distance to the square
        (1 cm at 5 cm cells)."""
        if not occupied.any():
            return np.full(occupied.shape, np.inf)
        centre_dist = ndimage.distance_transform_edt(~occupied) * self.resolution
        # Centre-to-centre less half a cell (see the docstring for the corner case).
        return np.where(occupied, 0.0, np.maximum(centre_dist - 0.5 * self.resolution, 0.0))

    def _padded_circle_cost(self) -> np.ndarray:
        """Cost of one footprint circle centred in each cell, with a border of outside_cost."""
        infl = self.inflation
        clearance = self.distance - self.footprint.radius
        cost = np.where(
            clearance < infl.inflation_radius,
            infl.inscribed_cost * np.exp(-infl.cost_scaling * np.maximum(clearance, 0.0)),
            0.0,
        )
        cost[clearance <= 0.0] = 1.0
        return np.pad(cost, 1, constant_values=self.outside_cost)

    @classmethod
    def from_shapes(
        cls,
        bounds: Sequence[float],
        circles: np.ndarray,
        polygons: Sequence[np.ndarray],
        vehicle: VehicleConfig,
        resolution: float = 0.05,
        inflation: InflationConfig = InflationConfig(),
        margin: float = 1.0,
    ) -> "Costmap":
        """Rasterise a bounded world (outside the bounds is wall) into a lethal-outside costmap."""
        occupied, origin = rasterize(bounds, circles, polygons, resolution, margin)
        return cls(occupied, resolution, origin, CircleFootprint.covering(vehicle), inflation, 1.0)

    @classmethod
    def from_world(cls, world, vehicle: VehicleConfig, resolution: float = 0.05,
                   inflation: InflationConfig = InflationConfig()) -> "Costmap":
        return cls.from_shapes(world.bounds, world.circles, world.polygons, vehicle, resolution, inflation)

    def cell_of(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) indices into the padded field; anything outside lands on the border."""
        col = np.floor((x - self.origin[0]) / self.resolution)
        row = np.floor((y - self.origin[1]) / self.resolution)
        # NaN positions go to the (outside) border instead of a bogus cell.
        col = np.nan_to_num(col, nan=-1.0, posinf=self.width, neginf=-1.0)
        row = np.nan_to_num(row, nan=-1.0, posinf=self.height, neginf=-1.0)
        col = np.clip(col, -1, self.width).astype(np.intp) + 1
        row = np.clip(row, -1, self.height).astype(np.intp) + 1
        return row, col

    def footprint_cost(self, states: np.ndarray) -> np.ndarray:
        """C_obs in [0, 1] of the footprint at states (..., 3); 1.0 means collision."""
        return self._footprint_max(self._padded, states)

    def footprint_cost_numpy(self, states: np.ndarray) -> np.ndarray:
        """The vectorised numpy reference of footprint_cost."""
        return self._footprint_max_numpy(self._padded, states)

    def _footprint_max(self, padded: np.ndarray, states: np.ndarray) -> np.ndarray:
        """max over the footprint's circles of a padded per-cell field at states (..., 3)."""
        states = np.asarray(states, dtype=float)
        if kernels.HAVE_NUMBA:
            flat = np.ascontiguousarray(states).reshape(-1, 3)
            out = np.empty(flat.shape[0])
            kernels.footprint_cost_flat(flat, padded, self.origin[0], self.origin[1],
                                        self.resolution, self._offsets, out)
            return out.reshape(states.shape[:-1])
        return self._footprint_max_numpy(padded, states)

    def _footprint_max_numpy(self, padded: np.ndarray, states: np.ndarray) -> np.ndarray:
        cx, cy = self.footprint.centres(states)
        row, col = self.cell_of(cx, cy)
        return padded[row, col].max(axis=-1)

    def near(self, states: np.ndarray, margin: float) -> np.ndarray:
        """bool (...): the footprint at states (..., 3) collides, or comes closer than ``margin``
        metres to an occupied cell (``footprint_clearance < margin``), in one compiled pass over a
        per-margin field built once per costmap (the monitor term asks this of every sample)."""
        if not margin > 0.0:
            return self.collides(states)
        field = self._near_fields.get(margin)
        if field is None:
            close = np.pad(self.distance - self.footprint.radius < margin, 1, constant_values=False)
            field = self._near_fields[margin] = ((self._padded >= 1.0) | close).astype(float)
        return self._footprint_max(field, states) >= 1.0

    def footprint_clearance(self, states: np.ndarray) -> np.ndarray:
        """Metres (...,) from the footprint's covering circles at states (..., 3) to the nearest
        occupied cell: +inf off the grid where outside is free, -inf where it is lethal."""
        states = np.asarray(states, dtype=float)
        cx, cy = self.footprint.centres(states)
        row, col = self.cell_of(cx, cy)
        row, col = row - 1, col - 1  # cell_of indexes the padded field
        inside = (row >= 0) & (row < self.height) & (col >= 0) & (col < self.width)
        off_grid = -np.inf if self.outside_cost >= 1.0 else np.inf
        dist = np.full(row.shape, off_grid)
        dist[inside] = self.distance[row[inside], col[inside]]
        return dist.min(axis=-1) - self.footprint.radius

    def collides(self, states: np.ndarray) -> np.ndarray:
        """Footprint collision test for states (..., 3) -> bool (...)."""
        return self.footprint_cost(states) >= 1.0

    def point_cost(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Occupancy (1.0) / free (0.0) / outside cost of world points, for display and goals."""
        row, col = self.cell_of(np.asarray(x, float), np.asarray(y, float))
        inside = (row >= 1) & (row <= self.height) & (col >= 1) & (col <= self.width)
        occ = np.pad(self.occupied.astype(float), 1, constant_values=self.outside_cost)
        return np.where(inside, occ[row, col], self.outside_cost)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax), for plotting."""
        x0, y0 = self.origin
        return x0, x0 + self.width * self.resolution, y0, y0 + self.height * self.resolution


def rasterize(
    bounds: Sequence[float],
    circles: np.ndarray,
    polygons: Sequence[np.ndarray],
    resolution: float,
    margin: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Occupancy of circles, polygons and the outside of ``bounds`` on a grid with ``margin``.

    A cell is occupied when any obstacle comes within half a cell diagonal of its centre, so
    thin obstacles are never lost between cell centres (conservative by at most one cell).
    """
    import shapely  # only needed when building a map from geometry

    xmin, ymin, xmax, ymax = (float(b) for b in bounds)
    origin = np.array([xmin - margin, ymin - margin])
    width = int(math.ceil((xmax - xmin + 2 * margin) / resolution))
    height = int(math.ceil((ymax - ymin + 2 * margin) / resolution))
    xs = origin[0] + (np.arange(width) + 0.5) * resolution
    ys = origin[1] + (np.arange(height) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    half_diag = 0.5 * math.sqrt(2.0) * resolution
    occupied = (gx < xmin) | (gx > xmax) | (gy < ymin) | (gy > ymax)
    circles = np.asarray(circles, dtype=float).reshape(-1, 3)
    for cx, cy, r in circles:
        occupied |= np.hypot(gx - cx, gy - cy) <= r + half_diag
    if len(polygons):
        union = shapely.union_all([shapely.Polygon(np.asarray(p, float)) for p in polygons])
        shapely.prepare(union)
        points = shapely.points(gx.ravel(), gy.ravel())
        occupied |= shapely.dwithin(union, points, half_diag).reshape(gx.shape)
    return occupied, origin
