"""Closed loop over real DDS: fake LiDAR + controller processes reach an MPC world's goal; the
run's bag replays offline (exactly) and over DDS (values round-trip)."""

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from uge_mpc_ros.ros import dds_env
from uge_mpc_ros.ros.bag import BagRecorder, read_messages
from uge_mpc_ros.ros.closed_loop import ClosedLoopConfig, run_closed_loop
from uge_mpc_ros.ros.conversions import command_of_drive, pose_of_odom, scan_of_msg, stamp_ns
from uge_mpc_ros.ros.replay import replay_bag

pytestmark = pytest.mark.dds
# This test checks the DDS pipeline (arrive, exit cleanly, the bag replays), not the method in the
# trap worlds (the seeded ROS-free benchmarks do that): an open 20 x 20 m field with one post
# beside the straight line to a goal 16 m ahead, the vehicle parameter file as shipped (geodesic
# cost-to-go), a 0.5 m goal radius, v_max 1.5 m/s: the simulator integrates wall time, so a
# cycle starved by the machine's load (cycles at 3.5 Hz were seen with load average 19 on the
# 2 cores) drives blind for that long; at 4 m/s two of four such runs missed the goal or hit the
# boundary, at 1.5 m/s a stall costs 2.7 times less distance.
WORLD = "open_post"
V_MAX, MAX_STEER, WHEELBASE = 1.5, math.radians(30.0), 0.5
GOAL_RADIUS = 0.5
CONTROLLER: dict = {"vehicle.v_max": V_MAX}
OVERLOADED = 0.10  # share of driving cycles over their period beyond which timing is not judged


def _world(out):
    tree = {"name": WORLD, "bounds": [0.0, 0.0, 20.0, 20.0], "start": [2.0, 2.0, math.pi / 2],
            "goals": [[2.0, 18.0]], "goal_radius": GOAL_RADIUS,
            "obstacles": {"circles": [[3.4, 9.0, 0.5]], "polygons": []}}
    path = out / f"{WORLD}.yaml"
    path.write_text(yaml.safe_dump(tree))
    return path


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("closed_loop")
    # Generous: 13-40 s unloaded; the limit only bounds a run that went wrong (e.g. circling).
    cfg = ClosedLoopConfig(world=str(_world(out)), controller_params=CONTROLLER, time_limit=120.0, bag=out / "bag",
                           log_dir=out, linger=0.5, startup_timeout=90.0)  # cold imports under load: generous
    result = run_closed_loop(cfg)
    if not result.success:  # show why, the node logs are the evidence
        for name, log in result.logs.items():
            print(f"--- {name}\n{log.read_text()[-3000:]}")
    return result


def _evidence(run, n: int = 15) -> str:
    """For a failure message: the run's outcome, the last cycles and the nodes' log tails."""
    statuses = ", ".join(f"{c.get('status')} v={c.get('v', math.nan):.2f}" for c in run.cycles[-n:])
    logs = "\n".join(f"--- {name}\n{log.read_text()[-1500:]}" for name, log in run.logs.items() if log.exists())
    return (f"outcome {run.outcome}, exit codes {run.exit_codes}, {len(run.cycles)} cycles in {run.wall_s:.0f} s, "
            f"status {run.status}\nlast cycles: {statuses}\n{logs}")


def test_reaches_the_goal_without_collision_and_exits_cleanly(run):
    assert run.outcome == "arrived", _evidence(run)
    assert run.exit_codes == {"uge_mpc_node": 0, "fake_lidar_node": 0}, _evidence(run)  # strings: never cut short
    assert run.status["min_clearance_m"] > 0.0
    t = run.timing()  # no compute-time limit here: that is a figure of the machine's load
    assert t["driving_cycles"] > 50


