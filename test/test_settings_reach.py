"""Every controller setting reaches the plan (issue 15, session 10).

Generated from the code's own metadata: for every method of the registry and every field of its
config dataclass (``dataclasses.fields``), and every field of ``CostConfig``, the field is moved
from its value in a small fixed scenario to each value of :data:`CHANGES` (for a field with
choices: every other choice) and the output the field should change must change. A meta-test
fails when a field has no entry, so a setting added later without a test fails the suite.

The scenario (:func:`scene`) is small and seeded: a 10 x 8 m map with one round obstacle ahead,
the goal behind the truck on the left (the exploring settings then matter: UGE's explored
particle is the cheapest) and a moving warm start. Directions are checked where they can be
stated (a larger ``lambda_u`` gives a smoother plan, a larger noise std a wider spread, more
iterations or samples book exactly that many more rollouts)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from functools import lru_cache

import numpy as np
import pytest

from uge_mpc_ros.command_stage import CommandStage
from uge_mpc_ros.controllers import REGISTRY, Controller, Plan, make_controller
from uge_mpc_ros.cost import CostConfig
from uge_mpc_ros.costmap import Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.param_meta import Param, meta_of

VEHICLE = VehicleConfig()
SOFT = 300.0  # a temperature at which the softmax is no arg-min here (costs are O(1e3) apart)
START = np.zeros(3)
# scene: (obstacle circles [x, y, r], goal). "behind": the goal behind on the left, an obstacle
# ahead on the left; "near": a goal the samples reach; "blocked": an obstacle right in front;
# "ahead": a goal 2 m straight on, nothing in the way (with a fast start the samples pass it at speed).
SCENES = {"behind": ((1.5, 0.6, 0.4), (-2.0, 1.0)), "near": ((1.5, 0.6, 0.4), (0.8, -0.3)),
          "blocked": ((1.5, 0.0, 0.3), (-2.0, 1.0)),
          "ahead": ((5.0, 3.0, 0.3), (2.0, 0.0))}

# Small horizons and budgets (fast); the counts that fill the budget are left at 0 so that the
# budget itself reaches the rollouts.
BASE: dict[str, dict] = {
    "mppi": dict(horizon=20, sample_budget=64, seed=5),
    "log_mppi": dict(horizon=20, sample_budget=64, seed=5),
    "mog_mppi": dict(horizon=20, sample_budget=65, num_components=4, seed=5),
    "svmpc": dict(horizon=20, sample_budget=69, num_particles=4, seed=5),
    "uge": dict(horizon=20, sample_budget=96, num_particles=4, iterations=3, mppi_samples=24, seed=5),
}


@lru_cache(maxsize=None)
def _costmap(name: str) -> Costmap:
    return Costmap.from_shapes((-4.0, -4.0, 6.0, 4.0), np.array([SCENES[name][0]]), [], VEHICLE, resolution=0.1)


def scene(method: str, settings: dict, cost: CostConfig = CostConfig(), goal: str = "behind", steps: int = 1,
          monitor_time: float = 0.0, speed: float = 1.0) -> tuple[Controller, Plan]:
    """The controller of ``method`` with BASE + ``settings`` after ``steps`` MPC steps (1: one
    ``optimise``) from a warm start of 1 m/s straight on, at the origin of the scenario; with
    ``monitor_time`` > 0 it holds a collision monitor's stopping rule of that reaction time (as
    the navigator hands it over)."""
    values = {**BASE[method], **settings}
    controller = make_controller(method, VEHICLE, cost, **values)
    if monitor_time > 0:
        controller.stopping_rule = CommandStage(VEHICLE, 0.1, controller.config.dt, monitor_time).rule
    controller.reset(np.tile([speed, 0.0], (values["horizon"], 1)))
    if speed > 1.0:  # under way: the actuator limits start from this speed
        controller.set_command_in_effect(np.array([speed, 0.0]))
    plan = None
    costmap, target = _costmap(goal), np.array(SCENES[goal][1])
    for _ in range(steps - 1):
        controller.step(START, costmap, target)
    plan = controller.optimise(START, costmap, target)
    return controller, plan


# -- what a setting changes --------------------------------------------------------------------------
def _plan(c: Controller, p: Plan):
    return p.controls


def _rollouts(c: Controller, p: Plan):
    return p.rollouts


def _kept(c: Controller, p: Plan):
    return p.info["particle_controls"]  # UGE: the particles the separation kept


OBSERVE = {"plan": _plan, "rollouts": _rollouts, "kept": _kept}
PRECONDITIONS = {"explored_best": lambda c, p: p.info["best_particle"] != 0}


@dataclass(frozen=True)
class Change:
    """Values to try for a field and what must differ from the run at the scenario's value."""

    values: tuple
    observe: str = "plan"
    context: dict = field(default_factory=dict)  # other settings the branch needs, in both runs
    goal: str = "behind"
    steps: int = 1
    why: str = ""
    needs: str = ""  # a precondition on the base run (PRECONDITIONS), so the branch is really taken
    cost_context: dict = field(default_factory=dict)  # other cost settings the term needs, in both runs
    monitor_time: float = 0.0  # the collision monitor's reaction time handed to the controller (0: none)
    speed: float = 1.0  # m/s of the warm start (and, above 1, of the command in effect)


