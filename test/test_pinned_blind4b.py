"""Regression tests for the survivors of the fourth blind mutation list, half b (the navigator path
and the ROS layer: tools/mutants_blind4b.py, results in docs/results/mutation_blind4b.json).

Each test names the mutant it kills and asserts behaviour computed by hand or a property that
the mutant breaks; each was checked to fail with its mutant applied and to pass without it. The
ros/ pieces tested here need no DDS and no rclpy runtime, so they run in the non-DDS stage; a few
mutants they kill were also caught by a test under test/ros (said in the test), which the
runner's non-DDS stage does not run."""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from uge_mpc_ros.controllers import MppiConfig, make_config
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.navigator import (DRIVING, NO_SOLUTION, RECOVERING, Navigator, NavigatorConfig,
                                   NavigatorSettings)

from constant_controller import ConstantCommand
from navigator_fixtures import INC, MS, SMALL, driving, scan, wall





class TestNavigatorNoSolution:
    def test_an_infinite_plan_cost_is_no_solution(self, monkeypatch):
        """b4b_nav_infinite_cost_driven: a plan whose cost is +inf (not NaN) must not be driven:
        the cycle stops with the reason, as for a NaN cost."""
        nav = driving()
        real = nav.controller.step

        def infinite(*args, **kwargs):
            plan = real(*args, **kwargs)
            plan.cost = math.inf
            plan.collided = False  # only the cost says there is no solution
            return plan

        monkeypatch.setattr(nav.controller, "step", infinite)
        nav.on_odom(100 * MS, np.zeros(3))
        nav.on_scan(100 * MS, scan())
        c = nav.cycle(110 * MS)
        assert c.status == NO_SOLUTION, c.status
        assert c.requested.tolist() == [0.0, 0.0]
        assert any("non-finite plan cost" in f for f in c.faults), c.faults


class Scripted(ConstantCommand):
    """The same command every cycle at no cost: only the navigator's decisions are under test."""

    name = "scripted"


def scripted_navigator(vehicle: VehicleConfig, **navigator) -> tuple[Navigator, Scripted]:
    settings = NavigatorSettings(method="mppi", controller=make_config("mppi", sample_budget=8, horizon=10),
                                 vehicle=vehicle, navigator=NavigatorConfig(safety_time=0.3, **navigator))
    nav = Navigator(settings)
    nav.controller = Scripted(MppiConfig(horizon=10, sample_budget=1), vehicle)
    nav.set_goal(np.array([5.0, 0.0]))
    return nav, nav.controller


class TestNavigatorHoldClock:
    def test_driving_backwards_fast_is_not_standing_still(self):
        """b4b_nav_standstill_signed_speed: a truck that may reverse drives backwards at 1 m/s for
        2 s, then its plan creeps (0.1 m/s, a hold). The hold clock starts when the published
        speed first falls below 0.2 m/s in magnitude, so the hold recovery comes recovery_after
        (1 s) later, not at once (as if the fast reverse had been standing still)."""
        vehicle = VehicleConfig(allow_reverse=True, v_min=-1.0)
        nav, scripted = scripted_navigator(vehicle)
        scripted.command = (-1.0, 0.0)
        cycles = []
        for t in range(100, 4500, 100):
            if t == 2100:
                scripted.command = (0.1, 0.0)
            nav.on_odom(t * MS, np.zeros(3))
            nav.on_scan(t * MS, scan())
            cycles.append((t, nav.cycle((t + 10) * MS)))
        assert any(c.command[0] == -1.0 for _, c in cycles)  # it did drive backwards at full speed
        slow = next(t for t, c in cycles if t >= 2100 and abs(c.command[0]) < 0.2)
        first = next(t for t, c in cycles if c.status == RECOVERING)
        assert all(c.status == DRIVING for t, c in cycles if t < first)
        assert first - slow == 1000, (slow, first)  # recovery_after after the first slow cycle


