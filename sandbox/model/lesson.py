"""Playing a lesson level (:mod:`cablebot.core.lesson`) on a Model: the app's and notebook's API.

:class:`LessonPlay` watches the model after each action (:meth:`LessonPlay.update`): it builds a
:class:`cablebot.core.lesson.Progress` from the finished sketches, the highlighted workspace, the
rays the obstacles' representative points crossed (read with
:func:`cablebot.core.homotopy.segment_codes` along each motion, the crossing rule of §II-C) and
the cables' words, and moves to the next step when the current one's check is met, with
feedback.  A step that asks for a prediction takes it through :meth:`LessonPlay.predict` (the
app: ``enter``, type the word, ``enter``; the notebook: a text box).

An attempt that misses (a finished sketch, a comparison) gets the step's reason and hint as
feedback (:meth:`cablebot.core.lesson.Step.miss`).  The texts name controls by neutral actions
(``{sketch}``): :attr:`LessonPlay.names` renders them, the window's keys by default
(:data:`cablebot.sandbox.model.modes.WINDOW_NAMES`; the widget sets its buttons').
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cablebot.core import CablebotError, InvalidWordError, Lesson, Point, Step, Word, lesson_progress, segment_codes
from cablebot.core import LessonProgress as Progress

from .modes import WINDOW_NAMES

__all__ = ["LessonPlay"]


class LessonPlay:
    """The current step of a lesson, its feedback and the prediction being typed."""

    def __init__(self, model: Any, lesson: Lesson, names: dict[str, str] | None = None) -> None:
        self.model = model
        self.lesson = lesson
        self.names = dict(names or WINDOW_NAMES)
        """How this front end names each action (a key, a button)."""
        self.index = 0
        self.feedback = ""
        self._attempt: tuple[int, int] = (0, 0)
        self.prediction: Word | None = None
        self.typing: str | None = None
        self._crossed: list[tuple[str, str]] = []
        self._reps = self._positions()

    @property
    def finished(self) -> bool:
        return self.index >= len(self.lesson.steps)

    @property
    def step(self) -> Step | None:
        return None if self.finished else self.lesson.steps[self.index]

    def _positions(self) -> dict[str, Point]:
        return {o.id: o.rep for o in self.model.env.obstacles}

    def _watch_rays(self) -> None:
        """Record every ray an obstacle's point crossed since the last look (§II-C's rule)."""
        now = self._positions()
        for oid, q in now.items():
            p = self._reps.get(oid, q)
            if p == q:
                continue
            others = [k for k in now if k != oid]
            reps = np.array([now[k] for k in others], float).reshape(-1, 2)
            self._crossed += [(oid, others[abs(c) - 1]) for c in segment_codes(p, q, reps)]
        self._reps = now

    def progress(self, tour_done: bool = False) -> Progress:
        m = self.model
        pad = m.sketch
        done = pad.sketches[:-1] if pad.drawing else pad.sketches
        ws = m.workspaces[m.selected] if m.workspaces else None
        cmp = pad.comparison
        return lesson_progress(
            [(s.word, len(s.crossings)) for s in done], ws.area if ws else None, self._crossed,
            m.words(), self.prediction,
            sketch_letters=tuple(tuple(c.letter for c in s.crossings) for s in done),
            sketch_closed=tuple(s.closed for s in done),
            comparison=(cmp.same_class, cmp.same_homology) if cmp is not None and cmp.same_ends else None,
            taut_word=pad.sketches[-1].word if pad.taut is not None and done else None,
            workspace_count=None if m.pending else len(m.workspaces), tasks=len(m.tasks),
            tour_done=tour_done, workspace_words=tuple(ws.words) if ws else None)

    def update(self, tour_done: bool = False) -> bool:
        """Check the current step; True when it was just met (the feedback says how).  A new
        attempt that misses (a sketch finished, a comparison made) gets the reason and the hint."""
        self._watch_rays()
        step = self.step
        if step is None:
            return False
        p = self.progress(tour_done)
        if not step.met(p):
            attempt = (len(p.sketch_words), self.model.sketch.comparisons)
            if attempt != self._attempt:
                self._attempt = attempt
                miss = step.miss(p)
                if miss is not None:
                    self.feedback = Step.render(miss, self.names)
            return False
        self.index += 1
        self._attempt = (len(p.sketch_words), self.model.sketch.comparisons)
        more = f"; step {self.index + 1}/{len(self.lesson.steps)} next" if not self.finished else \
            "; lesson complete"
        self.feedback = f"step {self.index} done: {step.feedback(p)}{more}"
        self.prediction, self._crossed = None, []
        return True

    def predict(self, text: str) -> Word:
        """The student's prediction for the current step's cable."""
        step = self.step
        if step is None or step.predict is None:
            raise CablebotError("this step asks for no prediction")
        try:
            word = Word.parse(text.replace("(empty)", ""))
            word.codes(self.model.env.index)
        except InvalidWordError as exc:
            raise CablebotError(f"cannot read the prediction: {exc}") from None
        self.prediction = word
        self.feedback = f"you predict cable b{step.predict}'s word will be {word or '(empty)'}"
        return word

    def text(self, step: Step) -> str:
        """The step's text with this front end's names for the actions."""
        return Step.render(step.text, self.names)

    def lines(self) -> list[str]:
        """What the lesson panel shows."""
        n = len(self.lesson.steps)
        step = self.step
        if step is None:
            nxt = self.lesson.next
            tail = [f"next lesson: {nxt} (press {self.names['next_lesson']})"] if nxt else \
                ["that was the last lesson of the course"]
            return ["lesson complete: every step done", self.feedback, *tail]
        out = [f"lesson step {self.index + 1}/{n}: {self.text(step)}"]
        if self.typing is not None:
            out.append(f"your prediction for b{step.predict}: {self.typing}_  (enter: done)")
        elif step.predict is not None and self.prediction is None:
            out.append(f"first predict cable b{step.predict}'s new word: press {self.names['predict']}, "
                       "type it, then enter")
        if self.feedback:
            out.append(self.feedback)
        return out

    def state(self) -> dict[str, Any]:
        n = len(self.lesson.steps)
        return {"step": min(self.index + 1, n), "steps": n, "finished": self.finished, "next": self.lesson.next,
                "feedback": self.feedback, "crossed": [list(c) for c in self._crossed],
                "prediction": None if self.prediction is None else str(self.prediction)}
