"""The length limit L of the workspace enumeration (§III-F): one rule for every caller.

Alg. 1 and 2 list the valid boundaries of total length at most L, and nothing else bounds the
work, so L is never guessed: a level states it (``"limit"``) or the caller passes one, and a
level with neither is refused by :func:`require_limit`.  When no valid workspace exists within
L, :func:`shortest_valid_length` finds the length that would admit one, so the refusal can say
what to ask for instead.

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(200, 200, (Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100)),))
>>> round(shortest_valid_length(env, [(0, 0), (0, 200), (200, 200), (200, 0)]), 2)  # one side dips under the square
928.44
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from .enumeration import Budget, enumerate_workspaces
from .environment import Environment
from .errors import InvalidLevelError
from .rig import check_anchors
from .search import shortest_path
from .visibility import VisibilityGraph

__all__ = ["require_limit", "shortest_valid_length", "limit_hint", "GROWTH", "SEARCH_SECONDS"]

GROWTH = 1.25
"""Each try of :func:`shortest_valid_length` raises the limit by this factor."""
SEARCH_SECONDS = 5.0
"""Wall-clock budget of :func:`shortest_valid_length` (a hint must not cost more than the request)."""


def shortest_valid_length(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    *,
    tries: int = 12,
    seconds: float = SEARCH_SECONDS,
) -> float | None:
    """The length of the shortest valid workspace boundary, or ``None`` if none is found in time.

    Every side is at least the plain shortest path between its two anchors, so their sum
    ``L0`` bounds every boundary from below; the enumeration then runs at ``L0``,
    ``1.25 L0``, ... (exact at each limit) until some valid boundary appears.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches, in order along the boundary (at least two).
    tries : int
        How many limits to try before giving up (the last is ``L0 * 1.25 ** (tries - 1)``).
    seconds : float
        Wall-clock budget for all tries together.

    Returns
    -------
    float or None
        The shortest valid boundary's length; ``None`` when none was found within the tries
        and the time.

    Raises
    ------
    InvalidLevelError
        Fewer than two anchors, or an anchor off the walls.

    Examples
    --------
    >>> from cablebot.core import load_level, shortest_valid_length
    >>> level = load_level("one-square")
    >>> round(shortest_valid_length(level.environment, level.anchors), 3)
    928.444
    >>> shortest_valid_length(level.environment, level.anchors, tries=1) is None  # L0 = 800 admits none
    True
    """
    pts = check_anchors(anchors)
    g = VisibilityGraph(env, pts)
    n = len(pts)
    low = sum(shortest_path(g, g.n_corners + i, g.n_corners + (i + 1) % n).length for i in range(n))
    if not math.isfinite(low):
        return None
    budget = Budget(seconds=seconds)
    limit = low * (1 + 1e-9)
    for _ in range(tries):
        run = enumerate_workspaces(env, pts, limit, graph=g, budget=budget)
        if run.workspaces:
            return min(b.length for b in run.workspaces)
        if not run.complete:
            return None
        limit *= GROWTH
    return None


def limit_hint(env: Environment, anchors: Sequence[Sequence[float]]) -> str:
    """``the shortest valid workspace is 812.43 long (--limit 813)``, or what is known when none is found.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches.

    Returns
    -------
    str
        The hint, with ``--limit`` rounded up.

    Examples
    --------
    >>> from cablebot.core import limit_hint, load_level
    >>> level = load_level("one-square")
    >>> limit_hint(level.environment, level.anchors)
    'the shortest valid workspace is 928.44 long (--limit 929)'
    """
    best = shortest_valid_length(env, anchors)
    if best is None:
        return f"no valid workspace was found within {SEARCH_SECONDS:g} s of searching"
    return f"the shortest valid workspace is {best:.2f} long (--limit {math.ceil(best + 1e-6):d})"


def require_limit(level: Any, limit: float | None = None) -> float:
    """The limit to enumerate with: ``limit``, else the level's ``"limit"``; a level with neither is refused.

    Parameters
    ----------
    level : Level
        The scene.
    limit : float, optional
        The caller's limit (``--limit L``), which wins over the level's.

    Returns
    -------
    float
        The limit L.

    Raises
    ------
    InvalidLevelError
        Neither is given; the message says how long the shortest valid workspace is.

    Examples
    --------
    >>> import dataclasses
    >>> from cablebot.core import load_level, require_limit
    >>> level = load_level("one-square")
    >>> require_limit(level), require_limit(level, 950)
    (1000.0, 950.0)
    >>> require_limit(dataclasses.replace(level, limit=None))
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidLevelError: limit: level 'one-square' sets no length limit: give one with
    --limit L; the shortest valid workspace is 928.44 long (--limit 929)
    """
    if limit is not None:
        return float(limit)
    if level.limit is not None:
        return float(level.limit)
    raise InvalidLevelError("limit", f"level {level.name!r} sets no length limit: give one with --limit L; "
                            f"{limit_hint(level.environment, level.anchors)}")
