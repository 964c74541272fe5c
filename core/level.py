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
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

from .environment import Environment
from .errors import InvalidLevelError
from .geometry import Point
from .lesson import Lesson, parse_lesson
from .level_checks import (
    check_keys,
    describe,
    parse_int,
    read_list,
    read_number,
    read_object,
    read_string,
)
from .level_scene import read_anchors, read_bounds, read_cables, read_free_point, read_friction, read_obstacles
from .scenario import Scenario, read_scenarios

__all__ = [
    "Scenario", "Level", "parse_level", "load_level", "save_level", "fitting_level", "level_path",
    "builtin_levels", "LEVELS_DIR", "FORMAT", "SCHEMA_PATH",
]

# In a wheel the levels are package data of ``cablebot.levels``; in a checkout (editable install)
# the same lookup finds the working tree's ``levels/``.
LEVELS_DIR = Path(str(resources.files("cablebot.levels")))
FORMAT = 1
"""The only level format so far."""
SCHEMA_PATH = LEVELS_DIR / "level.schema.json"
"""The JSON Schema of level files (shipped beside the built-in levels, which name it in ``$schema``)."""
MAX_LEVEL_BYTES = 16 * 2**20
"""Level files larger than this are refused before they are read."""
MAX_LEVEL_TASKS = 1000
"""Task points a level may hold (a tour visits at most ``tour.MAX_TASKS`` of them)."""

_REQUIRED = ("format", "name", "bounds", "obstacles", "anchors")
_OPTIONAL = ("title", "description", "robot", "cables", "tasks", "limit", "scenarios", "expect",
             "lesson", "mu", "$schema")


