"""Every field of the other configs changes what its module does (issue 15, session 10).

For each config dataclass (``VehicleConfig``, ``PlantConfig``, ``LocalMapConfig`` and its
``InflationConfig``, ``ProgressConfig``, ``RecoveryConfig``, ``TrackConfig``, ``GateConfig``, the
command stage's constructor, ``NavigatorConfig``'s mappings) a table gives, per field, a
non-default value and a probe: the module run on a scripted input. The probe's output must differ
between the default and the changed value and, where a ``hand`` value is given, equal what was
worked out by hand from the formula the module documents. A meta-test generated from
``dataclasses.fields`` fails when a field has no entry. An entry may say that a field cannot
change the output alone only with the reason and a test of what it does change."""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, fields, replace
from typing import Callable

import numpy as np
import pytest

from uge_mpc_ros.actuator import ActuatorModel
from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.costmap import CircleFootprint, InflationConfig
from uge_mpc_ros.dynamics import BicycleModel, VehicleConfig
from uge_mpc_ros.frames import PlanarMount
from uge_mpc_ros.input_gate import GateConfig, InputGate
from uge_mpc_ros.local_map import LocalMapConfig, RollingCostmap
from uge_mpc_ros.navigator import NavigatorConfig
from uge_mpc_ros.odometry import OdometryTracker, TrackConfig
from uge_mpc_ros.plant import ActuatorPlant, PlantConfig
from uge_mpc_ros.progress import ProgressChecker, ProgressConfig
from uge_mpc_ros.recovery import Recovery, RecoveryConfig

NS = 1_000_000_000


@dataclass(frozen=True)
class Reach:
    value: object
    probe: Callable[[object], object]  # config -> what the module did on the scripted input
    hand: Callable[[object], object] | None = None  # config -> the same, worked out by hand
    context: dict | None = None  # other fields both runs need (the branch the field is read on)


@dataclass(frozen=True)
class CannotAlone:
    reason: str
    test: str  # the test below that checks what the field does change


