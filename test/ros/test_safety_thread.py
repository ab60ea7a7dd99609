"""The controller's watchdog thread without DDS: it ticks beside a blocked caller, survives a
failing check, calls the summary too, and stops for good."""

import threading
import time

import pytest

from uge_mpc_ros.ros.safety_thread import SafetyThread

TIMEOUT = 10.0  # s; conditions are waited for, never counted against the clock


def _wait(condition, what: str) -> None:
    end = time.monotonic() + TIMEOUT
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.005)


class _Checks:
    def __init__(self, fail_first: int = 0):
        self.ticks = self.summaries = 0
        self.fail_first = fail_first
        self.errors: list[str] = []

    def tick(self):
        self.ticks += 1
        if self.ticks <= self.fail_first:
            raise RuntimeError("publisher gone")

    def summary(self):
        self.summaries += 1


def test_ticks_while_the_starting_thread_is_blocked_and_stops_for_good():
    checks = _Checks()
    safety = SafetyThread(checks.tick, checks.summary, 0.01, 0.05, checks.errors.append)
    blocked = threading.Event()
    safety.start()
    # the "cycle" blocks (like a stalled callback): the ticks must not depend on it
    blocker = threading.Thread(target=blocked.wait, args=(TIMEOUT,))
    blocker.start()
    _wait(lambda: checks.ticks >= 5 and checks.summaries >= 2, "ticks and summaries beside a blocked thread")
    blocked.set()
    blocker.join()
    safety.stop()
    assert not safety.running
    # stopped for good: the loop's thread has ended (a loop still running could tick again; no
    # fixed sleep needed to see that)
    safety._thread.join(TIMEOUT)
    assert not safety._thread.is_alive()
    ticks, summaries = checks.ticks, checks.summaries
    safety.stop()  # a second stop is harmless
    assert (checks.ticks, checks.summaries) == (ticks, summaries)
    assert checks.errors == []


def test_a_failing_check_is_reported_and_the_watchdog_goes_on():
    checks = _Checks(fail_first=2)
    safety = SafetyThread(checks.tick, checks.summary, 0.01, 1.0, checks.errors.append)
    safety.start()
    try:
        _wait(lambda: checks.ticks >= 5, "ticks after two failures")
    finally:
        safety.stop()
    assert len(checks.errors) == 2 and all("watchdog check failed" in e and "publisher gone" in e
                                           for e in checks.errors), checks.errors


def test_errors_after_stop_are_not_reported():
    """During shutdown a tick in progress may hit a destroyed handle: not an error to log."""
    errors: list[str] = []
    entered, release = threading.Event(), threading.Event()
    safety = None

    def tick():
        entered.set()
        release.wait(TIMEOUT)
        raise RuntimeError("InvalidHandle")

    safety = SafetyThread(tick, lambda: None, 0.01, 1.0, errors.append)
    safety.start()
    _wait(entered.is_set, "a tick in progress")
    stopper = threading.Thread(target=safety.stop)
    stopper.start()
    _wait(lambda: not safety.running, "stop requested")
    release.set()
    stopper.join()
    assert errors == []


@pytest.mark.parametrize("period, summary", [(0.0, 1.0), (0.05, -1.0), (float("nan"), 1.0)])
def test_invalid_periods_are_refused(period, summary):
    with pytest.raises(ValueError, match="periods must be positive"):
        SafetyThread(lambda: None, lambda: None, period, summary, lambda _: None)
