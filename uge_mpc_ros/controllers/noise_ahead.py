"""Standard normals drawn ahead on a helper thread, in the generator's own order (issue 13).

With kernel threads, UGE-MPC's noise draw (numpy's ziggurat, ~13 % of a step at 2048) is the
largest piece of serial work left. ``Generator.standard_normal`` fills an array one variate at a
time from the bit stream and carries nothing between calls, so n variates taken from a buffer
drawn ahead in chunks are exactly the n variates a call of size n would have returned: the same
numbers, drawn earlier, on a helper thread (numpy releases the GIL while it fills) while the
calling thread runs the kernels. The read-ahead is bounded by what the caller schedules.

The calling thread never waits for queued work: a take that finds its chunk not drawn yet
withdraws the chunks the helper has not started (newest first, so what the helper draws stays a
prefix of the stream) and draws their share itself; it waits only for the chunk being drawn. A
fork waits for the helper's queue first (``os.register_at_fork``), so a child inherits finished
chunks and a generator that no thread holds.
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


def _drain_before_fork() -> None:
    """Wait until the helper has drawn everything queued (its queue is FIFO: a no-op after it)."""
    if _pool is not None and _pool_pid == os.getpid():
        try:
            _pool.submit(int).result()
        except RuntimeError:  # the interpreter is shutting down: the pool takes no work, has none left
            pass


os.register_at_fork(before=_drain_before_fork)


class NoiseAhead:
    """A read-ahead buffer over one generator's standard normal stream. While chunks are pending,
    only this object may draw from ``rng``."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._chunks: deque[Future] = deque()  # 1-D draws, in stream order
        self._current = np.empty(0)
        self._pos = 0

    def schedule(self, counts: list[int], here: int = 0) -> None:
        """Draw chunks of these sizes next, in order: the first ``here`` on the calling thread now
        (what will be wanted before the helper could have woken up), the rest on the helper."""
        pool = _executor()
        for i, count in enumerate(counts):
            if count > 0:
                if i < here:
                    drawn: Future = Future()
                    drawn.set_result(self.rng.standard_normal(int(count)))
                    self._chunks.append(drawn)
                else:
                    self._chunks.append(pool.submit(self.rng.standard_normal, int(count)))

    def idle(self) -> bool:
        """Nothing drawn ahead is left: taking draws directly from the generator."""
        return not self._chunks and self._pos == len(self._current)

    def take(self, count: int) -> np.ndarray:
        """The next ``count`` variates of the stream (1-D)."""
        if self.idle():
            return self.rng.standard_normal(count)
        if self._pos == len(self._current) and self._chunks:
            self._current, self._pos = self._next_chunk(), 0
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
                self._current, self._pos = self._next_chunk(), 0
            k = min(count - filled, len(self._current) - self._pos)
            out[filled:filled + k] = self._current[self._pos:self._pos + k]
            filled += k
            self._pos += k
        return out

    def _next_chunk(self) -> np.ndarray:
        """The oldest pending chunk, drawn. If the helper has not finished it, the chunks it has not
        started are withdrawn (newest first: the helper then draws none after a withdrawn one); the
        caller draws their variates from the generator directly, after the rest, in the same order.
        Empty when every chunk was withdrawn."""
        if not self._chunks[0].done():
            while self._chunks and self._chunks[-1].cancel():
                self._chunks.pop()
        return self._chunks.popleft().result() if self._chunks else np.empty(0)
