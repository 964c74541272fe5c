"""Where each cable wraps: corners, turning angles, capstan factors and cable-cable crossings (§V-B).

A taut cable in its class is the shortest path from the robot to its winch (§II-D, §V-B): straight
segments between obstacle corners that it wraps.  At each bend the cable turns by an angle
``theta_k`` (the angle between the segment arriving and the one leaving, in ``(0, pi)``); the cable
touches the corner over that angle, so with Coulomb friction ``mu`` on the corner the tensions on its
two sides may differ by the capstan factor ``e^(mu theta_k)`` (Euler-Eytelwein).  Over the whole cable
the factor is ``e^(sum_k mu_k theta_k)``: the winch holding tension ``W`` keeps a robot-side tension
``T`` in place when ``W`` lies in ``[T e^(-mu theta), T e^(mu theta)]``, and hauls the cable in with
``W = T e^(mu theta)``.

The free segment is the first one, from the robot to the cable's temporary control point (§V-B):
its direction is the one that enters the statics at the robot (§III-B).

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 1), (6, 1), (5, 2)], (5, 1.5)),))
>>> w = cable_wraps(env, [(2, 1), (5, 2), (10, 0)])
>>> [(c.obstacle, c.corner, round(c.angle, 4)) for c in w.wraps], round(w.wrap_angle, 4)
([('a', 2, 0.7023)], 0.7023)
>>> round(w.capstan(0.5), 4), w.free_segment
(1.4207, ((2.0, 1.0), (5.0, 2.0)))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from .environment import Environment
from .geometry import Point, as_point, orient, segments_meet

MAX_MU = 10.0
"""The largest capstan friction coefficient accepted (real ropes on steel or wood: below 1;
beyond this e^(mu theta) leaves floating point for a few turns)."""

__all__ = ["Wrap", "CableWraps", "cable_wraps", "turning_angle", "friction_of", "crossings", "cables_cross"]


@dataclass(frozen=True)
class Wrap:
    """One corner a cable wraps: obstacle id, the corner's index in ``Obstacle.points``, the point and the
    turning angle there (radians).  ``obstacle`` is ``None`` for a bend at no obstacle's corner.

    Parameters
    ----------
    obstacle : str or None
        The obstacle's id; ``None`` for a bend at no obstacle's corner.
    corner : int
        The corner's 0-based index in ``Obstacle.points`` (``-1`` when ``obstacle`` is None).
    point : (float, float)
        The bend's position.
    angle : float
        The angle the cable turns by there (radians, 0 straight on).

    Examples
    --------
    >>> from cablebot.core import cable_wraps, load_level
    >>> env = load_level("one-square").environment  # the square (80, 80)-(120, 120)
    >>> first = cable_wraps(env, [(60, 100), (80, 80), (120, 80), (200, 200)]).wraps[0]
    >>> first.obstacle, first.corner, first.point, round(first.angle, 4)
    ('a', 0, (80.0, 80.0), 0.7854)
    """

    obstacle: str | None
    corner: int
    point: Point
    angle: float


@dataclass(frozen=True)
class CableWraps:
    """A cable's wraps from the robot to the winch, in order along the cable.

    Parameters
    ----------
    points : tuple of (float, float)
        The cable's polyline, robot -> winch.
    wraps : tuple of Wrap
        One per bend, in order from the robot.

    Examples
    --------
    >>> from cablebot.core import cable_wraps, load_level
    >>> env = load_level("one-square").environment
    >>> w = cable_wraps(env, [(60, 100), (80, 80), (120, 80), (200, 200)])  # under the square
    >>> round(w.wrap_angle, 3), w.free_segment
    (1.768, ((60.0, 100.0), (80.0, 80.0)))
    >>> round(w.friction_exponent({"a": 0.2}), 3), round(w.capstan(0.2), 3)
    (0.354, 1.424)
    """

    points: tuple[Point, ...]
    wraps: tuple[Wrap, ...]

    @property
    def wrap_angle(self) -> float:
        """Total turning angle over all wrapped corners (radians)."""
        return float(sum(w.angle for w in self.wraps))

    @property
    def free_segment(self) -> tuple[Point, Point]:
        """The straight piece from the robot to the first bend (or to the winch)."""
        return (self.points[0], self.points[1] if len(self.points) > 1 else self.points[0])

    def friction_exponent(self, mu: float | Mapping[str, float]) -> float:
        """``sum_k mu_k theta_k``: ``mu`` one coefficient for every corner, or one per obstacle id."""
        return float(sum(friction_of(mu, w.obstacle) * w.angle for w in self.wraps))

    def capstan(self, mu: float | Mapping[str, float]) -> float:
        """The capstan factor ``e^(sum mu_k theta_k)`` between the robot and the winch."""
        return math.exp(self.friction_exponent(mu))

    def as_json(self) -> list[dict[str, object]]:
        """``[{obstacle, corner, angle, point}]`` (corner counts from 0, like every JSON index)."""
        return [{"obstacle": w.obstacle, "corner": w.corner, "angle": w.angle, "point": [w.point[0], w.point[1]]}
                for w in self.wraps]


def friction_of(mu: float | Mapping[str, float], obstacle: str | None) -> float:
    """The friction coefficient at a corner of ``obstacle`` (0 for an obstacle the mapping omits)."""
    if isinstance(mu, Mapping):
        return float(mu.get(obstacle, 0.0)) if obstacle is not None else 0.0
    return float(mu)


def turning_angle(a: Sequence[float], b: Sequence[float], c: Sequence[float]) -> float:
    """The angle the polyline ``a -> b -> c`` turns by at ``b`` (0 straight on, ``pi`` back).

    >>> round(turning_angle((0, 0), (1, 0), (1, 1)), 6) == round(math.pi / 2, 6)
    True
    """
    ux, uy = b[0] - a[0], b[1] - a[1]
    vx, vy = c[0] - b[0], c[1] - b[1]
    return abs(math.atan2(ux * vy - uy * vx, ux * vx + uy * vy))


def _corner_of(env: Environment, prev: Point, p: Point, nxt: Point) -> tuple[str | None, int]:
    """The obstacle corner at ``p`` that the cable wraps: the one inside the turn when corners coincide."""
    found: list[tuple[str, int]] = []
    for o in env.obstacles:
        for k, q in enumerate(o.points):
            if q == p or math.dist(q, p) <= 1e-9 * max(env.width, env.height):
                found.append((o.id, k))
    if len(found) <= 1:
        return found[0] if found else (None, -1)
    # touching obstacles share the point: pick the one whose body lies on the inner side of the turn
    side = orient(prev, p, nxt)
    for oid, k in found:
        pts = env.obstacle(oid).points
        inner = pts[(k + 1) % len(pts)]
        if orient(prev, p, inner) * side > 0:
            return oid, k
    return found[0]


def cable_wraps(env: Environment, points: Sequence[Sequence[float]]) -> CableWraps:
    """Wrap data of a cable given robot -> winch (a ``CableState.points``).

    Parameters
    ----------
    env : Environment
        The obstacles the cable bends round.
    points : sequence of (x, y)
        The cable as a polyline from the robot to its winch.

    Returns
    -------
    CableWraps
        The corners it wraps, the angle turned at each, the free segment at the robot.

    Examples
    --------
    >>> from cablebot.core import cable_wraps, load_level
    >>> env = load_level("one-square").environment
    >>> w = cable_wraps(env, [(60, 100), (80, 80), (120, 80), (200, 200)])
    >>> [(c.obstacle, c.corner, round(c.angle, 3)) for c in w.wraps]
    [('a', 0, 0.785), ('a', 1, 0.983)]
    >>> cable_wraps(env, [(100, 40), (0, 0)]).wraps  # a straight cable wraps nothing
    ()
    """
    pts = tuple(as_point(p) for p in points)
    wraps = []
    for k in range(1, len(pts) - 1):
        oid, corner = _corner_of(env, pts[k - 1], pts[k], pts[k + 1])
        wraps.append(Wrap(oid, corner, pts[k], turning_angle(pts[k - 1], pts[k], pts[k + 1])))
    return CableWraps(pts, tuple(wraps))


def crossings(a: Sequence[Point], b: Sequence[Point]) -> list[tuple[int, int]]:
    """Index pairs ``(i, j)`` of segments ``a[i]a[i+1]`` and ``b[j]b[j+1]`` that cross properly.

    Segments that only touch (share a corner they both wrap, or an end) do not count: two cables
    may rest on one corner side by side.  A proper crossing is an interference (CASPR's
    cable-cable check): the physical cables would rub or tangle there.
    """
    out = []
    for i in range(len(a) - 1):
        for j in range(len(b) - 1):
            p, q, r, s = a[i], a[i + 1], b[j], b[j + 1]
            if not segments_meet(p, q, r, s):
                continue
            o1, o2, o3, o4 = orient(p, q, r), orient(p, q, s), orient(r, s, p), orient(r, s, q)
            if o1 * o2 < 0 and o3 * o4 < 0:
                out.append((i, j))
    return out


def cables_cross(cables: Sequence[Sequence[Point]]) -> list[tuple[int, int]]:
    """Pairs ``(i, j)``, ``i < j``, of cables (point lists) that cross each other properly.

    Parameters
    ----------
    cables : sequence of point lists
        Each cable as a polyline.

    Returns
    -------
    list of (int, int)
        The crossing pairs; empty when no two cables cross (touching is not crossing).

    Examples
    --------
    >>> from cablebot.core import cables_cross
    >>> cables_cross([[(0, 0), (10, 10)], [(0, 10), (10, 0)], [(0, 5), (3, 5)]])
    [(0, 1)]
    >>> cables_cross([[(0, 0), (5, 5)], [(5, 5), (10, 0)]])  # sharing an end is not crossing
    []
    """
    return [(i, j) for i in range(len(cables)) for j in range(i + 1, len(cables))
            if crossings(cables[i], cables[j])]
