"""Scenario playback: moving obstacles you can watch, stage by stage (paper §IV-C, Table I).

A :class:`ScenarioPlayer` plays a level's potential obstacle configurations one after another
(or one chosen) on a clock: the obstacles move along their waypoints (the motion model of
:class:`cablebot.core.level.Scenario`), each *stage* of :func:`cablebot.core.reconfigure.motion_stages`
is announced when and where it happens ("a crosses b's ray left to right: a -> b^-1 a b"), and the
boundary's words and the cables' words are revised on the spot (:func:`cablebot.core.revision.apply_stages`).
Between stages the boundary and the cables are the planner's shortest paths in the revised
classes in the environment *as it is at that instant* (Eq. (1) of §IV-C-1 at every time), so they
are pushed by the obstacles as the app's drag pushes them.  After a scenario's motion its
deformed boundary is held with its area (and its faces, when the loop pinches); after the last,
the expectation panel: area x probability per configuration, the expected area (§IV-C-3) and the
cable lengths (§IV-C-4).

The player is front-end neutral: the pygame app, the notebook and the GIF writer call
:meth:`ScenarioPlayer.advance` / :meth:`~ScenarioPlayer.step` / :meth:`~ScenarioPlayer.scrub` and draw
:meth:`ScenarioPlayer.frame` (see :mod:`cablebot.sandbox.render.scenarios`).  :class:`DragWhatIf` is
the same bookkeeping for a person's drag: the stages so far and the words they produced.
"""

from __future__ import annotations

import bisect
import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from cablebot.core import (
    CablebotError,
    Configuration,
    Crossing,
    Environment,
    Expectation,
    Level,
    NoPathError,
    Point,
    Scenario,
    Stage,
    VisibilityGraph,
    Word,
    apply_stages,
    boundary_from_cables,
    expectations,
    homotopy_word,
    loop_region,
    motion_stages,
    revise,
    shortest_in_class,
)

__all__ = ["StageEvent", "ScenarioFrame", "ScenarioPlayer", "DragWhatIf", "announce",
           "cable_length_sums", "CableSums", "scenario_events", "expectation_lines", "LiveBoundary",
           "EMPTY"]

EMPTY = "(empty)"
MOVE_SECONDS = 4.0
"""Play time of one scenario's motion (t from 0 to 1)."""
HOLD_SECONDS = 2.5
"""How long a scenario's deformed boundary is held before the next one."""
PANEL_SECONDS = 4.0
"""How long the expectation panel is held at the end."""


def _w(word: Word) -> str:
    return str(word) or EMPTY


def announce(stage: Stage, point_names: Sequence[str] = ()) -> str:
    """One stage in words: which ray was crossed, which way, and what it does to the letters.

    >>> announce(Crossing(0.5, "a", "b", "b^-1"))
    "a crosses b's ray left to right: a -> b^-1 a b"
    >>> announce(Crossing(0.5, "b", "a", "a"))
    "b crosses a's ray right to left: b -> a b a^-1"
    """
    if isinstance(stage, Crossing):
        way = "left to right" if stage.along.endswith("^-1") else "right to left"
        push = revise(stage.mover, stage.mover, stage.along)
        return f"{stage.mover} crosses {stage.ray}'s ray {way}: {stage.mover} -> {push}"
    name = point_names[stage.point] if stage.point < len(point_names) else f"point {stage.point + 1}"
    letter = stage.ray if stage.direction == "right" else f"{stage.ray}^-1"
    return (f"{stage.ray}'s ray sweeps over {name} to the {stage.direction}: "
            f"paths ending there gain {letter}, paths starting there lose it")


@dataclass(frozen=True)
class StageEvent:
    """One announced stage of a scenario: when (scenario time in [0, 1]), where, and the words
    after it.  ``words`` is Table I's row (the boundary paths c_k -> c_k+1); ``cable_words`` the
    cables' words (robot -> anchor), empty without cables."""

    number: int
    time: float
    stage: Stage
    where: Point
    text: str
    words: tuple[Word, ...]
    cable_words: tuple[Word, ...]

    @property
    def short(self) -> str:
        """The announcement without its letter map ("a crosses b's ray left to right")."""
        return self.text.split(":", 1)[0]

    @property
    def row(self) -> str:
        return " | ".join(_w(w) for w in self.words)


