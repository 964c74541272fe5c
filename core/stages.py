"""The stages of a motion, exactly (paper §IV-C-2): the ordered events at which h-signatures change
while obstacles move (:class:`~cablebot.core.level.Scenario`): a representative point crossing
another obstacle's ray (:class:`~cablebot.core.revision.Crossing`), and a ray sweeping over a fixed
point, an anchor (:class:`~cablebot.core.revision.Sweep`).  :mod:`cablebot.core.reconfigure` revises
the boundaries through them.

Exactness and ties.  Within a leg every coordinate is linear in ``t``, so crossing times are
rational; they are computed with :class:`fractions.Fraction` from the (binary-exact) float
inputs.  The representative point ``zeta_u`` is right of ``r_l`` when ``x_u > x_l``; a fixed
point is right of a ray when ``x >= x_ray`` (docs/design.md §3's half-open rule).  Equal ``x`` between
two representative points is broken by index (the earlier obstacle counts as right), which is
the same as shifting every ray left by ``eps + eps^2 * index``.  Events at the same instant are
ordered by that same shift: the order is the one of a genuine generic motion arbitrarily close
to the given one, so the revision is well defined.

>>> from cablebot.core.environment import Environment, Obstacle
>>> from cablebot.core.level import Scenario
>>> env = Environment(100, 100, (Obstacle.make("a", [(10, 60), (20, 60), (20, 70), (10, 70)], (15, 65)),
...                              Obstacle.make("b", [(40, 10), (50, 10), (50, 20), (40, 20)], (45, 15))))
>>> [str(s) for s in motion_stages(env, Scenario("p", 1.0, {"a": ((60, 0),)}))]
['a along b^-1']
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from fractions import Fraction

from .environment import Environment
from .errors import InvalidLevelError
from .geometry import Point
from .level import Scenario
from .revision import Crossing, Stage, Sweep

__all__ = ["motion_stages", "check_scenario"]

Frac = Fraction
_XY = tuple[Fraction, Fraction]
_Event = tuple[tuple[Fraction, Fraction, Fraction], Stage]
"""A stage with its sort key: exact time, then the two orders of the tie-breaking shift."""


# ---------------------------------------------------------------------------------- motion

def _waypoint_offset(waypoints: Sequence[Point], t: Fraction) -> _XY:
    """Exact offset at time ``t`` (same rule as :meth:`Scenario.offsets_at`)."""
    k = len(waypoints)
    if k == 0:
        return (Frac(0), Frac(0))
    s = t * k
    j = min(math.floor(s), k - 1)
    x0, y0 = (Frac(0), Frac(0)) if j == 0 else (Frac(waypoints[j - 1][0]), Frac(waypoints[j - 1][1]))
    x1, y1 = Frac(waypoints[j][0]), Frac(waypoints[j][1])
    f = s - j
    return (x0 + f * (x1 - x0), y0 + f * (y1 - y0))


def _breakpoints(scenario: Scenario) -> list[Fraction]:
    times = {Frac(0), Frac(1)}
    for waypoints in scenario.moves.values():
        k = len(waypoints)
        times.update(Frac(j, k) for j in range(1, k))
    return sorted(times)


def _reps_at(env: Environment, scenario: Scenario, t: Fraction) -> list[_XY]:
    out = []
    for o in env.obstacles:
        waypoints = scenario.moves.get(o.id, ())
        if not waypoints:  # an obstacle the scenario leaves alone (all but one in a drag)
            out.append((Frac(o.rep[0]), Frac(o.rep[1])))
            continue
        dx, dy = _waypoint_offset(waypoints, t)
        out.append((Frac(o.rep[0]) + dx, Frac(o.rep[1]) + dy))
    return out


def check_scenario(env: Environment, scenario: Scenario) -> None:
    unknown = sorted(set(scenario.moves) - set(env.ids))
    if unknown:
        raise InvalidLevelError(
            f"scenarios[{scenario.name}].moves", f"unknown obstacle id(s) {', '.join(unknown)}"
        )


# ---------------------------------------------------------------------------------- stages

def _root(t0: Fraction, t1: Fraction, f0: Fraction, f1: Fraction) -> Fraction:
    """Where the linear function with values ``f0`` at ``t0`` and ``f1`` at ``t1`` vanishes."""
    return t0 + (t1 - t0) * f0 / (f0 - f1)


def _same_side(d0: float, d1: float, margin: float) -> bool:
    """Both float differences clear of zero by ``margin`` (far beyond their rounding) and of one
    sign: the exact ones have that sign too, so the pair does not cross (no Fractions needed)."""
    return (d0 > margin and d1 > margin) or (d0 < -margin and d1 < -margin)


def _pair_events(
    env: Environment, t0: Fraction, t1: Fraction, p0: list[_XY], p1: list[_XY]
) -> list[_Event]:
    """Crossings of ``zeta_u`` over ``r_l`` within one leg, with their perturbed sort keys."""
    ids = env.ids
    out: list[_Event] = []
    n = len(ids)
    # two obstacles that both stay put keep their order: only pairs with a mover can cross
    # (a drag moves one obstacle of twenty: 38 pairs to test instead of 380)
    moving = [i for i in range(n) if p0[i] != p1[i]]
    pairs = sorted({(i, j) for i in moving for j in range(n)} | {(j, i) for i in moving for j in range(n)})
    x0, x1 = [float(p[0]) for p in p0], [float(p[0]) for p in p1]
    margin = 1e-9 * (1.0 + max(map(abs, x0 + x1), default=0.0))
    for u, lo in pairs:
        if u == lo or _same_side(x0[u] - x0[lo], x1[u] - x1[lo], margin):
            continue
        f0, f1 = p0[u][0] - p0[lo][0], p1[u][0] - p1[lo][0]
        right0 = f0 > 0 or (f0 == 0 and u < lo)
        right1 = f1 > 0 or (f1 == 0 and u < lo)
        if right0 == right1:
            continue
        t = _root(t0, t1, f0, f1)
        a = (t - t0) / (t1 - t0)
        yu = p0[u][1] + a * (p1[u][1] - p0[u][1])
        yl = p0[lo][1] + a * (p1[lo][1] - p0[lo][1])
        if yu <= yl:
            continue  # zeta_u passes below zeta_l: that is zeta_l crossing r_u
        slope = (f1 - f0) / (t1 - t0)
        along = f"{ids[lo]}^-1" if right1 else ids[lo]
        key = (t, Frac(0), Frac(u - lo) / slope)
        out.append((key, Crossing(float(t), ids[u], ids[lo], along)))
    return out


def _sweep_events(
    env: Environment, t0: Fraction, t1: Fraction, p0: list[_XY], p1: list[_XY], points: Sequence[_XY]
) -> list[_Event]:
    """Rays sweeping over the fixed ``points`` within one leg, with their perturbed sort keys."""
    out: list[_Event] = []
    for i, oid in enumerate(env.ids):
        if p0[i][0] == p1[i][0]:
            continue  # a ray that stays put sweeps over nothing
        for k, (ex, ey) in enumerate(points):
            f0, f1 = ex - p0[i][0], ex - p1[i][0]
            if (f0 >= 0) == (f1 >= 0):
                continue
            t = _root(t0, t1, f0, f1)
            a = (t - t0) / (t1 - t0)
            if ey <= p0[i][1] + a * (p1[i][1] - p0[i][1]):
                continue  # the point is below zeta_i: the ray does not reach it
            v = (p1[i][0] - p0[i][0]) / (t1 - t0)
            key = (t, 1 / v, Frac(i) / v)
            out.append((key, Sweep(float(t), oid, k, "right" if f1 < 0 else "left")))
    return out


def motion_stages(
    env: Environment, scenario: Scenario, points: Iterable[Sequence[float]] = ()
) -> list[Stage]:
    """The stages of a scenario's motion (§IV-C-2), in time order: crossings and sweeps.

    ``points`` are fixed points whose sweeps matter (the anchors); a :class:`Sweep` names its
    point by index in ``points``.  See the module docstring for ties.

    Parameters
    ----------
    env : Environment
        The obstacles before the motion.
    scenario : Scenario
        The motion (offsets along waypoints over t in [0, 1]).
    points : iterable of (float, float)
        Fixed points whose sweeps count (the anchors, the robot).

    Returns
    -------
    list of Crossing or Sweep
        The stages in time order.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, Scenario, motion_stages
    >>> a = Obstacle.make("a", [(10, 60), (20, 60), (20, 70), (10, 70)], (15, 65))
    >>> b = Obstacle.make("b", [(40, 10), (50, 10), (50, 20), (40, 20)], (45, 15))
    >>> right = Scenario("p", 1.0, {"a": ((60, 0),)})  # a slides 60 to the right
    >>> stages = motion_stages(Environment(100, 100, (a, b)), right, [(0, 0), (50, 100)])
    >>> [str(s) for s in stages]  # a passes over b's ray, then its own ray sweeps over the point (50, 100)
    ['a along b^-1', 'r_a sweeps point 1 to the right']
    """
    check_scenario(env, scenario)
    fixed = [(Frac(float(p[0])), Frac(float(p[1]))) for p in points]
    times = _breakpoints(scenario)
    events: list[_Event] = []
    prev = _reps_at(env, scenario, times[0])
    for t0, t1 in zip(times, times[1:], strict=False):
        cur = _reps_at(env, scenario, t1)
        events += _pair_events(env, t0, t1, prev, cur)
        events += _sweep_events(env, t0, t1, prev, cur, fixed)
        prev = cur
    events.sort(key=lambda e: (e[0], str(e[1])))
    return [s for _, s in events]