def _close(a, b, atol: float = 1e-9) -> bool:
    """Equal, numbers within ``atol``, recursively through tuples."""
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(_close(x, y, atol) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(a - b) <= atol
    return a == b


def _same(a, b) -> bool:
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and np.array_equal(a, b)
    return a == b


# -- VehicleConfig: the model, the actuator, the stage, the footprint ---------------------------------------
def _yaw_step(v: VehicleConfig) -> float:
    return float(BicycleModel(v, 0.1).step(np.zeros(3), np.array([1.0, 0.3]))[2])


def _clipped(v: VehicleConfig) -> tuple:
    model = BicycleModel(v, 0.1)
    return tuple(model.clip(np.array([[0.2, 1.0], [10.0, -1.0]])).ravel().tolist())


def _speed_step(previous, target):
    return lambda v: tuple(ActuatorModel(v, 0.05).feasible_step(np.array(previous), np.array(target), 0.1).tolist())


def _footprint(v: VehicleConfig) -> tuple:
    """The costmap's covering circles and which beams of a fan the local map takes for the body."""
    covering = CircleFootprint.covering(v)
    ranges = np.linspace(0.2, 1.0, 24)
    body = RollingCostmap(LocalMapConfig(size=4.0), v).footprint_returns(
        ranges, -math.pi, 2 * math.pi / 24, PlanarMount.forward(0.25))
    return tuple(np.round(covering.offsets, 12).tolist()), round(covering.radius, 12), tuple(body.tolist())


def _e_stop(v: VehicleConfig) -> float:
    stage = CommandStage(v, 0.1, 0.05)
    stage.reset(np.array([2.0, 0.0]))
    return float(stage.shape(np.array([2.0, 0.0]), e_stop=True).command[0])


VEHICLE: dict[str, Reach | CannotAlone] = {
    "wheelbase": Reach(0.8, _yaw_step, lambda v: 0.1 * math.tan(0.3) / v.wheelbase),
    "length": Reach(1.2, _footprint),
    "width": Reach(0.7, _footprint),
    "footprint_offset": Reach(0.0, _footprint),
    "v_min": CannotAlone("v_min must be <= 0 (a floor above 0 would keep every stop rolling) and below 0 needs "
                         "allow_reverse", "test_allow_reverse_is_what_lets_v_min_below_0"),
    "v_max": Reach(2.0, _clipped, lambda v: (0.2, v.max_steer, v.v_max, -v.max_steer)),
    "max_steer": Reach(0.3, _clipped, lambda v: (0.2, v.max_steer, v.v_max, -v.max_steer)),
    "allow_reverse": CannotAlone("with v_min = 0 a reversing vehicle still plans forward only (speed_low = 0); it "
                                 "is the permission v_min < 0 needs", "test_allow_reverse_is_what_lets_v_min_below_0"),
    "max_accel": Reach(2.0, _speed_step([1.0, 0.0], [4.0, 0.0]), lambda v: (1.0 + 0.1 * v.max_accel, 0.0)),
    "max_decel": Reach(2.0, _speed_step([2.0, 0.0], [0.0, 0.0]), lambda v: (2.0 - 0.1 * v.max_decel, 0.0)),
    "max_steer_rate": Reach(1.0, _speed_step([1.0, 0.0], [1.0, 0.5]), lambda v: (1.0, 0.1 * v.max_steer_rate)),
    "emergency_decel": Reach(10.0, _e_stop, lambda v: 2.0 - 0.1 * v.emergency_decel),
    "actuator_limits": Reach(False, _speed_step([1.0, 0.0], [4.0, 0.5]),
                             lambda v: (4.0, 0.5) if not v.actuator_limits else (1.3, 0.3)),
}


def test_allow_reverse_is_what_lets_v_min_below_0() -> None:
    with pytest.raises(ValueError, match="allow_reverse"):
        VehicleConfig(v_min=-1.0)
    with pytest.raises(ValueError, match="must be able to stop"):
        VehicleConfig(v_min=0.5)
    reversing = VehicleConfig(v_min=-1.0, allow_reverse=True)
    assert _clipped(reversing)[0] == 0.2 and BicycleModel(reversing, 0.1).clip(np.array([-3.0, 0.0]))[0] == -1.0
    assert reversing.speed_low == -1.0 and VehicleConfig(allow_reverse=True).speed_low == 0.0


# -- PlantConfig: one 0.05 s step of the simulated actuators -----------------------------------------------
def _plant(command):
    def probe(p: PlantConfig) -> tuple:
        plant = ActuatorPlant(VehicleConfig(), 0.05, p)
        plant.step(np.array(command))
        return tuple(plant.actual.tolist())
    return probe


PLANT: dict[str, Reach | CannotAlone] = {
    # first-order lag, exact for a constant target: change = error (1 - exp(-dt / tau))
    "speed_tau": Reach(0.4, _plant([0.1, 0.0]), lambda p: (0.1 * (1 - math.exp(-0.05 / p.speed_tau)), 0.0)),
    "steer_tau": Reach(0.3, _plant([0.0, 0.1]), lambda p: (0.0, 0.1 * (1 - math.exp(-0.05 / p.steer_tau)))),
    # a 2 m/s step: the lag asks 0.442 m/s, the ESC allows max_accel x dt = 0.15 (x limit_scale)
    "rate_limits": Reach(False, _plant([2.0, 0.0]),
                         lambda p: ((2.0 * (1 - math.exp(-0.25)) if not p.rate_limits else 0.15), 0.0)),
    # and 0.5 rad of steering: the lag asks 0.197 rad, the servo allows 3 rad/s x 0.05 s (x limit_scale)
    "limit_scale": Reach(0.5, _plant([2.0, 0.5]), lambda p: (0.15 * p.limit_scale, 0.15 * p.limit_scale)),
}


# -- LocalMapConfig: one scripted scan -----------------------------------------------------------------
SMALL_MAP = LocalMapConfig(size=6.0, resolution=0.1)


def _fused(cfg: LocalMapConfig, scans: int = 1) -> RollingCostmap:
    """At the origin, LiDAR 0.25 m ahead: beam 0 returns at 2 m straight ahead, beam 1 (90 deg left)
    has no return (inf), beam 2 (180 deg) returns from 0.3 m behind the LiDAR (inside the body)."""
    m = RollingCostmap(cfg, VehicleConfig())
    for _ in range(scans):
        m.update(np.zeros(3), np.array([2.0, np.inf, 0.3]), 0.0, math.pi / 2, 0.15, 5.0, 0.25)
    return m


def _cell(m: RollingCostmap, x: float, y: float) -> float:
    col = math.floor(x / m.config.resolution) - m.origin_cell[0]
    row = math.floor(y / m.config.resolution) - m.origin_cell[1]
    return float(m.log_odds[row, col])


def _map_probe(cfg: LocalMapConfig) -> tuple:
    m = _fused(cfg)
    return (m.log_odds.shape, _cell(m, 2.25, 0.0), _cell(m, 1.0, 0.0), _cell(m, 0.25, 2.0),
            bool(m.occupied.any()))


def _saturated(cfg: LocalMapConfig) -> tuple:
    m = _fused(cfg, scans=10)
    return _cell(m, 2.25, 0.0), _cell(m, 1.0, 0.0)


def _body_returns(cfg: LocalMapConfig) -> int:
    """Through scan fusion (where the body test is applied): beam 2's return is inside the footprint."""
    from uge_mpc_ros.input_gate import Scan
    from uge_mpc_ros.scan_fusion import ScanFusion

    fusion = ScanFusion([])
    m = RollingCostmap(cfg, VehicleConfig())
    scan = Scan(np.array([2.0, np.inf, 0.3]), 0.0, math.pi / 2, 0.15, 5.0, math.pi)
    fusion.fuse([(0, scan, np.zeros(3))], 0, m, PlanarMount.forward(0.25))
    return fusion.body_returns


def _inflated(cfg: LocalMapConfig) -> tuple:
    costmap = _fused(cfg, scans=3).costmap()
    states = np.array([[[x, 0.0, 0.0] for x in (0.8, 0.9, 1.0, 1.1)]])  # footprint 0.5-0.9 m from the return
    return tuple(np.round(costmap.footprint_cost(states)[0], 12).tolist())


LOCAL_MAP: dict[str, Reach | CannotAlone] = {
    "size": Reach(8.0, lambda c: _fused(c).log_odds.shape, lambda c: (round(c.size / c.resolution),) * 2),
    "resolution": Reach(0.2, _map_probe, lambda c: ((round(c.size / c.resolution),) * 2,) + _map_probe(c)[1:]),
    "hit_log_odds": Reach(1.5, _map_probe),  # the return's cell: + hit
    "miss_log_odds": Reach(-0.8, _map_probe),  # a cleared cell on the ray: + miss
    "min_log_odds": Reach(-1.0, _saturated, lambda c: (c.max_log_odds, max(c.min_log_odds, -4.0))),
    "max_log_odds": Reach(2.0, _saturated, lambda c: (min(c.max_log_odds, 9.0), c.min_log_odds)),
    "occupied_log_odds": Reach(1.0, _map_probe),  # one hit (0.9) is no longer occupied
    "clear_on_no_return": Reach(False, _map_probe),  # the no-return ray clears (-0.4) or not (0)
    "ignore_footprint_returns": Reach(False, _body_returns, lambda c: 1 if c.ignore_footprint_returns else 0),
    "inflation": CannotAlone("a nested config: each of its fields has its own entry in INFLATION",
                             "test_every_inflation_field_reaches_the_costmap"),
}
INFLATION: dict[str, Reach] = {
    "inflation_radius": Reach(0.2, _inflated),
    "cost_scaling": Reach(10.0, _inflated),
    "inscribed_cost": Reach(0.5, _inflated),
}


# -- ProgressConfig: a scripted approach ------------------------------------------------------------------
def _progress(cfg: ProgressConfig) -> tuple:
    """5 m at 0 s, 4.8 m at 6 s, 4.7 m at 11 s: 0.3 m in 11 s."""
    checker = ProgressChecker(cfg)
    verdicts = tuple(checker.update(int(t * NS), d) for t, d in ((0.0, 5.0), (6.0, 4.8), (11.0, 4.7)))
    return verdicts, checker.noise_scale, checker.use_geodesic


PROGRESS: dict[str, Reach] = {
    "required_distance": Reach(0.2, _progress, lambda c: ((False, False, c.required_distance > 0.3),
                                                          c.explore_gain if c.required_distance > 0.3 else 1.0, False)),
    "time_allowance": Reach(20.0, _progress, lambda c: ((False, False, c.time_allowance < 11.0), 1.0, False)),
    "explore_gain": Reach(3.0, _progress, lambda c: ((False, False, True), c.explore_gain, False)),
    "switch_to_geodesic": Reach(True, _progress, lambda c: ((False, False, True), 1.0, c.switch_to_geodesic)),
}


# -- RecoveryConfig: persistent no_solution on an empty map, a forward-only truck -------------------------
def _recovery(cfg: RecoveryConfig, vehicle: VehicleConfig = VehicleConfig()) -> tuple:
    """(kind, speed) of the actions at 0.1 s cycles over 6 s of no solution, compressed to runs."""
    empty = RollingCostmap(LocalMapConfig(size=8.0), vehicle)
    empty.update(np.zeros(3), np.full(8, np.inf), -math.pi, math.pi / 4, 0.15, 5.0, 0.25)
    recovery = Recovery()
    runs: list[list] = []
    for k in range(61):
        action = recovery.no_solution(int(k * 0.1 * NS), cfg, vehicle, 0.05, np.zeros(3), empty.costmap())
        key = (action.kind, round(float(action.command[0]), 9))
        if runs and runs[-1][0] == key:
            runs[-1][1] += 1
        else:
            runs.append([key, 1])
    return tuple((k, n) for k, n in runs)


def _held(cfg: RecoveryConfig) -> tuple:
    empty = RollingCostmap(LocalMapConfig(size=8.0), VehicleConfig())
    empty.update(np.zeros(3), np.full(8, np.inf), -math.pi, math.pi / 4, 0.15, 5.0, 0.25)
    action = Recovery().held(int(2 * NS), 1.5, "held", cfg, VehicleConfig(), 0.05, np.zeros(3), empty.costmap())
    return None if action is None else action.kind


def _steered(cfg: RecoveryConfig) -> float:
    """The steering of a hold's escape on an empty map when the rank prefers the most turned-left
    end (reversing on right lock turns the nose left): 0 backing straight, -max_steer steered."""
    empty = RollingCostmap(LocalMapConfig(size=8.0), VehicleConfig())
    empty.update(np.zeros(3), np.full(8, np.inf), -math.pi, math.pi / 4, 0.15, 5.0, 0.25)
    action = Recovery().held(int(2 * NS), 1.5, "held", cfg, VehicleConfig(), 0.05, np.zeros(3), empty.costmap(),
                             rank=lambda ends: -ends[:, 2])
    return round(float(action.command[1]), 9)


REVERSING = {"reverse": True}
RECOVERY: dict[str, Reach] = {
    # with reverse allowed: wait 1 s (11 cycles incl. t = 0... 1.0 excl.), reverse 1 s at 0.3 m/s, twice, then stuck
    "after_s": Reach(2.0, _recovery, context=REVERSING),
    "reverse_s": Reach(0.5, _recovery, context=REVERSING),
    "speed": Reach(0.5, _recovery, context=REVERSING),
    "attempts": Reach(1, _recovery, context=REVERSING),
    "reverse": Reach(True, _recovery),
    "on_hold": Reach(False, _held, lambda c: "reverse" if c.on_hold else None, context=REVERSING),
    "steer": Reach(True, _steered, lambda c: round(-VehicleConfig().max_steer, 9) if c.steer else 0.0,
                   context=REVERSING),
}


def test_the_recovery_script_by_hand() -> None:
    # after_s 1 s of waiting (t = 0.0 .. 0.9: 10 cycles), then reverse_s = 1 s at -0.3 m/s (t = 1.0 .. 1.9),
    # the clock restarts at 2.0: wait to 2.9, reverse 3.0 .. 3.9, then the 2 attempts are spent: stuck.
    assert _recovery(RecoveryConfig(reverse=True)) == (
        (("wait", 0.0), 10), (("reverse", -0.3), 10), (("wait", 0.0), 10), (("reverse", -0.3), 10),
        (("wait", 0.0), 10), (("stuck", 0.0), 11))
    assert _recovery(RecoveryConfig()) == ((("wait", 0.0), 10), (("stuck", 0.0), 51))  # may not reverse


# -- TrackConfig: a scripted odometry stream --------------------------------------------------------------
def _odometry(cfg: TrackConfig) -> tuple:
    tracker = OdometryTracker(cfg)
    stream = [(0.0, (0.0, 0.0, 0.0)), (0.1, (0.3, 0.0, 0.0)),
              (0.2, (2.0, 0.0, 0.0)),  # 1.7 m in 0.1 s: beyond 4 m/s x 0.1 s + 1 m
              (0.3, (2.3, 0.0, 0.0)), (0.4, (2.6, 0.0, 0.0)),  # beyond from 0.3 m too; the third confirms
              (0.5, (2.7, 0.0, 0.9)),  # 0.9 rad in 0.1 s: beyond 4.6 rad/s x 0.1 s + 0.35 rad
              (1.2, (2.75, 0.0, 0.9))]  # 0.8 s after the last accepted one: beyond the 0.5 s gap
    stream += [(1.3 + 0.1 * k, (2.8 + 0.1 * k, 0.0, 0.9)) for k in range(30)]
    verdicts = []
    for t, pose in stream:
        v = tracker.accept(int(round(t * NS)), np.array(pose))
        verdicts.append("refused" if v.refused else "new" if v.new_track else "ok")
    newest = tracker.history.newest()[0]
    known_back = tracker.history.at(newest - int(1.5 * NS)) is not None  # within span_s of the newest
    return tuple(verdicts[:8]), tracker.track, len(tracker.history), known_back


TRACK: dict[str, Reach] = {
    "span_s": Reach(1.0, _odometry),
    "gap_s": Reach(1.0, _odometry),
    "speed_max": Reach(10.0, _odometry),
    "yaw_rate_max": Reach(6.0, _odometry),
    "jump_margin_m": Reach(1.5, _odometry),
    "jump_margin_rad": Reach(0.6, _odometry),
    "confirm": Reach(4, _odometry),
    "capacity": Reach(5, _odometry),
}


def test_the_odometry_script_by_hand() -> None:
    verdicts, tracks, kept, known_back = _odometry(TrackConfig())
    assert verdicts == ("ok", "ok", "refused", "refused", "new", "refused", "new", "ok")
    assert tracks == 3  # the first pose, the confirmed jump, the gap
    assert kept == 31 and known_back  # every sample since the gap (capacity 4096), 1.5 s back within span 2 s
    assert _odometry(TrackConfig(capacity=5))[2] == 5 and not _odometry(TrackConfig(span_s=1.0))[3]


# -- GateConfig ---------------------------------------------------------------------------------------------
def _gate(cfg: GateConfig) -> tuple:
    gate = InputGate(cfg, [], lambda: None)
    gate.begin_cycle(0)
    gate.on_odom(0, np.zeros(3), "odom")
    before_start = gate.pose_at(-int(0.05 * NS)) is None  # 50 ms before the first pose: within a period?
    gate.begin_cycle(int(1.2 * NS))
    gate.on_odom(int(0.8 * NS), np.array([0.1, 0.0, 0.0]), "odom")  # 0.8 s later: a gap beyond gap_s?
    fresh = gate.freshness(int(1.2 * NS), int(1.0 * NS)).status  # odometry 0.4 s old
    return gate.odom.track, fresh, before_start


GATE_BASE = GateConfig(TrackConfig(), 0.3, 0.02)
GATE: dict[str, Reach] = {
    "track": Reach(TrackConfig(gap_s=1.0), _gate),
    "stale_timeout": Reach(0.5, _gate),
    "period": Reach(0.1, _gate),
}


# -- the command stage's settings (its constructor) -------------------------------------------------------
def _stage(**kwargs) -> tuple:
    from uge_mpc_ros.costmap import Costmap

    values = {"vehicle": VehicleConfig(), "period": 0.1, "model_dt": 0.05, "safety_time": 0.0, "reverse_speed": 0.0}
    values.update(kwargs)
    stage = CommandStage(**values)
    occupied = np.zeros((40, 60), dtype=bool)
    occupied[:, 37:] = True  # a wall 1.7 m ahead of the origin (cells from x = -2)
    costmap = Costmap(occupied, 0.1, (-2.0, -2.0), CircleFootprint.covering(values["vehicle"]), outside_cost=0.0)
    stage.reset(np.array([2.0, 0.0]))
    path = len(stage.stopping_path(np.zeros(3), np.array([2.0, 0.0])))
    ahead = stage.shape(np.array([3.0, 0.0]), np.zeros(3), costmap)
    stage.reset(np.zeros(2))
    back = stage.shape(np.array([-0.5, 0.0]), np.zeros(3), costmap, recovering=True)
    return tuple(ahead.command.tolist()), ahead.emergency, tuple(back.command.tolist()), path


STAGE: dict[str, Reach] = {
    "vehicle": Reach(VehicleConfig(max_decel=2.0), lambda v: _stage(vehicle=v, safety_time=0.5)),
    "period": Reach(0.05, lambda p: _stage(period=p)),
    "model_dt": Reach(0.1, lambda d: _stage(model_dt=d, safety_time=0.5, period=0.2)),
    "safety_time": Reach(0.5, lambda s: _stage(safety_time=s)),
    "reverse_speed": Reach(0.5, lambda r: _stage(reverse_speed=r)),
}


def test_the_command_stage_script_by_hand() -> None:
    # 2 m/s toward a wall 1.7 m ahead (the front 0.65 m ahead of the axle), asked 3 m/s: +3 m/s^2 x 0.1 s;
    # no monitor, nothing stops it (its stopping path of 2 m/s: 1 state of reaction + 2 / (4 x 0.025))
    assert _close(_stage(), ((2.3, 0.0), False, (0.0, 0.0), 21))
    assert _close(_stage(period=0.05)[0], (2.15, 0.0))
    # held 0.5 s (1.15 m) then braked at 4 m/s^2 (0.66 m): the front would pass 1.7 m: emergency braking
    # at 8 m/s^2 over the 0.1 s period; 0.5 s / 0.025 s + 2 / (4 x 0.025) = 40 states checked for 2 m/s
    assert _close(_stage(safety_time=0.5), ((1.2, 0.0), True, (0.0, 0.0), 40))
    assert _close(_stage(reverse_speed=0.5)[2], (-0.3, 0.0))  # a recovery's reverse, at max_accel x period
    assert _stage(safety_time=0.5, model_dt=0.1, period=0.2)[3] == 20  # half the resolution: half the states


# -- NavigatorConfig: each field through a navigator on scripted inputs -----------------------------------
def _navigator(cfg: NavigatorConfig):
    from dataclasses import replace as _replace

    from navigator_fixtures import SMALL

    from uge_mpc_ros.navigator import Navigator

    return Navigator(_replace(SMALL, navigator=cfg))


def _nav_timing(cfg: NavigatorConfig) -> tuple:
    nav = _navigator(cfg)
    return nav.stage.period, nav.controller.config.hold_steps, nav.gate.config.period, nav.stage.safety_time


def _nav_stale(cfg: NavigatorConfig) -> str:
    """Odometry and a scan at 0, then a cycle 0.7 s later with nothing new."""
    from navigator_fixtures import MS, scan

    nav = _navigator(cfg)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, scan())
    nav.cycle(10 * MS)
    return nav.cycle(700 * MS).status


