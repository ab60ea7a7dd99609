"""Issue 14, ROS-free: goal updates, odometry gaps and jumps, the swept goal test, the scan pose
from a time-span history, control-rate limits and the no-solution recovery."""

import math
from dataclasses import replace

import numpy as np
import pytest

from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import (DRIVING, NO_SOLUTION, RECOVERING, REACHED, STALE_SCAN, STUCK, Navigator,
                                   NavigatorConfig, NavigatorSettings, Scan)

MS = 1_000_000
INC = 2 * math.pi / 360
SMALL = NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60))


def scan(ranges=None) -> Scan:
    return Scan(np.full(360, np.inf) if ranges is None else np.asarray(ranges, float), -math.pi, INC, 0.15, 10.0)


def wall(distance: float = 3.0) -> np.ndarray:
    r = np.full(360, np.inf)
    r[175:186] = distance  # straight ahead
    return r


def mark_wall(nav: Navigator, t_ms: int, distance: float = 2.0) -> None:
    nav.on_odom(t_ms * MS, np.zeros(3))
    for _ in range(3):  # three returns make the cells occupied
        nav.on_scan(t_ms * MS, scan(wall(distance)))
    nav.cycle((t_ms + 10) * MS)
    assert nav.map.occupied.any()


def nav_at(t_ms: int, pose=(0.0, 0.0, 0.0), settings=SMALL, goal=(5.0, 0.0)) -> Navigator:
    nav = Navigator(settings)
    nav.set_goal(np.array(goal))
    nav.on_odom(t_ms * MS, np.array(pose, float))
    nav.on_scan(t_ms * MS, scan())
    assert nav.cycle((t_ms + 10) * MS).status == DRIVING
    return nav


def count_resets(nav: Navigator, monkeypatch) -> list:
    calls = []
    real = nav.controller.reset
    monkeypatch.setattr(nav.controller, "reset", lambda *a, **k: (calls.append(1), real(*a, **k))[1])
    return calls


# -- 1. goal updates ------------------------------------------------------------------------------
def test_a_jittered_goal_keeps_the_controller_state_and_a_real_change_keeps_the_plan_in_execution(monkeypatch):
    rng = np.random.default_rng(14)
    nav = nav_at(0)
    resets = count_resets(nav, monkeypatch)
    for _ in range(50):  # re-published with +-3 cm jitter: the same goal
        nav.set_goal(np.array([5.0, 0.0]) + rng.uniform(-0.021, 0.021, 2))
    assert resets == [] and nav.goal.tolist() == [5.0, 0.0]  # the goal in force, no reset
    plan = nav.controller.nominal.copy()
    assert np.abs(plan[:, 0]).max() > 0.0  # a moving plan: what a reset would throw away
    nav.set_goal(np.array([5.0, 0.2]))  # a real change while under way: a new goal, the same warm start
    assert nav.goal.tolist() == [5.0, 0.2] and resets == []
    assert np.array_equal(nav.controller.nominal, plan)


def test_a_first_goal_and_a_goal_after_arrival_start_from_standing_still(monkeypatch):
    nav = Navigator(SMALL)
    resets = count_resets(nav, monkeypatch)
    nav.set_goal(np.array([5.0, 0.0]))  # the first goal
    assert len(resets) == 1
    nav.on_odom(0, np.array([4.9, 0.0, 0.0]))
    nav.on_scan(0, scan())
    assert nav.cycle(10 * MS).status == REACHED
    nav.set_goal(np.array([9.0, 0.0]))  # the next leg: the old plan braked to the goal
    assert len(resets) == 2 and not np.abs(nav.controller.nominal).any()
    nav.set_goal(None)
    nav.set_goal(np.array([9.0, 3.0]))  # after the goal was cleared
    assert len(resets) == 4


def test_a_goal_creeping_in_small_steps_moves_once_it_has_moved_past_the_tolerance(monkeypatch):
    nav = nav_at(0)
    seen = []
    for k in range(1, 11):  # 1 cm per message: each under the tolerance, 10 cm in all
        nav.set_goal(np.array([5.0 + 0.01 * k, 0.0]))
        seen.append(round(float(nav.goal[0]), 3))
    # measured from the goal in force, not the previous message: the 6th step (6 cm) is the change
    assert seen == [5.0] * 5 + [5.06] * 5


