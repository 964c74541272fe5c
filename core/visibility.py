"""The reduced visibility graph of the free space (paper §II-A, DESIGN §4.1).

Vertices are the convex corners of the obstacles (reflex corners never lie on a shortest path),
plus fixed points (anchors) and query points (robot, start, goal, tasks).  Two vertices are
joined when the open segment between them misses the interior of every obstacle: touching an
edge or a corner is allowed, shortcuts across a concave obstacle's pocket are edges, and
contacts are solid: obstacles touching each other or a wall block as one (the rings come from
:mod:`cablebot.core.contacts`; a pinch blocks unless the segment stays in one of its gaps).

Only *bitangent* edges are kept: at an obstacle corner the edge's line must leave both
neighbouring corners on one side.  Every shortest path, in every homotopy class, bends only at
corners where it is tangent, so the reduced graph is exact for the h-augmented search while
being several times smaller.

Visibility is decided with orientation predicates over all obstacle edges at once (numpy).
The predicates are exact for coordinates on a grid (integers or halves); for arbitrary floats
they are the usual double-precision ones.

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
>>> g = VisibilityGraph(env, [(0, 5), (10, 5)])
>>> g.visible((0, 5), (10, 5)), g.visible((0, 4), (10, 4)), g.visible((4, 4), (6, 6))
(False, True, False)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager

import numpy as np

from .contacts import pinch_groups
from .environment import Environment
from .errors import NoPathError
from .freegroup import invert_codes
from .geometry import BoolArray, FloatArray, IntArray, Point, as_point
from .homotopy import segments_codes

__all__ = ["VisibilityGraph", "Edge"]

Edge = tuple[int, float, tuple[int, ...]]
"""``(neighbour, length, codes)``: ``codes`` is the edge's h-signature as signed letter codes."""

_CHUNK = 1 << 21  # matrix entries per block in the vectorised visibility test


_RUN = 32  # ring vertices per pruning box


def _pruning_boxes(rings: Sequence[FloatArray]) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
    """Runs of at most ``_RUN`` consecutive ring vertices and the bounding box of their edges.

    The visibility test prunes segment/edge pairs by these boxes.  Short runs keep the pruning
    sharp on long rings (the walls with the obstacles standing on them form one ring around the
    room, DESIGN §3).  Returns the runs' first vertex, their sizes, and the boxes' corners.
    """
    starts, counts, lo, hi = [], [], [], []
    offset = 0
    for r in rings:
        k = len(r)
        for s in range(0, k, _RUN):
            n = min(_RUN, k - s)
            pts = np.concatenate([r[s : s + n], r[(s + n) % k][None]])  # and the last edge's end
            starts.append(offset + s)
            counts.append(n)
            lo.append(pts.min(axis=0))
            hi.append(pts.max(axis=0))
        offset += k
    return (np.array(starts, int), np.array(counts, int),
            np.array(lo, float).reshape(-1, 2), np.array(hi, float).reshape(-1, 2))


