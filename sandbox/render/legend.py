"""The info panel under the picture: its words wrapped, never cut, and a legend (docs/design.md §5).

A person must be able to follow every picture without the README: each kind of mark in it
(highlighted and other workspaces, rays, cables, tension arrows and the robot's static state,
tasks, the tour with its start and end) gets a swatch and a few words in the legend, instead
of bare labels next to the marks.  Widths are the estimates of :mod:`cablebot.sandbox.render.labels`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .labels import text_size, text_units, units_width

__all__ = ["LegendItem", "wrap_px", "legend_rows", "draw_legend", "info_height", "HEAD", "LINE",
           "ROW", "STATUS_SIZE", "LEGEND_SIZE"]

LegendItem = tuple[str, tuple[int, ...], str]
"""``(kind, colour, words)``; kinds: ``fill``, ``line``, ``dashed``, ``arrow``, ``diamond``,
``dot``, ``ring``."""
HEAD = 34
"""Pixels from the panel's top to the first status line (the workspace line above it)."""
LINE = 17
ROW = 20
STATUS_SIZE = 18
LEGEND_SIZE = 17
SWATCH = 22


def wrap_px(text: str, size: int, width: float) -> list[str]:
    """Greedy word wrap so that no line is wider than ``width`` pixels at font ``size``.

    Each line's width is kept as it grows (integer units add exactly), so a long status line
    costs one pass, not one measurement of every prefix."""
    lines: list[str] = []
    used, space = 0, text_units(" ")
    for word in (piece for w in text.split() for piece in _pieces(w, size, width)):
        units = text_units(word)
        if lines and units_width(used + space + units, size) <= width:
            lines[-1] += " " + word
            used += space + units
        else:
            lines.append(word)
            used = units
    return lines


def _pieces(word: str, size: int, width: float) -> list[str]:
    """``word``, or, when it alone is wider than ``width`` (a long path's coordinates, a word of
    many letters), the pieces that fit, cut between characters: nothing runs off the panel."""
    if units_width(text_units(word), size) <= width:
        return [word]
    out, cur, used = [], "", 0
    for ch in word:
        u = text_units(ch)
        if cur and units_width(used + u, size) > width:
            out.append(cur)
            cur, used = "", 0
        cur, used = cur + ch, used + u
    return [*out, cur] if cur else out


def _item_width(item: LegendItem) -> float:
    return SWATCH + 6 + text_size(item[2], LEGEND_SIZE)[0] + 18


def legend_rows(items: Sequence[LegendItem], width: float) -> list[list[LegendItem]]:
    """The items laid out left to right, a new row when the next would not fit."""
    rows: list[list[LegendItem]] = []
    used = width
    for it in items:
        w = _item_width(it)
        if used + w > width and (not rows or rows[-1]):
            rows.append([])
            used = 0.0
        rows[-1].append(it)
        used += w
    return rows


def info_height(status_lines: int, rows: int) -> int:
    """Pixels the info panel needs for the workspace line, the status lines and the legend."""
    return HEAD + LINE * status_lines + ROW * rows + 4


def _swatch(c: Any, kind: str, color: tuple[int, ...], x: float, y: float) -> None:
    to_world = c.view.to_world
    if kind == "fill":
        c.panel((round(x), round(y - 7), SWATCH, 14), color)
    elif kind in ("line", "dashed"):
        c.polyline([to_world((x, y)), to_world((x + SWATCH, y))], color, width=3,
                   dashed=kind == "dashed")
    elif kind == "arrow":
        c.arrow(to_world((x, y)), to_world((x + SWATCH, y)), color, width=3)
    elif kind == "diamond":
        m = x + SWATCH / 2
        c.polygon([to_world(q) for q in ((m, y - 7), (m + 7, y), (m, y + 7), (m - 7, y))],
                  fill=color, outline=(25, 25, 30), width=1)
    else:
        c.circle(to_world((x + SWATCH / 2, y)), 7, fill=color if kind == "dot" else None,
                 outline=color if kind == "ring" else (255, 255, 255), width=3 if kind == "ring" else 1)


def draw_legend(c: Any, rows: Sequence[Sequence[LegendItem]], top: float,
                ink: tuple[int, int, int] = (70, 70, 80)) -> None:
    """Draw the rows from screen height ``top`` down."""
    for j, row in enumerate(rows):
        x, y = 10.0, top + ROW * j + ROW / 2
        for kind, color, words in row:
            _swatch(c, kind, color, x, y)
            c.text((x + SWATCH + 6, y), words, color=ink, size=LEGEND_SIZE, anchor="midleft",
                   screen=True)
            x += _item_width((kind, color, words))


def wrap(text: str, width: int) -> list[str]:
    """Greedy word wrap to ``width`` characters (:func:`cablebot.sandbox.render.legend.wrap_px` wraps
    to pixels)."""
    lines: list[str] = []
    for word in text.split():
        if lines and len(lines[-1]) + 1 + len(word) <= width:
            lines[-1] += " " + word
        else:
            lines.append(word)
    return lines
