"""The notebook widget's teaching panel (docs/design.md §5, Teaching): sketch mode and lessons.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget` over the controller's
teaching actions (:class:`~cablebot.sandbox.controller.teach.TeachActions`, the window's ``w``,
``t``, ``c`` and enter): draw a path and see its ray crossings numbered as they happen and its
word grow (§II-C); pull it taut to the shortest path of its class (§II-D); compare two sketches
(homotopy versus homology); type a lesson step's prediction.  With sketch mode on, the mouse on
the canvas draws instead of dragging.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

from cablebot.core import CablebotError, Word
from cablebot.sandbox.model.modes import WIDGET_BUTTONS

from .host import WidgetHost, running_loop

__all__ = ["SketchControls"]


class SketchControls(WidgetHost):
    """Sketch mode and lesson predictions for the widget."""

    view: Any

    def _build_sketch_controls(self) -> None:
        w, small = self.w, self.w.Layout(width="auto")
        self.sketch_toggle = w.ToggleButton(description="sketch a path", value=False, layout=small)
        self.taut_button, self.compare_button, self.clear_sketch_button = (
            w.Button(description=d, layout=small) for d in ("pull taut", "compare", "clear sketches"))
        self.prediction = w.Text(placeholder="your predicted word, e.g. b^-1 a b", layout=w.Layout(width="220px"))
        self.predict_button = w.Button(description="predict", layout=small)
        g = self._guard
        self.sketch_toggle.observe(lambda ch: g(self.set_sketching, bool(ch["new"])), names="value")
        self.taut_button.on_click(lambda _: g(self.pull_taut))
        self.compare_button.on_click(lambda _: g(self.compare))
        self.clear_sketch_button.on_click(lambda _: g(self.clear_sketches))
        self.predict_button.on_click(lambda _: g(self.predict, self.prediction.value))
        b = WIDGET_BUTTONS
        self.lower_button, self.raise_button, self.next_lesson_button, self.about_button = (
            w.Button(description=b[k], layout=small) for k in ("lower_limit", "raise_limit", "next_lesson", "info"))
        self.about = w.HTML()
        self.lower_button.on_click(lambda _: g(self._do, self.controller.bump_limit, False))
        self.raise_button.on_click(lambda _: g(self._do, self.controller.bump_limit, True))
        self.next_lesson_button.on_click(lambda _: g(self.next_lesson))
        self.about_button.on_click(lambda _: g(self.toggle_about))

    def _sketch_box(self) -> Any:
        return self.w.VBox([
            self.w.HBox([self.sketch_toggle, self.taut_button, self.compare_button, self.clear_sketch_button]),
            self.w.HBox([self.prediction, self.predict_button])])  # a lesson step's prediction

    # -- lessons (their texts name these buttons: modes.WIDGET_NAMES) --------------------
    def next_lesson(self) -> None:
        """Open the lesson the course takes next."""
        lesson = self.controller.model.lesson
        nxt = lesson.lesson.next if lesson is not None else None
        if nxt is None:
            raise CablebotError("this is not a lesson with a next one")
        self.load(nxt)

    def toggle_about(self) -> None:
        """Show or hide the level's description (the window's ``i``)."""
        self.about.value = "" if self.about.value else (
            "<div style='max-width:440px;font-size:15px;line-height:1.45'>"
            f"{html.escape(self.level.description)}</div>")

    def _sync_sketch_controls(self) -> None:
        self.sketch_toggle.value = self.controller.sketching

    def set_sketching(self, on: bool = True) -> None:
        """Sketch mode on or off (the app's ``w``): the mouse draws paths instead of dragging."""
        self._do(self.controller.set_sketching, on)

    def sketch_path(self, points: Sequence[Sequence[float]]) -> str:
        """Draw a path through world ``points`` as a mouse would; returns what the sketch says."""
        if not self.controller.sketching:
            self.set_sketching(True)
        to = self.view.to_screen
        x, y = to(points[0])
        self.mouse_down(x, y, 1)
        for p in points[1:]:
            self.mouse_move(*to(p))
        self.mouse_up()
        return str(self.controller.model.sketch.message)

    def pull_taut(self, frames: int = 40) -> None:
        """Shrink the last sketch to the shortest path of its class (word fixed, length falling);
        animated on the kernel's timer, or at once in a script."""
        self._do(self.controller.pull_taut, frames, animate=running_loop() is not None)

    def compare(self) -> str:
        """Compare the last two sketches (same class? same H-signature?)."""
        return str(self._do(self.controller.compare))

    def clear_sketches(self) -> None:
        self._do(self.controller.clear_sketches)

    def predict(self, text: str) -> Word:
        """Record a prediction for the lesson step that asks for one (the feedback is the message)."""
        return self._do(self.controller.predict, text)
