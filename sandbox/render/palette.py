"""The sandbox's colours, one table for every canvas (docs/design.md §5).

Obstacles and cables cycle through their own palettes (obstacle ``i`` and cable ``b_i`` keep their
colour in the window, the notebook, screenshots and GIFs); the tour is black, which no cable is.
"""

from __future__ import annotations

from .canvas import Color

__all__ = ["over_white", "obstacle_color"]

BACKGROUND: Color = (250, 250, 246)
BOUNDS: Color = (60, 60, 60)
INK: Color = (25, 25, 30)
MUTED: Color = (110, 110, 120)
OBSTACLE_COLORS: tuple[Color, ...] = (
    (214, 96, 77), (67, 147, 195), (90, 170, 90), (200, 150, 40), (150, 100, 190),
    (60, 170, 170), (190, 90, 150), (120, 120, 70),
)
CABLE_COLORS: tuple[Color, ...] = (
    (200, 30, 30), (30, 90, 200), (20, 140, 60), (170, 60, 170), (220, 120, 0), (0, 140, 150),
)
WORKSPACE_FILL: Color = (120, 180, 255, 40)
WORKSPACE_EDGE: Color = (120, 160, 210)
HIGHLIGHT_FILL: Color = (255, 205, 60, 95)
HIGHLIGHT_EDGE: Color = (200, 130, 0)
GRAPH: Color = (170, 175, 190)
TOUR: Color = (25, 25, 30)
"""The tour is black (dashed, with arrows): no cable has that colour."""
ROBOT: Color = (20, 20, 20)
TASK: Color = (0, 150, 110)
TASK_DONE: Color = (150, 150, 155)
FORCE: Color = (230, 60, 140)
INFO_BG: Color = (255, 255, 255, 215)
LESSON_INK: Color = (150, 80, 0)
"""The lesson panel's feedback lines."""


def obstacle_color(i: int) -> Color:
    """Obstacle ``i``'s colour (the palette repeats after eight)."""
    return OBSTACLE_COLORS[i % len(OBSTACLE_COLORS)]


def over_white(color: Color) -> Color:
    """The opaque colour a translucent one shows over white."""
    if len(color) < 4:
        return color
    k = color[3] / 255
    return tuple(round(k * v + (1 - k) * 255) for v in color[:3])  # type: ignore[return-value]