def _nav_predicted(cfg: NavigatorConfig) -> tuple:
    """The pose planned from 90 ms after odometry that says the truck stands at the origin, while
    the last published command moves it."""
    from navigator_fixtures import MS, scan

    nav = _navigator(cfg)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, scan())
    nav.cycle(10 * MS)
    nav.on_odom(100 * MS, np.zeros(3), "odom")
    nav.on_scan(100 * MS, scan())
    cycle = nav.cycle(190 * MS)
    return tuple(np.round(cycle.pose, 9).tolist())


def _nav_mapped(cfg: NavigatorConfig) -> tuple:
    """The cells a wall 3 m from the LiDAR marks, from 2 deg right to 20 deg left of its axis (not
    symmetric: a mirrored LiDAR sees it elsewhere); no TF: the mount fallback of the config."""
    from navigator_fixtures import MS, scan

    nav = _navigator(cfg)
    nav.set_goal(np.array([5.0, 0.0]))
    nav.on_odom(0, np.zeros(3), "odom")
    ranges = np.full(360, np.inf)
    ranges[178:201] = 3.0  # beam 180 looks along the LiDAR's axis
    for k in range(3):
        nav.on_scan(k * 10 * MS, scan(ranges))
        nav.cycle((k + 1) * 10 * MS)
    rows, cols = np.nonzero(nav.map.occupied)
    return tuple(sorted(zip((cols + nav.map.origin_cell[0]).tolist(), (rows + nav.map.origin_cell[1]).tolist())))


