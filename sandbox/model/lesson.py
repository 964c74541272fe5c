"""Playing a lesson level (:mod:`cablebot.core.lesson`) on a Model: the app's and notebook's API.

:class:`LessonPlay` watches the model after each action (:meth:`LessonPlay.update`): it builds a
:class:`cablebot.core.lesson.Progress` from the finished sketches, the highlighted workspace, the
rays the obstacles' representative points crossed (read with
:func:`cablebot.core.homotopy.segment_codes` along each motion, the crossing rule of §II-C) and
the cables' words, and moves to the next step when the current one's check is met, with
feedback.  A step that asks for a prediction takes it through :meth:`LessonPlay.predict` (the
app: ``enter``, type the word, ``enter``; the notebook: a text box).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cablebot.core import CablebotError, InvalidWordError, Lesson, Point, Step, Word, lesson_progress, segment_codes
from cablebot.core import LessonProgress as Progress

__all__ = ["LessonPlay"]


class LessonPlay:
    """The current step of a lesson, its feedback and the prediction being typed."""

    def __init__(self, model: Any, lesson: Lesson) -> None:
        self.model = model
        self.lesson = lesson
        self.index = 0
        self.feedback = ""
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

    def progress(self) -> Progress:
        m = self.model
        pad = m.sketch
        done = pad.sketches[:-1] if pad.drawing else pad.sketches
        area = m.workspaces[m.selected].area if m.workspaces else None
        return lesson_progress([(s.word, len(s.crossings)) for s in done], area, self._crossed,
                               m.words(), self.prediction)

    def update(self) -> bool:
        """Check the current step; True when it was just met (the feedback says how)."""
        self._watch_rays()
        step = self.step
        if step is None:
            return False
        p = self.progress()
        if not step.met(p):
            return False
        self.index += 1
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

    def lines(self) -> list[str]:
        """What the lesson panel shows."""
        n = len(self.lesson.steps)
        step = self.step
        if step is None:
            return ["lesson complete: every step done", self.feedback]
        out = [f"lesson step {self.index + 1}/{n}: {step.text}"]
        if self.typing is not None:
            out.append(f"your prediction for b{step.predict}: {self.typing}_  (enter: done)")
        elif step.predict is not None and self.prediction is None:
            out.append(f"first predict cable b{step.predict}'s new word: press enter, type it, enter")
        if self.feedback:
            out.append(self.feedback)
        return out

    def state(self) -> dict[str, Any]:
        n = len(self.lesson.steps)
        return {"step": min(self.index + 1, n), "steps": n, "finished": self.finished,
                "feedback": self.feedback, "crossed": [list(c) for c in self._crossed],
                "prediction": None if self.prediction is None else str(self.prediction)}
