"""Issue 6, ROS-free: every malformed input is cleaned or refused per message, named, counted,
and never crashes the cycle, poisons the map or lets a bad command out."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import (DRIVING, GOAL_IN_OBSTACLE, GOAL_OK, GOAL_OUTSIDE, NO_SOLUTION, STALE_ODOM,
                                   STALE_SCAN, Navigator)
from navigator_fixtures import INC, MS, SMALL, driving, scan, wall







def assert_safe(command, vehicle=VehicleConfig()):
    assert command.shape == (2,) and np.isfinite(command).all()
    assert vehicle.speed_low <= command[0] <= vehicle.v_max and abs(command[1]) <= vehicle.max_steer


BAD_SCANS = {
    "empty": (scan(np.zeros(0), angle_max=math.nan), "empty"),
    "zero increment": (scan(angle_increment=0.0), "angle_increment"),
    "negative increment": (scan(angle_increment=-INC), "angle_increment"),
    "nan increment": (scan(angle_increment=math.nan), "angle_increment"),
    "length disagrees": (scan(np.full(200, 2.0)), "200 ranges but the angles give 360"),
    "bad range limits": (scan(range_min=5.0, range_max=1.0), "range limits"),
    "too many beams": (scan(np.full(50_000, 2.0), angle_max=math.nan), "beams"),
}


@pytest.mark.parametrize("name", BAD_SCANS)
def test_a_malformed_scan_is_refused_named_and_counted(name):
    nav = driving()
    before = nav.map.log_odds.copy()
    bad, words = BAD_SCANS[name]
    nav.on_odom(100 * MS, np.zeros(3))
    nav.on_scan(100 * MS, bad)
    c = nav.cycle(110 * MS)
    assert nav.dropped_scans == 1 and any(words in f for f in c.faults), c.faults
    assert np.array_equal(nav.map.log_odds, before)  # nothing fused
    assert c.scans_fused == 0 and c.scan_stamp_ns == 0  # freshness not renewed
    assert_safe(c.command)


@pytest.mark.parametrize("offset_ms, words", [(5_000, "in the future"), (-2_000, "old")])
def test_a_scan_from_the_future_or_far_past_is_refused(offset_ms, words):
    nav = driving()
    nav.on_odom(100 * MS, np.zeros(3))
    nav.on_scan((100 + offset_ms) * MS, scan(wall()))
    c = nav.cycle(110 * MS)
    assert nav.dropped_scans == 1 and any(words in f for f in c.faults), c.faults
    assert not nav.map.occupied.any()
    # the future stamp did not make the scans look fresh: they go stale on time
    nav.on_odom(600 * MS, np.zeros(3))
    assert nav.cycle(610 * MS).status == STALE_SCAN


def test_bad_beam_values_are_cleaned_and_counted_without_poisoning_the_map():
    nav = driving()
    ranges = wall(3.0)
    ranges[0:10] = np.nan
    ranges[10:20] = -1.0
    ranges[20:30] = 0.0
    ranges[30:40] = -np.inf
    ranges[40:50] = 50.0  # beyond range_max: no return, clears like inf
    for t in (100, 200):  # two returns outweigh the first scan's clearing
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(ranges))
        c = nav.cycle((t + 10) * MS)
    assert c.scans_fused == 1 and nav.invalid_beams == 80
    assert np.isfinite(nav.map.log_odds).all()
    occupied_x = (np.argwhere(nav.map.occupied)[:, 1] + nav.map.origin_cell[0] + 0.5) * nav.map.config.resolution
    assert occupied_x.size and np.all(np.abs(occupied_x - 3.25) < 0.3)  # only the wall (sensor 0.25 m ahead)
    assert_safe(c.command)


def test_a_scan_without_any_valid_beam_does_not_count_as_fresh():
    nav = driving()
    for t in range(100, 700, 100):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(np.full(360, np.nan)))
        c = nav.cycle((t + 10) * MS)
    assert nav.empty_scans == 6 and c.status == STALE_SCAN and c.requested.tolist() == [0.0, 0.0]


def quat(x=0.0, y=0.0, z=0.0, w=1.0):
    return SimpleNamespace(x=x, y=y, z=z, w=w)


def test_quaternions_zero_and_non_finite_give_nan_non_normalised_is_normalised():
    from uge_mpc_ros.ros import conversions as cv

    yaw = 0.7
    unit = quat(z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    assert cv.yaw_of(unit) == pytest.approx(yaw) and cv.quaternion_problem(unit) is None
    scaled = quat(z=3 * unit.z, w=3 * unit.w)
    assert cv.yaw_of(scaled) == pytest.approx(yaw) and "non-normalised" in cv.quaternion_problem(scaled)
    assert math.isnan(cv.yaw_of(quat(w=0.0))) and cv.quaternion_problem(quat(w=0.0)) == "zero quaternion"
    assert math.isnan(cv.yaw_of(quat(w=math.nan))) and "non-finite" in cv.quaternion_problem(quat(w=math.nan))


@pytest.mark.parametrize("stamp_ms, pose, frame, words", [
    (100, (math.nan, 0.0, 0.0), "odom", "non-finite"),
    (100, (0.0, 0.0, math.nan), "odom", "non-finite"),  # what a zero quaternion becomes
    (100, (0.1, 0.0, 0.0), "map", "frame 'map'"),
    (-50, (0.0, 0.0, 0.0), "odom", "out of order"),
    (100, (4.0, 0.0, 0.0), "odom", "jump of 4.00 m"),
])
def test_bad_odometry_is_refused_with_the_reason_and_the_vehicle_stops(stamp_ms, pose, frame, words):
    nav = driving()
    reason = nav.on_odom(stamp_ms * MS, np.array(pose), frame)
    assert reason is not None and words in reason and nav.odom_refused == 1
    c = nav.cycle(110 * MS)
    assert words in " ".join(c.faults)
    nav.on_scan(550 * MS, scan())
    c = nav.cycle(560 * MS)  # only the refused message came: the odometry is stale
    assert c.status == STALE_ODOM and c.requested.tolist() == [0.0, 0.0]
    nav.on_odom(570 * MS, np.zeros(3), "odom")  # good data again: driving again
    nav.on_scan(570 * MS, scan())
    assert nav.cycle(580 * MS).status == DRIVING


def test_a_confirmed_odometry_jump_restarts_the_track_and_clears_the_map():
    nav = driving()
    for t in (100, 150):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(wall(2.0)))
        nav.cycle((t + 10) * MS)
    assert nav.map.occupied.any()
    reasons = [nav.on_odom(t * MS, np.array([10.0 + 0.01 * t, 5.0, 0.0])) for t in (200, 300, 400)]
    assert "jump" in reasons[0] and "jump" in reasons[1] and reasons[2] is None
    assert not nav.map.occupied.any() and nav.odom_refused == 2
    nav.on_scan(400 * MS, scan())
    c = nav.cycle(410 * MS)
    assert c.status == DRIVING and c.pose[0] == pytest.approx(14.0, abs=0.1) and "confirmed" in " ".join(c.faults)


def test_odometry_stamped_in_the_future_is_dropped_and_does_not_lock_out_the_real_one():
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(3_600_000 * MS, np.zeros(3))  # an hour ahead
    nav.on_scan(0, scan())
    c = nav.cycle(10 * MS)
    assert nav.odom_refused == 1 and c.requested.tolist() == [0.0, 0.0] and "in the future" in " ".join(c.faults)
    nav.on_odom(20 * MS, np.zeros(3))  # the real odometry is not locked out by the bad stamp
    nav.on_scan(20 * MS, scan())
    assert nav.cycle(30 * MS).status == DRIVING


def test_stale_input_stops_and_recovers():
    nav = driving()
    c = nav.cycle(700 * MS)
    assert c.status == STALE_ODOM and c.requested.tolist() == [0.0, 0.0]
    nav.on_odom(700 * MS, np.zeros(3))
    c = nav.cycle(710 * MS)
    assert c.status == STALE_SCAN and c.requested.tolist() == [0.0, 0.0]
    nav.on_scan(710 * MS, scan())
    c = nav.cycle(720 * MS)
    assert c.status == DRIVING
    speeds = [c.command[0]]
    for t in (800, 900):  # from standstill the plan may hold 0 for a period before it ramps up
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan())
        speeds.append(nav.cycle((t + 10) * MS).command[0])
    assert max(speeds) > 0


@pytest.mark.parametrize("goal, expected", [((5.0, 0.0), GOAL_OK), ((40.0, 0.0), GOAL_OUTSIDE),
                                            ((3.25, 0.0), GOAL_IN_OBSTACLE)])
def test_goal_status_is_reported_and_the_command_stays_safe(goal, expected):
    nav = Navigator(SMALL)
    nav.set_goal(np.array(goal))
    for t in range(0, 500, 100):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(wall(3.0)))  # returns at x = 3.25 (LiDAR 0.25 m ahead)
        c = nav.cycle((t + 10) * MS)
        assert_safe(c.command)
    assert c.goal_status == expected, c.goal_status


@pytest.mark.parametrize("goal", [(math.nan, 0.0), (0.0, math.inf)])
def test_a_nan_goal_is_refused_and_the_old_goal_kept(goal):
    nav = driving()
    with pytest.raises(ValueError, match="finite"):
        nav.set_goal(np.array(goal))
    assert nav.goal.tolist() == [5.0, 0.0]


def test_no_collision_free_plan_gives_a_stop_with_the_reason():
    """Boxed in: a wall all round at 0.3 m, so every sample collides at once."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(0, np.zeros(3))
    nav.on_scan(0, scan(np.full(360, 0.45)))
    c = nav.cycle(10 * MS)
    assert c.status == NO_SOLUTION and c.requested.tolist() == [0.0, 0.0]
    assert nav.no_solution == 1 and "collides" in c.faults[-1]


