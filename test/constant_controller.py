"""A controller that always plans the same command at no cost, for tests of what the navigator
and the command stage do with a plan (the monitor, the recovery), not of how it was found."""

from __future__ import annotations

import numpy as np

from uge_mpc_ros.controllers import Controller, MppiConfig
from uge_mpc_ros.cost import CostResult


class ConstantCommand(Controller):
    name = "constant"
    config_type = MppiConfig
    command = (0.0, 0.0)

    def _iterate(self, state, costmap, goal):
        self.nominal = np.tile(self.command, (self.config.horizon, 1))
        return {}

    def evaluate(self, states, controls, costmap, goal, *, breakdown=False):
        none = np.zeros(states.shape[0], dtype=bool)
        return CostResult(np.zeros(states.shape[0]), none, none, np.full(states.shape[0], states.shape[1] - 1),
                          np.zeros(states.shape[0]))
