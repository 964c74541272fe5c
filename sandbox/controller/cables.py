"""The cable under the pointer and its wraps, the same in every front end (issue 25, Deliver 1).

Hovering a cable shows what ``cablebot statics`` prints for it: its word, the corners it wraps
(obstacle, corner counted from 1 as the tables do, the turning angle there), the total wrap angle
``theta`` with the capstan range a winch holds it in (``T e^(-mu theta)`` to ``T e^(mu theta)``,
``core.wraps``), the free segment from the robot to its first bend, and the cables it crosses.
The window lists the lines in its side panel, the widget in a box over the room.

Only planned cables are described: while the physics plays a tour the drawn cables are chains of
many links, so the lines describe the tour's planned cables at that moment.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from cablebot.core import Environment, Point, cable_wraps, cables_cross

from .wrench import mu_text

__all__ = ["hovered_cable", "cable_lines"]


def _to_segment(p: Point, a: Point, b: Point) -> float:
    """Distance from ``p`` to the segment ``ab``."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = dx * dx + dy * dy
    s = 0.0 if n == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / n))
    return math.dist(p, (a[0] + s * dx, a[1] + s * dy))


def hovered_cable(cables: Sequence[Sequence[Point]], at: Point | None, radius: float) -> int | None:
    """The index of the cable nearest ``at`` when it is within ``radius`` (None: no cable there)."""
    if at is None:
        return None
    best, where = radius, None
    for i, c in enumerate(cables):
        d = min((_to_segment(at, a, b) for a, b in zip(c, c[1:])), default=math.inf)
        if d <= best:
            best, where = d, i
    return where


def cable_lines(env: Environment, cables: Sequence[Sequence[Point]], i: int, word: str,
                mu: float | Mapping[str, float] = 0.0) -> tuple[str, ...]:
    """What the panel says about cable ``i`` (robot first) whose h-signature word is ``word``; with a
    friction ``mu`` (the wrench layer's) the capstan range in numbers, else in terms of mu."""
    w = cable_wraps(env, cables[i])
    theta = w.wrap_angle
    corners = [f"{x.obstacle}#{x.corner + 1} at ({x.point[0]:.1f}, {x.point[1]:.1f}): {math.degrees(x.angle):.1f} deg"
               if x.obstacle is not None else
               f"a bend at no corner ({x.point[0]:.1f}, {x.point[1]:.1f}): {math.degrees(x.angle):.1f} deg"
               for x in w.wraps]
    (ax, ay), (bx, by) = w.free_segment
    crossed = sorted({b if a == i else a for a, b in cables_cross(cables) if i in (a, b)})
    k = w.friction_exponent(mu)
    capstan = (f"with mu {mu_text(mu)} it holds T with {math.exp(-k):.3f} T .. {math.exp(k):.3f} T, "
               f"hauls {math.exp(k):.3f} T" if k > 0 else
               f"it holds T with T e^(-{theta:.3f} mu) .. T e^({theta:.3f} mu), hauls T e^({theta:.3f} mu)")
    friction = (f"    wrap angle theta {math.degrees(theta):.1f} deg ({theta:.3f} rad): for robot-side tension T "
                f"its winch {capstan}" if corners else
                "    wrap angle 0: no capstan friction, the winch pulls the robot-side tension T")
    return (
        f"cable b{i + 1}: {word or '(empty)'}",
        f"    wraps {'; '.join(corners)}" if corners else "    wraps no corner (straight to its winch)",
        friction,
        f"    free segment ({ax:.1f}, {ay:.1f}) -> ({bx:.1f}, {by:.1f}), {math.dist((ax, ay), (bx, by)):.1f} long",
        "    crosses " + (", ".join(f"b{j + 1}" for j in crossed) if crossed else "no other cable"),
    )
