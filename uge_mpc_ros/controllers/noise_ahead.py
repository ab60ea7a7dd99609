"""Standard normals drawn ahead on a helper thread, in the generator's own order (issue 13).

With kernel threads, UGE-MPC's noise draw (numpy's ziggurat, ~13 % of a step at 2048) is the
largest piece of serial work left. ``Generator.standard_normal`` fills an array one variate at a
time from the bit stream and carries nothing between calls, so n variates taken from a buffer
drawn ahead in chunks are exactly the n variates a call of size n would have returned: the same
numbers, drawn earlier, on a helper thread (numpy releases the GIL while it fills) while the
calling thread runs the kernels. The read-ahead is bounded by what the caller schedules.
"""

from __future__ import annotations

import os
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np

_pool: ThreadPoolExecutor | None = None
_pool_pid: int | None = None


def _executor() -> ThreadPoolExecutor:
    """One helper thread per process (a pool does not survive fork(): a forked child makes its own)."""
    global _pool, _pool_pid
    if _pool is None or _pool_pid != os.getpid():
        _pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="uge-noise-ahead")
        _pool_pid = os.getpid()
    return _pool


class NoiseAhead:
    """A read-ahead buffer over one generator's standard normal stream. While chunks are pending,
    only this object may draw from ``rng``."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._chunks: deque[Future] = deque()  # 1-D draws, in stream order
        self._current = np.empty(0)
        self._pos = 0

    def schedule(self, counts: list[int]) -> None:
        """Draw chunks of these sizes next, in order, on the helper thread."""
        pool = _executor()
        for count in counts:
            if count > 0:
                self._chunks.append(pool.submit(self.rng.standard_normal, int(count)))

    def idle(self) -> bool:
        """Nothing drawn ahead is left: taking draws directly from the generator."""
        return not self._chunks and self._pos == len(self._current)

    def take(self, count: int) -> np.ndarray:
        """The next ``count`` variates of the stream (1-D)."""
        if self.idle():
            return self.rng.standard_normal(count)
        if self._pos == len(self._current) and self._chunks:
            self._current, self._pos = self._chunks.popleft().result(), 0
        if self._pos == 0 and len(self._current) == count:  # the scheduled chunk itself: no copy
            out, self._current = self._current, np.empty(0)
            return out
        out = np.empty(count)
        filled = 0
        while filled < count:
            if self._pos == len(self._current):
                if not self._chunks:
                    out[filled:] = self.rng.standard_normal(count - filled)
                    return out
                self._current, self._pos = self._chunks.popleft().result(), 0
            k = min(count - filled, len(self._current) - self._pos)
            out[filled:filled + k] = self._current[self._pos:self._pos + k]
            filled += k
            self._pos += k
        return out
