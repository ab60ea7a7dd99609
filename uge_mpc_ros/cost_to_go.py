"""Geodesic cost-to-go on a costmap: the path length to the goal around what the footprint hits.

The option ``CostConfig.goal_distance = "geodesic"`` replaces the straight-line distance of the
paper's cost by this field, so a trajectory that stays in a cup or pocket no longer costs less
than the first half of the way out. The search runs once per (costmap, goal) and is cached on
the costmap object: the controllers evaluate thousands of states against one costmap a cycle.

- Walls: the cells where one footprint circle collides (the costmap's collision field, footprint
  cost >= 1); free and unknown cells are traversable. With ``clearance`` > 0
  (``cost.geodesic_clearance``) cells whose circle comes closer than that to an obstacle are walls
  too, except within that reach of the goal: a gap narrower than 2 (circle radius + clearance) is
  closed. The grid search knows no heading, so without it a gap the footprint fits through
  straight, but that a truck cannot turn into, looks open, and the plan drives to its mouth. Moves: the 16-neighbourhood (orthogonal,
  diagonal and knight moves, each only through free cells), at most 2.7 % longer than the
  straight line in free space (8-connected: 8.2 %).
- Seeds: the goal cell and its neighbours at their straight-line distance to the goal point; a
  goal outside the window seeds every free border cell with its straight-line distance to the goal.
- Fallbacks (``GoalField.fallback`` names the reason; the navigator reports it as a fault): a goal
  in an obstacle, or a window border with no free cell, gives the straight line everywhere; a
  trajectory start that the search did not reach gives the straight line for that evaluation.
  Other unreached cells cost the straight line plus ``UNREACHED_PENALTY`` windows. The field is
  finite everywhere, so no NaN or infinite cost comes from it (a NaN state stays NaN, as with
  the straight line).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from . import kernels
from .costmap import Costmap

# (drow, dcol) moves of the 16-neighbourhood and, per move, the two cells it passes (relative).
_MOVES = np.array([(dr, dc) for dr in range(-2, 3) for dc in range(-2, 3)
                   if (dr, dc) != (0, 0) and max(abs(dr), abs(dc)) <= 2 and math.gcd(dr, dc) == 1], dtype=np.int64)


def _via(dr: int, dc: int) -> tuple[tuple[int, int], tuple[int, int]]:
    if dr == 0 or dc == 0:  # orthogonal: only the target (checked anyway)
        return (dr, dc), (dr, dc)
    if abs(dr) == abs(dc):  # diagonal: no corner cutting
        return (dr, 0), (0, dc)
    if abs(dr) == 2:  # knight (2, 1): the two cells the segment crosses
        return (dr // 2, 0), (dr // 2, dc)
    return (0, dc // 2), (dr, dc // 2)


_VIA = np.array([_via(int(dr), int(dc)) for dr, dc in _MOVES], dtype=np.int64)
_STEP = np.hypot(_MOVES[:, 0], _MOVES[:, 1]).astype(float)
_PAD = 2  # blocked border of the kernel's grid: no move leaves it
UNREACHED_PENALTY = 1.0  # windows (height + width) added to the straight line of unreached cells

OK, OUTSIDE = "ok", "outside_window"  # geodesic field in use
GOAL_IN_OBSTACLE, NO_FREE_BORDER, START_UNREACHED = "goal_in_obstacle", "no_free_border", "start_unreached"
INVALID_GOAL = "invalid_goal"
_MESSAGES = {
    GOAL_IN_OBSTACLE: "goal inside an obstacle of the local map (or nearer to one than the footprint radius)",
    INVALID_GOAL: "goal not finite",
    NO_FREE_BORDER: "goal outside the window and no free cell on its border",
    START_UNREACHED: "goal unreachable from the robot on the local map",
}


def collision_walls(costmap: Costmap) -> np.ndarray:
    """Cells where a footprint circle centred there collides (H, W) bool."""
    return costmap._padded[1:-1, 1:-1] >= 1.0


def search_walls(costmap: Costmap, goal: np.ndarray, clearance: float = 0.0) -> np.ndarray:
    """The search's walls (H, W): the collision walls, and with ``clearance`` > 0 the cells whose
    footprint circle is within ``clearance`` of an obstacle, but not those within
    radius + clearance of the goal (a goal near a wall stays reachable)."""
    walls = collision_walls(costmap)
    if not clearance > 0.0:
        return walls
    close = costmap.distance - costmap.footprint.radius < clearance
    height, width = walls.shape
    xs = costmap.origin[0] + (np.arange(width) + 0.5) * costmap.resolution
    ys = costmap.origin[1] + (np.arange(height) + 0.5) * costmap.resolution
    near_goal = np.hypot(xs[None, :] - goal[0], ys[:, None] - goal[1]) <= costmap.footprint.radius + clearance
    return walls | (close & ~near_goal)


def seeds(walls: np.ndarray, resolution: float, origin: np.ndarray, goal: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray, str]:
    """Seed cells (flat indices), their distances and the status (OK / OUTSIDE / a fallback)."""
    height, width = walls.shape
    if not np.isfinite(goal).all():
        return np.empty(0, np.int64), np.empty(0), INVALID_GOAL
    col = math.floor((goal[0] - origin[0]) / resolution)
    row = math.floor((goal[1] - origin[1]) / resolution)
    if 0 <= row < height and 0 <= col < width:
        if walls[row, col]:
            return np.empty(0, np.int64), np.empty(0), GOAL_IN_OBSTACLE
        rows, cols = np.meshgrid(np.arange(max(row - 1, 0), min(row + 2, height)),
                                 np.arange(max(col - 1, 0), min(col + 2, width)), indexing="ij")
        status = OK
    else:
        border = np.zeros_like(walls)
        border[[0, -1], :] = True
        border[:, [0, -1]] = True
        rows, cols = np.nonzero(border)
        status = OUTSIDE
    rows, cols = rows.ravel(), cols.ravel()
    free = ~walls[rows, cols]
    rows, cols = rows[free], cols[free]
    if rows.size == 0:
        return np.empty(0, np.int64), np.empty(0), NO_FREE_BORDER
    xs = origin[0] + (cols + 0.5) * resolution
    ys = origin[1] + (rows + 0.5) * resolution
    return (rows * width + cols).astype(np.int64), np.hypot(xs - goal[0], ys - goal[1]), status


def search(walls: np.ndarray, seed_cells: np.ndarray, seed_dist: np.ndarray, resolution: float) -> np.ndarray:
    """Shortest path lengths (m) from the seeds through non-wall cells; inf where unreached."""
    if not kernels.HAVE_NUMBA:
        return search_scipy(walls, seed_cells, seed_dist, resolution)
    height, width = walls.shape
    pw = width + 2 * _PAD
    blocked = np.pad(walls, _PAD, constant_values=True).ravel()
    rows, cols = np.divmod(seed_cells, width)
    padded_seeds = ((rows + _PAD) * pw + cols + _PAD).astype(np.int64)
    steps = _MOVES[:, 0] * pw + _MOVES[:, 1]
    via = _VIA[:, :, 0] * pw + _VIA[:, :, 1]
    out = kernels.grid_dijkstra(blocked, padded_seeds, seed_dist, steps, np.ascontiguousarray(via),
                                _STEP * resolution, np.empty(blocked.size))
    return out.reshape(height + 2 * _PAD, pw)[_PAD:-_PAD, _PAD:-_PAD]


def search_scipy(walls: np.ndarray, seed_cells: np.ndarray, seed_dist: np.ndarray, resolution: float) -> np.ndarray:
    """The reference: scipy.sparse.csgraph.dijkstra on the same moves, from a virtual source
    joined to each seed by an edge of the seed's distance."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    height, width = walls.shape
    n = height * width
    rows, cols = np.nonzero(~walls)
    src, dst, weight = [], [], []
    for (dr, dc), via, step in zip(_MOVES, _VIA, _STEP):
        r, c = rows + dr, cols + dc
        ok = (r >= 0) & (r < height) & (c >= 0) & (c < width)
        r0, c0, r, c = rows[ok], cols[ok], r[ok], c[ok]
        ok = ~walls[r, c] & ~walls[r0 + via[0][0], c0 + via[0][1]] & ~walls[r0 + via[1][0], c0 + via[1][1]]
        src.append(r0[ok] * width + c0[ok])
        dst.append(r[ok] * width + c[ok])
        weight.append(np.full(int(ok.sum()), step * resolution))
    src.append(np.full(seed_cells.size, n))
    dst.append(seed_cells)
    weight.append(np.maximum(seed_dist, 1e-12))  # csgraph drops explicit zeros
    graph = coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))),
                       shape=(n + 1, n + 1)).tocsr()
    return dijkstra(graph, directed=True, indices=n)[:n].reshape(height, width)


