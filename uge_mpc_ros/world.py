"""Worlds: the YAML file format, validation, and exact ground-truth geometry queries.

A world is a bounds rectangle (outside is wall), circles and simple polygons. Everything the
benchmarks count as a collision is decided here, exactly: circles analytically (never as
buffered polygons), polygons with shapely 2.x array functions on one prepared union. The
controllers plan on a costmap; this module is the referee.
"""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import shapely
import yaml

from .dynamics import VehicleConfig

WORLDS_SUBDIR = Path("config") / "worlds"
_TOP_KEYS = {"name", "bounds", "start", "goals", "goal_radius", "obstacles", "description"}
_OBSTACLE_KEYS = {"circles", "polygons"}
_REASON_AT = re.compile(r"^(.*?)\[(\S+) (\S+)\]$")


class WorldError(ValueError):
    """A world file that cannot be used; the message names the file, the key and the problem."""


@dataclass(frozen=True, eq=False)
class World:
    """A validated world. Arrays are read-only; polygons exclude the repeated closing vertex."""

    name: str
    bounds: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax
    start: np.ndarray  # (3,) x, y, theta of the rear axle
    goals: np.ndarray  # (G, 2)
    goal_radius: float = 0.25
    circles: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # (C, 3) x, y, r
    polygons: tuple[np.ndarray, ...] = ()  # each (K, 2)
    source: str | None = None
    _union: Any = field(init=False, repr=False)  # prepared union of the polygons, or None
    _edges: np.ndarray = field(init=False, repr=False)  # (S, 2, 2) polygon and wall segments

    def __post_init__(self) -> None:
        for name, shape in (("start", (3,)), ("goals", (-1, 2)), ("circles", (-1, 3))):
            object.__setattr__(self, name, _frozen(getattr(self, name), shape))
        polys = tuple(_frozen(p, (-1, 2)) for p in self.polygons)
        object.__setattr__(self, "polygons", polys)
        object.__setattr__(self, "bounds", tuple(float(b) for b in self.bounds))
        union = None
        if polys:
            union = shapely.union_all([shapely.Polygon(p) for p in polys])
            shapely.prepare(union)
        object.__setattr__(self, "_union", union)
        xmin, ymin, xmax, ymax = self.bounds
        walls = np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]])
        edges = [np.stack([p, np.roll(p, -1, axis=0)], axis=1) for p in (*polys, walls)]
        object.__setattr__(self, "_edges", _frozen(np.concatenate(edges), (-1, 2, 2)))

    # ------------------------------------------------------------------ loading
    @classmethod
    def load(cls, path: str | Path) -> World:
        """Read and validate a world YAML file (use :func:`resolve_world_path` for names)."""
        src = str(path)
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise WorldError(f"{src}: cannot read file ({exc})") from exc
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
            problem = getattr(exc, "problem", None) or str(exc)
            raise WorldError(f"{src}: not valid YAML ({problem}{where})") from exc
        return cls.from_dict(data, src)

    @classmethod
    def from_dict(cls, data: Any, source: str | None = None) -> World:
        """Validate a parsed world mapping; ``source`` prefixes every error message."""
        src = source or "<world dict>"

        def fail(key: str, problem: str) -> WorldError:
            return WorldError(f"{src}: {key}: {problem}")

        if not isinstance(data, dict):
            raise fail("top level", f"expected a mapping of world keys, got {_kind(data)}")
        unknown = sorted(str(k) for k in set(data) - _TOP_KEYS)
        if unknown:
            raise fail(unknown[0], f"unknown key (allowed: {', '.join(sorted(_TOP_KEYS))})")
        for key in ("name", "bounds", "start", "goals"):
            if key not in data:
                raise fail(key, "missing required key")

        name = data["name"]
        if not isinstance(name, str) or not name.strip():
            raise fail("name", f"expected a non-empty string, got {_kind(name)}")
        bounds = _numbers(data["bounds"], 4, "bounds", fail)
        xmin, ymin, xmax, ymax = bounds
        if not (xmin < xmax and ymin < ymax):
            raise fail("bounds", f"need xmin < xmax and ymin < ymax, got {list(bounds)}")
        start = np.array(_numbers(data["start"], 3, "start", fail))
        goals_raw = data["goals"]
        if not isinstance(goals_raw, list) or not goals_raw:
            raise fail("goals", f"expected a non-empty list of [x, y], got {_kind(goals_raw)}")
        goals = np.array([_numbers(g, 2, f"goals[{i}]", fail) for i, g in enumerate(goals_raw)])
        goal_radius = 0.25
        if data.get("goal_radius") is not None:
            goal_radius = _numbers([data["goal_radius"]], 1, "goal_radius", fail)[0]
            if goal_radius <= 0:
                raise fail("goal_radius", f"must be positive, got {goal_radius}")

        obstacles = data.get("obstacles") or {}
        if not isinstance(obstacles, dict):
            raise fail("obstacles", f"expected a mapping, got {_kind(obstacles)}")
        unknown = sorted(str(k) for k in set(obstacles) - _OBSTACLE_KEYS)
        if unknown:
            raise fail(f"obstacles.{unknown[0]}", "unknown key (allowed: circles, polygons)")
        circles_raw = _list_or_empty(obstacles.get("circles"), "obstacles.circles", fail)
        circles = np.zeros((len(circles_raw), 3))
        for i, c in enumerate(circles_raw):
            circles[i] = _numbers(c, 3, f"obstacles.circles[{i}]", fail)
            if circles[i, 2] <= 0:
                raise fail(f"obstacles.circles[{i}]", f"non-positive radius {circles[i, 2]}")
        polys_raw = _list_or_empty(obstacles.get("polygons"), "obstacles.polygons", fail)
        polygons = tuple(
            _polygon(p, f"obstacles.polygons[{i}]", fail) for i, p in enumerate(polys_raw)
        )

        world = cls(name, bounds, start, goals, goal_radius, circles, polygons, source)
        if not world.inside_bounds(start[0], start[1]):
            raise fail("start", f"({start[0]}, {start[1]}) is outside the bounds {list(bounds)}")
        if world.is_occupied_xy(start[0], start[1]):
            raise fail("start", f"({start[0]}, {start[1]}) is inside an obstacle")
        for i, (gx, gy) in enumerate(goals):
            if not world.inside_bounds(gx, gy):
                raise fail(f"goals[{i}]", f"({gx}, {gy}) is outside the bounds {list(bounds)}")
            if world.is_occupied_xy(gx, gy):
                raise fail(f"goals[{i}]", f"({gx}, {gy}) is inside an obstacle")
        return world

    def to_dict(self) -> dict[str, Any]:
        """The YAML mapping of this world (``World.from_dict(w.to_dict())`` round-trips)."""
        return {
            "name": self.name,
            "bounds": list(self.bounds),
            "start": self.start.tolist(),
            "goals": self.goals.tolist(),
            "goal_radius": self.goal_radius,
            "obstacles": {
                "circles": self.circles.tolist(),
                "polygons": [p.tolist() for p in self.polygons],
            },
        }

    def start_problem(self, vehicle: VehicleConfig) -> str | None:
        """Why ``vehicle`` cannot start here (its footprint at the start touches an obstacle or
        a wall), or None. The file only checks the start point: the footprint depends on the
        vehicle, and a run that starts in contact is a collision at t = 0, whatever the method."""
        if not bool(self.footprint_collides(self.start, vehicle)):
            return None
        x, y, th = (float(v) for v in self.start)
        return (f"{self.source or self.name}: start: the footprint ({vehicle.length:g} x {vehicle.width:g} m, "
                f"centre {vehicle.footprint_offset:g} m ahead of the rear axle) at ({x:g}, {y:g}, {th:g} rad) "
                f"touches an obstacle or the bounds: every run would be a collision at t = 0")

    def goal_problem(self, goal: Any) -> str | None:
        """Why ``goal`` (x, y) cannot be a goal of this world (outside the bounds, inside an
        obstacle, not finite), or None; the world file's own goals are checked on loading."""
        gx, gy = (float(v) for v in goal)
        where = f"goal ({gx:g}, {gy:g})"
        if not (math.isfinite(gx) and math.isfinite(gy)):
            return f"{where} is not finite"
        if not self.inside_bounds(gx, gy):
            return f"{where} is outside the bounds {list(self.bounds)} of {self.name}"
        if self.is_occupied_xy(gx, gy):
            return f"{where} is inside an obstacle of {self.name}"
        return None

    # ------------------------------------------------------------------ point queries
    @property
    def polygon_union(self) -> Any:
        """The prepared shapely union of the polygon obstacles (None without polygons)."""
        return self._union

    @property
    def edges(self) -> np.ndarray:
        """(S, 2, 2) line segments: every polygon edge, then the four walls (for raycasting)."""
        return self._edges

    def inside_bounds(self, x: Any, y: Any) -> np.ndarray:
        """Strictly inside the bounds rectangle (the boundary itself is wall)."""
        xmin, ymin, xmax, ymax = self.bounds
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return (x > xmin) & (x < xmax) & (y > ymin) & (y < ymax)

    def is_occupied_xy(self, x: Any, y: Any) -> np.ndarray:
        """Points inside (or on) any obstacle, or outside the bounds: bool array, shape of x."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        occupied = ~self.inside_bounds(x, y)
        if len(self.circles):
            c = self.circles
            d2 = (x[..., None] - c[:, 0]) ** 2 + (y[..., None] - c[:, 1]) ** 2
            occupied |= np.any(d2 <= c[:, 2] ** 2, axis=-1)
        if self._union is not None:
            occupied |= shapely.intersects_xy(self._union, x, y)
        return occupied

    def goal_reached(self, xy: Any, goal_index: int = 0) -> np.ndarray:
        """Points (..., 2) within ``goal_radius`` of goal ``goal_index``: bool array (...)."""
        d = np.asarray(xy, dtype=float) - self.goals[goal_index]
        return np.hypot(d[..., 0], d[..., 1]) <= self.goal_radius

    # ------------------------------------------------------------------ footprint queries
    def footprint_polygons(self, states: Any, vehicle: VehicleConfig) -> np.ndarray:
        """Shapely polygons of the oriented footprint for states (..., 3): array of shape (...)."""
        return shapely.polygons(footprint_corners_xy(states, vehicle))

    def footprint_collides(self, states: Any, vehicle: VehicleConfig) -> np.ndarray:
        """Exact: the footprint touches an obstacle or is not strictly inside the bounds. (...)"""
        states = np.asarray(states, dtype=float)
        corners = footprint_corners_xy(states, vehicle)
        hit = self._wall_clearance(corners) <= 0
        if len(self.circles):
            hit |= np.any(self._circle_gaps(states, vehicle) <= 0, axis=-1)
        if self._union is not None:
            hit |= shapely.intersects(shapely.polygons(corners), self._union)
        return hit

    def clearance(self, states: Any, vehicle: VehicleConfig) -> np.ndarray:
        """Distance from the footprint to the nearest obstacle or wall (0 when colliding)."""
        states = np.asarray(states, dtype=float)
        corners = footprint_corners_xy(states, vehicle)
        dist = np.maximum(self._wall_clearance(corners), 0.0)
        if len(self.circles):
            dist = np.minimum(dist, np.maximum(self._circle_gaps(states, vehicle).min(-1), 0.0))
        if self._union is not None:
            dist = np.minimum(dist, shapely.distance(shapely.polygons(corners), self._union))
        return dist

    def _wall_clearance(self, corners: np.ndarray) -> np.ndarray:
        """Signed distance of a convex footprint to the walls: min over corners and sides."""
        xmin, ymin, xmax, ymax = self.bounds
        x, y = corners[..., 0], corners[..., 1]
        gaps = np.minimum(np.minimum(x - xmin, xmax - x), np.minimum(y - ymin, ymax - y))
        return gaps.min(axis=-1)

    def _circle_gaps(self, states: np.ndarray, vehicle: VehicleConfig) -> np.ndarray:
        """Signed gap between each footprint rectangle and each circle: (..., C)."""
        c = self.circles
        rx = c[:, 0] - states[..., 0:1]
        ry = c[:, 1] - states[..., 1:2]
        cos, sin = np.cos(states[..., 2:3]), np.sin(states[..., 2:3])
        bx = cos * rx + sin * ry - vehicle.footprint_offset  # circle centre in the footprint frame
        by = -sin * rx + cos * ry
        dx = np.maximum(np.abs(bx) - vehicle.length / 2, 0.0)
        dy = np.maximum(np.abs(by) - vehicle.width / 2, 0.0)
        return np.hypot(dx, dy) - c[:, 2]


def footprint_corners_xy(states: Any, vehicle: VehicleConfig) -> np.ndarray:
    """World-frame footprint corners for states (..., 3): (..., 4, 2), counter-clockwise."""
    states = np.asarray(states, dtype=float)
    body = vehicle.footprint_corners()
    cos, sin = np.cos(states[..., 2:3]), np.sin(states[..., 2:3])
    x = states[..., 0:1] + cos * body[:, 0] - sin * body[:, 1]
    y = states[..., 1:2] + sin * body[:, 0] + cos * body[:, 1]
    return np.stack([x, y], axis=-1)


# ---------------------------------------------------------------------- shipped worlds
def world_dirs() -> list[Path]:
    """Folders searched for shipped worlds: the source checkout, then the installed share."""
    share = Path("share") / "uge_mpc_ros" / WORLDS_SUBDIR
    dirs = [Path(__file__).resolve().parent.parent / WORLDS_SUBDIR]
    try:  # installed with colcon: found through AMENT_PREFIX_PATH
        from ament_index_python.packages import get_package_share_directory

        dirs.append(Path(get_package_share_directory("uge_mpc_ros")) / WORLDS_SUBDIR)
    except Exception:  # not a ROS environment, or the package is not registered there
        pass
    dirs.append(Path(sys.prefix) / share)  # pip-installed data_files, ament index or not
    return [d for d in dict.fromkeys(dirs) if d.is_dir()]


def shipped_worlds() -> list[str]:
    """Names of the shipped worlds (file stems), sorted."""
    return sorted({p.stem for d in world_dirs() for p in d.glob("*.yaml")})


def resolve_world_path(name_or_path: str | Path) -> Path:
    """An existing file path as given, else a shipped world by name (``mpc_1``, ``mpc_1.yaml``)."""
    path = Path(name_or_path)
    if path.is_file():
        return path
    stem = path.name[:-5] if path.name.endswith(".yaml") else path.name
    if path.parent == Path("."):
        for d in world_dirs():
            if (d / f"{stem}.yaml").is_file():
                return d / f"{stem}.yaml"
    searched = ", ".join(str(d) for d in world_dirs()) or "no worlds folder found"
    raise WorldError(
        f"{name_or_path}: no such file and no shipped world of that name "
        f"(searched {searched}; shipped: {', '.join(shipped_worlds()) or 'none'})"
    )


# ---------------------------------------------------------------------- validation helpers
def _frozen(value: Any, shape: tuple[int, ...]) -> np.ndarray:
    arr = np.array(value, dtype=float).reshape(shape)
    arr.setflags(write=False)
    return arr


def _kind(value: Any) -> str:
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) < 40 else text[:37] + '...'}"


def _numbers(value: Any, n: int, key: str, fail: Any) -> tuple[float, ...]:
    """A list of exactly ``n`` finite numbers (bools and strings refused)."""
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise fail(key, f"expected a list of {n} numbers, got {_kind(value)}")
    out = []
    for i, v in enumerate(value):
        where = key if n == 1 else f"{key}[{i}]"
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            hint = ""
            if isinstance(v, str):
                try:
                    float(v)
                    hint = " (YAML 1.1 reads 1e3 as a string: write 1.0e+3)"
                except ValueError:
                    pass
            raise fail(where, f"expected a number, got {_kind(v)}{hint}")
        if not math.isfinite(v):
            raise fail(where, f"non-finite number {v}")
        out.append(float(v))
    return tuple(out)


def _list_or_empty(value: Any, key: str, fail: Any) -> list:
    if value is None:
        return []
    if not isinstance(value, list):
        raise fail(key, f"expected a list, got {_kind(value)}")
    return value


def _polygon(value: Any, key: str, fail: Any) -> np.ndarray:
    """A simple polygon's vertices (K, 2), without the optional repeated closing vertex."""
    if not isinstance(value, list):
        raise fail(key, f"expected a list of [x, y] vertices, got {_kind(value)}")
    pts = np.array([_numbers(p, 2, f"{key}[{i}]", fail) for i, p in enumerate(value)])
    if len(pts) > 1 and np.array_equal(pts[0], pts[-1]):
        pts = pts[:-1]
    distinct = len(np.unique(pts, axis=0)) if len(pts) else 0
    if distinct < 3:
        raise fail(key, f"open/degenerate polygon ({distinct} distinct vertices, need >= 3)")
    if shapely.MultiPoint(pts).convex_hull.area <= 0:
        raise fail(key, "open/degenerate polygon (zero area: all vertices on one line)")
    poly = shapely.Polygon(pts)
    reason = shapely.is_valid_reason(poly)
    if reason != "Valid Geometry":
        m = _REASON_AT.match(reason)
        if m:
            reason = f"{m.group(1)} at {float(m.group(2))} {float(m.group(3))}"
        kind = "self-intersecting" if "intersection" in reason.lower() else "invalid"
        raise fail(key, f"{kind} polygon ({reason})")
    return pts
