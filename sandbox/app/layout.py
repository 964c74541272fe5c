"""The window's layout for a room of people (docs/design.md §5, issue 22): fit the display, a side panel.

The scene (the room, its labels, the title and the info band) is drawn as before, into the left
part of the window; everything a person must read goes into a **side panel** beside it, never
over the room: the mode bar, the **message** (the lesson's step and feedback, compare's verdict,
a refusal and its reason; large, high contrast, kept until the next action), the lesson, the
level's description (the info toggle), and details (sketch words, scenario stages).  Diagnostics
(frame time, fps) are small, in the panel's bottom corner.

Sizes: the window is ``logical`` pixels scaled by ``zoom``; :func:`fit_window` keeps it inside
the display (``pygame.display.get_desktop_sizes()``), :func:`projector` picks the size and the
zoom for a room (body text at least 18 px and the message at least 24 px on a 1280 x 720
projector).  Text sizes are the renderer's (``Canvas.text(size=...)``): DejaVu Sans drawn at
:func:`cablebot.sandbox.render.fonts.em_px` pixels.

>>> split((1160, 800)).side, split((1160, 800)).scene
(True, (0, 0, 800, 800))
>>> fit_window((1160, 800), 1.5, (1280, 720))
((1160, 800), 0.82)
>>> projector((1280, 720))
((853, 480), 1.5)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from cablebot.sandbox.render.fonts import em_px
from cablebot.sandbox.render.labels import text_size
from cablebot.sandbox.render.legend import wrap_px

__all__ = ["Rect", "Split", "Section", "split", "fit_window", "projector", "draw_panel",
           "MESSAGE_SIZE", "BODY_SIZE", "DETAIL_SIZE", "DIAG_SIZE", "MODE_SIZE", "PANEL_WIDTH",
           "DEFAULT_SIZE"]

Rect = tuple[int, int, int, int]

MESSAGE_SIZE = 25
"""The message panel's text (17 px em at zoom 1; 25.5 px on a 1280 x 720 projector)."""
BODY_SIZE = 19
"""Lesson and description text (13 px at zoom 1, 19.5 px on the projector)."""
DETAIL_SIZE = 18
DIAG_SIZE = 14
MODE_SIZE = 18
PANEL_WIDTH = 360
"""The side panel's width in logical pixels (the default window is the room plus this)."""
DEFAULT_SIZE = (800 + PANEL_WIDTH, 800)
PROJECTOR_HEIGHT = 480
"""Logical height on a projector: the zoom is the display's height over this."""
FILL = 0.92
"""A window other than the projector's takes at most this share of the display."""

INK = (20, 22, 30)
MESSAGE_BG = (22, 28, 48)
MESSAGE_INK = (255, 255, 255)
LESSON_BG = (255, 246, 205)
LESSON_INK = (60, 35, 0)
PANEL_BG = (244, 245, 248)
MUTED = (95, 98, 110)
MODE_ON = (22, 28, 48)
MODE_OFF = (222, 225, 232)


@dataclass(frozen=True)
class Split:
    """Where the scene and the side panel go in a window of ``size`` (logical pixels)."""

    size: tuple[int, int]
    scene: Rect
    panel: Rect
    side: bool
    """True: the panel is a column right of the scene; False: a band under it (a tall window)."""


def split(size: tuple[int, int]) -> Split:
    """The scene keeps a square-ish area; the panel takes the rest (right, or below when tall)."""
    w, h = size
    if w >= 1.2 * h or w - h >= 240:
        pw = max(240, min(w - h, round(0.45 * w)))
        return Split(size, (0, 0, w - pw, h), (w - pw, 0, pw, h), True)
    ph = max(160, round(0.3 * h))
    return Split(size, (0, 0, w, h - ph), (0, h - ph, w, ph), False)


def fit_window(logical: tuple[int, int], zoom: float,
               desktop: tuple[int, int] | None) -> tuple[tuple[int, int], float]:
    """The logical size and a zoom for a window that takes at most ``FILL`` of the display: the
    zoom shrinks (below 1 if need be) so that the whole picture stays on screen.  No display
    size known: unchanged."""
    if desktop is None or desktop[0] <= 0 or desktop[1] <= 0:
        return logical, zoom
    k = min(zoom, desktop[0] * FILL / logical[0], desktop[1] * FILL / logical[1])
    return logical, (zoom if k == zoom else math.floor(k * 100) / 100)


def projector(desktop: tuple[int, int]) -> tuple[tuple[int, int], float]:
    """The whole display, drawn at ``PROJECTOR_HEIGHT`` logical pixels high and zoomed to fill
    it (1280 x 720: 853 x 480 at 1.5, so body text 19.5 px and the message 25.5 px)."""
    # floored, not rounded: the logical size times the zoom then never passes the display's
    zoom = max(1.0, math.floor(desktop[1] / PROJECTOR_HEIGHT * 1000) / 1000)
    return (int(desktop[0] / zoom), int(desktop[1] / zoom)), zoom


