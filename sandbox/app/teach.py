"""The app's teaching keys: sketch mode and a lesson's prediction (docs/design.md §5, Teaching).

Thin adapters from pygame keys to the Model-level APIs of :mod:`cablebot.sandbox.model.sketch`
(``model.sketch``) and :mod:`cablebot.sandbox.model.lesson` (``model.lesson``), which the notebook
calls directly.
"""

from __future__ import annotations

from typing import Any

from cablebot.core import Level

__all__ = ["sketch_key", "type_key", "view_options"]


def view_options(level: Level, size: tuple[int, int]) -> dict[str, Any]:
    """The app's view: the standard one (the notebook draws the same, so the same pixels mean
    the same world points in both), with the lesson panel for a lesson level."""
    return {"lesson": level.lesson is not None}


def type_key(app: Any, ev: Any) -> None:
    """A key while a lesson prediction is being typed: letters, ``^``, ``-``, digits, space."""
    lesson, name = app.model.lesson, app.pg.key.name(ev.key)
    assert lesson is not None and lesson.typing is not None
    if name == "return":
        text, lesson.typing = lesson.typing, None
        lesson.predict(text)
        app.message = lesson.feedback
    elif name == "escape":
        lesson.typing = None
        app.message = "prediction cancelled"
    elif name == "backspace":
        lesson.typing = lesson.typing[:-1]
    else:
        ch = getattr(ev, "unicode", "") or (name if len(name) == 1 else " " if name == "space" else "")
        lesson.typing += ch


def sketch_key(app: Any, name: str) -> None:
    """Sketch mode (:mod:`cablebot.sandbox.model.sketch`): ``w`` on/off, ``t`` pull taut, ``c`` compare;
    ``return`` starts typing a lesson's prediction."""
    pad, lesson = app.model.sketch, app.model.lesson
    if name == "return":  # a lesson step that asks for a prediction
        if lesson is not None and lesson.step is not None and lesson.step.predict is not None:
            lesson.typing = ""
            app.message = "type your prediction, then enter (escape: cancel)"
        return
    if name == "w":
        app.sketching = not app.sketching
        app.pointer.release()  # a drag in progress ends here
        # without the side panel the picture makes room under the title for the sketches' words
        app.remake_view()
        app.message = ("sketch mode: drag to draw a path (t: pull taut, c: compare, w: leave)"
                       if app.sketching else "sketch mode off")
        return
    if name == "t":
        pad.pull_taut()
    else:
        pad.compare()
    app.message = pad.message
