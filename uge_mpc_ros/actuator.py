"""What the truck's ESC and steering servo can follow: rate limits on [v, delta], and the first
control held for the whole control period.

Every control sequence a controller scores, averages or keeps passes through
:meth:`ActuatorModel.project` first, starting from the command in effect now:

1. hold: the published command is held for the whole control period (``hold`` model steps,
   zero-order hold), so the first ``hold`` controls of a sequence are equal: the control the
   cycle publishes is the one the plan assumed for all of the period. Later controls stay free
   per model step: the next cycles re-plan them (holding every block of the horizon was
   measured worse: docs/algorithms-notes.md);
2. rate: the first control differs from the command in effect by at most ``max_accel`` /
   ``max_decel`` x period in speed (accelerating = |v| growing) and ``max_steer_rate`` x period
   in steering, which is what the command stage allows between two published commands; each
   later control differs from the one before by the same limits x dt;
3. range: clipped to [v_min, v_max] x [-max_steer, max_steer] as before.

Steps 2 and 3 keep a feasible sequence feasible, and the feasible set is convex (linear
inequalities), so a weighted average of projected samples (MPPI's update) stays feasible.
``VehicleConfig.actuator_limits=False`` skips step 2: the paper's ideal actuator.
"""

from __future__ import annotations

import math

import numpy as np

from . import kernels
from .dynamics import VehicleConfig


class ActuatorModel:
    """Projection of control sequences (B, T, 2) onto what the vehicle can execute."""

    def __init__(self, vehicle: VehicleConfig, dt: float, hold: int = 1) -> None:
        if not (isinstance(hold, int) and hold >= 1):
            raise ValueError(f"hold={hold!r} must be a whole number of model steps >= 1")
        self.vehicle = vehicle
        self.dt = float(dt)
        self.hold = hold
        self.lower = np.array([vehicle.speed_low, -vehicle.max_steer])
        self.upper = np.array([vehicle.v_max, vehicle.max_steer])
        self.speed_cap: float | None = None  # cap_speed's, so that an unchanged cap costs nothing
        period = hold * self.dt
        if vehicle.actuator_limits:
            self.rates = np.array([vehicle.max_accel * period, vehicle.max_decel * period,
                                   vehicle.max_steer_rate * period])
        else:
            self.rates = np.full(3, np.inf)
        self.step_rates = self.rates / hold  # per model step after the first block

    def cap_speed(self, cap: float | None) -> None:
        """|speed| <= ``cap`` (m/s, >= 0) in every projected sequence from now on, within the
        vehicle's own range; None: that range again."""
        if cap == self.speed_cap:  # the navigator calls this every cycle, mostly with None (NaN never equals)
            return
        lower, upper = self.vehicle.speed_low, self.vehicle.v_max
        if cap is not None:
            cap = float(cap)
            if not (math.isfinite(cap) and cap >= 0.0):
                raise ValueError(f"speed cap={cap!r} must be a finite speed >= 0 (m/s)")
            lower, upper = max(lower, -cap), min(upper, cap)
        self.speed_cap = cap
        self.lower = np.array([lower, self.lower[1]])
        self.upper = np.array([upper, self.upper[1]])

    def project(self, controls: np.ndarray, command: np.ndarray | None = None) -> np.ndarray:
        """Feasible copy of controls (..., T, 2) starting from ``command`` (2,) in effect now."""
        controls = np.asarray(controls, dtype=float)
        start = np.zeros(2) if command is None else np.clip(np.asarray(command, float), self.lower, self.upper)
        flat = np.ascontiguousarray(controls.reshape((-1,) + controls.shape[-2:]))
        out = np.empty_like(flat)
        if kernels.HAVE_NUMBA:
            kernels.project_controls(flat, start, self.hold, self.rates, self.step_rates, self.lower, self.upper, out)
        else:
            project_numpy(flat, start, self.hold, self.rates, self.step_rates, self.lower, self.upper, out)
        return out.reshape(controls.shape)

    def feasible_step(self, previous: np.ndarray, target: np.ndarray, period: float,
                      decel: float | None = None) -> np.ndarray:
        """The command nearest ``target`` reachable from ``previous`` within ``period`` s; with
        ``decel`` (m/s^2) a speed decrease may use that deceleration instead of max_decel.

        A ``previous`` outside the range (``v_max`` or ``max_steer`` lowered live below the
        command in force, as a velocity smoother sees it) comes back into it at the rate limits,
        never further out: the truck brakes at max_decel to the new limit instead of a step of
        30 m/s^2 in one cycle (what clipping ``previous`` into the new range did)."""
        vehicle = self.vehicle
        target = np.clip(np.asarray(target, float), self.lower, self.upper)
        if not vehicle.actuator_limits:
            return target
        previous = np.asarray(previous, float)
        rates = np.array([vehicle.max_accel, vehicle.max_decel if decel is None else decel,
                          vehicle.max_steer_rate]) * period
        out = np.clip(_limited(previous, target, rates), np.minimum(self.lower, previous),
                      np.maximum(self.upper, previous))
        out[np.abs(out) < 1e-12] = 0.0  # a stop ends at 0.0, not at a rounding residue
        return out


def speed_bounds(pv: np.ndarray, accel_dv: float, decel_dv: float) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised ``kernels.speed_bounds``: the speeds reachable from pv in one span."""
    pv = np.asarray(pv, dtype=float)
    with np.errstate(invalid="ignore"):  # inf limits (ideal actuator): the first branch applies
        ahead = np.where(pv - decel_dv < 0, -accel_dv * (1.0 - pv / decel_dv), pv - decel_dv)
        behind = np.where(pv + decel_dv > 0, accel_dv * (1.0 + pv / decel_dv), pv + decel_dv)
    down = np.where(pv >= 0, ahead, pv - accel_dv)
    up = np.where(pv >= 0, pv + accel_dv, behind)
    return down, up


def _limited(previous: np.ndarray, target: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """One rate-limited change (rates = [accel, decel, steer] x period)."""
    down, up = speed_bounds(previous[0], rates[0], rates[1])
    pd = float(previous[1])
    return np.array([min(max(float(target[0]), float(down)), float(up)),
                     min(max(float(target[1]), pd - rates[2]), pd + rates[2])])


def project_numpy(controls: np.ndarray, start: np.ndarray, hold: int, rates: np.ndarray, step_rates: np.ndarray,
                  lower: np.ndarray, upper: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Reference of ``kernels.project_controls``: vectorised over the batch, a loop over steps."""
    previous = np.broadcast_to(start, (controls.shape[0], 2)).copy()
    k = 0
    while k < controls.shape[1]:
        width, r = (hold, rates) if k == 0 else (1, step_rates)
        down, up = speed_bounds(previous[:, 0], r[0], r[1])
        v = np.clip(np.clip(controls[:, k, 0], down, up), lower[0], upper[0])
        d = np.clip(np.clip(controls[:, k, 1], previous[:, 1] - r[2], previous[:, 1] + r[2]), lower[1], upper[1])
        out[:, k:k + width, 0] = v[:, None]
        out[:, k:k + width, 1] = d[:, None]
        previous = np.stack([v, d], axis=1)
        k += width
    return out
