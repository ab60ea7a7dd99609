"""The per-term breakdown is asked for by the plan, explicitly, never by a sample batch.

``Controller._plan`` calls ``evaluate(..., breakdown=True)``; every sample batch is costed with
the default ``breakdown=False``, whatever its size (the earlier rule, "a batch of one row gets a
breakdown", also gave one to a batch of one sampled sequence). Keeping the parts must not
change a single bit of the plans: checked against controllers whose evaluate never keeps them.
"""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros import cost as cost_module
from uge_mpc_ros.controllers import Controller, MppiConfig, make_controller, methods
from uge_mpc_ros.cost import CostConfig, trajectory_cost
from uge_mpc_ros.costmap import CircleFootprint, Costmap, InflationConfig

GOAL = np.array([4.0, 0.0])
COST = CostConfig(lambda_u=5.0)  # every term on


def wall_costmap() -> Costmap:
    """A wall 0.3 m left of the straight line to the goal: in its inflation, so obstacle > 0."""
    occupied = np.zeros((60, 60), bool)
    occupied[33:36, 10:40] = True
    return Costmap(occupied, 0.1, (-1.0, -3.0), CircleFootprint((0.0,), 0.2), InflationConfig(), outside_cost=0.0)


def controller(method: str, **settings) -> Controller:
    return make_controller(method, cost=COST, **{"horizon": 20, "sample_budget": 256, "seed": 3, **settings})


@pytest.fixture
def term_calls(monkeypatch) -> list[tuple[int, bool]]:
    """(batch size, breakdown) of every evaluation of the cost terms."""
    calls: list[tuple[int, bool]] = []
    real = cost_module.evaluate_terms

    def spy(inputs, terms, goal_radius, breakdown=False):
        calls.append((inputs.states.shape[0], breakdown))
        return real(inputs, terms, goal_radius, breakdown)

    monkeypatch.setattr(cost_module, "evaluate_terms", spy)
    return calls


@pytest.mark.parametrize("method", methods())
def test_the_plan_has_its_terms_and_they_add_up_to_its_cost(method: str) -> None:
    c, cm = controller(method), wall_costmap()
    for _ in range(3):
        plan = c.step(np.zeros(3), cm, GOAL)
        assert set(plan.cost_terms) == {"obstacle", "goal", "smoothness", "braking", "monitor", "time", "approach"}
        assert sum(plan.cost_terms.values()) == pytest.approx(plan.cost, rel=1e-12)
        assert plan.cost_terms["obstacle"] > 0 and plan.cost_terms["goal"] > 0


@pytest.mark.parametrize("method", methods())
def test_only_the_plan_is_costed_with_its_breakdown(method: str, term_calls) -> None:
    c, cm = controller(method), wall_costmap()
    for _ in range(2):
        del term_calls[:]
        c.step(np.zeros(3), cm, GOAL)
        assert term_calls[-1] == (1, True)  # the plan, last
        assert all(not keep for _, keep in term_calls[:-1]), term_calls


def test_a_batch_of_one_sampled_sequence_gets_no_breakdown(term_calls) -> None:
    """MPPI with one sample (the nominal) per cycle: its sample batch has one row, like the plan."""
    c = make_controller("mppi", cost=COST, horizon=20, sample_budget=2, num_samples=1, seed=3)
    c.step(np.zeros(3), wall_costmap(), GOAL)
    assert term_calls == [(1, False), (1, True)]  # the sample, then the plan
    states = c.rollout(np.zeros(3), c.nominal[None])
    assert c.evaluate(states, c.nominal[None], wall_costmap(), GOAL).parts is None
    assert c.evaluate(states, c.nominal[None], wall_costmap(), GOAL, breakdown=True).parts is not None


class _TotalsOnly:
    """Mixin: evaluate never keeps the parts (the total-cost path for every batch, the plan's too)."""

    def evaluate(self, states, controls, costmap, goal, *, breakdown=False):
        return super().evaluate(states, controls, costmap, goal, breakdown=False)


@pytest.mark.parametrize("method", methods())
def test_plans_are_bit_identical_to_the_total_cost_path(method: str) -> None:
    """Same seed, same world: the controller that keeps the plan's parts plans exactly what one
    that never keeps them plans, over steps that move through the wall's inflation; and the
    plan's cost is the total-cost path's cost of its own rollout, to the bit."""
    base = type(controller(method))
    totals_only = type(f"TotalsOnly{base.__name__}", (_TotalsOnly, base), {})
    a, cm = controller(method), wall_costmap()
    b = totals_only(a.config, a.vehicle, COST)
    state = np.zeros(3)
    for _ in range(4):
        in_effect = a.command_in_effect.copy()  # what the plan's smoothness term starts from
        pa, pb = a.step(state, cm, GOAL), b.step(state, cm, GOAL)
        assert pb.cost_terms == {} and pa.cost_terms
        np.testing.assert_array_equal(pa.controls, pb.controls)
        np.testing.assert_array_equal(pa.states, pb.states)
        assert pa.cost == pb.cost and pa.collided == pb.collided and pa.rollouts == pb.rollouts
        alone = trajectory_cost(pa.states[None], pa.controls[None], cm, GOAL, COST, a.noise_std, in_effect)
        assert float(alone.total[0]) == pa.cost
        state = pa.states[2]  # two model steps: one control period


def test_an_override_without_breakdown_is_refused_at_class_creation() -> None:
    with pytest.raises(TypeError, match="evaluate must accept breakdown="):
        class Old(Controller):  # noqa: F841 - the class statement is the test
            name = "old"
            config_type = MppiConfig

            def _iterate(self, state, costmap, goal):
                return {}

            def evaluate(self, states, controls, costmap, goal):
                return super().evaluate(states, controls, costmap, goal)
