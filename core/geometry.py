"""Small exact-predicate helpers shared by the planner (plain floats; exact for grid coordinates)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

__all__ = [
    "FloatArray", "IntArray", "BoolArray", "Point", "cross", "orient", "on_segment", "segments_meet",
    "signed_area", "polyline_length", "as_point",
]

Point = tuple[float, float]
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]


def as_point(p: Sequence[float]) -> Point:
    """A point as a ``(float, float)`` tuple."""
    return (float(p[0]), float(p[1]))


def cross(ax: float, ay: float, bx: float, by: float) -> float:
    """z-component of the cross product of two vectors."""
    return ax * by - ay * bx


def orient(p: Point, q: Point, r: Point) -> float:
    """Positive when ``p, q, r`` turn left (counter-clockwise), negative right, zero collinear."""
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def on_segment(p: Point, q: Point, r: Point) -> bool:
    """Is ``r`` on the closed segment ``pq``, given that the three are collinear?"""
    return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])


def segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool:
    """Do the closed segments ``ab`` and ``cd`` share a point?

    >>> segments_meet((0, 0), (2, 2), (0, 2), (2, 0)), segments_meet((0, 0), (1, 0), (2, 0), (3, 0))
    (True, False)
    """
    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return (
        (o1 == 0 and on_segment(a, b, c)) or (o2 == 0 and on_segment(a, b, d))
        or (o3 == 0 and on_segment(c, d, a)) or (o4 == 0 and on_segment(c, d, b))
    )


def signed_area(points: Sequence[Point]) -> float:
    """Shoelace formula (paper §III-H); positive for a counter-clockwise ring."""
    n = len(points)
    s = 0.0
    for i in range(n):
        x1, y1 = points[i]
        x2, y2 = points[(i + 1) % n]
        s += x1 * y2 - y1 * x2
    return s / 2.0


def polyline_length(points: Sequence[Point]) -> float:
    """Euclidean length of a polyline.

    Parameters
    ----------
    points : sequence of (float, float)
        The polyline.

    Returns
    -------
    float
        The sum of its segments' lengths.

    Examples
    --------
    >>> polyline_length([(0, 0), (3, 4), (3, 10)])
    11.0
    """
    return float(sum(math.dist(points[i], points[i + 1]) for i in range(len(points) - 1)))
