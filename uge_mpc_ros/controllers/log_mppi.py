"""log-MPPI (Mohamed et al. 2022): MPPI with normal-log-normal (NLN) perturbations.

eps = n * exp(z) elementwise, n ~ N(0, Sigma_u), z ~ N(mu_ln, sigma_ln^2). (mu_ln, sigma_ln)
come from the mean and variance of the log-normal factor exp(z) with the standard conversion,
as in the authors' code. The heavier tails explore further than MPPI at the same Sigma_u.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .base import SamplerConfig
from .mppi import Mppi, MppiConfig


def lognormal_parameters(mean: float, variance: float) -> tuple[float, float]:
    """(mu, sigma) of the normal whose exp has the given mean and variance."""
    sigma2 = math.log1p(variance / mean**2)
    return math.log(mean) - 0.5 * sigma2, math.sqrt(sigma2)


@dataclass(frozen=True)
class LogMppiConfig(MppiConfig):
    ln_mean: float = 1.0  # mean of the log-normal factor exp(z)
    ln_variance: float = 1.0  # its variance: NLN variance = Sigma_u * (ln_variance + ln_mean^2)

    def __post_init__(self) -> None:
        if not (self.ln_mean > 0 and self.ln_variance > 0):
            raise ValueError(f"ln_mean={self.ln_mean} and ln_variance={self.ln_variance} must be > 0")
        SamplerConfig.__post_init__(self)


class LogMppi(Mppi):
    name = "log_mppi"
    config_type = LogMppiConfig

    def sample_noise(self, count: int) -> np.ndarray:
        cfg: LogMppiConfig = self.config
        mu, sigma = lognormal_parameters(cfg.ln_mean, cfg.ln_variance)
        normal = self.noise((count,))
        return normal * np.exp(mu + sigma * self.rng.standard_normal(normal.shape))
