"""Cable polylines as the physics reports them, turned into the level's convention (docs/design.md §3).

A snapshot's cable runs from whichever end pymunk built first; the level, the renderer and the
words read a cable from the robot to its anchor.  Kept apart from :mod:`.scene` so that the
playback and the GIF writer can use it without importing pymunk.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from cablebot.core import Point

__all__ = ["robot_first"]


def robot_first(points: Sequence[Point], robot: Point) -> tuple[Point, ...]:
    """A cable polyline oriented from the robot to its anchor (the level's convention)."""
    pts = tuple((float(x), float(y)) for x, y in points)
    if pts and math.dist(pts[-1], robot) < math.dist(pts[0], robot):
        pts = pts[::-1]
    return pts