def _nav_goal_kept(cfg: NavigatorConfig) -> tuple:
    """A goal re-sent 0.1 m and 0.1 rad away: the same goal (kept) or a new one?"""
    nav = _navigator(cfg)
    nav.set_goal(np.array([5.0, 0.0]), yaw=0.0)
    nav.set_goal(np.array([5.1, 0.0]), yaw=0.0)
    moved = tuple(nav.goal_state.goal.tolist())
    nav.set_goal(np.array([5.1, 0.0]), yaw=0.1)
    return moved, nav.goal_state.yaw


def _nav_history(cfg: NavigatorConfig) -> bool:
    """Is the pose of 1.5 s before the newest odometry still known (for a scan stamped then)?"""
    from navigator_fixtures import MS

    nav = _navigator(cfg)
    for k in range(21):
        nav.on_odom(k * 100 * MS, np.array([0.1 * k, 0.0, 0.0]), "odom")
    return nav.gate.pose_at(500 * MS) is not None


def _nav_plan_within_cap(cfg: NavigatorConfig) -> bool:
    """A cycle 1 m short of the goal, the truck at 3 m/s: is every speed of the plan within the goal
    approach's cap sqrt(2 max_decel d) = 2.83 m/s (d = 1 m, max_decel 4 m/s^2)?"""
    from navigator_fixtures import MS, scan

    nav = _navigator(cfg)
    nav.set_goal(np.array([1.0, 0.0]))
    nav.stage.previous = np.array([3.0, 0.0])  # the command in effect: the plan starts from it
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, scan())
    c = nav.cycle(0)
    cap = math.sqrt(2.0 * nav.settings.vehicle.max_decel * 1.0)
    return bool(np.all(np.abs(c.plan.controls[:, 0]) <= cap + 1e-12))


