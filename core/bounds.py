"""Admissible bounds on the valid workspaces of a level, for the best-first search (§III-G, §IV).

Two relaxations that no valid workspace can beat, each proved from Proposition 1 (the loop's
concatenated word is empty, so the loop is null-homotopic: its winding number around every
obstacle is zero) and from the loop being weakly simple (§III-E):

* **Exclusion: a lower bound on the loop's length.**  Let ``a_i -> a_i+1`` be the chords of the
  anchor polygon.  The loop is the chord polygon with each chord replaced by its path, so at a
  point ``q`` inside an obstacle ``wind(loop, q) = wind(chords, q) + sum_i wind(path_i chord_i^-1, q)``.
  Where the chord polygon winds round ``q`` (four corner winches wind round every obstacle), some
  side ``i`` must wind round ``q`` too.  The ray from ``q`` perpendicular to chord ``i``, away
  from its line, never meets the chord, so it meets path ``i``, at a point ``p`` farther from the
  line than ``q``; along that perpendicular ``|a_i x| + |x a_i+1|`` grows with the distance from the
  line, so side ``i`` is at least ``E_i(q) = |a_i q| + |q a_i+1|`` long.  When chord ``i`` does not
  meet the obstacle, its winding is the same at every point of the obstacle, and ``E_i`` may take
  the obstacle's farthest vertex.  The least total over every assignment of the obstacles to
  sides is a lower bound on every valid loop's length (:func:`exclusion_length`).
* **Area.**  A weakly simple null-homotopic loop encloses no obstacle, so its area is at most the
  free area of the room (:func:`free_area`).  The shoelace area is a sum of per-side terms
  ``s_i = 1/2 sum (x_a y_b - x_b y_a)`` over the side's segments (relative to the origin); a side
  of length at most ``c`` between anchors ``d`` apart has ``s_i <= tri_i + dido(c, d)`` where
  ``tri_i`` is the chord's term and :func:`dido` is the area between a circular arc of length
  ``c`` and its chord (Dido's problem; the proof closes the side with the complementary arc of
  that circle and applies the isoperimetric inequality, which holds for any closed curve since
  ``|int w| <= int w^2 <= P^2 / 4 pi``, Banchoff-Pohl).

>>> from cablebot.core.environment import Environment, Obstacle
>>> sq = Obstacle.make("a", [(90, 90), (110, 90), (110, 110), (90, 110)], (100, 100))
>>> env = Environment(200, 200, (sq,))
>>> corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
>>> round(exclusion_length(env, corners, [200.0] * 4), 3)  # a side reaches past the far corner
897.69
>>> free_area(env)
39600.0
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import shapely

from .environment import Environment
from .geometry import Point

__all__ = ["exclusion_needs", "exclusion_length", "free_area", "dido", "chord_term", "side_term"]

_ASSIGNMENTS = 2_000_000
"""Most threshold combinations :func:`exclusion_length` tries exactly (else a weaker bound)."""


def _winding(poly: Sequence[Point], q: Point) -> int:
    """Winding number of the closed polygon ``poly`` round ``q`` (0 when ``q`` is on it)."""
    w = 0
    n = len(poly)
    x, y = q
    for i in range(n):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % n]
        side = (bx - ax) * (y - ay) - (by - ay) * (x - ax)
        if side == 0 and min(ax, bx) <= x <= max(ax, bx) and min(ay, by) <= y <= max(ay, by):
            return 0
        if ay <= y < by and side > 0:
            w += 1
        elif by <= y < ay and side < 0:
            w -= 1
    return w


def exclusion_needs(env: Environment, anchors: Sequence[Point]) -> np.ndarray:
    """``E[o, i]``: how long side ``i`` must be to wind round obstacle ``o`` (rows: the obstacles
    the chord polygon winds round, which some side must exclude; see the module docstring)."""
    n = len(anchors)
    rows = []
    for o in env.obstacles:
        q = (float(o.rep[0]), float(o.rep[1]))
        if _winding(anchors, q) == 0:
            continue
        poly = o.polygon
        row = []
        for i in range(n):
            a, b = anchors[i], anchors[(i + 1) % n]
            crossed = shapely.LineString([a, b]).intersects(poly) and not shapely.LineString([a, b]).touches(poly)
            pts = [q] if crossed else [(float(x), float(y)) for x, y in o.points]
            row.append(max(math.dist(a, p) + math.dist(p, b) for p in pts))
        rows.append(row)
    return np.asarray(rows, dtype=float).reshape(-1, n)


def exclusion_length(env: Environment, anchors: Sequence[Point], firsts: Sequence[float]) -> float:
    """A lower bound on the length of every valid loop: each side at least its shortest path
    (``firsts``), and every obstacle the chord polygon winds round excluded by some side.

    Exact over every assignment of obstacles to sides while that is small enough (the first
    ``n - 1`` sides' thresholds are enumerated, the last side takes what is left); otherwise the
    weaker ``sum(firsts) + max_o min_i (E_i(o) - first_i)``.
    """
    need = exclusion_needs(env, anchors)
    base = np.asarray(firsts, dtype=float)
    if len(need) == 0:
        return float(base.sum())
    extra = np.maximum(need - base, 0.0)  # what each side must add to exclude each obstacle
    m, n = extra.shape
    cands = [np.unique(np.concatenate([[0.0], extra[:, i]])) for i in range(n - 1)]
    if math.prod(len(c) for c in cands) * m > _ASSIGNMENTS:
        return float(base.sum() + extra.min(axis=1).max())
    best = math.inf
    for ts in itertools.product(*cands):
        covered = np.zeros(m, dtype=bool)
        for i, t in enumerate(ts):
            covered |= extra[:, i] <= t
        last = float(extra[~covered, n - 1].max(initial=0.0))
        best = min(best, sum(ts) + last)
    return float(base.sum() + best)


def free_area(env: Environment) -> float:
    """The room's area less the obstacles' (touching obstacles counted once)."""
    return float(env.width * env.height - env.solid.area)


def dido(length: float, chord: float) -> float:
    """The largest area between a curve of ``length`` and the chord of its ends ``chord`` apart.

    The circular arc of that length over that chord (a half-disc when ``length = pi chord / 2``;
    beyond, a larger part of a disc).  ``length < chord``: no such curve, 0.

    >>> round(dido(math.pi * 5, 10.0), 6) == round(math.pi * 25 / 2, 6), dido(10.0, 10.0)
    (True, 0.0)
    """
    if not length > chord:
        return 0.0
    if chord <= 0:
        return length * length / (4 * math.pi)
    # the arc subtends 2t at the centre: length = 2 R t, chord = 2 R sin t, t in (0, pi)
    ratio = chord / length
    lo, hi = 1e-12, math.pi
    for _ in range(100):
        t = 0.5 * (lo + hi)
        if math.sin(t) / t > ratio:
            lo = t
        else:
            hi = t
    t = hi  # sin(t) / t decreases on (0, pi): hi errs towards the larger arc, hence the larger area
    r = length / (2 * t)
    return r * r * (t - math.sin(t) * math.cos(t))


def chord_term(a: Point, b: Point) -> float:
    """The straight segment's shoelace term ``(x_a y_b - x_b y_a) / 2``."""
    return 0.5 * (a[0] * b[1] - b[0] * a[1])


def side_term(points: Sequence[Point]) -> float:
    """A polyline's shoelace term: the loop's signed area is the sum of its sides' terms."""
    return float(sum(chord_term(p, q) for p, q in itertools.pairwise(points)))
