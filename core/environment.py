"""The planar environment: a rectangle ``[0, W] x [0, H]`` with polygonal obstacles (paper §II).

Each obstacle has a stable id (a letter of the h-signature words) and a representative point
``rep`` strictly inside it, from which a ray goes vertically upward to the top (DESIGN §3).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon

from .geometry import FloatArray, Point, as_point, signed_area

__all__ = ["Obstacle", "Environment"]


@dataclass(frozen=True)
class Obstacle:
    """A simple polygon obstacle; ``points`` are stored counter-clockwise."""

    id: str
    points: tuple[Point, ...]
    rep: Point

    @staticmethod
    def make(id: str, points: Sequence[Sequence[float]], rep: Sequence[float]) -> Obstacle:
        pts = tuple(as_point(p) for p in points)
        if signed_area(pts) < 0:
            pts = pts[::-1]
        return Obstacle(id, pts, as_point(rep))

    @cached_property
    def polygon(self) -> Polygon:
        return Polygon(self.points)

    def translated(self, dx: float, dy: float) -> Obstacle:
        return Obstacle(
            self.id,
            tuple((x + dx, y + dy) for x, y in self.points),
            (self.rep[0] + dx, self.rep[1] + dy),
        )


@dataclass(frozen=True)
class Environment:
    """Bounds and obstacles.  Obstacle order fixes the 1-based letter codes used internally."""

    width: float
    height: float
    obstacles: tuple[Obstacle, ...] = field(default=())

    @property
    def ids(self) -> tuple[str, ...]:
        return tuple(o.id for o in self.obstacles)

    @cached_property
    def index(self) -> dict[str, int]:
        """``id -> 0-based index``."""
        return {o.id: i for i, o in enumerate(self.obstacles)}

    @cached_property
    def reps(self) -> FloatArray:
        """``(n, 2)`` array of representative points, in obstacle order."""
        return np.array([o.rep for o in self.obstacles], dtype=float).reshape(-1, 2)

    @cached_property
    def solid(self) -> shapely.Geometry:
        """Union of the obstacles: obstacles sharing an edge form one solid block."""
        return shapely.unary_union([o.polygon for o in self.obstacles])

    def obstacle(self, id: str) -> Obstacle:
        return self.obstacles[self.index[id]]

    def moved(self, offsets: Mapping[str, tuple[float, float]]) -> Environment:
        """The environment with some obstacles translated by ``offsets[id] = (dx, dy)``."""
        obs = tuple(
            o.translated(*offsets[o.id]) if o.id in offsets else o for o in self.obstacles
        )
        return Environment(self.width, self.height, obs)

    def contains_free(self, p: Point) -> bool:
        """True when ``p`` is in the rectangle and not strictly inside an obstacle."""
        return self.why_not_free(p) is None

    def why_not_free(self, p: Point) -> str | None:
        """``None`` for a free point, else why not ("outside the rectangle", "inside obstacle a")."""
        x, y = p
        if not (0 <= x <= self.width and 0 <= y <= self.height):
            return f"outside the rectangle [0, {self.width:g}] x [0, {self.height:g}]"
        if not self.obstacles:
            return None
        pt = shapely.Point(x, y)
        if not self.solid.contains(pt):
            return None
        inside = [o.id for o in self.obstacles if o.polygon.intersects(pt)]
        return "inside obstacle " + " and ".join(inside)
