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
    """A workspace request that cannot be served (bad anchors, cables or limit)."""


def check_anchors(anchors: Sequence[Sequence[float]]) -> list[Point]:
    """The anchors as points, or :class:`InvalidLevelError` when there are fewer than two."""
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
    """The graph vertices of the anchors (each must be a free vertex the graph was built with)."""
    ids = []
    for a in anchors:
        v = g.find(a)
        if v is None or g.bisector[v] is not None:
            raise WorkspaceError(f"anchor {a} is not a free vertex of the graph; build it with the anchors")
        ids.append(v)
    return ids


def rig_graph(env: Environment, anchors: Sequence[Point], graph: VisibilityGraph | None = None) -> VisibilityGraph:
    """``graph``, or the visibility graph of ``env`` with the anchors as free vertices (§II-A)."""
    if graph is not None:
        return graph
    try:
        return VisibilityGraph(env, anchors)
    except NoPathError as exc:
        raise InvalidLevelError("anchors", f"an anchor is outside the free space: {exc}") from None
