"""The notebook widget's teaching tools (docs/design.md §5, Teaching): sketch mode and lessons.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget` over the same Model-level APIs the
app's keys use (:mod:`cablebot.sandbox.app.teach`): ``model.sketch``
(:class:`~cablebot.sandbox.model.sketch.Sketchpad`: draw a path, see its ray crossings numbered as
they happen and its word grow, §II-C; pull it taut to the shortest path of its class, §II-D;
compare two sketches, homotopy versus homology) and ``model.lesson``
(:class:`~cablebot.sandbox.model.lesson.LessonPlay`: the step, its check and the feedback).
With sketch mode on, the mouse on the canvas draws instead of dragging.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

from cablebot.core import CablebotError
from cablebot.sandbox.model.modes import WIDGET_BUTTONS, WIDGET_NAMES
from cablebot.sandbox.model.pointer import PICK_PX
from cablebot.sandbox.model.sketch import SKETCH_HIDES
from cablebot.sandbox.render.scene import make_view

from .host import WidgetHost

__all__ = ["SketchControls"]


class SketchControls(WidgetHost):
    """Sketch mode and lesson feedback for the widget; it provides the model, view and redraw."""

    view: Any
    painter: Any
    pointer: Any
    size: int
    sketching: bool = False

    def _build_sketch_controls(self) -> None:
        w, small = self.w, self.w.Layout(width="auto")
        self.sketch_toggle = w.ToggleButton(description="sketch a path", value=False, layout=small)
        self.taut_button, self.compare_button, self.clear_sketch_button = (
            w.Button(description=d, layout=small) for d in ("pull taut", "compare", "clear sketches"))
        self.prediction = w.Text(placeholder="your predicted word, e.g. b^-1 a b", layout=w.Layout(width="220px"))
        self.predict_button = w.Button(description="predict", layout=small)
        self.sketch_toggle.observe(lambda ch: self.set_sketching(bool(ch["new"])), names="value")
        self.taut_button.on_click(lambda _: self.pull_taut())
        self.compare_button.on_click(lambda _: self.compare())
        self.clear_sketch_button.on_click(lambda _: self.clear_sketches())
        self.predict_button.on_click(lambda _: self.predict(self.prediction.value))
        b = WIDGET_BUTTONS
        self.lower_button, self.raise_button, self.next_lesson_button, self.about_button = (
            w.Button(description=b[k], layout=small) for k in ("lower_limit", "raise_limit", "next_lesson", "info"))
        self.about = w.HTML()
        self.lower_button.on_click(lambda _: self._guard(self.scale_limit, 0.95))
        self.raise_button.on_click(lambda _: self._guard(self.scale_limit, 1.05))
        self.next_lesson_button.on_click(lambda _: self._guard(self.next_lesson))
        self.about_button.on_click(lambda _: self._guard(self.toggle_about))

    def _sketch_box(self) -> Any:
        return self.w.VBox([
            self.w.HBox([self.sketch_toggle, self.taut_button, self.compare_button, self.clear_sketch_button]),
            self.w.HBox([self.prediction, self.predict_button]),  # a lesson step's prediction
            self.w.HBox([self.lower_button, self.raise_button, self.about_button, self.next_lesson_button]),
            self.about])

    # -- lessons (the texts name these buttons: modes.WIDGET_NAMES) ------------------------
    def lesson_tick(self) -> None:
        """Check the lesson's step after any action (the window does it every frame)."""
        lesson = self.model.lesson
        if lesson is None:
            return
        lesson.names = dict(WIDGET_NAMES)
        pb = getattr(self, "playback", None)
        if lesson.update(tour_done=pb is not None and pb.finished):
            self.message = lesson.feedback

    def scale_limit(self, factor: float) -> None:
        """L down or up by 5 %, as the window's ``[`` ``]``."""
        self.set_limit(round(self.model.limit * factor, 1))  # type: ignore[attr-defined]

    def next_lesson(self) -> None:
        """Open the lesson the course takes next."""
        lesson = self.model.lesson
        nxt = lesson.lesson.next if lesson is not None else None
        if nxt is None:
            raise CablebotError("this is not a lesson with a next one")
        self.load(nxt)  # type: ignore[attr-defined]

    def toggle_about(self) -> None:
        """Show or hide the level's description (the window's ``i``)."""
        self.about.value = "" if self.about.value else \
            f"<div style='max-width:420px;font-size:15px;line-height:1.4'>{html.escape(self.level.description)}</div>"

    def make_view(self) -> Any:
        """The standard view (the app's too), with room for the sketches' words and the lesson."""
        return make_view(self.model.env, (self.size, self.size), sketch=self.sketching,
                         lesson=self.model.lesson is not None)

    def set_sketching(self, on: bool = True) -> None:
        """Sketch mode on or off (the app's ``w``): the mouse draws paths instead of dragging."""
        self.sketching = on
        self.pointer.release()
        self.view = self.painter.view = self.make_view()
        self.message = ("sketch mode: drag to draw a path (pull taut, compare)" if on else "sketch mode off")
        if self.sketch_toggle.value != on:
            self.sketch_toggle.value = on
        self.redraw()

    def sketch_layers(self, layers: set[str]) -> set[str]:
        """Sketch mode shows what words are made of: rays and obstacles, not the workspaces."""
        return layers - SKETCH_HIDES if self.sketching else layers

    # -- the mouse in sketch mode ----------------------------------------------------------
    def sketch_press(self, x: float, y: float, button: int) -> None:
        pad = self.model.sketch
        if button == 3:
            pad.clear()
        else:
            pad.begin(self.view.to_world((x, y)), snap=PICK_PX / self.view.scale)
        self._sketched()

    def sketch_move(self, x: float, y: float) -> None:
        if self.model.sketch.drawing:
            self.model.sketch.draw_to(self.view.to_world((x, y)))
            self._sketched()

    def sketch_release(self) -> None:
        if self.model.sketch.drawing:
            self.model.sketch.end(snap=12 / self.view.scale)
            self._sketched()

    def sketch_path(self, points: Sequence[Sequence[float]]) -> str:
        """Draw a path through world ``points`` as a mouse would; returns what the sketch says."""
        if not self.sketching:
            self.set_sketching(True)
        to = self.view.to_screen
        self.sketch_press(*to(points[0]), 1)
        for p in points[1:]:
            self.sketch_move(*to(p))
        self.sketch_release()
        return self.model.sketch.message

    # -- buttons and methods ---------------------------------------------------------------
    def pull_taut(self, frames: int = 40) -> None:
        """Shrink the last sketch to the shortest path of its class (word fixed, length falling);
        animated on the kernel's timer, or at once in a script."""
        pad = self.model.sketch
        pad.pull_taut(frames)
        if not self._later("taut", 1 / 30, self._taut_tick):
            pad.finish_taut()
        self._sketched()

    def _taut_tick(self) -> None:
        pad = self.model.sketch
        pad.advance(1 / 30)
        self._sketched()
        if pad.taut is not None and pad.taut_t < 1.0:
            self._later("taut", 1 / 30, self._taut_tick)

    def compare(self) -> str:
        """Compare the last two sketches (same class? same H-signature?)."""
        text = self.model.sketch.compare().explain()
        self._sketched()
        return str(text)

    def clear_sketches(self) -> None:
        self.model.sketch.clear()
        self._sketched()

    def predict(self, text: str) -> str:
        """Record a prediction for the lesson step that asks for one; returns the feedback."""
        lesson = self.model.lesson
        if lesson is None:
            self.message = "this level has no lesson"
            return self.message
        lesson.predict(text)
        self.message = lesson.feedback
        self.redraw()
        return str(lesson.feedback)

    def _sketched(self) -> None:
        self.message = self.model.sketch.message
        self.redraw()  # the lesson checks the new sketch there