def test_a_turned_goal_is_a_new_goal(monkeypatch):
    nav = nav_at(0)
    nav.set_goal(np.array([5.0, 0.0]), yaw=0.0)
    nav.set_goal(np.array([5.0, 0.0]), yaw=math.radians(4.0))
    assert nav.goal_yaw == 0.0  # within goal_yaw_tolerance: the same goal
    nav.set_goal(np.array([5.0, 0.0]), yaw=math.radians(30.0))
    assert nav.goal_yaw == pytest.approx(math.radians(30.0))
    with pytest.raises(ValueError, match="yaw"):
        nav.set_goal(np.array([5.0, 0.0]), yaw=math.nan)


def test_the_reached_latch_survives_a_re_published_goal():
    nav = nav_at(0, pose=(4.5, 0.0, 0.0))
    nav.on_odom(100 * MS, np.array([4.95, 0.0, 0.0]))
    nav.on_scan(100 * MS, scan())
    assert nav.cycle(110 * MS).status == REACHED
    nav.set_goal(np.array([5.02, -0.01]))
    nav.on_odom(200 * MS, np.array([4.95, 0.0, 0.0]))
    nav.on_scan(200 * MS, scan())
    assert nav.cycle(210 * MS).status == REACHED


# -- 2. gaps and jumps, the goal test -------------------------------------------------------------
def arrive_then_resend(nav: Navigator, goal) -> None:
    nav.on_odom(100 * MS, np.array([*goal, 0.0]))
    for _ in range(3):
        nav.on_scan(100 * MS, scan(wall(2.0)))
    assert nav.cycle(110 * MS).status == REACHED
    nav.set_goal(None)
    nav.set_goal(np.array(goal))  # the mission sends the same goal again
    nav.on_odom(200 * MS, np.array([*goal, 0.0]))
    nav.on_scan(200 * MS, scan())
    assert nav.cycle(210 * MS).status == REACHED  # still there: reached again (the node's soak saw this)


def test_no_false_reached_after_a_gap_and_a_restart_far_away():
    """The soak scenario: arrival, odometry gap >= 5.5 s, odometry again 22.6 m away (plant restarted)."""
    goal = (18.0, 18.0)
    nav = nav_at(0, pose=(17.0, 18.0, 0.0), goal=goal)
    arrive_then_resend(nav, goal)
    assert nav.map.occupied.any()
    start = np.array([12.0, 14.0, 0.785])  # the old wall (20.25, 18) is inside the new window
    nav.on_odom(5700 * MS, start)  # no scan yet: what the cycle does to the old map shows
    c = nav.cycle(5710 * MS)
    assert c.status == STALE_SCAN and "odom gap of 5.500 s" in " ".join(c.faults) and not nav.map.occupied.any()
    for t in range(5800, 6600, 100):
        nav.on_odom(t * MS, start)
        nav.on_scan(t * MS, scan())
        c = nav.cycle((t + 10) * MS)
        assert c.status == DRIVING, (t, c.status)
    assert nav.tracks_restarted == 1 and c.pose[0] == pytest.approx(12.0, abs=0.1)


def test_seeded_gap_and_restart_trials_never_latch_reached():
    rng = np.random.default_rng(20)
    for trial in range(20):
        goal = rng.uniform(-10, 10, 2)
        nav = nav_at(0, pose=(*(goal - [0.5, 0.0]), 0.0), goal=tuple(goal))
        arrive_then_resend(nav, tuple(goal))
        gap_ms = int(rng.uniform(550, 8000))
        away = goal + rng.uniform(2.0, 25.0) * np.array([math.cos(a := rng.uniform(-math.pi, math.pi)), math.sin(a)])
        for k in range(5):
            t = 200 + gap_ms + 100 * k
            nav.on_odom(t * MS, np.array([*away, 0.0]))
            nav.on_scan(t * MS, scan())
            status = nav.cycle((t + 10) * MS).status
            assert status != REACHED, (trial, gap_ms, away)