def test_the_node_keeps_up_with_its_inputs(run):
    """The simulator publishes odometry and scans at 10 Hz throughout, so no cycle may find its
    inputs stale and the stall watchdog must never have fired. (With rclpy's MultiThreadedExecutor
    the node went 0.3-2 s without any callback several times a minute: stale odometry, a cleared
    map, watchdog stops; see ros/safety_thread.py.) This is real-time behaviour, so a lapse is
    excused when the whole machine stalled with it: the odometry this process received (from the
    simulator, another process) had a gap over 0.25 s in the second before. With two CPU hogs a
    run saw two watchdog stops with no cycle over its period. And on a machine so loaded that the
    node's own cycles overran their period in more than 10 % of the driving cycles, it is not
    judged at all: skipped, with the figures."""
    odom_ns = sorted(m.log_ns for m in read_messages(run.bag, ["/odom"]))
    gaps = [(a, b) for a, b in zip(odom_ns, odom_ns[1:]) if b - a > 0.25e9]

    def machine_stalled(t: int, since: float = 1e9) -> bool:
        return any(a <= t + 0.2e9 and b >= t - since for a, b in gaps)

    driving_on = next(k for k, c in enumerate(run.cycles) if c["status"] == "driving")
    lapses = [(k, c["status"], c["stamp_ns"]) for k, c in enumerate(run.cycles[driving_on:], driving_on)
              if c["status"] in ("stale_odom", "stale_scan", "waiting", "error")]
    # Watchdog stops are judged from the first driving cycle on, as the statuses are: a stall
    # while the node is still joining the graph (two fresh-clone CI runs saw one of 0.43 s before
    # the first scan was fused, a watchdog zero to a truck never yet commanded) is start-up, not
    # keeping up; a stop counted in the first driving record fired before that cycle ran.
    lapses += [(k, "watchdog stop", b["stamp_ns"]) for k, (a, b) in enumerate(zip(run.cycles, run.cycles[1:]), 1)
               if k > driving_on and b["watchdog_stops"] > a["watchdog_stops"]]
    driving = [c for c in run.cycles if c["status"] == "driving"]
    overran = sum(c["compute_ms"] > 100.0 for c in driving)
    figures = (f"{overran} of {len(driving)} driving cycles over 100 ms, {len(gaps)} gaps over 0.25 s in the "
               f"odometry received, lapses (cycle, what, machine stalled): "
               f"{[(k, what, machine_stalled(t)) for k, what, t in lapses]}")
    if lapses and overran > OVERLOADED * len(driving):
        pytest.skip(f"machine overloaded: {figures}")
    def excused(k: int, what: str, t: int) -> bool:
        return what != "error" and machine_stalled(t)

    unexcused = [(k, what) for k, what, t in lapses if not excused(k, what, t)]
    assert not unexcused, f"{figures}\n{_evidence(run)}"
    if lapses:
        pytest.skip(f"every lapse during a machine-wide stall: {figures}")
    assert run.cycles[-1]["watchdog_stops"] == run.cycles[driving_on]["watchdog_stops"], f"{figures}\n{_evidence(run)}"


def test_cmd_vel_and_drive_are_consistent_finite_and_within_limits(run):
    twists, drives = [], []
    for m in read_messages(run.bag, ["/cmd_vel", "/drive"]):
        (twists if m.topic == "/cmd_vel" else drives).append((m.log_ns, m.msg))
    # (one controller publishes both: unequal counts were another run's node on this domain)
    assert len(drives) > 50 and abs(len(twists) - len(drives)) <= 2, (len(twists), len(drives))
    moving = 0
    # cmd_vel and drive are published one after the other under one lock (cycle, watchdog and
    # stops alike), so the k-th of each belong together; pairing by nearest time mixed a watchdog
    # zero with a cycle command sent a few ms apart
    for (_, twist), (_, drive) in zip(twists, drives):
        v, delta = command_of_drive(drive)
        assert np.isfinite([twist.linear.x, twist.angular.z, drive.drive.speed, drive.drive.steering_angle]).all()
        assert 0.0 <= v <= V_MAX + 1e-6 and abs(delta) <= MAX_STEER + 1e-6
        assert twist.linear.x == pytest.approx(v, abs=1e-6)  # /drive is float32
        assert twist.angular.z == pytest.approx(v * math.tan(delta) / WHEELBASE, abs=1e-5)
        moving += v > 0.1
    assert moving > 30
    assert command_of_drive(drives[-1][1])[0] == 0.0  # at the goal / on shutdown (steering held)


def test_the_live_run_keeps_the_rate_limits_and_brakes_hard_only_in_emergencies(run):
    """The commands this run sent over DDS (not only the recorded bags in bags/): each change
    within the actuator limits, a speed drop beyond max_decel only in a cycle flagged as
    emergency braking. The last command (the shutdown zero after arrival) is not a cycle's."""
    from uge_mpc_ros.dynamics import VehicleConfig
    from uge_mpc_ros.ros.replay import load_bag

    vehicle, period, tol = VehicleConfig(), 0.1, 1e-5  # config/uge_mpc.yaml keeps these limits
    bag = load_bag(run.bag)
    cycle_stamps = {c["stamp_ns"] for c in bag.cycles}
    # In the order sent (one reliable publisher: the order received), not by header stamp: a
    # cycle's command carries the cycle's start time and can leave after a zero the watchdog sent
    # while it computed. A command whose stamp is no cycle's was sent outside the cycle (the
    # watchdog, shutdown): a stop, braked by the drive at drive.acceleration, not a rate step.
    drives = [(command_of_drive(m.msg), stamp_ns(m.msg.header.stamp) in cycle_stamps)
              for m in read_messages(run.bag, ["/drive"])]
    assert len(drives) > 50 and max(c[0] for c, _ in drives) > 1.0
    for (before, _), (after, from_cycle) in zip(drives, drives[1:]):
        if not from_cycle:
            assert after[0] == 0.0 and after[1] == before[1], (before, after)  # zero, steering held
            continue
        assert after[0] - before[0] <= vehicle.max_accel * period + tol, (before, after)
        assert before[0] - after[0] <= vehicle.emergency_decel * period + tol, (before, after)
        assert abs(after[1] - before[1]) <= vehicle.max_steer_rate * period + tol, (before, after)
    cycles = [c for c in bag.cycles if "emergency" in c]
    assert len(cycles) > 50
    # each cycle from the command in effect when it ran (prev_v: the last one sent, also when
    # that was the watchdog's zero or a cycle's command limited from it)
    for c in cycles:
        limit = (vehicle.emergency_decel if c["emergency"] else vehicle.max_decel) * period
        assert c["prev_v"] - c["v"] <= limit + tol, c
        assert c["v"] - c["prev_v"] <= vehicle.max_accel * period + tol, c


