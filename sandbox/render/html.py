"""The third :class:`~cablebot.sandbox.render.canvas.Canvas` backend: an HTML canvas in the page (docs/design.md §5).

:class:`HtmlCanvas` paints the renderer's calls onto an `ipycanvas <https://ipycanvas.readthedocs.io>`_
``Canvas`` (any object with its drawing methods will do, which is how the tests check the
commands without a browser).  The renderer is unchanged: the same layers, colours and
labels as the pygame window, so what a student drags in the notebook is the picture of the app.
A frame is one batch (:meth:`HtmlCanvas.frame` holds the canvas), so the browser receives one
message per redraw.

Text is the one approximation: the window draws DejaVu Sans at ``em_px(size)`` pixels
(:mod:`cablebot.sandbox.render.fonts`); the page draws the same size in its own font stack
(:data:`~cablebot.sandbox.render.fonts.CSS_FONT_STACK`, JupyterLab's UI fonts), and a label's
background box uses an estimated width (the kernel cannot measure text in the browser).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from .canvas import Canvas, Color, arrow_head
from .fonts import CSS_FONT_STACK, EM_RATIO
from .view import View

__all__ = ["HtmlCanvas", "css"]

FONT_SCALE = EM_RATIO
"""CSS pixels per unit of the renderer's text size (the window's em, :func:`em_px`)."""
CHAR_WIDTH = 0.6
"""Estimated width of a character, in font pixels (for label backgrounds)."""
DASH = [9.0, 6.0]
"""The pygame canvas's dash pattern (9 on, 6 off), in pixels."""

# pygame Rect anchor names -> (textAlign, textBaseline) of the HTML canvas
_ANCHORS = {
    "center": ("center", "middle"), "topleft": ("left", "top"), "midleft": ("left", "middle"),
    "midbottom": ("center", "bottom"), "bottomleft": ("left", "bottom"), "midtop": ("center", "top"),
    "topright": ("right", "top"), "midright": ("right", "middle"), "bottomright": ("right", "bottom"),
}


def css(color: Color) -> str:
    """A CSS colour: ``rgb(r, g, b)`` or ``rgba(r, g, b, a)`` with ``a`` in 0..1.

    >>> css((255, 0, 10)), css((0, 0, 0, 51))
    ('rgb(255, 0, 10)', 'rgba(0, 0, 0, 0.2)')
    """
    if len(color) == 4 and color[3] < 255:
        return f"rgba({color[0]}, {color[1]}, {color[2]}, {round(color[3] / 255, 3):g})"
    return f"rgb({color[0]}, {color[1]}, {color[2]})"


class HtmlCanvas(Canvas):
    """Paints onto an ipycanvas ``Canvas`` (``target``) through the neutral interface."""

    def __init__(self, target: Any, view: View, *, record: bool = False) -> None:
        super().__init__(view, record=record)
        self.target = target
        self._state: dict[str, Any] = {}

    @contextmanager
    def frame(self) -> Iterator[None]:
        """Send everything drawn inside the block to the browser as one message."""
        from ipycanvas import hold_canvas
        from ipycanvas.canvas import _CANVAS_MANAGER

        # Each frame stands alone: commands sent before a page showed the canvas are lost
        # (Voila runs the notebook first), so the batch names its canvas again and sets every
        # style it uses instead of trusting what the browser was last told.
        _CANVAS_MANAGER._current_canvas = None
        self._state = {}
        with hold_canvas():
            yield

    def _set(self, name: str, value: Any) -> None:
        # every attribute write is a command sent to the browser: skip the ones that change nothing
        if self._state.get(name) != value:
            setattr(self.target, name, value)
            self._state[name] = value

    def _dash(self, on: bool) -> None:
        want = DASH if on else []
        if self._state.get("dash") != want:
            self.target.set_line_dash(want)
            self._state["dash"] = want

    def _stroke(self, color: Color, width: float, dashed: bool = False) -> None:
        self._set("stroke_style", css(color))
        self._set("line_width", float(width))
        self._dash(dashed)

    def _paint_clear(self, color: Color) -> None:
        self._set("fill_style", css(color))
        w, h = self.view.size
        self.target.fill_rect(0, 0, w, h)

    def _paint_polygon(self, pts: list[tuple[float, float]], fill: Color | None,
                       outline: Color | None, width: int) -> None:
        if fill is not None:
            self._set("fill_style", css(fill))
            self.target.fill_polygon(pts)
        if outline is not None:
            self._paint_polyline(pts, outline, width, True, False)

    def _paint_polygons(self, polys: list[list[tuple[float, float]]], fill: Color) -> None:
        self._set("fill_style", css(fill))
        for pts in polys:
            self.target.fill_polygon(pts)

    def _paint_polyline(self, pts: list[tuple[float, float]], color: Color, width: int,
                        closed: bool, dashed: bool) -> None:
        self._stroke(color, width, dashed)
        self._set("line_join", "round")
        if closed:
            self.target.stroke_polygon(pts)
        else:
            self.target.stroke_lines(pts)

    def _paint_circle(self, c: tuple[float, float], r: float, fill: Color | None,
                      outline: Color | None, width: int) -> None:
        if fill is not None:
            self._set("fill_style", css(fill))
            self.target.fill_circle(c[0], c[1], r)
        if outline is not None:
            self._stroke(outline, width)
            self.target.stroke_circle(c[0], c[1], r)

    def _paint_arrow(self, s: tuple[float, float], e: tuple[float, float], color: Color,
                     width: int) -> None:
        head = arrow_head(s, e)
        if head is None:
            return
        base, left, right = head
        self._stroke(color, width)
        self.target.stroke_lines([s, base])
        self._set("fill_style", css(color))
        self.target.fill_polygon([e, left, right])

    def _paint_text(self, p: tuple[float, float], text: str, color: Color, size: int,
                    anchor: str, background: Color | None) -> None:
        px = max(8, round(FONT_SCALE * size))
        align, baseline = _ANCHORS.get(anchor, ("center", "middle"))
        if background is not None:
            w, h = CHAR_WIDTH * px * len(text) + 8, px + 4
            x0 = {"left": p[0] - 4, "center": p[0] - w / 2, "right": p[0] - w + 4}[align]
            y0 = {"top": p[1] - 2, "middle": p[1] - h / 2, "bottom": p[1] - h + 2}[baseline]
            self._paint_panel((round(x0), round(y0), round(w), round(h)), background)
        self._set("font", f"{px}px {CSS_FONT_STACK}")
        self._set("text_align", align)
        self._set("text_baseline", baseline)
        self._set("fill_style", css(color))
        self.target.fill_text(text, p[0], p[1])

    def _paint_panel(self, rect: tuple[int, int, int, int], color: Color) -> None:
        self._set("fill_style", css(color))
        self.target.fill_rect(*rect)