def _where(env: Environment, scenario: Scenario, stage: Stage, points: Sequence[Point]) -> Point:
    """The mover's representative point at the crossing, or the swept fixed point."""
    if isinstance(stage, Crossing):
        moved = scenario.environment_at(env, stage.time).obstacle(stage.mover).rep
        return (float(moved[0]), float(moved[1]))
    return points[stage.point]


def scenario_events(env: Environment, anchors: Sequence[Point], words: Sequence[Word],
                    scenario: Scenario, robot: Point | None = None,
                    cable_words: Sequence[Word] = ()) -> list[StageEvent]:
    """The stages of ``scenario`` (§IV-C-2) with the boundary's and the cables' words after each.

    Path ``k`` of the boundary runs from anchor ``k`` to ``k + 1``; cable ``i`` from the robot
    (fixed point ``n``) to anchor ``i``, so a ray sweeping over the robot revises the cables too.
    """
    n = len(anchors)
    points = [*anchors, *([robot] if robot is not None else [])]
    names = [f"c{i + 1}" for i in range(n)] + ["the robot"] * (robot is not None)
    stages = motion_stages(env, scenario, points)
    per_path = [apply_stages(words[k], stages, start=k, end=(k + 1) % n) for k in range(n)]
    per_cable = [apply_stages(w, stages, start=n, end=i) for i, w in enumerate(cable_words)]
    return [StageEvent(k + 1, s.time, s, _where(env, scenario, s, points), announce(s, names),
                       tuple(p[k] for p in per_path), tuple(c[k] for c in per_cable))
            for k, s in enumerate(stages)]


@dataclass(frozen=True)
class CableSums:
    """Two different "max cable length" figures (§IV-C-4), named so neither passes for the other.

    ``largest_configuration_sum`` is the paper's "max cable length sum" of Figs. 10 and 11: each
    configuration's four maximum lengths summed, then the largest of those sums
    (``largest_configuration`` names it).  ``sum_of_cable_maxima`` sums each cable's maximum over
    all configurations: the cable stock that is long enough whichever configuration comes.
    """

    per_configuration: tuple[tuple[str, float], ...]
    largest_configuration: str
    largest_configuration_sum: float
    sum_of_cable_maxima: float


def cable_length_sums(e: Expectation) -> CableSums:
    """The per-configuration sums of maximum cable lengths and the two totals (§IV-C-4)."""
    configs = [c for c in (e.current, *e.scenarios) if c.cable_lengths]
    if not configs:
        raise CablebotError("no cable lengths were computed for this boundary")
    sums = tuple((c.name, sum(c.cable_lengths)) for c in configs)
    name, top = max(sums, key=lambda nv: nv[1])
    return CableSums(sums, name, top, sum(e.max_cable_lengths))


@dataclass(frozen=True)
class ScenarioFrame:
    """What the playback shows at one instant (plain data for any front end).

    ``phase`` is ``"move"`` (obstacles moving, ``s`` the scenario time), ``"result"`` (the
    deformed boundary held) or ``"expectation"`` (the closing panel).  ``ring`` is the boundary
    now, ``cables`` the cables (robot first), ``events`` the stages announced so far.
    """

    phase: str
    index: int | None
    scenario: Scenario | None
    s: float
    environment: Environment
    start: Environment
    events: tuple[StageEvent, ...]
    words: tuple[Word, ...]
    cable_words: tuple[Word, ...]
    ring: tuple[Point, ...]
    cables: tuple[tuple[Point, ...], ...]
    configuration: Configuration | None
    lines: tuple[str, ...]
    physical: tuple[tuple[Point, ...], ...] = ()
    """The physics scene's chains (robot first), when the physics is on."""
    penetration: float | None = None
    """The deepest a chain link has gone into an obstacle so far (physics only)."""

    @property
    def headline(self) -> str:
        """The latest announcement, or what is on screen."""
        return self.lines[0] if self.lines else ""

    @property
    def boundary(self) -> LiveBoundary | None:
        """The boundary now, as the renderer's workspace layer takes it."""
        if self.configuration is not None:
            return LiveBoundary.of(self.configuration.boundary.ring, self.configuration.words)
        return LiveBoundary.of(self.ring, self.words) if self.ring else None