class VisibilityGraph:
    """Reduced visibility graph with cheap insertion of query points (no rebuild).

    ``points`` are fixed extra vertices (the anchors).  Vertex ids: corners first, then the
    fixed points in the given order, then query points.  ``adjacency[v]`` lists
    :data:`Edge` tuples; ``codes`` are the edge's ray crossings (see :mod:`cablebot.core.homotopy`).
    """

    def __init__(self, env: Environment, points: Iterable[Sequence[float]] = ()) -> None:
        self.env = env
        rings = env.blocking_rings
        a = np.concatenate(rings) if rings else np.zeros((0, 2))
        self._pinch, self._n_pinch = pinch_groups(a)
        nxt, prv, start = [], [], 0
        for r in rings:
            k = len(r)
            idx = np.arange(start, start + k)
            nxt.append(np.roll(idx, -1))
            prv.append(np.roll(idx, 1))
            start += k
        self._ring_start, self._ring_count, self._ring_lo, self._ring_hi = _pruning_boxes(rings)
        self._A = a
        self._next = np.concatenate(nxt) if nxt else np.zeros(0, int)
        self._B = a[self._next] if len(a) else a
        self._P = a[np.concatenate(prv)] if prv else a
        self._eout = self._B - self._A
        self._ein = self._P - self._A
        self._convex = (
            (self._A[:, 0] - self._P[:, 0]) * (self._B[:, 1] - self._A[:, 1])
            - (self._A[:, 1] - self._P[:, 1]) * (self._B[:, 0] - self._A[:, 0])
        ) > 0
        corner_ids = np.flatnonzero(self._convex)
        self.points: list[Point] = [as_point(p) for p in a[corner_ids]]
        self.ring_vertex: list[int] = [int(k) for k in corner_ids]
        """For each vertex, its index among the ring vertices, or ``-1`` for a free point."""
        self.n_corners = len(self.points)
        self.adjacency: list[list[Edge]] = [[] for _ in self.points]
        bis = []
        for c in corner_ids.tolist():
            u = self._eout[c] / np.hypot(*self._eout[c]) + self._ein[c] / np.hypot(*self._ein[c])
            bis.append((float(u[0]), float(u[1])))
        self.bisector: list[Point | None] = list(bis)
        """Direction into the obstacle at each corner (``None`` for free points)."""
        self._connect_all(range(self.n_corners))
        for p in points:
            self.add_point(p)
        self.n_fixed = len(self.points)
        self.fixed_degree = [len(a) for a in self.adjacency]
        """Number of edges of each vertex among fixed vertices (they come first in its list)."""
        self.taut_cache: dict[int, list[Edge]] = {}
        """Search cache: for a fixed edge ``u -> v``, the edges leaving ``v`` that stay taut."""

    # ------------------------------------------------------------------ queries
    def __len__(self) -> int:
        return len(self.points)

    @property
    def n_edges(self) -> int:
        return sum(len(a) for a in self.adjacency) // 2

    def visible(self, p: Sequence[float], q: Sequence[float]) -> bool:
        """True when the open segment ``pq`` misses every obstacle interior."""
        if not (self.env.contains_free(as_point(p)) and self.env.contains_free(as_point(q))):
            return False
        P = np.asarray([p], float)
        Q = np.asarray([q], float)
        return not bool(self._blocked(P, Q)[0])

    def find(self, p: Sequence[float]) -> int | None:
        """Vertex id at exactly ``p``, if any (the latest one when several coincide)."""
        pt = as_point(p)
        for v in range(len(self.points) - 1, -1, -1):
            if self.points[v] == pt:
                return v
        return None

    # ------------------------------------------------------------------ insertion
    def add_point(self, p: Sequence[float]) -> int:
        """Add a query vertex and its edges to every visible vertex; returns its id."""
        pt = as_point(p)
        why = self.env.why_not_free(pt)
        if why is not None:
            raise NoPathError(f"point ({pt[0]:g}, {pt[1]:g}) is {why}")
        v = len(self.points)
        self.points.append(pt)
        self.ring_vertex.append(-1)
        self.bisector.append(None)
        self.adjacency.append([])
        self._connect(np.full(v, v), np.arange(v))
        return v

    def truncate(self, n: int) -> None:
        """Remove every vertex with id ``>= n`` (query points added since), and their edges."""
        if n < self.n_fixed:
            raise ValueError("cannot remove corners or fixed points")
        touched = {w for v in range(n, len(self.points)) for w, _, _ in self.adjacency[v] if w < n}
        del self.points[n:], self.ring_vertex[n:], self.bisector[n:], self.adjacency[n:]
        for w in touched:  # later vertices' edges were appended last: they sit at the tail
            adj = self.adjacency[w]
            while adj and adj[-1][0] >= n:
                adj.pop()

    @contextmanager
    def temporary_points(self, points: Iterable[Sequence[float]]) -> Iterator[list[int]]:
        """Add query points for the duration of a ``with`` block."""
        n = len(self.points)
        try:
            yield [self.add_point(p) for p in points]
        finally:
            self.truncate(n)

    # ------------------------------------------------------------------ construction
    def _connect_all(self, ids: Iterable[int]) -> None:
        ids = np.asarray(list(ids), int)
        if len(ids) < 2:
            return
        i, j = np.triu_indices(len(ids), 1)
        self._connect(ids[i], ids[j])

    def _connect(self, i: IntArray, j: IntArray) -> None:
        """Test candidate pairs ``(i[k], j[k])`` and add the visible bitangent ones."""
        pts = np.asarray(self.points, float)
        P, Q = pts[i], pts[j]
        keep = ~np.all(P == Q, axis=1)
        keep &= self._tangent(i, Q - P) & self._tangent(j, P - Q)
        i, j, P, Q = i[keep], j[keep], P[keep], Q[keep]
        ok = ~self._blocked(P, Q)
        i, j, P, Q = i[ok], j[ok], P[ok], Q[ok]
        lengths = np.hypot(*(Q - P).T).tolist()
        codes = segments_codes(P, Q, self.env.reps)
        adj = self.adjacency
        for a, b, ln, c in zip(i.tolist(), j.tolist(), lengths, codes, strict=True):
            adj[a].append((b, ln, c))
            adj[b].append((a, ln, invert_codes(c) if c else c))

    def _tangent(self, ids: IntArray, d: FloatArray) -> BoolArray:
        """At corner endpoints, does the line with direction ``d`` support the corner?"""
        rv = np.asarray(self.ring_vertex, int)[ids]
        out = np.ones(len(ids), bool)
        c = rv >= 0
        if not c.any():
            return out
        k = rv[c]
        dd = d[c]
        s1 = dd[:, 0] * self._eout[k, 1] - dd[:, 1] * self._eout[k, 0]
        s2 = dd[:, 0] * self._ein[k, 1] - dd[:, 1] * self._ein[k, 0]
        out[c] = s1 * s2 >= 0
        return out

    def _inside_cone(self, k: IntArray, t: FloatArray) -> BoolArray:
        """Does direction ``t`` at ring vertex ``k`` point strictly into the obstacle?"""
        c1 = self._eout[k, 0] * t[:, 1] - self._eout[k, 1] * t[:, 0] > 0
        c2 = t[:, 0] * self._ein[k, 1] - t[:, 1] * self._ein[k, 0] > 0
        inside: BoolArray = np.where(self._convex[k], c1 & c2, c1 | c2)
        return inside

    def _at_pinches(self, seg: IntArray, k: IntArray, blocked: BoolArray) -> BoolArray:
        """Where ring vertex ``k`` visits a pinch, the segment is blocked only if every visit
        of that pinch blocks it: a visit's cone is the solid around its own gap (DESIGN §3)."""
        g = self._pinch[k]
        m = g >= 0
        if not m.any():
            return blocked
        key = seg[m] * self._n_pinch + g[m]
        out = blocked.copy()
        out[m] = ~np.isin(key, key[~blocked[m]])
        return out

    def _blocked(self, P: FloatArray, Q: FloatArray) -> BoolArray:
        """For each segment ``P[k] -> Q[k]``, does its relative interior enter an obstacle?

        Segment/ring pairs are first pruned with the ring's bounding box (overlap, and the
        segment's line must not pass strictly beside the box); the surviving segment/edge pairs
        are then tested exactly, as flat arrays.
        """
        m = len(P)
        out = np.zeros(m, bool)
        if len(self._A) == 0 or m == 0:
            return out
        step = max(1, _CHUNK // max(1, len(self._ring_lo)))
        for s in range(0, m, step):
            out[s : s + step] = self._blocked_chunk(P[s : s + step], Q[s : s + step])
        return out

    def _candidate_pairs(self, P: FloatArray, Q: FloatArray) -> tuple[IntArray, IntArray]:
        """``(segment, ring vertex)`` index pairs that may interact (bounding-box pruning)."""
        lo, hi = self._ring_lo, self._ring_hi
        smin, smax = np.minimum(P, Q), np.maximum(P, Q)
        near = (
            (smin[:, None, 0] <= hi[None, :, 0]) & (smax[:, None, 0] >= lo[None, :, 0])
            & (smin[:, None, 1] <= hi[None, :, 1]) & (smax[:, None, 1] >= lo[None, :, 1])
        )
        seg, ring = np.nonzero(near)
        if len(seg) == 0:
            return seg, seg
        d = Q[seg] - P[seg]
        pos = np.zeros(len(seg), bool)
        neg = np.zeros(len(seg), bool)
        for cx, cy in ((lo[ring, 0], lo[ring, 1]), (hi[ring, 0], lo[ring, 1]),
                       (lo[ring, 0], hi[ring, 1]), (hi[ring, 0], hi[ring, 1])):
            o = d[:, 0] * (cy - P[seg, 1]) - d[:, 1] * (cx - P[seg, 0])
            pos |= o >= 0
            neg |= o <= 0
        keep = pos & neg
        seg, ring = seg[keep], ring[keep]
        counts = self._ring_count[ring]
        seg = np.repeat(seg, counts)
        first = np.repeat(self._ring_start[ring] - np.cumsum(counts) + counts, counts)
        k = first + np.arange(len(seg))
        return seg, k

    def _blocked_chunk(self, P: FloatArray, Q: FloatArray) -> BoolArray:
        blocked = np.zeros(len(P), bool)
        seg, k = self._candidate_pairs(P, Q)
        if len(seg) == 0:
            return blocked
        A, B, e = self._A[k], self._B[k], self._eout[k]
        p, q = P[seg], Q[seg]
        d = q - p
        oa: FloatArray = d[:, 0] * (A[:, 1] - p[:, 1]) - d[:, 1] * (A[:, 0] - p[:, 0])
        ob = d[:, 0] * (B[:, 1] - p[:, 1]) - d[:, 1] * (B[:, 0] - p[:, 0])
        sp = e[:, 0] * (p[:, 1] - A[:, 1]) - e[:, 1] * (p[:, 0] - A[:, 0])
        sq = e[:, 0] * (q[:, 1] - A[:, 1]) - e[:, 1] * (q[:, 0] - A[:, 0])
        hit = ((oa * ob) < 0) & ((sp * sq) < 0)
        # Degenerate contacts: a ring vertex on the open segment, or an endpoint on a vertex/edge.
        dot = (A[:, 0] - p[:, 0]) * d[:, 0] + (A[:, 1] - p[:, 1]) * d[:, 1]
        dd = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
        on = np.flatnonzero((oa == 0) & (dot > 0) & (dot < dd))
        if len(on):
            t = d[on]
            cone = self._inside_cone(k[on], t) | self._inside_cone(k[on], -t)
            hit[on] |= self._at_pinches(seg[on], k[on], cone)
        ee = e[:, 0] * e[:, 0] + e[:, 1] * e[:, 1]
        for end, sign, side in ((p, 1.0, sp), (q, -1.0, sq)):
            at = np.flatnonzero((A[:, 0] == end[:, 0]) & (A[:, 1] == end[:, 1]))
            if len(at):
                hit[at] |= self._at_pinches(seg[at], k[at], self._inside_cone(k[at], sign * d[at]))
            along = (end[:, 0] - A[:, 0]) * e[:, 0] + (end[:, 1] - A[:, 1]) * e[:, 1]
            mid = np.flatnonzero((side == 0) & (along > 0) & (along < ee))
            if len(mid):
                t = sign * d[mid]
                hit[mid] |= e[mid, 0] * t[:, 1] - e[mid, 1] * t[:, 0] > 0
        blocked[seg[hit]] = True
        return blocked
