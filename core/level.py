"""Levels: one JSON scene a file (docs/design.md §6), validated on load, never half-loaded.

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
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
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
    fmt_num,
    fmt_point,
    interiors_overlap,
    parse_int,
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
)
from .scenario import Scenario, read_scenarios

__all__ = [
    "Scenario", "Level", "parse_level", "load_level", "save_level", "fitting_level", "level_path",
    "builtin_levels", "LEVELS_DIR", "FORMAT",
]

# In a wheel the levels are package data of ``cablebot.levels``; in a checkout (editable install)
# the same lookup finds the working tree's ``levels/``.
LEVELS_DIR = Path(str(resources.files("cablebot.levels")))
FORMAT = 1
MAX_LEVEL_BYTES = 16 * 2**20
"""Level files larger than this are refused before they are read."""
MAX_LEVEL_TASKS = 1000
"""Task points a level may hold (a tour visits at most ``tour.MAX_TASKS`` of them)."""
MAX_CORNERS = 2_500
"""Obstacle corners a level may hold in all (the visibility graph is quadratic in them)."""
MIN_EXTENT, MAX_EXTENT = 1e-6, 1e9
"""The room sizes accepted: far enough from float underflow and overflow for exact predicates."""
"""The only level format so far."""

_REQUIRED = ("format", "name", "bounds", "obstacles", "anchors")
_OPTIONAL = ("title", "description", "robot", "cables", "tasks", "limit", "scenarios", "expect",
             "lesson")


@dataclass(frozen=True)
class Level:
    """A validated scene (docs/design.md §6).  Build it with :func:`parse_level` or :func:`load_level`."""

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

    Rules (docs/design.md §6): required keys ``format`` (= 1), ``name``, ``bounds`` ``[W, H]``,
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
    robot = _read_free_point(obj["robot"], "robot", env, anchors[0]) if "robot" in obj else None
    cables = _read_cables(obj["cables"], robot, anchors, env) if "cables" in obj else ()
    task_items = read_list(obj.get("tasks", []), "tasks")
    if len(task_items) > MAX_LEVEL_TASKS:
        raise InvalidLevelError("tasks", f"{len(task_items)} task points is more than the {MAX_LEVEL_TASKS} a level "
                                "may hold (cablebot.core.level.MAX_LEVEL_TASKS)")
    tasks = tuple(_read_free_point(t, f"tasks[{i}]", env, anchors[0]) for i, t in enumerate(task_items))
    limit = read_number(obj["limit"], "limit", positive=True) if "limit" in obj else None
    scenarios = read_scenarios(obj.get("scenarios", []), env)
    expect = dict(read_object(obj.get("expect", {}), "expect"))
    n_cables = len(cables) or (len(anchors) if robot is not None else 0)
    lesson = parse_lesson(obj["lesson"], env, n_cables) if "lesson" in obj else None
    return Level(name, title, description, env, anchors, robot, cables, tasks, limit,
                 scenarios, expect, FORMAT, lesson)


def _read_bounds(value: Any) -> tuple[float, float]:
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


def _read_obstacles(value: Any, width: float, height: float) -> tuple[Obstacle, ...]:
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
            "(the visibility graph grows with their square); raise cablebot.core.level.MAX_CORNERS "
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


def _read_anchors(value: Any, env: Environment) -> tuple[Point, ...]:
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


def _read_free_point(value: Any, field: str, env: Environment, home: Point | None = None) -> Point:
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
            _read_free_point(list(p), f"{where}[{j}]", env, anchors[0])
        for j in range(len(pts) - 1):
            if segment_enters(pts[j], pts[j + 1], env.sealed) or env.passes_contact(pts[j], pts[j + 1]):
                raise InvalidLevelError(
                    where, f"the segment from {fmt_point(pts[j])} to {fmt_point(pts[j + 1])} "
                    "passes through an obstacle (cables may touch obstacles, not cross them)")
        cables.append(pts)
    return tuple(cables)


def level_path(name_or_path: str | Path) -> Path:
    """A file path, or the name of a built-in level in ``levels/`` (with or without ``.json``)."""
    p = Path(name_or_path)
    try:
        if p.is_file():
            return p
    except OSError as exc:  # a name too long for the file system, say
        raise InvalidLevelError("", f"cannot open level file {_shown(str(name_or_path))!r}: {exc.strerror}") from None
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
        size = path.stat().st_size
        if size > MAX_LEVEL_BYTES:
            raise InvalidLevelError("", f"{path.name} is {size} bytes, more than the {MAX_LEVEL_BYTES} a level "
                                    "file may have (cablebot.core.level.MAX_LEVEL_BYTES)")
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidLevelError("", f"cannot read {path}: {exc}") from None
    return parse_level(_decode(text, path.name), source=path.name)


def _decode(text: str, name: str) -> Any:
    """JSON text to values; every failure becomes one :class:`InvalidLevelError` with its place."""
    try:
        return json.loads(text, object_pairs_hook=_no_duplicate_keys, parse_int=parse_int)
    except json.JSONDecodeError as exc:
        raise InvalidLevelError(
            "", f"{name} is not valid JSON: line {exc.lineno}, column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise InvalidLevelError("", f"{name} nests lists or objects too deeply (levels need a few)") from None
    except InvalidLevelError as exc:
        raise InvalidLevelError("", f"{name}: {exc.reason}{_key_lines(text, exc.reason)}") from None


def _key_lines(text: str, reason: str) -> str:
    """Where a duplicate key appears (``" (lines 3 and 9)"``), when the message names one."""
    key = reason.split("'")[1] if reason.count("'") >= 2 else None
    if key is None:
        return ""
    lines = [text.count("\n", 0, m.start()) + 1 for m in re.finditer(re.escape(json.dumps(key)) + r"\s*:", text)]
    return f" (lines {', '.join(map(str, lines[:5]))})" if len(lines) > 1 else ""


def _shown(text: str) -> str:
    return text if len(text) <= 80 else text[:40] + "..." + text[-30:]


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
    data = level.to_dict()
    try:
        parse_level(data)
    except InvalidLevelError as exc:
        raise InvalidLevelError("", f"not saved: {out.name} would not load again ({exc})") from None
    _write_atomically(out, json.dumps(data, indent=2) + "\n")
    return out


def _write_atomically(out: Path, text: str) -> None:
    """Write beside ``out``, then rename over it: a failed write leaves the old file as it was."""
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, out)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise InvalidLevelError("", f"cannot write {out}: {exc.strerror or exc}; nothing was changed") from None


def fitting_level(level: Level) -> tuple[Level, list[str]]:
    """The level as it can be saved after edits, and notes on what had to change.

    Dragging obstacles can make a scenario's motion (§IV-C) leave the bounds or collide; such
    scenarios are left out, the others' probabilities rescaled to sum to 1, and each note says
    which scenario and why.  Raises :class:`InvalidLevelError` if the rest still does not load.
    """
    data = level.to_dict()
    try:
        parse_level(data)
        return level, []
    except InvalidLevelError:
        pass
    keep, notes = [], []
    for s in level.scenarios:
        alone = {**data, "scenarios": [{"name": s.name, "probability": 1.0,
                                        "moves": {k: [list(p) for p in v] for k, v in s.moves.items()}}]}
        try:
            parse_level(alone)
            keep.append(s)
        except InvalidLevelError as exc:
            notes.append(f"scenario {s.name} no longer fits ({exc.reason}): left out")
    total = sum(s.probability for s in keep)
    rescaled = [replace(s, probability=s.probability / total) for s in keep] if total > 0 else []
    if notes and rescaled and abs(total - 1) > 1e-12:
        notes.append("the other scenarios' probabilities were rescaled to sum to 1")
    out = replace(level, scenarios=tuple(rescaled))
    parse_level(out.to_dict())
    return out, notes
