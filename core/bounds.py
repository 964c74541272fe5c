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
from typing import TYPE_CHECKING

import numpy as np
import shapely

from .environment import Environment
from .geometry import Point

if TYPE_CHECKING:
    from .untangled import Trail

__all__ = ["exclusion_needs", "exclusion_table", "exclusion_length", "side_caps", "ClassFilter", "free_area",
           "dido", "chord_term", "side_term", "trail_term"]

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
    return exclusion_table(env, anchors)[1]


def exclusion_table(env: Environment, anchors: Sequence[Point]) -> tuple[list[int], np.ndarray]:
    """The obstacles (indices) the chord polygon winds round, and :func:`exclusion_needs`."""
    n = len(anchors)
    rows, which = [], []
    for j, o in enumerate(env.obstacles):
        q = (float(o.rep[0]), float(o.rep[1]))
        if _winding(anchors, q) == 0:
            continue
        which.append(j)
        poly = o.polygon
        row = []
        for i in range(n):
            a, b = anchors[i], anchors[(i + 1) % n]
            crossed = shapely.LineString([a, b]).intersects(poly) and not shapely.LineString([a, b]).touches(poly)
            pts = [q] if crossed else [(float(x), float(y)) for x, y in o.points]
            row.append(max(math.dist(a, p) + math.dist(p, b) for p in pts))
        rows.append(row)
    return which, np.asarray(rows, dtype=float).reshape(-1, n)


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
    return float(base.sum() + _least_extra(np.maximum(need - base, 0.0)))


def free_area(env: Environment) -> float:
    """The room's area less the obstacles' (touching obstacles counted once).

    Every workspace lies in the free space, so this bounds any workspace's area from above.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.

    Returns
    -------
    float
        The free area.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, free_area, load_level
    >>> free_area(load_level("one-square").environment)  # 200 x 200 less a 40 x 40 square
    38400.0
    >>> left = Obstacle.make("a", [(2, 2), (4, 2), (4, 4), (2, 4)], (3, 3))
    >>> right = Obstacle.make("b", [(4, 2), (6, 2), (6, 4), (4, 4)], (5, 3))
    >>> free_area(Environment(10, 10, (left, right)))  # two squares sharing an edge
    92.0
    """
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


def _least_extra(extra: np.ndarray) -> float:
    """The least total extra length over every assignment of the rows (obstacles) to the columns
    (sides): each side pays the largest extra of the obstacles it excludes.

    The first ``n - 1`` sides' payments range over their candidate values (0 or some row's
    extra), broadcast against each other; the last side pays for what they leave.  Beyond
    :data:`_ASSIGNMENTS` combinations: the weaker bound of the dearest obstacle on its cheapest side.
    """
    m, n = extra.shape
    if m == 0:
        return 0.0
    cands = [np.unique(np.concatenate([[0.0], extra[:, i]])) for i in range(n - 1)]
    if math.prod(len(c) for c in cands) * m > _ASSIGNMENTS:
        return float(extra.min(axis=1).max())
    shape = [len(c) for c in cands]
    covered = np.zeros([*shape, m], dtype=bool)
    paid = np.zeros(shape)
    for i, c in enumerate(cands):
        view = [1] * (n - 1)
        view[i] = len(c)
        covered |= extra[:, i] <= c.reshape(*view, 1)
        paid = paid + c.reshape(view)
    last = np.where(covered, 0.0, extra[:, n - 1]).max(axis=-1)
    return float((paid + last).min())