class TestNavigatorRetune:
    def test_a_live_vehicle_change_gives_the_map_the_new_footprint(self):
        """b4b_nav_retune_footprint_kept: widening the truck (vehicle.width 0.5 -> 1.2 m) through
        reconfigure must give the local map's costmap the new covering circles (2 of radius
        hypot(0.2, 0.6) = 0.632 m instead of 3 of 0.283 m), evidence kept: at x = 2.3 m the wide
        truck's front circle (centre 2.75 m) reaches the wall mapped at x = 3.2 m, the narrow one's
        (centre 2.817 m, reaching 3.10 m) does not."""
        nav = Navigator(SMALL)
        nav.set_goal(np.array([0.0, 8.0]))
        ahead = wall(3.0)  # 3 m ahead of the LiDAR (0.25 m ahead of the axle): cell [3.2, 3.3)
        nav.on_odom(0, np.zeros(3))
        nav.on_scan(0, scan(ahead))
        assert nav.cycle(10 * MS).status == DRIVING
        narrow = nav.settings.vehicle
        wide = replace(narrow, width=1.2)
        nav.reconfigure(replace(nav.settings, vehicle=wide))
        nav.on_odom(100 * MS, np.zeros(3))
        nav.on_scan(100 * MS, scan(np.full(360, np.nan)))  # no valid beam: the map learns nothing
        nav.cycle(110 * MS)
        costmap = nav.map.costmap()
        assert costmap.footprint == CircleFootprint.covering(wide)
        assert costmap.footprint.radius == pytest.approx(math.hypot(0.2, 0.6))
        probe = np.array([[2.3, 0.0, 0.0]])
        assert costmap.collides(probe)[0]
        as_before = Costmap(costmap.occupied, costmap.resolution, costmap.origin, CircleFootprint.covering(narrow),
                            outside_cost=0.0)
        assert not as_before.collides(probe)[0]  # the wall is where it was: only the footprint changed


class TestNavigatorProgress:
    def test_a_clock_jump_back_restarts_the_progress_window(self):
        """b4b_progress_clock_back_kept: at 10 s the baseline is taken; the clock then goes back to
        1 s. The window restarts there, so standing still until 2.5 s (1.5 s > the 1 s allowance)
        is no_progress; a baseline kept at 10 s would say nothing until 11 s."""
        from uge_mpc_ros.progress import ProgressChecker, ProgressConfig

        checker = ProgressChecker(ProgressConfig(required_distance=0.5, time_allowance=1.0))
        s = 1_000_000_000
        assert not checker.update(10 * s, 5.0)
        assert not checker.update(1 * s, 5.0)  # the clock went back
        assert not checker.update(int(1.9 * s), 5.0)
        assert checker.update(int(2.5 * s), 5.0)
        assert checker.events == 1


class TestNavigatorLocalMap:
    def test_clear_empties_the_costmap_already_built(self):
        """b4b_lm_clear_keeps_cache: clear() (a new odometry track, a clock jump back) must void
        the costmap built from the old evidence, not only the evidence: the next costmap() has no
        obstacle until a scan is fused again."""
        from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap

        m = RollingCostmap(LocalMapConfig(size=10.0, resolution=0.1))
        angles = -math.pi + INC * np.arange(360)
        ranges = np.where(np.abs(angles) < 0.2, 2.0, np.inf)
        for _ in range(3):
            m.update(np.zeros(3), ranges, -math.pi, INC, 0.15, 10.0)
        assert m.costmap().occupied.any() and m.costmap().point_cost(2.01, 0.0) == 1.0
        m.clear()
        assert not m.occupied.any()
        assert not m.costmap().occupied.any()
        assert m.costmap().point_cost(2.01, 0.0) == 0.0