def test_a_confirmed_jump_across_the_goal_is_not_a_sweep_through_it():
    nav = nav_at(0, pose=(0.0, 0.0, 0.0), goal=(5.0, 0.0))
    for t in (100, 200, 300):  # relocated to (10, 0) within the stale timeout: a jump, confirmed
        nav.on_odom(t * MS, np.array([10.0, 0.0, 0.0]))
        nav.on_scan(t * MS, scan())
        c = nav.cycle((t + 10) * MS)
    assert nav.tracks_restarted == 1 and c.status == DRIVING  # the chord (0,0)-(10,0) passes through the goal


def test_a_yaw_jump_restarts_the_track_and_clears_the_map():
    nav = nav_at(0)
    mark_wall(nav, 100)
    for t in (200, 250, 300):
        nav.on_odom(t * MS, np.array([0.0, 0.0, math.pi]))  # turned round in place: impossible
    assert nav.tracks_restarted == 1 and not nav.map.occupied.any()
    assert "deg confirmed" in " ".join(nav._faults)


def turn_poses(t0_ms: int, t1_ms: int, hz: float, speed=4.0, radius=0.87):
    """Poses on a left circle from (0, 0) heading +x (centre (0, radius))."""
    out = []
    for t in np.arange(t0_ms, t1_ms + 1e-9, 1000.0 / hz):
        th = speed * t * 1e-3 / radius
        out.append((int(round(t)), np.array([radius * math.sin(th), radius * (1 - math.cos(th)), th])))
    return out


@pytest.mark.parametrize("odom_hz", [50.0, 1000.0 / 300])
def test_the_goal_test_follows_the_path_not_the_chord_across_a_turn(odom_hz):
    """A late cycle (300 ms) on a tight turn: the chord between the cycle poses passes 0.1 m from
    the goal, the path itself 0.3 m (goal radius 0.25 m). Dense odometry (50 Hz) gives the path;
    sparse odometry (one sample per cycle) is joined by the arc of its heading change."""
    radius, speed = 0.87, 4.0
    p300 = turn_poses(300, 300, 1.0, speed, radius)[0][1]
    mid = 0.5 * p300[:2]
    centre = np.array([0.0, radius])
    goal = mid + 0.1 * (centre - mid) / np.linalg.norm(centre - mid)  # 0.1 m off the chord, towards the centre
    assert np.linalg.norm(goal - centre) == pytest.approx(radius - 0.3, abs=0.02)  # 0.3 m inside the arc
    nav = Navigator(replace(SMALL, cost=replace(SMALL.cost, goal_radius=0.25)))
    nav.set_goal(goal)
    nav.on_odom(0, np.zeros(3))
    nav.on_scan(0, scan())
    assert nav.cycle(0).status == DRIVING
    for t, pose in turn_poses(0, 300, odom_hz, speed, radius)[1:]:
        nav.on_odom(t * MS, pose)
    nav.on_scan(300 * MS, scan())
    assert nav.cycle(300 * MS).status == DRIVING


def test_the_goal_test_still_catches_a_goal_passed_between_cycles():
    nav = Navigator(SMALL)
    nav.set_goal(0.87 * np.array([math.sin(1.2), 1 - math.cos(1.2)]))  # on the turn's circle, passed at 0.26 s
    nav.on_odom(0, np.zeros(3))
    nav.on_scan(0, scan())
    nav.cycle(0)
    for t, pose in turn_poses(0, 400, 50.0)[1:]:
        nav.on_odom(t * MS, pose)
    nav.on_scan(400 * MS, scan())
    c = nav.cycle(400 * MS)
    assert c.status == REACHED and c.goal_distance > 0.5  # passed, not stopped at


# -- 3. the scan pose -----------------------------------------------------------------------------
def wall_x(nav: Navigator) -> float:
    occupied = np.argwhere(nav.map.occupied)
    return float(((occupied[:, 1] + nav.map.origin_cell[0] + 0.5) * nav.map.config.resolution).mean())


