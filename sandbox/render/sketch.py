"""Drawing the sketches through the neutral Canvas interface (paper §II-C; docs/design.md §5).

The sketches, their numbered crossing badges and words and the pull-taut frame, in the panel
under the title; the state is :class:`cablebot.sandbox.model.sketch.Sketchpad`.
"""

from __future__ import annotations

from typing import Any

from cablebot.core import EMPTY
from cablebot.sandbox.model.sketch import Sketch, Sketchpad

from .labels import around, arrow_marks

__all__ = ["PANEL", "draw_sketch", "sketch_lines"]

PANEL = 8 + 19 * 5
"""Pixels under the title for the sketches' words (four sketches and the pull-taut line)."""
SKETCH_COLORS = ((40, 50, 170), (200, 90, 0), (0, 130, 90), (170, 40, 140))
"""Sketch n is drawn in colour (n - 1) mod 4: its colour stays while it is shown."""
CANCELLED = (160, 160, 165)
INK = (25, 25, 30)


def draw_sketch(c: Any, pad: Sketchpad, panel: bool = True) -> None:
    """The sketches, their numbered crossing badges and, with ``panel``, their words under the
    title (the window shows :func:`sketch_lines` in its side panel instead)."""
    for i, sk in enumerate(pad.sketches):
        col = _color(pad, i)
        shown = pad.taut.frames[pad.taut_index] if pad.taut and sk is pad.sketches[-1] else None
        c.polyline(sk.points, col, width=1 if shown else 3, dashed=shown is not None)
        if shown is not None:  # the taut frame over the faint sketch it came from
            c.polyline(shown, col, width=4)
        for tail, head in arrow_marks(shown or sk.points, 90 / c.view.scale):
            c.arrow(tail, head, col, width=3)
        c.circle(sk.start, 6, fill=col)
        c.circle(sk.end, 6, fill=(255, 255, 255), outline=col, width=3)
        _badges(c, sk, col)
    if not panel:
        return
    c.panel((0, 28, c.view.size[0], PANEL), (255, 255, 255, 235))
    for i, (line, col) in enumerate(sketch_lines(pad)):
        c.text((10, 40 + 19 * i), line, color=col, size=19, anchor="midleft", screen=True)


def sketch_lines(pad: Sketchpad) -> list[tuple[str, tuple[int, int, int]]]:
    """Each kept sketch's words (and the pull-taut frame), in its colour, for a panel."""
    lines = [(f"sketch {pad.numbers[i]}: {sk.describe()}", _color(pad, i))
             for i, sk in enumerate(pad.sketches)]
    if pad.taut is not None:
        k = pad.taut_index
        lines.append((f"pull taut: frame {k + 1}/{len(pad.taut.frames)}, word "
                      f"{pad.taut.words[k] or EMPTY}, length {pad.taut.lengths[k]:.1f}",
                      _color(pad, len(pad.sketches) - 1)))
    return lines or [("sketch mode: drag to draw a path; every ray crossing writes a letter", INK)]


def _badges(c: Any, sk: Sketch, col: tuple[int, int, int]) -> None:
    """Each crossing: a numbered badge on the ray and its letter beside it (grey once cancelled)."""
    gone = sk.cancelled()
    for x in sk.crossings:
        fill = CANCELLED if x.number in gone else col
        c.circle(x.point, 10, fill=fill, outline=(255, 255, 255), width=2)
        c.text(x.point, str(x.number), color=(255, 255, 255), size=17)
        label = f"({x.letter})" if x.number in gone else x.letter
        cands = around(c.view.to_screen(x.point), 13)
        pos, anchor = c.labels.place(cands, label, 20, True) if c.labels else cands[0]
        c.text(pos, label, color=fill, size=20, anchor=anchor, background=(255, 255, 255, 210),
               screen=True)


def _color(pad: Sketchpad, i: int) -> tuple[int, int, int]:
    """The colour of the i-th kept sketch: by its number, so it does not change when an older
    sketch is dropped."""
    n = pad.numbers[i] if i < len(pad.numbers) else i + 1
    return SKETCH_COLORS[(n - 1) % len(SKETCH_COLORS)]
