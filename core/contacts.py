"""Contacts are solid (docs/design.md §3): the blocking geometry of an environment.

Obstacles that touch each other (along an edge, part of one, or at a single point) or touch a
wall form one solid: no path, cable or workspace side passes between them, since a cable cannot
go through a zero-width gap (paper §II-A assumes free space between obstacles; its peers'
test suites close such gaps too).  Each obstacle keeps its own representative point, ray and
letter: only the geometry that blocks motion changes.

The blocking geometry is a set of rings, each with the solid on its left:

- the union of the obstacles, plus a *frame* around the room when an obstacle reaches a wall
  (so an edge standing on the floor closes the floor under it);
- where solids touch at isolated points (*pinches*), the rings are re-joined into one boundary
  walk that visits the pinch once per free gap around it.  Every visit is a ring vertex with
  its own incoming and outgoing edge, so the free angle at it (its gap) decides convexity and
  which directions are free, exactly as at an ordinary corner.

A straight segment through a pinch is free only when both of its directions lie in the same
gap; the visibility test applies that rule to every visit of a pinch at once.

>>> from shapely.geometry import box
>>> rings = blocking_rings(10, 10, [box(2, 2, 4, 4), box(4, 4, 6, 6)])
>>> len(rings), sorted(map(tuple, pinch_points(rings).tolist()))
(1, [(4.0, 4.0)])
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.geometry.polygon import orient as shapely_orient

from .geometry import FloatArray, IntArray, Point

__all__ = ["touches_wall", "sealed_solid", "blocking_rings", "pinch_points", "pinch_groups",
           "passes_pinch"]


def touches_wall(width: float, height: float, polygons: Sequence[Polygon]) -> bool:
    """Does any obstacle reach the room's boundary (or beyond it)?"""
    for poly in polygons:
        x0, y0, x1, y1 = poly.bounds
        if x0 <= 0 or y0 <= 0 or x1 >= width or y1 >= height:
            return True
    return False


def _frame(width: float, height: float) -> Polygon:
    """The walls as a solid: a thick band around the room ``[0, W] x [0, H]``."""
    return box(-width, -height, 2 * width, 2 * height).difference(box(0, 0, width, height))


def sealed_solid(
    width: float, height: float, polygons: Sequence[Polygon], union: shapely.Geometry | None = None
) -> shapely.Geometry:
    """Union of the obstacles (``union``, when already known), and of the walls they touch."""
    solid = shapely.unary_union(list(polygons)) if union is None else union
    if touches_wall(width, height, polygons):
        return shapely.union(solid, _frame(width, height))
    return solid


def _oriented_rings(solid: shapely.Geometry, width: float) -> list[FloatArray]:
    """Rings of ``solid``, solid on the left; the frame's outer ring (never reached) is left out."""
    if solid is None or solid.is_empty:
        return []
    polys = list(solid.geoms) if isinstance(solid, MultiPolygon) else [solid]
    rings = []
    for poly in polys:
        if not isinstance(poly, Polygon):
            continue
        poly = shapely_orient(poly, sign=1.0)
        for ring in [poly.exterior, *poly.interiors]:
            pts = np.asarray(ring.coords, dtype=float)[:-1]
            if len(pts) and pts[:, 0].min() < -0.5 * width:
                continue
            rings.append(pts)
    return rings


def blocking_rings(
    width: float, height: float, polygons: Sequence[Polygon], sealed: shapely.Geometry | None = None
) -> list[FloatArray]:
    """The blocking rings of the module docstring, each ``(k, 2)`` with the solid on its left.

    ``sealed`` is :func:`sealed_solid` of the same arguments, when already computed.
    """
    solid = sealed_solid(width, height, polygons) if sealed is None else sealed
    rings = _oriented_rings(solid, width)
    if not rings:
        return rings
    return _rejoin_at_pinches(rings)


