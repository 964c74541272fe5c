"""The editable scene behind the app and the notebook: obstacles, anchors, tasks, L, cables.

Edits (drag an obstacle, add/slide/remove an anchor, add/remove a task, change L) bump a
version; the valid workspaces (§III-H) and the taut cables are recomputed from a snapshot,
either at once or on a worker thread so the app keeps its frame rate (the result is then
"pending" until it arrives).

Cables follow their obstacles physically: when an obstacle moves, its representative point
zeta pushes every cable it meets (the point-push of docs/design.md §4.6, done on the polyline: where a
cable crosses zeta's straight motion it detours round zeta's new position), the word is read
with the moved rays, and the recompute pulls the cable taut in that class (§II-D).  So dragging
an obstacle across another's ray changes the cable words exactly as the free-group revision of
§IV-C says, without the app knowing the rules.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from shapely.geometry import Point as ShapelyPoint

from cablebot.core import (
    CablebotError,
    Environment,
    Level,
    Point,
    VisibilityGraph,
    Word,
    homotopy_word,
    shortest_path,
)
from cablebot.sandbox.progress import count

from .lesson import LessonPlay
from .recompute import (
    STREAMING,
    Recomputer,
    Result,
    Snapshot,
    StreamingRecomputer,
    cable_workspace,
    own_stage,
    recompute,
    streamed_result,
)
from .rig import RigEditing
from .scenarios import DragWhatIf, ScenarioPlayer
from .sketch import Sketchpad

__all__ = ["Model", "Snapshot", "Result", "recompute", "push_polyline"]

STEP = 2.0
"""Largest obstacle motion (world units) checked and pushed at once: fast drags are split."""


def push_polyline(points: Sequence[Point], p: Point, q: Point, eps: float = 1e-3) -> list[Point]:
    """Push a polyline ahead of a puncture moving straight from ``p`` to ``q``.

    Wherever a segment crosses the motion it detours round ``q``: a thin quadrilateral
    (the crossing, then a short cap just past ``q`` across the motion) whose only content is
    that part of the motion, so the result is the pushed path (same class in the plane minus
    the moved point) and other punctures are unaffected.  The cap is flat so that a next motion
    in the same direction crosses it once, not through a corner.
    """
    mx, my = q[0] - p[0], q[1] - p[1]
    m = math.hypot(mx, my)
    if m == 0:
        return list(points)
    ux, uy = mx / m, my / m
    caps = ((q[0] + eps * (ux - uy), q[1] + eps * (uy + ux)),
            (q[0] + eps * (ux + uy), q[1] + eps * (uy - ux)))
    out = [points[0]]
    for a, b in zip(points, points[1:]):
        x = _crossing(a, b, p, q)
        if x is not None:
            vx, vy = b[0] - a[0], b[1] - a[1]
            n = math.hypot(vx, vy)
            e = min(eps, 0.25 * n) / n
            before, after = (x[0] - e * vx, x[1] - e * vy), (x[0] + e * vx, x[1] + e * vy)
            first, second = sorted(caps, key=lambda c: math.dist(c, before))
            out += [before, first, second, after]
        out.append(b)
    return out


def _crossing(a: Point, b: Point, c: Point, d: Point) -> Point | None:
    """The point where segments ``ab`` and ``cd`` cross (touching counts), else None."""
    rx, ry, sx, sy = b[0] - a[0], b[1] - a[1], d[0] - c[0], d[1] - c[1]
    den = rx * sy - ry * sx
    if den == 0:
        return None
    t = ((c[0] - a[0]) * sy - (c[1] - a[1]) * sx) / den
    u = ((c[0] - a[0]) * ry - (c[1] - a[1]) * rx) / den
    if 0 <= t <= 1 and 0 <= u <= 1:
        return (a[0] + t * rx, a[1] + t * ry)
    return None


@dataclass
class Model(RigEditing):
    """The editable state of one level; see the module docstring (scene edits, undo and redo:
    :mod:`cablebot.sandbox.model.editing`; anchors and tasks: :mod:`cablebot.sandbox.model.rig`)."""

    level: Level
    mode: str = "sync"
    env: Environment = field(init=False)
    anchors: list[Point] = field(init=False)
    tasks: list[Point] = field(init=False)
    robot: Point | None = field(init=False)
    cables: list[list[Point]] = field(init=False)
    limit: float = field(init=False)
    limit_given: bool = field(init=False)
    """False while L is the start the model chose for a level without one (the status says so)."""
    workspaces: list[Any] = field(init=False, default_factory=list)
    selected: int = 0
    version: int = 0
    edits: int = 0
    computed: int = -1
    seconds: float | None = None
    error: str | None = None
    own: int | None = None
    updates: int = 0
    progress: str | None = None
    """While the workspace list streams in: how far the search is (for the status line)."""
    shown: int = -1
    """Version of the scene the shown workspaces belong to (complete or still streaming)."""
    listed: bool = False
    """The shown list streamed in and is complete (the status line says so)."""
    scenario: Any = None  # a scenario_play.ScenarioPlayer while scenarios are played (§IV-C)
    drag_whatif: Any = None  # a scenario_play.DragWhatIf while an obstacle is dragged

    def __post_init__(self) -> None:
        lv = self.level
        self.env, self.anchors, self.tasks = lv.environment, list(lv.anchors), list(lv.tasks)
        self.robot = lv.robot
        # the interactive start for a level without a limit (docs/design.md §7.2), said in the status
        self.limit = float(lv.limit) if lv.limit else 5.0 * (lv.environment.width + lv.environment.height)
        self.limit_given = lv.limit is not None
        self._runner = Recomputer("sync")
        self._motions: list[tuple[int, Point, Point]] = []
        self._structural = 0
        self._first = True
        self._following = True  # the highlight is (or waits to be) the cables' own workspace
        self._words_key: tuple[int, int] | None = None
        self._words: list[Word] = []
        self.cables = [list(c) for c in lv.cables] if lv.cables else self._straight_cables()
        if self.mode in STREAMING:
            self._start_streaming()
        else:
            self._schedule()  # the first result at once, so the scene starts complete
            self._runner = Recomputer(self.mode)
        self.sketch = Sketchpad(lambda: self.env)  # sketch mode (§II-C): see sandbox/model/sketch.py
        self.lesson = LessonPlay(self, lv.lesson) if lv.lesson is not None else None

    def _start_streaming(self) -> None:
        """First frame at once: the cables' own workspace now, every workspace from the worker."""
        self.version += 1
        self.edits += 1
        snap = self.snapshot()
        try:
            _, chunk = own_stage(snap)
            own = list(chunk.new)
            self._apply(Result(snap.version, own, chunk.cables or (), cable_workspace(own, snap.words),
                               chunk.seconds, complete=False, progress=chunk.progress))
        except CablebotError as exc:
            self._apply(Result(snap.version, [], (), None, 0.0, str(exc)))
        self._runner = StreamingRecomputer(streamed_result, STREAMING[self.mode])  # type: ignore[assignment]
        self._runner.submit(snap)

    # -- state ---------------------------------------------------------------------
    @property
    def pending(self) -> bool:
        return self.computed != self.version

    def words(self) -> list[Word]:
        """The cables' h-signatures (§II-C), cached until the scene or the cables change."""
        key = (self.version, self.updates)
        if self._words_key != key:
            self._words = [homotopy_word(c, self.env) for c in self.cables]
            self._words_key = key
        return list(self._words)

    def snapshot(self) -> Snapshot:
        return Snapshot(self.version, self.env, tuple(self.anchors), self.limit, self.robot,
                        tuple(self.words()))

    def to_level(self) -> Level:
        """The current scene as a :class:`cablebot.core.level.Level` (taut cables: call :meth:`settle`)."""
        cables = tuple(tuple(c) for c in self.cables) if self.robot is not None else ()
        return dataclasses.replace(self.level, environment=self.env, anchors=tuple(self.anchors), robot=self.robot,
                                   tasks=tuple(self.tasks), cables=cables, limit=self.limit)

    def _straight_cables(self) -> list[list[Point]]:
        if self.robot is None or not self.anchors:
            return []
        g = VisibilityGraph(self.env, self.anchors)
        return [list(shortest_path(g, self.robot, a).points) for a in self.anchors]

    # -- recomputation ---------------------------------------------------------------
    def _schedule(self, structural: bool = False) -> None:
        self.version += 1
        self.edits += 1
        if structural:
            self._structural = self.version
        self._runner.submit(self.snapshot())
        self.poll()

    def poll(self) -> bool:
        """Take a finished recompute, if any; True when something new arrived."""
        res = self._runner.poll()
        if res is None:
            return False
        self._apply(res)
        return True

    def settle(self, partial: bool = False, timeout: float | None = None) -> None:
        """Wait until the workspaces and cables match the current scene.

        With ``partial`` wait only for the first result of the current scene (the cables' own
        workspace, while the full list may still be streaming in); with ``timeout`` at most
        that many seconds (``pending`` then says whether the list is complete).
        """
        end = None if timeout is None else time.monotonic() + timeout
        while self.pending and not (partial and self.shown == self.version):
            if end is not None and time.monotonic() > end:
                return
            if not self._runner.busy:
                self._runner.submit(self.snapshot())
            if not self.poll():
                time.sleep(0.001)

    def _apply(self, res: Result) -> None:
        old = tuple(self.workspaces[self.selected].words) if self.workspaces else None
        self.workspaces, self.seconds, self.error = res.workspaces, res.seconds, res.error
        self.updates += 1
        self.shown = res.version
        self.progress = None if res.complete else res.progress
        self.listed = res.complete and res.progress is not None and res.error is None
        if res.complete:
            self.computed = max(self.computed, res.version)
        if res.cables and res.version >= self._structural and len(res.cables) == len(self.anchors):
            cables = [list(c) for c in res.cables]
            for v, p, q in self._motions:
                if v > res.version:
                    cables = [push_polyline(c, p, q) for c in cables]
            self.cables = cables
        self._motions = [m for m in self._motions if m[0] > res.version]
        self.own = res.cable_workspace
        self._reselect(old, res.cable_workspace)

    def _reselect(self, old: tuple[Word, ...] | None, own: int | None) -> None:
        """Keep the highlighted workspace; follow the cables' own whenever it is listed again
        (or was the one highlighted: a drag across a ray changes its words, not the cables')."""
        words = [tuple(b.words) for b in self.workspaces]
        if own is not None and (self._first or self._following):
            self.selected = own
        elif old in words:
            self.selected = words.index(old)
        self._first = self._first and own is None
        self.selected = min(self.selected, max(0, len(self.workspaces) - 1))
        self._following = own is None or self.selected == own

    def status_parts(self) -> list[str]:
        """The scene's part of a status line (the app's and the notebook's): L, the workspaces,
        the recompute, and why the cables' own workspace is missing when it is."""
        chosen = "" if self.limit_given else " (the level sets none: 5 (W + H); [ ] change it)"
        parts = [f"L {self.limit:g}{chosen}", count(len(self.workspaces), "workspace")]
        if self.seconds is not None:
            parts.append(f"recomputed in {1000 * self.seconds:.0f} ms")
        if self.pending:
            parts.append(self.progress or "pending...")
        elif self.listed:
            parts.append("list complete")
        if self.error:
            parts.append(self.error)
        elif self.cables and self.own is None and not self.pending:
            parts.append("the cables' own workspace is not listed (longer than L or invalid)")
        return parts

    def cycle(self, step: int = 1) -> None:
        if self.workspaces:
            self.selected = (self.selected + step) % len(self.workspaces)
            self._following = self.own is None or self.selected == self.own

    def place_robot(self, robot: Point, cables: Sequence[Sequence[Point]]) -> None:
        """Put the robot and its cables (robot -> anchor i) where a tour left them (§V-B)."""
        if len(cables) != len(self.anchors):
            raise CablebotError(f"{len(cables)} cables for {len(self.anchors)} anchors")
        self.robot = (float(robot[0]), float(robot[1]))
        self.cables = [[(float(x), float(y)) for x, y in c] for c in cables]
        self._schedule(structural=True)

    def close(self) -> None:
        self._runner.close()

    # -- moving obstacles (§IV-C): scenario playback and drag what-if -------------------
    def play_scenarios(self, which: Sequence[str | int] | None = None, *, physics: bool = False,
                       **kw: Any) -> Any:
        """Play the level's scenarios (all, or ``which`` by name or index) on the selected
        workspace, with the cables (also pushed by the physics scene with ``physics``); returns
        the :class:`~cablebot.sandbox.model.scenarios.ScenarioPlayer`."""
        self.settle()
        n = len(self.anchors)
        if not self.workspaces and (self.robot is None or len(self.cables) != n):
            raise CablebotError("no workspace to play the scenarios on (no valid one with this L, "
                                "no cables)")
        words = (list(self.workspaces[self.selected].words) if self.workspaces else
                 [self.words()[i].inverse() * self.words()[(i + 1) % n] for i in range(n)])
        self.scenario = ScenarioPlayer(self.env, self.anchors, words, self.level.scenarios,
                                       robot=self.robot, cables=self.cables, which=which,
                                       physics=self.to_level() if physics else None, **kw)
        return self.scenario

    def stop_scenarios(self) -> None:
        self.scenario = None

    def start_drag_whatif(self, oid: str) -> Any:
        """Start listing the stages of a drag of ``oid`` and the words they produce."""
        ws = list(self.workspaces[self.selected].words) if self.workspaces else []
        self.drag_whatif = DragWhatIf(self.env, oid, self.anchors, self.robot,
                                 self.words() if self.robot is not None else [], ws)
        return self.drag_whatif

    def end_drag_whatif(self) -> None:
        self.drag_whatif = None

    # -- edits -----------------------------------------------------------------------
    def obstacle_at(self, p: Sequence[float]) -> str | None:
        pt = ShapelyPoint(float(p[0]), float(p[1]))
        for o in reversed(self.env.obstacles):
            if o.polygon.buffer(1.0).contains(pt):
                return o.id
        return None

    def move_obstacle(self, oid: str, dx: float, dy: float) -> bool:
        """Translate obstacle ``oid`` as far as it can go towards ``(dx, dy)``; True if it moved."""
        self.checkpoint()
        steps = max(1, math.ceil(math.hypot(dx, dy) / STEP))
        moved = False
        done, x0 = 0.0, self.env.obstacle(oid).rep[0]
        for k in range(1, steps + 1):
            f = self._clear_fraction(oid, x0, dx, k, steps)
            if not self._step(oid, dx * (f - done), dy * (f - done)):
                break
            moved, done = True, f
        if moved:
            self._schedule()
            if self.drag_whatif is not None and self.drag_whatif.oid == oid:
                self.drag_whatif.moved_to(self.env.obstacle(oid).rep)
        return moved

    def _clear_fraction(self, oid: str, x0: float, dx: float, k: int, steps: int) -> float:
        """``k / steps``, or half a step less when zeta would stop on another ray's line there
        (two rays may not share an x, docs/design.md §3): the motion passes that line instead of being
        refused at it.  The last step keeps its end (the drag's target)."""
        f = k / steps
        if k < steps and any(u.id != oid and abs(u.rep[0] - (x0 + dx * f)) < 1e-9
                             for u in self.env.obstacles):
            return f - 0.5 / steps
        return f

    def _step(self, oid: str, dx: float, dy: float) -> bool:
        env = self.env.moved({oid: (dx, dy)})
        if not self._fits(env, oid):
            return False
        p, q = self.env.obstacle(oid).rep, env.obstacle(oid).rep
        self.env = env
        self.cables = [push_polyline(c, p, q) for c in self.cables]
        self._motions.append((self.version + 1, p, q))
        return True

    def _fits(self, env: Environment, oid: str) -> bool:
        o = env.obstacle(oid)
        poly = o.polygon
        x0, y0, x1, y1 = poly.bounds
        if x0 < 0 or y0 < 0 or x1 > env.width or y1 > env.height:
            return False
        if any(u.id != oid and abs(u.rep[0] - o.rep[0]) < 1e-9 for u in env.obstacles):
            return False
        for u in env.obstacles:  # boxes apart first: shapely only for the neighbours
            b = u.polygon.bounds
            if (u.id != oid and b[0] < x1 and x0 < b[2] and b[1] < y1 and y0 < b[3]
                    and poly.intersection(u.polygon).area > 1e-9):
                return False
        pts = [*self.anchors, *self.tasks, *([self.robot] if self.robot else [])]
        return not any(x0 <= p[0] <= x1 and y0 <= p[1] <= y1 and poly.contains(ShapelyPoint(*p))
                       for p in pts)

    def set_limit(self, limit: float) -> None:
        if not limit > 0:
            raise CablebotError(f"the length limit L must be positive, got {limit:g}")
        self.checkpoint()
        self.limit = float(limit)
        self.limit_given = True
        self._schedule()
