"""log-MPPI (Mohamed et al. 2022): MPPI with normal-log-normal (NLN) perturbations.

eps = n * exp(z) elementwise, n ~ N(0, Sigma_u), z ~ N(mu_ln, sigma_ln^2). Two ways to choose
(mu_ln, sigma_ln) (``lognormal``; docs/algorithms-notes.md quotes the reference code):

- "authors" (default): what the authors' code (log-MPPI_ros, ``mppi_control_node.py`` and
  ``utils.Normal2LogN``) effectively samples. It calls ``Normal2LogN(0, mean(std_n))``, which
  returns the *moments* (mean, std) of a log-normal whose log has mean 0 and variance
  mean(std_n), and hands them to pycuda's ``gen_log_normal``, which takes the *log-space*
  parameters. So mu_ln = exp(v / 2), sigma_ln = sqrt(exp(v) (exp(v) - 1)), v = mean(noise_std):
  (1.341, 1.199) at noise_std = (1.0, 10 deg).
- "textbook": the standard conversion from the wanted mean and variance of the factor exp(z)
  (``ln_mean``, ``ln_variance``): (-0.347, 0.833) for mean 1, variance 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .base import SamplerConfig
from .mppi import Mppi, MppiConfig
from ..param_meta import param

LOGNORMAL_MODES = ("authors", "textbook")


def lognormal_parameters(mean: float, variance: float) -> tuple[float, float]:
    """(mu, sigma) of the normal whose exp has the given mean and variance (textbook)."""
    sigma2 = math.log1p(variance / mean**2)
    return math.log(mean) - 0.5 * sigma2, math.sqrt(sigma2)


def authors_parameters(noise_std: tuple[float, float]) -> tuple[float, float]:
    """log-MPPI_ros's effective (mu, sigma) of z: the log-normal moments of Normal2LogN(0, v),
    v = mean(noise_std) (the std used as a variance, as there), read as log-space parameters."""
    v = float(np.mean(noise_std))
    return math.exp(0.5 * v), math.sqrt(math.exp(v) * math.expm1(v))


@dataclass(frozen=True)
class LogMppiConfig(MppiConfig):
    # The authors' kernel rolls out one noise-free sample (thread 0 of block 0: du = 0) and
    # averages it with the others: the unperturbed nominal is one of the weighted samples.
    include_nominal: bool = True
    # "authors" | "textbook": how (mu_ln, sigma_ln) are chosen
    lognormal: str = field(default="authors", metadata=param(
        "log-normal factor: 'authors' (log-MPPI_ros's effective parameters) or 'textbook'", choices=LOGNORMAL_MODES))
    # textbook: mean of the log-normal factor exp(z)
    ln_mean: float = field(default=1.0, metadata=param("mean of the log-normal noise factor", range=(1e-06, 100.0)))
    # textbook: its variance; NLN variance = Sigma_u * (ln_variance + ln_mean^2)
    ln_variance: float = field(default=1.0, metadata=param(
        "variance of the log-normal noise factor", range=(0.0, 100.0)))

    def __post_init__(self) -> None:
        if self.lognormal not in LOGNORMAL_MODES:
            raise ValueError(f"lognormal={self.lognormal!r} must be one of {', '.join(LOGNORMAL_MODES)}")
        if not (self.ln_mean > 0 and self.ln_variance > 0):
            raise ValueError(f"ln_mean={self.ln_mean} and ln_variance={self.ln_variance} must be > 0")
        SamplerConfig.__post_init__(self)

    @property
    def log_space_parameters(self) -> tuple[float, float]:
        """(mu_ln, sigma_ln): z ~ N(mu_ln, sigma_ln^2), the perturbation factor is exp(z)."""
        if self.lognormal == "authors":
            return authors_parameters(self.noise_std)
        return lognormal_parameters(self.ln_mean, self.ln_variance)


class LogMppi(Mppi):
    name = "log_mppi"
    config_type = LogMppiConfig

    def log_factor(self, shape: tuple[int, ...]) -> np.ndarray:
        """z of the factor exp(z), one per perturbed element."""
        mu, sigma = self.config.log_space_parameters
        return mu + sigma * self.rng.standard_normal(shape)

    def sample_noise(self, count: int) -> np.ndarray:
        normal = self.noise((count,))
        return normal * np.exp(self.log_factor(normal.shape))