@dataclass(frozen=True)
class Section:
    """One block of the side panel: ``kind`` is ``modes``, ``message``, ``lesson``, ``info``,
    ``detail`` or ``diag``; ``lines`` its paragraphs (wrapped to the panel's width)."""

    kind: str
    lines: Sequence[str]
    current: str = ""
    """For ``modes``: the mode shown as selected."""
    title: str = ""
    newest_last: bool = False
    """Cut for height, keep the last lines (the newest sketches) under an "... N earlier" line."""


@dataclass
class Painted:
    """What :func:`draw_panel` drew where (the tests check it against the scene's labels)."""

    rects: list[tuple[str, Rect]] = field(default_factory=list)
    cut: list[str] = field(default_factory=list)
    """Sections (kinds) cut short for lack of height."""


_STYLE = {  # kind: (text size, ink, background, pad)
    "message": (MESSAGE_SIZE, MESSAGE_INK, MESSAGE_BG, 10),
    "lesson": (BODY_SIZE, LESSON_INK, LESSON_BG, 8),
    "info": (BODY_SIZE, INK, (255, 255, 255), 8),
    "detail": (DETAIL_SIZE, INK, (255, 255, 255), 6),
}


def _line_px(size: int) -> int:
    return round(em_px(size) * 1.3)


def draw_panel(c: Any, rect: Rect, sections: Sequence[Section]) -> Painted:
    """Paint the sections top to bottom into ``rect`` (screen pixels of canvas ``c``); the
    ``diag`` section goes in the bottom-right corner, small.  Nothing is drawn outside ``rect``."""
    x0, y0, w, h = rect
    c.panel(rect, PANEL_BG)
    out = Painted()
    y, bottom = y0 + 6, y0 + h - (_line_px(DIAG_SIZE) + 4)
    for s in sections:
        if s.kind == "modes":
            y = _modes(c, s, x0 + 6, y, w - 12, out)
        elif s.kind in _STYLE and s.lines:
            y = _block(c, s, (x0 + 6, y, w - 12, bottom - y), out)
    for s in sections:
        if s.kind == "diag" and s.lines:
            text = "  ".join(s.lines)
            c.text((x0 + w - 6, y0 + h - 4), text, color=MUTED, size=DIAG_SIZE, anchor="bottomright",
                   screen=True)
            out.rects.append(("diag", (x0, bottom, w, y0 + h - bottom)))
    return out


def _modes(c: Any, s: Section, x: int, y: int, w: int, out: Painted) -> int:
    """The mode bar: one box per mode, the current one dark; two rows if one does not fit."""
    hpx = _line_px(MODE_SIZE) + 6
    cx, row = x, 0
    for label in s.lines:
        tw = round(wrap_width(label, MODE_SIZE)) + 14
        if cx + tw > x + w and cx > x:
            cx, row = x, row + 1
        on = label.split(" ", 1)[-1] == s.current
        box = (cx, y + row * (hpx + 4), tw, hpx)
        c.panel(box, MODE_ON if on else MODE_OFF)
        c.text((cx + tw / 2, box[1] + hpx / 2), label, color=(255, 255, 255) if on else INK,
               size=MODE_SIZE, screen=True)
        out.rects.append(("modes", box))
        cx += tw + 4
    return y + (row + 1) * (hpx + 4) + 4


def wrap_width(text: str, size: int) -> float:
    return float(text_size(text, size)[0])


def _block(c: Any, s: Section, box: Rect, out: Painted) -> int:
    size, ink, bg, pad = _STYLE[s.kind]
    x, y, w, room = box
    lh = _line_px(size)
    lines = [part for para in ([s.title] if s.title else []) + list(s.lines)
             for part in (wrap_px(para, size, w - 2 * pad) or [""])]
    fit = max(0, (room - 2 * pad) // lh)
    if fit <= 0:
        out.cut.append(s.kind)
        return y
    if len(lines) > fit:
        if s.newest_last and fit >= 2:
            lines = [f"... {len(lines) - fit + 1} earlier lines", *lines[len(lines) - fit + 1:]]
        else:
            lines = [*lines[: fit - 1], lines[fit - 1] + " ..."]
        out.cut.append(s.kind)
    hpx = 2 * pad + lh * len(lines)
    c.panel((x, y, w, hpx), bg)
    for i, line in enumerate(lines):
        bold = s.title and i == 0
        c.text((x + pad, y + pad + lh * i + lh / 2), line, color=MUTED if bold and s.kind != "message" else ink,
               size=size, anchor="midleft", screen=True)
    out.rects.append((s.kind, (x, y, w, hpx)))
    return y + hpx + 6
