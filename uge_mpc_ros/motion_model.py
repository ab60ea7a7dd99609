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

from .actuator import ActuatorModel
from .dynamics import BicycleModel, VehicleConfig
from .gaussian import trajectory_covariances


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
