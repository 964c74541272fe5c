"""Reading a level's scene: the room, the obstacles with their reps, the winches, free points
and cables (docs/design.md §6; the environment of the paper's §II-A, the rays of §II-C).

Each reader takes the decoded JSON value and its field path and returns clean values, or raises
one :class:`~cablebot.core.errors.InvalidLevelError` naming that field (``obstacles[1] (b).points``).
:func:`cablebot.core.level.parse_level` calls them in order.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import shapely

from .environment import Environment, Obstacle
from .errors import InvalidLevelError
from .geometry import Point
from .level_checks import (
    boxes_overlap,
    check_keys,
    cyclic_order_problem,
    default_rep,
    describe,
    fmt_num,
    fmt_point,
    interiors_overlap,
    perimeter_parameter,
    polygon_problem,
    read_identifier,
    read_list,
    read_number,
    read_object,
    read_point,
    read_points,
    segment_enters,
)
from .wraps import MAX_MU

__all__ = ["read_bounds", "read_obstacles", "read_anchors", "read_free_point", "read_cables", "read_friction",
           "MAX_CORNERS", "MIN_EXTENT", "MAX_EXTENT"]

MAX_CORNERS = 2_500
"""Obstacle corners a level may hold in all (the visibility graph is quadratic in them)."""
MIN_EXTENT, MAX_EXTENT = 1e-6, 1e9
"""The room sizes accepted: far enough from float underflow and overflow for exact predicates."""


def read_bounds(value: Any) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise InvalidLevelError("bounds", f"must be [width, height], got {describe(value)}")
    out = []
    for i in range(2):
        x = read_number(value[i], f"bounds[{i}]", positive=True)
        if not MIN_EXTENT <= x <= MAX_EXTENT:
            raise InvalidLevelError(
                f"bounds[{i}]", f"{fmt_num(x)} is outside the sizes this planner handles "
                f"({fmt_num(MIN_EXTENT)} to {fmt_num(MAX_EXTENT)}): scale the level's coordinates")
        out.append(x)
    return out[0], out[1]


def _label(i: int, oid: str | None = None) -> str:
    return f"obstacles[{i}] ({oid})" if oid else f"obstacles[{i}]"


_RawObstacle = tuple[str, tuple[Point, ...], "Point | None"]


def read_obstacles(value: Any, width: float, height: float) -> tuple[Obstacle, ...]:
    """Ids, polygons and reps; then pairwise overlaps; then default reps (§II, docs/design.md §3)."""
    items = read_list(value, "obstacles", what="obstacle")
    raw: list[_RawObstacle] = []
    first_seen: dict[str, int] = {}
    for i, item in enumerate(items):
        obj = read_object(item, _label(i))
        check_keys(obj, _label(i), ("id", "points"), ("rep",))
        oid = read_identifier(obj["id"], f"{_label(i)}.id")
        if oid in first_seen:
            raise InvalidLevelError(f"{_label(i)}.id", f"id {oid!r} is already used by {_label(first_seen[oid])}")
        first_seen[oid] = i
        raw.append(_read_obstacle(obj, _label(i, oid), width, height))
    corners = sum(len(pts) for _, pts, _ in raw)
    if corners > MAX_CORNERS:
        raise InvalidLevelError(
            "obstacles", f"{corners} corners in all is more than the {MAX_CORNERS} a level may hold "
            "(the visibility graph grows with their square); raise cablebot.core.level_scene.MAX_CORNERS "
            "to try anyway")
    _check_overlaps([(oid, pts) for oid, pts, _ in raw])
    return _with_reps(raw, width, height)


def _read_obstacle(obj: Mapping[str, Any], where: str, width: float, height: float) -> _RawObstacle:
    """One obstacle's simple polygon inside the bounds, and its rep when given (strictly inside)."""
    points = read_points(obj["points"], f"{where}.points")
    for j, p in enumerate(points):
        if not (0 <= p[0] <= width and 0 <= p[1] <= height):
            raise InvalidLevelError(
                f"{where}.points[{j}]",
                f"{fmt_point(p)} is outside the bounds [0, {fmt_num(width)}] x [0, {fmt_num(height)}]")
    problem = polygon_problem(points)
    if problem:
        raise InvalidLevelError(f"{where}.points", problem)
    rep = read_point(obj["rep"], f"{where}.rep") if "rep" in obj else None
    if rep is not None and not shapely.Polygon(points).contains(shapely.Point(rep)):
        raise InvalidLevelError(
            f"{where}.rep", f"{fmt_point(rep)} must lie strictly inside the obstacle (not on its edge)")
    return (str(obj["id"]), points, rep)