# Keys: a field name (every method that has it) or "<method>.<field>" (that method only, first).
CHANGES: dict[str, Change] = {
    "horizon": Change((12, 30)),
    "dt": Change((0.025, 0.1)),
    "sample_budget": Change((48, 90), "rollouts", why="the sample counts fill the budget (left at 0)"),
    "temperature": Change((300.0, 1e4), why="costs are O(1e3) apart: below ~10 the softmax is an arg-min"),
    "noise_std": Change(((2.0, 0.17453292519943295), (1.0, 0.5))),
    "include_nominal": Change((True,), context={"temperature": 1e3},
                              why="the nominal's weight shows where the softmax is not an arg-min"),
    "uge.include_nominal": Change((False,), context={"temperature": 1e3},
                                  why="UGE knows its best particle's cost: only a soft softmax shows it weighed"),
    "log_mppi.include_nominal": Change((False,), context={"temperature": 1e3}),
    "seed": Change((1, 2**31 - 1)),
    "hold_steps": Change((1, 4)),
    "noise_space": Change(("rate",)),
    "num_samples": Change((10, 40), "rollouts"),
    "lognormal": Change(("textbook",)),
    "ln_mean": Change((0.5, 3.0), context={"lognormal": "textbook"},
                      why="read only by the textbook parameters (authors': from noise_std)"),
    "ln_variance": Change((0.2, 4.0), context={"lognormal": "textbook"},
                          why="read only by the textbook parameters"),
    "num_components": Change((2, 8)),
    "samples_per_component": Change((5, 12), "rollouts"),
    "init": Change(("spread",)),
    "num_particles": Change((2, 6)),
    "samples_per_particle": Change((5, 12), "rollouts"),
    "step_size": Change((0.5, 2.0)),
    "prior": Change(("mixture",)),
    "prior_std_scale": Change((3.0, 10.0), context={"prior": "mixture"}, why="read only by the mixture prior"),
    "uge.num_particles": Change((3, 6)),
    "iterations": Change((1, 5)),
    "candidates_per_particle": Change((2, 5), "rollouts"),
    "mppi_samples": Change((8, 40)),
    "process_noise": Change(((1e-3, 1e-3, 1e-4), (5.0, 5.0, 1.0)), "kept"),
    "separation": Change((False,), "rollouts"),
    "selection": Change(("random", "euclidean"), "kept"),
    "persistent": Change((True,), "kept", steps=2, why="the kept particles start the *next* cycle's separation"),
    "refine": Change(("best_and_nominal",), context={"temperature": 10.0}, needs="explored_best",
                     why="splits only when an explored particle is the cheapest"),
    "separation_noise": Change(("rate", "lowpass"), "kept"),
    "separation_gain": Change(((2.0, 1.0), (1.0, 0.5)), "kept"),
    "separation_tau": Change((0.1, 5.0), "kept", context={"separation_noise": "lowpass"},
                             why="read only by the lowpass shape"),
}