@pytest.mark.parametrize("odom_hz, age_ms", [(2000.0, 150), (2000.0, 400), (10.0, 100)])
def test_a_scan_is_fused_at_the_pose_interpolated_at_its_stamp(odom_hz, age_ms):
    """Driving at 4 m/s along +x; a scan taken ``age_ms`` before the cycle sees a wall 3 m ahead
    of where the vehicle was then (at x = 4 m/s * t). Before: refused at 2 kHz (64 messages = 32 ms)
    or fused at the pose of the odometry before it (up to 0.4 m off at 10 Hz)."""
    nav = Navigator(SMALL)
    nav.set_goal(np.array([50.0, 0.0]))
    step_ns = int(1e9 / odom_hz)
    now_ns = 1_000 * MS
    for t in range(0, now_ns + 1, step_ns):
        nav.on_odom(t, np.array([4.0 * t * 1e-9, 0.0, 0.0]))
    scan_ns = now_ns - age_ms * MS + 3 * step_ns // 4  # between two odometry samples
    for _ in range(3):  # three returns make the cells occupied
        nav.on_scan(scan_ns, scan(wall(3.0)))
    c = nav.cycle(now_ns)
    assert c.scans_fused == 3, c.faults
    true_wall = 4.0 * scan_ns * 1e-9 + SMALL.navigator.lidar_offset + 3.0
    assert wall_x(nav) == pytest.approx(true_wall, abs=0.1)  # the centres of the cells of the return


# -- 5. control rate limits -----------------------------------------------------------------------
def test_the_control_period_may_not_outlive_the_data_or_the_collision_check():
    with pytest.raises(ValueError, match=r"longer than stale_timeout=0.5 s.*control_rate >= 2 Hz"):
        NavigatorConfig(control_rate=1.0)
    with pytest.raises(ValueError, match=r"safety_time=0.3 s.*control_rate >= 3.33333 Hz"):
        NavigatorConfig(control_rate=2.5, safety_time=0.3)
    NavigatorConfig(control_rate=2.5)  # fine without the monitor
    NavigatorConfig(control_rate=1.0, stale_timeout=1.0)  # fine with a longer timeout
    with pytest.raises(ValueError, match="longer than the plan"):
        NavigatorSettings(controller=make_config("uge", horizon=2, dt=0.05),
                          navigator=NavigatorConfig(control_rate=2.0))
    with pytest.raises(ValueError, match="odom_history"):
        NavigatorConfig(odom_history=0.2)


# -- 7. recovery ----------------------------------------------------------------------------------
def stuck_nav(monkeypatch, **vehicle) -> Navigator:
    settings = replace(SMALL, vehicle=VehicleConfig(**vehicle))
    nav = nav_at(0, settings=settings)
    monkeypatch.setattr(nav, "_no_solution", lambda plan, costmap: "no solution: test")
    return nav


def run(nav: Navigator, t0_ms: int, t1_ms: int, ranges=None) -> list:
    out = []
    for t in range(t0_ms, t1_ms, 100):
        nav.on_odom(t * MS, np.zeros(3))
        nav.on_scan(t * MS, scan(ranges))
        out.append(nav.cycle((t + 10) * MS))
    return out


def test_persistent_no_solution_backs_up_twice_then_reports_stuck(monkeypatch):
    nav = stuck_nav(monkeypatch, v_min=-1.0, allow_reverse=True)
    cycles = run(nav, 100, 6000)
    statuses = [c.status for c in cycles]
    first = statuses.index(RECOVERING)
    assert set(statuses[:first]) == {NO_SOLUTION} and first == 10  # 1.0 s of no_solution
    assert all(c.requested.tolist() == [-0.3, 0.0] for c in cycles if c.status == RECOVERING)
    assert statuses.count(RECOVERING) == 20  # two attempts of 1.0 s
    assert statuses[-1] == STUCK and all(c.requested.tolist() == [0.0, 0.0] for c in cycles if c.status != RECOVERING)
    assert "2 recoveries" in " ".join(cycles[-1].faults)
    nav.set_goal(np.array([0.0, 5.0]))  # a new goal: recovery again allowed
    assert RECOVERING in [c.status for c in run(nav, 6000, 7500)]