# -- ros/ (ROS-free pieces: no DDS, no rclpy runtime) ---------------------------------------------
class TestNavigatorRosConversions:
    def test_a_twist_beyond_the_steering_limit_gives_the_limit(self):
        """b4b_conv_twist_steer_unclamped: a yaw rate no steering angle within max_steer gives
        (1 m/s at tan(0.7) / L) is inverted to max_steer, never to the 0.7 rad it would take."""
        from uge_mpc_ros.ros import conversions as cv

        wheelbase, max_steer = 0.5, 0.5
        for sign in (1.0, -1.0):
            twist = SimpleNamespace(linear=SimpleNamespace(x=1.0),
                                    angular=SimpleNamespace(z=sign * math.tan(0.7) / wheelbase))
            assert cv.command_of_twist(twist, wheelbase, max_steer).tolist() == [1.0, sign * max_steer]

    def test_a_clockwise_scan_is_timed_backwards_after_relisting(self):
        """b4b_conv_reversed_ti_sign: beams listed clockwise (angle_increment < 0), measured
        time_increment apart in that order. Relisted counter-clockwise, entry 0 is the beam measured
        last: it was measured (n - 1) time_increment after the stamp, the last entry at the stamp.
        (Also caught, through a whole replay, by test/ros/test_replay_foreign_bags.py.)"""
        from uge_mpc_ros.ros import conversions as cv

        n, ti = 9, 0.001
        msg = SimpleNamespace(ranges=list(np.arange(1.0, n + 1.0)), angle_min=1.0, angle_increment=-0.25,
                              angle_max=1.0 - 0.25 * (n - 1), range_min=0.1, range_max=20.0, time_increment=ti)
        scan = cv.scan_of_msg(msg)
        assert scan.ranges[0] == n  # the message's last entry first
        times = scan.beam_times()
        assert times[0] == pytest.approx((n - 1) * ti) and times[-1] == pytest.approx(0.0)
        assert np.all(np.diff(times) < 0)
        assert cv.scan_of_msg(msg, deskew=False).time_increment == 0.0


class TestNavigatorRosParams:
    @pytest.mark.parametrize("name", ["safety_time", "recovery_attempts", "recovery_after"])
    def test_the_lower_end_of_a_range_is_allowed(self, name):
        """b4b_params_range_low_exclusive: the ranges are inclusive (docs/parameters.md): the
        lower bound itself (safety_time 0 = monitor off, 0 recoveries, recovery_after 0 = never)
        passes the offline check, as the ROS descriptor lets it through. (Also caught by
        test/ros/test_ros_params.py: defaults and vehicle-file values that sit at a lower bound.)"""
        from uge_mpc_ros.ros.params import SPEC_BY_NAME, check_value, parse_assignment

        spec = SPEC_BY_NAME[name]
        low = type(spec.default)(spec.low)
        assert check_value(spec, low) == low
        assert parse_assignment(f"{name}:={low}") == (name, low)
        with pytest.raises(ValueError, match="outside"):
            check_value(spec, low - 1)

    def test_a_watchdog_longer_than_the_collision_check_is_noted(self):
        """b4b_params_note_stale_not_safety: the note compares watchdog_timeout with safety_time
        (a held command outlives its collision check), whatever stale_timeout is."""
        from uge_mpc_ros.ros.params import safety_notes

        notes = safety_notes({"safety_time": 0.3, "watchdog_timeout": 0.4, "stale_timeout": 0.5})
        assert any("longer than safety_time 0.3 s" in n for n in notes), notes
        assert not any("longer than safety_time" in n
                       for n in safety_notes({"safety_time": 0.5, "watchdog_timeout": 0.4, "stale_timeout": 0.3}))