def _check_overlaps(polys: Sequence[tuple[str, Sequence[Point]]]) -> None:
    """Interiors pairwise disjoint; touching along an edge or at a point is allowed."""
    shapes = [shapely.Polygon(pts) for _, pts in polys]
    boxes = [shape.bounds for shape in shapes]
    for j in range(len(shapes)):
        for i in range(j):
            small = min(shapes[i].area, shapes[j].area)
            if boxes_overlap(boxes[i], boxes[j]) and interiors_overlap(shapes[i], shapes[j], area_scale=small):
                spot = shapes[i].intersection(shapes[j]).representative_point()
                raise InvalidLevelError(
                    _label(j, polys[j][0]),
                    f"overlaps obstacle {polys[i][0]} ({_label(i)}) around {fmt_point((spot.x, spot.y))}; "
                    "obstacles may touch but not overlap")


def _with_reps(raw: Sequence[_RawObstacle], width: float, height: float) -> tuple[Obstacle, ...]:
    """Given reps are used as is (and must not share an x); missing ones avoid every taken x."""
    owner: dict[float, int] = {}
    for i, (oid, _, rep) in enumerate(raw):
        if rep is None:
            continue
        if rep[0] in owner:
            k = owner[rep[0]]
            raise InvalidLevelError(
                f"{_label(i, oid)}.rep",
                f"shares x = {fmt_num(rep[0])} with the rep of obstacle {raw[k][0]} ({_label(k)}); "
                "rays go vertically up from the reps, so move one of them sideways inside its obstacle")
        owner[rep[0]] = i
    taken = list(owner)
    obstacles = []
    for i, (oid, points, rep) in enumerate(raw):
        if rep is None:
            rep = default_rep(shapely.Polygon(points), taken, min_gap=1e-9 * max(width, height))
            if rep is None:
                raise InvalidLevelError(
                    f"{_label(i, oid)}.rep", "could not place a rep inside the obstacle away from the "
                    "other reps' x; give one explicitly")
            taken.append(rep[0])
        obstacles.append(Obstacle.make(oid, points, rep))
    return tuple(obstacles)


def read_anchors(value: Any, env: Environment) -> tuple[Point, ...]:
    """Control points on the rectangle's boundary, listed cyclically (§III, docs/design.md §6).

    An anchor cannot lie strictly inside an obstacle: obstacle interiors are in the open rectangle.
    """
    points = read_points(value, "anchors", min_len=2)
    params: list[float] = []
    for i, p in enumerate(points):
        t = perimeter_parameter(p, env.width, env.height)
        if t is None:
            w, h = fmt_num(env.width), fmt_num(env.height)
            raise InvalidLevelError(
                f"anchors[{i}]", f"{fmt_point(p)} is not on the boundary of the {w} x {h} rectangle: "
                f"x must be 0 or {w}, or y must be 0 or {h}")
        if p in points[:i]:
            raise InvalidLevelError(f"anchors[{i}]", f"{fmt_point(p)} repeats anchors[{points.index(p)}]")
        params.append(t)
    problem = cyclic_order_problem(params)
    if problem:
        raise InvalidLevelError("anchors", problem)
    _check_contacts(points, env)
    return points


def _check_contacts(anchors: Sequence[Point], env: Environment) -> None:
    """Contacts are solid (docs/design.md §3): no anchor on one, all anchors in one part of free space."""
    for i, p in enumerate(anchors):
        why = env.why_not_free(p)
        if why is not None:
            raise InvalidLevelError(
                f"anchors[{i}]", f"{fmt_point(p)} is {why}: a cable cannot leave a winch there")
    home = env.region_of(anchors[0])
    for i, p in enumerate(anchors[1:], 1):
        if env.region_of(p) != home:
            raise InvalidLevelError(
                f"anchors[{i}]", f"{fmt_point(p)} is sealed off from anchors[0] "
                f"{fmt_point(anchors[0])} by {_sealers(env, env.region_of(p))} (touching solids)")


