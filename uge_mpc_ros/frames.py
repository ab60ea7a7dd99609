"""Coordinate frames without ROS: rigid transforms, a latest-only transform tree, and the
planar LiDAR mount the local map needs.

A 2D LiDAR mounted on the vehicle is a 3D transform base -> laser. The map only needs its
projection on the ground plane, which exists when the scan plane is horizontal: the laser's z
axis is the base's +z (upright) or -z (upside down). Upside down, a beam at angle ``a`` in the
laser frame points at ``yaw - a`` in the base frame: the scan is mirrored. Anything else (a
tilted scan plane, a NaN, a quaternion that is not of unit length) is refused with the reason,
never projected into a silently wrong map.

The tree keeps the latest transform of each child frame (no history, no interpolation): the
controller needs the static mount and the latest ``map -> odom``, nothing older.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

QUATERNION_TOLERANCE = 1e-2  # | |q| - 1 | above this is refused, below it q is normalised
MAX_TILT = math.radians(2.0)  # scan plane tilt (rad) still treated as horizontal
# The farthest a LiDAR may sit from the base frame origin along x or y (m): the range of the
# lidar_offset / lidar_y parameters. A TF mount beyond it is no mount on the truck (a URDF in
# millimetres puts a LiDAR 0.25 m ahead 250 m ahead: all it sees fused outside the local map).
MAX_MOUNT_OFFSET = 10.0
# The farthest position (m, |x| or |y|) an odometry pose or a goal may have. Beyond ~9e17 m the
# local map's cell indices overflow int64 (a scan there raised OverflowError out of the cycle),
# and from ~1e14 m float64 no longer resolves a centimetre (plans change with the offset); at
# 1e9 m it still resolves 1e-7 m, and no odometry frame of a vehicle reaches it.
MAX_POSITION_M = 1e9
# The same for a yaw (rad): the rollouts add ~0.01 rad a step to it, lost in rounding at 1e17 rad
# (the plans stood still); a yaw from a quaternion lies in [-pi, pi], an integrated one far below.
MAX_YAW_RAD = 1e9


class FrameError(ValueError):
    """A transform that cannot be used (invalid, not planar, or not connected): says why."""


@dataclass(frozen=True)
class PlanarMount:
    """The LiDAR in the base frame, projected on the ground: position, heading, mirrored beams."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    mirrored: bool = False  # upside down: beam angles run clockwise in the base frame

    def __post_init__(self) -> None:
        if not all(math.isfinite(v) for v in (self.x, self.y, self.yaw)):
            raise FrameError(f"mount ({self.x!r}, {self.y!r}, {self.yaw!r}) must be finite")

    @classmethod
    def forward(cls, offset: float) -> PlanarMount:
        """The sensor ``offset`` m ahead of the base origin, facing forward."""
        return cls(x=float(offset))

    def origin(self, pose: np.ndarray) -> tuple[float, float]:
        """World (x, y) of the sensor for a base pose (x, y, theta)."""
        c, s = math.cos(pose[2]), math.sin(pose[2])
        return (float(pose[0] + c * self.x - s * self.y), float(pose[1] + s * self.x + c * self.y))

    def world_angles(self, theta: float, beam_angles: np.ndarray) -> np.ndarray:
        """World-frame directions of beams given at ``beam_angles`` in the sensor frame."""
        sign = -1.0 if self.mirrored else 1.0
        return theta + self.yaw + sign * np.asarray(beam_angles, dtype=float)

    def describe(self) -> str:
        return (f"x={self.x:.3f} y={self.y:.3f} yaw={math.degrees(self.yaw):.1f} deg"
                + (" upside down (mirrored)" if self.mirrored else ""))


# -- rigid transforms -----------------------------------------------------------------------------
def quaternion_problem(q: tuple[float, float, float, float] | np.ndarray) -> str | None:
    """Why the quaternion (x, y, z, w) cannot be a rotation (None: it can)."""
    q = np.asarray(q, dtype=float)
    if q.shape != (4,) or not np.isfinite(q).all():
        return f"quaternion {np.round(q, 4).tolist()} is not finite"
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        return f"quaternion {np.round(q, 4).tolist()} has norm {norm:.4f}, not 1"
    return None


def rotation_matrix(q: np.ndarray) -> np.ndarray:
    """3x3 rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def quaternion_of(roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    """(x, y, z, w) of the rotation R = Rz(yaw) Ry(pitch) Rx(roll), as tf2 builds it."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])