def _nav_recovery(cfg: NavigatorConfig) -> RecoveryConfig:
    return cfg.recovery  # the Navigator hands this to Recovery at every no-solution cycle (navigator.py)


def _nav_progress(cfg: NavigatorConfig) -> ProgressConfig:
    return _navigator(cfg).progress.config


NAVIGATOR: dict[str, Reach | CannotAlone] = {
    "control_rate": Reach(20.0, _nav_timing, lambda c: (1 / c.control_rate, round(1 / c.control_rate / 0.05),
                                                        1 / c.control_rate, 0.0)),
    "stale_timeout": Reach(1.0, _nav_stale, lambda c: "stale_odom" if c.stale_timeout < 0.69 else "driving"),
    "latency_compensation": Reach(False, _nav_predicted),
    "lidar_offset": Reach(0.75, _nav_mapped),
    "lidar_y": Reach(0.5, _nav_mapped),
    "lidar_yaw": Reach(0.3, _nav_mapped),
    "lidar_upside_down": Reach(True, _nav_mapped),
    "safety_time": Reach(0.5, _nav_timing),
    "goal_approach": CannotAlone("the cap binds only at speed near the goal (many cycles)",
                                 "test_pinned_mutants.py::test_the_goal_approach_caps_the_speed_to_stop_at_max_decel_on_the_goal"),
    "goal_approach_in_plan": Reach(True, _nav_plan_within_cap, lambda c: c.goal_approach_in_plan),
    "goal_tolerance": Reach(0.2, _nav_goal_kept, lambda c: ((5.0 if c.goal_tolerance > 0.1 else 5.1, 0.0),
                                                            0.0 if c.goal_yaw_tolerance > 0.1 else 0.1)),
    "goal_yaw_tolerance": Reach(0.2, _nav_goal_kept, lambda c: ((5.0 if c.goal_tolerance > 0.1 else 5.1, 0.0),
                                                                0.0 if c.goal_yaw_tolerance > 0.1 else 0.1)),
    "odom_history": Reach(1.0, _nav_history, lambda c: c.odom_history >= 1.5),
    "recovery_after": Reach(2.0, _nav_recovery),
    "recovery_time": Reach(0.5, _nav_recovery),
    "recovery_speed": Reach(0.6, _nav_recovery),
    "recovery_attempts": Reach(4, _nav_recovery),
    "recovery_reverse": Reach(True, _nav_recovery),
    "recovery_on_hold": Reach(False, _nav_recovery),
    "recovery_steer": Reach(True, _nav_recovery),
    "progress": Reach(ProgressConfig(time_allowance=3.0), _nav_progress),
}