@dataclass(frozen=True)
class LiveBoundary:
    """A boundary loop between stages: its ring, words, area (of its faces) and length."""

    ring: tuple[Point, ...]
    words: tuple[Word, ...]
    area: float
    length: float

    @classmethod
    def of(cls, ring: Sequence[Point], words: Sequence[Word]) -> LiveBoundary:

        n = len(ring)
        length = sum(math.dist(ring[i], ring[(i + 1) % n]) for i in range(n))
        return cls(tuple(ring), tuple(words), float(loop_region(ring).area), length)


@dataclass(frozen=True)
class _Segment:
    phase: str
    index: int | None
    t0: float
    t1: float


class ScenarioPlayer:
    """Plays scenarios of one boundary on a clock; see the module docstring.

    ``words`` are the boundary's words (path k from anchor k to k+1); ``robot`` and ``cables``
    (robot -> anchor polylines) are optional.  ``which`` picks scenarios by name or 0-based
    index (default: all in turn).
    """

    def __init__(self, env: Environment, anchors: Sequence[Point], words: Sequence[Word],
                 scenarios: Sequence[Scenario], *, robot: Point | None = None,
                 cables: Sequence[Sequence[Point]] = (), which: Sequence[str | int] | None = None,
                 move_seconds: float = MOVE_SECONDS, hold_seconds: float = HOLD_SECONDS,
                 panel_seconds: float = PANEL_SECONDS, physics: Level | None = None) -> None:
        if not scenarios:
            raise CablebotError("this level has no scenarios (potential configurations) to play")
        if len(words) != len(anchors):
            raise CablebotError(f"{len(words)} boundary words for {len(anchors)} anchors")

        self.env, self.anchors, self.words = env, tuple(anchors), tuple(words)
        self.robot = robot
        self.cable_words = tuple(homotopy_word(c, env) for c in cables) if robot is not None else ()
        self.all_scenarios = tuple(scenarios)
        self.chosen = self._choose(which)
        self.expectation = expectations(env, self.anchors, [list(self.words)], self.all_scenarios)[0]
        self.events = {k: scenario_events(env, self.anchors, self.words, scenarios[k], robot,
                                          self.cable_words) for k in self.chosen}
        self.segments = self._timeline(move_seconds, hold_seconds, panel_seconds)
        self.t, self.speed, self.paused = 0.0, 1.0, False
        self._graphs: dict[Environment, VisibilityGraph] = {}
        self._cache: dict[tuple[int | None, float], ScenarioFrame] = {}
        self.physics: Any = None
        if physics is not None:
            from cablebot.sandbox.physics.scenarios import PhysicsTrack

            self.physics = PhysicsTrack(physics, move_seconds)

    @classmethod
    def from_level(cls, level: Level, which: Sequence[str | int] | None = None,
                   words: Sequence[Word] | None = None, **kw: Any) -> ScenarioPlayer:
        """The level's cables' boundary (§IV-A), or ``words``, under its scenarios."""
        if words is None:
            if level.robot is None or not level.cables:
                raise CablebotError(f"level {level.name!r} has no cables: give the boundary's words")

            words = boundary_from_cables(level.environment, level.anchors, level.robot,
                                         level.cables).words
        return cls(level.environment, level.anchors, words, level.scenarios, robot=level.robot,
                   cables=level.cables if level.robot is not None else (), which=which, **kw)

    def _choose(self, which: Sequence[str | int] | None) -> tuple[int, ...]:
        if which is None:
            return tuple(range(len(self.all_scenarios)))
        names = [s.name for s in self.all_scenarios]
        out = []
        for w in which:
            if isinstance(w, int) and 0 <= w < len(names):
                out.append(w)
            elif w in names:
                out.append(names.index(str(w)))
            else:
                raise CablebotError(f"no scenario {w!r}; the level has {', '.join(names)}")
        return tuple(out)

    def _timeline(self, move: float, hold: float, panel: float) -> tuple[_Segment, ...]:
        if not (move > 0 and hold >= 0 and panel >= 0):
            raise CablebotError("scenario playback times must be positive")
        out, t = [], 0.0
        for k in self.chosen:
            out += [_Segment("move", k, t, t + move), _Segment("result", k, t + move, t + move + hold)]
            t += move + hold
        out.append(_Segment("expectation", None, t, t + panel))
        return tuple(out)

    # -- the clock ------------------------------------------------------------------------
    @property
    def duration(self) -> float:
        return self.segments[-1].t1

    @property
    def finished(self) -> bool:
        return self.t >= self.duration - 1e-9

    def advance(self, dt: float) -> None:
        """Move the clock by one frame of ``dt`` seconds (nothing while paused)."""
        if not self.paused:
            self.scrub(self.t + dt * self.speed)

    def scrub(self, t: float) -> None:
        """Jump to time ``t`` (clamped to the playback)."""
        self.t = min(max(float(t), 0.0), self.duration)

    def toggle(self) -> None:
        self.paused = not self.paused

    def stops(self) -> list[float]:
        """Clock times worth stopping at: each stage, each held result, the panel."""
        out = []
        for seg in self.segments:
            if seg.phase == "move":
                assert seg.index is not None
                out += [seg.t0 + e.time * (seg.t1 - seg.t0) for e in self.events[seg.index]]
            else:
                out.append(seg.t0)
        return sorted(out)

    def step(self, direction: int = 1) -> float:
        """Pause and jump to the next (``direction=-1``: previous) stage or result; the new time."""
        self.paused = True
        stops = self.stops()
        if direction >= 0:
            i = bisect.bisect_right(stops, self.t + 1e-9)
            self.t = stops[i] if i < len(stops) else self.duration
        else:
            i = bisect.bisect_left(stops, self.t - 1e-9)
            self.t = stops[i - 1] if i > 0 else 0.0
        return self.t

    def segment(self, t: float | None = None) -> _Segment:
        t = self.t if t is None else t
        for seg in self.segments:
            if t < seg.t1:
                return seg
        return self.segments[-1]

    # -- what is on screen ----------------------------------------------------------------
    def frame(self) -> ScenarioFrame:
        """The state at the current time (cached per instant: scrubbing back is cheap)."""
        seg = self.segment()
        s = 1.0 if seg.phase != "move" else (self.t - seg.t0) / (seg.t1 - seg.t0)
        key = (seg.index, round(s, 4)) if seg.phase != "expectation" else (None, -1.0)
        if key not in self._cache:
            if len(self._cache) > 2000:
                self._cache.clear()
            self._cache[key] = self._panel() if seg.phase == "expectation" else self._state(seg, s)
        f = self._cache[key]
        if self.physics is not None and f.scenario is not None:
            chains, depth = self.physics.cables_at(f.scenario, s)
            f = dataclasses.replace(f, physical=chains, penetration=depth,
                                    lines=(*f.lines, _physics_line(f, chains, depth)))
        return f

    def frame_at(self, t: float) -> ScenarioFrame:
        """The frame at clock time ``t`` (the clock moves there)."""
        self.scrub(t)
        return self.frame()

    def configuration(self, k: int) -> Configuration:
        return self.expectation.scenarios[k]

    def _graph(self, env: Environment) -> VisibilityGraph:
        if env not in self._graphs:
            if len(self._graphs) > 64:
                self._graphs.clear()
            pts = [*self.anchors, *([self.robot] if self.robot is not None else [])]
            self._graphs[env] = VisibilityGraph(env, pts)
        return self._graphs[env]

    def _state(self, seg: _Segment, s: float) -> ScenarioFrame:
        assert seg.index is not None
        sc = self.all_scenarios[seg.index]
        env = sc.environment_at(self.env, self._clear_of_stages(seg.index, s))
        done = tuple(e for e in self.events[seg.index] if e.time <= s + 1e-12)
        words = done[-1].words if done else self.words
        cwords = done[-1].cable_words if done else self.cable_words
        ring, cables = self._paths(env, words, cwords)
        conf = self.configuration(seg.index) if seg.phase == "result" else None
        if conf is not None:
            ring = conf.boundary.ring
        return ScenarioFrame(seg.phase, seg.index, sc, s, env, self.env, done, tuple(words),
                             tuple(cwords), tuple(ring), cables, conf,
                             self._lines(sc, s, done, words, conf))

    def _clear_of_stages(self, k: int, s: float) -> float:
        """``s``, or a moment after it when a stage happens at ``s``: at the stage itself two
        rays coincide and the words are read just after it, so the geometry is drawn there."""
        times = [e.time for e in self.events[k]]
        if not any(abs(t - s) < 1e-9 for t in times) or s >= 1.0:
            return s
        later = [t for t in times if t > s + 1e-9] + [1.0]
        return s + min(1e-4, (min(later) - s) / 2)

    def _paths(self, env: Environment, words: Sequence[Word], cwords: Sequence[Word]
               ) -> tuple[tuple[Point, ...], tuple[tuple[Point, ...], ...]]:
        """The boundary ring and the cables: shortest paths in the revised classes in ``env``."""
        g = self._graph(env)
        n = len(self.anchors)
        try:
            paths = [shortest_in_class(g, self.anchors[k], self.anchors[(k + 1) % n], words[k])
                     for k in range(n)]
            cables = tuple(tuple(shortest_in_class(g, self.robot, a, w).points)
                           for a, w in zip(self.anchors, cwords, strict=True)) if self.robot else ()
        except NoPathError:  # an obstacle over an anchor mid-motion: show the words only
            return (), ()
        ring: list[Point] = []
        for p in paths:
            ring.extend(p.points[:-1])
        return tuple(ring), cables

    def _lines(self, sc: Scenario, s: float, done: Sequence[StageEvent],
               words: Sequence[Word], conf: Configuration | None) -> tuple[str, ...]:
        """The panel: what is happening now, each stage so far (at which scenario time s, from
        0 to 1), the words now."""
        head = f"{sc.name} (p = {sc.probability:g}), s = {s:.3f}"
        if conf is not None:
            first = f"{head}: deformed boundary, area {conf.area:.2f}{_faces(conf.boundary.ring)}"
        elif done:
            first = f"{head} stage {done[-1].number}: {done[-1].text}"
        else:
            first = f"{head}: the obstacles start to move"
        rows = [f"{e.number}. at s = {e.time:.3f}: {e.text}" for e in done]
        return (first, *rows, "words: " + " | ".join(_w(w) for w in words))

    def _panel(self) -> ScenarioFrame:
        e = self.expectation
        return ScenarioFrame("expectation", None, None, 1.0, self.env, self.env, (), self.words,
                             self.cable_words, tuple(e.current.boundary.ring), (), None,
                             tuple(expectation_lines(e)))

    def state_dict(self) -> dict[str, Any]:
        """What a test or a notebook reads: time, phase, stages so far and the words now."""
        f = self.frame()
        return {"t": self.t, "duration": self.duration, "phase": f.phase,
                "scenario": f.scenario.name if f.scenario else None, "s": f.s,
                "paused": self.paused, "stages": [e.text for e in f.events],
                "words": [str(w) for w in f.words], "cable_words": [str(w) for w in f.cable_words],
                "lines": list(f.lines)}


