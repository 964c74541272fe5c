"""Goal-directed search for the untangled homotopy classes between two anchors (§II-D, Alg. 1).

Algorithm 1 asks, for one neighbouring anchor pair, for the shortest path of every homotopy
class up to a length cap whose path does not tangle (Alg. 2, line 7).  The reference search in
:mod:`cablebot.core.search` does that with Dijkstra on the h-augmented graph; this module does
the same enumeration faster, with the same answers:

* **Goal direction (A*).**  A state at vertex ``v`` with cost ``g`` is pruned when
  ``g + d(v) > cap``, where ``d`` is the plain shortest distance from ``v`` to the goal in the
  visibility graph (one Dijkstra from the goal).  ``d`` ignores words, tautness and tangles, so
  it is an admissible and consistent bound: the states that survive it are exactly those of
  a best-first (A*) search to the cap, each class's goal state being its shortest path.  The
  distance of the start is the pair's shortest path, which Alg. 1's early stop (lines 4-7)
  needs before any search runs.
* **Bands instead of a heap.**  :class:`ClassSearch` expands those states depth first, one
  length band at a time (a list's append and pop instead of a priority queue's), and sorts
  each band's classes: Alg. 1's deepening asks for classes by band, never one at a time.
* **Incremental untangling.**  A path is simple when its new segment meets none of its earlier
  segments but the one it continues.  Each state carries its visited vertices and its
  segments as bit sets over the graph's vertices and edges; the segments each edge meets are
  one precomputed bit set per edge, so the test is one ``&`` instead of a scan of the path.
* **No path rebuild per state.**  The path is a shared linked list (``(vertex, parent)``) that
  is unwound only for the classes returned.
* **Successors sorted by their bound.**  For each arriving edge the taut continuations are
  listed once per goal, without those that cannot reach it, in increasing ``|vw| + d(v->w)``;
  the scan of a state stops at the first continuation over the cap (the rest are longer).
* **No de-duplication.**  A taut path is a local geodesic, and in a polygonal domain a homotopy
  class holds only one (the universal cover is CAT(0)), so two states never share a last edge
  and a word -- except through vertices that coincide, which trace the same polyline and so the
  same class and length (the goal keeps the first).  The reference's ``best``/``done`` tables go.

The predicates are the ones of :func:`cablebot.core.geometry.segments_meet`, evaluated once per
edge pair; for coordinates on a grid (integers, halves) they are exact, so the enumeration
returns exactly the reference's classes.  Only the graph's fixed vertices (corners and
anchors) are used: a boundary path never passes through a query point.
"""

from __future__ import annotations

import heapq
import math
import weakref
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from .freegroup import multiply_codes
from .geometry import FloatArray
from .search import SearchStats, _taut
from .visibility import VisibilityGraph

__all__ = ["UntangledTables", "ClassSearch", "tables", "remaining_lengths", "shortest_length", "untangled_classes"]

Successor = tuple[int, int, float, tuple[int, ...], int]
"""``(directed edge, head vertex, length, codes, undirected edge)`` of a taut continuation."""
Trail = tuple[int, "Trail | None"]
"""A path as a linked list from its last vertex back to the start."""

_BLOCK = 1 << 18
"""Edge pairs tested at once when the tangle table is filled."""
_SLACK = 1e-7
"""Relative slack on the cap: distances summed backwards may exceed forward sums by rounding."""


