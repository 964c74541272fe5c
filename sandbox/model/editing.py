"""Building a scene by hand, with undo and redo (docs/design.md §5, §6): the front-end-neutral edits.

:class:`SceneEditing` is mixed into :class:`~cablebot.sandbox.model.model.Model`: add an obstacle
(from clicked corners, or a dropped square, triangle or L that can then be resized), delete one,
drag a corner, resize the room.  Every edit is checked the way a level file is checked on load
(:func:`cablebot.core.level.parse_level`: simple polygons, inside the room, no overlaps, reps
strictly inside and on distinct vertical lines, anchors on the boundary, robot and tasks in
free space), so an edited scene always saves to a loadable level; a refused edit raises
:class:`EditError` with the level check's reason and changes nothing.

Cables are not cut by an edit: their polylines are kept, their words are read with the new
rays (§II-C), and the recompute pulls them taut in that class (§II-D), so a cable under a new
obstacle slides off on the side of its representative point where it lay.

:class:`History` keeps the states before each edit (any model edit: drags, anchors, tasks, L,
and the scene edits here); a drag is one step (the pointer groups its motions).
"""

from __future__ import annotations

import dataclasses
import math
import string
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from shapely.geometry import Point as ShapelyPoint

from cablebot.core import (
    CablebotError,
    Environment,
    FoldedGraph,
    InvalidLevelError,
    Level,
    Obstacle,
    Point,
    VisibilityGraph,
    homotopy_word,
    parse_level,
)

__all__ = ["EditError", "SceneState", "History", "SceneEditing", "SHAPES", "shape_points"]

SHAPES: dict[str, tuple[Point, ...]] = {
    "square": ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)),
    "triangle": ((-0.5, -0.4), (0.5, -0.4), (0.0, 0.5)),
    "L": ((-0.5, -0.5), (0.5, -0.5), (0.5, -0.1), (-0.1, -0.1), (-0.1, 0.5), (-0.5, 0.5)),
}
"""Shapes to drop, one unit across, centred on the origin (the L is concave: its pocket matters)."""

MAX_UNDO = 200


class EditError(CablebotError):
    """A refused scene edit; the message says why (the level check's reason)."""


def shape_points(kind: str, center: Sequence[float], size: float) -> list[Point]:
    """The corners of a ``kind`` shape ``size`` across, centred at ``center``, on a 0.5 grid.

    >>> shape_points("square", (100, 100), 20)
    [(90.0, 90.0), (110.0, 90.0), (110.0, 110.0), (90.0, 110.0)]
    """
    if kind not in SHAPES:
        raise EditError(f"unknown shape {kind!r}; shapes are {', '.join(SHAPES)}")
    if not size > 0:
        raise EditError(f"a shape's size must be positive, got {size:g}")
    cx, cy = float(center[0]), float(center[1])
    return [(round(2 * (cx + size * x)) / 2, round(2 * (cy + size * y)) / 2) for x, y in SHAPES[kind]]


@dataclass(frozen=True)
class SceneState:
    """Everything an edit can change, frozen (one undo step)."""

    level: Level
    env: Environment
    anchors: tuple[Point, ...]
    tasks: tuple[Point, ...]
    cables: tuple[tuple[Point, ...], ...]
    limit: float


class History:
    """Undo and redo stacks of :class:`SceneState`; inside :meth:`group` only the first push counts."""

    def __init__(self) -> None:
        self.undos: list[SceneState] = []
        self.redos: list[SceneState] = []
        self._depth = 0
        self._pushed = False

    def push(self, state: SceneState) -> None:
        if self._depth and self._pushed:
            return
        self._pushed = True
        if not self.undos or self.undos[-1] != state:
            self.undos = self.undos[-MAX_UNDO + 1:] + [state]
        self.redos.clear()

    @contextmanager
    def group(self) -> Iterator[None]:
        self.begin()
        try:
            yield
        finally:
            self.end()

    def begin(self) -> None:
        if self._depth == 0:
            self._pushed = False
        self._depth += 1

    def end(self) -> None:
        self._depth = max(0, self._depth - 1)

    def undo(self, now: SceneState) -> SceneState | None:
        """The state to go back to from ``now`` (None when there is nothing to undo)."""
        while self.undos and self.undos[-1] == now:  # edits that changed nothing
            self.undos.pop()
        if not self.undos:
            return None
        self.redos.append(now)
        return self.undos.pop()

    def redo(self, now: SceneState) -> SceneState | None:
        if not self.redos:
            return None
        self.undos.append(now)
        return self.redos.pop()