def _physics_line(f: ScenarioFrame, chains: Sequence[Sequence[Point]], depth: float) -> str:
    """Do the physical chains carry the revised words?  (An independent check, §IV-C-2.)"""

    read = [homotopy_word(c, f.environment) for c in chains]
    off = [f"b{i + 1} reads {_w(r)}, revision {_w(w)}"
           for i, (r, w) in enumerate(zip(read, f.cable_words, strict=True)) if r != w]
    if off:
        return "physics: " + "; ".join(off) + " (a chain lagging at a stage?)"
    return f"physics: every chain carries its revised word (deepest link {depth:.2f} in an obstacle)"


def _faces(ring: Sequence[Point]) -> str:
    """`` (2 faces: 100.00 + 50.00)`` when the loop pinches into several faces, else ``""``."""

    region = loop_region(ring)
    parts = list(getattr(region, "geoms", [region]))
    if len(parts) <= 1:
        return ""
    return f" ({len(parts)} faces: " + " + ".join(f"{p.area:.2f}" for p in parts) + ")"


def expectation_lines(e: Expectation) -> list[str]:
    """The closing panel: area x probability per configuration, the expectation, cable lengths."""
    out = [f"expected area {e.expected_area:.2f} (current {e.current.area:.2f})"]
    for c in e.scenarios:
        p = c.probability or 0.0
        out.append(f"{c.name}: area {c.area:.2f} x p {p:g} = {c.area * p:.2f}{_faces(c.boundary.ring)}")
    if e.max_cable_lengths:
        sums = cable_length_sums(e)
        per = "  ".join(f"{n} {v:.2f}" for n, v in sums.per_configuration)
        out += [f"cable length sums: {per}",
                f"largest configuration sum (the paper's figure): {sums.largest_configuration_sum:.2f}"
                f" ({sums.largest_configuration})",
                "each cable's max over configurations: "
                + " ".join(f"{x:.2f}" for x in e.max_cable_lengths)
                + f" (sum {sums.sum_of_cable_maxima:.2f})"]
    return out