def test_non_finite_controller_output_gives_a_stop_with_the_reason(monkeypatch):
    nav = driving()
    real = nav.controller.step

    def broken(*args, **kwargs):
        plan = real(*args, **kwargs)
        plan.command = np.array([np.nan, 0.0])
        return plan

    monkeypatch.setattr(nav.controller, "step", broken)
    nav.on_odom(100 * MS, np.zeros(3))
    nav.on_scan(100 * MS, scan())
    c = nav.cycle(110 * MS)
    assert c.status == NO_SOLUTION and c.requested.tolist() == [0.0, 0.0] and "non-finite" in c.faults[-1]


def test_a_slow_cycle_is_counted_as_a_deadline_miss(monkeypatch):
    import time

    nav = driving()
    real = nav.controller.step
    monkeypatch.setattr(nav.controller, "step", lambda *a, **k: (time.sleep(0.12), real(*a, **k))[1])
    nav.on_odom(100 * MS, np.zeros(3))
    nav.on_scan(100 * MS, scan())
    before = nav.misses  # the set-up cycles may overrun on a loaded machine too: count this one
    c = nav.cycle(110 * MS)
    assert c.deadline_miss and nav.misses == before + 1 and c.compute_s > 0.1
    assert_safe(c.command)


def test_random_garbage_never_gives_a_bad_command():
    """A seeded shower of mixed good and malformed messages, cycle after cycle."""
    rng = np.random.default_rng(6)
    nav = driving()
    for k in range(1, 40):
        t = 100 * k
        kind = rng.integers(6)
        pose = np.array([0.01 * k, 0.0, 0.0])
        if kind == 0:
            pose = rng.normal(0, 1e3, 3) * rng.choice([1.0, np.nan, np.inf], 3)
        nav.on_odom((t + int(rng.integers(-300, 300)) * (kind == 1)) * MS, pose, rng.choice(["odom", "map"], p=[.9, .1]))
        n = int(rng.choice([0, 1, 359, 360, 361, 720]))
        ranges = rng.uniform(-5, 20, n) * rng.choice([1.0, np.nan, np.inf, -np.inf], n, p=[.7, .1, .1, .1])
        nav.on_scan((t + int(rng.integers(-1000, 1000)) * (kind == 2)) * MS,
                    scan(ranges, angle_increment=float(rng.choice([INC, 0.0, -INC, np.nan], p=[.8, .1, .05, .05])),
                         angle_max=float(rng.choice([-math.pi + 359 * INC, math.nan]))))
        c = nav.cycle((t + 10) * MS)
        assert_safe(c.command)
        assert np.isfinite(nav.map.log_odds).all()
    assert nav.dropped_scans > 0 and nav.odom_refused > 0


def test_a_flood_of_scans_is_capped_per_cycle():
    nav = driving()
    nav.on_odom(100 * MS, np.zeros(3))
    for k in range(50):
        nav.on_scan((60 + k) * MS, scan(wall()))
    c = nav.cycle(110 * MS)
    assert c.scans_fused == 8 and nav.dropped_scans == 42 and "42 scans skipped" in c.faults[0]
