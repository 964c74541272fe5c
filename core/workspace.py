"""Every valid workspace up to a length limit, from cables, and covering task points (§III-F..H, §IV).

* :func:`pair_classes` is Algorithm 1: for each neighbouring anchor pair ``(c_i, c_i+1)`` the
  shortest paths in successive homotopy classes, stopped by the bound of lines 4-7.
* :func:`valid_boundaries` is Algorithm 2: every choice of one path per pair whose
  concatenated word is empty (Proposition 1), no path of which self-tangles, whose loop has
  no proper crossing and whose total length is at most ``L``.  ``method="fast"`` (the
  default) is the goal-directed search and vectorised join of :mod:`cablebot.core.enumeration`;
  ``method="reference"`` is the plain Dijkstra of :func:`pair_classes` with a dictionary join of
  the reduced prefix words of the first half of the pairs and the inverses of the second half's
  suffix words; ``method="nested"`` the paper's n nested loops on the same classes.  All three
  return the same list.
* :func:`boundary_from_cables` is §IV-A, :func:`covering` is §IV-B.

>>> from cablebot.core.environment import Environment, Obstacle
>>> square = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))
>>> env = Environment(200, 200, (square,))
>>> corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
>>> ws = valid_boundaries(env, corners, 1000)
>>> [b.area for b in ws]  # one side wraps the square: 40000 - 14400
[25600.0, 25600.0, 25600.0, 25600.0]
>>> for b in ws:
...     print(" | ".join(str(w) for w in b.words))
(empty) | (empty) | (empty) | (empty)
(empty) | a^-1 | (empty) | a
(empty) | a^-1 | a | (empty)
a | a^-1 | (empty) | (empty)
"""

from __future__ import annotations

import concurrent.futures
import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from typing import Literal

import numpy as np

from .boundary import Boundary, loop_crosses, make_boundary, self_tangles
from .enumeration import enumerate_workspaces
from .environment import Environment
from .errors import InvalidLevelError
from .freegroup import invert_codes, multiply_codes
from .geometry import Point, as_point
from .homotopy import homology_vector, homotopy_word
from .level import Level
from .rig import WorkspaceError, anchor_ids, check_anchors, rig_graph
from .search import HomotopyPath, shortest_in_class, successive_classes
from .visibility import VisibilityGraph

__all__ = [
    "Boundary", "WorkspaceError", "pair_classes", "valid_boundaries", "boundary_from_cables",
    "covering", "level_workspaces", "check_anchors",
]

Progress = Callable[[str], None]


def _search_limits(anchors: Sequence[Point], limit: float) -> list[float]:
    """Lengths no path of pair i can exceed: ``L`` minus straight-line lower bounds of the others."""
    n = len(anchors)
    chords = [math.dist(anchors[i], anchors[(i + 1) % n]) for i in range(n)]
    return [limit - (sum(chords) - chords[i]) for i in range(n)]


def _pair_search(g: VisibilityGraph, s: int, t: int, cap: float) -> list[HomotopyPath]:
    # Only untangled classes can be boundary sides (Alg. 2, line 7); the search prunes the rest.
    return list(successive_classes(g, s, t, limit=cap, simple=True))


def _pair_worker(env: Environment, anchors: tuple[Point, ...], i: int, cap: float) -> list[HomotopyPath]:
    g = VisibilityGraph(env, anchors)
    n = len(anchors)
    return _pair_search(g, g.n_corners + i, g.n_corners + (i + 1) % n, cap)


