"""The world-to-screen transform: the one place where y flips (docs/design.md §3, §5).

The planner works with y up in the level's units (the paper's 200 x 200 environment); pygame
surfaces have y down in pixels.  A :class:`View` fits the environment rectangle into a window
with a margin, keeps the aspect ratio, and converts both ways.  Everything else in the sandbox
draws in world coordinates and lets the canvas call :meth:`View.to_screen`.

>>> v = View(200, 200, (800, 800), margin=40)
>>> v.to_screen((0, 0)), v.to_screen((200, 200))
((40.0, 760.0), (760.0, 40.0))
>>> v.to_world(v.to_screen((12.5, 80)))
(12.5, 80.0)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

__all__ = ["View"]


@dataclass(frozen=True)
class View:
    """Fit the world rectangle ``[0, width] x [0, height]`` into a ``size`` pixel surface.

    ``top`` reserves pixels above the drawing (for a title line), ``bottom`` below it (for the
    status line); the world is centred in what is left, at a uniform scale.
    """

    width: float
    height: float
    size: tuple[int, int] = (800, 800)
    margin: int = 40
    top: int = 0
    bottom: int = 0
    scale: float = field(init=False)
    origin: tuple[float, float] = field(init=False)

    def __post_init__(self) -> None:
        w, h = self.size
        avail_w = w - 2 * self.margin
        avail_h = h - 2 * self.margin - self.top - self.bottom
        scale = max(1e-9, min(avail_w / self.width, avail_h / self.height))
        ox = (w - scale * self.width) / 2
        oy = self.top + self.margin + (avail_h - scale * self.height) / 2 + scale * self.height
        object.__setattr__(self, "scale", scale)
        object.__setattr__(self, "origin", (ox, oy))

    def to_screen(self, p: Sequence[float]) -> tuple[float, float]:
        """World ``(x, y)`` (y up) to screen pixels (y down)."""
        return (self.origin[0] + self.scale * float(p[0]), self.origin[1] - self.scale * float(p[1]))

    def to_world(self, s: Sequence[float]) -> tuple[float, float]:
        """Screen pixels back to world coordinates."""
        return ((float(s[0]) - self.origin[0]) / self.scale, (self.origin[1] - float(s[1])) / self.scale)

    def length(self, d: float) -> float:
        """A world distance in pixels."""
        return d * self.scale

    def contains_screen(self, s: Sequence[float], slack: float = 0.0) -> bool:
        """Is the screen point over the world rectangle (give or take ``slack`` pixels)?"""
        x, y = self.to_world(s)
        k = slack / self.scale
        return -k <= x <= self.width + k and -k <= y <= self.height + k
