"""A neutral drawing interface (docs/design.md §5, STYLE: pymunk's debug-draw pattern).

The renderer draws a scene through :class:`Canvas` in *world* coordinates (y up).  The base
class records every call as a :class:`DrawCall` (tagged with the current layer), so a scene is
testable as a trace without a display; :class:`RecordingCanvas` does only that.
:class:`PygameCanvas` also paints onto a pygame surface, converting points with its
:class:`~cablebot.sandbox.render.view.View` (the one place y flips).  Sizes given as ``px`` are screen pixels, so
labels stay legible whatever the world's units.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from .fonts import em_px, pygame_font
from .view import View

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # keep stdout for results

__all__ = ["Color", "DrawCall", "Canvas", "RecordingCanvas", "PygameCanvas"]

Color = tuple[int, int, int] | tuple[int, int, int, int]
WorldPoint = Sequence[float]


@dataclass(frozen=True)
class DrawCall:
    """One recorded drawing operation: ``op`` with its arguments, drawn in ``layer``."""

    op: str
    layer: str
    args: dict[str, Any] = field(default_factory=dict)


class Canvas:
    """Base canvas: records calls; subclasses override the ``_paint_*`` hooks to draw.

    ``record=False`` keeps no trace (the interactive app does not need one).
    """

    def __init__(self, view: View, *, record: bool = True) -> None:
        self.view = view
        self.record = record
        self.calls: list[DrawCall] = []
        self._layer = ""
        self.labels: Any = None  # the scene's LabelPlacer while it is drawn (sandbox/render/labels.py)

    @contextmanager
    def layer(self, name: str) -> Iterator[None]:
        """Tag the calls made inside the block with layer ``name``."""
        outer, self._layer = self._layer, name
        try:
            yield
        finally:
            self._layer = outer

    def _log(self, op: str, **args: Any) -> None:
        if self.record:
            self.calls.append(DrawCall(op, self._layer, args))

    def in_layer(self, name: str, op: str | None = None) -> list[DrawCall]:
        """The recorded calls of one layer (optionally of one operation)."""
        return [c for c in self.calls if c.layer == name and (op is None or c.op == op)]

    # -- the interface ---------------------------------------------------------------
    def clear(self, color: Color) -> None:
        self._log("clear", color=color)
        self._paint_clear(color)

    def polygon(self, points: Sequence[WorldPoint], *, fill: Color | None = None,
                outline: Color | None = None, width: int = 1) -> None:
        """A closed polygon; ``fill`` may carry an alpha channel (translucent)."""
        pts = [(float(x), float(y)) for x, y in points]
        self._log("polygon", points=pts, fill=fill, outline=outline, width=width)
        if len(pts) >= 3:
            self._paint_polygon([self.view.to_screen(p) for p in pts], fill, outline, width)

    def polyline(self, points: Sequence[WorldPoint], color: Color, *, width: int = 1,
                 closed: bool = False, dashed: bool = False) -> None:
        pts = [(float(x), float(y)) for x, y in points]
        self._log("polyline", points=pts, color=color, width=width, closed=closed, dashed=dashed)
        if len(pts) >= 2:
            self._paint_polyline([self.view.to_screen(p) for p in pts], color, width, closed, dashed)

    def circle(self, center: WorldPoint, radius_px: float, *, fill: Color | None = None,
               outline: Color | None = None, width: int = 1) -> None:
        c = (float(center[0]), float(center[1]))
        self._log("circle", center=c, radius=radius_px, fill=fill, outline=outline)
        self._paint_circle(self.view.to_screen(c), radius_px, fill, outline, width)

    def arrow(self, start: WorldPoint, end: WorldPoint, color: Color, *, width: int = 3) -> None:
        s, e = (float(start[0]), float(start[1])), (float(end[0]), float(end[1]))
        self._log("arrow", start=s, end=e, color=color)
        self._paint_arrow(self.view.to_screen(s), self.view.to_screen(e), color, width)

    def text(self, pos: WorldPoint, text: str, *, color: Color = (20, 20, 20), size: int = 18,
             anchor: str = "center", background: Color | None = None, screen: bool = False) -> None:
        """A label at a world point (or at a screen point with ``screen=True``).

        ``anchor`` names the label's point placed at ``pos``: ``center``, ``topleft``,
        ``midleft``, ``midbottom``, ... (pygame ``Rect`` attribute names).
        """
        p = (float(pos[0]), float(pos[1]))
        self._log("text", pos=p, text=text, size=size, screen=screen, anchor=anchor,
                  background=background)
        self._paint_text(p if screen else self.view.to_screen(p), text, color, size, anchor, background)

    def polygons(self, polys: Sequence[Sequence[WorldPoint]], *, fill: Color) -> None:
        """Several polygons filled with one (translucent) colour, overlaps not darkened."""
        if self.record:
            self._log("polygons", polys=[[(float(x), float(y)) for x, y in pts] for pts in polys], fill=fill)
        (ox, oy), k = self.view.origin, self.view.scale  # View.to_screen, inlined: a heat map has thousands
        screen = [[(ox + k * float(x), oy - k * float(y)) for x, y in pts] for pts in polys if len(pts) >= 3]
        if screen:
            self._paint_polygons(screen, fill)

    def panel(self, rect: tuple[int, int, int, int], color: Color) -> None:
        """A screen-space rectangle (overlays: help, status line); may be translucent."""
        self._log("panel", rect=rect, color=color)
        self._paint_panel(rect, color)

    # -- backend hooks (the recording canvas draws nothing) --------------------------
    def _paint_clear(self, color: Color) -> None: ...
    def _paint_polygon(self, pts: list[tuple[float, float]], fill: Color | None,
                       outline: Color | None, width: int) -> None: ...
    def _paint_polyline(self, pts: list[tuple[float, float]], color: Color, width: int,
                        closed: bool, dashed: bool) -> None: ...
    def _paint_circle(self, c: tuple[float, float], r: float, fill: Color | None,
                      outline: Color | None, width: int) -> None: ...
    def _paint_arrow(self, s: tuple[float, float], e: tuple[float, float], color: Color,
                     width: int) -> None: ...
    def _paint_text(self, p: tuple[float, float], text: str, color: Color, size: int,
                    anchor: str, background: Color | None) -> None: ...
    def _paint_panel(self, rect: tuple[int, int, int, int], color: Color) -> None: ...
    def _paint_polygons(self, polys: list[list[tuple[float, float]]], fill: Color) -> None: ...


def arrow_head(s: tuple[float, float], e: tuple[float, float]) -> tuple[
        tuple[float, float], tuple[float, float], tuple[float, float]] | None:
    """Screen points of an arrow from ``s`` to ``e``: where the shaft ends and the head's two
    back corners (the tip is ``e``); None for an arrow of no length."""
    dx, dy = e[0] - s[0], e[1] - s[1]
    n = math.hypot(dx, dy)
    if n < 1e-9:
        return None
    ux, uy = dx / n, dy / n
    head = min(14.0, 0.5 * n)
    base = (e[0] - ux * head, e[1] - uy * head)
    left = (base[0] - uy * head * 0.5, base[1] + ux * head * 0.5)
    right = (base[0] + uy * head * 0.5, base[1] - ux * head * 0.5)
    return base, left, right


class RecordingCanvas(Canvas):
    """Records the scene as a list of :class:`DrawCall` and draws nothing (tests)."""


def _dashes(a: tuple[float, float], b: tuple[float, float], on: float = 9.0,
            off: float = 6.0) -> Iterator[tuple[tuple[float, float], tuple[float, float]]]:
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy)
    t = 0.0
    while t < n:
        u = min(n, t + on)
        yield (a[0] + dx * t / n, a[1] + dy * t / n), (a[0] + dx * u / n, a[1] + dy * u / n)
        t = u + off


@functools.lru_cache(maxsize=1024)
def _dash_list(a: tuple[float, float], b: tuple[float, float]) -> tuple[
        tuple[tuple[float, float], tuple[float, float]], ...]:
    """:func:`_dashes` kept: the rays of the obstacles not dragged are the same every frame."""
    return tuple(_dashes(a, b))


class PygameCanvas(Canvas):
    """Paints onto a pygame surface (window, headless screenshot, GIF frame, notebook PNG)."""

    def __init__(self, surface: Any, view: View, *, record: bool = False) -> None:
        super().__init__(view, record=record)
        import pygame

        self.pg = pygame
        self.surface = surface
        if not pygame.font.get_init():
            pygame.font.init()
        self._fonts: dict[int, Any] = {}
        self._wash: Any = None
        self._texts: dict[tuple[str, int, tuple[int, ...]], Any] = {}
        self._panels: dict[tuple[int, int, Color], Any] = {}
        self._sprites: dict[tuple[Any, ...], tuple[Any, tuple[int, int]]] = {}

    def font(self, size: int) -> Any:
        """DejaVu Sans (shipped, kerned: :mod:`cablebot.sandbox.render.fonts`) for a text size."""
        if size not in self._fonts:
            self._fonts[size] = pygame_font(em_px(size))
        return self._fonts[size]

    def _alpha_blit(self, pts: list[tuple[float, float]], color: Color, outline: bool,
                    width: int) -> None:
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        x0, y0 = int(min(xs)) - width - 1, int(min(ys)) - width - 1
        w, h = int(max(xs)) - x0 + width + 2, int(max(ys)) - y0 + width + 2
        if w <= 0 or h <= 0:
            return
        layer = self.pg.Surface((w, h), self.pg.SRCALPHA)
        local = [(x - x0, y - y0) for x, y in pts]
        self.pg.draw.polygon(layer, color, local, width if outline else 0)
        self.surface.blit(layer, (x0, y0))

    def _paint_clear(self, color: Color) -> None:
        self.surface.fill(color)

    def _paint_polygons(self, polys: list[list[tuple[float, float]]], fill: Color) -> None:
        if len(fill) < 4 or fill[3] == 255:
            for pts in polys:
                self.pg.draw.polygon(self.surface, fill[:3], pts)
            return
        # one shared translucent layer (reused between frames), blitted once
        size = self.surface.get_size()
        if self._wash is None or self._wash.get_size() != size:
            self._wash = self.pg.Surface(size, self.pg.SRCALPHA)
        xs = [p[0] for pts in polys for p in pts]
        ys = [p[1] for pts in polys for p in pts]
        box = self.pg.Rect(int(min(xs)) - 1, int(min(ys)) - 1, int(max(xs) - min(xs)) + 3,
                           int(max(ys) - min(ys)) + 3).clip(self._wash.get_rect())
        self._wash.fill((0, 0, 0, 0), box)
        for pts in polys:
            self.pg.draw.polygon(self._wash, fill, pts)
        self.surface.blit(self._wash, box.topleft, box)

    def _paint_polygon(self, pts: list[tuple[float, float]], fill: Color | None,
                       outline: Color | None, width: int) -> None:
        if fill is not None:
            if len(fill) == 4 and fill[3] < 255:
                self._alpha_blit(pts, fill, False, 0)
            else:
                self.pg.draw.polygon(self.surface, fill[:3], pts)
        if outline is not None:
            self._paint_polyline(pts, outline, width, True, False)

    def _blit_dashes(self, a: tuple[float, float], b: tuple[float, float], color: Color,
                     width: int) -> bool:
        """Blit the dashed segment ``a -> b`` from a sprite drawn once (a ray of an obstacle not
        dragged is the same every frame: one blit instead of its thirty dashes).

        Exact: opaque lines drawn at coordinates shifted by a whole number of pixels, no greater
        than the coordinates (so the subtraction rounds nothing), set the same pixels shifted.
        False (draw it directly) for a translucent colour or a segment near the top left edge."""
        key = (a, b, color, width)
        hit = self._sprites.get(key)
        if hit is None:
            pad = width + 2
            ox, oy = math.floor(min(a[0], b[0])) - pad, math.floor(min(a[1], b[1])) - pad
            if (len(color) == 4 and color[3] < 255) or ox < 0 or oy < 0:
                return False
            size = (math.floor(max(a[0], b[0])) - ox + pad + 1, math.floor(max(a[1], b[1])) - oy + pad + 1)
            sprite = self.pg.Surface(size, self.pg.SRCALPHA)
            for p, q in _dash_list(a, b):
                self.pg.draw.line(sprite, color, (p[0] - ox, p[1] - oy), (q[0] - ox, q[1] - oy), width)
            if len(self._sprites) > 256:
                self._sprites.clear()
            hit = self._sprites[key] = (sprite, (ox, oy))
        self.surface.blit(*hit)
        return True

    def _paint_polyline(self, pts: list[tuple[float, float]], color: Color, width: int,
                        closed: bool, dashed: bool) -> None:
        draw = self.pg.draw
        if dashed:
            seq = pts + [pts[0]] if closed else pts
            if len(seq) == 2 and self._blit_dashes(seq[0], seq[1], color, width):
                return
            for a, b in zip(seq, seq[1:]):
                for p, q in _dash_list(a, b):
                    draw.line(self.surface, color, p, q, width)
            return
        if width <= 1:
            draw.aalines(self.surface, color, closed, pts)
            return
        draw.lines(self.surface, color, closed, pts, width)
        if width >= 3 and len(pts) <= 24:  # round joints so thick bends do not show notches
            for p in pts:
                draw.circle(self.surface, color, p, width / 2 - 0.5)

    def _paint_circle(self, c: tuple[float, float], r: float, fill: Color | None,
                      outline: Color | None, width: int) -> None:
        if fill is not None:
            self.pg.draw.circle(self.surface, fill, c, r)
        if outline is not None:
            self.pg.draw.circle(self.surface, outline, c, r, width)

    def _paint_arrow(self, s: tuple[float, float], e: tuple[float, float], color: Color,
                     width: int) -> None:
        head = arrow_head(s, e)
        if head is None:
            return
        base, left, right = head
        self.pg.draw.line(self.surface, color, s, base, width)
        self.pg.draw.polygon(self.surface, color, [e, left, right])

    def _paint_text(self, p: tuple[float, float], text: str, color: Color, size: int,
                    anchor: str, background: Color | None) -> None:
        key = (text, size, color[:3])
        img = self._texts.get(key)
        if img is None:  # rendering glyphs is a good part of a frame: labels repeat, keep them
            if len(self._texts) > 1024:
                self._texts.clear()
            img = self._texts[key] = self.font(size).render(text, True, color[:3])
        rect = img.get_rect(**{anchor: (round(p[0]), round(p[1]))})
        if background is not None:
            pad = rect.inflate(8, 4)
            self._paint_panel((pad.x, pad.y, pad.w, pad.h), background)
        self.surface.blit(img, rect)

    def _paint_panel(self, rect: tuple[int, int, int, int], color: Color) -> None:
        if len(color) == 4 and color[3] < 255:
            key = (rect[2], rect[3], color)
            layer = self._panels.get(key)
            if layer is None:  # the same boxes come back every frame (labels, info, what-if)
                if len(self._panels) > 256:
                    self._panels.clear()
                layer = self._panels[key] = self.pg.Surface((rect[2], rect[3]), self.pg.SRCALPHA)
                layer.fill(color)
            self.surface.blit(layer, rect[:2])
        else:
            self.pg.draw.rect(self.surface, color[:3], rect)