# -- the tables are complete ------------------------------------------------------------------------------
TABLES = {VehicleConfig: VEHICLE, PlantConfig: PLANT, LocalMapConfig: LOCAL_MAP, InflationConfig: INFLATION,
          ProgressConfig: PROGRESS, RecoveryConfig: RECOVERY, TrackConfig: TRACK, GateConfig: GATE,
          NavigatorConfig: NAVIGATOR}
BASES = {LocalMapConfig: SMALL_MAP, InflationConfig: None, GateConfig: GATE_BASE}


def _base(cls: type):
    return BASES.get(cls, None) or cls()


def _cases():
    for cls, table in TABLES.items():
        for name, entry in table.items():
            if isinstance(entry, Reach):
                yield pytest.param(cls, name, entry, id=f"{cls.__name__}.{name}={entry.value!r}")


def _with(cls: type, base, name: str, value):
    if cls is InflationConfig:  # through the local map that holds it
        return replace(SMALL_MAP, inflation=replace(SMALL_MAP.inflation, **{name: value}))
    return replace(base, **{name: value})


@pytest.mark.parametrize("cls, name, entry", list(_cases()))
def test_every_config_field_changes_what_its_module_does(cls: type, name: str, entry: Reach) -> None:
    base = SMALL_MAP if cls is InflationConfig else _base(cls)
    if entry.context:
        base = replace(base, **entry.context)
    changed = _with(cls, base, name, entry.value)
    before, after = entry.probe(base), entry.probe(changed)
    assert not _same(before, after), f"{cls.__name__}.{name}={entry.value!r} changed nothing: {before}"
    if entry.hand is not None:
        for config, got in ((base, before), (changed, after)):
            want = entry.hand(config)
            assert _close(got, want), (got, want)


