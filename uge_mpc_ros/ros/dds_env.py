"""The DDS environment every process of a test, script or demo runs with.

Shared memory only (Fast DDS then opens no IP socket at all), discovery limited to this
machine, the default middleware, and a random domain id so that runs side by side never see
each other. Forced, not defaulted: an inherited value must not widen what goes on the wire.
"""

from __future__ import annotations

import os
import random
from typing import Mapping, MutableMapping

FORCED = {"FASTDDS_BUILTIN_TRANSPORTS": "SHM", "ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT"}
# Any other RMW exits with 102 at rclpy.init() here; static peers / localhost-only would
# re-enable UDP transports.
UNSET = ("ROS_STATIC_PEERS", "ROS_LOCALHOST_ONLY", "RMW_IMPLEMENTATION")
DOMAIN_IDS = (1, 101)  # random ids are drawn from these (inclusive); 0 is every graph's default
VALID_IDS = (0, 101)  # above 101 the DDS ports collide with Linux's ephemeral ports


def random_domain_id(rng: random.Random | None = None) -> int:
    return (rng or random.SystemRandom()).randint(*DOMAIN_IDS)


def apply(env: MutableMapping[str, str], domain_id: int | None = None) -> int:
    """Force the DDS variables in ``env`` (in place); returns the domain id set."""
    for name in UNSET:
        env.pop(name, None)
    env.update(FORCED)
    if domain_id is None:
        domain_id = random_domain_id()
    if not VALID_IDS[0] <= int(domain_id) <= VALID_IDS[1]:
        raise ValueError(f"ROS_DOMAIN_ID={domain_id} must be in {VALID_IDS[0]}..{VALID_IDS[1]}")
    env["ROS_DOMAIN_ID"] = str(int(domain_id))
    return int(domain_id)


def child_env(domain_id: int, base: Mapping[str, str] | None = None) -> dict[str, str]:
    """A copy of ``base`` (default os.environ) for a child process on ``domain_id``."""
    env = dict(os.environ if base is None else base)
    apply(env, domain_id)
    env.setdefault("PYTHONUNBUFFERED", "1")  # node logs reach their files as they happen
    return env


def force_here(domain_id: int | None = None) -> int:
    """Force the variables in this process; call before rclpy.init()."""
    return apply(os.environ, domain_id)