def checked_scene(env: Environment, anchors: Sequence[Point], robot: Point | None,
                  tasks: Sequence[Point], scenarios: Sequence[Any] = (), *, what: str = "edit") -> Level:
    """The edited scene as a level check sees it (reps placed where missing or no longer
    strictly inside), or :class:`EditError` naming what ``what`` would break.  Scenarios whose
    motion the edit blocks are left out (a saved level must load)."""
    obstacles = []
    for o in env.obstacles:
        item: dict[str, Any] = {"id": o.id, "points": [list(p) for p in o.points]}
        others = [u.rep[0] for u in env.obstacles if u.id != o.id]
        if o.polygon.contains(ShapelyPoint(o.rep)) and all(abs(o.rep[0] - x) > 1e-9 for x in others):
            item["rep"] = list(o.rep)
        obstacles.append(item)
    data: dict[str, Any] = {"format": 1, "name": "edit", "bounds": [env.width, env.height],
                            "obstacles": obstacles, "anchors": [list(a) for a in anchors],
                            "tasks": [list(t) for t in tasks]}
    if robot is not None:
        data["robot"] = list(robot)
    if scenarios:
        data["scenarios"] = [{"name": s.name, "probability": s.probability,
                              "moves": {k: [list(p) for p in v] for k, v in s.moves.items()}} for s in scenarios]
    try:
        return parse_level(data)
    except InvalidLevelError as exc:
        if exc.field.startswith("scenarios"):
            return checked_scene(env, anchors, robot, tasks, what=what)
        raise EditError(f"cannot {what}: {_readable(exc, env)}") from None


def _check_cables_unsealed(env: Environment, cables: Sequence[Sequence[Point]], what: str) -> None:
    """:class:`EditError` when an edit makes a kept cable run through a contact (docs/design.md §3):
    the cable's class then has no path, so no recompute could pull it taut.  A cable under a
    new obstacle is fine: it slides off (module docstring)."""
    for k, cable in enumerate(cables):
        for p in cable[1:-1]:
            why = env.why_not_free(p)
            if why is not None and why.startswith("on the contact"):
                raise EditError(f"cannot {what}: cable {k + 1} would run through ({p[0]:g}, {p[1]:g}), "
                                f"{why} (contacts are solid, so its class has no path)")
        for p, q in zip(cable, cable[1:]):
            if env.passes_contact(p, q):
                raise EditError(f"cannot {what}: cable {k + 1} would pass a contact between "
                                f"({p[0]:g}, {p[1]:g}) and ({q[0]:g}, {q[1]:g}) (contacts are solid)")


def _check_classes_have_paths(env: Environment, anchors: Sequence[Point], robot: Point | None,
                              cables: Sequence[Sequence[Point]], what: str) -> None:
    """:class:`EditError` when a kept cable's class, read with the new rays, has no path: the
    edit joined solids across the gap it ran through (docs/design.md §3), and no recompute could pull
    it out.  Exact (:mod:`cablebot.core.realizability`); only scenes whose obstacles touch each
    other or a wall can lose a class, so other edits pay nothing."""

    if robot is None or not env.joined:
        return
    g = VisibilityGraph(env, anchors)
    with g.temporary_points([robot]) as (r,):
        folded = FoldedGraph(g)
        for k, cable in enumerate(cables[: len(anchors)]):
            word = homotopy_word(cable, env)
            if not folded.realizable(r, g.n_corners + k, word):
                raise EditError(f"cannot {what}: cable {k + 1} (word {word}) would have no path: the solids "
                                "this edit joins seal the gap it runs through")


def _readable(exc: InvalidLevelError, env: Environment) -> str:
    """The level check's reason with ``obstacles[i]`` spelled as the obstacle's id."""
    field, reason = exc.field, exc.reason
    for i, o in enumerate(env.obstacles):
        for text in (f"obstacles[{i}] ({o.id})", f"obstacles[{i}]"):
            field, reason = field.replace(text, f"obstacle {o.id}"), reason.replace(f" ({text})", "")
    return f"{field}: {reason}" if field else reason


