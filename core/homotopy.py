"""h-signatures and H-signatures of polylines (paper §II-C, docs/design.md §3).

Each representative point ``zeta_i`` sends a ray vertically upward to the top of the
environment.  Walking along a path, crossing ray ``r_i`` from right to left appends ``i^+1``,
from left to right ``i^-1``; only crossings strictly above ``zeta_i`` count (the top edge
itself, ``y = H``, belongs to the ray).  A point with ``x == zeta_i.x`` counts as *right* of the
ray (half-open rule), so signatures add up along any subdivision of a path and a vertex on a
ray's line is never counted twice.

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
>>> str(homotopy_word([(8, 8), (2, 8)], env)), str(homotopy_word([(8, 2), (2, 2)], env))
('a', '(empty)')
>>> homology_vector([(8, 8), (2, 8), (2, 2), (8, 2), (8, 8)], env).tolist()
[1]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .environment import Environment
from .freegroup import Word, reduce_codes
from .geometry import FloatArray, IntArray, Point

__all__ = [
    "segment_codes", "polyline_codes", "homotopy_word", "homology_vector", "segments_codes", "segments_codes_both",
    "path_signatures",
]


def segment_codes(p: Point, q: Point, reps: FloatArray) -> tuple[int, ...]:
    """Signed 1-based codes of the rays that segment ``p -> q`` crosses, in crossing order.

    Parameters
    ----------
    p, q : (float, float)
        The segment's ends.
    reps : numpy.ndarray
        Representative points, shape ``(n, 2)``.

    Returns
    -------
    tuple of int
        ``+k`` for a right-to-left crossing of ray ``k`` (from 1), ``-k`` left to right.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle
    >>> square = lambda id, x: Obstacle.make(id, [(x - 1, 4), (x + 1, 4), (x + 1, 6), (x - 1, 6)], (x, 5))
    >>> env = Environment(20, 10, (square("a", 5), square("b", 15)))
    >>> segment_codes((18, 8), (2, 8), env.reps), segment_codes((2, 8), (18, 8), env.reps)
    ((2, 1), (-1, -2))
    >>> segment_codes((18, 2), (2, 2), env.reps)  # below the obstacles: no ray crossed
    ()
    """
    if len(reps) == 0:
        return ()
    zx, zy = reps[:, 0], reps[:, 1]
    px, py = p
    qx, qy = q
    p_right = px >= zx
    q_right = qx >= zx
    hit = p_right != q_right
    if not hit.any():
        return ()
    idx = np.nonzero(hit)[0]
    dx = qx - px
    t = (zx[idx] - px) / dx
    y = py + t * (qy - py)
    keep = y > zy[idx]
    if not keep.any():
        return ()
    idx, t = idx[keep], t[keep]
    sign = np.where(p_right[idx], 1, -1)
    order = np.argsort(t, kind="stable")
    return tuple(int(s * (i + 1)) for s, i in zip(sign[order], idx[order], strict=True))


def segments_codes(P: FloatArray, Q: FloatArray, reps: FloatArray) -> list[tuple[int, ...]]:
    """:func:`segment_codes` for many segments at once (``P``, ``Q`` of shape ``(m, 2)``)."""
    return segments_codes_both(P, Q, reps)[0]


def segments_codes_both(
    P: FloatArray, Q: FloatArray, reps: FloatArray
) -> tuple[list[tuple[int, ...]], list[tuple[int, ...]]]:
    """The codes of many segments ``P[k] -> Q[k]`` and of the same segments walked back.

    A segment can only cross the rays whose x lies in ``(min(px, qx), max(px, qx)]`` (the
    half-open rule): with the rays sorted by x those are one run, found by binary search, and in
    that run they come in crossing order (or its reverse), so the work grows with the crossings,
    not with segments times rays.  The words share one int object per letter: a large graph's
    millions of crossings then cost a pointer each.
    """
    m = len(P)
    if m == 0 or len(reps) == 0:
        return [()] * m, [()] * m
    seg, ray = _crossings(P, Q, reps)
    out: list[tuple[int, ...]] = [()] * m
    back: list[tuple[int, ...]] = [()] * m
    if len(seg) == 0:
        return out, back
    n = len(reps)
    letters = np.array(list(range(-n, n + 1)), dtype=object)  # shared ints: index code + n
    px = np.repeat(P[:, 0], np.bincount(seg, minlength=m))  # seg comes grouped, segment by segment
    code = np.where(px >= reps[ray, 0], 1, -1) * (ray + 1)
    fwd = tuple(letters[code + n].tolist())  # every word in crossing order, one after another
    inv = tuple(letters[n - code[::-1]].tolist())  # the inverse words, last segment first
    total = len(seg)
    bounds = np.flatnonzero(np.diff(seg)) + 1
    starts = np.concatenate(([0], bounds)).tolist()
    ends = np.concatenate((bounds, [total])).tolist()
    for a, b, k in zip(starts, ends, seg[starts].tolist(), strict=True):
        out[k], back[k] = fwd[a:b], inv[total - b : total - a]
    return out, back


def _crossings(P: FloatArray, Q: FloatArray, reps: FloatArray) -> tuple[IntArray, IntArray]:
    """Segment and ray of every crossing above its point, grouped by segment, in crossing order."""
    by_x = np.argsort(reps[:, 0], kind="stable")
    zx, zy = reps[by_x, 0], reps[by_x, 1]
    lo = np.searchsorted(zx, np.minimum(P[:, 0], Q[:, 0]), side="right")
    hi = np.searchsorted(zx, np.maximum(P[:, 0], Q[:, 0]), side="right")
    n = hi - lo
    pos = np.repeat(lo - np.cumsum(n) + n, n) + np.arange(int(n.sum()))  # candidates, run by run
    # each segment's values repeated over its run (cheaper than gathering them per candidate)
    px, py = np.repeat(P[:, 0], n), np.repeat(P[:, 1], n)
    t = (zx[pos] - px) / np.repeat(Q[:, 0] - P[:, 0], n)
    keep = py + t * np.repeat(Q[:, 1] - P[:, 1], n) > zy[pos]
    seg, ray, t = np.repeat(np.arange(len(P)), n)[keep], by_x[pos[keep]], t[keep]
    if len(np.unique(zx)) == len(zx):  # runs ascend in x: crossing order, but leftward segments run backwards
        flip = Q[seg, 0] < P[seg, 0]
        if flip.any():
            cut = np.flatnonzero(np.diff(seg)) + 1
            size = np.diff(np.concatenate(([0], cut, [len(seg)])))
            ends = np.repeat(np.concatenate(([0], cut)) + np.concatenate((cut, [len(seg)])) - 1, size)
            pos = np.arange(len(seg))
            order = np.where(flip, ends - pos, pos)  # first + last - pos reverses a run
            seg, ray = seg[order], ray[order]
        return seg, ray
    order = np.lexsort((ray, t, seg))  # rays sharing an x cross together: ties by ray index
    return seg[order], ray[order]


def polyline_codes(points: Sequence[Point], reps: FloatArray) -> tuple[int, ...]:
    """Reduced code word of a polyline for the given representative points."""
    codes: list[int] = []
    for i in range(len(points) - 1):
        codes.extend(segment_codes(points[i], points[i + 1], reps))
    return reduce_codes(codes)


def homotopy_word(
    points: Sequence[Sequence[float]], env: Environment, *, base: Sequence[float] | None = None
) -> Word:
    """The h-signature of a polyline: the reduced word of ray crossings (paper §II-C).

    A point exactly on a ray's line (``x == zeta.x``) counts as right of it (the half-open
    rule of docs/design.md §3, §7.1), here and in every other reading of a word, so a polyline's word
    is the product of its pieces' words wherever it is cut.  A word is therefore a property of
    the polyline's end points, not only of its shape: a robot a hair left of a ray has other
    cable words than one on it.  ``base`` reads the word from another start point, as if the
    polyline began with the straight segment ``base -> points[0]``: a physical chain whose
    robot end has drifted a little from where the planner put the robot reads, from the
    planner's point, the planner's word whenever the two are homotopic.

    Parameters
    ----------
    points : sequence of (float, float)
        The polyline, in the direction the word reads.
    env : Environment
        Its obstacles' representative points and ids.
    base : (float, float), optional
        Read the word from this point instead of ``points[0]``.

    Returns
    -------
    Word
        The reduced word.

    Examples
    --------
    >>> from cablebot.core.environment import Environment, Obstacle
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> str(homotopy_word([(8, 8), (2, 8)], env)), str(homotopy_word([(5, 8), (2, 8)], env))
    ('a', 'a')
    >>> str(homotopy_word([(4.999, 8), (2, 8)], env)), str(homotopy_word([(4.999, 8), (2, 8)], env, base=(5, 8)))
    ('(empty)', 'a')
    """
    pts = [(float(x), float(y)) for x, y in points]
    if base is not None:
        pts.insert(0, (float(base[0]), float(base[1])))
    return Word.from_codes(polyline_codes(pts, env.reps), env.ids)


def homology_vector(
    points: Sequence[Sequence[float]], where: Environment | Sequence[Sequence[float]]
) -> FloatArray:
    """The H-signature: exponent sum per representative point (paper §II-C, §IV-B).

    ``where`` is an environment (its obstacles' representative points) or any points (task
    points, say), each with its own upward ray.  Our sign counts right-to-left crossings as
    ``+1`` -- the opposite of the paper's ``#_i``; for a closed loop a non-zero entry means the
    point is enclosed (counter-clockwise loops give ``+1``).

    Parameters
    ----------
    points : sequence of (float, float)
        The polyline (closed for an enclosure test).
    where : Environment or sequence of (float, float)
        Whose rays count.

    Returns
    -------
    numpy.ndarray
        One signed crossing count per representative point.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> loop = [(8, 8), (2, 8), (2, 2), (8, 2), (8, 8)]  # counter-clockwise round the obstacle
    >>> homology_vector(loop, env).tolist(), homology_vector(loop[::-1], env).tolist()
    ([1], [-1])
    >>> homology_vector(loop, [(5, 5), (9, 9)]).tolist()  # task points: (9, 9) is outside
    [1, 0]
    """
    reps = where.reps if isinstance(where, Environment) else np.asarray(where, float).reshape(-1, 2)
    pts = [(float(x), float(y)) for x, y in points]
    vec = np.zeros(len(reps), dtype=int)
    for i in range(len(pts) - 1):
        for c in segment_codes(pts[i], pts[i + 1], reps):
            vec[abs(c) - 1] += 1 if c > 0 else -1
    return vec


def path_signatures(paths: list[list[Point]], tasks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`homology_vector` of each path at the points ``tasks`` (one row per path, the same
    arithmetic segment by segment, vectorised), and whether each task lies on each path.

    >>> vec, on = path_signatures([[(0.0, 2.0), (4.0, 2.0)], [(0.0, 0.0), (4.0, 0.0)]], np.array([[2.0, 1.0]]))
    >>> vec.tolist(), on.tolist()  # the first passes above the point, left to right
    ([[-1], [0]], [[False], [False]])
    """
    owner = np.repeat(np.arange(len(paths)), [len(q) - 1 for q in paths])
    ends = [(q[j], q[j + 1]) for q in paths for j in range(len(q) - 1)]
    seg = np.asarray(ends, dtype=float).reshape(-1, 4)
    px, py, qx, qy = (seg[:, c, None] for c in range(4))
    tx, ty = tasks[None, :, 0], tasks[None, :, 1]
    p_right, q_right = px >= tx, qx >= tx
    hit = p_right != q_right
    with np.errstate(divide="ignore", invalid="ignore"):
        y = py + (tx - px) / (qx - px) * (qy - py)
    count = np.where(hit & (y > ty), np.where(p_right, 1, -1), 0)
    vec = np.zeros((len(paths), tasks.shape[0]), dtype=int)
    np.add.at(vec, owner, count)
    touch = (((qx - px) * (ty - py) - (qy - py) * (tx - px)) == 0) & (np.minimum(px, qx) <= tx) \
        & (tx <= np.maximum(px, qx)) & (np.minimum(py, qy) <= ty) & (ty <= np.maximum(py, qy))
    on = np.zeros((len(paths), tasks.shape[0]), dtype=bool)
    np.logical_or.at(on, owner, touch)
    return vec, on