@dataclass
class UntangledTables:
    """Edge tables of a graph's fixed part (corners and anchors), built lazily and cached.

    ``out[v]`` lists the directed edges leaving ``v`` as :data:`Successor` tuples; undirected
    edge ``k`` joins ``ends[k]``.  ``meets(k)`` is the bit set of undirected edges whose closed
    segment meets edge ``k``'s; ``taut(de)`` the continuations of directed edge ``de`` that
    wrap its head corner (cached as the search asks for them).
    """

    graph: VisibilityGraph
    out: list[list[Successor]] = field(default_factory=list)
    tail: list[int] = field(default_factory=list)
    head: list[int] = field(default_factory=list)
    undirected: list[int] = field(default_factory=list)
    length: list[float] = field(default_factory=list)
    ends: FloatArray = field(default_factory=lambda: np.zeros((0, 4)))
    canon: list[int] = field(default_factory=list)
    _meets: dict[int, int] = field(default_factory=dict)
    _all: list[list[Successor]] | None = None
    _pred: list[list[int]] | None = None

    @classmethod
    def build(cls, g: VisibilityGraph) -> UntangledTables:
        nf = g.n_fixed
        t = cls(g, out=[[] for _ in range(nf)])
        first: dict[tuple[float, float], int] = {}
        t.canon = [first.setdefault(g.points[v], v) for v in range(nf)]
        index: dict[tuple[int, int], int] = {}
        segs: list[tuple[float, float, float, float]] = []
        for u in range(nf):
            for w, length, codes in g.adjacency[u]:
                if w >= nf:
                    continue
                key = (min(u, w), max(u, w))
                k = index.get(key)
                if k is None:
                    k = index[key] = len(segs)
                    (ax, ay), (bx, by) = g.points[key[0]], g.points[key[1]]
                    segs.append((ax, ay, bx, by))
                t.out[u].append((len(t.head), w, length, codes, k))
                t.tail.append(u)
                t.head.append(w)
                t.undirected.append(k)
                t.length.append(length)
        t.ends = np.asarray(segs, float).reshape(-1, 4)
        return t

    def meets(self, k: int) -> int:
        """Bit set of the edges whose closed segments share a point with edge ``k``.

        Computed for a block of edges at a time (numpy over block x all edges), on demand.
        """
        got = self._meets.get(k)
        if got is None:
            m = len(self.ends)
            step = max(1, _BLOCK // max(1, m))
            lo = k - k % step
            rows = _segments_meet_rows(self.ends, lo, min(m, lo + step))
            packed = np.packbits(rows, axis=1, bitorder="little")
            for j in range(len(rows)):
                self._meets[lo + j] = int.from_bytes(packed[j].tobytes(), "little")
            got = self._meets[k]
        return got

    def taut(self, de: int) -> list[Successor]:
        """Continuations ``u -> v -> w`` of directed edge ``de = u -> v`` that wrap corner ``v``."""
        return self.all_taut()[de]

    def all_taut(self) -> list[list[Successor]]:
        """:meth:`taut` of every directed edge (computed once)."""
        if self._all is None:
            g = self.graph
            self._all = [
                [e for e in self.out[v] if _taut(g, u, v, e[1])] if g.bisector[v] is not None else []
                for u, v in zip(self.tail, self.head, strict=True)
            ]
        return self._all

    def predecessors(self) -> list[list[int]]:
        """For each directed edge ``v -> w``, the edges ``u -> v`` it continues tautly."""
        if self._pred is None:
            pred: list[list[int]] = [[] for _ in self.head]
            for de, succ in enumerate(self.all_taut()):
                for e in succ:
                    pred[e[0]].append(de)
            self._pred = pred
        return self._pred


_CACHE: weakref.WeakKeyDictionary[VisibilityGraph, tuple[int, UntangledTables]] = weakref.WeakKeyDictionary()


def tables(g: VisibilityGraph) -> UntangledTables:
    """The cached :class:`UntangledTables` of ``g`` (rebuilt if its fixed part changed)."""
    key = g.n_fixed
    hit = _CACHE.get(g)
    if hit is None or hit[0] != key:
        hit = (key, UntangledTables.build(g))
        _CACHE[g] = hit
    return hit[1]


def _segments_meet_rows(ends: FloatArray, lo: int, hi: int) -> np.ndarray:
    """:func:`~cablebot.core.geometry.segments_meet` of segments ``lo..hi-1`` against every segment."""
    ax, ay, bx, by = (ends[lo:hi, i, None] for i in range(4))
    cx, cy, dx, dy = (ends[None, :, i] for i in range(4))
    o1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    o2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax)
    o3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)
    o4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx)

    def on(px: FloatArray, py: FloatArray, qx: FloatArray, qy: FloatArray,
           rx: FloatArray, ry: FloatArray) -> np.ndarray:
        return ((np.minimum(px, qx) <= rx) & (rx <= np.maximum(px, qx))
                & (np.minimum(py, qy) <= ry) & (ry <= np.maximum(py, qy)))

    out: np.ndarray = ((o1 * o2 < 0) & (o3 * o4 < 0)) | (
        ((o1 == 0) & on(ax, ay, bx, by, cx, cy)) | ((o2 == 0) & on(ax, ay, bx, by, dx, dy))
        | ((o3 == 0) & on(cx, cy, dx, dy, ax, ay)) | ((o4 == 0) & on(cx, cy, dx, dy, bx, by))
    )
    return out