@dataclass(frozen=True)
class Transform:
    """Pose of a child frame in its parent: p_parent = R p_child + t."""

    translation: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))

    @classmethod
    def from_msg_values(cls, translation, quaternion) -> Transform:
        """Validated: a non-finite value or a quaternion off unit length raises FrameError."""
        t = np.asarray(translation, dtype=float)
        if t.shape != (3,) or not np.isfinite(t).all():
            raise FrameError(f"translation {np.round(t, 4).tolist()} is not finite")
        problem = quaternion_problem(quaternion)
        if problem is not None:
            raise FrameError(problem)
        q = np.asarray(quaternion, dtype=float)
        return cls(t, rotation_matrix(q / np.linalg.norm(q)))

    def __matmul__(self, other: Transform) -> Transform:
        """Composition: (a @ b) maps b's child frame into a's parent frame."""
        return Transform(self.rotation @ other.translation + self.translation, self.rotation @ other.rotation)

    def inverse(self) -> Transform:
        rt = self.rotation.T
        return Transform(-rt @ self.translation, rt)

    def apply(self, point: np.ndarray) -> np.ndarray:
        return self.rotation @ np.asarray(point, dtype=float) + self.translation


def planar_mount(transform: Transform, max_tilt: float = MAX_TILT) -> PlanarMount:
    """The ground projection of a sensor at ``transform`` (base <- sensor); FrameError if the
    sensor's scan plane is tilted by more than ``max_tilt``."""
    r = transform.rotation
    up = float(r[2, 2])  # the sensor's z axis, seen along the base's z
    tilt = math.acos(min(1.0, abs(up)))
    if tilt > max_tilt:
        raise FrameError(f"scan plane tilted by {math.degrees(tilt):.1f} deg (more than "
                         f"{math.degrees(max_tilt):.1f}): a 2D scan cannot be projected on the ground")
    yaw = math.atan2(r[1, 0], r[0, 0])  # the sensor's x axis in the ground plane
    return PlanarMount(float(transform.translation[0]), float(transform.translation[1]), yaw, mirrored=up < 0)


def _off_the_truck(mount: PlanarMount, what: str, base_frame: str) -> str:
    """Why ``mount`` (a frame's planar pose in ``base_frame``) is no frame on the truck, or "":
    farther than ``MAX_MOUNT_OFFSET`` along x or y (the lidar_offset / lidar_y range)."""
    if max(abs(mount.x), abs(mount.y)) <= MAX_MOUNT_OFFSET:
        return ""
    return (f"{what} at x={mount.x:g} y={mount.y:g} m from {base_frame!r}, more than {MAX_MOUNT_OFFSET:g} m "
            f"(the lidar_offset / lidar_y range): not a frame on the truck (a URDF in millimetres?)")


def lidar_mount(tree: "TransformTree", base_frame: str, laser_frame: str) -> tuple[PlanarMount | None, str, bool]:
    """The LiDAR's planar mount in ``base_frame`` from the tree: (mount, "", False); (None, why,
    False) when the tree has no transform for it (the lidar_* parameters stand in); (None, why,
    True) when it has one that cannot be used: a tilted scan plane, or farther from the base than
    ``MAX_MOUNT_OFFSET`` (a 250 m mount fused a wall 3 m ahead outside the map). Such scans are refused: the
    parameters would fuse them from where TF says the LiDAR is not (a rear LiDAR facing back,
    pitched 3 deg, was fused as a forward one: the wall behind mapped ahead). Node and replay."""
    if not laser_frame:
        return None, "the scans have no header.frame_id", False
    try:
        transform = tree.lookup(base_frame, laser_frame)
    except FrameError as exc:
        return None, str(exc), False
    try:
        mount = planar_mount(transform)
    except FrameError as exc:
        return None, str(exc), True
    far = _off_the_truck(mount, "LiDAR", base_frame)
    return (None, far, True) if far else (mount, "", False)


