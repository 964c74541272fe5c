"""The planar environment: a rectangle ``[0, W] x [0, H]`` with polygonal obstacles (paper §II).

Each obstacle has a stable id (a letter of the h-signature words) and a representative point
``rep`` strictly inside it, from which a ray goes vertically upward to the top (docs/design.md §3).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon

from .contacts import blocking_rings, passes_pinch, pinch_points, sealed_solid
from .geometry import FloatArray, Point, as_point, signed_area

__all__ = ["Obstacle", "Environment"]


@dataclass(frozen=True)
class Obstacle:
    """A simple polygon obstacle; ``points`` are stored counter-clockwise.

    ``id`` is its letter in the h-signature words, ``rep`` its representative point (strictly
    inside), from which its ray goes up.

    Parameters
    ----------
    id : str
        Its letter in the h-signature words (an identifier).
    points : tuple of (float, float)
        The polygon's corners, counter-clockwise (:meth:`make` orders them; the constructor keeps them as given).
    rep : (float, float)
        The representative point, strictly inside, from which the obstacle's ray goes vertically up.

    Examples
    --------
    >>> from cablebot.core import Obstacle
    >>> o = Obstacle.make("a", [(4, 4), (4, 6), (6, 6), (6, 4)], (5, 5))  # given clockwise
    >>> o.points, o.polygon.area
    (((6.0, 4.0), (6.0, 6.0), (4.0, 6.0), (4.0, 4.0)), 4.0)
    >>> o.translated(1, 0).rep
    (6.0, 5.0)
    """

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
    """Bounds and obstacles.  Obstacle order fixes the 1-based letter codes used internally.

    Parameters
    ----------
    width : float
        The room's width (level units): the rectangle is ``[0, width] x [0, height]``.
    height : float
        The room's height (level units).
    obstacles : tuple of Obstacle
        The obstacles (§II); their order fixes the letter codes.

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> env.ids, env.contains_free((2, 2)), env.why_not_free((5, 5)), env.why_not_free((11, 5))
    (('a',), True, 'inside obstacle a', 'outside the rectangle [0, 10] x [0, 10]')
    >>> env.moved({"a": (2, 0)}).obstacle("a").rep
    (7.0, 5.0)
    """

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

    @cached_property
    def sealed(self) -> shapely.Geometry:
        """The solid that blocks motion: obstacles, and the walls they touch (docs/design.md §3)."""
        return sealed_solid(self.width, self.height, [o.polygon for o in self.obstacles], self.solid)

    @cached_property
    def blocking_rings(self) -> list[FloatArray]:
        """Boundary walks of :attr:`sealed`, solid on the left, re-joined at the pinches.

        See :mod:`cablebot.core.contacts`; the visibility graph is built on these rings.
        """
        return blocking_rings(self.width, self.height, [o.polygon for o in self.obstacles], self.sealed)

    @cached_property
    def joined(self) -> bool:
        """Do some obstacles touch each other or a wall?  Only then can a word name no path
        (:mod:`cablebot.core.realizability`)."""
        if any(o.polygon.bounds[0] <= 0 or o.polygon.bounds[1] <= 0 or o.polygon.bounds[2] >= self.width
               or o.polygon.bounds[3] >= self.height for o in self.obstacles):
            return True
        return len(shapely.get_parts(self.solid)) < len(self.obstacles) or bool(self.pinches)

    @cached_property
    def pinches(self) -> frozenset[Point]:
        """Points where solids touch at a single point (contacts no path passes through)."""
        return frozenset(as_point(p) for p in pinch_points(self.blocking_rings).tolist())

    def passes_contact(self, p: Point, q: Point) -> bool:
        """Does the segment ``pq`` pass through a pinch between two solids (docs/design.md §3)?"""
        t = (q[0] - p[0], q[1] - p[1])
        for x in self.pinches:
            on_line = t[0] * (x[1] - p[1]) - t[1] * (x[0] - p[0]) == 0
            along = (x[0] - p[0]) * t[0] + (x[1] - p[1]) * t[1]
            if on_line and 0 < along < t[0] * t[0] + t[1] * t[1]:
                if passes_pinch(self.blocking_rings, x, t):
                    return True
        return False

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
        """``None`` for a free point, else why not ("outside the rectangle", "inside obstacle a",
        "on the contact of obstacle a and the wall": contacts are solid, docs/design.md §3)."""
        x, y = p
        if not (0 <= x <= self.width and 0 <= y <= self.height):
            return f"outside the rectangle [0, {self.width:g}] x [0, {self.height:g}]"
        if not self.obstacles:
            return None
        pt = shapely.Point(x, y)
        if self.solid.contains(pt):
            inside = [o.id for o in self.obstacles if o.polygon.intersects(pt)]
            return "inside obstacle " + " and ".join(inside)
        if p in self.pinches or (self.sealed is not self.solid and self.sealed.contains(pt)):
            return "on the contact of " + " and ".join(self.touching(p))
        return None

    @cached_property
    def free_regions(self) -> list[Polygon]:
        """The connected parts of the free space; more than one when contacts seal a pocket."""
        free = shapely.box(0, 0, self.width, self.height).difference(self.sealed)
        parts = list(getattr(free, "geoms", [free]))
        return [q for q in parts if isinstance(q, Polygon) and not q.is_empty]

    def region_of(self, p: Point) -> int | None:
        """Index in :attr:`free_regions` of the part holding the free point ``p``."""
        pt = shapely.Point(p)
        hits = [i for i, q in enumerate(self.free_regions) if q.covers(pt)]
        return hits[0] if len(hits) == 1 else None

    def sealing(self, region: int) -> list[str]:
        """Names of the solids that bound free region ``region`` (obstacle ids, "the wall")."""
        ring = self.free_regions[region].exterior
        names = [f"obstacle {o.id}" for o in self.obstacles if o.polygon.intersection(ring).length > 0]
        x0, y0, x1, y1 = ring.bounds
        if x0 <= 0 or y0 <= 0 or x1 >= self.width or y1 >= self.height:
            names.append("the wall")
        return names

    def touching(self, p: Point) -> list[str]:
        """Names of the solids whose boundary holds ``p``: obstacle ids, and "the wall"."""
        pt = shapely.Point(p)
        names = [f"obstacle {o.id}" for o in self.obstacles if o.polygon.intersects(pt)]
        if p[0] in (0, self.width) or p[1] in (0, self.height):
            names.append("the wall")
        return names
