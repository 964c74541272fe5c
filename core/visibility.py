"""The reduced visibility graph of the free space (paper §II-A, docs/design.md §4.1).

Vertices are the convex corners of the obstacles (reflex corners never lie on a shortest path),
plus fixed points (anchors) and query points (robot, start, goal, tasks).  Two vertices are
joined when the open segment between them misses the interior of every obstacle: touching an
edge or a corner is allowed, shortcuts across a concave obstacle's pocket are edges, and
obstacles that share an edge act as one solid block (we test against their union).

Only *bitangent* edges are kept: at an obstacle corner the edge's line must leave both
neighbouring corners on one side.  Every shortest path, in every homotopy class, bends only at
corners where it is tangent, so the reduced graph is exact for the h-augmented search while
being several times smaller.

Visibility is decided with orientation predicates (numpy, many segment/edge pairs at once).
The predicates are exact for coordinates on a grid (integers or halves); for arbitrary floats
they are the usual double-precision ones.  The build takes the corner pairs a block of rows at a
time, keeps the bitangent ones, drops those that an occlusion horizon shows blocked (a corner's
near obstacles hide whole sectors of directions beyond some distance: :mod:`.occlusion`, three
in four of the candidates at 1,000 obstacles), and walks each remaining pair through a grid
of obstacle edges from one end, stopping at the first edge it enters: memory stays bounded by
the block (about 330 MB at 1,000 obstacles), and a blocked pair costs the cells up to its first
obstacle rather than every obstacle its line passes.  ``method="reference"`` keeps the original
build (every pair against every ring whose box its line crosses) for comparison.

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
>>> g = VisibilityGraph(env, [(0, 5), (10, 5)])
>>> g.visible((0, 5), (10, 5)), g.visible((0, 4), (10, 4)), g.visible((4, 4), (6, 6))
(False, True, False)
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager

import numpy as np

from .contacts import pinch_groups
from .environment import Environment
from .errors import NoPathError
from .geometry import BoolArray, FloatArray, IntArray, Point, as_point
from .homotopy import segments_codes_both
from .occlusion import beyond_horizon, convex_pieces, horizons

__all__ = ["VisibilityGraph", "Edge", "METHODS"]

Edge = tuple[int, float, tuple[int, ...]]
"""``(neighbour, length, codes)``: ``codes`` is the edge's h-signature as signed letter codes."""
Hits = Callable[[IntArray, IntArray, tuple[FloatArray, FloatArray] | None], BoolArray]
"""``hits(segments, ring edges, their side tests or None)``: does each segment enter across the edge?"""

_CHUNK = 1 << 21  # matrix entries per block in the vectorised visibility test
_PAIRS = 1 << 18  # candidate vertex pairs per block of the build (bounds its memory)
_WALK = 1 << 16  # segments walked through the edge grid at once
_HORIZONS = 1000  # corners from which occlusion horizons pay for their cost (measured: 800-1,000)
METHODS = ("grid", "reference")
"""``grid``: segments walk an edge grid and stop at the first hit (default); ``reference``: every
segment against every ring whose bounding box its line crosses (the original build)."""


_RUN = 32  # ring vertices per pruning box


