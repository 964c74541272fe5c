"""Potential obstacle configurations (paper §IV-C) in a level: scenarios and their motion.

A scenario names a configuration, its probability and the waypoints each moving obstacle
follows; reading one checks that the motion keeps the obstacles inside the bounds and disjoint
at every instant, not only at the end (docs/design.md §6).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import shapely

from .environment import Environment
from .errors import InvalidLevelError
from .geometry import Point
from .level_checks import (
    boxes_overlap,
    check_keys,
    first_contact,
    fmt_num,
    fmt_point,
    read_list,
    read_number,
    read_object,
    read_points,
    read_string,
    sweep_hits,
)

__all__ = ["Scenario", "read_scenarios"]

_PROBABILITY_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Scenario:
    """A potential obstacle configuration of §IV-C and the motion that leads to it.

    ``moves[id]`` lists waypoint offsets ``(dx, dy)`` relative to the obstacle's initial position.
    All moving obstacles move at once over the time ``t`` in ``[0, 1]``: an obstacle with ``k``
    waypoints starts at offset ``(0, 0)``, reaches waypoint ``j`` at ``t = j / k`` and moves at
    constant velocity on each leg.  Obstacles not in ``moves`` stay put.

    Parameters
    ----------
    name : str
        The configuration's name (unique in a level).
    probability : float
        Its probability, in ``[0, 1]``.
    moves : mapping of str to tuple of (float, float)
        For each moving obstacle's id, its waypoint offsets ``(dx, dy)`` from its initial position.

    Examples
    --------
    >>> s = Scenario("p", 1.0, {"a": ((10.0, 0.0), (10.0, 10.0))})
    >>> s.offsets_at(0.25), s.offsets_at(0.75), s.breakpoints()
    ({'a': (5.0, 0.0)}, {'a': (10.0, 5.0)}, [0.0, 0.5, 1.0])
    """

    name: str
    probability: float
    moves: Mapping[str, tuple[Point, ...]]

    def offsets_at(self, t: float) -> dict[str, Point]:
        """Offset of every moving obstacle at time ``t`` (clamped to ``[0, 1]``)."""
        t = min(max(float(t), 0.0), 1.0)
        return {oid: _leg_offset(waypoints, t) for oid, waypoints in self.moves.items()}

    def breakpoints(self) -> list[float]:
        """Sorted times in ``[0, 1]`` where some obstacle starts a new leg, 0 and 1 included.

        Between two consecutive breakpoints every obstacle moves along a straight line at
        constant velocity.
        """
        times = {Fraction(0), Fraction(1)}
        for waypoints in self.moves.values():
            k = len(waypoints)
            times.update(Fraction(j, k) for j in range(1, k))
        return [float(t) for t in sorted(times)]

    def final_offsets(self) -> dict[str, Point]:
        """Where the motion ends: each moving obstacle's last waypoint."""
        return {oid: waypoints[-1] for oid, waypoints in self.moves.items() if waypoints}

    def environment_at(self, env: Environment, t: float) -> Environment:
        """``env`` with the obstacles moved to their positions at time ``t``."""
        return env.moved(self.offsets_at(t))


def _leg_offset(waypoints: Sequence[Point], t: float) -> Point:
    """Piecewise-linear offset through ``(0, 0)`` and the waypoints, reaching waypoint j at j/k."""
    k = len(waypoints)
    if k == 0:
        return (0.0, 0.0)
    s = t * k
    j = round(s)
    if abs(s - j) <= 1e-12 * k:  # exactly at a waypoint: return it exactly, not interpolated
        return (0.0, 0.0) if j == 0 else waypoints[j - 1]
    j = min(int(math.floor(s)), k - 1)
    (x0, y0) = (0.0, 0.0) if j == 0 else waypoints[j - 1]
    x1, y1 = waypoints[j]
    f = s - j
    return (x0 + f * (x1 - x0), y0 + f * (y1 - y0))


def read_scenarios(value: Any, env: Environment) -> tuple[Scenario, ...]:
    """Potential configurations of §IV-C: unique names, probabilities summing to 1, valid motion."""
    items = read_list(value, "scenarios", what="scenario")
    scenarios: list[Scenario] = []
    for i, item in enumerate(items):
        obj = read_object(item, f"scenarios[{i}]")
        check_keys(obj, f"scenarios[{i}]", ("name", "probability", "moves"), ())
        name = read_string(obj["name"], f"scenarios[{i}].name", nonempty=True)
        if any(s.name == name for s in scenarios):
            raise InvalidLevelError(f"scenarios[{i}].name", f"the name {name!r} is used by an earlier scenario")
        where = f"scenarios[{i}] ({name})"
        p = read_number(obj["probability"], f"{where}.probability")
        if not 0 <= p <= 1:
            raise InvalidLevelError(f"{where}.probability", f"must be between 0 and 1, got {fmt_num(p)}")
        scenario = Scenario(name, p, _read_moves(obj["moves"], f"{where}.moves", env))
        _check_motion(scenario, where, env)
        scenarios.append(scenario)
    total = math.fsum(s.probability for s in scenarios)
    if scenarios and abs(total - 1) > _PROBABILITY_TOLERANCE:
        terms = " + ".join(fmt_num(s.probability) for s in scenarios)
        raise InvalidLevelError(
            "scenarios", f"the probabilities must add up to 1, but {terms} = {fmt_num(total)}")
    return tuple(scenarios)


