"""Inputs shared by the ROS-free navigator tests: a small UGE setting and 360-beam scans from
-pi (beam 180 straight ahead), with a wall straight ahead (+-10 deg) when asked."""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.navigator import DRIVING, Navigator, NavigatorSettings, Scan

MS = 1_000_000
INC = 2 * math.pi / 360
SMALL = NavigatorSettings(controller=make_config("uge", horizon=30, sample_budget=256, mppi_samples=60))


def scan(ranges=None, **changes) -> Scan:
    fields = dict(ranges=np.full(360, np.inf) if ranges is None else np.asarray(ranges, float),
                  angle_min=-math.pi, angle_increment=INC, range_min=0.15, range_max=10.0,
                  angle_max=-math.pi + 359 * INC)
    fields.update(changes)
    return Scan(**fields)


def wall(distance: float = 3.0) -> np.ndarray:
    r = np.full(360, np.inf)
    r[170:191] = distance
    return r


def driving(settings: NavigatorSettings = SMALL, goal=(5.0, 0.0)) -> Navigator:
    """A navigator with a goal, odometry and one scan, past its first driving cycle."""
    nav = Navigator(settings)
    nav.set_goal(np.array(goal))
    nav.on_odom(0, np.zeros(3), "odom")
    nav.on_scan(0, scan())
    assert nav.cycle(10 * MS).status == DRIVING
    return nav
