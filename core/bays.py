"""Simple workspaces of a corner rig: every bay is a convex hull (§III-E, §III-H, §IV-B).

With the winches at the room's four corners, each side of a valid workspace (Prop. 1: its loop is
null-homotopic; §III-E: weakly simple) runs from one corner to the next, and the region between
that wall and the side -- its *bay* -- holds the obstacles the side leaves out.  The workspace is the
room less the bays, so its area is the room's less theirs.

**Theorem.**  Let every obstacle lie strictly inside the room, no two touching.  If a valid
workspace's loop is *simple* (it meets itself only at the corners), each bay is the convex hull of
its wall and its obstacles.

*Proof.*  A side is a taut path: it bends only at obstacle vertices, with the obstacle on the
inner side of the turn (else cutting the corner would shorten it within its class).  At such a
vertex the loop passes once, so near it one side of the path is the workspace and the other a bay;
the obstacle is in no workspace (the loop encloses none), so it is on the bay's side, and the bay's
angle there is convex.  The bay is then a polygon whose only vertices are the wall's two corners
and vertices of its own obstacles, all convex: a convex polygon holding its wall and its obstacles
whose vertices are among theirs -- their convex hull.  []

So every simple workspace is a way to share the obstacles among the walls whose hulls meet at most
on their boundaries and whose sides fit in ``L``; :func:`simple_workspaces` lists these shares, best
first, by a best-first branch and bound.  (Each share is a valid workspace; a few are not simple in
shapely's sense: where an obstacle's vertex lies exactly on another bay's hull edge, the loop grazes
itself there, its bays still convex.)  Its bound is exact and admissible: a hull
only grows as obstacles join it, so the room less the hulls so far bounds every completion; two
hulls that overlap, an obstacle a hull cuts into that belongs to another wall, a task inside a bay
(§IV-B) or sides already longer than ``L`` rule a share out with all its completions, and an
obstacle a hull cuts into must join it.

A loop that touches itself at an obstacle's vertex (a *pinched* workspace, most of them in a
cluttered room) has bays that are not convex at the pinch, so it is not among these.
:mod:`cablebot.core.best` uses these workspaces as its first incumbents, never as a proof.

>>> from cablebot.core.environment import Environment, Obstacle
>>> square = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))
>>> env = Environment(200, 200, (square,))
>>> corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
>>> corner_rig(env, corners), corner_rig(env, corners[:3])
(True, False)
>>> best = next(simple_workspaces(env, corners, 1000))
>>> best.area, [sorted(s) for s in best.shares]  # the square in the bay of one wall
(25600.0, [[0], [], [], []])
>>> bay_sides(env, corners, best)[0]  # the left wall's side, round the square's far side
[(0.0, 0.0), (120.0, 80.0), (120.0, 120.0), (0.0, 200.0)]
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from .boundary import Boundary, loop_crosses, make_boundary
from .enumeration import _TOL
from .environment import Environment
from .freegroup import Word, reduce_codes
from .geometry import Point
from .homotopy import polyline_codes
from .search import HomotopyPath
from .visibility import VisibilityGraph

__all__ = ["Bays", "corner_rig", "simple_workspaces", "bay_sides", "simple_boundaries"]


@dataclass(frozen=True)
class Bays:
    """A simple workspace of a corner rig, as the obstacles each wall's bay holds.

    Parameters
    ----------
    shares : tuple of frozenset of int
        ``shares[j]``: the obstacles (indices into ``env.obstacles``) in the bay of side ``j``,
        from anchor ``j`` to anchor ``j + 1``.
    area : float
        The workspace's area: the room's less the bays'.
    length : float
        The loop's length: each bay's hull perimeter less its wall (the wall itself when empty).

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lv = load_level("one-square")
    >>> b = next(simple_workspaces(lv.environment, lv.anchors, 1000))
    >>> b.area, b.length
    (25600.0, 928.4441020371191)
    """

    shares: tuple[frozenset[int], ...]
    area: float
    length: float


def corner_rig(env: Environment, anchors: Sequence[Sequence[float]]) -> bool:
    """Does the theorem of this module apply: four winches at the room's corners, in order (either
    way round), every obstacle strictly inside the room, no two touching?

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (x, y)
        The winches, in boundary order.

    Returns
    -------
    bool
        True when :func:`simple_workspaces` may run.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, load_level
    >>> lv = load_level("one-square")
    >>> corner_rig(lv.environment, lv.anchors), corner_rig(lv.environment, lv.anchors[::-1])
    (True, True)
    >>> on_wall = Obstacle.make("w", [(0, 50), (10, 50), (10, 60), (0, 60)], (5, 55))
    >>> corner_rig(Environment(200, 200, (on_wall,)), lv.anchors)  # standing on a wall
    False
    """
    w, h = env.width, env.height
    corners = [(0.0, 0.0), (0.0, h), (w, h), (w, 0.0)]
    pts = [(float(a[0]), float(a[1])) for a in anchors]
    if len(pts) != 4 or set(pts) != set(corners):
        return False
    i = corners.index(pts[0])
    if pts not in ([corners[(i + d) % 4] for d in range(4)], [corners[(i - d) % 4] for d in range(4)]):
        return False
    polys = [o.polygon for o in env.obstacles]
    if not polys:
        return True
    inner = shapely.box(0.0, 0.0, w, h).exterior
    if any(shapely.intersects(p, inner) for p in polys):
        return False
    tree = shapely.STRtree(polys)
    left, right = tree.query(np.asarray(polys, dtype=object), predicate="intersects")
    return bool(np.all(left == right))


@dataclass
class _Rig:
    """The fixed data of one search: the walls, the obstacles, the hulls met so far."""

    env: Environment
    walls: list[tuple[Point, Point]]
    polys: np.ndarray
    points: list[np.ndarray]
    tasks: list[shapely.Point]
    eps: float
    cache: dict[tuple[int, frozenset[int]], tuple[shapely.Geometry | None, float, float]]

    def hull(self, j: int, share: frozenset[int]) -> tuple[shapely.Geometry | None, float, float]:
        """Bay ``j`` holding ``share``: its hull (None when empty), area and side length."""
        key = (j, share)
        got = self.cache.get(key)
        if got is None:
            a, b = self.walls[j]
            wall = math.dist(a, b)
            if not share:
                got = (None, 0.0, wall)
            else:
                g = _bay_hull((a, b), [self.points[i] for i in sorted(share)])
                got = (g, float(g.area), float(g.length) - wall)
            self.cache[key] = got
        return got

    def join(self, owner: tuple[int, ...], shares: tuple[frozenset[int], ...], j: int,
             o: int) -> tuple[tuple[int, ...], tuple[frozenset[int], ...]] | None:
        """Obstacle ``o`` joins bay ``j``, with every obstacle the grown hull cuts into; None when
        that rules the share out (the hull cuts into another bay or another bay's obstacle, or
        leaves a task inside)."""
        own = list(owner)
        share = set(shares[j]) | {o}
        while True:
            g, _, _ = self.hull(j, frozenset(share))
            cut = np.flatnonzero(shapely.area(shapely.intersection(g, self.polys)) > self.eps)
            more = [int(i) for i in cut if int(i) not in share]
            if not more:
                break
            if any(own[i] >= 0 and own[i] != j for i in more):
                return None
            share.update(more)
        assert g is not None  # the share holds o, so the hull is a polygon
        for i in share:
            own[i] = j
        grown = (*shares[:j], frozenset(share), *shares[j + 1:])
        for m, other in enumerate(grown):
            h = self.hull(m, other)[0] if m != j and other else None
            if h is not None and float(shapely.area(shapely.intersection(g, h))) > self.eps:
                return None
        if not self.tasks:
            return tuple(own), grown
        chain = g.exterior.difference(shapely.LineString(self.walls[j]).buffer(self.eps))
        if any(shapely.covers(g, t) and shapely.distance(chain, t) > self.eps for t in self.tasks):
            return None  # inside the bay or on its wall: not in the workspace, nor on its loop
        return tuple(own), grown

    def value(self, shares: tuple[frozenset[int], ...]) -> tuple[float, float]:
        """The room's area less the bays', and the loop's length."""
        area = self.env.width * self.env.height
        length = 0.0
        for j, share in enumerate(shares):
            _, a, ln = self.hull(j, share)
            area -= a
            length += ln
        return area, length


