"""The rig's edits on the model: winches (anchors) along the walls and task points (§III, §VI).

A winch sits on the room's boundary; its place is the perimeter parameter
(:mod:`cablebot.core.perimeter`).  The anchors stay in their cyclic order along the walls (the
boundary loop c1 -> c2 -> ... follows it, docs/design.md §6): a new one is inserted between the
two it falls between, and a slide never passes a neighbour.  Each edit is one undo step
(:meth:`~cablebot.sandbox.model.editing.SceneEditing.checkpoint`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from cablebot.core import (
    CablebotError,
    Point,
    VisibilityGraph,
    nearest_perimeter_parameter,
    perimeter_point,
    shortest_path,
    snap_to_boundary,
)

from .editing import SceneEditing

__all__ = ["RigEditing"]


def _anticlockwise(points: Sequence[Point], w: float, h: float) -> bool:
    """Are the boundary points listed anticlockwise (their forward gaps go round once)?"""
    ts = [nearest_perimeter_parameter(p, w, h) for p in points]
    n, per = len(ts), 2 * (w + h)
    return sum((ts[(k + 1) % n] - ts[k]) % per for k in range(n)) <= per + 1e-9


class RigEditing(SceneEditing):
    """Anchors and tasks for :class:`~cablebot.sandbox.model.model.Model`."""

    edits: int

    def _straight_cables(self) -> list[list[Point]]:
        raise NotImplementedError  # the Model's

    def add_task(self, p: Sequence[float]) -> None:
        """Add a task point (§VI); tasks do not change the workspaces, only the tour."""
        pt = (float(p[0]), float(p[1]))
        if not self.env.contains_free(pt):
            raise CablebotError(f"task point ({pt[0]:g}, {pt[1]:g}) is not in free space")
        self.checkpoint()
        self.tasks.append(pt)
        self.edits += 1

    def remove_task(self, i: int) -> None:
        self.checkpoint()
        del self.tasks[i]
        self.edits += 1

    def nearest(self, points: Sequence[Point], p: Sequence[float], radius: float) -> int | None:
        best = min(range(len(points)), key=lambda i: math.dist(points[i], p), default=None)
        if best is not None and math.dist(points[best], p) <= radius:
            return best
        return None

    def add_anchor(self, p: Sequence[float]) -> int:
        """Insert a control point at the boundary point nearest ``p``, keeping the cyclic order."""
        w, h = self.env.width, self.env.height
        a = snap_to_boundary(p, w, h)
        if a in self.anchors:
            raise CablebotError(f"there is already an anchor at {a}")
        self.checkpoint()
        i = self._insert_index(nearest_perimeter_parameter(a, w, h))
        self.anchors.insert(i, a)
        if self.robot is not None:
            g = VisibilityGraph(self.env, self.anchors)
            self.cables.insert(i, list(shortest_path(g, self.robot, a).points))
        self._schedule(structural=True)
        return i

    def _insert_index(self, t: float) -> int:
        w, h = self.env.width, self.env.height
        ts = [nearest_perimeter_parameter(a, w, h) for a in self.anchors]
        n = len(ts)
        if n < 2:
            return n
        ccw = sum((ts[(i + 1) % n] - ts[i]) % (2 * (w + h)) for i in range(n)) <= 2 * (w + h) + 1e-9
        for i in range(n):
            lo, hi = ts[i], ts[(i + 1) % n]
            if not ccw:
                lo, hi, t_ = -lo, -hi, -t
            else:
                t_ = t
            if 0 < (t_ - lo) % (2 * (w + h)) < (hi - lo) % (2 * (w + h)):
                return i + 1
        return n

    def set_anchors(self, anchors: Sequence[Sequence[float]]) -> None:
        """Replace every winch at once (a design, see :mod:`cablebot.sandbox.model.design`): points on
        the walls, in order along them; the cables start as the shortest paths to them."""
        w, h = self.env.width, self.env.height
        pts = [(float(a[0]), float(a[1])) for a in anchors]
        if len(pts) < 2:
            raise CablebotError("a robot needs at least two anchors")
        for a in pts:
            if not (0 <= a[0] <= w and 0 <= a[1] <= h and min(a[0], a[1], w - a[0], h - a[1]) == 0):
                raise CablebotError(f"anchor ({a[0]:g}, {a[1]:g}) is not on the walls")
        self.checkpoint()
        self.anchors = pts
        self.cables = self._straight_cables()
        self._schedule(structural=True)

    def remove_anchor(self, i: int) -> None:
        if len(self.anchors) <= 2:
            raise CablebotError("a robot needs at least two anchors")
        self.checkpoint()
        del self.anchors[i]
        if self.cables:
            del self.cables[i]
        self._schedule(structural=True)

    def slide_anchor(self, i: int, p: Sequence[float]) -> bool:
        """Move anchor ``i`` along the boundary towards ``p`` without passing its neighbours."""
        w, h = self.env.width, self.env.height
        a = snap_to_boundary(p, w, h)
        old = self.anchors[i]
        if a == old or a in self.anchors:
            return False
        rest = self.anchors[:i] + self.anchors[i + 1:]
        if len(rest) == 2:  # two others fix no direction: the three must keep theirs
            if _anticlockwise(self.anchors, w, h) != _anticlockwise([*rest[:i], a, *rest[i:]], w, h):
                return False
        else:
            keep = self.anchors
            self.anchors = rest
            j = self._insert_index(nearest_perimeter_parameter(a, w, h)) if len(rest) >= 2 else i
            self.anchors = keep
            if j != i and not (i == 0 and j == len(rest)):
                return False
        self.checkpoint()
        self.anchors[i] = a
        if self.cables:
            self.cables[i] = self.cables[i] + self._along_boundary(old, a)
        self._schedule(structural=True)
        return True

    def _along_boundary(self, a: Point, b: Point) -> list[Point]:
        """The short way from ``a`` to ``b`` along the rectangle (through its corners)."""
        w, h = self.env.width, self.env.height
        ta, tb, per = nearest_perimeter_parameter(a, w, h), nearest_perimeter_parameter(b, w, h), 2 * (w + h)
        fwd = (tb - ta) % per
        sign = 1 if fwd <= per / 2 else -1
        span = fwd if sign > 0 else per - fwd
        corners = [c for c in (w, w + h, 2 * w + h, 0.0)]
        stops = sorted(((c - ta) * sign) % per for c in corners)
        pts = [perimeter_point(ta + sign * s, w, h) for s in stops if 0 < s < span]
        return pts + [b]