def pair_classes(
    g: VisibilityGraph,
    anchors: Sequence[Sequence[float]],
    limit: float,
    *,
    parallel: bool = False,
    progress: Progress | None = None,
) -> list[list[HomotopyPath]]:
    """Algorithm 1 (§III-F) for every neighbouring pair: ``result[i]`` runs from ``c_i`` to ``c_i+1``.

    Each list is in increasing length and stops by lines 4-7: path ``k`` of pair ``i`` is kept
    while its length plus the other pairs' first path lengths is at most ``limit``.  The
    searches themselves are capped by the straight-line lower bound of the other pairs, so
    nothing the bound keeps is cut.  ``parallel`` runs the pairs in worker processes, each
    building ``VisibilityGraph(env, anchors)`` (whose vertex ids the paths then refer to); it
    only pays when the searches take seconds (see tests/benchmarks/RESULTS.md).

    Parameters
    ----------
    g : VisibilityGraph
        A visibility graph holding ``anchors`` as its fixed points.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    limit : float
        The length limit L on a whole boundary.
    parallel : bool
        One worker process per pair.
    progress : callable, optional
        Receives short status messages.

    Returns
    -------
    list of list of HomotopyPath
        ``result[i]``: the classes of pair ``c_i -> c_i+1`` Alg. 1 keeps, in increasing length
        (all lists empty when some pair has no path within the limit).

    Examples
    --------
    >>> from cablebot.core.environment import Environment
    >>> env = Environment(100, 50)
    >>> g = VisibilityGraph(env, [(0, 0), (100, 0)])
    >>> [[round(p.length) for p in ps] for ps in pair_classes(g, [(0, 0), (100, 0)], 250)]
    [[100], [100]]
    """
    pts = check_anchors(anchors)
    n = len(pts)
    ids = anchor_ids(g, pts)
    caps = _search_limits(pts, limit)
    if parallel:
        with concurrent.futures.ProcessPoolExecutor(max_workers=min(n, 4)) as pool:
            futures = [pool.submit(_pair_worker, g.env, tuple(pts), i, caps[i]) for i in range(n)]
            found = [f.result() for f in futures]
    else:
        found = []
        for i in range(n):
            found.append(_pair_search(g, ids[i], ids[(i + 1) % n], caps[i]))
            if progress:
                progress(f"pair {i + 1}/{n}: {len(found[-1])} classes within length {caps[i]:.6g}")
    if any(not f for f in found):
        return [[] for _ in range(n)]  # some pair has no path within the limit: no boundary at all
    firsts = [f[0].length for f in found]
    total = sum(firsts)
    return [[p for p in f if p.length + total - firsts[i] <= limit + 1e-9] for i, f in enumerate(found)]


def valid_boundaries(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    limit: float,
    *,
    method: Literal["fast", "reference", "nested"] = "fast",
    graph: VisibilityGraph | None = None,
    parallel: bool = False,
    progress: Progress | None = None,
) -> list[Boundary]:
    """Every valid workspace boundary of total length at most ``limit`` (Alg. 1 + Alg. 2).

    Sorted by area, largest first (ties: shorter first, then by words).  ``progress``, when
    given, receives short status messages.  ``method="fast"`` is the goal-directed search and
    join of :mod:`cablebot.core.enumeration`; ``"reference"`` is the plain Dijkstra pair search
    (:func:`pair_classes`) with the meet-in-the-middle join below, and ``"nested"`` the same
    searches with the paper's nested loops.  All three return the same list.  ``parallel``
    runs the reference pair searches in worker processes.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches, in order along the walls (at least two).
    limit : float
        The length limit L on the whole boundary (positive).
    method : {"fast", "reference", "nested"}
        Which enumeration runs (all three give the same list).
    graph : VisibilityGraph, optional
        A visibility graph of ``env`` with ``anchors`` to reuse.
    parallel : bool
        Pair searches in worker processes (``"reference"`` and ``"nested"`` only).
    progress : callable, optional
        Receives short status messages.

    Returns
    -------
    list of Boundary
        Sorted by area, largest first.

    Raises
    ------
    InvalidLevelError
        Fewer than two anchors, an anchor off the walls, or a limit that is not positive.
    WorkspaceError
        An unknown ``method``, or ``parallel`` with ``method="fast"``.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lv = load_level("three-winches")
    >>> for b in valid_boundaries(lv.environment, lv.anchors, 1000):
    ...     print(b.area, round(b.length, 3), [str(w) for w in b.words])
    15000.0 579.762 ['(empty)', '(empty)', '(empty)']
    10500.0 864.272 ['(empty)', 'a^-1', 'a']
    9900.0 972.076 ['a', 'a^-1', '(empty)']
    >>> [b.area for b in valid_boundaries(lv.environment, lv.anchors, 1000, method="nested")]
    [15000.0, 10500.0, 9900.0]
    """
    pts = check_anchors(anchors)
    if not limit > 0:
        raise InvalidLevelError("limit", f"the length limit must be positive, got {limit!r}")
    if method not in ("fast", "reference", "nested"):
        raise WorkspaceError(f"unknown method {method!r}: use 'fast', 'reference' or 'nested'")
    g = rig_graph(env, pts, graph)
    if method == "fast":
        if parallel:
            raise WorkspaceError("parallel pair searches are for method='reference' or 'nested'; "
                                 "the fast search does not need them")
        report = None if progress is None else (lambda p: progress(str(p)))
        return enumerate_workspaces(env, pts, limit, graph=g, progress=report).workspaces
    if progress:
        progress(f"searching {len(pts)} anchor pairs up to L = {limit:g}")
    classes = pair_classes(g, pts, limit, parallel=parallel, progress=progress)
    if progress:
        progress("kept per pair: " + ", ".join(str(len(c)) for c in classes) + f"; joining ({method})")
    join = _join_nested if method == "nested" else _join_mitm
    combos = join(classes, env, limit)
    return _finish(classes, combos)