def remaining_lengths(g: VisibilityGraph, goal: int) -> list[float]:
    """For each directed edge ``u -> v``: the shortest taut way on from ``v`` to ``goal``.

    The search's bound.  A path that arrived at corner ``v`` from ``u`` can only go on round
    ``v``'s obstacle (it must stay taut, §II-D), so this is often far more than the straight
    distance.  Dijkstra from the goal backwards over taut transitions; words and tangles are
    ignored, so the bound is admissible, and it is consistent by construction
    (``r(u->v) <= |vw| + r(v->w)`` for every taut ``v -> w``).  ``0`` for the edges into the
    goal, ``inf`` where the goal cannot be reached.
    """
    t = tables(g)
    pred = t.predecessors()
    rest = [math.inf] * len(t.head)
    heap = []
    for de, w in enumerate(t.head):
        if w == goal:
            rest[de] = 0.0
            heap.append((0.0, de))
    heapq.heapify(heap)
    length = t.length
    while heap:
        r, de = heapq.heappop(heap)
        if r > rest[de]:
            continue
        nr = r + length[de]
        for pe in pred[de]:
            if nr < rest[pe] and t.head[pe] != goal:
                rest[pe] = nr
                heapq.heappush(heap, (nr, pe))
    return rest


def shortest_length(g: VisibilityGraph, s: int, rest: list[float]) -> float:
    """The plain shortest path length from fixed vertex ``s``, given :func:`remaining_lengths`."""
    t = tables(g)
    return min((e[2] + rest[e[0]] for e in t.out[s]), default=math.inf)


def unwind(trail: Trail | None) -> list[int]:
    """The vertices of a path from its trail (start first)."""
    out = []
    while trail is not None:
        out.append(trail[0])
        trail = trail[1]
    return out[::-1]


Ranked = tuple[float, int, int, float, tuple[int, ...], int, int]
"""``(length + remaining bound, directed edge, head's vertex bit, length, codes, undirected edge,
-codes[0])`` (the last is 0 for an edge that crosses no ray)."""
State = tuple[float, float, int, tuple[int, ...], int, int, Trail]
"""``(f, cost, arriving directed edge, codes, visited vertex bits, segment bits but the last, trail)``."""
Found = tuple[float, tuple[int, ...], Trail]
"""``(length, codes, trail)`` of one class's shortest path."""


def _ranked(r: list[float], canon: list[int], edges: list[Successor]) -> list[Ranked]:
    """The continuations that can reach the goal, in increasing ``length + r`` (stable)."""
    out = [(length + r[nde], nde, 1 << canon[w], length, codes, k, -codes[0] if codes else 0)
           for nde, w, length, codes, k in edges if r[nde] < math.inf]
    out.sort(key=lambda e: e[0])
    return out


