"""Occlusion horizons: a cheap, conservative test that a corner-to-corner segment is blocked.

Building the visibility graph (paper §II-A, docs/design.md §4.1) tests every bitangent corner pair,
and in a cluttered room almost all of them are long and blocked: at 1,000 obstacles 2.5 M
candidates give 180 k edges, and a walk through the edge grid meets its first obstacle after
about ten cells.  Seen from a corner ``u``, the obstacles around it hide whole angular sectors.
Split the directions around ``u`` into :data:`SECTORS` equal sectors.  When a convex piece
``T`` of an obstacle (the obstacle itself when convex, else a triangle of it) covers a sector
strictly, every ray from ``u`` in that sector passes through ``T``'s interior, and has entered
it by the distance of ``T``'s farthest vertex; a segment from ``u`` in that sector and longer
than that crosses an obstacle's interior, so it is blocked.  The *horizon* of ``(u, sector)``
is the least such distance.  Near pieces are measured by their own angular extent, far ones by
the disc inscribed in them (entered by the distance of its centre).

The test only ever says "blocked", with margins (angles by ``1e-9`` rad, lengths by a relative
``1e-9``): whatever lies near a sector's edge or a horizon goes on to the exact test, which
alone decides that a segment is visible.  At 1,000 obstacles it leaves 0.65 M of the 2.5 M
candidates to that test (0.18 M of them visible).  It costs more than it saves below about
1,000 corners, and the build uses it from there on.

>>> import numpy as np
>>> square = np.array([[[4.0, -1.0], [6.0, -1.0], [6.0, 1.0], [4.0, 1.0]]])
>>> h = horizons(np.array([[0.0, 0.0]]), square, sectors=64)
>>> beyond_horizon(h, np.array([0, 0]), np.array([[0.0, 0.0]] * 2), np.array([[10.0, 0.0], [3.0, 0.0]])).tolist()
[True, False]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely

from .geometry import BoolArray, FloatArray, IntArray

__all__ = ["convex_pieces", "horizons", "beyond_horizon", "SECTORS", "NEAR"]

SECTORS = 512
"""Directions around a point, in equal sectors (more: tighter horizons, more updates)."""
NEAR = 4.0
"""Pieces whose own extent is measured: those within this many piece spacings (the side of the
square each piece would have if they tiled the points' bounding box).  Farther pieces stand for
their inscribed discs, which are cheaper and cover less."""

_ANGLE = 1e-9  # rad: a sector must lie this far inside a piece's angular extent
_LENGTH = 1e-9  # relative: a segment must be this much longer than the horizon
_BLOCK = 1 << 21  # point x piece entries per block (bounded memory)


def convex_pieces(polygons: Sequence[shapely.Polygon]) -> FloatArray:
    """Convex polygons inside the obstacles, padded to one shape ``(m, k, 2)``.

    A convex obstacle is one piece; a concave one is split into the triangles of its
    constrained Delaunay triangulation (shapely), keeping only triangles that lie within it.
    Padding repeats a piece's last vertex, which changes neither its angular extent nor its
    farthest vertex.
    """
    rings: list[FloatArray] = []
    for poly in polygons:
        ring = np.asarray(poly.exterior.coords, float)[:-1]
        if _convex(ring):
            rings.append(ring)
            continue
        tris = shapely.get_parts(shapely.constrained_delaunay_triangles(poly))
        rings += [np.asarray(t.exterior.coords, float)[:-1] for t in tris[shapely.within(tris, poly)] if t.area > 0]
    if not rings:
        return np.zeros((0, 3, 2))
    k = max(len(r) for r in rings)
    return np.stack([np.concatenate([r, np.repeat(r[-1:], k - len(r), axis=0)]) for r in rings])


def _convex(ring: FloatArray) -> bool:
    """Do the corners of a simple ring all turn the same way (collinear ones allowed)?"""
    e = np.roll(ring, -1, axis=0) - ring
    turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    return bool(len(ring) >= 3 and ((turn >= 0).all() or (turn <= 0).all()) and (turn != 0).any())


def horizons(points: FloatArray, pieces: FloatArray, sectors: int = SECTORS) -> FloatArray:
    """For each point and sector, the distance beyond which a segment from it is blocked.

    ``points``: shape ``(n, 2)``, none inside a piece's interior (obstacle corners, free points).
    ``pieces``: from :func:`convex_pieces`.  Returns shape ``(n, sectors)``, ``inf`` where no
    piece covers the sector.  Every piece is seen as its inscribed disc (of radius ``r``, at
    distance ``d``: it spans ``2 asin(r / d)``, and a ray inside that span has entered it by
    ``d``), examined up to ``r / sin(sector angle)``, beyond which it covers no whole sector;
    pieces within :data:`NEAR` spacings also with their own angular extent (entered by their
    farthest vertex).
    """
    n = len(points)
    out = np.full(n * sectors, np.inf)
    if n == 0 or len(pieces) == 0:
        return out.reshape(n, sectors)
    centre, inner = _discs(pieces)
    width = 2 * math.pi / sectors
    reach2 = (inner / math.sin(width)) ** 2
    span = np.maximum(points.max(axis=0) - points.min(axis=0), 1e-9)
    near2 = NEAR * NEAR * float(span[0] * span[1]) / len(pieces)
    step = max(1, _BLOCK // len(pieces))
    for s in range(0, n, step):
        p = points[s : s + step]
        rx = centre[None, :, 0] - p[:, None, 0]
        ry = centre[None, :, 1] - p[:, None, 1]
        d2 = rx * rx + ry * ry
        u, t = np.nonzero((d2 < reach2[None, :]) & (d2 > inner[None, :] ** 2))
        d = np.sqrt(d2[u, t])
        half = np.arcsin(inner[t] / d)
        base = np.arctan2(ry[u, t], rx[u, t])
        _lower(out, s + u, base - half, base + half, d, width)
        u, t = np.nonzero(d2 < near2)
        _polygon_extents(out, s + u, pieces[t] - p[u][:, None, :], rx[u, t], ry[u, t], width)
    return out.reshape(n, sectors)


def _discs(pieces: FloatArray) -> tuple[FloatArray, FloatArray]:
    """For each convex piece, a disc inside it: its centre (the vertices' mean) and radius."""
    centre = pieces.mean(axis=1)
    e = np.roll(pieces, -1, axis=1) - pieces
    el = np.hypot(e[..., 0], e[..., 1])
    rel = centre[:, None, :] - pieces
    side = np.abs(e[..., 0] * rel[..., 1] - e[..., 1] * rel[..., 0])
    line = np.where(el > 0, side / np.where(el > 0, el, 1.0), np.inf)  # padding repeats a vertex
    return centre, line.min(axis=1) * (1 - 1e-9)


def _polygon_extents(out: FloatArray, who: IntArray, rel: FloatArray, cx: FloatArray, cy: FloatArray,
                     width: float) -> None:
    """Lower the horizons of points ``who`` by pieces seen at ``rel`` (vertices minus point).

    ``(cx, cy)``: each piece's centre from its point.  A piece with a vertex not strictly ahead
    (in the centre's half-plane) is near enough, or touches the point, and is left to the discs.
    """
    dot = cx[:, None] * rel[..., 0] + cy[:, None] * rel[..., 1]
    ok = dot.min(axis=1) > 0
    who, rel, dot, cx, cy = who[ok], rel[ok], dot[ok], cx[ok], cy[ok]
    tan = (cx[:, None] * rel[..., 1] - cy[:, None] * rel[..., 0]) / dot
    base = np.arctan2(cy, cx)
    far = np.sqrt((rel**2).sum(axis=2).max(axis=1))
    _lower(out, who, base + np.arctan(tan.min(axis=1)), base + np.arctan(tan.max(axis=1)), far, width)


def _lower(out: FloatArray, who: IntArray, lo: FloatArray, hi: FloatArray, far: FloatArray, width: float) -> None:
    """Lower ``out`` (rows of sectors, flat) to ``far`` on the sectors strictly inside ``(lo, hi)``."""
    sectors = round(2 * math.pi / width)
    first = np.ceil((lo + _ANGLE) / width).astype(np.int64)
    count = np.floor((hi - _ANGLE) / width).astype(np.int64) - first
    keep = count > 0
    who, first, count, far = who[keep], first[keep], count[keep], far[keep]
    rows = np.repeat(np.arange(len(first)), count)
    sector = (np.repeat(first - np.cumsum(count) + count, count) + np.arange(len(rows))) % sectors
    np.minimum.at(out, who[rows] * sectors + sector, far[rows] * (1 + 1e-12))


def beyond_horizon(h: FloatArray, start: IntArray, P: FloatArray, Q: FloatArray) -> BoolArray:
    """For each segment ``P[k] -> Q[k]``, starting at point ``start[k]`` of ``h``: surely blocked?"""
    sectors = h.shape[1]
    d = Q - P
    length = np.hypot(d[:, 0], d[:, 1])
    angle = np.arctan2(d[:, 1], d[:, 0]) % (2 * math.pi)
    sector = np.minimum((angle / (2 * math.pi / sectors)).astype(np.int64), sectors - 1)
    blocked: BoolArray = length > h[start, sector] * (1 + _LENGTH)
    return blocked
