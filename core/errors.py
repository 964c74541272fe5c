"""Exception types of the planner. Every error a user can cause derives from :class:`CablebotError`."""

from __future__ import annotations

__all__ = ["CablebotError", "InvalidLevelError", "NoPathError", "InvalidWordError"]


class CablebotError(Exception):
    """Base class of every error raised on purpose by cablebot."""


class InvalidLevelError(CablebotError, ValueError):
    """A level (or environment) is malformed; ``field`` names where, ``reason`` says why."""

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}" if field else reason)


class InvalidWordError(CablebotError, ValueError):
    """A word could not be parsed or names an unknown obstacle."""


class NoPathError(CablebotError):
    """No path exists for the request (disconnected free space, point inside an obstacle, ...)."""