class ClassSearch:
    """The untangled classes from ``s`` to ``goal`` up to ``cap``, delivered in length bands.

    :meth:`upto` returns the classes no longer than its argument that no earlier call returned,
    sorted by length.  Each band is a depth-first pass over the states whose bound
    ``f = cost + d`` fits the band; the states beyond it wait for a later band, and those
    beyond ``cap`` are dropped.  Every state is expanded once, whatever the bands, so the
    classes are those of one best-first (A*) search to ``cap`` -- without its heap: a
    list's append and pop instead of a priority queue's, and no tie counter.
    """

    def __init__(self, g: VisibilityGraph, s: int, goal: int, cap: float, *, rest: list[float] | None = None,
                 cancelled: Callable[[], bool] | None = None) -> None:
        self.t = tables(g)
        self.r = remaining_lengths(g, goal) if rest is None else rest
        self.goal, self.cancelled = goal, cancelled
        self.bound = cap + _SLACK * max(1.0, abs(cap))
        self.first = shortest_length(g, s, self.r)
        self.ranked: list[list[Ranked] | None] = [None] * len(self.t.head)  # per arriving edge, on first use
        self.start = _ranked(self.r, self.t.canon, self.t.out[s])
        self.later: list[State] = []
        if self.first <= self.bound:
            self.later.append((self.first, 0.0, -1, (), 1 << self.t.canon[s], 0, (s, None)))
        self.found: set[tuple[int, ...]] = set()
        self.taken: list[Found] = []
        """The classes the last band returned (:meth:`sliced`)."""
        self.expanded = self.pushed = 0
        self.stopped = False
        """The ``cancelled`` callable returned True: the search is unusable from then on."""

    @property
    def exhausted(self) -> bool:
        """No state is left: every class up to ``cap`` has been returned (never once ``stopped``:
        a stopped band's states are gone, and so are classes nobody has seen)."""
        return not self.later and not self.stopped

    def upto(self, band: float) -> list[Found]:
        """The classes no longer than ``band`` not returned before, by length (ties in any order).

        Nothing once the search was cancelled (``stopped``): a cut band would miss classes.
        """
        for _ in self.sliced(band):
            pass
        return self.taken

    def sliced(self, band: float, expansions: int = 1 << 16) -> Iterator[None]:
        """:meth:`upto` in slices: yields after each ``expansions`` states (so a caller can report
        while a long band runs); when it ends, the band's classes are in ``taken``."""
        self.taken = []
        if self.stopped:
            return
        # f is summed as (cost + length) + r; along a path it may fall by rounding, so a band
        # expands states a little past its edge and keeps only the goals within it
        reach = band + 1e-9 * max(1.0, abs(band))
        stack = [st for st in self.later if st[0] <= reach]
        self.later = [st for st in self.later if st[0] > reach]
        goals: list[Found] = []
        try:
            while stack:
                goals += self._explore(stack, band, reach, expansions)
                if self.stopped:
                    return  # the band is incomplete: its classes would not all be there
                if stack:
                    yield
        finally:
            if stack:
                self.stopped = True  # abandoned between slices: its states are gone with it
        if len(goals) > expansions and self.cancelled is not None and self.cancelled():
            self.stopped = True  # sorting a million classes takes seconds: not past a budget
            return
        goals.sort(key=lambda c: c[0])
        for c in goals:
            if c[1] not in self.found:  # a coinciding vertex traces the same polyline: keep one
                self.found.add(c[1])
                self.taken.append(c)

    def _explore(self, stack: list[State], band: float, reach: float, most: int | None = None) -> list[Found]:
        """Depth first from ``stack``: goals within ``band``; states past ``reach`` wait in ``later``.

        At most ``most`` states are expanded (None: all); the rest stay on ``stack``, to resume."""
        t, r, goal, bound, later, ranked = self.t, self.r, self.goal, self.bound, self.later, self.ranked
        canon, head, undirected, meets_cache, taut = t.canon, t.head, t.undirected, t._meets, t.all_taut()
        stop = bound + 1e-9 * max(1.0, abs(bound))  # past it, sorted continuations are all over the cap
        goals: list[Found] = []
        pop, push, defer = stack.pop, stack.append, later.append
        expanded = pushed = 0
        while stack:
            if most is not None and expanded >= most:
                break  # the rest of the stack is the next slice's
            st = pop()
            f, cost, de, codes, vbits, sbits, trail = st
            if trail[0] == goal:
                if cost <= band:
                    goals.append((cost, codes, trail))
                else:
                    defer(st)
                continue
            expanded += 1
            if expanded % 512 == 0 and self.cancelled is not None and self.cancelled():
                self.stopped = True
                break
            if de < 0:
                edges, tangled, nbits = self.start, 0, 0
            else:
                got = ranked[de]
                if got is None:
                    got = ranked[de] = _ranked(r, canon, taut[de])
                edges, tangled, nbits = got, sbits, sbits | 1 << undirected[de]
            for _, nde, cw, length, ecodes, k, neg in edges:
                ncost = cost + length
                nf = ncost + r[nde]
                if nf > bound:
                    if nf > stop:
                        break
                    continue
                if vbits & cw:
                    continue
                m = meets_cache.get(k)
                if m is None:
                    m = t.meets(k)
                if m & tangled:
                    continue
                if not neg:
                    nc = codes
                elif codes and codes[-1] == neg:  # the words cancel at the junction
                    nc = codes[:-1] if len(ecodes) == 1 else multiply_codes(codes, ecodes)
                else:
                    nc = codes + ecodes
                pushed += 1
                (push if nf <= reach else defer)((nf, ncost, nde, nc, vbits | cw, nbits, (head[nde], trail)))
        self.expanded += expanded
        self.pushed += pushed
        return goals


def untangled_classes(
    g: VisibilityGraph,
    s: int,
    goal: int,
    cap: float,
    *,
    rest: list[float] | None = None,
    stats: SearchStats | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> Iterator[Found]:
    """``(length, codes, trail)`` of the shortest path of every untangled class, by length.

    ``s`` and ``goal`` are fixed vertices (anchors); every class whose shortest path is simple
    and at most ``cap`` long is yielded once, in increasing length (ties in any order), exactly
    as ``successive_classes(g, s, goal, limit=cap, simple=True)`` does; :func:`unwind` turns a
    trail into the path's vertices.  ``rest`` are the :func:`remaining_lengths` to ``goal``
    when the caller has them.  ``cancelled`` is polled now and then; when it returns True the
    generator stops.  One :class:`ClassSearch` band up to ``cap`` (for bands, use the class);
    ``stats`` gets its states expanded and pushed.
    """
    search = ClassSearch(g, s, goal, cap, rest=rest, cancelled=cancelled)
    found = search.upto(cap)
    if stats is not None:
        stats.expanded += search.expanded
        stats.pushed += search.pushed
    if not search.stopped:
        yield from found
