"""Is a world fair? A Hybrid-A*-style search for a forward-only car path with clearance.

Used by the tests (every shipped world must be solvable) and the docs (path lengths). The search
runs over (x, y, theta) cells with constant-curvature arc primitives at the vehicle's steering
limits, checks every primitive with the exact footprint collision of :class:`World` on a
footprint grown by ``margin``, and is guided by an obstacle-aware 2D distance-to-goal field.
Like any Hybrid A*, cell pruning makes the length an upper bound on the true shortest path
(close to it at the default resolution), and a "no path" answer is only as good as the lattice.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, replace

import numpy as np
import shapely

from .dynamics import VehicleConfig
from .world import World


@dataclass(frozen=True)
class FeasiblePath:
    states: np.ndarray  # (N, 3) rear-axle states every ``sample_spacing`` m; theta unwrapped
    length: float  # metres driven by the rear axle until it enters the goal region
    min_clearance: float  # exact footprint clearance along ``states`` (true, not grown, footprint)
    expansions: int


def shortest_feasible_path(
    world: World,
    vehicle: VehicleConfig | None = None,
    goal: int | np.ndarray = 0,
    *,
    start: np.ndarray | None = None,
    margin: float = 0.0,
    step: float = 0.5,
    sample_spacing: float = 0.1,
    xy_res: float = 0.25,
    heading_bins: int = 72,
    n_steer: int = 5,
    max_length: float = math.inf,
    max_expansions: int = 200_000,
) -> FeasiblePath | None:
    """Shortest forward path found from ``start`` (default ``world.start``) into the goal region.

    ``goal`` is a goal index of the world or an (x, y) point; the region is ``world.goal_radius``
    around it, reached when the rear axle (the state's x, y) enters it. The footprint keeps at
    least ``margin`` metres from obstacles and walls at every sample. Returns None if no path of
    at most ``max_length`` exists on the lattice.
    """
    vehicle = vehicle or VehicleConfig()
    grown = replace(vehicle, length=vehicle.length + 2 * margin, width=vehicle.width + 2 * margin)
    goal_xy = world.goals[goal] if np.ndim(goal) == 0 else np.asarray(goal, dtype=float)
    start = np.asarray(world.start if start is None else start, dtype=float)
    if world.footprint_collides(start, grown):
        return None

    prims = _primitives(vehicle, step, sample_spacing, n_steer)  # (J, K, 4): dx, dy, dth, s
    xmin, ymin, xmax, ymax = world.bounds
    nx, ny = math.ceil((xmax - xmin) / xy_res), math.ceil((ymax - ymin) / xy_res)
    h_field = _distance_field(world, vehicle, goal_xy, margin, xy_res, nx, ny)
    best_g = np.full((nx, ny, heading_bins), np.inf)

    def cell(s: np.ndarray) -> tuple[int, int, int]:
        ix = min(max(int((s[0] - xmin) / xy_res), 0), nx - 1)
        iy = min(max(int((s[1] - ymin) / xy_res), 0), ny - 1)
        return ix, iy, int(round(s[2] / (2 * math.pi) * heading_bins)) % heading_bins

    def heuristic(s: np.ndarray) -> float:
        ix, iy, _ = cell(s)
        euclid = math.hypot(s[0] - goal_xy[0], s[1] - goal_xy[1])
        return max(euclid, h_field[ix, iy]) - world.goal_radius  # inf: cut off from the goal

    if math.isinf(heuristic(start)):
        return None
    # Nodes: (state, parent id, samples of the primitive that led here); -1 parent = start.
    nodes: list[tuple[np.ndarray, int, np.ndarray]] = [(start, -1, start[None])]
    best_g[cell(start)] = 0.0
    heap: list[tuple[float, int, float, int, bool]] = [(heuristic(start), 0, 0.0, 0, False)]
    counter, expansions = 1, 0
    while heap and expansions < max_expansions:
        _, _, g, node_id, is_goal = heapq.heappop(heap)
        if is_goal:
            return _result(world, vehicle, nodes, node_id, g, expansions)
        state = nodes[node_id][0]
        if g > best_g[cell(state)] + 1e-9:
            continue  # stale: this cell was reached more cheaply since
        expansions += 1
        c, s_ = math.cos(state[2]), math.sin(state[2])
        samples = np.stack(
            [
                state[0] + c * prims[..., 0] - s_ * prims[..., 1],
                state[1] + s_ * prims[..., 0] + c * prims[..., 1],
                state[2] + prims[..., 2],
            ],
            axis=-1,
        )  # (J, K, 3)
        free = ~world.footprint_collides(samples, grown).any(axis=1)
        to_goal = np.hypot(samples[..., 0] - goal_xy[0], samples[..., 1] - goal_xy[1])
        in_goal = to_goal <= world.goal_radius
        for j in np.flatnonzero(free):
            hits = np.flatnonzero(in_goal[j])
            if hits.size:  # the path ends inside this primitive
                k = hits[0]
                g_end = g + prims[j, k, 3]
                if g_end > max_length:
                    continue
                nodes.append((samples[j, k], node_id, samples[j, : k + 1]))
                heapq.heappush(heap, (g_end, counter, g_end, len(nodes) - 1, True))
                counter += 1
                continue
            new = samples[j, -1]
            g_new = g + step
            key = cell(new)
            f_new = g_new + heuristic(new)
            if f_new > max_length or g_new >= best_g[key] - 1e-9:
                continue
            best_g[key] = g_new
            nodes.append((new, node_id, samples[j]))
            heapq.heappush(heap, (f_new, counter, g_new, len(nodes) - 1, False))
            counter += 1
    return None


def _result(
    world: World, vehicle: VehicleConfig, nodes: list, node_id: int, length: float, expansions: int
) -> FeasiblePath:
    pieces = []
    while node_id >= 0:
        _, parent, samples = nodes[node_id]
        pieces.append(samples)
        node_id = parent
    states = np.concatenate(pieces[::-1], axis=0)
    clearance = float(world.clearance(states, vehicle).min())
    return FeasiblePath(states, float(length), clearance, expansions)


def _primitives(vehicle: VehicleConfig, step: float, spacing: float, n_steer: int) -> np.ndarray:
    """Arc samples in the body frame: (n_steer, K, 4) = (dx, dy, dtheta, arc length)."""
    kappa = np.linspace(-1.0, 1.0, n_steer)[:, None] / vehicle.min_turn_radius
    s = np.linspace(step / math.ceil(step / spacing), step, math.ceil(step / spacing))[None, :]
    ks = kappa * s
    safe = np.where(kappa == 0, 1.0, kappa)
    dx = np.where(kappa == 0, s, np.sin(ks) / safe)
    dy = np.where(kappa == 0, 0.0, (1 - np.cos(ks)) / safe)
    return np.stack(np.broadcast_arrays(dx, dy, ks, s), axis=-1)


def _distance_field(
    world: World,
    vehicle: VehicleConfig,
    goal_xy: np.ndarray,
    margin: float,
    res: float,
    nx: int,
    ny: int,
) -> np.ndarray:
    """Octile distance to the goal over cells the rear axle may occupy: the A* heuristic.

    The rear axle lies at least ``inner`` inside the footprint, so a free footprint keeps it
    ``inner + margin`` from obstacles; cells are blocked only when their centre is closer than
    that minus half a cell diagonal, keeping the field (nearly) a lower bound.
    """
    xmin, ymin = world.bounds[0], world.bounds[1]
    corners = vehicle.footprint_corners()
    inner = min(-corners[0, 0], corners[1, 0], vehicle.width / 2)
    need = max(inner + margin - res * math.sqrt(0.5), 0.0)
    xs = xmin + (np.arange(nx) + 0.5) * res
    ys = ymin + (np.arange(ny) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    blocked = _point_clearance(world, gx, gy) <= need
    dist = np.full((nx, ny), np.inf)
    ix = min(max(int((goal_xy[0] - xmin) / res), 0), nx - 1)
    iy = min(max(int((goal_xy[1] - ymin) / res), 0), ny - 1)
    dist[ix, iy] = 0.0
    moves = [(dx, dy, res * math.hypot(dx, dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
    moves.remove((0, 0, 0.0))
    while True:  # vectorised Bellman-Ford sweeps until nothing improves
        new = dist.copy()
        for dx, dy, cost in moves:
            src = dist[max(dx, 0) : nx + min(dx, 0), max(dy, 0) : ny + min(dy, 0)] + cost
            dst = new[max(-dx, 0) : nx + min(-dx, 0), max(-dy, 0) : ny + min(-dy, 0)]
            np.minimum(dst, src, out=dst)
        new[blocked] = np.inf
        new[ix, iy] = 0.0
        if np.array_equal(new, dist):
            return dist  # inf where the rear axle cannot get to the goal at all
        dist = new


def _point_clearance(world: World, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance from points to the nearest obstacle or wall (0 inside)."""
    xmin, ymin, xmax, ymax = world.bounds
    d = np.maximum(np.minimum(np.minimum(x - xmin, xmax - x), np.minimum(y - ymin, ymax - y)), 0)
    if len(world.circles):
        c = world.circles
        gap = np.hypot(x[..., None] - c[:, 0], y[..., None] - c[:, 1]) - c[:, 2]
        d = np.minimum(d, np.maximum(gap.min(axis=-1), 0.0))
    if world.polygon_union is not None:
        d = np.minimum(d, shapely.distance(shapely.points(x, y), world.polygon_union))
    return d