def test_without_reverse_persistent_no_solution_is_stuck_at_zero(monkeypatch):
    nav = stuck_nav(monkeypatch)
    cycles = run(nav, 100, 2000)
    assert [c.status for c in cycles[:10]] == [NO_SOLUTION] * 10 and cycles[-1].status == STUCK
    assert all(c.requested.tolist() == [0.0, 0.0] for c in cycles) and "not allowed" in cycles[-1].faults[-1]


def test_no_reversing_into_a_mapped_obstacle(monkeypatch):
    nav = stuck_nav(monkeypatch, v_min=-1.0, allow_reverse=True)
    behind = np.full(360, np.inf)
    # a wall 0.45 m behind the LiDAR = 0.05 m behind the rear bumper (0.3 m was inside the
    # footprint: the truck's own body, ignored since the third review)
    behind[:6] = behind[-6:] = 0.45
    cycles = run(nav, 100, 2500, behind)
    assert RECOVERING not in [c.status for c in cycles] and cycles[-1].status == STUCK
    assert "blocked" in cycles[-1].faults[-1]


def test_a_feasible_plan_ends_the_recovery(monkeypatch):
    nav = stuck_nav(monkeypatch, v_min=-1.0, allow_reverse=True)
    assert run(nav, 100, 1200)[-1].status == RECOVERING
    monkeypatch.setattr(nav, "_no_solution", lambda plan, costmap: None)
    c = run(nav, 1200, 1300)[-1]
    assert c.status == DRIVING and c.command[0] >= 0.0


# -- odometry beyond the cycle time -----------------------------------------------------------------
def test_a_far_future_odometry_stamp_neither_clears_the_map_nor_locks_out_the_real_odometry():
    nav = nav_at(0)
    mark_wall(nav, 100)
    assert nav.on_odom(3_600_000 * MS, np.zeros(3)) is None  # held until the next cycle decides
    assert nav.on_odom(150 * MS, np.zeros(3)) is None  # the real odometry still comes in
    c = nav.cycle(160 * MS)
    assert "in the future" in " ".join(c.faults) and nav.odom_refused == 1
    assert nav.tracks_restarted == 0 and nav.map.occupied.any() and c.status == DRIVING


def test_odometry_delivered_late_after_a_stalled_cycle_is_taken_in_order():
    nav = nav_at(0)
    for t in range(100, 400, 20):  # the cycle stalled: these arrive before it runs
        assert nav.on_odom(t * MS, np.array([t * 1e-3, 0.0, 0.0])) is None
    nav.on_scan(380 * MS, scan())
    c = nav.cycle(390 * MS)
    assert c.status == DRIVING and c.odom_stamp_ns == 380 * MS and nav.odom_refused == 0
    assert nav.tracks_restarted == 0
    # after a stall longer than stale_timeout the odometry has a gap: a new track
    nav.on_odom(1200 * MS, np.array([1.2, 0.0, 0.0]))
    nav.on_scan(1200 * MS, scan())
    assert nav.cycle(1210 * MS).status == DRIVING and nav.tracks_restarted == 1


def test_a_feasible_plan_restarts_the_no_solution_clock(monkeypatch):
    """b3_nav_recovery_not_solved (tools/mutants_blind3.py): 0.8 s of no_solution, one feasible
    cycle, then 0.7 s of no_solution again: neither spell lasts recovery_after (1.0 s), so no
    recovery starts; a clock kept from the first spell would recover at 1.1 s."""
    nav = stuck_nav(monkeypatch, v_min=-1.0, allow_reverse=True)
    stuck = nav._no_solution
    assert {c.status for c in run(nav, 100, 900)} == {NO_SOLUTION}
    monkeypatch.setattr(nav, "_no_solution", lambda plan, costmap: None)
    assert run(nav, 900, 1000)[-1].status == DRIVING
    monkeypatch.setattr(nav, "_no_solution", stuck)
    assert [c.status for c in run(nav, 1000, 1700)] == [NO_SOLUTION] * 7
    assert RECOVERING in [c.status for c in run(nav, 1700, 2200)]  # 1.0 s after the feasible cycle