def test_offline_replay_of_the_run_reproduces_its_commands(run):
    result = replay_bag(run.bag)
    assert result.mode == "recorded cycles"
    # The bag's /diagnostics reader and this process's own are two readers that match the node's
    # publisher each in its own time (volatile QoS): the bag may miss the first records, published
    # before its reader matched (seen once in a fresh-clone CI run: 123 of 124, the first one).
    # Only there: the goal goes out after the runner heard a cycle, so a missing record is one
    # before the goal, and from the bag's first record on every cycle is there.
    stamps = [c["stamp_ns"] for c in run.cycles]
    missed = len(stamps) - len(result.cycles)
    assert 0 <= missed <= 10 and [c.stamp_ns for c in result.cycles] == stamps[missed:], (missed, len(stamps))
    assert all(c["status"] == "no_goal" for c in run.cycles[:missed]), run.cycles[:missed]
    differ = [k for k, c in enumerate(result.cycles) if not np.array_equal(c.command, c.recorded)]
    # evidence for a failure: the recorder (best-effort /scan) must hold every scan the node fused
    fused = sum(c["scans_fused"] for c in run.cycles)
    assert not differ, (f"{len(differ)} of {len(result.cycles)} cycles differ from cycle {differ[0]} on; "
                        f"scans in the bag {run.bag_counts.get('/scan')}, fused by the node {fused}; notes {result.notes}")
    assert result.summary()["min_clearance_m"] > 0.0


def test_dds_replay_publishes_the_recorded_values(run, client, domain_id, tmp_path):
    played = tmp_path / "played"
    recorder = BagRecorder(client.node, played)
    # three seconds from the first command on (a cold process warms up for a few seconds first)
    from rosbags.highlevel import AnyReader

    with AnyReader([run.bag]) as reader:
        bag_start = reader.start_time  # what --start counts from
    first_drive = next(m.log_ns for m in read_messages(run.bag, ["/drive"]))
    start = f"{(first_drive - bag_start) * 1e-9 + 0.5:.2f}"
    cmd = [sys.executable, "-m", "uge_mpc_ros.cli", "replay", str(run.bag), "--dds", "--start", start, "--duration", "3",
           "--wait", "15", "--domain-id", str(domain_id), "--topics", "/odom", "/scan", "/drive"]
    proc = subprocess.Popen(cmd, env=dds_env.child_env(domain_id), stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    # /odom and /drive are reliable: every message of the window arrives (the window holds what the
    # run recorded: 30 at 10 Hz, 15 in a CI run under load, so counted from the bag, less one for its
    # edges); /scan is best effort (the sensor QoS), and under load this process lost 25 of 30: one
    # is enough to compare values
    lo = bag_start + int(float(start) * 1e9)
    in_window = {t: sum(lo <= m.log_ns <= lo + 3_000_000_000 for m in read_messages(run.bag, [t])) for t in ("/odom", "/drive")}
    assert min(in_window.values()) >= 6, f"the run recorded too little to replay: {in_window} in 3 s"
    enough = {"/odom": in_window["/odom"] - 1, "/drive": in_window["/drive"] - 1, "/scan": 1}
    try:
        client.spin_until(lambda: proc.poll() is not None, 60.0, "the bag player to finish")
        # messages still in flight when the player exited: wait for them, not for a fixed time
        client.spin_until(lambda: all(recorder.counts.get(t, 0) >= n for t, n in enough.items()),
                          20.0, f"{enough} of each topic recorded", lambda: f"{recorder.counts}\n{proc.stdout.read().decode()}")
    finally:
        if proc.poll() is None:
            proc.kill()
    output = proc.stdout.read().decode()
    assert proc.returncode == 0, output
    recorder.close()

    original = {}
    for m in read_messages(run.bag, ["/odom", "/scan", "/drive"]):
        original[(m.topic, stamp_ns(m.msg.header.stamp))] = m.msg
    got = list(read_messages(played, ["/odom", "/scan", "/drive"]))
    per_topic = {t: sum(m.topic == t for m in got) for t in ("/odom", "/scan", "/drive")}
    assert all(per_topic[t] >= n for t, n in enough.items()), (per_topic, output)
    for m in got:
        ref = original[(m.topic, stamp_ns(m.msg.header.stamp))]
        if m.topic == "/odom":
            assert np.array_equal(pose_of_odom(m.msg), pose_of_odom(ref))
        elif m.topic == "/scan":
            assert np.array_equal(scan_of_msg(m.msg).ranges, scan_of_msg(ref).ranges)
        else:
            assert np.array_equal(command_of_drive(m.msg), command_of_drive(ref))
