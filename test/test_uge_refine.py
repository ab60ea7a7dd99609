"""UGE-MPC's ``refine="best_and_nominal"`` option (docs/algorithms-notes.md, "Loops"): when an
explored particle is the cheapest, the MPPI samples are split between it and the warm start, and
the update whose best sample is cheaper wins. Checked on hand-built particles in the open world."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uge_mpc_ros.controllers import UgeConfig, UgeMpc
from uge_mpc_ros.cost import CostConfig

START = np.zeros(3)
AHEAD = np.array([6.0, 0.0])
BEHIND = np.array([-6.0, 0.0])


def controller(vehicle, seed: int = 3, **settings) -> UgeMpc:
    return UgeMpc(UgeConfig(seed=seed, **settings), vehicle, CostConfig())


def constant(ctrl: UgeMpc, speed: float, steer: float) -> np.ndarray:
    return ctrl.feasible(np.tile([speed, steer], (ctrl.config.horizon, 1)))


def costs_of(ctrl: UgeMpc, particles: np.ndarray, costmap, goal) -> np.ndarray:
    return ctrl.evaluate(ctrl.rollout(START, particles), particles, costmap, goal).total


def test_a_broken_warm_start_is_repaired_locally_not_replaced(vehicle, open_costmap) -> None:
    """The warm start drives straight at the goal ahead, but is scored as broken this cycle (its
    cost forced up, as a newly mapped obstacle would); the explored particle turns away at full
    lock. Alg. 2 refines around the turn; the option repairs the warm start: its local samples
    are far cheaper than anything near the turn."""
    ctrl = controller(vehicle)
    particles = np.stack([constant(ctrl, 2.0, 0.0), constant(ctrl, 2.0, vehicle.max_steer)])
    costs = costs_of(ctrl, particles, open_costmap, AHEAD)
    assert costs[0] < costs[1]  # the turn really is worse
    broken = np.array([1e9, costs[1]])
    out, refined = ctrl._refine_both(START, particles, broken, 1, open_costmap, AHEAD)
    assert refined == 0
    assert abs(out["mean"][:20, 1]).max() < 0.5 * vehicle.max_steer  # near the straight warm start
    assert np.min(out["costs"]) < costs[1]


def test_an_explored_particle_that_is_better_wins(vehicle, open_costmap) -> None:
    """Goal behind: the warm start drives away from it, the explored particle turns round. The
    turn's update wins and is the new mean."""
    ctrl = controller(vehicle)
    particles = np.stack([constant(ctrl, 2.0, 0.0), constant(ctrl, 2.0, vehicle.max_steer)])
    costs = costs_of(ctrl, particles, open_costmap, BEHIND)
    assert costs[1] < costs[0]
    out, refined = ctrl._refine_both(START, particles, costs, 1, open_costmap, BEHIND)
    assert refined == 1
    assert out["mean"][:20, 1].mean() > 0.5 * vehicle.max_steer  # still turning left


def test_same_budget_and_same_plan_when_the_warm_start_is_cheapest(vehicle, open_costmap) -> None:
    """Goal ahead, warm start straight at it: particle 0 stays the cheapest, so the option changes
    nothing (same seed, bit-identical plan). Goal behind: it splits, at the same rollout count."""
    plans = {}
    for refine in ("best", "best_and_nominal"):
        ctrl = controller(vehicle, refine=refine)
        ctrl.reset(constant(ctrl, 2.0, 0.0))
        plans[refine] = ctrl.optimise(START, open_costmap, AHEAD)
    assert plans["best"].info["best_particle"] == 0
    np.testing.assert_array_equal(plans["best"].controls, plans["best_and_nominal"].controls)
    counts = {}
    for refine in ("best", "best_and_nominal"):
        ctrl = controller(vehicle, refine=refine)
        ctrl.reset(constant(ctrl, 2.0, 0.0))
        plan = ctrl.optimise(START, open_costmap, BEHIND)
        assert plan.info["best_particle"] != 0  # an explored particle turns towards the goal
        counts[refine] = plan.rollouts
    assert counts["best"] == counts["best_and_nominal"] == UgeConfig().rollouts_per_step()[0]


@pytest.mark.parametrize("settings, reason", [
    ({"refine": "nominal"}, "refine='nominal' must be one of best, best_and_nominal"),
    ({"refine": "best_and_nominal", "mppi_samples": 1}, "need mppi_samples >= 2"),
])
def test_invalid_refine_settings_are_refused_with_the_reason(vehicle, settings, reason) -> None:
    with pytest.raises(ValueError, match=reason):
        UgeConfig(**settings).rollouts_per_step()


def test_the_vehicle_file_turns_it_on_and_a_bad_value_is_refused_as_a_parameter() -> None:
    import yaml

    from uge_mpc_ros.ros.params import settings_from_values

    tree = yaml.safe_load((Path(__file__).parents[1] / "config" / "uge_mpc.yaml").read_text())["/**"]["ros__parameters"]
    assert tree["uge"]["refine"] == "best_and_nominal"
    assert settings_from_values({"method": "uge", "uge.refine": "best_and_nominal"}).controller.refine == "best_and_nominal"
    with pytest.raises(ValueError, match="refine='sideways' must be one of best, best_and_nominal"):
        settings_from_values({"method": "uge", "uge.refine": "sideways"})
