"""Keep freed heap memory in the process (glibc's malloc), so a control step's large temporaries
do not fault their pages in again every step.

glibc serves allocations above its mmap threshold (128 KiB, raised dynamically up to the largest
block freed) with fresh mappings, and returns free memory at the top of the heap above its trim
threshold to the kernel. A UGE-MPC step at 2048 allocates and frees ~13 MB of arrays (noise,
rollouts, covariances of every iteration's candidates, cost terms): 1,200 page faults a step,
~3.5 ms of its ~26 ms of CPU time (docs/performance.md). With both thresholds fixed high, freed
blocks are reused from the heap; the process keeps its peak heap (tens of MB) instead.
No result changes: only where numpy's buffers live. ``UGE_MPC_KEEP_HEAP=0`` leaves malloc as it
is; so do ``MALLOC_MMAP_THRESHOLD_`` / ``MALLOC_TRIM_THRESHOLD_`` set in the environment.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os

M_TRIM_THRESHOLD = -1  # mallopt parameters (glibc malloc.h)
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 32 << 20  # glibc's largest allowed on 64 bit: blocks below it come from the heap
TRIM_THRESHOLD = 256 << 20  # free memory at the heap's top kept up to this much

_state: bool | None = None  # None: not tried yet


def keep_freed_memory() -> bool:
    """Fix malloc's thresholds once per process; True if they are set (glibc, not disabled)."""
    global _state
    if _state is not None:
        return _state
    _state = False
    if os.environ.get("UGE_MPC_KEEP_HEAP", "1").strip().lower() in ("0", "false", "no", "off"):
        return _state
    if "MALLOC_MMAP_THRESHOLD_" in os.environ or "MALLOC_TRIM_THRESHOLD_" in os.environ:
        return _state  # the environment's own malloc settings are kept
    try:
        mallopt = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").mallopt
    except (OSError, AttributeError):  # not glibc: nothing to do
        return _state
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    _state = mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1 and mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
    return _state