@dataclass
class GoalField:
    """The cost-to-go of one (costmap, goal): ``values`` (H, W) m, finite everywhere."""

    goal: np.ndarray
    values: np.ndarray
    reached: np.ndarray  # (H, W) bool: the value is a path length (walls: via their nearest free cell)
    status: str
    origin: np.ndarray
    resolution: float
    fallback: str = ""  # why the last lookup used the straight line ("" = it did not)

    @property
    def euclidean(self) -> bool:
        return self.status not in (OK, OUTSIDE)

    def message(self) -> str:
        """The fault line the navigator reports ("" when the geodesic field was used)."""
        if not self.fallback:
            return ""
        return f"geodesic cost-to-go fell back to the straight line: {_MESSAGES[self.fallback]}"

    def distance(self, states: np.ndarray) -> np.ndarray:
        """Cost-to-go of states (..., >=2) by bilinear interpolation between cell centres; a
        point outside the grid adds its straight line to the nearest cell centre."""
        x, y = states[..., 0], states[..., 1]
        if self.euclidean:
            self.fallback = self.status
            return np.hypot(x - self.goal[0], y - self.goal[1])
        height, width = self.values.shape
        u = (x - self.origin[0]) / self.resolution - 0.5
        v = (y - self.origin[1]) / self.resolution - 0.5
        uc = np.clip(np.nan_to_num(u, nan=0.0), 0.0, width - 1.0)
        vc = np.clip(np.nan_to_num(v, nan=0.0), 0.0, height - 1.0)
        c0 = np.minimum(np.floor(uc).astype(np.intp), max(width - 2, 0))
        r0 = np.minimum(np.floor(vc).astype(np.intp), max(height - 2, 0))
        c1, r1 = np.minimum(c0 + 1, width - 1), np.minimum(r0 + 1, height - 1)
        fu, fv = uc - c0, vc - r0
        f = self.values
        value = ((f[r0, c0] * (1 - fu) + f[r0, c1] * fu) * (1 - fv)
                 + (f[r1, c0] * (1 - fu) + f[r1, c1] * fu) * fv)
        value = value + self.resolution * np.hypot(u - uc, v - vc)  # NaN states stay NaN
        # All states of a batch start at the robot: unreached there means the goal is unreachable.
        if r0.size and not self.reached[r0.flat[0], c0.flat[0]]:
            self.fallback = START_UNREACHED
            return np.hypot(x - self.goal[0], y - self.goal[1])
        self.fallback = ""
        return value