def pinch_groups(a: FloatArray) -> tuple[IntArray, int]:
    """For ring vertices ``a`` (concatenated rings): a group id per vertex visiting a pinch.

    Vertices at the same point share an id; every other vertex gets ``-1``.  Returns the ids and
    the number of groups.
    """
    if len(a) == 0:
        return np.zeros(0, int), 0
    _, inverse, counts = np.unique(a, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    shared = counts[inverse] >= 2
    groups = np.full(len(a), -1, int)
    if shared.any():
        _, groups[shared] = np.unique(inverse[shared], return_inverse=True)
    return groups, int(groups.max()) + 1 if shared.any() else 0


def pinch_points(rings: Sequence[FloatArray]) -> FloatArray:
    """The points where the blocking rings pinch (visited more than once), ``(m, 2)``."""
    if not rings:
        return np.zeros((0, 2))
    a = np.concatenate(rings)
    groups, _ = pinch_groups(a)
    return np.unique(a[groups >= 0], axis=0).reshape(-1, 2)


def _angle(v: FloatArray) -> float:
    return math.atan2(float(v[1]), float(v[0])) % (2 * math.pi)


def _rejoin_at_pinches(rings: list[FloatArray]) -> list[FloatArray]:
    """Re-link the boundary walks where they meet, so that one walk follows each free gap.

    Around a pinch the solid sectors (from a visit's outgoing edge counter-clockwise to its
    incoming edge) alternate with free gaps; arriving along a visit's incoming edge, the walk
    leaves along the outgoing edge that comes next counter-clockwise.
    """
    a = np.concatenate(rings)
    groups, n_groups = pinch_groups(a)
    if n_groups == 0:
        return rings
    counts = [len(r) for r in rings]
    starts = np.cumsum(counts) - counts
    nxt = np.concatenate([np.roll(np.arange(s, s + k), -1) for s, k in zip(starts, counts, strict=True)])
    prv = np.concatenate([np.roll(np.arange(s, s + k), 1) for s, k in zip(starts, counts, strict=True)])
    leave = np.arange(len(a))  # the visit whose outgoing edge follows arrival at each vertex
    for g in range(n_groups):
        visits = np.flatnonzero(groups == g)
        x = a[visits[0]]
        outs = sorted((_angle(a[nxt[v]] - x), int(v)) for v in visits)
        for v in visits:
            back = _angle(a[prv[v]] - x)
            later = [w for ang, w in outs if ang > back]
            leave[v] = later[0] if later else outs[0][1]
    return _walks(a, nxt, leave)


def _walks(a: FloatArray, nxt: IntArray, leave: IntArray) -> list[FloatArray]:
    """Trace the cycles of ``v -> leave[nxt[v]]`` and return their points."""
    seen = np.zeros(len(a), bool)
    out = []
    for s in range(len(a)):
        if seen[s]:
            continue
        walk, v = [], s
        while not seen[v]:
            seen[v] = True
            walk.append(v)
            v = int(leave[nxt[v]])
        out.append(a[walk])
    return out


def passes_pinch(rings: Sequence[FloatArray], x: Point, t: Point) -> bool:
    """Does a straight line through pinch ``x`` with direction ``t`` pass between solids?

    It is free only when ``t`` and ``-t`` both lie in one gap (the closed free angle of one
    visit); lines into a solid sector are blocked too.
    """
    for ring in rings:
        k = len(ring)
        for i in np.flatnonzero((ring[:, 0] == x[0]) & (ring[:, 1] == x[1])).tolist():
            eout, ein = ring[(i + 1) % k] - ring[i], ring[i - 1] - ring[i]
            if not (_strictly_solid(eout, ein, t) or _strictly_solid(eout, ein, (-t[0], -t[1]))):
                return False
    return True


def _strictly_solid(eout: FloatArray, ein: FloatArray, t: Point) -> bool:
    """Is direction ``t`` strictly inside the solid angle from ``eout`` counter-clockwise to ``ein``?"""
    c1 = eout[0] * t[1] - eout[1] * t[0] > 0
    c2 = t[0] * ein[1] - t[1] * ein[0] > 0
    convex = eout[0] * ein[1] - eout[1] * ein[0] > 0
    return bool(c1 and c2) if convex else bool(c1 or c2)