def _sealers(env: Environment, region: int | None) -> str:
    return " and ".join(env.sealing(region)) if region is not None else "a contact"


def _check_reachable(p: Point, field: str, env: Environment, home: Point) -> None:
    """A free point must lie in the part of free space where the winches are (docs/design.md §3)."""
    if len(env.free_regions) < 2:
        return
    region = env.region_of(p)
    if region != env.region_of(home):
        raise InvalidLevelError(
            field, f"{fmt_point(p)} is in a pocket sealed off from the anchors by {_sealers(env, region)}")


def read_free_point(value: Any, field: str, env: Environment, home: Point | None = None) -> Point:
    """A point in the rectangle, not strictly inside an obstacle (touching obstacles are one block)."""
    p = read_point(value, field)
    if not (0 <= p[0] <= env.width and 0 <= p[1] <= env.height):
        raise InvalidLevelError(
            field, f"{fmt_point(p)} is outside the bounds [0, {fmt_num(env.width)}] x [0, {fmt_num(env.height)}]")
    if env.obstacles and env.solid.contains(shapely.Point(p)):
        inside = [o.id for o in env.obstacles if o.polygon.covers(shapely.Point(p))]
        raise InvalidLevelError(field, f"{fmt_point(p)} is inside obstacle {' / '.join(inside)}")
    why = env.why_not_free(p)
    if why is not None:
        raise InvalidLevelError(field, f"{fmt_point(p)} is {why}")
    if home is not None:
        _check_reachable(p, field, env, home)
    return p


def read_cables(
    value: Any, robot: Point | None, anchors: Sequence[Point], env: Environment
) -> tuple[tuple[Point, ...], ...]:
    """Cable i: a polyline from the robot to anchor i that never enters an obstacle (§IV-A)."""
    if robot is None:
        raise InvalidLevelError("cables", 'cables start at the robot: add "robot": [x, y] to the level')
    items = read_list(value, "cables", what="cable")
    if len(items) != len(anchors):
        raise InvalidLevelError("cables", f"needs exactly one cable per anchor ({len(anchors)}), got {len(items)}")
    cables = []
    for i, item in enumerate(items):
        where = f"cables[{i}]"
        pts = read_points(item, where, min_len=2)
        if pts[0] != robot:
            raise InvalidLevelError(f"{where}[0]", f"{fmt_point(pts[0])} must be the robot {fmt_point(robot)}")
        if pts[-1] != anchors[i]:
            raise InvalidLevelError(
                f"{where}[{len(pts) - 1}]", f"{fmt_point(pts[-1])} must be anchors[{i}] {fmt_point(anchors[i])}")
        for j, p in enumerate(pts):
            read_free_point(list(p), f"{where}[{j}]", env, anchors[0])
        for j in range(len(pts) - 1):
            if segment_enters(pts[j], pts[j + 1], env.sealed) or env.passes_contact(pts[j], pts[j + 1]):
                raise InvalidLevelError(
                    where, f"the segment from {fmt_point(pts[j])} to {fmt_point(pts[j + 1])} "
                    "passes through an obstacle (cables may touch obstacles, not cross them)")
        cables.append(pts)
    return tuple(cables)


def read_friction(value: Any, env: Environment) -> float | dict[str, float]:
    """``"mu"``: a friction coefficient >= 0 for every obstacle, or ``{"a": 0.3, ...}`` per obstacle id."""
    if isinstance(value, Mapping):
        out: dict[str, float] = {}
        for oid, v in value.items():
            if oid not in env.index:
                raise InvalidLevelError(f"mu.{oid}", f"no obstacle {oid!r}; the level has {', '.join(env.ids)}")
            out[oid] = _coefficient(v, f"mu.{oid}")
        return out
    return _coefficient(value, "mu")


def _coefficient(value: Any, field: str) -> float:
    mu = read_number(value, field)
    if not 0 <= mu <= MAX_MU:
        raise InvalidLevelError(field, f"a friction coefficient is between 0 and {MAX_MU:g}, got {fmt_num(mu)}")
    return mu
