"""The motion model behind a protocol (issue 15 item 5): the truck's bicycle + actuator model
against finite differences, and a second tiny model (a unicycle) plugged into every controller
without touching them: its rollout, projection and covariance are the ones used, and the
bicycle's kernels are never called."""

from __future__ import annotations

import numpy as np
import pytest

from uge_mpc_ros import kernels
from uge_mpc_ros.controllers import METHODS, make_controller
from uge_mpc_ros.costmap import CircleFootprint, Costmap
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.gaussian import covariances_from_jacobians, trajectory_covariances
from uge_mpc_ros.motion_model import BicycleActuatorModel, MotionModel


class Unicycle:
    """x' = v cos th, y' = v sin th, th' = omega (Euler); v in [0, 1.5], omega in [-2, 2]; no rate
    limits. Only what the protocol asks for."""

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.lower = np.array([0.0, -2.0])
        self.upper = np.array([1.5, 2.0])

    def rollout(self, state0: np.ndarray, controls: np.ndarray) -> np.ndarray:
        states = np.empty((controls.shape[0], controls.shape[1] + 1, 3))
        states[:, 0] = state0
        for t in range(controls.shape[1]):
            x, y, th = states[:, t].T
            v, w = controls[:, t].T
            states[:, t + 1] = np.stack([x + v * np.cos(th) * self.dt, y + v * np.sin(th) * self.dt,
                                         th + w * self.dt], axis=-1)
        return states

    def project(self, controls: np.ndarray, start_command: np.ndarray | None = None) -> np.ndarray:
        return np.clip(controls, self.lower, self.upper)

    def jacobians(self, states: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        th, v = states[:, :-1, 2], controls[..., 0]
        a = np.broadcast_to(np.eye(3), controls.shape[:2] + (3, 3)).copy()
        a[..., 0, 2], a[..., 1, 2] = -v * np.sin(th) * self.dt, v * np.cos(th) * self.dt
        b = np.zeros(controls.shape[:2] + (3, 2))
        b[..., 0, 0], b[..., 1, 0], b[..., 2, 1] = np.cos(th) * self.dt, np.sin(th) * self.dt, self.dt
        return a, b

    def covariances(self, states: np.ndarray, controls: np.ndarray, q: np.ndarray) -> np.ndarray:
        return covariances_from_jacobians(self.jacobians(states, controls)[0], q)


@pytest.fixture
def open_map() -> Costmap:
    return Costmap(np.zeros((60, 60), bool), 0.1, (-3.0, -3.0), CircleFootprint((0.0,), 0.2), outside_cost=0.0)


def fd_jacobians(step, state: np.ndarray, control: np.ndarray, h: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of one step in the state and in the control."""
    a = np.column_stack([(step(state + h * e, control) - step(state - h * e, control)) / (2 * h) for e in np.eye(3)])
    b = np.column_stack([(step(state, control + h * e) - step(state, control - h * e)) / (2 * h) for e in np.eye(2)])
    return a, b


def test_the_bicycle_jacobians_match_finite_differences() -> None:
    rng = np.random.default_rng(0)
    model = BicycleActuatorModel(VehicleConfig(), 0.05, hold=2)
    assert isinstance(model, MotionModel)
    controls = np.column_stack([rng.uniform(0.0, 4.0, 6), rng.uniform(-0.5, 0.5, 6)])[None]
    states = model.rollout(np.array([0.3, -0.2, 0.7]), controls)
    a, b = model.jacobians(states, controls)
    assert a.shape == (1, 6, 3, 3) and b.shape == (1, 6, 3, 2)
    for t in range(6):
        fa, fb = fd_jacobians(lambda s, u: model.step(s, u), states[0, t], controls[0, t])
        np.testing.assert_allclose(a[0, t], fa, atol=1e-8)
        np.testing.assert_allclose(b[0, t], fb, atol=1e-8)


def test_the_generic_covariance_from_jacobians_equals_the_bicycle_kernel() -> None:
    """The path a new model uses (full A_t matrices) and the bicycle's compiled recursion agree."""
    rng = np.random.default_rng(1)
    model = BicycleActuatorModel(VehicleConfig(), 0.05)
    controls = np.stack([rng.uniform(0, 4, (5, 40)), rng.uniform(-0.5, 0.5, (5, 40))], axis=-1)
    states = model.rollout(np.zeros(3), controls)
    q = np.array([0.2, 0.1, 0.01])
    generic = covariances_from_jacobians(model.jacobians(states, controls)[0], q)
    np.testing.assert_allclose(generic, model.covariances(states, controls, q), rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(model.covariances(states, controls, q),
                                  trajectory_covariances(states, controls, model.dt, q))


def test_the_bicycle_model_projects_with_the_actuator_limits() -> None:
    """From standing still, one 0.1 s period (hold 2 x 0.05 s) at 3 m/s^2 allows 0.3 m/s."""
    model = BicycleActuatorModel(VehicleConfig(), 0.05, hold=2)
    out = model.project(np.full((1, 4, 2), [4.0, 0.5]), np.zeros(2))
    np.testing.assert_allclose(out[0, :, 0], [0.3, 0.3, 0.45, 0.6])
    np.testing.assert_allclose(out[0, :, 1], [0.3, 0.3, 0.45, 0.5])  # 3 rad/s, then max_steer 0.52


def test_controllers_default_to_the_truck_model() -> None:
    controller = make_controller("uge", horizon=10)
    assert isinstance(controller.model, BicycleActuatorModel)
    assert controller.model.dt == controller.config.dt and controller.model.actuator.hold == controller.config.hold_steps


@pytest.mark.parametrize("method", METHODS)
def test_a_unicycle_plugs_into_every_controller(method: str, open_map: Costmap, monkeypatch) -> None:
    """One MPC step with the unicycle: finite plans whose states are the unicycle's rollout of the
    plan's controls (a bicycle would turn by v tan(omega) / L instead), turn rates beyond the
    truck's steering range (the unicycle's projection, not the actuator's), and no bicycle kernel."""
    def forbidden(*_args, **_kwargs):
        raise AssertionError("a bicycle kernel was called with another model plugged in")

    for name in ("rollout_flat", "project_controls", "covariance_recursion"):
        monkeypatch.setattr(kernels, name, forbidden)
    model = Unicycle(0.05)
    controller = make_controller(method, model=model, horizon=20, sample_budget=256, seed=2,
                                 noise_std=(1.0, 3.0))
    goal = np.array([0.0, 2.0])  # to the left: a turn on the spot pays
    plan = controller.step(np.zeros(3), open_map, goal)
    assert np.isfinite(plan.controls).all() and np.isfinite(plan.states).all() and np.isfinite(plan.cost)
    np.testing.assert_allclose(plan.states, model.rollout(np.zeros(3), plan.controls[None])[0], atol=1e-12)
    assert (plan.controls >= model.lower - 1e-12).all() and (plan.controls <= model.upper + 1e-12).all()
    assert np.abs(plan.controls[:, 1]).max() > VehicleConfig().max_steer
    assert np.hypot(*(plan.states[-1, :2] - goal)) < np.hypot(*goal)  # it heads for the goal
    if method == "mog_mppi":  # the initial components cover the model's control range, not the truck's
        controller.reset()
        constants = controller.means[1:]
        assert constants[..., 1].min() == -2.0 and constants[..., 1].max() == 2.0
        assert constants[..., 0].max() == 1.5 and constants[..., 0].min() > 0.0
    if method == "uge":
        covs = plan.candidate_covariances
        assert covs is not None and np.isfinite(covs).all()
        particles = plan.info["particle_controls"]  # the particles' covariances are the unicycle's
        np.testing.assert_allclose(covs, model.covariances(plan.candidates, particles, controller._q))


def test_a_model_without_the_protocol_or_with_another_dt_is_refused() -> None:
    with pytest.raises(TypeError, match="MotionModel"):
        make_controller("mppi", model=object(), horizon=10)
    with pytest.raises(ValueError, match="dt"):
        make_controller("mppi", model=Unicycle(0.1), horizon=10)
