"""The error of a robot description that cannot be used: it names the file and the key."""

from __future__ import annotations

from gracelang.errors import ParameterError


class RobotError(ParameterError):
    """A robot description (or a file it refers to) is missing, malformed or inconsistent.

    A ParameterError, so `gracec` reports it with exit code 2 and no traceback.
    """

    def __init__(self, message: str):
        super().__init__("robot", "robot description", message)
