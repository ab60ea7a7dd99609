"""A service call that survives an answer lost just after discovery.

Fast DDS drops a service's answer when the server has not matched the client's response reader
within 100 ms (rmw_fastrtps pull requests 390 and 467: "failed to send response ... (timeout)"),
although the client's ``wait_for_service`` has returned: a fresh process (``uge-mpc param``, a
test) on a loaded machine hits it. Resending is the remedy, and it must be harmless: the request
itself when it is idempotent (get, list, describe, set to a value), else a probe without effect
first (an empty ``set_parameters``, a transition no lifecycle state offers). Once one answer has
come back, the server has matched this client's response reader.
"""

from __future__ import annotations

import time
from typing import Any, Callable, Protocol

RESEND_AFTER = 2.0  # s without an answer before the request is sent again


class Answer(Protocol):
    def done(self) -> bool: ...

    def result(self) -> Any: ...


def first_answer(send: Callable[[], Answer], spin: Callable[[float], None], timeout: float,
                 resend_after: float = RESEND_AFTER, clock: Callable[[], float] = time.monotonic) -> Any | None:
    """Call ``send()`` (it sends the request once and returns its future), spinning with
    ``spin(seconds)`` until one of the futures is done; again every ``resend_after`` s without an
    answer. The earliest answer (futures of one client are answered in the order sent), or None
    after ``timeout`` s."""
    futures = [send()]
    start = sent = clock()
    while True:
        for future in futures:
            if future.done():
                return future.result()
        now = clock()
        if now - start >= timeout:
            return None
        if now - sent >= resend_after:
            futures.append(send())
            sent = now
        spin(min(0.05, max(timeout - (now - start), 0.0)))