PANEL_STAGES = 3
"""Stages the drag's what-if panel lists, the latest ones."""


class DragWhatIf:
    """What a drag has done so far (§IV-C-2 for a person's motion): stages and revised words.

    The dragged obstacle's path (its representative point after each move) is a motion like a
    scenario's waypoints; its stages, read exactly, revise the cables' words (robot -> anchor)
    and the boundary words as the obstacle goes.
    """

    def __init__(self, env: Environment, oid: str, anchors: Sequence[Point],
                 robot: Point | None, cable_words: Sequence[Word],
                 boundary_words: Sequence[Word] = ()) -> None:
        self.env, self.oid = env, oid
        self.anchors, self.robot = tuple(anchors), robot
        self.cable_words, self.boundary_words = tuple(cable_words), tuple(boundary_words)
        self.origin = env.obstacle(oid).rep
        self.track: list[Point] = []
        self.events: list[StageEvent] = []

    def moved_to(self, rep: Sequence[float]) -> None:
        """The obstacle's representative point is now at ``rep``: read the new leg's stages.

        Leg by leg, as :func:`~cablebot.core.reconfigure.motion_stages` reads a scenario's
        waypoints, so a long drag costs the same per move as a short one.
        """
        off = (float(rep[0]) - self.origin[0], float(rep[1]) - self.origin[1])
        prev = self.track[-1] if self.track else (0.0, 0.0)
        if math.dist(prev, off) < 1e-12:
            return
        self.track.append(off)
        env = self.env.moved({self.oid: prev})
        leg = Scenario("drag", 1.0, {self.oid: ((off[0] - prev[0], off[1] - prev[1]),)})
        last = self.events[-1] if self.events else None
        words = last.words if last else (self.boundary_words or tuple(Word() for _ in self.anchors))
        cables = last.cable_words if last else self.cable_words
        new = scenario_events(env, self.anchors, words, leg, self.robot, cables)
        n = len(self.events)
        self.events += [dataclasses.replace(e, number=n + k + 1) for k, e in enumerate(new)]

    @property
    def words(self) -> tuple[Word, ...]:
        """The cables' words now, by the revision of the stages so far."""
        return self.events[-1].cable_words if self.events else self.cable_words

    def lines(self) -> list[str]:
        """The what-if panel: the latest :data:`PANEL_STAGES` stages and the cable words each
        produced (a small box: it lies over the picture while the person drags)."""
        head = f"dragging {self.oid}: {len(self.events)} stage(s)"
        out = [head]
        if len(self.events) > PANEL_STAGES:
            out.append(f"    stages 1-{len(self.events) - PANEL_STAGES} not shown (the latest count)")
        for e in self.events[-PANEL_STAGES:]:
            out.append(f"{e.number}. {e.text}")
            if e.cable_words:
                out.append(f"    cables b1..b{len(e.cable_words)}: " + " | ".join(_w(w) for w in e.cable_words))
            elif self.boundary_words:
                out.append("    words " + e.row)
        if not self.events:
            out.append("no ray crossed yet: the words stay " +
                       " | ".join(_w(w) for w in (self.cable_words or self.boundary_words)))
        return out
