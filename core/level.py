"""Levels: one JSON scene a file (DESIGN §6), validated on load, never half-loaded.

A level holds the environment of paper §II (rectangle and polygonal obstacles with their
representative points), the control points (anchors) of §III, an optional robot with its cables
(§IV-A), task points (§IV-B), a cable-length limit L (Alg. 1), the potential obstacle
configurations of §IV-C (``scenarios``) and an ``expect`` block checked by tests.

:func:`parse_level` checks everything and raises one :class:`~cablebot.core.errors.InvalidLevelError`
naming the field and the reason; the rules are listed in its docstring.  :func:`load_level` reads
a file (or a built-in level by name), :func:`save_level` writes one.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

import shapely

from .environment import Environment, Obstacle
from .errors import InvalidLevelError
from .geometry import Point
from .lesson import Lesson, parse_lesson
from .level_checks import (
    boxes_overlap,
    check_keys,
    cyclic_order_problem,
    default_rep,
    describe,
    first_contact,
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
    read_string,
    segment_enters,
    sweep_hits,
)

__all__ = [
    "Scenario", "Level", "parse_level", "load_level", "save_level", "level_path",
    "builtin_levels", "LEVELS_DIR", "FORMAT",
]

# In a wheel the levels are package data of ``cablebot.levels``; in a checkout (editable install)
# the same lookup finds the working tree's ``levels/``.
LEVELS_DIR = Path(str(resources.files("cablebot.levels")))
FORMAT = 1
"""The only level format so far."""

_REQUIRED = ("format", "name", "bounds", "obstacles", "anchors")
_OPTIONAL = ("title", "description", "robot", "cables", "tasks", "limit", "scenarios", "expect",
             "lesson")
_PROBABILITY_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Scenario:
    """A potential obstacle configuration of §IV-C and the motion that leads to it.

    ``moves[id]`` lists waypoint offsets ``(dx, dy)`` relative to the obstacle's initial position.
    All moving obstacles move at once over the time ``t`` in ``[0, 1]``: an obstacle with ``k``
    waypoints starts at offset ``(0, 0)``, reaches waypoint ``j`` at ``t = j / k`` and moves at
    constant velocity on each leg.  Obstacles not in ``moves`` stay put.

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


@dataclass(frozen=True)
class Level:
    """A validated scene (DESIGN §6).  Build it with :func:`parse_level` or :func:`load_level`."""

    name: str
    title: str
    description: str
    environment: Environment
    anchors: tuple[Point, ...]
    robot: Point | None = None
    cables: tuple[tuple[Point, ...], ...] = ()
    tasks: tuple[Point, ...] = ()
    limit: float | None = None
    scenarios: tuple[Scenario, ...] = ()
    expect: Mapping[str, Any] = field(default_factory=dict)
    format: int = FORMAT
    lesson: Lesson | None = None
    """Teaching steps (:mod:`cablebot.core.lesson`), when the level is a lesson."""

    def to_dict(self) -> dict[str, Any]:
        """The level as JSON-ready data; :func:`parse_level` reads it back to an equal level."""
        env = self.environment
        d: dict[str, Any] = {
            "format": self.format,
            "name": self.name,
            "title": self.title,
            "description": self.description,
            "bounds": [env.width, env.height],
            "obstacles": [
                {"id": o.id, "points": [list(p) for p in o.points], "rep": list(o.rep)}
                for o in env.obstacles
            ],
            "anchors": [list(a) for a in self.anchors],
        }
        if self.robot is not None:
            d["robot"] = list(self.robot)
        if self.cables:
            d["cables"] = [[list(p) for p in c] for c in self.cables]
        if self.tasks:
            d["tasks"] = [list(t) for t in self.tasks]
        if self.limit is not None:
            d["limit"] = self.limit
        if self.scenarios:
            d["scenarios"] = [
                {"name": s.name, "probability": s.probability,
                 "moves": {k: [list(p) for p in v] for k, v in s.moves.items()}}
                for s in self.scenarios
            ]
        if self.expect:
            d["expect"] = dict(self.expect)
        if self.lesson is not None:
            d["lesson"] = self.lesson.to_dict()
        return d


