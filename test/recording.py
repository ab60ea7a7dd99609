"""Test helper: record what a controller hands to its motion model."""

from __future__ import annotations

import numpy as np


def record_rollouts(controller) -> list[np.ndarray]:
    """Wrap the model's rollout to keep every batch of controls it is given."""
    batches: list[np.ndarray] = []
    inner = controller.model.rollout

    def recorded(state, controls):
        batches.append(np.array(controls))
        return inner(state, controls)

    controller.model.rollout = recorded
    return batches
