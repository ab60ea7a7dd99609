"""A stand-in for an rclpy node where a test hands messages to a listener directly (no DDS): it
records the topics subscribed and the lines logged."""

from __future__ import annotations


class StubLog:
    def __init__(self) -> None:
        self.lines: list[tuple[str, str]] = []

    def info(self, text: str) -> None:
        self.lines.append(("info", text))

    def warning(self, text: str) -> None:
        self.lines.append(("warning", text))


class StubNode:
    def __init__(self) -> None:
        self.log = StubLog()
        self.topics: list[str] = []

    def create_subscription(self, _type, topic, callback, _qos) -> None:
        self.topics.append(topic)

    def get_logger(self) -> StubLog:
        return self.log
