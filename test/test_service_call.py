"""ros/service_call.first_answer: a request whose answer is lost is resent, the earliest answer
wins, and a service that never answers gives None after the timeout (a fake clock: no waiting)."""

from __future__ import annotations

from uge_mpc_ros.ros.service_call import first_answer


class Future:
    def __init__(self, answer=None) -> None:
        self.answer = answer
        self.answered = answer is not None

    def done(self) -> bool:
        return self.answered

    def result(self):
        return self.answer


class FakeService:
    """Answers the request numbered ``answers`` (0-based) and later ones; earlier answers are lost."""

    def __init__(self, lost: int, late: dict[int, float] | None = None) -> None:
        self.lost, self.late = lost, late or {}
        self.now = 0.0
        self.sent: list[float] = []
        self.futures: list[Future] = []

    def clock(self) -> float:
        return self.now

    def send(self) -> Future:
        k = len(self.sent)
        self.sent.append(self.now)
        future = Future()
        future.answer = f"answer {k}"
        self.futures.append(future)
        return future

    def spin(self, seconds: float) -> None:
        assert seconds >= 0.0
        self.now += max(seconds, 1e-3)
        for k, future in enumerate(self.futures):
            if k >= self.lost and self.now - self.sent[k] >= self.late.get(k, 0.1):
                future.answered = True


def test_an_answered_request_is_sent_once():
    service = FakeService(lost=0)
    assert first_answer(service.send, service.spin, timeout=10.0, resend_after=2.0, clock=service.clock) == "answer 0"
    assert len(service.sent) == 1


def test_a_lost_answer_is_resent_after_resend_after_and_the_resent_one_answered():
    service = FakeService(lost=2)
    answer = first_answer(service.send, service.spin, timeout=10.0, resend_after=2.0, clock=service.clock)
    assert answer == "answer 2"
    assert len(service.sent) == 3
    assert service.sent[1] - service.sent[0] >= 2.0 and service.sent[2] - service.sent[1] >= 2.0


def test_a_resend_answered_first_is_returned_and_answers_arriving_together_go_by_sending_order():
    # the first answer takes 2.5 s, the resend (at 2 s) is answered in 0.1 s: the resend's first
    service = FakeService(lost=0, late={0: 2.5, 1: 0.1})
    assert first_answer(service.send, service.spin, timeout=10.0, resend_after=2.0, clock=service.clock) == "answer 1"
    assert len(service.sent) == 2
    # both answered by the same spin: the one sent first
    service = FakeService(lost=0, late={0: 3.0, 1: 1.0})
    service.spin = lambda seconds, s=service: FakeService.spin(s, 1.5 if s.now >= 2.0 else seconds)  # 2.0x -> 3.5x
    assert first_answer(service.send, service.spin, timeout=10.0, resend_after=2.0, clock=service.clock) == "answer 0"
    assert len(service.sent) == 2


def test_a_service_that_never_answers_gives_none_after_the_timeout():
    service = FakeService(lost=10**6)
    assert first_answer(service.send, service.spin, timeout=7.0, resend_after=2.0, clock=service.clock) is None
    assert 7.0 <= service.now <= 7.2
    assert len(service.sent) == 4  # at 0, 2, 4 and 6 s


def test_resend_after_infinity_sends_once():
    service = FakeService(lost=10**6)
    assert first_answer(service.send, service.spin, timeout=5.0, resend_after=float("inf"), clock=service.clock) is None
    assert len(service.sent) == 1
