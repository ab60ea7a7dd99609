"""What a controller needs of the vehicle, behind one small protocol (issue 15 item 5).

A controller never calls the bicycle model, the actuator projection or the covariance kernels
directly: it holds a :class:`MotionModel` and asks it to

- ``rollout(state0, controls)``: states (B, T+1, 3) from one start state (3,) and controls (B, T, 2);
- ``project(controls, start_command)``: the feasible copy of controls (..., T, 2) the vehicle can
  execute starting from the command in effect (2,) (what every sampled sequence passes through);
- ``jacobians(states, controls)``: the linearisation (A_t = df/dx (B, T, 3, 3), B_t = df/du
  (B, T, 3, 2)) along a rollout, behind UGE's covariance propagation;
- ``covariances(states, controls, q)``: Sigma_t (B, T+1, 6) of Sigma_{t+1} = A_t Sigma_t A_t^T + Q,
  Sigma_0 = Q (entries [xx, yy, tt, xy, xt, yt], see gaussian.py). A model may derive it from its
  ``jacobians`` with :func:`gaussian.covariances_from_jacobians`, or compute it faster.

``lower`` / ``upper`` (2,) bound the controls (MoG-MPPI spreads its initial components over
them). The state is [x, y, theta] (the costmap's footprint and the Gaussian distance read it so)
and a control has two components; what they mean is the model's business.

:class:`BicycleActuatorModel` is the truck: the kinematic bicycle of dynamics.py with the
actuator projection of actuator.py, on the compiled kernels (the same calls as before the
protocol, so results are bit-identical).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from . import kernels
from .actuator import ActuatorModel
from .dynamics import BicycleModel, VehicleConfig
from .gaussian import log_det, trajectory_covariances


@runtime_checkable
class MotionModel(Protocol):
    dt: float
    lower: np.ndarray
    upper: np.ndarray

    def rollout(self, state0: np.ndarray, controls: np.ndarray) -> np.ndarray: ...

    def project(self, controls: np.ndarray, start_command: np.ndarray | None = None) -> np.ndarray: ...

    def jacobians(self, states: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def covariances(self, states: np.ndarray, controls: np.ndarray, q: np.ndarray) -> np.ndarray: ...


class BicycleActuatorModel(BicycleModel):
    """The truck: kinematic bicycle (Euler at ``dt``) behind the actuator projection (``hold``
    model steps per control period). Keeps BicycleModel's ``clip``, ``step`` and references."""

    def __init__(self, vehicle: VehicleConfig, dt: float, hold: int = 1) -> None:
        super().__init__(vehicle, dt)
        self.actuator = ActuatorModel(vehicle, self.dt, hold)

    def project(self, controls: np.ndarray, start_command: np.ndarray | None = None) -> np.ndarray:
        return self.actuator.project(controls, start_command)

    def jacobians(self, states: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A_t = I + (-v sin th dt, v cos th dt, 0)^T e_theta^T and
        B_t = [[cos th dt, 0], [sin th dt, 0], [tan(delta) dt / L, v dt / (L cos^2 delta)]]."""
        dt, wheelbase = self.dt, self.vehicle.wheelbase
        heading = states[:, :-1, 2]
        v, delta = controls[..., 0], controls[..., 1]
        a = np.zeros(controls.shape[:2] + (3, 3))
        a[..., 0, 0] = a[..., 1, 1] = a[..., 2, 2] = 1.0
        a_col, b_col = self.jacobian_terms(states, controls)
        a[..., 0, 2], a[..., 1, 2] = a_col, b_col
        b = np.zeros(controls.shape[:2] + (3, 2))
        b[..., 0, 0] = np.cos(heading) * dt
        b[..., 1, 0] = np.sin(heading) * dt
        b[..., 2, 0] = np.tan(delta) * (dt / wheelbase)
        b[..., 2, 1] = v * (dt / wheelbase) / np.cos(delta) ** 2
        return a, b

    def covariances(self, states: np.ndarray, controls: np.ndarray, q: np.ndarray) -> np.ndarray:
        # The compiled recursion on the one non-trivial column of A_t (closed form without numba).
        return trajectory_covariances(states, controls, self.dt, q)

    # -- fused fast path (not part of the protocol) ---------------------------------------------
    def _own_pipeline(self) -> bool:
        """The one-pass kernel may replace project / rollout / covariances only while they are
        this class's own: not replaced on the instance (a test counting rollouts) or overridden."""
        cls = type(self)
        return (kernels.HAVE_NUMBA and not {"project", "rollout", "covariances"} & vars(self).keys()
                and cls.project is BicycleActuatorModel.project and cls.rollout is BicycleModel.rollout
                and cls.covariances is BicycleActuatorModel.covariances)

    def feasible_rollout(self, state0: np.ndarray, controls: np.ndarray,
                         start_command: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(project(controls, start_command), rollout(state0, that))`` for controls (B, T, 2),
        in one pass per sample when the kernels are there (the same values)."""
        if not self._own_pipeline():
            feasible = self.project(controls, start_command)
            return feasible, self.rollout(state0, feasible)
        controls, start = self._pipeline_inputs(controls, start_command)
        feasible = np.empty_like(controls)
        states = np.empty((controls.shape[0], controls.shape[1] + 1, 3))
        a = self.actuator
        kernels.sample_pipeline(controls, True, start, a.hold, a.rates, a.step_rates, a.lower, a.upper,
                                np.asarray(state0, float), self.dt, self.vehicle.wheelbase, (0.0, 0.0, 0.0),
                                feasible, states)
        return feasible, states

    def feasible_distributions(self, state0: np.ndarray, controls: np.ndarray, q: np.ndarray,
                               start_command: np.ndarray | None = None, project: bool = True,
                               white: np.ndarray | None = None, std: np.ndarray | None = None,
                               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """UGE's Gaussian trajectories of controls (B, T, 2): (feasible controls (B, T, 2), means
        (B, T+1, 3), covariances (B, T+1, 6), their log dets (B, T+1)), the same values as
        ``project`` (skipped with ``project=False``: the controls are used as given),
        ``rollout``, ``covariances`` and ``gaussian.log_det``, in one pass per sample.

        With ``white`` (G, M, T, 2) and ``std`` (2,), ``controls`` (G, T, 2) are bases and the
        G * M samples are ``controls[:, None] + white * std`` (flattened), projected."""
        if white is not None:
            if controls.ndim != 3 or white.ndim != 4 or white.shape[0] != controls.shape[0] \
                    or white.shape[2:] != controls.shape[1:]:
                raise ValueError(f"white noise {white.shape} does not fit the bases {controls.shape}")
            if not self._own_pipeline():  # numpy's path, the same values
                return self.feasible_distributions(state0, (controls[:, None] + white * std).reshape(
                    (-1,) + controls.shape[1:]), q, start_command, True)
        elif not self._own_pipeline():
            feasible = self.project(controls, start_command) if project else np.asarray(controls, float)
            states = self.rollout(state0, feasible)
            covs = self.covariances(states, feasible, q)
            return feasible, states, covs, log_det(covs)
        controls, start = self._pipeline_inputs(controls, start_command)
        batch = controls.shape[0] if white is None else white.shape[0] * white.shape[1]
        horizon = controls.shape[1]
        flat_white = None if white is None else np.ascontiguousarray(white, dtype=float).reshape(batch, horizon, 2)
        feasible = np.empty((batch, horizon, 2))
        states = np.empty((batch, horizon + 1, 3))
        covs = np.empty((batch, horizon + 1, 6))
        dets = np.empty((batch, horizon + 1))
        a = self.actuator
        kernels.sample_pipeline(controls, project, start, a.hold, a.rates, a.step_rates, a.lower, a.upper,
                                np.asarray(state0, float), self.dt, self.vehicle.wheelbase,
                                np.asarray(q, float), feasible, states, covs, dets, flat_white, std)
        return feasible, states, covs, np.log(dets, out=dets)  # np.log as in log_det: the same bits

    def _pipeline_inputs(self, controls: np.ndarray, start_command: np.ndarray | None
                         ) -> tuple[np.ndarray, np.ndarray]:
        """What ActuatorModel.project hands its kernel: contiguous float controls, the clipped start."""
        a = self.actuator
        start = np.zeros(2) if start_command is None else np.clip(np.asarray(start_command, float), a.lower, a.upper)
        controls = np.ascontiguousarray(controls, dtype=float)
        if controls.ndim != 3 or controls.shape[-1] != 2:
            raise ValueError(f"controls must be (B, T, 2), got shape {controls.shape}")
        return controls, start