def _pruning_boxes(rings: Sequence[FloatArray]) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
    """Runs of at most ``_RUN`` consecutive ring vertices and the bounding box of their edges.

    The visibility test prunes segment/edge pairs by these boxes.  Short runs keep the pruning
    sharp on long rings (the walls with the obstacles standing on them form one ring around the
    room, docs/design.md §3).  Returns the runs' first vertex, their sizes, and the boxes' corners.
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


def _supports(dx: FloatArray, dy: FloatArray, eout: FloatArray, ein: FloatArray) -> BoolArray:
    """Does the line of direction ``(dx, dy)`` leave both corner edges on one side (tangent)?"""
    ok: BoolArray = (dx * eout[..., 1] - dy * eout[..., 0]) * (dx * ein[..., 1] - dy * ein[..., 0]) >= 0
    return ok


class _EdgeGrid:
    """Ring edges bucketed by the square cells that their bounding boxes, grown by a hair, overlap.

    A segment is tested cell by cell from its start (the traversal of Amanatides & Woo, 1987)
    against the edges of each cell it passes, and leaves the walk at its first hit: most candidate
    segments of a cluttered scene are blocked near an end, so they cost a few cells, not a scan
    of every obstacle their line crosses.  The grown boxes make the cell sequence's rounding
    harmless: a segment only misses a cell it touches at a corner, and any edge through that
    corner is listed in every cell around it.
    """

    def __init__(
        self, A: FloatArray, B: FloatArray, ring: IntArray, pinch: IntArray, lo: FloatArray, hi: FloatArray,
        per_cell: float = 2.0,
    ) -> None:
        self.ring, self.pinch = ring, pinch
        by_group = np.argsort(pinch, kind="stable")
        self.visits = by_group[pinch[by_group] >= 0]  # ring vertices at each pinch, grouped
        self.visit_start = np.searchsorted(pinch[self.visits], np.arange(int(pinch.max(initial=-1)) + 2))
        self.ax, self.ay, self.bx, self.by = A[:, 0].copy(), A[:, 1].copy(), B[:, 0].copy(), B[:, 1].copy()
        span = np.maximum(hi - lo, 1e-9)
        side = math.sqrt(float(span[0] * span[1]) * per_cell / max(1, len(A)))
        self.lo, self.side = lo, side
        self.shape = np.maximum(np.ceil(span / side).astype(np.int64), 1)
        grow = 1e-9 * float(span.max())
        first = self._cell(np.minimum(A, B) - grow)
        last = self._cell(np.maximum(A, B) + grow)
        ncell = last - first + 1
        count = ncell[:, 0] * ncell[:, 1]
        edge = np.repeat(np.arange(len(A)), count)
        local = np.arange(len(edge)) - np.repeat(np.cumsum(count) - count, count)
        cx = first[edge, 0] + local // ncell[edge, 1]
        cy = first[edge, 1] + local % ncell[edge, 1]
        cell = cx * self.shape[1] + cy
        order = np.argsort(cell, kind="stable")
        self.edges = edge[order]
        self.start = np.searchsorted(cell[order], np.arange(self.shape[0] * self.shape[1] + 1))
        self.count = np.diff(self.start)

    def _whole_pinches(self, who: IntArray, k: IntArray) -> tuple[IntArray, IntArray]:
        """The pairs, with every visit of a pinch that one of them visits (for the same segment).

        A pinch blocks only if all its visits do (docs/design.md §3), but a cell near it may list only
        the visits whose edges reach into that cell.
        """
        g = self.pinch[k]
        m = g >= 0
        if not m.any():
            return who, k
        n_groups = len(self.visit_start) - 1
        key = np.unique(who[m] * n_groups + g[m])
        wg, gg = key // n_groups, key % n_groups
        cnt = self.visit_start[gg + 1] - self.visit_start[gg]
        first = np.repeat(self.visit_start[gg] - np.cumsum(cnt) + cnt, cnt)
        visits = self.visits[first + np.arange(int(cnt.sum()))]
        return np.concatenate([who[~m], np.repeat(wg, cnt)]), np.concatenate([k[~m], visits])

    def _cell(self, xy: FloatArray) -> IntArray:
        return np.clip(np.floor((xy - self.lo) / self.side).astype(np.int64), 0, self.shape - 1)

    def blocked(
        self, P: FloatArray, Q: FloatArray, hits: Hits, skip: IntArray) -> BoolArray:
        """For each segment ``P[k] -> Q[k]``: does ``hits(segments, edges)`` hold for an edge on its way?

        ``skip[k]`` (shape ``(m, 2)``) names rings whose edges segment ``k`` need not be tested
        against (``-1``: none): convex rings supported at the segment's end corners.
        """
        blocked = np.zeros(len(P), bool)
        ny = int(self.shape[1])
        at, end = self._cell(P), self._cell(Q)
        d = (Q - P) / self.side
        rem = np.abs(end - at)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1 / np.abs(d)
            border = at + (d > 0)
            tmax = np.where(rem > 0, np.abs(border - (P - self.lo) / self.side) * inv, np.inf)
        # one flat array per quantity, cheap to compress; integers (segment, cell id, steps left, cell
        # steps, skipped rings) apart from floats (next border crossing, its increment) so each keeps its dtype
        ints: list[IntArray] = [np.arange(len(P)), at[:, 0] * ny + at[:, 1], rem[:, 0], rem[:, 1],
                                np.sign(d[:, 0]).astype(np.intp) * ny, np.sign(d[:, 1]).astype(np.intp),
                                skip[:, 0], skip[:, 1]]
        floats: list[FloatArray] = [tmax[:, 0], tmax[:, 1], inv[:, 0], inv[:, 1]]
        px, py = P[:, 0], P[:, 1]
        dx, dy = Q[:, 0] - px, Q[:, 1] - py
        while len(ints[0]):
            seg, cell, rx, ry, sx, sy, s0, s1 = ints
            n = self.count[cell]
            keep = (rx > 0) | (ry > 0)
            who = np.repeat(np.arange(len(seg)), n)
            if len(who):
                k = self.edges[np.repeat(self.start[cell] - np.cumsum(n) + n, n) + np.arange(len(who))]
                # an edge with both ends strictly on one side of the segment's line cannot matter
                w = seg[who]
                wx, wy, wdx, wdy = px[w], py[w], dx[w], dy[w]
                oa = wdx * (self.ay[k] - wy) - wdy * (self.ax[k] - wx)
                ob = wdx * (self.by[k] - wy) - wdy * (self.bx[k] - wx)
                near = np.flatnonzero(oa * ob <= 0)
                r, w = self.ring[k[near]], who[near]
                test = near[(r != s0[w]) & (r != s1[w])]
                if (self.pinch[k[test]] >= 0).any():
                    ws, ks = self._whole_pinches(who[test], k[test])
                    hit = ws[hits(seg[ws], ks, None)]
                else:  # the side tests above are the exact test's first step: hand them on
                    hit = who[test][hits(seg[who[test]], k[test], (oa[test], ob[test]))]
                blocked[seg[hit]] = True
                keep[hit] = False
            ints = [a[keep] for a in ints]
            floats = [a[keep] for a in floats]
            seg, cell, rx, ry, sx, sy, s0, s1 = ints
            tx, ty, ix, iy = floats
            xstep = (rx > 0) & ((ry == 0) | (tx <= ty))
            ystep = ~xstep
            cell += np.where(xstep, sx, sy)
            rx -= xstep
            ry -= ystep
            tx += np.where(xstep, ix, 0.0)
            ty += np.where(ystep, iy, 0.0)
        return blocked


class VisibilityGraph:
    """Reduced visibility graph with cheap insertion of query points (no rebuild).

    ``points`` are fixed extra vertices (the anchors).  Vertex ids: corners first, then the
    fixed points in the given order, then query points.  ``adjacency[v]`` lists
    :data:`Edge` tuples; ``codes`` are the edge's ray crossings (see :mod:`cablebot.core.homotopy`).

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    points : iterable of (float, float)
        Fixed extra vertices (the anchors), numbered after the corners in the given order.
    method : {"grid", "reference"}
        How the edges are built (:data:`METHODS`).

    Raises
    ------
    ValueError
        ``method`` is unknown.
    NoPathError
        A fixed point is not free (outside the room, inside an obstacle or on a contact).

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g = VisibilityGraph(env, [(0, 5), (10, 5)])  # four corners, then the two fixed points
    >>> g.n_corners, len(g), g.n_edges, g.find((10, 5))
    (4, 6, 8, 5)
    >>> v = g.add_point((5, 9)); [w for w, _, _ in g.adjacency[v]]  # sees the top corners and both anchors
    [2, 3, 4, 5]
    >>> g.truncate(g.n_fixed); len(g)
    6
    """

    def __init__(
        self, env: Environment, points: Iterable[Sequence[float]] = (), *, method: str = "grid"
    ) -> None:
        if method not in METHODS:
            raise ValueError(f"unknown visibility method {method!r}: choose one of {', '.join(METHODS)}")
        self.env = env
        self.method = method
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
        self._grid: _EdgeGrid | None = None
        self._next = np.concatenate(nxt) if nxt else np.zeros(0, int)
        self._B = a[self._next] if len(a) else a
        self._P = a[np.concatenate(prv)] if prv else a
        self._eout = self._B - self._A
        self._ein = self._P - self._A
        self._convex = (
            (self._A[:, 0] - self._P[:, 0]) * (self._B[:, 1] - self._A[:, 1])
            - (self._A[:, 1] - self._P[:, 1]) * (self._B[:, 0] - self._A[:, 0])
        ) > 0
        sizes = np.array([len(r) for r in rings], int)
        ring_of = np.repeat(np.arange(len(rings)), sizes)
        whole = np.zeros(0, bool)
        if len(a):  # a convex ring is simple: one that pinches is not, whatever its corners
            firsts = np.cumsum(sizes) - sizes
            whole = np.logical_and.reduceat(self._convex, firsts) & ~np.logical_or.reduceat(self._pinch >= 0, firsts)
        self._convex_ring = np.where(whole[ring_of], ring_of, -1) if len(a) else np.zeros(0, np.int64)
        """For each ring vertex, its ring when that ring is convex (a supporting line misses it), else -1."""
        if method == "grid" and len(a):
            lo = np.minimum(a.min(axis=0), 0.0)
            hi = np.maximum(a.max(axis=0), (env.width, env.height))
            self._grid = _EdgeGrid(a, self._B, ring_of, self._pinch, lo, hi)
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
        n = len(ids)
        if n < 2:
            return
        if self.method == "reference":
            i, j = np.triu_indices(n, 1)
            self._connect(ids[i], ids[j])
            return
        pts = np.asarray(self.points, float)[ids]
        rv = np.asarray(self.ring_vertex, int)[ids]
        eo = np.where(rv[:, None] >= 0, self._eout[rv], 0.0)  # free points: every line supports them
        ei = np.where(rv[:, None] >= 0, self._ein[rv], 0.0)
        hz = horizons(pts, convex_pieces([o.polygon for o in self.env.obstacles])) if n >= _HORIZONS else None
        step = max(1, _PAIRS // n)
        for r0 in range(0, n - 1, step):  # blocks of rows of the upper triangle: bounded memory
            rows, cols = np.arange(r0, min(r0 + step, n - 1)), np.arange(r0 + 1, n)
            dx = pts[None, cols, 0] - pts[rows, None, 0]
            dy = pts[None, cols, 1] - pts[rows, None, 1]
            ok = _supports(dx, dy, eo[rows, None], ei[rows, None]) & _supports(dx, dy, eo[cols], ei[cols])
            ok &= (cols[None, :] > rows[:, None]) & ((dx != 0) | (dy != 0))
            a, b = np.nonzero(ok)
            a, b = rows[a], cols[b]
            if hz is not None:
                seen = ~(beyond_horizon(hz, a, pts[a], pts[b]) | beyond_horizon(hz, b, pts[b], pts[a]))
                a, b = a[seen], b[seen]
            self._link(ids[a], ids[b])

    def _connect(self, i: IntArray, j: IntArray) -> None:
        """Test candidate pairs ``(i[k], j[k])`` and add the visible bitangent ones."""
        pts = np.asarray(self.points, float)
        P, Q = pts[i], pts[j]
        keep = ~np.all(P == Q, axis=1)
        keep &= self._tangent(i, Q - P) & self._tangent(j, P - Q)
        self._link(i[keep], j[keep])

    def _link(self, i: IntArray, j: IntArray) -> None:
        """Add the visible ones among bitangent candidate pairs ``(i[k], j[k])``."""
        pts = np.asarray(self.points, float)
        P, Q = pts[i], pts[j]
        rv = np.asarray(self.ring_vertex, int)
        support = np.where(rv >= 0, self._convex_ring[rv], -1) if len(self._A) else rv
        ok = ~self._blocked(P, Q, np.stack([support[i], support[j]], axis=1))
        i, j, P, Q = i[ok], j[ok], P[ok], Q[ok]
        lengths = np.hypot(*(Q - P).T).tolist()
        codes, back = segments_codes_both(P, Q, self.env.reps)
        adj = self.adjacency
        for a, b, ln, c, r in zip(i.tolist(), j.tolist(), lengths, codes, back, strict=True):
            adj[a].append((b, ln, c))
            adj[b].append((a, ln, r))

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
        of that pinch blocks it: a visit's cone is the solid around its own gap (docs/design.md §3)."""
        g = self._pinch[k]
        m = g >= 0
        if not m.any():
            return blocked
        key = seg[m] * self._n_pinch + g[m]
        out = blocked.copy()
        out[m] = ~np.isin(key, key[~blocked[m]])
        return out

    def _blocked(self, P: FloatArray, Q: FloatArray, skip: IntArray | None = None) -> BoolArray:
        """For each segment ``P[k] -> Q[k]``, does its relative interior enter an obstacle?

        ``skip``: rings each segment cannot enter (see :meth:`_EdgeGrid.blocked`), or ``None``.

        Segment/ring pairs are first pruned with the ring's bounding box (overlap, and the
        segment's line must not pass strictly beside the box); the surviving segment/edge pairs
        are then tested exactly, as flat arrays.
        """
        m = len(P)
        out = np.zeros(m, bool)
        if len(self._A) == 0 or m == 0:
            return out
        grid = self._grid
        if grid is not None:
            skip = np.full((m, 2), -1) if skip is None else skip
            for s in range(0, m, _WALK):
                p, q = P[s : s + _WALK], Q[s : s + _WALK]
                hits = functools.partial(self._pair_hits, p, q)
                out[s : s + _WALK] = grid.blocked(p, q, hits, skip[s : s + _WALK])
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
        blocked[seg[self._pair_hits(P, Q, seg, k)]] = True
        return blocked

    def _pair_hits(
        self, P: FloatArray, Q: FloatArray, seg: IntArray, k: IntArray,
        sides: tuple[FloatArray, FloatArray] | None = None,
    ) -> BoolArray:
        """For each pair, does segment ``P[seg] -> Q[seg]`` enter the obstacle across ring edge ``k``?

        A proper crossing of the edge, or a degenerate contact (a ring vertex on the open segment,
        an endpoint on a vertex or an edge) where the segment leaves into the obstacle's cone.
        Each needs the edge's ends on both sides of the segment's line or on it: that is tested
        first, on two of the five inputs.
        """
        hit = np.zeros(len(seg), bool)
        A, p = self._A[k], P[seg]
        d = Q[seg] - p
        if sides is None:
            B = self._B[k]
            oa: FloatArray = d[:, 0] * (A[:, 1] - p[:, 1]) - d[:, 1] * (A[:, 0] - p[:, 0])
            ob = d[:, 0] * (B[:, 1] - p[:, 1]) - d[:, 1] * (B[:, 0] - p[:, 0])
            near = np.flatnonzero(oa * ob <= 0)
            if len(near) == 0:
                return hit
            k, A, p, d, oa, ob = k[near], A[near], p[near], d[near], oa[near], ob[near]
        else:  # every pair already has the edge's ends on both sides of the line, or on it
            oa, ob = sides
            near = np.arange(len(seg))
        e, q = self._eout[k], Q[seg[near]]
        sp = e[:, 0] * (p[:, 1] - A[:, 1]) - e[:, 1] * (p[:, 0] - A[:, 0])
        sq = e[:, 0] * (q[:, 1] - A[:, 1]) - e[:, 1] * (q[:, 0] - A[:, 0])
        hit[near] = ((oa * ob) < 0) & ((sp * sq) < 0)
        # Degenerate contacts need a zero orientation: only those pairs are examined further.
        odd = np.flatnonzero((oa == 0) | (sp == 0) | (sq == 0))
        if len(odd) == 0:
            return hit
        A, e, p, q, d, oa, sp, sq, kk = A[odd], e[odd], p[odd], q[odd], d[odd], oa[odd], sp[odd], sq[odd], k[odd]
        ss = seg[near[odd]]
        extra = np.zeros(len(odd), bool)
        dot = (A[:, 0] - p[:, 0]) * d[:, 0] + (A[:, 1] - p[:, 1]) * d[:, 1]
        dd = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]
        on = np.flatnonzero((oa == 0) & (dot > 0) & (dot < dd))
        if len(on):
            t = d[on]
            cone = self._inside_cone(kk[on], t) | self._inside_cone(kk[on], -t)
            extra[on] |= self._at_pinches(ss[on], kk[on], cone)
        ee = e[:, 0] * e[:, 0] + e[:, 1] * e[:, 1]
        for end, sign, side in ((p, 1.0, sp), (q, -1.0, sq)):
            at = np.flatnonzero((A[:, 0] == end[:, 0]) & (A[:, 1] == end[:, 1]))
            if len(at):
                extra[at] |= self._at_pinches(ss[at], kk[at], self._inside_cone(kk[at], sign * d[at]))
            along = (end[:, 0] - A[:, 0]) * e[:, 0] + (end[:, 1] - A[:, 1]) * e[:, 1]
            mid = np.flatnonzero((side == 0) & (along > 0) & (along < ee))
            if len(mid):
                t = sign * d[mid]
                extra[mid] |= e[mid, 0] * t[:, 1] - e[mid, 1] * t[:, 0] > 0
        hit[near[odd]] |= extra
        return hit