def simple_workspaces(env: Environment, anchors: Sequence[Sequence[float]], limit: float, k: int = 1, *,
                      tasks: Sequence[Sequence[float]] = (),
                      tick: Callable[[], None] | None = None) -> Iterator[Bays]:
    """The best ``k`` workspaces of a corner rig (see :func:`corner_rig`) whose bays are convex
    hulls -- every simple one among them -- best first.

    A best-first branch and bound over the obstacles' shares among the walls (see the module
    docstring), deepest obstacle first: each share popped complete is the best left, so the
    workspaces come by decreasing area (equal areas by length).  With ``tasks`` (§IV-B), only
    workspaces holding every task (inside or on the loop).  ``tick`` is called once a share and
    may raise to stop the search (a budget).

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (x, y)
        The four corners, in order.
    limit : float
        Length limit L on the loop.
    k : int
        How many to yield at most.
    tasks : sequence of (x, y)
        Points every workspace must hold.
    tick : callable, optional
        Called once a share; may raise to stop.

    Yields
    ------
    Bays
        The workspaces whose bays are convex hulls (every simple one among them), best first.

    Raises
    ------
    ValueError
        The rig is not a corner rig (the theorem does not apply).

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lv = load_level("one-square")
    >>> [b.area for b in simple_workspaces(lv.environment, lv.anchors, 1000, 4)]  # one wall holds the square
    [25600.0, 25600.0, 25600.0, 25600.0]
    >>> list(simple_workspaces(lv.environment, lv.anchors, 900))  # every bay's side is too long
    []
    """
    if not corner_rig(env, anchors):
        raise ValueError("simple_workspaces needs four winches at the room's corners and obstacles "
                         "strictly inside it, none touching")
    pts = [(float(a[0]), float(a[1])) for a in anchors]
    walls = [(pts[j], pts[(j + 1) % 4]) for j in range(4)]
    rig = _Rig(env, walls, np.asarray([o.polygon for o in env.obstacles], dtype=object),
               [np.asarray(o.points, dtype=float) for o in env.obstacles], [shapely.Point(t) for t in tasks],
               1e-9 * env.width * env.height, {})
    w, h = env.width, env.height

    def depth(i: int) -> float:
        c = env.obstacles[i].polygon.centroid
        return float(min(c.x, c.y, w - c.x, h - c.y))

    order = sorted(range(len(env.obstacles)), key=lambda i: (-depth(i), i))
    slack = 1e-9 * max(1.0, limit)
    start: tuple[tuple[int, ...], tuple[frozenset[int], ...]] = ((-1,) * len(order), (frozenset(),) * 4)
    area, length = rig.value(start[1])
    if length > limit + slack:
        return
    heap = [(-area, length, 0, start)]
    count, given = 1, 0
    while heap and given < k:
        neg, length, _, (owner, shares) = heapq.heappop(heap)
        if tick is not None:
            tick()
        nxt = next((i for i in order if owner[i] < 0), None)
        if nxt is None:
            given += 1
            yield Bays(shares, -neg, length)
            continue
        for j in range(4):
            got = rig.join(owner, shares, j, nxt)
            if got is None:
                continue
            area, length = rig.value(got[1])
            if length > limit + slack:
                continue
            heapq.heappush(heap, (-area, length, count, got))
            count += 1


