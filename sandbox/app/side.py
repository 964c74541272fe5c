"""The window's side panel: what a person must read, beside the room (issue 22).

:func:`side_sections` gathers, for the window's current mode (:func:`current_mode`), the mode
bar, the message (the last thing the app said: a lesson's feedback, compare's verdict, a refusal
and its reason; kept until the next one), the lesson's step, this mode's keys (``h``), the
level's description (``i``), the sketches' words, the scenario's and the drag's stages, and the
diagnostics (frame rate, recompute time; small, in the corner).  :func:`draw_side` paints them
with :func:`cablebot.sandbox.app.layout.draw_panel`.
"""

from __future__ import annotations

from typing import Any

from cablebot.sandbox.controller.whatif import scenario_state
from cablebot.sandbox.model.modes import help_rows, mode_bar
from cablebot.sandbox.render.scene import title_size
from cablebot.sandbox.render.sketch import sketch_lines

from .layout import Painted, Section, draw_panel

__all__ = ["current_mode", "side_sections", "draw_side", "diagnostics", "room_status", "scenario_rate",
           "title_beside"]


def current_mode(app: Any) -> str:
    """The mode the window is in: chosen by its key, or implied by what is playing or open."""
    if app.sketching:
        return "sketch"
    if app.whatif.panel_open:
        return "design"
    if app.model.scenario is not None:
        return "scenarios"
    if getattr(app.pointer, "tool", "") == "edit":
        return "edit"
    if app.playback is not None:
        return "tour"
    return str(getattr(app, "mode", "explore"))


def scenario_rate(app: Any) -> float:
    """Scenario seconds per real second: each frame advances the clock by one tick (1/60 s), and
    a frame takes ``frame_seconds`` of work (physics included) or the tick, whichever is longer."""
    tick = 1 / 60
    sp = app.model.scenario
    if sp is None or getattr(sp, "paused", False) or getattr(sp, "finished", False):
        return 1.0
    return tick / max(tick, app.frame_seconds)


def diagnostics(app: Any) -> list[str]:
    """Numbers for whoever runs the software, not for the room: fps and the recompute time."""
    m = app.model
    out = [f"{1 / app.frame_seconds:.0f} fps" if app.frame_seconds > 0 else ""]
    if m.seconds is not None:
        out.append(f"recomputed in {1000 * m.seconds:.0f} ms")
    planned = app.controller.plan_seconds
    if planned is not None and app.playback is not None:
        out.append(f"planned in {1000 * planned:.0f} ms")
    return [x for x in out if x]


def room_status(app: Any) -> str:
    """The scene's status line without the message and the diagnostics (they have their places)."""
    m = app.model
    parts = [p for p in m.status_parts() if not p.startswith("recomputed in")]
    if m.scenario is not None:
        parts.append(scenario_state(m.scenario))
    if app.playback is not None:
        parts += app.playback.status_parts()
    return "  |  ".join(parts)


def title_beside(app: Any, title: str) -> bool:
    """True when ``title`` does not fit the band above the room even at the smallest title size
    (a long title on a projector): the side panel shows it whole instead, never cut."""
    return bool(title) and title_size(title, app.split.scene[2] - 20) is None


def side_sections(app: Any, scene: Any) -> list[Section]:
    mode = current_mode(app)
    out = [Section("modes", mode_bar(), current=mode)]
    title = app.level.title or app.level.name
    if app.model.lesson is None and title_beside(app, title):  # a lesson's block has the title
        out.append(Section("info", [title]))
    if app.message:
        out.append(Section("message", [app.message]))
    if app.show_help:  # asked for now, so never cut: ahead of the lesson, which gives way below it
        out.append(Section("info", [f"{k}: {what}" for k, what in help_rows(mode)], title=f"{mode} mode: keys"))
    lesson = app.model.lesson
    if lesson is not None:
        lines = [line for line in lesson.lines() if line != app.message]  # the message says it already
        out.append(Section("lesson", lines, title=app.level.title))
    if getattr(app, "show_info", False) and app.level.description:
        out.append(Section("info", [app.level.description], title="about this level"))
    pad = app.model.sketch
    if app.sketching and (pad.sketches or pad.taut is not None):  # none yet: the message says what to do
        out.append(Section("detail", [line for line, _col in sketch_lines(pad)], newest_last=True))
    frame = scene.scenario
    if frame is not None and getattr(frame, "lines", None):
        rate = scenario_rate(app)
        why = " (the physics takes longer than a frame)" if app.controller.physics else ""
        clock = [f"the scenario clock runs at {rate:.2f} x real time{why}"] if rate < 0.95 else []
        out.append(Section("detail", [*clock, *frame.lines]))
    if scene.drag_panel:
        out.append(Section("detail", list(scene.drag_panel)))
    if scene.cable_panel:
        out.append(Section("detail", list(scene.cable_panel)))
    heat = app.controller.heat_label()
    if heat:  # beside the room, so that the room's status leaves the legend its rows
        out.append(Section("detail", [*heat, app.controller.wrench.meaning]))
    out.append(Section("diag", diagnostics(app)))
    return out


def draw_side(app: Any, canvas: Any, scene: Any) -> Painted:
    """Paint the side panel into the window's panel rectangle."""
    return draw_panel(canvas, app.split.panel, side_sections(app, scene))
