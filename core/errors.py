"""Exception types of the planner. Every error a user can cause derives from :class:`CablebotError`."""

from __future__ import annotations

__all__ = ["CablebotError", "InvalidLevelError", "NoPathError", "InvalidWordError"]


class CablebotError(Exception):
    """Base class of every error raised on purpose by cablebot.

    Parameters
    ----------
    message : str
        What went wrong, the exception's text.

    Examples
    --------
    >>> from cablebot.core import CablebotError, load_level
    >>> try:
    ...     load_level("no-such-level")
    ... except CablebotError as exc:
    ...     print(type(exc).__name__, isinstance(exc, ValueError))
    InvalidLevelError True
    """


class InvalidLevelError(CablebotError, ValueError):
    """A level (or environment) is malformed; ``field`` names where, ``reason`` says why.

    Parameters
    ----------
    field : str
        Where: the level field (``"anchors"``, ``"cables[0][2]"``; ``""`` for the file as a whole).
    reason : str
        Why it is malformed; the message is ``"field: reason"`` (``reason`` alone when ``field`` is empty).

    Examples
    --------
    >>> from cablebot.core import InvalidLevelError, check_anchors, load_level
    >>> load_level("no-such-level")
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidLevelError: no level file or built-in level named 'no-such-level' (built-in levels: ...)
    >>> try:
    ...     check_anchors([(0, 0)])
    ... except InvalidLevelError as exc:
    ...     print(exc.field, "|", exc.reason)
    anchors | a workspace needs at least two anchors, got 1
    """

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}" if field else reason)


class InvalidWordError(CablebotError, ValueError):
    """A word could not be parsed or names an unknown obstacle.

    Parameters
    ----------
    message : str
        What cannot be read, or the unknown obstacle.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, Word
    >>> Word.parse("a b^x")
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidWordError: cannot read 'b^x' in a word: use forms like 'a b^-1' or '(empty)'
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> Word.parse("a z").codes(env.index)
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidWordError: word a z names unknown obstacle 'z'
    """


class NoPathError(CablebotError):
    """No path exists for the request (disconnected free space, point inside an obstacle, ...).

    Parameters
    ----------
    message : str
        Why there is no path.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph, shortest_in_class, shortest_path
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> shortest_path(VisibilityGraph(env), (1, 1), (5, 5))
    Traceback (most recent call last):
        ...
    cablebot.core.errors.NoPathError: point (5, 5) is inside obstacle a
    >>> shortest_in_class(VisibilityGraph(env), (1, 1), (9, 1), "a", limit=10)
    Traceback (most recent call last):
        ...
    cablebot.core.errors.NoPathError: no path in class a within length 10
    """