def parse_level(data: Any, *, source: str = "level") -> Level:
    """Build a :class:`Level` from decoded JSON, or raise :class:`InvalidLevelError`.

    Rules (DESIGN §6): required keys ``format`` (= 1), ``name``, ``bounds`` ``[W, H]``,
    ``obstacles`` and ``anchors``; no unknown keys anywhere.  Obstacle ids are unique
    identifiers; polygons are simple with >= 3 distinct corners and non-zero area, inside the
    bounds, and pairwise disjoint except for touching.  A given ``rep`` lies strictly inside its
    obstacle and is used as is; a missing one is chosen inside; no two reps share an x.  At
    least 2 distinct anchors on the rectangle's boundary, in order along it (either direction).
    Robot and tasks lie in the rectangle and not inside an obstacle (touching obstacles count as
    one block).  Cables (they need the robot): one per anchor, from the robot to that anchor,
    never through an obstacle.  ``limit`` > 0.  Scenarios (§IV-C): unique names, probabilities
    in [0, 1] summing to 1, moves of existing obstacles, and a motion that keeps obstacles inside
    the bounds and disjoint at every instant.  ``source`` names the file in messages.

    >>> level = parse_level({"format": 1, "name": "demo", "bounds": [10, 10],
    ...     "obstacles": [{"id": "a", "points": [[4, 4], [6, 4], [6, 6], [4, 6]]}],
    ...     "anchors": [[0, 0], [10, 0], [10, 10]]})
    >>> level.environment.obstacle("a").rep
    (5.0, 5.0)
    >>> parse_level({"format": 1, "name": "demo", "bounds": [10, 10], "obstacles": [],
    ...     "anchors": [[0, 0], [5, 5]]})
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidLevelError: anchors[1]: (5, 5) is not on the boundary of the 10 x 10 \
rectangle: x must be 0 or 10, or y must be 0 or 10
    """
    try:
        return _parse(data)
    except InvalidLevelError as exc:
        if source == "level":
            raise
        raise InvalidLevelError(exc.field, f"{exc.reason} (in {source})") from None


def _parse(data: Any) -> Level:
    obj = read_object(data, "")
    check_keys(obj, "", _REQUIRED, _OPTIONAL)
    fmt = obj["format"]
    if isinstance(fmt, bool) or fmt != FORMAT:
        raise InvalidLevelError("format", f"must be {FORMAT} (the only level format), got {describe(fmt)}")
    name = read_string(obj["name"], "name", nonempty=True)
    title = read_string(obj.get("title", ""), "title")
    description = read_string(obj.get("description", ""), "description")
    width, height = _read_bounds(obj["bounds"])
    env = Environment(width, height, _read_obstacles(obj["obstacles"], width, height))
    anchors = _read_anchors(obj["anchors"], env)
    robot = _read_free_point(obj["robot"], "robot", env) if "robot" in obj else None
    cables = _read_cables(obj["cables"], robot, anchors, env) if "cables" in obj else ()
    tasks = tuple(
        _read_free_point(t, f"tasks[{i}]", env)
        for i, t in enumerate(read_list(obj.get("tasks", []), "tasks"))
    )
    limit = read_number(obj["limit"], "limit", positive=True) if "limit" in obj else None
    scenarios = _read_scenarios(obj.get("scenarios", []), env)
    expect = dict(read_object(obj.get("expect", {}), "expect"))
    n_cables = len(cables) or (len(anchors) if robot is not None else 0)
    lesson = parse_lesson(obj["lesson"], env, n_cables) if "lesson" in obj else None
    return Level(name, title, description, env, anchors, robot, cables, tasks, limit,
                 scenarios, expect, FORMAT, lesson)


def _read_bounds(value: Any) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise InvalidLevelError("bounds", f"must be [width, height], got {describe(value)}")
    return (read_number(value[0], "bounds[0]", positive=True),
            read_number(value[1], "bounds[1]", positive=True))


def _label(i: int, oid: str | None = None) -> str:
    return f"obstacles[{i}] ({oid})" if oid else f"obstacles[{i}]"


_RawObstacle = tuple[str, tuple[Point, ...], "Point | None"]


def _read_obstacles(value: Any, width: float, height: float) -> tuple[Obstacle, ...]:
    """Ids, polygons and reps; then pairwise overlaps; then default reps (§II, DESIGN §3)."""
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
    _check_overlaps([(oid, pts) for oid, pts, _ in raw], width * height)
    return _with_reps(raw, width, height)


def _read_obstacle(obj: Mapping[str, Any], where: str, width: float, height: float) -> _RawObstacle:
    """One obstacle's simple polygon inside the bounds, and its rep when given (strictly inside)."""
    points = read_points(obj["points"], f"{where}.points")
    problem = polygon_problem(points)
    if problem:
        raise InvalidLevelError(f"{where}.points", problem)
    for j, p in enumerate(points):
        if not (0 <= p[0] <= width and 0 <= p[1] <= height):
            raise InvalidLevelError(
                f"{where}.points[{j}]",
                f"{fmt_point(p)} is outside the bounds [0, {fmt_num(width)}] x [0, {fmt_num(height)}]")
    rep = read_point(obj["rep"], f"{where}.rep") if "rep" in obj else None
    if rep is not None and not shapely.Polygon(points).contains(shapely.Point(rep)):
        raise InvalidLevelError(
            f"{where}.rep", f"{fmt_point(rep)} must lie strictly inside the obstacle (not on its edge)")
    return (str(obj["id"]), points, rep)


