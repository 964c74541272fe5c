"""The room's boundary as one loop: the perimeter parameter and its inverse (§III-H; docs/design.md §3).

Winches sit on the rectangle's walls.  A wall point is numbered by its arc length ``t`` from
``(0, 0)`` going anticlockwise (bottom, right, top, left), ``0 <= t < 2 (width + height)``.  The
level checks (anchors in cyclic order), the design search (winch positions on a grid of ``t``)
and the sandbox (dragging a winch along a wall) all use these functions.
"""

from __future__ import annotations

from collections.abc import Sequence

from .geometry import Point

__all__ = ["nearest_perimeter_parameter", "perimeter_parameter", "perimeter_point", "snap_to_boundary"]


def perimeter_parameter(p: Point, width: float, height: float) -> float | None:
    """Arc length from ``(0, 0)`` going anticlockwise to ``p`` on the rectangle, or None if off it.

    >>> perimeter_parameter((200, 50), 200, 100), perimeter_parameter((10, 10), 200, 100)
    (250, None)
    """
    x, y = p
    if not (0 <= x <= width and 0 <= y <= height):
        return None
    if y == 0:
        return x
    if x == width:
        return width + y
    if y == height:
        return width + height + (width - x)
    if x == 0:
        return 2 * width + height + (height - y)
    return None


def perimeter_point(t: float, width: float, height: float) -> Point:
    """The boundary point at perimeter parameter ``t`` (inverse of :func:`perimeter_parameter`; ``t``
    taken modulo the perimeter).

    >>> perimeter_point(250, 200, 100), perimeter_point(600, 200, 100)
    ((200.0, 50.0), (0.0, 0.0))
    """
    t = float(t) % (2 * (width + height))
    if t <= width:
        return (t, 0.0)
    if t <= width + height:
        return (float(width), t - width)
    if t <= 2 * width + height:
        return (2 * width + height - t, float(height))
    return (0.0, 2 * (width + height) - t)


def nearest_perimeter_parameter(p: Sequence[float], w: float, h: float) -> float:
    """The perimeter parameter of the wall point nearest ``p`` (``p`` near the boundary, as a
    dragged winch is): the nearest side, the coordinate along it clamped to the side.

    >>> nearest_perimeter_parameter((199.6, 50), 200, 100), nearest_perimeter_parameter((10, -0.2), 200, 100)
    (250.0, 10.0)
    """
    x, y = float(p[0]), float(p[1])
    d = {abs(y): "b", abs(x - w): "r", abs(y - h): "t", abs(x): "l"}
    side = d[min(d)]
    if side == "b":
        return min(max(x, 0.0), w)
    if side == "r":
        return w + min(max(y, 0.0), h)
    if side == "t":
        return w + h + (w - min(max(x, 0.0), w))
    return 2 * w + h + (h - min(max(y, 0.0), h))


def snap_to_boundary(p: Sequence[float], w: float, h: float) -> Point:
    """The nearest point of the rectangle's boundary, rounded to a 0.5 grid (exact predicates).

    >>> snap_to_boundary((57.3, 3.1), 200, 100)
    (57.5, 0.0)
    """
    x, y = min(max(float(p[0]), 0.0), w), min(max(float(p[1]), 0.0), h)
    x, y = round(2 * x) / 2, round(2 * y) / 2
    side = min((y, "b"), (w - x, "r"), (h - y, "t"), (x, "l"))[1]
    return {"b": (x, 0.0), "r": (w, y), "t": (x, h), "l": (0.0, y)}[side]