class TestNavigatorRosReplay:
    def test_stamps_stepping_back_in_pieces_are_a_restarted_log(self):
        """b4b_replay_monotonic_last_not_newest: 10 s, then 9.5 s (within the 1 s allowed), then
        8.8 s: 1.2 s behind the newest stamp, a restarted log, although only 0.7 s behind the last."""
        from uge_mpc_ros.ros.replay import _check_monotonic

        s = 1_000_000_000
        last: dict[str, int] = {}
        _check_monotonic("/odom", last, 10 * s, 0)
        _check_monotonic("/odom", last, int(9.5 * s), 0)
        with pytest.raises(ValueError, match="jump back by 1.200 s"):
            _check_monotonic("/odom", last, int(8.8 * s), 0)

    def test_a_grid_cycle_is_compared_only_with_a_drive_within_half_a_period(self):
        """b4b_replay_nearest_drive_full_step: /drive at 0 and 100 ms, a 100 ms grid: a cycle at
        40 ms is 40 ms from the first (compared with it), one at 160 ms is 60 ms from the nearest,
        more than half a period: it has no recorded command (it would be the next cycle's).
        (Also caught, through a whole grid replay, by test/ros/test_ros_replay.py.)"""
        from uge_mpc_ros.ros.replay import _nearest_drive

        ms = 1_000_000
        drives = [(0, np.array([1.0, 0.0])), (100 * ms, np.array([2.0, 0.1]))]
        assert _nearest_drive(drives, 40 * ms, 100 * ms)[0].tolist() == [1.0, 0.0]
        assert _nearest_drive(drives, 150 * ms, 100 * ms)[0].tolist() == [2.0, 0.1]
        assert _nearest_drive(drives, 160 * ms, 100 * ms) == (None, None)

    def test_odometry_from_tf_has_the_heading_of_the_transform(self):
        """b4b_replay_tf_odom_yaw_transposed: a log without an Odometry topic gets its poses from
        /tf odom -> base_link; a transform turned by +0.3 rad (and -2.0 rad) is a pose with that
        heading, not its opposite (the transposed rotation). (Also caught, through a whole
        replay, by test/ros/test_replay_foreign_bags.py.)"""
        from uge_mpc_ros.frames import quaternion_of
        from uge_mpc_ros.ros.replay import BagData, _replay_tf

        data = BagData(odom=[], odom_frame="odom", base_frame="base_link")
        ms = 1_000_000
        # stamps from 50 ms: a stamp of 0 is an unset one, skipped (test/ros/test_foreign_logs.py)
        events = [(k * 50 * ms, 0, "tf", [("odom", "base_link", (1.0 + k, 2.0, 0.0), tuple(quaternion_of(yaw=yaw)),
                                           (k + 1) * 50 * ms)]) for k, yaw in enumerate((0.3, -2.0))]
        _replay_tf(data, [], events, ["base_link"])
        assert [t for t, _ in data.odom] == [50 * ms, 100 * ms]
        assert np.allclose([p for _, p in data.odom], [[1.0, 2.0, 0.3], [2.0, 2.0, -2.0]], atol=1e-12)


class TestNavigatorRosBag:
    def test_a_ros1_bag_whose_recorder_died_is_read_as_ros1(self, tmp_path):
        """b4b_bag_active_not_ros1: rosbag's ``.bag.active`` is a ROS 1 bag still being (or never
        finished being) written. Complete, it is read like a ``.bag``; cut short before its index,
        the one error says how to repair it (``rosbag reindex``), as for a ``.bag``."""
        from rosbags.rosbag1 import Writer as Writer1
        from rosbags.typesys import Stores, get_typestore

        from uge_mpc_ros.ros.bag import BagError, bag_topics, read_messages

        store = get_typestore(Stores.ROS1_NOETIC)
        string = store.types["std_msgs/msg/String"]
        path = tmp_path / "log.bag"
        with Writer1(path) as writer:
            conn = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=store)
            for k in range(20):
                writer.write(conn, 1_000 + k, store.serialize_ros1(string(data=f"m{k}"), "std_msgs/msg/String"))
        data = path.read_bytes()
        whole = tmp_path / "whole.bag.active"
        whole.write_bytes(data)
        assert bag_topics(whole) == {"/chatter": ("std_msgs/msg/String", 20)}
        assert [m.msg.data for m in read_messages(whole)][:2] == ["m0", "m1"]
        cut = tmp_path / "cut.bag.active"
        cut.write_bytes(data[:-100])  # the recorder died before it wrote the index
        with pytest.raises(BagError, match="rosbag reindex"):
            bag_topics(cut)
