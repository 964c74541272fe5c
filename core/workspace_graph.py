"""The visibility graph restricted to a workspace (paper §V-A, §VI): the corners inside it, the edges
lying in it and the query points, with the Dijkstra searches the tours and the cable tracker run
over it.  Inside a workspace every path between two points lies in one homotopy class, so its
shortest paths need no words (:mod:`cablebot.core.motion`).

>>> from shapely.geometry import box
>>> from cablebot.core.environment import Environment
>>> g = workspace_graph(Environment(10, 10), box(0, 0, 10, 10), [(1, 1), (9, 9)])
>>> round(dijkstra(g.adjacency, g.query[0])[g.query[1]], 4)
11.3137
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import shapely

from .environment import Environment
from .errors import CablebotError
from .geometry import Point, as_point
from .visibility import VisibilityGraph

__all__ = ["OutsideWorkspaceError", "WorkspaceGraph", "workspace_graph", "dijkstra", "dijkstra_tree"]

Array = npt.NDArray[np.float64]


class OutsideWorkspaceError(CablebotError):
    """A start, goal, robot or task point lies outside the chosen workspace.

    Parameters
    ----------
    message : str
        Which point lies outside, and where.

    Examples
    --------
    >>> from cablebot.core import WorkspaceMotion, boundary_from_cables, load_level
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> ws.path((40, 40), (100, 150))  # the workspace lies below the square
    Traceback (most recent call last):
        ...
    cablebot.core.workspace_graph.OutsideWorkspaceError: goal (100, 150) is outside the workspace
    """


@dataclass(frozen=True)
class WorkspaceGraph:
    """Vertices inside a workspace and the visibility edges lying in it (``(w, length)`` lists).

    ``query[k]`` is the vertex of the ``k``-th query point given to :func:`workspace_graph`.
    """

    points: tuple[Point, ...]
    adjacency: tuple[tuple[tuple[int, float], ...], ...]
    query: tuple[int, ...]


def workspace_graph(
    env: Environment,
    polygon: shapely.Geometry,
    points: Sequence[Sequence[float]],
    *,
    graph: VisibilityGraph | None = None,
    tolerance: float | None = None,
) -> WorkspaceGraph:
    """The visibility graph restricted to a workspace, with the query ``points`` added (§VI).

    Corners outside the workspace are dropped, and an edge is kept when the workspace (grown by
    ``tolerance``, default ``1e-7`` times the environment's size) covers its segment.  Equal query
    points share one vertex.
    """
    tol = 1e-7 * max(env.width, env.height) if tolerance is None else tolerance
    g = graph if graph is not None else VisibilityGraph(env)
    grown = polygon.buffer(tol)
    shapely.prepare(grown)
    unique: dict[Point, int] = {}
    for p in points:
        unique.setdefault(as_point(p), len(unique))
    with g.temporary_points(list(unique)) as qids:
        pts = np.asarray(g.points, float)
        keep = np.flatnonzero(shapely.covers(grown, shapely.points(pts)))
        new_id = {int(v): k for k, v in enumerate(keep)}
        adj = _inside_edges(g, pts, new_id, grown)
        vids = [new_id.get(v, -1) for v in qids]
    missing = [p for p, v in zip(unique, vids, strict=True) if v < 0]
    if missing:
        listed = ", ".join(f"({x:g}, {y:g})" for x, y in missing)
        raise OutsideWorkspaceError(f"points outside the workspace: {listed}")
    query = tuple(vids[unique[as_point(p)]] for p in points)
    return WorkspaceGraph(tuple(as_point(p) for p in pts[keep]), tuple(tuple(a) for a in adj), query)


def _inside_edges(
    g: VisibilityGraph, pts: Array, new_id: dict[int, int], grown: shapely.Geometry
) -> list[list[tuple[int, float]]]:
    """Adjacency (renumbered by ``new_id``) of the graph's edges that ``grown`` covers."""
    us, ws, ls = [], [], []
    for u in new_id:
        for w, length, _ in g.adjacency[u]:
            if u < w and w in new_id:
                us.append(u)
                ws.append(w)
                ls.append(length)
    adj: list[list[tuple[int, float]]] = [[] for _ in new_id]
    if not us:
        return adj
    ok = shapely.covers(grown, shapely.linestrings(np.stack([pts[us], pts[ws]], axis=1)))
    for u, w, ln, good in zip(us, ws, ls, ok.tolist(), strict=True):
        if good:
            adj[new_id[u]].append((new_id[w], ln))
            adj[new_id[w]].append((new_id[u], ln))
    return adj


def dijkstra_tree(adj: Sequence[Sequence[tuple[int, float]]], source: int) -> tuple[list[float], list[int]]:
    """Distances from ``source`` and each vertex's predecessor (``-1`` at the source/unreached)."""
    dist = [math.inf] * len(adj)
    pred = [-1] * len(adj)
    dist[source] = 0.0
    heap = [(0.0, source)]
    while heap:
        d, v = heapq.heappop(heap)
        if d > dist[v]:
            continue
        for w, ln in adj[v]:
            nd = d + ln
            if nd < dist[w]:
                dist[w] = nd
                pred[w] = v
                heapq.heappush(heap, (nd, w))
    return dist, pred


def dijkstra(adj: Sequence[Sequence[tuple[int, float]]], source: int) -> list[float]:
    """Distances from ``source`` over ``adj`` (``inf`` where unreached)."""
    return dijkstra_tree(adj, source)[0]
