"""The controller's teaching actions: sketch mode, pull taut, compare, lesson predictions (§II-C, §II-D).

The state lives in the model (:class:`~cablebot.sandbox.model.sketch.Sketchpad` as
``model.sketch``, :class:`~cablebot.sandbox.model.lesson.LessonPlay` as ``model.lesson``); these
actions are what the window's keys (``w``, ``t``, ``c``, enter) and the notebook's buttons do.
The lesson is checked after every action (:func:`~cablebot.sandbox.controller.base.action`),
so a sketch, a workspace step or a drag can each meet a step.
"""

from __future__ import annotations

from cablebot.core import CablebotError, Word
from cablebot.sandbox.model.lesson import LessonPlay

from .base import ControllerBase, action

__all__ = ["TeachActions"]


class TeachActions(ControllerBase):
    """Sketch mode and lessons."""

    @action
    def set_sketching(self, on: bool) -> None:
        """Sketch mode on or off: the mouse draws paths instead of dragging (the front end makes
        room under the title for the sketches' words)."""
        self.sketching = bool(on)
        self.pointer.release()  # a drag in progress ends here
        self.message = ("sketch mode: drag to draw a path (t: pull taut, c: compare, w: leave)"
                        if self.sketching else "sketch mode off")

    @action
    def pull_taut(self, frames: int = 40, *, animate: bool = True) -> None:
        """Shrink the last sketch to the shortest path of its class (§II-D: the word stays, the
        length falls); animated by :meth:`tick`, or at once."""
        pad = self.model.sketch
        pad.pull_taut(frames)
        if not animate:
            pad.finish_taut()
        self.message = pad.message

    @action
    def compare(self) -> str:
        """Compare the last two sketches: the same class? the same H-signature?"""
        pad = self.model.sketch
        text = pad.compare().explain()
        self.message = pad.message
        return str(text)

    @action
    def clear_sketches(self) -> None:
        self.model.sketch.clear()
        self.message = self.model.sketch.message

    def _asking(self) -> LessonPlay:
        """The lesson whose current step asks for a prediction, or why there is none."""
        lesson = self.model.lesson
        if lesson is None:
            raise CablebotError("this level has no lesson")
        if lesson.step is None or lesson.step.predict is None:
            raise CablebotError("this step asks for no prediction")
        return lesson

    @action
    def begin_prediction(self) -> None:
        """Start typing a prediction for the lesson step that asks for one (the window's enter)."""
        self._asking().typing = ""
        self.message = "type your prediction, then enter (escape: cancel)"

    @property
    def typing(self) -> bool:
        """Is a prediction being typed (keys go to it)?"""
        lesson = self.model.lesson
        return lesson is not None and lesson.typing is not None

    @action
    def type_key(self, name: str, char: str = "") -> None:
        """A key while a prediction is typed: enter records it, escape cancels, backspace deletes;
        any other key adds its text ``char`` (letters, ``^``, ``-``, digits, space)."""
        lesson = self.model.lesson
        if lesson is None or lesson.typing is None:
            raise CablebotError("no prediction is being typed (enter starts one)")
        if name == "return":
            text, lesson.typing = lesson.typing, None
            self.predict(text)
        elif name == "escape":
            lesson.typing = None
            self.message = "prediction cancelled"
        elif name == "backspace":
            lesson.typing = lesson.typing[:-1]
        else:
            lesson.typing += char or (" " if name == "space" else name if len(name) == 1 else "")

    @action
    def predict(self, text: str) -> Word:
        """Record a prediction for the lesson step that asks for one; the feedback is the message."""
        lesson = self._asking()
        word = lesson.predict(text)
        self.message = lesson.feedback
        return word
