"""Inputs shared by the ROS-free navigator tests: a small UGE setting and 360-beam scans from
-pi (beam 180 straight ahead), with a wall straight ahead (+-10 deg) when asked."""

from __future__ import annotations

import math

import numpy as np

from uge_mpc_ros.controllers import make_config
from uge_mpc_ros.navigator import NavigatorSettings, Scan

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
