"""Independent oracles for frames and odometry: quaternions with roll and pitch against
``scipy.spatial.transform.Rotation``, rigid-transform algebra against homogeneous 4x4 matrices,
the planar LiDAR mount against rotating a beam direction and projecting it on the ground, the
tree's lookups against brute-force chains, angle wrapping at +-pi, and the odometry history's
interpolation against scipy's Slerp.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from uge_mpc_ros.frames import (FrameError, Transform, TransformTree, base_pose_through, planar_mount,
                                quaternion_of, rotation_matrix)
from uge_mpc_ros.gaussian import wrap_angle
from uge_mpc_ros.odometry import PoseHistory, wrap
from uge_mpc_ros.ros.conversions import yaw_of


class Q:  # the attributes of a geometry_msgs/Quaternion
    def __init__(self, q) -> None:
        self.x, self.y, self.z, self.w = (float(v) for v in q)


def ang_diff(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2 * math.pi))


def random_euler(rng: np.random.Generator, n: int) -> np.ndarray:
    e = np.column_stack([rng.uniform(-math.pi, math.pi, n), rng.uniform(-1.5, 1.5, n),
                         rng.uniform(-math.pi, math.pi, n)])  # roll, pitch, yaw
    e[:8] = [[0, 0, math.pi], [0, 0, -math.pi], [math.pi, 0, 0], [0.3, 0, math.pi], [0, 0.2, -math.pi],
             [math.pi, 0, math.pi / 2], [-math.pi, 0.1, 0.0], [0.0, 0.0, 0.0]]
    return e


def homogeneous(t: Transform) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = t.rotation, t.translation
    return m


def random_transform(rng: np.random.Generator) -> Transform:
    q = Rotation.random(random_state=int(rng.integers(1 << 30))).as_quat()
    return Transform.from_msg_values(rng.uniform(-3, 3, 3), q)


# -- quaternions ------------------------------------------------------------------------------
def test_quaternion_of_and_rotation_matrix_match_scipy_zyx() -> None:
    rng = np.random.default_rng(41)
    for roll, pitch, yaw in random_euler(rng, 300):
        q = quaternion_of(roll, pitch, yaw)
        ref = Rotation.from_euler("ZYX", [yaw, pitch, roll])  # R = Rz(yaw) Ry(pitch) Rx(roll)
        assert abs(abs(float(np.dot(q, ref.as_quat()))) - 1.0) < 1e-12  # the same up to sign
        np.testing.assert_allclose(rotation_matrix(q), ref.as_matrix(), atol=1e-12)


def test_yaw_of_a_quaternion_with_roll_and_pitch_is_scipys_zyx_yaw() -> None:
    rng = np.random.default_rng(43)
    for roll, pitch, yaw in random_euler(rng, 400):
        q = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_quat()
        if rng.random() < 0.5:
            q = -q  # the same rotation
        expected = Rotation.from_quat(q).as_euler("ZYX")[0]
        assert ang_diff(yaw_of(Q(q)), expected) < 1e-9
        assert ang_diff(yaw_of(Q(q)), yaw) < 1e-9
        # the heading a forward unit vector takes, projected on the ground (pitch < 90 deg)
        fwd = Rotation.from_quat(q).apply([1.0, 0.0, 0.0])
        assert ang_diff(yaw_of(Q(q)), math.atan2(fwd[1], fwd[0])) < 1e-9
        assert ang_diff(yaw_of(Q(3.7 * q)), expected) < 1e-9  # not normalised: normalised first


def test_yaw_of_degenerate_quaternions() -> None:
    assert math.isnan(yaw_of(Q([0, 0, 0, 0])))
    assert math.isnan(yaw_of(Q([0, 0, math.nan, 1])))
    assert math.isnan(yaw_of(Q([0, 0, math.inf, 1])))
    assert yaw_of(Q([0, 0, 1, 0])) == pytest.approx(math.pi)  # yaw pi exactly: atan2(0+, -1)
    assert ang_diff(yaw_of(Q([0, 0, -1, 0])), math.pi) < 1e-12


# -- transforms -------------------------------------------------------------------------------
def test_composition_and_inverse_match_homogeneous_matrices() -> None:
    rng = np.random.default_rng(47)
    for _ in range(100):
        a, b, c = (random_transform(rng) for _ in range(3))
        np.testing.assert_allclose(homogeneous(a @ b), homogeneous(a) @ homogeneous(b), atol=1e-12)
        np.testing.assert_allclose(homogeneous(a.inverse()), np.linalg.inv(homogeneous(a)), atol=1e-12)
        ident = a @ a.inverse()
        np.testing.assert_allclose(homogeneous(ident), np.eye(4), atol=1e-12)
        np.testing.assert_allclose(homogeneous(a.inverse() @ a), np.eye(4), atol=1e-12)
        np.testing.assert_allclose(homogeneous((a @ b) @ c), homogeneous(a @ (b @ c)), atol=1e-12)
        p = rng.uniform(-5, 5, 3)
        np.testing.assert_allclose((a @ b).apply(p), a.apply(b.apply(p)), atol=1e-12)
        np.testing.assert_allclose(a.inverse().apply(a.apply(p)), p, atol=1e-12)


def test_tree_lookup_matches_a_brute_force_chain_of_matrices() -> None:
    rng = np.random.default_rng(53)
    tree = TransformTree()
    # map -> odom -> base -> {laser, imu -> imu_link}; map -> beacon
    parents = {"odom": "map", "base": "odom", "laser": "base", "imu": "base", "imu_link": "imu", "beacon": "map"}
    mats = {}
    for child, parent in parents.items():
        q = Rotation.random(random_state=int(rng.integers(1 << 30))).as_quat()
        t = rng.uniform(-2, 2, 3)
        tree.set(parent, child, t, q, stamp_ns=1, static=child in ("laser", "imu", "imu_link"))
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = Rotation.from_quat(q).as_matrix(), t
        mats[child] = m

    def to_map(frame: str) -> np.ndarray:
        m = np.eye(4)
        while frame != "map":
            m = mats[frame] @ m
            frame = parents[frame]
        return m

    frames = ["map", *parents]
    for target in frames:
        for source in frames:
            expected = np.linalg.inv(to_map(target)) @ to_map(source)  # target <- source
            np.testing.assert_allclose(homogeneous(tree.lookup(target, source)), expected, atol=1e-11)
    with pytest.raises(FrameError):
        tree.lookup("map", "nowhere")


def ground_angle(rotation: np.ndarray, beam: float) -> float:
    d = rotation @ np.array([math.cos(beam), math.sin(beam), 0.0])
    return math.atan2(d[1], d[0])


def test_planar_mount_maps_beams_as_rotating_and_projecting_them() -> None:
    rng = np.random.default_rng(59)
    for _ in range(200):
        yaw = rng.uniform(-math.pi, math.pi)
        flip = rng.choice(["none", "roll", "pitch"])
        roll, pitch = {"none": (0.0, 0.0), "roll": (math.pi, 0.0), "pitch": (0.0, math.pi)}[flip]
        q = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_quat()
        t = Transform.from_msg_values(rng.uniform(-1, 1, 3), q)
        mount = planar_mount(t)
        assert mount.mirrored is (flip != "none")
        assert (mount.x, mount.y) == (t.translation[0], t.translation[1])
        theta = rng.uniform(-math.pi, math.pi)
        beams = rng.uniform(-math.pi, math.pi, 8)
        got = mount.world_angles(theta, beams)
        for b, g in zip(beams, got):
            assert ang_diff(g, theta + ground_angle(t.rotation, b)) < 1e-9
    # A small tilt within MAX_TILT is accepted; 2.5 deg is refused.
    planar_mount(Transform.from_msg_values([0, 0, 0], quaternion_of(roll=math.radians(1.9))))
    with pytest.raises(FrameError):
        planar_mount(Transform.from_msg_values([0, 0, 0], quaternion_of(pitch=math.radians(2.5))))
    with pytest.raises(FrameError):
        planar_mount(Transform.from_msg_values([0, 0, 0], quaternion_of(roll=math.pi - math.radians(2.5))))


def se2(x: float, y: float, th: float) -> np.ndarray:
    c, s = math.cos(th), math.sin(th)
    return np.array([[c, -s, x], [s, c, y], [0, 0, 1.0]])


def test_base_pose_through_another_vehicle_frame_matches_se2_matrices() -> None:
    rng = np.random.default_rng(61)
    for _ in range(100):
        tree = TransformTree()
        off = (*rng.uniform(-1, 1, 2), rng.uniform(-math.pi, math.pi))
        tree.set("base", "imu", [off[0], off[1], 0.2], quaternion_of(yaw=off[2]), static=True)
        pose = np.array([*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi)])  # of the imu
        got, why = base_pose_through(tree, "imu", "base", pose)
        assert why == ""
        expected = se2(*pose) @ np.linalg.inv(se2(*off))  # odom <- imu <- base
        np.testing.assert_allclose(got[:2], expected[:2, 2], atol=1e-12)
        assert ang_diff(got[2], math.atan2(expected[1, 0], expected[0, 0])) < 1e-12


# -- wrapping -----------------------------------------------------------------------------------
def test_wrap_functions_against_atan2_and_their_documented_half_open_ranges() -> None:
    rng = np.random.default_rng(67)
    angles = np.concatenate([rng.uniform(-50, 50, 2000),
                             np.array([k * math.pi for k in range(-7, 8)]),
                             np.array([math.pi, -math.pi, np.nextafter(math.pi, 4), np.nextafter(-math.pi, -4),
                                       np.nextafter(math.pi, 0), np.nextafter(-math.pi, 0), 0.0, -0.0])])
    for a in angles:
        w = wrap(float(a))
        g = float(wrap_angle(np.array(a)))
        # Within an ulp or so of an odd multiple of pi rounding may land on the other end.
        tie = abs(abs(math.remainder(a, 2 * math.pi)) - math.pi) < 1e-12
        assert -math.pi <= w < math.pi or (tie and w == math.pi), a  # [-pi, pi)
        assert -math.pi < g <= math.pi or (tie and g == -math.pi), a  # (-pi, pi]
        ref = math.atan2(math.sin(a), math.cos(a))
        assert ang_diff(w, ref) < 1e-9 and ang_diff(g, ref) < 1e-9
        assert abs(w - a - 2 * math.pi * round((w - a) / (2 * math.pi))) < 1e-9  # a whole number of turns
    assert wrap(math.pi) == -math.pi and wrap(-math.pi) == -math.pi
    assert float(wrap_angle(np.array(math.pi))) == math.pi and float(wrap_angle(np.array(-math.pi))) == math.pi
    assert wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert float(wrap_angle(np.array(-3 * math.pi / 2))) == pytest.approx(math.pi / 2)


# -- odometry interpolation ------------------------------------------------------------------------
def test_history_interpolation_matches_scipy_slerp_and_linear_position() -> None:
    rng = np.random.default_rng(71)
    for _ in range(30):
        hist = PoseHistory(span_ns=10_000_000_000, capacity=1000)  # merges below 10 ms
        stamps = np.cumsum(rng.integers(20_000_000, 200_000_000, 20))
        poses = np.column_stack([np.cumsum(rng.normal(0, 0.3, 20)), np.cumsum(rng.normal(0, 0.3, 20)),
                                 rng.uniform(-math.pi, math.pi, 20)])
        poses[3, 2], poses[4, 2] = math.radians(179), math.radians(-179)  # across +-pi: 2 deg
        poses[7, 2], poses[8, 2] = math.pi, -math.pi  # the same heading written twice
        for t, p in zip(stamps, poses):
            hist.append(int(t), p)
        np.testing.assert_array_equal(hist.stamps, stamps)  # spaced above span/capacity: all kept
        queries = np.concatenate([rng.integers(stamps[0], stamps[-1], 50), stamps])
        for q in queries:
            i = int(np.searchsorted(stamps, q, side="right")) - 1
            got = hist.at(int(q))
            if i == len(stamps) - 1:
                np.testing.assert_array_equal(got, poses[-1])
                continue
            w = (q - stamps[i]) / (stamps[i + 1] - stamps[i])
            np.testing.assert_allclose(got[:2], poses[i, :2] + w * (poses[i + 1, :2] - poses[i, :2]), atol=1e-12)
            rots = Rotation.from_euler("z", poses[i:i + 2, 2:3])
            ref_yaw = Slerp([0.0, 1.0], rots)([w]).as_euler("zyx")[0, 0]
            assert ang_diff(got[2], ref_yaw) < 1e-9, (poses[i:i + 2, 2], w)
            if q != stamps[i]:  # a query at a sample's stamp returns that sample as stored
                assert -math.pi <= got[2] < math.pi
        assert hist.at(int(stamps[0]) - 1) is None and hist.at(int(stamps[-1]) + 1) is None
    # The midpoint of 179 deg and -179 deg is 180 deg, not 0.
    hist = PoseHistory(10**9, 8)
    hist.append(0, np.array([0, 0, math.radians(179)]))
    hist.append(100, np.array([1, 0, math.radians(-179)]))
    assert ang_diff(hist.at(50)[2], math.pi) < 1e-12


# -- odometry tracks: gaps, jumps and their confirmation ------------------------------------------------
class ReferenceTracker:
    """The module docstring's rules, as a list-based model: a pose the vehicle could not reach
    in the time since the newest one (speed and turn rate, plus margins; the turn the short way)
    is refused until ``confirm`` mutually reachable messages agree, which start a new track at
    the first of them; a gap longer than ``gap_s`` starts one too; an older stamp is refused."""

    def __init__(self, c) -> None:
        self.c, self.hist, self.pending, self.track = c, [], [], 0

    def ok(self, a, b) -> bool:
        dt = max(b[0] - a[0], 0) / 1e9
        dist = math.dist(a[1][:2], b[1][:2])
        turn = abs(math.remainder(b[1][2] - a[1][2], 2 * math.pi))
        return dist <= self.c.speed_max * dt + self.c.jump_margin_m and turn <= self.c.yaw_rate_max * dt + self.c.jump_margin_rad

    def accept(self, t: int, p) -> str:
        msg = (t, p)
        if not self.hist:
            self.hist, self.pending, self.track = [msg], [], self.track + 1
            return "new"
        if t < self.hist[-1][0] or (self.pending and t < self.pending[-1][0]):
            return "refused"  # older than the newest message, accepted or awaiting confirmation
        if (t - self.hist[-1][0]) / 1e9 > self.c.gap_s:
            self.hist, self.pending, self.track = [msg], [], self.track + 1
            return "new"
        if self.ok(self.hist[-1], msg):
            self.pending = []
            if t == self.hist[-1][0]:
                self.hist.pop()  # the same stamp again: the newer message wins
            self.hist.append(msg)
            return "accepted"
        self.pending = self.pending + [msg] if self.pending and self.ok(self.pending[-1], msg) else [msg]
        if len(self.pending) < self.c.confirm:
            return "refused"
        hist = []
        for m in self.pending:  # same stamps in the confirmation: the newer message wins
            if hist and hist[-1][0] == m[0]:
                hist.pop()
            hist.append(m)
        self.hist, self.pending, self.track = hist, [], self.track + 1
        return "new"


def test_odometry_tracker_matches_the_reference_model_on_random_streams() -> None:
    from uge_mpc_ros.odometry import OdometryTracker, TrackConfig

    rng = np.random.default_rng(73)
    config = TrackConfig(span_s=50.0, capacity=100_000, gap_s=0.5, speed_max=4.0, yaw_rate_max=2.0,
                         jump_margin_m=1.0, jump_margin_rad=0.5, confirm=3)
    kinds = set()
    for _ in range(40):
        tracker, ref = OdometryTracker(config), ReferenceTracker(config)
        t, pose = 0, np.zeros(3)
        for _ in range(60):
            r = rng.random()
            if r < 0.06:
                dt = int(rng.choice([-20_000_000, 0, 500_000_000, 500_000_001, 700_000_000]))
            else:
                dt = int(rng.integers(10_000_000, 100_000_000))
            if r > 0.9:  # a relocation: far away, or turned round
                pose = pose + np.array([*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi)])
            else:
                pose = pose + np.array([*rng.normal(0, 0.1, 2), rng.normal(0, 0.1)])
            pose[2] = math.remainder(pose[2], 2 * math.pi)
            t = max(t + dt, 0)
            before = tracker.track
            v = tracker.accept(t, pose.copy())
            got = "refused" if v.refused else ("new" if tracker.track != before else "accepted")
            assert (v.new_track is not None) == (got == "new" and before > 0)  # the first track has no reason
            want = ref.accept(t, pose.copy())
            assert got == want, (t, pose)
            assert tracker.track == ref.track
            np.testing.assert_array_equal(tracker.history.stamps, [m[0] for m in ref.hist])
            assert (np.diff(tracker.history.stamps) > 0).all()  # the binary searches need it
            kinds.add(want)
    assert kinds == {"new", "refused", "accepted"}


def test_odometry_reachability_and_gap_limits_are_inclusive() -> None:
    from uge_mpc_ros.odometry import OdometryTracker, TrackConfig

    config = TrackConfig(gap_s=0.5, speed_max=4.0, yaw_rate_max=2.0, jump_margin_m=1.0, jump_margin_rad=0.5)
    quarter = 250_000_000  # 0.25 s: 4 m/s x 0.25 s + 1 m = exactly 2 m
    for x, jump in ((2.0, False), (float(np.nextafter(2.0, 3.0)), True)):
        tr = OdometryTracker(config)
        tr.accept(0, np.zeros(3))
        assert (tr.accept(quarter, np.array([x, 0.0, 0.0])).refused is not None) is jump
    for yaw, jump in ((0.999999, False), (1.000001, True), (-0.999999, False), (-1.000001, True)):
        tr = OdometryTracker(config)
        tr.accept(0, np.array([0.0, 0.0, math.pi - 0.2]))  # turning across +-pi: the short way
        target = math.remainder(math.pi - 0.2 + yaw, 2 * math.pi)
        assert (tr.accept(quarter, np.array([0.0, 0.0, target])).refused is not None) is jump, yaw
    for gap, new in ((500_000_000, False), (500_000_001, True)):
        tr = OdometryTracker(config)
        tr.accept(0, np.zeros(3))
        assert (tr.accept(gap, np.zeros(3)).new_track is not None) is new


def test_a_message_older_than_a_pending_jump_is_out_of_order() -> None:
    """Found by the reference model (session 10): while a jump awaited confirmation, a message
    older than the pending ones (but newer than the last accepted) was taken into the
    confirmation (a step back in time reads as no motion), and the new track's history came out
    with its stamps out of order, so its binary-search lookups returned wrong poses."""
    from uge_mpc_ros.odometry import OdometryTracker, TrackConfig

    ms = 1_000_000
    tr = OdometryTracker(TrackConfig(confirm=3))
    tr.accept(1000 * ms, np.zeros(3))
    far = np.array([30.0, 0.0, 0.0])
    assert "jump" in tr.accept(1050 * ms, far).refused
    assert "jump" in tr.accept(1080 * ms, far).refused
    refused = tr.accept(1060 * ms, far).refused  # older than the newest pending message
    assert refused is not None and "out of order" in refused
    assert tr.accept(1100 * ms, far).new_track is not None  # the third of 1050, 1080, 1100
    np.testing.assert_array_equal(tr.history.stamps, [1050 * ms, 1080 * ms, 1100 * ms])
    np.testing.assert_array_equal(tr.pose_at(1090 * ms, hold_ns=0), far)


def test_a_jump_is_confirmed_by_consecutive_messages_each_reachable_from_the_one_before() -> None:
    from uge_mpc_ros.odometry import OdometryTracker, TrackConfig

    ms = 1_000_000
    tr = OdometryTracker(TrackConfig(confirm=3, speed_max=4.0, jump_margin_m=1.0))
    tr.accept(0, np.zeros(3))
    assert tr.accept(10 * ms, np.array([30.0, 0.0, 0.0])).refused  # A: a jump
    assert tr.accept(20 * ms, np.array([30.9, 0.0, 0.0])).refused  # B: 0.9 m from A, agrees
    # C: 0.8 m from A but 1.7 m from B (bound 1.04 m): it agrees with A only, so the
    # confirmation starts again at C instead of completing A, B, C.
    v = tr.accept(30 * ms, np.array([29.2, 0.0, 0.0]))
    assert v.refused is not None and v.new_track is None and tr.jump_pending_since == 30 * ms
    assert tr.accept(40 * ms, np.array([29.2, 0.0, 0.0])).refused
    assert tr.accept(50 * ms, np.array([29.2, 0.0, 0.0])).new_track is not None  # C and two more
    np.testing.assert_array_equal(tr.history.stamps, [30 * ms, 40 * ms, 50 * ms])