def _check_overlaps(polys: Sequence[tuple[str, Sequence[Point]]], scale: float) -> None:
    """Interiors pairwise disjoint; touching along an edge or at a point is allowed."""
    shapes = [shapely.Polygon(pts) for _, pts in polys]
    boxes = [shape.bounds for shape in shapes]
    for j in range(len(shapes)):
        for i in range(j):
            if boxes_overlap(boxes[i], boxes[j]) and interiors_overlap(shapes[i], shapes[j], area_scale=scale):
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


def _read_anchors(value: Any, env: Environment) -> tuple[Point, ...]:
    """Control points on the rectangle's boundary, listed cyclically (§III, DESIGN §6).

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
    return points


def _read_free_point(value: Any, field: str, env: Environment) -> Point:
    """A point in the rectangle, not strictly inside an obstacle (touching obstacles are one block)."""
    p = read_point(value, field)
    if not (0 <= p[0] <= env.width and 0 <= p[1] <= env.height):
        raise InvalidLevelError(
            field, f"{fmt_point(p)} is outside the bounds [0, {fmt_num(env.width)}] x [0, {fmt_num(env.height)}]")
    if env.obstacles and env.solid.contains(shapely.Point(p)):
        inside = [o.id for o in env.obstacles if o.polygon.covers(shapely.Point(p))]
        raise InvalidLevelError(field, f"{fmt_point(p)} is inside obstacle {' / '.join(inside)}")
    return p


def _read_cables(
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
            _read_free_point(list(p), f"{where}[{j}]", env)
        for j in range(len(pts) - 1):
            if segment_enters(pts[j], pts[j + 1], env.solid):
                raise InvalidLevelError(
                    where, f"the segment from {fmt_point(pts[j])} to {fmt_point(pts[j + 1])} "
                    "passes through an obstacle (cables may touch obstacles, not cross them)")
        cables.append(pts)
    return tuple(cables)


def _read_scenarios(value: Any, env: Environment) -> tuple[Scenario, ...]:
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


def level_path(name_or_path: str | Path) -> Path:
    """A file path, or the name of a built-in level in ``levels/`` (with or without ``.json``)."""
    p = Path(name_or_path)
    if p.is_file():
        return p
    if p.parent != Path(".") or p.suffix not in ("", ".json"):
        raise InvalidLevelError("", f"no level file {str(name_or_path)!r}")
    for cand in (LEVELS_DIR / p.name, LEVELS_DIR / f"{p.name}.json"):
        if cand.is_file():
            return cand
    names = ", ".join(q.stem for q in builtin_levels()) or "none"
    raise InvalidLevelError(
        "", f"no level file or built-in level named {str(name_or_path)!r} (built-in levels: {names})")


def builtin_levels() -> list[Path]:
    """Paths of the built-in levels, sorted by name."""
    return sorted(LEVELS_DIR.glob("*.json"))


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, val in pairs:
        if key in out:
            raise InvalidLevelError("", f"the key {key!r} appears twice in one object")
        out[key] = val
    return out


def load_level(name_or_path: str | Path) -> Level:
    """Read, decode and validate a level file (or built-in level name); see :func:`parse_level`.

    Every problem (missing file, unreadable bytes, bad JSON with its line and column, duplicate
    keys, invalid content) raises :class:`InvalidLevelError`; an example is in :func:`save_level`.
    """
    path = level_path(name_or_path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidLevelError("", f"cannot read {path}: {exc}") from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as exc:
        raise InvalidLevelError(
            "", f"{path.name} is not valid JSON: line {exc.lineno}, column {exc.colno}: {exc.msg}") from None
    except InvalidLevelError as exc:
        raise InvalidLevelError("", f"{path.name}: {exc.reason}") from None
    return parse_level(data, source=path.name)


def save_level(level: Level, path: str | Path) -> Path:
    """Write ``level`` as indented JSON; :func:`load_level` reads it back to an equal level.

    >>> import pathlib, tempfile
    >>> level = parse_level({"format": 1, "name": "demo", "bounds": [10, 10], "obstacles": [],
    ...     "anchors": [[0, 0], [10, 10]]})
    >>> path = save_level(level, pathlib.Path(tempfile.mkdtemp()) / "demo.json")
    >>> load_level(path) == level
    True
    """
    out = Path(path)
    try:
        out.write_text(json.dumps(level.to_dict(), indent=2) + "\n", encoding="utf-8")
    except OSError as exc:
        raise InvalidLevelError("", f"cannot write {out}: {exc}") from None
    return out