def bay_sides(env: Environment, anchors: Sequence[Sequence[float]], bays: Bays) -> list[list[Point]]:
    """The four sides of a simple workspace: side ``j`` runs from anchor ``j`` round its bay's hull
    to anchor ``j + 1`` (the straight wall when the bay is empty).

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (x, y)
        The four corners, in order (as given to :func:`simple_workspaces`).
    bays : Bays
        One of the workspaces :func:`simple_workspaces` yields.

    Returns
    -------
    list of list of (float, float)
        Each side's polyline, anchor ``j`` to anchor ``j + 1``; its vertices are the corners and
        obstacle vertices on the hull.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lv = load_level("one-square")
    >>> b = next(simple_workspaces(lv.environment, lv.anchors, 1000))
    >>> [len(side) for side in bay_sides(lv.environment, lv.anchors, b)]  # one side round the square
    [4, 2, 2, 2]
    """
    pts = [(float(a[0]), float(a[1])) for a in anchors]
    out = []
    for j, share in enumerate(bays.shares):
        a, b = pts[j], pts[(j + 1) % 4]
        if not share:
            out.append([a, b])
            continue
        hull = _bay_hull((a, b), [np.asarray(env.obstacles[i].points, dtype=float) for i in sorted(share)])
        ring = [(float(x), float(y)) for x, y in hull.exterior.coords[:-1]]
        i = ring.index(a)
        out.append(_chain(ring[i:] + ring[:i], b))
    return out