def _codes_of(classes: list[list[HomotopyPath]], env: Environment) -> list[list[tuple[int, ...]]]:
    return [[p.word.codes(env.index) for p in ps] for ps in classes]


def _untangled(classes: list[list[HomotopyPath]]) -> list[list[int]]:
    return [[k for k, p in enumerate(ps) if not self_tangles(p.points)] for ps in classes]


def _join_nested(classes: list[list[HomotopyPath]], env: Environment, limit: float) -> set[tuple[int, ...]]:
    """Algorithm 2 as printed: every combination, word-tested, then tangles and length."""
    codes = _codes_of(classes, env)
    out = set()
    for combo in itertools.product(*(range(len(ps)) for ps in classes)):
        q: tuple[int, ...] = ()
        for i, k in enumerate(combo):
            q = multiply_codes(q, codes[i][k])
        if q:
            continue
        if any(self_tangles(classes[i][k].points) for i, k in enumerate(combo)):
            continue
        if sum(classes[i][k].length for i, k in enumerate(combo)) <= limit + 1e-9:
            out.add(combo)
    return out


def _half(
    classes: list[list[HomotopyPath]], codes: list[dict[int, tuple[int, ...]]], keep: list[list[int]],
    pairs: range, budget: float,
) -> list[tuple[float, tuple[int, ...], tuple[int, ...]]]:
    """All length-feasible choices for ``pairs``: ``(length, product word, choice)``."""
    partial: list[tuple[float, tuple[int, ...], tuple[int, ...]]] = [(0.0, (), ())]
    for i in pairs:
        nxt = []
        for length, word, choice in partial:
            for k in keep[i]:
                ln = length + classes[i][k].length
                if ln <= budget:
                    nxt.append((ln, multiply_codes(word, codes[i][k]), (*choice, k)))
        partial = nxt
    return partial


def _join_mitm(classes: list[list[HomotopyPath]], env: Environment, limit: float) -> set[tuple[int, ...]]:
    """Meet in the middle on reduced prefix words: ``prefix * suffix = 1`` iff ``prefix = suffix^-1``."""
    n = len(classes)
    m = n // 2
    keep = _untangled(classes)
    if any(not k for k in keep):
        return set()
    codes = [{k: classes[i][k].word.codes(env.index) for k in ks} for i, ks in enumerate(keep)]
    mins = [min(classes[i][k].length for k in keep[i]) for i in range(n)]
    budget = limit + 1e-9
    left = _half(classes, codes, keep, range(m), budget - sum(mins[m:]))
    right = _half(classes, codes, keep, range(m, n), budget - sum(mins[:m]))
    index: dict[tuple[int, ...], list[tuple[float, tuple[int, ...]]]] = {}
    for length, word, choice in left:
        index.setdefault(word, []).append((length, choice))
    out = set()
    for length, word, choice in right:
        for llen, lchoice in index.get(invert_codes(word), ()):
            if llen + length <= budget:
                out.add(lchoice + choice)
    return out


def _finish(classes: list[list[HomotopyPath]], combos: Iterable[tuple[int, ...]]) -> list[Boundary]:
    out = []
    for combo in combos:
        b = make_boundary([classes[i][k] for i, k in enumerate(combo)])
        if not loop_crosses(b.ring):
            out.append(b)
    out.sort(key=Boundary.sort_key)
    return out


def boundary_from_cables(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    robot: Sequence[float],
    cables: Sequence[Sequence[Sequence[float]]],
    *,
    graph: VisibilityGraph | None = None,
) -> Boundary:
    """The workspace of a cable configuration (§IV-A).

    Cable ``b_i`` is a free polyline from the robot to anchor ``i``; the boundary's path ``i`` is
    the shortest path from ``c_i`` to ``c_i+1`` in class ``h(b_i)^-1 h(b_i+1)``.  The robot
    must lie inside the result (else :class:`WorkspaceError`: the cables were tangled).

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    robot : (float, float)
        The robot's position, where every cable starts.
    cables : sequence of polylines
        Cable ``i`` from the robot to anchor ``i``.
    graph : VisibilityGraph, optional
        A visibility graph of ``env`` with ``anchors`` to reuse.

    Returns
    -------
    Boundary
        The workspace the cables define.

    Raises
    ------
    InvalidLevelError
        A cable does not run from the robot to its anchor, or passes through an obstacle.
    WorkspaceError
        The robot is outside the result (the cables are tangled).

    Examples
    --------
    >>> from cablebot.core.environment import Environment, Obstacle
    >>> square = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))
    >>> env = Environment(200, 200, (square,))
    >>> corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
    >>> b = boundary_from_cables(env, corners, (100, 40), [[(100, 40), c] for c in corners])
    >>> [str(w) for w in b.words], b.area  # the top side dips under the square, above the robot
    (['(empty)', '(empty)', '(empty)', '(empty)'], 25600.0)
    """
    pts = check_anchors(anchors)
    r = as_point(robot)
    g = rig_graph(env, pts, graph)
    words = [homotopy_word(_check_cable(g, r, pts, i, c), env) for i, c in enumerate(cables)]
    if len(words) != len(pts):
        raise InvalidLevelError("cables", f"need one cable per anchor: {len(pts)} anchors, {len(words)} cables")
    ids = anchor_ids(g, pts)
    n = len(pts)
    paths = [
        shortest_in_class(g, ids[i], ids[(i + 1) % n], words[i].inverse() * words[(i + 1) % n])
        for i in range(n)
    ]
    b = make_boundary(paths)
    if not b.contains(r):
        raise WorkspaceError(f"the robot {r} is outside the workspace its cables define: are the cables tangled?")
    return b


