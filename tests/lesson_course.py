"""The lesson course as a student would play it: scripted inputs per step, and a core-only student.

:data:`COURSE` is the course order. :data:`SOLUTIONS` gives, for every lesson, the inputs that
meet each step, in front-end-neutral terms (each front end's test translates them into its own
keys, buttons and mouse events); :data:`MISSES` gives near misses that must not meet a step.

Inputs: ``("action", name)`` (a :data:`cablebot.core.lesson.ACTIONS` name), ``("sketch", points)``
(drag a path in sketch mode, world units), ``("drag", obstacle, waypoints)`` (drag an obstacle
by its point), ``("type", text)`` (the prediction being typed after ``("action", "predict")``),
``("click", point)`` (a click in free space: a task).

:class:`CoreStudent` plays the inputs on the level with core functions only (the oracle the front
ends are checked against): words by :func:`cablebot.core.homotopy.segment_codes` and free
reduction (§II-C), workspaces by :func:`cablebot.core.workspace.level_workspaces` (§III), cable
words after a motion by the point-push :func:`cablebot.core.revision.revise` (§IV-C), the tour by
:func:`cablebot.core.tour.plan_tour` (§VI).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from cablebot.core.freegroup import Word
from cablebot.core.homotopy import homotopy_word, segment_codes
from cablebot.core.lesson import Progress, lesson_progress
from cablebot.core.level import Level
from cablebot.core.revision import revise
from cablebot.core.tour import plan_tour
from cablebot.core.workspace import boundary_from_cables, level_workspaces

COURSE = ("lesson-1-words", "lesson-2-cancellation", "lesson-3-homology", "lesson-4-loops",
          "lesson-5-workspaces", "lesson-6-moving", "lesson-7-tour")

A_LEFT = [(100, 160), (30, 160)]
A_RIGHT = [(30, 160), (100, 160)]
A_THEN_B_INVERSE = [(100, 160), (30, 160), (30, 80), (100, 80), (100, 160), (170, 160)]
B_THEN_A = [(170, 170), (30, 170)]
THERE_AND_BACK = [(100, 160), (30, 160), (100, 165)]
ZIGZAG = [(100, 160), (30, 160), (100, 165), (30, 170)]
NESTED = [(30, 160), (100, 160), (170, 160), (100, 165), (30, 165)]
LOW = [(100, 50), (60, 45), (40, 60)]
COMMUTATOR = [(100, 50), (100, 160), (30, 160), (30, 20), (170, 20), (170, 160), (120, 160), (120, 40),
              (30, 40), (30, 170), (100, 170), (170, 170), (175, 45), (40, 60)]
LOOP_A = [(90, 100), (90, 140), (20, 140), (20, 70), (90, 70), (90, 100)]
LOOP_NONE = [(80, 140), (80, 170), (30, 170), (30, 140), (80, 140)]
LOOP_AB = [(175, 30), (175, 170), (20, 170), (20, 30), (175, 30)]
A_UP = (35, 125), [(35, 150)]
A_OVER_B = (35, 150), [(115, 150)]
A_BACK = (115, 150), [(35, 150)]
TASKS = [(60, 40), (30, 60), (45, 30)]

S, A = "sketch", "action"

SOLUTIONS: dict[str, list[list[tuple[Any, ...]]]] = {
    "lesson-1-words": [[(A, "sketch"), (S, A_LEFT)], [(S, A_RIGHT)], [(S, A_THEN_B_INVERSE)], [(S, B_THEN_A)]],
    "lesson-2-cancellation": [[(A, "sketch"), (S, THERE_AND_BACK)], [(S, ZIGZAG)], [(S, NESTED)],
                              [(S, ZIGZAG), (A, "pull_taut")]],
    "lesson-3-homology": [[(A, "sketch"), (S, LOW)], [(S, COMMUTATOR)], [(A, "compare")], [(A, "pull_taut")]],
    "lesson-4-loops": [[(A, "sketch"), (S, LOOP_A)], [(S, LOOP_NONE)], [(S, LOOP_AB)],
                       [(A, "sketch"), (A, "next_workspace")]],
    "lesson-5-workspaces": [[(A, "next_workspace")], [(A, "raise_limit"), (A, "raise_limit")],
                            [(A, "lower_limit")] * 3],
    "lesson-6-moving": [[(A, "predict"), ("type", "b^-1 a b"), ("drag", "a", *A_UP), ("drag", "a", *A_OVER_B)],
                        [(A, "predict"), ("type", "a"), ("drag", "a", *A_BACK)]],
    "lesson-7-tour": [[("click", t) for t in TASKS], [(A, "play_tour")]],
}
"""Per lesson, per step: the inputs that meet it (the step is met by the last one, not before)."""

MISSES: dict[str, dict[int, list[tuple[Any, ...]]]] = {
    "lesson-1-words": {0: [(A, "sketch"), (S, [(100, 80), (30, 80)])],  # under a's point: no ray
                       2: [(S, A_LEFT)]},  # a alone, not a b^-1
    "lesson-2-cancellation": {0: [(A, "sketch"), (S, [(100, 160), (120, 160)])]},  # empty, no crossing
    "lesson-3-homology": {2: [(S, COMMUTATOR), (A, "compare")]},  # the same loop again: homotopic
    "lesson-4-loops": {0: [(A, "sketch"), (S, LOOP_A[:-1])]},  # word a, but not closed
    "lesson-5-workspaces": {1: [(A, "raise_limit")]},
}
"""Per lesson, per step index: inputs (played after the earlier steps' solutions) that do not meet it."""


@dataclasses.dataclass
class _Sketch:
    points: list[tuple[float, float]]
    letters: tuple[str, ...]
    word: Word

    @property
    def closed(self) -> bool:
        return len(self.points) > 2 and self.points[0] == self.points[-1]


class CoreStudent:
    """A level played with core functions only (see the module docstring)."""

    SNAP = 3.0

    def __init__(self, level: Level) -> None:
        self.level = level
        env = level.environment
        self.reps = {o.id: o.rep for o in env.obstacles}
        self.ids = list(env.ids)
        self.sketches: list[_Sketch] = []
        self.comparison: tuple[bool, bool] | None = None
        self.taut: Word | None = None
        self.limit = float(level.limit or 1000)
        self.workspaces = level_workspaces(level, self.limit)
        own = boundary_from_cables(env, level.anchors, level.robot, level.cables) if level.cables else None
        self.own_words = tuple(own.words) if own is not None else None
        self.selected = self._own() or 0
        self.cable_words = [homotopy_word(c, env) for c in level.cables]
        self.crossed: list[tuple[str, str]] = []
        self.prediction: Word | None = None
        self.tasks: list[tuple[float, float]] = []
        self.tour_done = False

    def _own(self) -> int | None:
        words = [tuple(b.words) for b in self.workspaces]
        return words.index(self.own_words) if self.own_words in words else None

    def play(self, inputs: Sequence[tuple[Any, ...]]) -> None:
        for item in inputs:
            getattr(self, f"_{item[0]}")(*item[1:])

    def new_step(self) -> None:
        self.crossed, self.prediction = [], None

    # -- inputs ----------------------------------------------------------------------------
    def _sketch(self, points: Sequence[Sequence[float]]) -> None:
        pts = [(float(x), float(y)) for x, y in points]
        if self.sketches:
            prev = self.sketches[-1]
            if math.dist(pts[0], prev.points[0]) <= self.SNAP:
                pts[0] = prev.points[0]
            if math.dist(pts[-1], prev.points[-1]) <= self.SNAP:
                pts[-1] = prev.points[-1]
        if len(pts) > 2 and math.dist(pts[-1], pts[0]) <= self.SNAP:
            pts[-1] = pts[0]
        reps = np.array([self.reps[i] for i in self.ids], float)
        codes = [c for p, q in zip(pts, pts[1:]) for c in segment_codes(p, q, reps)]
        letters = tuple(self.ids[abs(c) - 1] + ("" if c > 0 else "^-1") for c in codes)
        self.sketches.append(_Sketch(pts, letters, Word.parse(" ".join(letters))))
        self.comparison, self.taut = None, None

    def _action(self, name: str) -> None:
        if name == "compare":
            a, b = self.sketches[-2], self.sketches[-1]
            assert a.points[0] == b.points[0] and a.points[-1] == b.points[-1], "compare needs the same ends"
            self.comparison = (a.word == b.word, a.word.exponent_sums(self.ids) == b.word.exponent_sums(self.ids))
        elif name == "pull_taut":
            self.taut = self.sketches[-1].word
        elif name == "next_workspace":
            self.selected = (self.selected + 1) % len(self.workspaces)
        elif name in ("raise_limit", "lower_limit"):
            self.limit = round(self.limit * (1.05 if name == "raise_limit" else 0.95), 1)
            self.workspaces = level_workspaces(self.level, self.limit)
            own = self._own()
            self.selected = own if own is not None else min(self.selected, max(0, len(self.workspaces) - 1))
        elif name == "play_tour":
            level = dataclasses.replace(self.level, tasks=tuple(self.tasks))
            plan = plan_tour(level, workspace=self._own(), boundaries=self.workspaces)
            self.tour_done = len(plan.order) == len(self.tasks)
        # "sketch", "predict", "info": no effect on what a check reads

    def _type(self, text: str) -> None:
        self.prediction = Word.parse(text)

    def _click(self, p: Sequence[float]) -> None:
        self.tasks.append((float(p[0]), float(p[1])))

    def _drag(self, oid: str, grab: Sequence[float], waypoints: Sequence[Sequence[float]]) -> None:
        """Move obstacle ``oid`` by the translation of its grab point; its point crosses rays."""
        at = grab
        for to in waypoints:
            dx, dy = to[0] - at[0], to[1] - at[1]
            p = self.reps[oid]
            q = (p[0] + dx, p[1] + dy)
            others = [k for k in self.ids if k != oid]
            reps = np.array([self.reps[k] for k in others], float)
            for c in segment_codes(p, q, reps):
                ray = others[abs(c) - 1]
                self.crossed.append((oid, ray))
                along = ray if c > 0 else f"{ray}^-1"
                self.cable_words = [revise(w, oid, along) for w in self.cable_words]
            self.reps[oid], at = q, to

    # -- what the checks read ----------------------------------------------------------------
    def progress(self) -> Progress:
        ws = self.workspaces[self.selected] if self.workspaces else None
        return lesson_progress(
            [(s.word, len(s.letters)) for s in self.sketches], ws.area if ws else None, self.crossed,
            self.cable_words, self.prediction, sketch_letters=tuple(s.letters for s in self.sketches),
            sketch_closed=tuple(s.closed for s in self.sketches), comparison=self.comparison,
            taut_word=self.taut, workspace_count=len(self.workspaces), tasks=len(self.tasks),
            tour_done=self.tour_done, workspace_words=tuple(ws.words) if ws else None)