# Choices that equal the scenario's own behaviour in the default context, with the context that
# separates them (a second entry for the same field).
EXTRA: dict[str, Change] = {
    # 'control' is what 'method' means at noise_space=control: compare them under noise_space=rate.
    "uge.separation_noise": Change(("control",), "kept", context={"noise_space": "rate"},
                                   why="equals 'method' while noise_space is 'control'"),
    # the ranking before issue 10 differs only where sum H^2 saturates (tiny process noise, far apart)
    "uge.selection": Change(("hellinger_sum",), "kept",
                            context={"process_noise": (1e-6, 1e-6, 1e-6), "noise_std": (3.0, 0.5),
                                     "num_particles": 6},
                            why="sum H^2 ties at 1 where the log-sum-exp ranking is still graded"),
}

COST_CHANGES: dict[str, Change] = {
    "lambda_obs": Change((10.0, 1e5)),
    "lambda_dist": Change((1.0, 100.0)),
    "lambda_u": Change((50.0,)),
    "lambda_brake": Change((100.0,)),
    "lambda_time": Change((20.0,), goal="near", why="only plans that reach the goal within the horizon differ"),
    "lambda_approach": Change((1e3,), goal="ahead", speed=3.0,
                              why="only speeds above sqrt(2 max_decel d) near the goal pay: a truck under way"),
    "c_collided": Change((10.0, 1e5), goal="blocked", context={"temperature": 1e6},
                         why="only a colliding sample pays it: its weight must not round to 0"),
    "goal_radius": Change((0.8,), goal="near", why="a sample must come within the larger radius"),
    "goal_distance": Change(("geodesic",)),
    "goal_margin": Change((0.7,), goal="near", cost_context={"goal_radius": 0.8},
                          why="samples must reach the 0.8 m disk, not all of them its inner 0.1 m"),
    # the monitor's rule reaches far (3 s of reaction at the scene's 1 m/s) so that some first controls fail it
    "lambda_monitor": Change((1e4,), monitor_time=3.0, why="needs a stopping rule (the navigator's stage)"),
    "monitor_margin": Change((1.0,), monitor_time=3.0, cost_context={"lambda_monitor": 1e4},
                             why="read only by the lambda_monitor term"),
    "geodesic_clearance": Change((1.0,), cost_context={"goal_distance": "geodesic"},
                                 why="read only by the geodesic cost-to-go"),
}


def entry(method: str, name: str, table: dict[str, Change] = CHANGES) -> Change | None:
    return table.get(f"{method}.{name}", table.get(name))


def _cases():
    for method, reg in REGISTRY.items():
        for f in fields(reg.config):
            for table in (CHANGES, EXTRA):
                change = entry(method, f.name, table) if table is CHANGES else table.get(f"{method}.{f.name}")
                if change is None:
                    continue
                for value in change.values:
                    yield pytest.param(method, f.name, value, change, id=f"{method}.{f.name}={value!r}")


