"""Regression tests for the fourteenth blind mutation round (tools/mutants_blind14.py,
docs/results/mutation_blind14.json): the numerical core and the navigator path.

The list was committed (5a4be51) by a helper who read nothing under test/; the round ran on a
copy of that commit, and this file was written in the main tree while it ran (so that it judged
no mutant of the run). It pins the mutants that survived the suite as it was. Each test asserts
a value worked out by hand or a property a docstring states, and fails on the named mutant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uge_mpc_ros.input_gate import GateConfig, InputGate, Scan
from uge_mpc_ros.odometry import TrackConfig

MS = 1_000_000


class TestGateStraightExtrapolation:
    """b14_gate_arc_straight_axes_swapped: beams measured after the newest odometry are fused from
    the pose moved on at the newest velocity (``InputGate._beam_pose``); on a straight line
    (no turn) that motion is along the heading. Odometry at 2 m/s along heading ``th`` every 10 ms
    up to 50 ms; a 100-beam sweep of 1 ms a beam stamped at 50 ms lies wholly after it, so segment
    s sits at 2 (0.001 i_mid(s)) m along the heading from the newest pose."""

    @pytest.mark.parametrize("heading", [0.0, math.pi / 2, -0.3])
    def test_beams_after_the_newest_odometry_move_on_along_the_heading(self, heading):
        gate = InputGate(GateConfig(TrackConfig(), 0.5, 0.1), [], lambda: None)
        v, c, s = 2.0, math.cos(heading), math.sin(heading)
        for k in range(6):
            d = v * k * 0.01
            gate.on_odom(k * 10 * MS, np.array([d * c, d * s, heading]))
        n, ti = 100, 0.001
        gate.on_scan(50 * MS, Scan(np.full(n, 3.0), -math.pi, 2 * math.pi / n, 0.1, 10.0, time_increment=ti))
        [(_, _, poses)] = list(gate.take_scans(200 * MS))
        assert poses.ndim == 2 and len(poses) > 1
        mids = np.array([idx[len(idx) // 2] for idx in np.array_split(np.arange(n), len(poses))])
        along = 0.1 + v * mids * ti  # the newest pose is 0.1 m along; the beams go on from it
        np.testing.assert_allclose(poses[:, 0], along * c, atol=1e-9)
        np.testing.assert_allclose(poses[:, 1], along * s, atol=1e-9)
        np.testing.assert_allclose(poses[:, 2], heading, atol=1e-12)


class TestTuneParamsModelDt:
    """b14_tune_params_dt_key (equivalent on the round's code, and so a finding): ``params_tree``
    mapped a setting ``dt`` to the node's ``model_dt``, but no setting ever holds ``dt`` (a trial
    sets its own step; ``--set dt`` is refused), so the tuned file did not say which step it was
    tuned at and followed the node's default if that changed. It now writes the trials' step."""

    def test_the_tuned_file_states_the_model_step_of_the_trials(self, tmp_path):
        from uge_mpc_ros.bench import tune
        from uge_mpc_ros.commands.tune import flatten, validate_params
        from uge_mpc_ros.ros.params import settings_from_values
        from uge_mpc_ros.sim.closed_loop import SimConfig

        world = str(tmp_path / "w.yaml")
        cfg = tune.TuneConfig(methods=("mppi",), train_worlds=(world,), test_worlds=(world,), trials=1,
                              budget=64, time_limit=3.0, seed=0)
        tree = tune.params_tree("mppi", cfg, {})
        top = tree["/**"]["ros__parameters"]
        assert top["model_dt"] == SimConfig().model_dt and "dt" not in top
        validate_params(tree)
        assert settings_from_values(flatten(top)).controller.dt == SimConfig().model_dt