def _check_cable(
    g: VisibilityGraph, robot: Point, anchors: list[Point], i: int, cable: Sequence[Sequence[float]]
) -> list[Point]:
    pts = [as_point(p) for p in cable]
    if len(pts) < 2:
        raise InvalidLevelError(f"cables[{i}]", "a cable needs at least two points")
    if pts[0] != robot:
        raise InvalidLevelError(f"cables[{i}]", f"must start at the robot {robot}, starts at {pts[0]}")
    if i < len(anchors) and pts[-1] != anchors[i]:
        raise InvalidLevelError(f"cables[{i}]", f"must end at anchor {i} {anchors[i]}, ends at {pts[-1]}")
    for p, q in itertools.pairwise(pts):
        if not g.visible(p, q):
            raise InvalidLevelError(f"cables[{i}]", f"segment {p} -> {q} passes through an obstacle")
    return pts


def covering(boundaries: Iterable[Boundary], tasks: Sequence[Sequence[float]]) -> list[Boundary]:
    """The boundaries enclosing every task point, largest first (§IV-B).

    A task point is enclosed when the loop's H-signature component for it (its own upward
    ray) is non-zero; a task on the boundary loop counts as covered, as in :meth:`Boundary.contains`
    and the tour (the closed workspace); with no tasks every boundary qualifies.

    Parameters
    ----------
    boundaries : iterable of Boundary
        Candidate workspaces.
    tasks : sequence of (float, float)
        The task points.

    Returns
    -------
    list of Boundary
        Those holding every task, largest first.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lv = load_level("one-square")
    >>> ws = valid_boundaries(lv.environment, lv.anchors, 1000)
    >>> [[str(w) for w in b.words] for b in covering(ws, lv.tasks)]  # tasks on both sides below the square
    [['(empty)', '(empty)', '(empty)', '(empty)']]
    >>> len(ws), len(covering(ws, [(100, 150)])), len(covering(ws, []))
    (4, 3, 4)
    """
    t = [as_point(p) for p in tasks]

    def holds(b: Boundary) -> bool:
        inner = [p for p in t if not b.on_ring(p)]
        return not inner or bool(np.all(homology_vector(b.closed(), inner) != 0))

    out = [b for b in boundaries if holds(b)]
    return sorted(out, key=Boundary.sort_key)


def level_workspaces(
    level: Level,
    limit: float | None = None,
    *,
    method: Literal["fast", "reference", "nested"] = "fast",
    graph: VisibilityGraph | None = None,
    parallel: bool = False,
    progress: Progress | None = None,
) -> list[Boundary]:
    """Every valid workspace of a level up to length ``limit`` (§III-F to H), largest first.

    Parameters
    ----------
    level : Level
        The scene: its environment and anchors.
    limit : float, optional
        The length limit L; default the level's ``"limit"``.  A level without one needs it
        (:func:`cablebot.core.limits.require_limit`).
    method : {"fast", "reference", "nested"}
        Which enumeration of :func:`valid_boundaries` runs (all give the same list).
    graph : VisibilityGraph, optional
        A visibility graph of the level's environment and anchors to reuse.
    parallel : bool
        Pair searches in worker processes (``method="reference"`` or ``"nested"`` only).
    progress : callable, optional
        Receives short status messages.

    Returns
    -------
    list of Boundary
        Sorted by area, largest first (ties: shorter first, then by words).

    Raises
    ------
    InvalidLevelError
        No limit given and none in the level (the message says how long the shortest valid
        workspace is), or the anchors are unusable.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> [round(b.area) for b in level_workspaces(load_level("one-square"))]
    [25600, 25600, 25600, 25600]
    """
    from .limits import require_limit

    lim = require_limit(level, limit)
    return valid_boundaries(level.environment, level.anchors, lim, method=method, graph=graph,
                            parallel=parallel, progress=progress)
