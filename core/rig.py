"""The rig's anchors checked and placed in the visibility graph, shared by the workspace searches (§II-A, §III-H).

Both the reference pair search (:mod:`cablebot.core.workspace`) and the fast enumeration
(:mod:`cablebot.core.enumeration`) start here: the anchors as points (at least two, no two
neighbours coinciding), the graph built with them, and their vertex ids.

>>> from cablebot.core.environment import Environment
>>> check_anchors([(0, 0), (10, 0)])
[(0.0, 0.0), (10.0, 0.0)]
>>> g = rig_graph(Environment(10, 10), [(0, 0), (10, 0)])
>>> len(anchor_ids(g, [(0, 0), (10, 0)]))
2
"""

from __future__ import annotations

from collections.abc import Sequence

from .environment import Environment
from .errors import CablebotError, InvalidLevelError, NoPathError
from .geometry import Point, as_point
from .visibility import VisibilityGraph

__all__ = ["WorkspaceError", "anchor_ids", "check_anchors", "rig_graph"]


class WorkspaceError(CablebotError):
    """A workspace request that cannot be served (bad anchors, cables or limit).

    Parameters
    ----------
    message : str
        What cannot be served, and why.

    Examples
    --------
    >>> from cablebot.core import Environment, anchor_ids, rig_graph
    >>> g = rig_graph(Environment(10, 10), [(0, 0), (10, 10)])
    >>> anchor_ids(g, [(0, 0), (10, 0)])
    Traceback (most recent call last):
        ...
    cablebot.core.rig.WorkspaceError: anchor (10, 0) is not a free vertex of the graph; build it with the anchors
    """


def check_anchors(anchors: Sequence[Sequence[float]]) -> list[Point]:
    """The anchors as points, or :class:`InvalidLevelError` when there are fewer than two.

    Parameters
    ----------
    anchors : sequence of (float, float)
        The winches, in order along the walls.

    Returns
    -------
    list of Point
        The anchors as float pairs.

    Raises
    ------
    InvalidLevelError
        Fewer than two anchors, or two neighbours at the same point.

    Examples
    --------
    >>> from cablebot.core import check_anchors
    >>> check_anchors([(0, 0), (0, 10), (10, 10)])
    [(0.0, 0.0), (0.0, 10.0), (10.0, 10.0)]
    >>> check_anchors([(0, 0), (0, 0), (10, 10)])
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidLevelError: anchors: anchors 0 and 1 coincide at (0.0, 0.0)
    """
    pts = [as_point(a) for a in anchors]
    if not pts:
        raise InvalidLevelError("anchors", "the level has no anchors; a workspace needs at least two")
    if len(pts) < 2:
        raise InvalidLevelError("anchors", f"a workspace needs at least two anchors, got {len(pts)}")
    for i, p in enumerate(pts):
        if p == pts[(i + 1) % len(pts)]:
            raise InvalidLevelError("anchors", f"anchors {i} and {(i + 1) % len(pts)} coincide at {p}")
    return pts


def anchor_ids(g: VisibilityGraph, anchors: Sequence[Point]) -> list[int]:
    """The graph vertices of the anchors (each must be a free vertex the graph was built with).

    Parameters
    ----------
    g : VisibilityGraph
        A graph built with ``anchors`` as free vertices.
    anchors : sequence of (float, float)
        The winches.

    Returns
    -------
    list of int
        The vertex id of each anchor, in order.

    Raises
    ------
    WorkspaceError
        An anchor is not a free vertex of ``g``.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, anchor_ids, rig_graph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g = rig_graph(env, [(0, 0), (10, 10)])
    >>> g.n_corners, anchor_ids(g, [(0, 0), (10, 10)]), anchor_ids(g, [(10, 10)])
    (4, [4, 5], [5])
    """
    ids = []
    for a in anchors:
        v = g.find(a)
        if v is None or g.bisector[v] is not None:
            raise WorkspaceError(f"anchor {a} is not a free vertex of the graph; build it with the anchors")
        ids.append(v)
    return ids


def rig_graph(env: Environment, anchors: Sequence[Point], graph: VisibilityGraph | None = None) -> VisibilityGraph:
    """``graph``, or the visibility graph of ``env`` with the anchors as free vertices (§II-A).

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches.
    graph : VisibilityGraph, optional
        Returned as it is when given.

    Returns
    -------
    VisibilityGraph
        The graph with the anchors.

    Raises
    ------
    InvalidLevelError
        An anchor lies outside the free space.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, rig_graph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g = rig_graph(env, [(0, 0), (10, 10)])
    >>> len(g), g.points[g.n_corners:], rig_graph(env, [(0, 0), (10, 10)], g) is g
    (6, [(0.0, 0.0), (10.0, 10.0)], True)
    >>> rig_graph(env, [(0, 0), (5, 5)])
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidLevelError: anchors: an anchor is outside the free space:
    point (5, 5) is inside obstacle a
    """
    if graph is not None:
        return graph
    try:
        return VisibilityGraph(env, anchors)
    except NoPathError as exc:
        raise InvalidLevelError("anchors", f"an anchor is outside the free space: {exc}") from None
