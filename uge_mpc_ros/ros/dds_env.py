"""The DDS environment every process of a test, script or demo runs with.

Shared memory only (Fast DDS then opens no IP socket at all), discovery limited to this
machine, the default middleware, and a random domain id reserved on this machine (a lock file
and a look at /dev/shm) so that runs side by side never see each other. Forced, not defaulted: an inherited value must not widen what goes on the wire.
"""

from __future__ import annotations

import fcntl
import os
import random
import tempfile
from pathlib import Path
from typing import Mapping, MutableMapping

FORCED = {"FASTDDS_BUILTIN_TRANSPORTS": "SHM", "ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT"}
# Any other RMW exits with 102 at rclpy.init() here; static peers / localhost-only would
# re-enable UDP transports.
UNSET = ("ROS_STATIC_PEERS", "ROS_LOCALHOST_ONLY", "RMW_IMPLEMENTATION")
DOMAIN_IDS = (1, 101)  # random ids are drawn from these (inclusive); 0 is every graph's default
VALID_IDS = (0, 101)  # above 101 the DDS ports collide with Linux's ephemeral ports


SHM_DIR = Path("/dev/shm")  # Fast DDS's shared-memory ports: fastrtps_port<port>
LOCK_DIR = Path(tempfile.gettempdir()) / "uge_mpc_ros_domains"
_held: dict[int, int] = {}  # domain id -> fd of its lock file, held by this process


def _in_use(domain_id: int) -> bool:
    """A Fast DDS participant on this machine has the domain's discovery port open (or left it
    behind: then the id is skipped for nothing, there are a hundred)."""
    return (SHM_DIR / f"fastrtps_port{7400 + 250 * domain_id}").exists()


def _lock(domain_id: int) -> bool:
    if domain_id in _held:
        return False
    LOCK_DIR.mkdir(parents=True, exist_ok=True)
    fd = os.open(LOCK_DIR / f"{domain_id}.lock", os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return False
    _held[domain_id] = fd
    return True


def random_domain_id(rng: random.Random | None = None) -> int:
    """A random id in DOMAIN_IDS that no other run on this machine uses: not reserved by another
    process (a lock file, held until ``release_domain_id`` or exit) and without a Fast DDS
    discovery port in /dev/shm (a run of any code). Drawn at random alone, two of the several
    test runs side by side on one machine met on one domain now and then, and each saw the other's
    commands (a /drive at 3.5 m/s in a bag of a 1.5 m/s run)."""
    ids = list(range(DOMAIN_IDS[0], DOMAIN_IDS[1] + 1))
    (rng or random.SystemRandom()).shuffle(ids)
    for check_shm in (True, False):  # without the /dev/shm check if every id had a port file
        for domain_id in ids:
            if not (check_shm and _in_use(domain_id)) and _lock(domain_id):
                return domain_id
    raise RuntimeError(f"every ROS domain id in {DOMAIN_IDS[0]}..{DOMAIN_IDS[1]} is taken on this machine")


def release_domain_id(domain_id: int) -> None:
    """Let other runs have the id again (its processes have stopped)."""
    fd = _held.pop(int(domain_id), None)
    if fd is not None:
        os.close(fd)  # closing the file drops the lock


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