@dataclass(frozen=True)
class Level:
    """A validated scene (docs/design.md §6).  Build it with :func:`parse_level` or :func:`load_level`.

    Parameters
    ----------
    name : str
        The level's name.
    title : str
        Its title for people (``""``: none).
    description : str
        What the level shows (``""``: none).
    environment : Environment
        The room and its obstacles (§II).
    anchors : tuple of (float, float)
        The control points on the walls (§III), in order along them (either direction).
    robot : (float, float) or None
        The robot's position (§IV-A); None: no robot.
    cables : tuple of tuple of (float, float)
        Cable ``i`` as a polyline from the robot to ``anchors[i]`` (numbering from 0); one per anchor, or none.
    tasks : tuple of (float, float)
        Task points (§IV-B).
    limit : float or None
        The cable-length limit L (Alg. 1); None: not set.
    scenarios : tuple of Scenario
        The potential obstacle configurations (§IV-C).
    expect : mapping of str to object
        Expected results, checked by the tests.
    format : int
        The level format (1, the only one).
    lesson : Lesson or None
        Teaching steps, when the level is a lesson.
    mu : float or mapping of str to float
        Capstan friction where the cables wrap corners: one coefficient, or one per obstacle id (the others 0).

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> level = load_level("one-square")
    >>> level.title, level.environment.ids, level.anchors[:2]
    ('One obstacle', ('a',), ((0.0, 0.0), (0.0, 200.0)))
    >>> level.robot, len(level.cables), level.tasks, level.limit
    ((100.0, 40.0), 4, ((40.0, 40.0), (160.0, 40.0)), 1000.0)
    """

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
    mu: float | Mapping[str, float] = 0.0
    """Capstan friction where the cables wrap corners (:mod:`cablebot.core.wraps`): one coefficient
    for every obstacle, or one per obstacle id (the others 0); the statics' default (§III-B)."""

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
        if self.mu:
            d["mu"] = dict(self.mu) if isinstance(self.mu, Mapping) else self.mu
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

    Parameters
    ----------
    data : object
        Decoded JSON (a dict for a valid level).
    source : str
        How messages name the file.

    Returns
    -------
    Level
        The validated level.

    Raises
    ------
    InvalidLevelError
        The first problem found; ``field`` names where, ``reason`` says why.

    Examples
    --------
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
    if "$schema" in obj:  # where editors find level.schema.json; nothing to keep
        read_string(obj["$schema"], "$schema")
    title = read_string(obj.get("title", ""), "title")
    description = read_string(obj.get("description", ""), "description")
    width, height = read_bounds(obj["bounds"])
    env = Environment(width, height, read_obstacles(obj["obstacles"], width, height))
    anchors = read_anchors(obj["anchors"], env)
    robot = read_free_point(obj["robot"], "robot", env, anchors[0]) if "robot" in obj else None
    cables = read_cables(obj["cables"], robot, anchors, env) if "cables" in obj else ()
    task_items = read_list(obj.get("tasks", []), "tasks")
    if len(task_items) > MAX_LEVEL_TASKS:
        raise InvalidLevelError("tasks", f"{len(task_items)} task points is more than the {MAX_LEVEL_TASKS} a level "
                                "may hold (cablebot.core.level.MAX_LEVEL_TASKS)")
    tasks = tuple(read_free_point(t, f"tasks[{i}]", env, anchors[0]) for i, t in enumerate(task_items))
    limit = read_number(obj["limit"], "limit", positive=True) if "limit" in obj else None
    scenarios = read_scenarios(obj.get("scenarios", []), env)
    expect = dict(read_object(obj.get("expect", {}), "expect"))
    n_cables = len(cables) or (len(anchors) if robot is not None else 0)
    lesson = parse_lesson(obj["lesson"], env, n_cables) if "lesson" in obj else None
    mu = read_friction(obj["mu"], env) if "mu" in obj else 0.0
    return Level(name, title, description, env, anchors, robot, cables, tasks, limit,
                 scenarios, expect, FORMAT, lesson, mu)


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
    """Paths of the built-in levels, sorted by name (the schema beside them is not one).

    Returns
    -------
    list of pathlib.Path
        One file per built-in level.

    Examples
    --------
    >>> from cablebot.core import builtin_levels, load_level
    >>> names = [p.stem for p in builtin_levels()]
    >>> [n for n in names if n.startswith("lesson-")][:2], "paper-fig7" in names
    (['lesson-1-words', 'lesson-2-cancellation'], True)
    >>> load_level(builtin_levels()[0]).name == names[0]
    True
    """
    return sorted(p for p in LEVELS_DIR.glob("*.json") if p != SCHEMA_PATH)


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

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        A level file, or the name of a built-in level (``"paper-fig7"``).

    Returns
    -------
    Level
        The validated level.

    Raises
    ------
    InvalidLevelError
        The file is missing, unreadable, not JSON, or not a valid level.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> level = load_level("paper-fig7")
    >>> level.name, level.environment.ids, level.robot, len(level.cables)
    ('paper-fig7', ('a', 'b', 'g'), (60.0, 60.0), 4)
    >>> load_level("paper-fig99")
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidLevelError: no level file or built-in level named 'paper-fig99' (built-in levels: ...)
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

    Parameters
    ----------
    level : Level
        The level to write.
    path : str or pathlib.Path
        The file; written beside and renamed, so a failed write leaves the old file.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InvalidLevelError
        The level would not load again (the message names the field).

    Examples
    --------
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

    Parameters
    ----------
    level : Level
        The edited level.

    Returns
    -------
    tuple of (Level, list of str)
        The level to save and the notes on scenarios left out.

    Raises
    ------
    InvalidLevelError
        The level does not load even without the scenarios (obstacles overlap, say).

    Examples
    --------
    >>> import dataclasses
    >>> from cablebot.core import fitting_level, load_level
    >>> level = load_level("paper-fig10")
    >>> moved = dataclasses.replace(level, environment=level.environment.moved({"a": (0, -20)}))
    >>> fitted, notes = fitting_level(moved)
    >>> notes
    ['scenario P1 no longer fits (obstacles a and b collide during the motion, ...): left out',
     "the other scenarios' probabilities were rescaled to sum to 1"]
    >>> [(s.name, round(s.probability, 3)) for s in fitted.scenarios], fitting_level(level) == (level, [])
    ([('P2', 0.6), ('P3', 0.4)], True)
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