def compute(costmap: Costmap, goal: np.ndarray, clearance: float = 0.0) -> GoalField:
    """The field of (costmap, goal), without the cache (``clearance``: see search_walls)."""
    goal = np.asarray(goal, dtype=float)[:2]
    walls = search_walls(costmap, goal, clearance)  # a non-finite goal is refused by seeds()
    res, origin = costmap.resolution, costmap.origin
    cells, dist, status = seeds(walls, res, origin, goal)
    height, width = walls.shape
    if status not in (OK, OUTSIDE):
        return GoalField(goal, np.zeros(walls.shape), np.zeros(walls.shape, bool), status, origin, res)
    raw = search(walls, cells, dist, res)
    reached = np.isfinite(raw)
    xs = origin[0] + (np.arange(width) + 0.5) * res
    ys = origin[1] + (np.arange(height) + 0.5) * res
    straight = np.hypot(xs[None, :] - goal[0], ys[:, None] - goal[1])
    values = np.where(reached, raw, straight + UNREACHED_PENALTY * (height + width) * res)
    if walls.any() and (~walls).any():
        # A wall cell takes its nearest free cell's value plus the gap, so the field stays
        # continuous into obstacles (d_c of colliding rollouts) and walls are never "far".
        gap, (ir, ic) = ndimage.distance_transform_edt(walls, return_indices=True)
        values = np.where(walls, values[ir, ic] + gap * res, values)
        reached = np.where(walls, reached[ir, ic], reached)
    return GoalField(goal, values, reached, status, origin, res)