def _differs(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape != b.shape or not np.array_equal(a, b)


@pytest.mark.parametrize("method, name, value, change", list(_cases()))
def test_every_controller_setting_reaches_the_plan(method: str, name: str, value, change: Change) -> None:
    base_controller, base_plan = scene(method, dict(change.context), goal=change.goal, steps=change.steps)
    base_plan_value = OBSERVE[change.observe](base_controller, base_plan)
    if change.needs:
        assert PRECONDITIONS[change.needs](base_controller, base_plan), f"the scene does not take {change.needs}"
    changed = {**change.context, name: value}
    reference = {**BASE[method], **change.context}
    assert reference.get(name, getattr(REGISTRY[method].config(), name)) != value, "the table must change the field"
    controller, changed_value = _observed(method, changed, change)
    assert getattr(controller.config, name) == value
    assert _differs(base_plan_value, changed_value), f"{method}.{name}={value!r} changed no {change.observe}"


def _observed(method: str, settings: dict, change: Change):
    controller, plan = scene(method, settings, goal=change.goal, steps=change.steps)
    return controller, OBSERVE[change.observe](controller, plan)


@pytest.mark.parametrize("method", list(REGISTRY))
@pytest.mark.parametrize("name", [f.name for f in fields(CostConfig)])
def test_every_cost_setting_reaches_the_plan(method: str, name: str) -> None:
    change = COST_CHANGES[name]
    context = {"temperature": SOFT, **change.context}  # every sample's cost weighs in the plan
    _, base = scene(method, context, CostConfig(**change.cost_context), goal=change.goal,
                    monitor_time=change.monitor_time, speed=change.speed)
    for value in change.values:
        assert getattr(CostConfig(**change.cost_context), name) != value
        controller, plan = scene(method, context, CostConfig(**{**change.cost_context, name: value}),
                                 goal=change.goal, monitor_time=change.monitor_time, speed=change.speed)
        assert getattr(controller.cost_config, name) == value
        assert _differs(base.controls, plan.controls), f"{method}: cost {name}={value!r} changed nothing"


# -- the table is complete -----------------------------------------------------------------------------
def _choices(cls: type, name: str) -> tuple[str, ...]:
    meta = meta_of(cls, name)
    return tuple(meta.choice_list() or ()) if isinstance(meta, Param) else ()


def test_every_config_field_of_every_method_has_an_entry_and_every_choice_is_tried() -> None:
    missing, untried = [], []
    for method, reg in REGISTRY.items():
        for f in fields(reg.config):
            change = entry(method, f.name)
            if change is None:
                missing.append(f"{method}.{f.name}")
                continue
            tried = set(change.values) | set(EXTRA.get(f"{method}.{f.name}", Change(())).values)
            default = getattr(reg.config(), f.name)
            for choice in _choices(reg.config, f.name):
                if choice != default and choice not in tried:
                    untried.append(f"{method}.{f.name}={choice}")
    assert not missing, f"config fields without a reach test (add them to CHANGES): {missing}"
    assert not untried, f"choices never tried: {untried}"


def test_every_cost_field_has_an_entry_and_no_entry_is_stale() -> None:
    assert set(COST_CHANGES) == {f.name for f in fields(CostConfig)}
    for name in _choices(CostConfig, "goal_distance"):
        assert name == CostConfig().goal_distance or name in COST_CHANGES["goal_distance"].values
    known = {f.name for reg in REGISTRY.values() for f in fields(reg.config)}
    stale = [k for k in (*CHANGES, *EXTRA) if k.rpartition(".")[2] not in known
             or ("." in k and k.partition(".")[0] not in REGISTRY)]
    assert not stale, f"entries for fields that no longer exist: {stale}"


# -- directions ------------------------------------------------------------------------------------------
def _roughness(controller: Controller, plan: Plan) -> float:
    """The smoothness term's sum without its weight: squared control changes in noise_std units,
    from the command in effect on."""
    u = np.vstack([controller.command_in_effect[None], plan.controls])
    return float(((np.diff(u, axis=0) / controller.noise_std) ** 2).sum())


@pytest.mark.parametrize("method", list(REGISTRY))
def test_a_larger_lambda_u_gives_a_smoother_plan(method: str) -> None:
    # At the arg-min temperature the plan is (close to) the cheapest sample: with lambda_u = 1e4 the
    # cheapest is the smoothest one.
    rough = [_roughness(*scene(method, {}, CostConfig(lambda_u=w))) for w in (0.0, 1e4)]
    assert rough[1] < 0.9 * rough[0], rough


def _sample_spread(method: str, noise_std: tuple[float, float]) -> np.ndarray:
    """(2,) std of the sampled controls about their group (component, particle) mean, averaged over
    the horizon, from the first cost batch of the method's sample count."""
    values = {**BASE[method], "noise_std": noise_std}
    controller = make_controller(method, VEHICLE, CostConfig(), **values)
    controller.reset(np.tile([1.0, 0.0], (values["horizon"], 1)))
    cfg = controller.config
    groups, per_group = {"mppi": lambda: (1, cfg.samples), "log_mppi": lambda: (1, cfg.samples),
                         "mog_mppi": lambda: (cfg.num_components, cfg.per_component),
                         "svmpc": lambda: (cfg.num_particles, cfg.per_particle),
                         "uge": lambda: (1, cfg.mppi_samples)}[method]()  # UGE: its final MPPI update
    seen: list[np.ndarray] = []
    evaluate = controller.evaluate

    def recording(states, controls, *args, **kwargs):
        seen.append(np.array(controls))
        return evaluate(states, controls, *args, **kwargs)

    controller.evaluate = recording
    controller.optimise(START, _costmap("behind"), np.array(SCENES["behind"][1]))
    batch = next(b for b in seen if len(b) == groups * per_group)
    grouped = batch.reshape(groups, per_group, *batch.shape[1:])
    return grouped.std(axis=1).mean(axis=(0, 1))


@pytest.mark.parametrize("method", list(REGISTRY))
def test_a_larger_noise_std_gives_a_wider_spread_of_samples(method: str) -> None:
    narrow, wide = _sample_spread(method, (0.5, 0.1)), _sample_spread(method, (2.0, 0.35))
    assert (wide > 1.05 * narrow).all(), (narrow, wide)  # both components (projection caps the growth)


def test_more_iterations_book_exactly_the_candidates_they_roll_out() -> None:
    # Alg. 1: each iteration rolls out M candidates for each of the N - 1 explored particles;
    # N particles + L MPPI samples + 1 plan are booked once.
    n, m, l = 4, 3, 24
    for k in (0, 1, 2, 5):
        _, plan = scene("uge", {"iterations": k, "candidates_per_particle": m, "num_particles": n, "mppi_samples": l})
        assert plan.rollouts == n + k * (n - 1) * m + l + 1


def test_without_separation_only_the_particles_the_mppi_samples_and_the_plan_are_rolled_out() -> None:
    _, plan = scene("uge", {"separation": False, "candidates_per_particle": 3})
    assert plan.rollouts == 4 + 24 + 1


@pytest.mark.parametrize("method, counts", [
    ("mppi", {"num_samples": 10}), ("log_mppi", {"num_samples": 17}),
    ("mog_mppi", {"num_components": 3, "samples_per_component": 5}),
    ("svmpc", {"num_particles": 3, "samples_per_particle": 5}),
])
def test_the_sample_counts_book_exactly_their_rollouts(method: str, counts: dict) -> None:
    _, plan = scene(method, counts)
    expected = {"mppi": 10 + 1, "log_mppi": 17 + 1, "mog_mppi": 3 * 5 + 1, "svmpc": 3 * 5 + 3 + 1}[method]
    assert plan.rollouts == expected  # samples, SV-MPC's updated particles scored, the plan


@pytest.mark.parametrize("method", list(REGISTRY))
def test_the_horizon_and_the_hold_shape_the_plan(method: str) -> None:
    for horizon, hold in ((12, 1), (20, 4)):
        _, plan = scene(method, {"horizon": horizon, "hold_steps": hold})
        assert plan.controls.shape == (horizon, 2) and plan.states.shape == (horizon + 1, 3)
        # the executed command is held for hold_steps model steps: those controls are equal
        assert (plan.controls[:hold] == plan.controls[0]).all()
        assert not (plan.controls[: hold + 1] == plan.controls[0]).all()


@pytest.mark.parametrize("method", list(REGISTRY))
def test_a_larger_lambda_obs_keeps_the_plan_further_from_the_obstacle(method: str) -> None:
    costmap = _costmap("blocked")
    exposure = [float(costmap.footprint_cost(scene(method, {"temperature": SOFT}, CostConfig(lambda_obs=w),
                                                     goal="blocked")[1].states[None]).sum()) for w in (10.0, 1e5)]
    assert exposure[1] < exposure[0], exposure


@pytest.mark.parametrize("method", list(REGISTRY))
def test_a_larger_lambda_dist_brings_the_plan_closer_to_the_goal(method: str) -> None:
    goal = np.array(SCENES["behind"][1])
    far = [float(np.hypot(*(scene(method, {"temperature": SOFT}, CostConfig(lambda_dist=w))[1].states[:, :2]
                            - goal).T).sum()) for w in (1.0, 100.0)]
    assert far[1] < far[0], far
