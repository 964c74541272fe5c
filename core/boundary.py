"""Workspace boundaries: closed loops of shortest paths between neighbouring anchors (paper §III-D..H).

A :class:`Boundary` holds one shortest path per neighbouring anchor pair; ``paths[i]`` runs
from anchor ``i`` to anchor ``i + 1`` (mod n).  This module also decides the geometric half of
validity (docs/design.md §4.3): a path *self-tangles* when its polyline is not simple (it crosses or
revisits itself, as a path winding twice round an obstacle does), and the loop must have no
*proper crossing* -- paths may touch or share segments, but never pass through each other.

All predicates are orientation tests on the vertices.  Boundary vertices are anchors and
obstacle corners, so on a level's grid the tests are exact.

>>> from cablebot.core.search import HomotopyPath
>>> from cablebot.core.freegroup import Word
>>> sq = [(0.0, 0.0), (0.0, 10.0), (10.0, 10.0), (10.0, 0.0)]
>>> paths = [HomotopyPath(Word(), 10.0, (sq[i], sq[(i + 1) % 4]), ()) for i in range(4)]
>>> b = make_boundary(paths)
>>> b.area, b.length, b.contains((5, 5)), b.contains((10, 5)), b.contains((11, 5))
(100.0, 40.0, True, True, False)
>>> loop_crosses([(0, 0), (10, 10), (10, 0), (0, 10)])
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import LineString, Polygon

from .freegroup import Word
from .geometry import Point, on_segment, orient, segments_meet, signed_area
from .search import HomotopyPath

__all__ = ["Boundary", "make_boundary", "self_tangles", "loop_crosses", "boundary_ring", "loop_region"]


@dataclass(frozen=True)
class Boundary:
    """A closed workspace boundary made of one path per neighbouring anchor pair (§III-D).

    ``ring`` lists the loop's vertices in order without repeating the first; ``area`` is the
    shoelace area (§III-H), always non-negative.

    Parameters
    ----------
    paths : tuple of HomotopyPath
        ``paths[i]`` runs from anchor ``i`` to anchor ``i + 1`` (mod n, numbering from 0).
    length : float
        The loop's length, the sum of the paths' lengths.
    ring : tuple of (float, float)
        The loop's vertices in order, the first not repeated.
    area : float
        The shoelace area enclosed (§III-H), non-negative.

    Examples
    --------
    >>> from cablebot.core import boundary_from_cables, load_level
    >>> lv = load_level("one-square")
    >>> b = boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables)
    >>> [str(w) for w in b.words], round(b.length, 3), b.area
    (['(empty)', '(empty)', '(empty)', '(empty)'], 928.444, 25600.0)
    >>> b.contains(lv.robot), b.contains((100, 150)), b.connected  # the square is outside
    (True, False, True)
    """

    paths: tuple[HomotopyPath, ...]
    length: float
    ring: tuple[Point, ...]
    area: float

    @property
    def words(self) -> tuple[Word, ...]:
        """The h-signature of each path, ``words[i]`` for the pair ``(c_i, c_i+1)``."""
        return tuple(p.word for p in self.paths)

    @cached_property
    def polygon(self) -> shapely.Geometry:
        """The enclosed region as a shapely polygon (see :func:`loop_region`)."""
        return loop_region(self.ring)

    def contains(self, p: Sequence[float]) -> bool:
        """True when ``p`` is inside the workspace or on its boundary."""
        return ring_contains(self.ring, (float(p[0]), float(p[1])))

    @cached_property
    def faces(self) -> tuple[float, ...]:
        """Areas of the enclosed region's faces, largest first (§III-H).

        One for a simple loop.  After obstacles move (§IV-C) a deformed loop can pinch: a
        segment the cable runs twice joins two faces, and the workspace is not connected
        (a robot cannot pass from one face to the other).
        """
        region = self.polygon
        parts = list(getattr(region, "geoms", [region]))
        return tuple(sorted((float(g.area) for g in parts if g.area > 0), reverse=True))

    @property
    def connected(self) -> bool:
        """One face: the robot can move between any two points of the workspace."""
        return len(self.faces) <= 1

    def describe_area(self) -> str:
        """``"16200.0"``, or ``"11612.5 in 2 faces (7675 + 3937.5), not connected"`` when pinched."""
        if self.connected:
            return f"{self.area:.1f}"
        parts = " + ".join(f"{a:g}" for a in self.faces)
        return f"{self.area:.1f} in {len(self.faces)} faces ({parts}), not connected"

    def on_ring(self, p: Sequence[float]) -> bool:
        """True when ``p`` lies on the boundary loop itself (where an H-signature is undefined)."""
        q = (float(p[0]), float(p[1]))
        n = len(self.ring)
        return any(orient(self.ring[i], self.ring[(i + 1) % n], q) == 0
                   and on_segment(self.ring[i], self.ring[(i + 1) % n], q) for i in range(n))

    def closed(self) -> list[Point]:
        """The loop as a closed polyline (first point repeated at the end)."""
        return [*self.ring, self.ring[0]]

    def sort_key(self) -> tuple[float, float, tuple[str, ...]]:
        """Largest area first, then shortest, then by words: a deterministic total order."""
        return (-round(self.area, 6), round(self.length, 6), tuple(str(w) for w in self.words))


def loop_region(ring: Sequence[Point]) -> shapely.Geometry:
    """The region a closed loop encloses, as a shapely geometry (§III-H).

    A loop that touches itself (a lasso round a moved obstacle, say) is not a valid shapely
    ring; its region is the union of the faces of the noded loop that it encloses (odd
    crossing number), which ``make_valid`` would get wrong by filling the lasso's hole.

    Parameters
    ----------
    ring : sequence of (float, float)
        The loop's vertices.

    Returns
    -------
    shapely.Geometry
        The enclosed region (a polygon or a union of faces).

    Examples
    --------
    >>> loop_region([(0, 0), (4, 0), (4, 4), (0, 4)]).area
    16.0
    >>> r = loop_region([(0, 0), (2, 0), (2, 2), (4, 2), (4, 4), (2, 4), (2, 2), (0, 2)])  # touches at (2, 2)
    >>> r.geom_type, r.area
    ('MultiPolygon', 8.0)
    """
    poly = Polygon(ring) if len(ring) >= 3 else Polygon()
    if poly.is_valid:
        return poly
    faces = shapely.polygonize(shapely.node(LineString([*ring, ring[0]])).geoms).geoms
    inside = [f for f in faces if ring_contains(ring, _interior_point(f))]
    return shapely.unary_union(inside) if inside else Polygon()


def _interior_point(face: Polygon) -> Point:
    p = face.representative_point()
    return (float(p.x), float(p.y))


def boundary_ring(paths: Sequence[HomotopyPath]) -> tuple[Point, ...]:
    """The loop's vertices: each path's points without its last (the next path's first)."""
    ring: list[Point] = []
    for p in paths:
        ring.extend(p.points[:-1])
    return tuple(ring)


def make_boundary(paths: Sequence[HomotopyPath]) -> Boundary:
    """Assemble a :class:`Boundary` (no validity check; see :mod:`cablebot.core.workspace`).

    Parameters
    ----------
    paths : sequence of HomotopyPath
        ``paths[i]`` from anchor ``i`` to anchor ``i + 1``.

    Returns
    -------
    Boundary
        The boundary (words, length, area, ring).

    Examples
    --------
    >>> from cablebot.core import Environment, VisibilityGraph, shortest_path
    >>> g = VisibilityGraph(Environment(10, 10))
    >>> corners = [(0, 0), (0, 10), (10, 10), (10, 0)]
    >>> b = make_boundary([shortest_path(g, corners[i], corners[(i + 1) % 4]) for i in range(4)])
    >>> b.area, b.length, b.ring
    (100.0, 40.0, ((0.0, 0.0), (0.0, 10.0), (10.0, 10.0), (10.0, 0.0)))
    """
    ring = boundary_ring(paths)
    return Boundary(tuple(paths), float(sum(p.length for p in paths)), ring, abs(signed_area(ring)))


def self_tangles(points: Sequence[Point]) -> bool:
    """Is the polyline not simple: does it revisit a vertex or touch/cross one of its segments?

    Consecutive segments share their joint; anything more is a tangle (Alg. 2, line 7).

    Parameters
    ----------
    points : sequence of (float, float)
        The polyline.

    Returns
    -------
    bool
        True when the polyline is not simple.

    Examples
    --------
    >>> self_tangles([(0, 0), (4, 0), (4, 4)]), self_tangles([(0, 0), (4, 0), (4, 4), (2, -1)])
    (False, True)
    """
    if len(set(points)) != len(points):
        return True
    segs = len(points) - 1
    for i in range(segs):
        for j in range(i + 2, segs):
            if segments_meet(points[i], points[i + 1], points[j], points[j + 1]):
                return True
    return False


def loop_crosses(ring: Sequence[Point]) -> bool:
    """Does the closed loop through ``ring`` cross itself (§III-E, docs/design.md §4.3)?

    Touching itself and running along a shared segment are allowed; passing through is not.
    Cheap tests settle most loops: two segments crossing at a point interior to both, a vertex
    inside another segment with its neighbours strictly on opposite sides, or two visits of
    one point whose directions interleave around it.  A loop that touches itself and passes
    those is settled exactly by its faces: it is weakly simple exactly when every bounded face
    of the noded loop is enclosed once, with one orientation, i.e. when their areas add up to
    the shoelace area (a crossing makes a neighbouring face's winding 0, 2 or opposite).

    Parameters
    ----------
    ring : sequence of (float, float)
        The loop's vertices (not repeating the first).

    Returns
    -------
    bool
        True when the loop passes through itself.

    Examples
    --------
    >>> loop_crosses([(0, 0), (0, 10), (10, 10), (10, 0)]), loop_crosses([(0, 0), (10, 10), (10, 0), (0, 10)])
    (False, True)
    >>> loop_crosses([(0, 0), (2, 0), (2, 2), (4, 2), (4, 4), (2, 4), (2, 2), (0, 2)])  # a touch is allowed
    False
    """
    if len(ring) < 4:
        return False
    crossing, touching = _segment_crossing(np.asarray(ring, dtype=float))
    if crossing:
        return True
    repeated = len(set(ring)) < len(ring)
    if not (touching or repeated):
        return False
    if repeated and _shared_vertex_crossing(ring):
        return True
    return _faces_disagree(ring)


def _segment_crossing(pts: NDArray[np.float64]) -> tuple[bool, bool]:
    """``(crosses, touches)``: definite crossings, and whether a vertex lies inside a segment."""
    n = len(pts)
    d = np.roll(pts, -1, axis=0) - pts
    rel = pts[None, :, :] - pts[:, None, :]  # rel[i, j] = a[j] - a[i]
    side = d[:, None, 0] * rel[:, :, 1] - d[:, None, 1] * rel[:, :, 0]  # side of a[j] w.r.t. segment i
    side_next = np.roll(side, -1, axis=1)
    straddle = side * side_next < 0
    if (straddle & straddle.T).any():
        return True, True
    along = rel[:, :, 0] * d[:, None, 0] + rel[:, :, 1] * d[:, None, 1]
    seg, k = np.nonzero((side == 0) & (along > 0) & (along < (d * d).sum(axis=1)[:, None]))
    if len(seg) == 0:  # no vertex lies strictly inside another segment
        return False, False
    before, after = side[seg, (k - 1) % n], side_next[seg, k]
    return bool((before * after < 0).any()), True


def _faces_disagree(ring: Sequence[Point]) -> bool:
    """Do the bounded faces of the noded loop cover more than its shoelace area?"""
    faces = shapely.polygonize(shapely.node(LineString([*ring, ring[0]])).geoms)
    total = sum(f.area for f in faces.geoms)
    return not math.isclose(total, abs(signed_area(ring)), rel_tol=1e-9, abs_tol=1e-6)


def _shared_vertex_crossing(ring: Sequence[Point]) -> bool:
    n = len(ring)
    seen: dict[Point, list[int]] = {}
    for i, p in enumerate(ring):
        seen.setdefault(p, []).append(i)
    for p, visits in seen.items():
        for x in range(len(visits)):
            for y in range(x + 1, len(visits)):
                i, j = visits[x], visits[y]
                if _interleave(p, ring[i - 1], ring[(i + 1) % n], ring[j - 1], ring[(j + 1) % n]):
                    return True
    return False


def _interleave(p: Point, a1: Point, a2: Point, b1: Point, b2: Point) -> bool:
    """Do the directions ``p->b1`` and ``p->b2`` lie strictly on opposite sides of the pass ``a1 p a2``?"""
    def ang(q: Point) -> float:
        return math.atan2(q[1] - p[1], q[0] - p[0])

    t1, t2 = ang(a1), ang(a2)
    if ang(b1) in (t1, t2) or ang(b2) in (t1, t2):
        return False  # a shared direction is a touch along a segment, not a crossing

    def between(t: float) -> bool:  # strictly inside the counter-clockwise sweep t1 -> t2
        return 0 < (t - t1) % (2 * math.pi) < (t2 - t1) % (2 * math.pi)

    return between(ang(b1)) != between(ang(b2))


def ring_contains(ring: Sequence[Point], p: Point) -> bool:
    """Point in the closed region of a (weakly) simple loop: on an edge, or odd crossing number."""
    n = len(ring)
    if n == 0:
        return False
    inside = False
    x, y = p
    for i in range(n):
        a, b = ring[i], ring[(i + 1) % n]
        if orient(a, b, p) == 0 and on_segment(a, b, p):
            return True
        if (a[1] > y) != (b[1] > y):
            xc = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if xc > x:
                inside = not inside
    return inside