def goal_field(costmap: Costmap, goal: np.ndarray, clearance: float = 0.0) -> GoalField:
    """The cached field of (costmap, goal, clearance): computed on the first call for them."""
    key = (float(goal[0]), float(goal[1]), float(clearance))
    cached = costmap.cost_to_go_cache
    if cached is None or cached[0] != key:
        cached = costmap.cost_to_go_cache = (key, compute(costmap, goal, clearance))
    return cached[1]


def fallback_message(costmap: Costmap | None) -> str:
    """The fallback of the field last used on this costmap ("" if none or no field)."""
    cached = None if costmap is None else getattr(costmap, "cost_to_go_cache", None)
    return cached[1].message() if cached is not None else ""


def _timing(repeats: int = 30) -> None:
    """``python -m uge_mpc_ros.cost_to_go``: median times on the 20 m / 0.1 m local map over mpc_1."""
    import time

    from .dynamics import VehicleConfig
    from .world import World, resolve_world_path

    vehicle = VehicleConfig()
    world = Costmap.from_world(World.load(resolve_world_path("mpc_1")), vehicle, resolution=0.1)
    r0, c0 = (int(round((-1.0 - world.origin[k]) / 0.1)) for k in (1, 0))
    occupied = np.zeros((200, 200), bool)  # the window [-1, 19]^2 as the rolling map would see it
    part = world.occupied[r0:r0 + 200, c0:c0 + 200]
    occupied[:part.shape[0], :part.shape[1]] = part
    states = np.random.default_rng(0).normal(8.0, 2.0, (512, 81, 3))

    def median_ms(func, n: int = repeats) -> float:
        times = []
        for _ in range(n):
            start = time.perf_counter()
            func()
            times.append(time.perf_counter() - start)
        return 1e3 * float(np.median(times))

    for goal in (np.array([18.0, 18.0]), np.array([25.0, 25.0])):
        costmap = Costmap(occupied, 0.1, (-1.0, -1.0), world.footprint, outside_cost=0.0)
        walls = collision_walls(costmap)
        cells, dist, status = seeds(walls, 0.1, costmap.origin, goal)
        field = median_ms(lambda: compute(costmap, goal))
        kernel = median_ms(lambda: search(walls, cells, dist, 0.1))
        scipy_ms = median_ms(lambda: search_scipy(walls, cells, dist, 0.1), 5)
        lookup = median_ms(lambda: compute(costmap, goal).distance(states)) - field
        print(f"goal {goal.tolist()} ({status}), 200 x 200 cells: field {field:.1f} ms (search: kernel "
              f"{kernel:.1f} ms, scipy.sparse.csgraph {scipy_ms:.1f} ms); lookup of 512 x 81 states {lookup:.1f} ms")


if __name__ == "__main__":
    _timing()
