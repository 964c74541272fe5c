"""The h-augmented graph search (paper §II-D, docs/design.md §4.2).

States are ``(vertex, word)`` pairs generated lazily from the visibility graph; the word is the
h-signature of the path so far.  Dijkstra from ``(start, empty word)`` pops goal states in
increasing cost, and the first pop of ``(goal, w)`` is the shortest path in homotopy class
``w``.  With tautness pruning (the default) a state also remembers the previous vertex, and a
path may only bend at an obstacle corner that it wraps; the shortest path of every class is
taut, so the pruning is exact and removes the vast majority of states.

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
>>> g = VisibilityGraph(env)
>>> [(str(p.word), round(p.length, 3)) for p in successive_classes(g, (0, 5), (10, 5), limit=25)]
[('(empty)', 10.246), ('a^-1', 10.246), ('a', 18.246), ('a^-1 a^-1', 18.246)]
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

from .errors import NoPathError
from .freegroup import Word, multiply_codes
from .geometry import Point, as_point, on_segment, orient, segments_meet
from .homotopy import polyline_codes
from .realizability import FoldedGraph
from .visibility import Edge, VisibilityGraph

__all__ = ["HomotopyPath", "SearchStats", "SearchBudgetError", "ClassNotRealizedError", "CLASS_STATES",
           "successive_classes", "shortest_in_class", "shortest_path", "graph_distances"]


State = tuple[int, int, tuple[int, ...]]


@dataclass(frozen=True)
class HomotopyPath:
    """A shortest path in one homotopy class.

    ``word`` is its h-signature (start -> goal), ``length`` its Euclidean length, ``points`` the
    polyline and ``vertices`` the visibility graph's vertex ids along it.

    Parameters
    ----------
    word : Word
        The h-signature, start -> goal.
    length : float
        The Euclidean length (level units).
    points : tuple of (float, float)
        The polyline, start -> goal.
    vertices : tuple of int
        The visibility graph's vertex ids along it (empty when no graph search made it).

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph, shortest_in_class
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> p = shortest_in_class(VisibilityGraph(env), (0, 5), (10, 5), "a^-1")  # over the top
    >>> str(p.word), round(p.length, 3), p.points
    ('a^-1', 10.246, ((0.0, 5.0), (4.0, 6.0), (6.0, 6.0), (10.0, 5.0)))
    """

    word: Word
    length: float
    points: tuple[Point, ...]
    vertices: tuple[int, ...]


@dataclass
class SearchStats:
    """Counters filled in by a search (for benchmarks and the pruning comparison).

    Parameters
    ----------
    expanded : int
        States popped and expanded (default 0).
    scanned : int
        Transitions examined that survive the pruning (default 0).
    pushed : int
        States pushed on the heap, new or improved (default 0).

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, SearchStats, VisibilityGraph, successive_classes
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g, taut, plain = VisibilityGraph(env), SearchStats(), SearchStats()
    >>> _ = list(successive_classes(g, (0, 5), (10, 5), limit=25, stats=taut))
    >>> _ = list(successive_classes(g, (0, 5), (10, 5), limit=25, stats=plain, taut=False))
    >>> taut.expanded, taut.scanned, plain.scanned  # the pruning skips non-taut transitions
    (31, 34, 84)
    """

    expanded: int = 0
    """States popped and expanded."""
    scanned: int = 0
    """Transitions examined (edges leaving expanded states that survive the pruning)."""
    pushed: int = 0
    """States pushed on the heap (new or improved)."""


def _taut(g: VisibilityGraph, u: int, v: int, w: int) -> bool:
    """Does the path ``u -> v -> w`` wrap the corner ``v`` (so that it is locally shortest)?"""
    t = g.bisector[v]
    if t is None:
        return False
    (ux, uy), (vx, vy), (wx, wy) = g.points[u], g.points[v], g.points[w]
    ax, ay, bx, by = ux - vx, uy - vy, wx - vx, wy - vy
    turn = ax * by - ay * bx
    if turn == 0:
        return False
    tx, ty = t
    s1 = ax * ty - ay * tx
    s2 = tx * by - ty * bx
    return (s1 > 0 and s2 > 0) if turn > 0 else (s1 < 0 and s2 < 0)


def _taut_successors(g: VisibilityGraph, u: int, v: int) -> list[Edge]:
    """Edges leaving ``v`` that keep ``u -> v -> w`` taut; transitions among fixed vertices are cached."""
    adj = g.adjacency[v]
    nf = g.n_fixed
    if u >= nf or v >= nf:
        return [e for e in adj if _taut(g, u, v, e[0])]
    cache = g.taut_cache
    key = u * nf + v
    fixed = cache.get(key)
    if fixed is None:
        fixed = [e for e in adj[: g.fixed_degree[v]] if _taut(g, u, v, e[0])]
        cache[key] = fixed
    extra = adj[g.fixed_degree[v]:]
    if not extra:
        return fixed
    return fixed + [e for e in extra if _taut(g, u, v, e[0])]


def _search(
    g: VisibilityGraph,
    s: int,
    goal: int,
    *,
    target: tuple[int, ...] | None,
    limit: float,
    taut: bool,
    stats: SearchStats | None,
    simple: bool = False,
    bound: Sequence[float] | None = None,
    max_states: int | None = None,
) -> Iterator[tuple[float, tuple[int, ...], list[int]]]:
    """Core best-first search; yields ``(cost, codes, vertex path)`` at first goal pops per class.

    With ``target`` given it is A* (Euclidean heuristic) and stops at the first match.  With
    ``simple`` a transition that would make the path touch itself is not generated.
    """
    pts = g.points
    gx, gy = pts[goal]

    def h(v: int) -> float:
        if target is None:
            return 0.0
        return bound[v] if bound is not None else math.hypot(pts[v][0] - gx, pts[v][1] - gy)

    counter = itertools.count()
    # A state is (previous vertex, vertex, word); without pruning the previous vertex is -1.
    start_key: State = (-1, s, ())
    best: dict[State, float] = {start_key: 0.0}
    parent: dict[State, State | None] = {start_key: None}
    heap: list[tuple[float, int, float, State]] = [(h(s), next(counter), 0.0, start_key)]
    done: set[State] = set()
    found: set[tuple[int, ...]] = set()
    adjacency = g.adjacency
    while heap:
        f, _, cost, key = heapq.heappop(heap)
        if key in done:
            continue
        if f > limit:
            return
        done.add(key)
        if stats is not None:
            stats.expanded += 1
        prev, v, codes = key
        if v == goal and codes not in found:
            found.add(codes)
            if target is None or codes == target:
                yield cost, codes, _unwind(parent, key)
                if target is not None:
                    return
        if v != s and v != goal and g.bisector[v] is None:
            continue  # free points (anchors, other queries) are never passed through
        edges = _taut_successors(g, prev, v) if prev >= 0 else adjacency[v]
        if stats is not None:
            stats.scanned += len(edges)
        if simple:
            edges = _untangled(g, _unwind(parent, key), edges)
        for w, length, ecodes in edges:
            if w == prev:
                continue
            nc = multiply_codes(codes, ecodes) if ecodes else codes
            nkey = (v if taut else -1, w, nc)
            ncost = cost + length
            if ncost < best.get(nkey, math.inf):
                best[nkey] = ncost
                parent[nkey] = key
                heapq.heappush(heap, (ncost + h(w), next(counter), ncost, nkey))
                if stats is not None:
                    stats.pushed += 1
        if max_states is not None and len(best) > max_states:
            raise SearchBudgetError(max_states)


def _untangled(g: VisibilityGraph, path: list[int], edges: list[Edge]) -> list[Edge]:
    """The edges that extend ``path`` to a simple polyline (no revisit, no touching)."""
    pts = [g.points[v] for v in path]
    seen = set(pts)
    last = pts[-1]
    out = []
    for e in edges:
        q = g.points[e[0]]
        if q in seen:
            continue
        if len(pts) >= 2 and orient(pts[-2], last, q) == 0 and on_segment(pts[-2], last, q):
            continue
        if any(segments_meet(pts[i], pts[i + 1], last, q) for i in range(len(pts) - 2)):
            continue
        out.append(e)
    return out


CLASS_STATES = 400_000
"""Default state budget of :func:`shortest_in_class` (about a second, a few hundred MB)."""


class SearchBudgetError(NoPathError):
    """The search kept more states than it was allowed (``max_states``).

    Parameters
    ----------
    max_states : int
        The state budget the search exceeded.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph, shortest_in_class
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> shortest_in_class(VisibilityGraph(env), (0, 5), (10, 5), "a^6", max_states=50)
    Traceback (most recent call last):
        ...
    cablebot.core.search.SearchBudgetError: gave up after 50 search states: the class needs a long, winding path
    """

    def __init__(self, max_states: int) -> None:
        super().__init__(f"gave up after {max_states} search states: the class needs a long, winding path")
        self.max_states = max_states


class ClassNotRealizedError(NoPathError):
    """No path has the word: it passes between solids that touch (:mod:`.realizability`)."""


def _unwind(parent: dict[State, State | None], key: State) -> list[int]:
    out = []
    k: State | None = key
    while k is not None:
        out.append(k[1])
        k = parent[k]
    return out[::-1]


def _path(g: VisibilityGraph, cost: float, codes: tuple[int, ...], vs: list[int]) -> HomotopyPath:
    vs = vs if len(vs) > 1 else vs * 2  # a polyline from start to goal, even of length 0
    return HomotopyPath(
        Word.from_codes(codes, g.env.ids), cost, tuple(g.points[v] for v in vs), tuple(vs)
    )


def _reachable(g: VisibilityGraph, s: int, goal: int) -> bool:
    seen, stack = {s}, [s]
    while stack:
        v = stack.pop()
        if v == goal:
            return True
        if v != s and g.bisector[v] is None:
            continue
        for w, _, _ in g.adjacency[v]:
            if w not in seen:
                seen.add(w)
                stack.append(w)
    return False


@contextmanager
def _endpoints(
    g: VisibilityGraph, start: Sequence[float] | int, goal: Sequence[float] | int
) -> Iterator[tuple[int, int]]:
    """Vertex ids for ``start`` and ``goal`` (points are added for the block, then removed)."""
    n = len(g)
    try:
        s = start if isinstance(start, int) else g.add_point(start)
        # start == goal: one vertex, so the first class found is the length-0 path (empty word)
        t = s if not isinstance(goal, int) and as_point(goal) == g.points[s] else (
            goal if isinstance(goal, int) else g.add_point(goal))
        if not _reachable(g, s, t):
            raise NoPathError(f"no path from {g.points[s]} to {g.points[t]}: they are not connected")
        yield s, t
    finally:
        g.truncate(max(n, g.n_fixed))


def successive_classes(
    g: VisibilityGraph,
    start: Sequence[float] | int,
    goal: Sequence[float] | int,
    *,
    limit: float = math.inf,
    taut: bool = True,
    stats: SearchStats | None = None,
    simple: bool = False,
) -> Iterator[HomotopyPath]:
    """Shortest paths in successive homotopy classes, in increasing length (Alg. 1's inner loop).

    ``start`` and ``goal`` are points (added to the graph while the generator runs) or vertex
    ids.  Without a ``limit`` the generator is infinite.  Cost: each class costs the states of
    all cheaper classes (Dijkstra on the h-augmented graph); memory grows likewise.

    ``simple=True`` keeps only classes whose shortest path is a simple polyline (it never
    touches itself), as workspace boundaries need (Alg. 2, line 7).  That is exact: a class's
    shortest path is its unique taut path, every prefix of which is itself taut, and a path
    with a tangled prefix is tangled.  It turns the exponential growth of winding classes into
    the far smaller growth of untangled ones.

    Parameters
    ----------
    g : VisibilityGraph
        The visibility graph to search.
    start, goal : (float, float) or int
        Points (added to the graph while the generator runs) or vertex ids.
    limit : float
        Stop after the classes whose shortest path is at most this long (default: never).
    taut : bool
        Prune non-taut transitions (exact, much faster; ``False`` for the plain search).
    stats : SearchStats, optional
        Filled with the search's counts as it runs.
    simple : bool
        Only classes whose shortest path is a simple polyline.

    Yields
    ------
    HomotopyPath
        The shortest path of each class, in increasing length.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g = VisibilityGraph(env)
    >>> [(str(p.word), round(p.length, 3)) for p in successive_classes(g, (0, 5), (10, 5), limit=25)]
    [('(empty)', 10.246), ('a^-1', 10.246), ('a', 18.246), ('a^-1 a^-1', 18.246)]
    >>> [str(p.word) for p in successive_classes(g, (0, 5), (10, 5), limit=25, simple=True)]  # no winding
    ['(empty)', 'a^-1']
    """
    with _endpoints(g, start, goal) as (s, t):
        for cost, codes, vs in _search(g, s, t, target=None, limit=limit, taut=taut, stats=stats, simple=simple):
            yield _path(g, cost, codes, vs)


def shortest_in_class(
    g: VisibilityGraph,
    start: Sequence[float] | int,
    goal: Sequence[float] | int,
    word: Word | str,
    *,
    taut: bool = True,
    limit: float = math.inf,
    stats: SearchStats | None = None,
    bound: Sequence[float] | None = None,
    max_states: int | None = CLASS_STATES,
) -> HomotopyPath:
    """The shortest path from ``start`` to ``goal`` in the class of ``word`` (the paper's P).

    A* on the h-augmented graph, with the Euclidean heuristic or, when given, ``bound[v]``: a
    consistent lower bound on the length from vertex ``v`` to the goal (such as
    :func:`graph_distances`; ``start`` and ``goal`` must then be vertex ids).  A class need not
    be realised: obstacles touching each other or a wall are one solid (docs/design.md §3), so a word
    that passes between them has no path; in such scenes the folded graph decides it first
    (:mod:`.realizability`) and a class with no path raises :class:`ClassNotRealizedError` at
    once.  ``max_states`` (default :data:`CLASS_STATES`) bounds the search for a class that has
    paths (:class:`SearchBudgetError`); ``None`` lifts the bound.  The states grow
    exponentially with the word's length.

    Parameters
    ----------
    g : VisibilityGraph
        The visibility graph to search.
    start, goal : (float, float) or int
        Points (added to the graph for the search) or vertex ids.
    word : Word or str
        The homotopy class, read start -> goal (``"a b^-1"``, ``"(empty)"``).
    taut : bool
        Prune non-taut transitions (exact).
    limit : float
        Give up on paths longer than this.
    stats : SearchStats, optional
        Filled with the search's counts.
    bound : sequence of float, optional
        A consistent lower bound on the distance from each vertex to the goal.
    max_states : int or None
        Search states before giving up (``None``: no bound).

    Returns
    -------
    HomotopyPath
        The shortest path in the class, with its length.

    Raises
    ------
    ClassNotRealizedError
        No path has this word (it passes between touching solids).
    SearchBudgetError
        ``max_states`` states were searched without reaching the goal.
    NoPathError
        No path within ``limit``, or an end point inside an obstacle.
    InvalidWordError
        ``word`` cannot be read or names an unknown obstacle.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> p = shortest_in_class(VisibilityGraph(env), (0, 5), (10, 5), "a")  # once round, then on
    >>> str(p.word), round(p.length, 3), len(p.points)
    ('a', 18.246, 8)
    >>> shortest_in_class(VisibilityGraph(env), (0, 5), (10, 5), "b")
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidWordError: word b names unknown obstacle 'b'
    """
    w = Word.parse(word) if isinstance(word, str) else word
    target = w.codes(g.env.index)
    if bound is not None and not (isinstance(start, int) and isinstance(goal, int)):
        raise ValueError("a bound table needs start and goal as vertex ids")
    with _endpoints(g, start, goal) as (s, t):
        if g.env.joined and not FoldedGraph(g).realizable(s, t, w):
            raise ClassNotRealizedError(
                f"no path has the word {w or '(empty)'}: it passes between obstacles that touch each other "
                "or a wall, which are one solid (docs/design.md §3)")
        for cost, codes, vs in _search(g, s, t, target=target, limit=limit, taut=taut, stats=stats,
                                       bound=bound, max_states=max_states):
            return _path(g, cost, codes, vs)
    raise NoPathError(f"no path in class {w or '(empty)'} within length {limit:g}")


def shortest_path(g: VisibilityGraph, start: Sequence[float] | int, goal: Sequence[float] | int) -> HomotopyPath:
    """The plain shortest path, whatever its class: A* on the visibility graph, no words.

    Parameters
    ----------
    g : VisibilityGraph
        The visibility graph to search.
    start, goal : (float, float) or int
        Points (added to the graph for the search) or vertex ids.

    Returns
    -------
    HomotopyPath
        The path with its word (start -> goal) and length.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, VisibilityGraph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> p = shortest_path(VisibilityGraph(env), (0, 3), (10, 8))
    >>> str(p.word), round(p.length, 3), p.points  # over the obstacle is shorter
    ('a^-1', 11.325, ((0.0, 3.0), (4.0, 6.0), (10.0, 8.0)))
    """
    with _endpoints(g, start, goal) as (s, t):
        vs, cost = _astar(g, s, t)
        vs = vs if len(vs) > 1 else vs * 2
        pts = [g.points[v] for v in vs]
        codes = polyline_codes(pts, g.env.reps)
        return HomotopyPath(Word.from_codes(codes, g.env.ids), cost, tuple(pts), tuple(vs))


def graph_distances(g: VisibilityGraph, goal: int) -> list[float]:
    """Plain shortest distance from every vertex to vertex ``goal`` (``inf`` when cut off).

    Dijkstra from the goal; paths pass through corners only (free points are ends, never way
    points).  Ignoring words, it is a consistent lower bound for :func:`shortest_in_class`.

    Parameters
    ----------
    g : VisibilityGraph
        The graph.
    goal : int
        The goal's vertex id.

    Returns
    -------
    list of float
        The distance from each vertex to ``goal``.

    Examples
    --------
    >>> from cablebot.core.environment import Environment, Obstacle
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g = VisibilityGraph(env, [(0, 5), (10, 5)])
    >>> round(graph_distances(g, g.n_corners + 1)[g.n_corners], 3)
    10.246
    """
    dist = [math.inf] * len(g)
    dist[goal] = 0.0
    heap = [(0.0, goal)]
    while heap:
        d, v = heapq.heappop(heap)
        if d > dist[v] or (v != goal and g.bisector[v] is None):
            continue
        for w, length, _ in g.adjacency[v]:
            if d + length < dist[w]:
                dist[w] = d + length
                heapq.heappush(heap, (d + length, w))
    return dist


def _astar(g: VisibilityGraph, s: int, t: int) -> tuple[list[int], float]:
    pts = g.points
    gx, gy = pts[t]
    dist = {s: 0.0}
    parent = {s: -1}
    heap = [(math.hypot(pts[s][0] - gx, pts[s][1] - gy), 0.0, s)]
    closed: set[int] = set()
    while heap:
        _, cost, v = heapq.heappop(heap)
        if v in closed:
            continue
        if v == t:
            out = [v]
            while parent[out[-1]] >= 0:
                out.append(parent[out[-1]])
            return out[::-1], cost
        closed.add(v)
        if v != s and g.bisector[v] is None:
            continue
        for w, length, _ in g.adjacency[v]:
            nc = cost + length
            if nc < dist.get(w, math.inf):
                dist[w] = nc
                parent[w] = v
                x, y = pts[w]
                heapq.heappush(heap, (nc + math.hypot(x - gx, y - gy), nc, w))
    raise NoPathError(f"no path from {pts[s]} to {pts[t]}: they are not connected")