def test_every_inflation_field_reaches_the_costmap() -> None:
    assert set(INFLATION) == {f.name for f in fields(InflationConfig)}  # each runs in the test above


@pytest.mark.parametrize("name, entry", list(STAGE.items()))
def test_every_command_stage_setting_changes_what_it_publishes(name: str, entry: Reach) -> None:
    # the same context as the entry's probe, at the default value
    before = {"vehicle": lambda: _stage(safety_time=0.5), "model_dt": lambda: _stage(safety_time=0.5, period=0.2)
              }.get(name, _stage)()
    assert not _same(before, entry.probe(entry.value)), name


def test_every_field_has_an_entry() -> None:
    missing = [f"{cls.__name__}.{f.name}" for cls, table in TABLES.items() for f in fields(cls) if f.name not in table]
    stale = [f"{cls.__name__}.{n}" for cls, table in TABLES.items() for n in table
             if n not in {f.name for f in fields(cls)}]
    stage = set(inspect.signature(CommandStage.__init__).parameters) - {"self"}
    assert not missing, f"config fields without a reach test: {missing}"
    assert not stale, f"entries for fields that no longer exist: {stale}"
    assert set(STAGE) == stage, f"command stage settings without a reach test: {stage ^ set(STAGE)}"
    for table in TABLES.values():
        for entry in table.values():
            if isinstance(entry, CannotAlone):
                assert entry.reason and _test_exists(entry.test), entry


def _test_exists(name: str) -> bool:
    """``name`` is a test of this file, or ``file.py::test`` of another test file."""
    if "::" not in name:
        return name in globals()
    from pathlib import Path

    file, _, test = name.partition("::")
    return f"def {test}(" in (Path(__file__).parent / file).read_text()


# -- NavigatorConfig: what it hands on (its fields reach the units through these) -------------------------
def test_the_navigator_config_hands_each_recovery_field_to_the_recovery() -> None:
    nav = NavigatorConfig(recovery_after=2.5, recovery_time=0.7, recovery_speed=0.45, recovery_attempts=5,
                          recovery_reverse=True, recovery_on_hold=False)
    assert nav.recovery == RecoveryConfig(after_s=2.5, reverse_s=0.7, speed=0.45, attempts=5, reverse=True,
                                          on_hold=False)


def test_the_navigator_config_hands_the_lidar_fields_to_the_mount() -> None:
    nav = NavigatorConfig(lidar_offset=0.4, lidar_y=-0.1, lidar_yaw=0.2, lidar_upside_down=True)
    assert nav.lidar_mount == PlanarMount(0.4, -0.1, 0.2, True)
    assert NavigatorConfig(control_rate=25.0).period == pytest.approx(0.04)

