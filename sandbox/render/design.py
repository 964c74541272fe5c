"""Drawing the design what-if: the heat strip along the walls and the design panel (paper §VII; docs/design.md §5).

The state is :class:`cablebot.sandbox.model.design.WhatIf` and its
:class:`~cablebot.sandbox.model.design.HeatStrip`; this module only turns them into strokes and
text on a :class:`~cablebot.sandbox.render.canvas.Canvas`.
"""

from __future__ import annotations

from collections.abc import Sequence

from cablebot.core import Point, wall_point
from cablebot.sandbox.model.design import HeatStrip, WhatIf

from .canvas import Canvas, Color

__all__ = ["draw_design_panel", "draw_heat_strip", "heat_color", "strip_cells"]

STRIP_PX = 9
"""Thickness of the heat strip, drawn just outside the walls."""
PENDING: Color = (205, 205, 210)
INFEASIBLE: Color = (90, 90, 95)
HEAT: tuple[Color, ...] = ((49, 54, 149), (69, 117, 180), (116, 173, 209), (254, 224, 144), (244, 109, 67),
                           (165, 0, 38))
"""Low to high (the ColorBrewer RdYlBu scale, reversed)."""


def heat_color(x: float) -> Color:
    """The heat colour of ``x`` in ``[0, 1]`` (clamped), piecewise linear through :data:`HEAT`.

    >>> heat_color(0.0), heat_color(1.0), heat_color(0.5)
    ((49, 54, 149), (165, 0, 38), (185, 198, 176))
    """
    x = min(max(float(x), 0.0), 1.0) * (len(HEAT) - 1)
    i = min(int(x), len(HEAT) - 2)
    f = x - i
    a, b = HEAT[i], HEAT[i + 1]
    return tuple(round(a[k] + f * (b[k] - a[k])) for k in range(3))  # type: ignore[return-value]


def strip_cells(strip: HeatStrip) -> list[tuple[list[Point], Point, Color]]:
    """One piece of wall per position: its points, outward normal and colour."""
    lo, hi = strip.span()
    out = []
    for t in strip.positions:
        e = strip.values.get(t)
        if e is None:
            color = PENDING
        elif e.value is None:
            color = INFEASIBLE
        else:
            x = 0.5 if hi == lo else (e.value - lo) / (hi - lo)
            color = heat_color(x if strip.sense > 0 else 1 - x)
        for piece, normal in _wall_pieces(t - strip.step / 2, t + strip.step / 2, strip.width, strip.height):
            out.append((piece, normal, color))
    return out


def _wall_pieces(t0: float, t1: float, w: float, h: float) -> list[tuple[list[Point], Point]]:
    """The boundary from parameter ``t0`` to ``t1``, split at the corners, with outward normals."""
    corners = [0.0, w, w + h, 2 * w + h, 2 * (w + h)]
    normals = [(0.0, -1.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)]
    per = 2 * (w + h)
    out = []
    for shift in (-per, 0.0, per):
        for k in range(4):
            a, b = max(t0, corners[k] + shift), min(t1, corners[k + 1] + shift)
            if b > a:
                out.append(([wall_point(a, w, h), wall_point(b - 1e-9 if b == corners[k + 1] + shift else b, w, h)],
                            normals[k]))
    return out


def draw_heat_strip(c: Canvas, strip: HeatStrip, here: Sequence[float] | None = None) -> None:
    """Paint the strip just outside the walls, the best position marked with its value."""
    off = (STRIP_PX / 2 + 2) / c.view.scale
    for pts, (nx, ny), color in strip_cells(strip):
        c.polyline([(x + nx * off, y + ny * off) for x, y in pts], color, width=STRIP_PX)
    best = strip.best()
    if best is None:
        return
    p = wall_point(best.free[0], strip.width, strip.height)
    c.circle(p, 11, outline=(0, 0, 0), width=3)
    c.circle(p, 4, fill=(0, 0, 0))
    done = "" if strip.complete else f" ({len(strip.values)}/{len(strip.positions)})"
    label = f"best {strip.objective} {best.value:.6g}{done}"
    if here is not None:
        v = strip.value_at(here)
        label += "" if v is None else f", here {v:.6g}"
    lo, hi = strip.span()
    label += f"   (blue {lo:.6g} .. red {hi:.6g})" if strip.sense > 0 else f"   (blue {hi:.6g} .. red {lo:.6g})"
    pos, anchor = _label_at(c, p, strip)
    c.text(pos, label, anchor=anchor, color=(0, 0, 0), size=19, background=(255, 255, 255, 225), screen=True)


def _label_at(c: Canvas, p: Point, strip: HeatStrip) -> tuple[tuple[float, float], str]:
    """Where the best position's label goes: inside the room, beside the marker, away from the walls."""
    x, y = c.view.to_screen(p)
    horiz = "left" if p[0] < strip.width / 2 else "right"
    vert = "top" if p[1] > strip.height / 2 else "bottom"  # screen y runs down: the room's top is "top"
    dx = 18 if horiz == "left" else -18
    dy = 18 if vert == "top" else -18
    return (x + dx, y + dy), vert + horiz


def draw_design_panel(c: Canvas, whatif: WhatIf) -> None:
    """The design panel as a screen overlay, the chosen design's winches marked in the room."""
    lines = whatif.panel_lines()
    w, _ = c.view.size
    c.panel((30, 40, w - 60, 16 + 24 * len(lines)), (20, 20, 30, 225))
    for k, line in enumerate(lines):
        color = (255, 230, 120) if k == 0 or line.startswith(">") else (225, 225, 235)
        c.text((44, 48 + 24 * k), line, color=color, size=20, anchor="topleft", screen=True)
    r = whatif.result
    if r is not None and r.best:
        for a in r.best[whatif.chosen].anchors:
            c.circle(a, 13, outline=(255, 170, 0), width=4)