def _read_moves(value: Any, field: str, env: Environment) -> dict[str, tuple[Point, ...]]:
    obj = read_object(value, field)
    moves: dict[str, tuple[Point, ...]] = {}
    for oid, waypoints in obj.items():
        if oid not in env.index:
            known = ", ".join(env.ids) or "none"
            raise InvalidLevelError(f"{field}.{oid}", f"there is no obstacle {oid!r} (obstacles: {known})")
        moves[oid] = read_points(waypoints, f"{field}.{oid}", min_len=1)
    return moves


def _check_motion(scenario: Scenario, where: str, env: Environment) -> None:
    """Obstacles stay in the bounds and pairwise disjoint for every t in [0, 1] (§IV-C).

    Between breakpoints every obstacle translates linearly, so each pair's relative motion is
    one straight translation, tested exactly by sweeping one polygon along it.  The rectangle is
    convex, so staying inside it at the waypoints means staying inside all along.
    """
    for oid, waypoints in scenario.moves.items():
        pts = env.obstacle(oid).points
        for j, (dx, dy) in enumerate(waypoints):
            xs, ys = [x + dx for x, _ in pts], [y + dy for _, y in pts]
            if min(xs) < 0 or min(ys) < 0 or max(xs) > env.width or max(ys) > env.height:
                raise InvalidLevelError(
                    f"{where}.moves.{oid}[{j}]",
                    f"offset {fmt_point((dx, dy))} takes obstacle {oid} outside the bounds "
                    f"[0, {fmt_num(env.width)}] x [0, {fmt_num(env.height)}]")
    times = scenario.breakpoints()
    for t0, t1 in zip(times, times[1:]):
        _check_interval(scenario, where, env, t0, t1)
    final = env.moved(scenario.final_offsets()).obstacles
    owner: dict[float, str] = {}
    for o in final:
        if o.rep[0] in owner:
            raise InvalidLevelError(
                f"{where}.moves",
                f"at the end of the motion the reps of obstacles {owner[o.rep[0]]} and {o.id} both have "
                f"x = {fmt_num(o.rep[0])}, so one sits on the other's ray; shift a move a little sideways")
        owner[o.rep[0]] = o.id


def _check_interval(scenario: Scenario, where: str, env: Environment, t0: float, t1: float) -> None:
    start, end = scenario.offsets_at(t0), scenario.offsets_at(t1)
    zero = (0.0, 0.0)
    obs = env.obstacles
    placed = [o.translated(*start.get(o.id, zero)).points for o in obs]
    boxes = [_box(pts) for pts in placed]
    steps = [_minus(end.get(o.id, zero), start.get(o.id, zero)) for o in obs]
    for j in range(len(obs)):
        for i in range(j):
            v = _minus(steps[i], steps[j])
            if v == zero:
                continue  # no relative motion: the pair's position was checked at t0
            swept_box = (boxes[i][0] + min(v[0], 0), boxes[i][1] + min(v[1], 0),
                         boxes[i][2] + max(v[0], 0), boxes[i][3] + max(v[1], 0))
            if not boxes_overlap(swept_box, boxes[j]):
                continue
            b0 = shapely.Polygon(placed[j])
            scale = env.width * env.height
            if sweep_hits(placed[i], v, b0, area_scale=scale):
                t = t0 + first_contact(placed[i], v, b0, area_scale=scale) * (t1 - t0)
                raise InvalidLevelError(
                    f"{where}.moves",
                    f"obstacles {obs[i].id} and {obs[j].id} collide during the motion, around t = {t:.3g} "
                    f"(t runs from 0 to 1; between t = {t0:.3g} and {t1:.3g}); moving obstacles "
                    "must stay disjoint all the way, not only at the end")


def _box(points: Sequence[Point]) -> tuple[float, float, float, float]:
    xs, ys = [x for x, _ in points], [y for _, y in points]
    return (min(xs), min(ys), max(xs), max(ys))


def _minus(p: Point, q: Point) -> Point:
    return (p[0] - q[0], p[1] - q[1])