def base_pose_through(tree: "TransformTree", child_frame: str, base_frame: str,
                      pose: np.ndarray) -> tuple[np.ndarray | None, str]:
    """The planar pose of ``base_frame`` from the pose (x, y, yaw) of ``child_frame``, another
    frame of the vehicle (an odometry whose child_frame_id is, e.g., base_footprint or the IMU),
    through the tree's latest base <-> child transform; (None, why) when the tree cannot give
    it (also when the frames are farther apart than ``MAX_MOUNT_OFFSET``: a URDF in millimetres put
    the base 100 m behind the truck). The node and the bag replay both convert through this, so
    replay matches the vehicle."""
    try:
        offset = planar_mount(tree.lookup(child_frame, base_frame))  # the base, seen from the child
    except FrameError as exc:
        return None, str(exc)
    if offset.mirrored:
        return None, f"{child_frame!r} is upside down relative to {base_frame!r}"
    far = _off_the_truck(offset, repr(child_frame), base_frame)
    if far:
        return None, far
    x, y, th = (float(v) for v in pose)
    c, s = math.cos(th), math.sin(th)
    return np.array([x + c * offset.x - s * offset.y, y + s * offset.x + c * offset.y, th + offset.yaw]), ""


# -- the tree -------------------------------------------------------------------------------------
@dataclass
class _Edge:
    parent: str
    transform: Transform
    stamp_ns: int
    static: bool


class TransformTree:
    """Latest transform of each child frame; lookups chain through the common ancestor."""

    def __init__(self) -> None:
        self._edges: dict[str, _Edge] = {}
        self.version = 0  # bumped on every change, for callers that cache lookups

    def set(self, parent: str, child: str, translation, quaternion, stamp_ns: int = 0, static: bool = False) -> None:
        """Store one transform (parent <- child); FrameError (nothing stored) if it is invalid."""
        parent, child = parent.lstrip("/"), child.lstrip("/")  # tf2 ignores a leading slash
        if not parent or not child:
            raise FrameError(f"empty frame name in {parent!r} -> {child!r}")
        if parent == child:
            raise FrameError(f"transform from {parent!r} to itself")
        transform = Transform.from_msg_values(translation, quaternion)
        old = self._edges.get(child)
        if old is not None and old.parent != parent:
            raise FrameError(f"{child!r} already has the parent {old.parent!r}, not {parent!r}")
        if self._ancestors(parent).count(child):
            raise FrameError(f"{parent!r} -> {child!r} would close a loop")
        if old is not None and old.static and not static:
            raise FrameError(f"{parent!r} -> {child!r} is static; a dynamic transform may not replace it")
        if old is not None and not static and stamp_ns < old.stamp_ns:
            return  # an older dynamic transform: the newer one stays
        self._edges[child] = _Edge(parent, transform, int(stamp_ns), static)
        self.version += 1

    def forget_dynamic(self) -> None:
        """Drop every dynamic transform, keep the static ones (time jumped back: the newer stamps
        held would refuse every transform of the new time line as older)."""
        self._edges = {child: e for child, e in self._edges.items() if e.static}
        self.version += 1

    def frames(self) -> set[str]:
        return set(self._edges) | {e.parent for e in self._edges.values()}

    def is_below(self, frame: str, ancestor: str) -> bool:
        """Whether ``ancestor`` is on the way from ``frame`` to its root (a frame is not below itself)."""
        return ancestor.lstrip("/") in self._ancestors(frame.lstrip("/"))[1:]

    def _ancestors(self, frame: str) -> list[str]:
        chain = [frame]
        while chain[-1] in self._edges and len(chain) <= len(self._edges) + 1:
            chain.append(self._edges[chain[-1]].parent)
        return chain

    def _to_root(self, frame: str, stop: str) -> Transform:
        """root-ward frame ``stop`` <- ``frame``."""
        out = Transform()
        while frame != stop:
            edge = self._edges[frame]
            out = edge.transform @ out
            frame = edge.parent
        return out

    def lookup(self, target: str, source: str) -> Transform:
        """target <- source (maps points in ``source`` into ``target``), latest transforms."""
        target, source = target.lstrip("/"), source.lstrip("/")
        if target == source:
            return Transform()
        known = self.frames()
        for name in (target, source):
            if name not in known:
                raise FrameError(f"no transform involves frame {name!r} (known: {', '.join(sorted(known)) or 'none'})")
        up_source, up_target = self._ancestors(source), self._ancestors(target)
        common = next((f for f in up_source if f in up_target), None)
        if common is None:
            raise FrameError(f"frames {target!r} and {source!r} are not connected "
                             f"(roots {up_target[-1]!r} and {up_source[-1]!r})")
        return self._to_root(target, common).inverse() @ self._to_root(source, common)
