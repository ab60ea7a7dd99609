"""Session 15 review, ROS-free: what the vehicle team could set or write that the controller took
and should not have.

1. ``vehicle.max_decel`` (and its siblings) accepted 0.001 m/s^2. The collision monitor's stopping
   path (``command_stage.StoppingRule``) has ``v / (max_decel x dt)`` states per command and the
   planner's monitor term rolls them out for its samples: with the vehicle file a cycle took
   0.3-0.5 s in-process (period 0.1 s; 2.4 s was seen in the review). Each limit now has a
   physical lower bound (``dynamics.VehicleConfig``, the reasons beside the fields); at the
   bound the cycle is as short as at the default (median 37 vs 36 ms, measured, not asserted).
5. A params file's node key (``/*`` one token, ``/**`` any number): the reported defect, a ``*``
   matched across '/', is not real (``test/ros/test_ros_review_s15.py`` compares ``matches``
   with rclpy itself on 16 keys). What differed: rcl refuses a file with a ``*`` inside a name
   (``/uge_*``: no wildcard; the node cannot start), where ``load_node_params`` took it as one,
   so ``bench mpc --params`` ran a file the node refuses. Now it refuses it too.
"""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros.command_stage import StoppingRule
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.params_file import key_problem, load_node_params, matches
from uge_mpc_ros.ros.params import SPEC_BY_NAME, check_value

# the lower bound of each limit (dynamics.py says why)
BOUNDS = {"vehicle.max_decel": 0.5, "vehicle.emergency_decel": 0.5, "vehicle.max_accel": 0.1,
          "vehicle.max_steer_rate": 0.1}


@pytest.mark.parametrize("name", sorted(BOUNDS))
def test_a_vehicle_limit_below_its_physical_bound_is_refused(name):
    spec = SPEC_BY_NAME[name]
    for value in (0.001, 0.99 * BOUNDS[name]):
        with pytest.raises(ValueError, match=rf"{name}=.* is outside \[{BOUNDS[name]}, 100.0\]"):
            check_value(spec, value)
    assert check_value(spec, BOUNDS[name]) == BOUNDS[name]
    assert spec.low == BOUNDS[name]


def test_at_the_bound_the_monitors_stopping_path_stays_short():
    """What the bound buys: the stopping path from v_max at the lowest max_decel, on the command
    stage's step (half the default model_dt), is a few hundred states (at 0.001 m/s^2: 160,000)."""
    low = BOUNDS["vehicle.max_decel"]
    vehicle = VehicleConfig(max_decel=low, emergency_decel=low)
    dt = 0.5 * 0.05
    path = StoppingRule(vehicle, 0.3, low, dt).paths(np.zeros(3), np.array([[vehicle.v_max, 0.0]]))
    assert path.shape[1] == 12 + 320  # reaction (0.3 s) + braking from 4 m/s
    # the stop itself: v^2 / (2 max_decel) = 16 m after 1.2 m of reaction
    assert path[0, -1, 0] == pytest.approx(1.2 + 16.0, abs=0.11)



# -- 5. wildcards in a params file's node keys -------------------------------------------------------
@pytest.mark.parametrize("key, fqn, applies", [  # as rclpy applies them (test_ros_review_s15.py)
    ("/*", "/uge_mpc_node", True),
    ("/*", "/truck/uge_mpc_node", False),  # one token, never across '/'
    ("/truck/*", "/truck/uge_mpc_node", True),
    ("/truck/*", "/truck/a/uge_mpc_node", False),
    ("/*/*", "/truck/uge_mpc_node", True),
    ("/**", "/a/b/uge_mpc_node", True),
    ("/**/uge_mpc_node", "/uge_mpc_node", True),
    ("/truck/**", "/truck/a/uge_mpc_node", True),
    ("uge_mpc_node", "/uge_mpc_node", True),
])
def test_a_node_key_matches_as_rcl_matches_it(key, fqn, applies):
    assert key_problem(key) is None and matches(key, fqn) is applies


@pytest.mark.parametrize("key", ["uge_*", "/t*/uge_mpc_node", "/truck-1/*", "/uge_mpc_nod**"])
def test_a_file_with_a_key_rcl_refuses_is_refused(tmp_path, key):
    """rcl refuses such a file at start-up (the node: ``cannot start: ... node name must not contain
    characters other than alphanumerics or '_'``); the benchmarks took ``uge_*`` as a wildcard."""
    path = tmp_path / "truck.yaml"
    path.write_text(f'"{key}":\n  ros__parameters:\n    safety_time: 0.3\n')
    with pytest.raises(ValueError, match=r"truck.yaml: node name key .* no wildcard"):
        load_node_params(path)
