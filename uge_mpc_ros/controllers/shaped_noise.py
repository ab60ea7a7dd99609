"""Time-correlated perturbations for UGE's separation (Alg. 1's eta^(i) and eta^(i,m)).

White per-step noise barely moves the *mean* steering over a horizon (std / sqrt(T)), and the
heading after T steps is set by that mean: a sustained full-lock turn is a rare draw. The shapes
here turn the same standard-normal draw (..., T, 2) into correlated noise, so the generator's
stream (and the noise read-ahead) is unchanged in size and order:

* ``control``: i.i.d. per step, std ``std`` (the paper's Sigma_u);
* ``rate``: a random walk over the steps whose std reaches ``std`` at the last step;
* ``lowpass``: a stationary AR(1) process, std ``std`` at every step, correlation
  exp(-dt / tau) between consecutive steps (tau -> 0: white; tau >> T dt: a constant offset).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import lfilter

SHAPES = ("control", "rate", "lowpass")


def lowpass_coefficient(dt: float, tau: float) -> float:
    """AR(1) coefficient a = exp(-dt / tau): the correlation of consecutive steps."""
    return math.exp(-dt / tau)


def shaped_noise(white: np.ndarray, shape: str, std: np.ndarray, dt: float, tau: float) -> np.ndarray:
    """Noise of ``shape`` from a standard-normal draw ``white`` (..., T, 2); ``std`` (2,)."""
    std = np.asarray(std, dtype=float)
    if shape == "control":
        return white * std
    if shape == "rate":
        return np.cumsum(white * (std / math.sqrt(white.shape[-2])), axis=-2)
    if shape == "lowpass":
        a = lowpass_coefficient(dt, tau)
        gain = math.sqrt(1.0 - a * a)
        # e_0 = w_0 (the stationary std from the first step), e_t = a e_{t-1} + sqrt(1 - a^2) w_t.
        x = white * gain
        x[..., 0, :] = white[..., 0, :]
        return lfilter([1.0], [1.0, -a], x, axis=-2) * std
    raise ValueError(f"noise shape {shape!r} must be one of {', '.join(SHAPES)}")
