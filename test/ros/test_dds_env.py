"""Domain ids for runs side by side on one machine (dds_env.random_domain_id): a domain taken
by another process, or with a Fast DDS port in /dev/shm, is never drawn. No DDS here."""

import random
import subprocess
import sys

import pytest

from uge_mpc_ros.ros import dds_env

HOLDER = """
import sys
from pathlib import Path
from uge_mpc_ros.ros import dds_env
dds_env.LOCK_DIR = Path(sys.argv[1])
assert dds_env._lock(int(sys.argv[2]))
print("held", flush=True)
sys.stdin.read()  # until the test closes the pipe
"""


@pytest.fixture
def two_ids(monkeypatch, tmp_path):
    monkeypatch.setattr(dds_env, "DOMAIN_IDS", (5, 6))
    monkeypatch.setattr(dds_env, "LOCK_DIR", tmp_path / "locks")
    monkeypatch.setattr(dds_env, "SHM_DIR", tmp_path / "shm")
    (tmp_path / "shm").mkdir()
    monkeypatch.setattr(dds_env, "_held", {})
    return tmp_path


def test_a_domain_reserved_by_another_process_is_never_drawn(two_ids):
    (two_ids / "locks").mkdir()
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(two_ids / "locks"), "5"], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        for seed in range(20):  # drawn alone, 5 would come up about half of the time
            domain = dds_env.random_domain_id(random.Random(seed))
            assert domain == 6
            dds_env.release_domain_id(domain)
    finally:
        holder.stdin.close()
        holder.wait(30)
    assert dds_env.random_domain_id(random.Random(0)) in (5, 6)  # the holder has gone: both free


def test_a_domain_with_a_fast_dds_port_in_shm_is_skipped(two_ids):
    (two_ids / "shm" / f"fastrtps_port{7400 + 250 * 5}").touch()  # a participant of any code on 5
    for seed in range(20):
        domain = dds_env.random_domain_id(random.Random(seed))
        assert domain == 6
        dds_env.release_domain_id(domain)


def test_reserved_ids_are_not_drawn_twice_until_released(two_ids):
    first = dds_env.random_domain_id(random.Random(1))
    second = dds_env.random_domain_id(random.Random(1))
    assert {first, second} == {5, 6}
    with pytest.raises(RuntimeError, match="every ROS domain id in 5..6 is taken"):
        dds_env.random_domain_id()
    dds_env.release_domain_id(first)
    assert dds_env.random_domain_id(random.Random(2)) == first