def _fresh_id(env: Environment) -> str:
    """The first unused letter (then a1, b1, ...): ids are the words' letters (docs/design.md §6)."""
    for k in range(100):
        for c in string.ascii_lowercase:
            oid = c if k == 0 else f"{c}{k}"
            if oid not in env.index:
                return oid
    raise EditError("no free obstacle id")


def _scaled_anchor(a: Point, w: float, h: float, nw: float, nh: float) -> Point:
    """An anchor kept on the same wall (corners stay corners) when the room becomes ``nw x nh``."""
    x = nw if a[0] == w else a[0] * nw / w
    y = nh if a[1] == h else a[1] * nh / h
    return (round(2 * x) / 2 if 0 < a[0] < w else x, round(2 * y) / 2 if 0 < a[1] < h else y)


class SceneEditing:
    """Scene edits and undo/redo for :class:`~cablebot.sandbox.model.model.Model` (see the module docstring)."""

    level: Level
    env: Environment
    anchors: list[Point]
    tasks: list[Point]
    robot: Point | None
    cables: list[list[Point]]
    limit: float

    def _schedule(self, structural: bool = False) -> None:
        raise NotImplementedError  # the Model's

    @property
    def history(self) -> History:
        if "_history" not in self.__dict__:
            self.__dict__["_history"] = History()
        return self.__dict__["_history"]  # type: ignore[no-any-return]

    def scene_state(self) -> SceneState:
        return SceneState(self.level, self.env, tuple(self.anchors), tuple(self.tasks),
                          tuple(tuple(c) for c in self.cables), self.limit)

    def checkpoint(self) -> None:
        """Remember the scene before an edit (one undo step; a drag groups its motions)."""
        self.history.push(self.scene_state())

    def _restore(self, s: SceneState) -> None:
        self.level, self.env, self.limit = s.level, s.env, s.limit
        self.anchors, self.tasks = list(s.anchors), list(s.tasks)
        self.cables = [list(c) for c in s.cables]
        self._motions: list[Any] = []
        self._schedule(structural=True)

    def undo(self) -> bool:
        """Undo the last edit (the app's ctrl-z); False when there is none."""
        state = self.history.undo(self.scene_state())
        if state is not None:
            self._restore(state)
        return state is not None

    def redo(self) -> bool:
        """Redo the last undone edit (ctrl-shift-z); False when there is none."""
        state = self.history.redo(self.scene_state())
        if state is not None:
            self._restore(state)
        return state is not None

    # -- edits -----------------------------------------------------------------------
    def _commit(self, env: Environment, what: str, *, anchors: Sequence[Point] | None = None) -> None:
        anchors = list(self.anchors if anchors is None else anchors)
        touched = {o.id for o in env.obstacles} ^ {o.id for o in self.env.obstacles}
        touched |= {o.id for o in env.obstacles if o.id in self.env.index and o != self.env.obstacle(o.id)}
        resized = (env.width, env.height) != (self.env.width, self.env.height)
        keep = () if resized else tuple(s for s in self.level.scenarios if not set(s.moves) & touched)
        checked = checked_scene(env, anchors, self.robot, self.tasks, keep, what=what)
        _check_cables_unsealed(checked.environment, self.cables, what)
        _check_classes_have_paths(checked.environment, anchors, self.robot, self.cables, what)
        self.checkpoint()
        # the level's expected results no longer hold for an edited scene
        self.level = dataclasses.replace(self.level, scenarios=checked.scenarios, expect={})
        if anchors != self.anchors:
            self.cables = [c[:-1] + [a] for c, a in zip(self.cables, anchors)]
        self.env, self.anchors = checked.environment, anchors
        self._schedule(structural=True)

    def add_obstacle(self, points: Sequence[Sequence[float]], oid: str | None = None) -> str:
        """Add a polygon obstacle with corners ``points``; returns its id (the next free letter)."""
        oid = oid or _fresh_id(self.env)
        if oid in self.env.index:
            raise EditError(f"cannot add obstacle {oid}: the id is taken")
        pts = tuple((float(p[0]), float(p[1])) for p in points)

        new = Obstacle(oid, pts, (math.nan, math.nan))  # the check places its rep
        self._commit(Environment(self.env.width, self.env.height, (*self.env.obstacles, new)),
                     f"add obstacle {oid}")
        return oid

    def drop_shape(self, kind: str, center: Sequence[float] | None = None, size: float | None = None) -> str:
        """Drop a square, triangle or L (:data:`SHAPES`) at ``center`` (default: the first free
        spot from the room's centre outwards); returns its id."""
        env = self.env
        size = size or 0.15 * min(env.width, env.height)
        if center is not None:
            return self.add_obstacle(shape_points(kind, center, size))
        last: EditError | None = None
        for c in _spots(env.width, env.height, size):
            try:
                return self.add_obstacle(shape_points(kind, c, size))
            except EditError as exc:
                last = exc
        raise EditError(f"no free spot for a {kind} {size:g} across ({last})")

    def remove_obstacle(self, oid: str) -> None:
        self._obstacle(oid)
        self._commit(Environment(self.env.width, self.env.height,
                                 tuple(o for o in self.env.obstacles if o.id != oid)), f"remove obstacle {oid}")

    def _obstacle(self, oid: str) -> Any:
        if oid not in self.env.index:
            raise EditError(f"no obstacle {oid!r}; obstacles are {', '.join(self.env.ids) or 'none'}")
        return self.env.obstacle(oid)

    def _replaced(self, oid: str, points: Sequence[Point]) -> Environment:

        o = self._obstacle(oid)
        obs = tuple(Obstacle.make(oid, points, o.rep) if u.id == oid else u for u in self.env.obstacles)
        return Environment(self.env.width, self.env.height, obs)

    def move_vertex(self, oid: str, i: int, p: Sequence[float]) -> None:
        """Move corner ``i`` of obstacle ``oid`` to ``p`` (refused if the polygon would
        self-intersect, overlap another or cover a point)."""
        pts = list(self._obstacle(oid).points)
        if not 0 <= i < len(pts):
            raise EditError(f"obstacle {oid} has corners 0 .. {len(pts) - 1}, not {i}")
        pts[i] = (round(2 * float(p[0])) / 2, round(2 * float(p[1])) / 2)
        if pts[i] == self.env.obstacle(oid).points[i]:
            return
        self._commit(self._replaced(oid, pts), f"move corner {i + 1} of obstacle {oid}")

    def resize_obstacle(self, oid: str, factor: float) -> None:
        """Scale obstacle ``oid`` by ``factor`` about its centroid."""
        if not factor > 0:
            raise EditError(f"a resize factor must be positive, got {factor:g}")
        o = self._obstacle(oid)
        c = o.polygon.centroid
        pts = [(round(2 * (c.x + factor * (x - c.x))) / 2, round(2 * (c.y + factor * (y - c.y))) / 2)
               for x, y in o.points]
        self._commit(self._replaced(oid, pts), f"resize obstacle {oid}")

    def resize_room(self, width: float, height: float) -> None:
        """The room becomes ``width x height``; anchors stay on their walls (corners on corners)."""
        if not (width > 0 and height > 0):
            raise EditError(f"the room needs a positive size, got {width:g} x {height:g}")
        w, h = self.env.width, self.env.height
        anchors = [_scaled_anchor(a, w, h, float(width), float(height)) for a in self.anchors]
        self._commit(Environment(float(width), float(height), self.env.obstacles),
                     f"resize the room to {width:g} x {height:g}", anchors=anchors)

    def vertex_at(self, p: Sequence[float], radius: float) -> tuple[str, int] | None:
        """The obstacle corner within ``radius`` of ``p`` (the nearest), if any."""
        best = None
        for o in self.env.obstacles:
            for i, q in enumerate(o.points):
                d = math.dist(q, p)
                if d <= radius and (best is None or d < best[0]):
                    best = (d, o.id, i)
        return None if best is None else (best[1], best[2])


def _spots(w: float, h: float, size: float) -> Iterator[Point]:
    """Candidate centres on a grid, nearest the room's centre first."""
    step = max(size / 2, 1.0)
    xs = [size / 2 + k * step for k in range(int((w - size) / step) + 1)]
    ys = [size / 2 + k * step for k in range(int((h - size) / step) + 1)]
    yield from sorted(((x, y) for x in xs for y in ys), key=lambda c: math.dist(c, (w / 2, h / 2)))