def _bay_hull(wall: tuple[Point, Point], obstacles: list[np.ndarray]) -> shapely.Geometry:
    """The convex hull of a wall and the vertices of the obstacles its bay holds."""
    return shapely.convex_hull(shapely.multipoints(np.vstack([np.asarray(wall, dtype=float), *obstacles])))


def _chain(ring: list[Point], b: Point) -> list[Point]:
    """The hull's boundary from ``ring[0]`` to ``b`` that is not the wall between them (the wall
    is an edge of the hull: the room's corners are its extreme points, the obstacles strictly inside)."""
    if ring[1] == b:  # the wall is the first edge: go the other way round
        return [ring[0], *ring[:0:-1]]
    return ring[: ring.index(b) + 1]


def simple_boundaries(g: VisibilityGraph, anchors: Sequence[Sequence[float]], limit: float, k: int = 1, *,
                      tasks: Sequence[Sequence[float]] = (),
                      tick: Callable[[], None] | None = None) -> Iterator[Boundary]:
    """The best ``k`` workspaces of a corner rig with convex bays (:func:`simple_workspaces`) as
    boundaries, best first, each checked as the enumeration checks a choice (Alg. 2): no longer than
    ``limit``, its loop not crossing.

    Parameters
    ----------
    g : VisibilityGraph
        The visibility graph of the rig (its environment and anchors).
    anchors : sequence of (x, y)
        The four corners, in order.
    limit : float
        Length limit L on the loop.
    k : int
        How many to yield at most.
    tasks : sequence of (x, y)
        Points every workspace must hold (§IV-B).
    tick : callable, optional
        Called once a share of the branch and bound; may raise to stop.

    Yields
    ------
    Boundary
        Each side a :class:`~cablebot.core.search.HomotopyPath` on ``g``: its word from the rays
        it crosses (§III-B), as the class search would give it.

    Raises
    ------
    ValueError
        The rig is not a corner rig (from :func:`simple_workspaces`).

    Examples
    --------
    >>> from cablebot.core import VisibilityGraph, load_level
    >>> lv = load_level("one-square")
    >>> g = VisibilityGraph(lv.environment, lv.anchors)
    >>> [[str(w) for w in b.words] for b in simple_boundaries(g, lv.anchors, 1000, 2)]  # the rays go up
    [['a', 'a^-1', '(empty)', '(empty)'], ['(empty)', '(empty)', '(empty)', '(empty)']]
    """
    for bays in simple_workspaces(g.env, anchors, limit * (1 + 1e-9) + 1e-9, k, tasks=tasks, tick=tick):
        b = make_boundary([side_path(g, side) for side in bay_sides(g.env, anchors, bays)])
        if b.length <= limit + _TOL and not loop_crosses(b.ring):  # the join's own tests
            yield b


def side_path(g: VisibilityGraph, points: list[Point]) -> HomotopyPath:
    """A side given by its polyline, whose vertices are the graph's: its word from the rays it
    crosses (§III-B), its length and vertex ids, as a class search gives them.

    Parameters
    ----------
    g : VisibilityGraph
        The graph whose vertices the polyline runs through.
    points : list of (x, y)
        The polyline, anchor to anchor.

    Returns
    -------
    HomotopyPath
        The side.

    Raises
    ------
    ValueError
        A vertex of the polyline is not one of the graph's.

    Examples
    --------
    >>> from cablebot.core import VisibilityGraph, load_level
    >>> lv = load_level("one-square")
    >>> p = side_path(VisibilityGraph(lv.environment, lv.anchors), [(0.0, 0.0), (200.0, 0.0)])
    >>> str(p.word), p.length
    ('(empty)', 200.0)
    """
    codes = reduce_codes(polyline_codes(points, g.env.reps))
    length = float(sum(math.dist(p, q) for p, q in itertools.pairwise(points)))
    vertices = [g.find(p) for p in points]
    found = [v for v in vertices if v is not None]
    if len(found) < len(vertices):
        raise ValueError(f"a side's polyline leaves the visibility graph's vertices: {points}")
    return HomotopyPath(Word.from_codes(codes, g.env.ids), length, tuple(points), tuple(found))