def side_caps(env: Environment, anchors: Sequence[Point], firsts: Sequence[float], limit: float) -> list[float]:
    """How long each side of a valid loop of length at most ``limit`` can be.

    Side ``i`` of length ``l`` excludes only the obstacles with ``E_i(o) <= l``; the other sides
    must exclude the rest, which costs them at least :func:`_least_extra` beyond their shortest
    paths.  So ``l + sum_(j != i) first_j + extra_others(l) <= limit``; between two consecutive
    ``E_i`` values the left side grows with ``l``, which gives the largest feasible ``l``
    (``-inf`` when none is).  Without obstacles to exclude: ``limit - sum_(j != i) first_j``.
    """
    need = exclusion_needs(env, anchors)
    base = np.asarray(firsts, dtype=float)
    n = len(base)
    caps = []
    for i in range(n):
        others = float(base.sum() - base[i])
        if len(need) == 0:
            caps.append(limit - others)
            continue
        rest = np.delete(np.maximum(need - base, 0.0), i, axis=1)
        e = need[:, i]
        edges = sorted({float(base[i]), *(float(x) for x in e if x > base[i])})
        best = -math.inf
        for k, lo in enumerate(edges):
            hi = edges[k + 1] if k + 1 < len(edges) else math.inf
            top = limit - others - _least_extra(rest[e > lo])
            if top >= lo:
                best = max(best, min(hi, top))
        caps.append(best)
    return caps


class ClassFilter:
    """Which classes of a side can be in a valid loop of length at most ``limit``, by exclusion.

    A class of side ``i`` winds round the obstacles where its path, closed by the chord back,
    has a non-zero winding number: the exponent sums of its code word less the chord's.  Every
    obstacle the chord polygon winds round and the class does not must be excluded by another
    side ``j``, which is then at least ``E_j(o)`` long.  So a class of length ``l`` is kept only
    when ``l + sum_(j != i) first_j + max_o min_(j != i) (E_j(o) - first_j) <= limit`` over
    those obstacles (the dearest of them, on its cheapest other side).
    """

    def __init__(self, env: Environment, anchors: Sequence[Point], firsts: Sequence[float], limit: float) -> None:
        from .homotopy import polyline_codes

        which, need = exclusion_table(env, anchors)
        self.which = np.asarray(which, dtype=np.intp)
        base = np.asarray(firsts, dtype=float)
        n = len(base)
        extra = np.maximum(need - base, 0.0)
        self.cheapest = [np.delete(extra, i, axis=1).min(axis=1, initial=math.inf) if n > 1
                         else np.full(len(which), math.inf) for i in range(n)]
        self.room = [limit - float(base.sum() - base[i]) for i in range(n)]
        self.letters = len(env.obstacles)
        self.chords = [self._exponents(polyline_codes([anchors[i], anchors[(i + 1) % n]], env.reps))
                       for i in range(n)]

    def _exponents(self, codes: Sequence[int]) -> np.ndarray:
        out = np.zeros(self.letters + 1, dtype=np.int64)
        for c in codes:
            out[abs(c)] += 1 if c > 0 else -1
        return out[1:]

    def keeps(self, i: int, lengths: Sequence[float], codes: Sequence[Sequence[int]]) -> np.ndarray:
        """For each class ``codes[k]`` (of ``lengths[k]``): may it be side ``i`` of a valid loop?"""
        count = len(lengths)
        if len(self.which) == 0 or count == 0:
            return np.ones(count, dtype=bool)
        sizes = np.fromiter((len(c) for c in codes), dtype=np.intp, count=count)
        flat = np.fromiter(itertools.chain.from_iterable(codes), dtype=np.int64, count=int(sizes.sum()))
        exps = np.zeros((count, self.letters + 1), dtype=np.int64)
        np.add.at(exps, (np.repeat(np.arange(count), sizes), np.abs(flat)), np.sign(flat))
        winds = (exps[:, 1:] - self.chords[i])[:, self.which] != 0
        dearest = np.where(winds, 0.0, self.cheapest[i]).max(axis=1)
        slack = 1e-9 * max(1.0, abs(self.room[i])) + 1e-7
        ok: np.ndarray = np.asarray(lengths, dtype=float) + dearest <= self.room[i] + slack
        return ok


def trail_term(trail: Trail, pts: Sequence[Point]) -> float:
    """:func:`side_term` of a class's path, read backwards from its trail (the linked list of
    vertex ids a class search keeps, goal first: :data:`cablebot.core.untangled.Trail`)."""
    x1, y1 = pts[trail[0]]
    total = 0.0
    t = trail[1]
    while t is not None:
        x0, y0 = pts[t[0]]
        total += x0 * y1 - x1 * y0
        x1, y1 = x0, y0
        t = t[1]
    return 0.5 * total
