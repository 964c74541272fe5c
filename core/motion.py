"""Moving inside a workspace: paths (paper §V-A, Fig. 12) and cables while moving (§V-B, Fig. 13).

A workspace is the region enclosed by a valid boundary: the loop ``c1 -> c2 -> ... -> cn -> c1``
of shortest paths between neighbouring anchors, closed: where two paths run out to their anchor
and straight back (a *spike*, :func:`spikes`) the winch and its segments belong to it too
(:func:`workspace_region`).  The region is simply connected and holds no obstacle, so every
path inside it between two points lies in one homotopy class.  §V-A reads that class off the
boundary: from a point ``p`` go vertically up to the boundary (its *alternative point* ``p'``;
a vertical segment crosses no ray, docs/design.md §3), so the class of a path from ``s`` to ``g`` is the
word of the boundary walk from ``s'`` to ``g'``.  The whole loop's word is empty (Proposition 1),
so walking either way round gives the same word.  The shortest path in that class,
``P(s, g, h(s' g'))``, is the shortest path inside the workspace.

Cables use the same rule with ``s = c_i`` (an anchor, on the boundary) and ``g`` the robot.  Along
a motion sampled in time, each cable's length and its velocity by the paper's formula, with the
*temporary control point* (the cable's bend nearest the robot) in place of the anchor.

For the same reason the shortest paths inside a workspace can be computed without words: the
visibility graph restricted to the workspace (:func:`workspace_graph`, also the tour's graph, §VI)
and :class:`CableTracker` (Dijkstra trees from the anchors) give the same cables several times
faster; the tests check the two against each other and against a polygon-only oracle.

>>> from cablebot.core.environment import Environment, Obstacle
>>> from cablebot.core.search import shortest_in_class
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 1), (6, 1), (5, 2)], (5, 1.5)),))
>>> anchors = [(0, 0), (0, 10), (10, 10), (10, 0)]
>>> g = VisibilityGraph(env, anchors)
>>> words = ["", "a^-1", "", "a"]  # the bottom side passes over the obstacle
>>> paths = tuple(shortest_in_class(g, anchors[i], anchors[(i + 1) % 4], w) for i, w in enumerate(words))
>>> ws = WorkspaceMotion(env, paths)
>>> str(ws.class_between((2, 5), (8, 5)))
'a^-1'
>>> p = ws.path((2, 5), (8, 5)); round(p.length, 6), p.points
(6.0, ((2.0, 5.0), (8.0, 5.0)))
>>> c = ws.cable(3, (2, 1)); str(c.word), round(c.length, 4), c.points  # wraps the apex
('a', 8.5474, ((10.0, 0.0), (5.0, 2.0), (2.0, 1.0)))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np
import numpy.typing as npt
import shapely

from .boundary import boundary_ring, loop_region
from .environment import Environment
from .errors import CablebotError, NoPathError
from .freegroup import Word, reduce_codes
from .geometry import Point, as_point
from .homotopy import polyline_codes, segment_codes
from .search import HomotopyPath, shortest_in_class
from .visibility import VisibilityGraph
from .workspace_graph import OutsideWorkspaceError, WorkspaceGraph, dijkstra_tree, workspace_graph

__all__ = [
    "BoundaryLike", "CableState", "Sample", "RingPosition", "WorkspaceMotion", "OutsideWorkspaceError",
    "CableTracker", "WorkspaceGraph", "workspace_graph", "anchor_positions",
    "sample_motion", "cable_velocity", "TOLERANCE", "spikes", "workspace_region",
]

Array = npt.NDArray[np.float64]

TOLERANCE = 1e-7
"""Relative tolerance (times the environment's size) for "inside the workspace" tests."""


class BoundaryLike(Protocol):
    """What this module needs of a workspace boundary (``core.boundary.Boundary``)."""

    @property
    def paths(self) -> tuple[HomotopyPath, ...]: ...


@dataclass(frozen=True)
class CableState:
    """One cable at one instant (§V-B).

    ``points`` run from the robot to the anchor, and so does ``word`` (its h-signature,
    docs/design.md §3: every word reads in the direction of its points); ``control_point`` is ``points[1]``, the bend
    nearest the robot (the anchor itself when the cable is straight).  ``velocity`` is the
    paper's ``v_c``: the projection of the robot's velocity on the direction from the robot to
    the control point, positive when the cable is reeled in, so ``d length / dt = -velocity``.

    Parameters
    ----------
    anchor : int
        The cable's index, which is its anchor's (0-based: people read ``b{anchor + 1}``).
    points : tuple of (float, float)
        The cable's polyline, robot -> anchor.
    length : float
        The cable's length (level units).
    velocity : float
        The paper's reel-in velocity ``v_c`` (level units per second), positive when the cable shortens.
    control_point : (float, float)
        The temporary control point: ``points[1]``, the bend nearest the robot (or the anchor).
    word : Word
        The cable's h-signature, robot -> anchor (default the empty word).

    Examples
    --------
    >>> from cablebot.core import WorkspaceMotion, boundary_from_cables, load_level
    >>> lv = load_level("paper-fig7")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> c = ws.cables_at(lv.robot, velocity=(1, 0))[3]  # the robot moves right, towards g's corner
    >>> str(c.word), round(c.length, 3), c.control_point, round(c.velocity, 3), round(c.length_rate, 3)
    ('g^-1', 152.425, (160.0, 20.0), 0.928, -0.928)
    """

    anchor: int
    points: tuple[Point, ...]
    length: float
    velocity: float
    control_point: Point
    word: Word = Word()

    @property
    def length_rate(self) -> float:
        """``d length / dt`` (the opposite of the paper's reel-in velocity)."""
        return -self.velocity


@dataclass(frozen=True)
class Sample:
    """The robot and all cables at time ``t``.

    Parameters
    ----------
    t : float
        Seconds since the motion started.
    robot : (float, float)
        The robot's position at ``t``.
    cables : tuple of CableState
        Every cable at ``t``, in anchor order.

    Examples
    --------
    >>> from cablebot.core import WorkspaceMotion, boundary_from_cables, load_level
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> for s in ws.samples([(40, 40), (160, 40)], speed=60.0, dt=1.0):
    ...     print(s.t, s.robot, [round(c.length, 1) for c in s.cables])
    0.0 (40.0, 40.0) [56.6, 164.9, 233.7, 164.9]
    1.0 (100.0, 40.0) [107.7, 188.7, 188.7, 107.7]
    2.0 (160.0, 40.0) [164.9, 233.7, 164.9, 56.6]
    """

    t: float
    robot: Point
    cables: tuple[CableState, ...]


@dataclass(frozen=True)
class RingPosition:
    """A point on the boundary loop: on edge ``edge`` (``ring[edge] -> ring[edge + 1]``)."""

    edge: int
    t: float
    point: Point


def anchor_positions(paths: Sequence[HomotopyPath]) -> tuple[int, ...]:
    """Index in the boundary ring (:func:`cablebot.core.boundary.boundary_ring`) of each anchor.

    >>> from cablebot.core.search import HomotopyPath
    >>> P = lambda *pts: HomotopyPath(Word(), 0.0, pts, ())
    >>> anchor_positions([P((0, 0), (0, 1)), P((0, 1), (1, 1), (1, 0)), P((1, 0), (0, 0))])
    (0, 1, 3)
    """
    out, k = [], 0
    for p in paths:
        out.append(k)
        k += len(p.points) - 1
    return tuple(out)


def spikes(ring: Sequence[Point]) -> list[tuple[Point, ...]]:
    """The loop's spikes: runs out to a vertex and straight back along the same segments (§V).

    Where a boundary path ends by running out to its anchor and the next one leaves by the same
    segments, the loop reverses at the anchor and encloses nothing there.  Each spike is given
    from its tip (the anchor) to the vertex where the loop parts again; ``loop_region`` leaves it
    out (it has no area), yet it is where the cables lie.

    >>> spikes([(0, 0), (4, 0), (4, 4), (2, 6), (0, 8), (2, 6), (0, 4)])
    [((0, 8), (2, 6))]
    """
    n = len(ring)
    out = []
    for k in range(n):
        run = [ring[k]]
        while len(run) < n // 2 + 1 and ring[(k - len(run)) % n] == ring[(k + len(run)) % n]:
            run.append(ring[(k + len(run)) % n])
        if len(run) > 1:
            out.append(tuple(run))
    return out


def workspace_region(ring: Sequence[Point], faces: shapely.Geometry | None = None) -> shapely.Geometry:
    """The closed workspace the loop ``ring`` bounds: its faces and its spikes (§V-A).

    ``faces`` is the enclosed region (:func:`cablebot.core.boundary.loop_region`, computed when
    omitted).  A winch is on the boundary, so never outside the workspace, even at the tip of a
    spike; the segments out to it are where its cable runs, so they belong to the workspace too.
    A segment joining two faces of a pinched loop is no spike and stays out: the faces stay
    apart (``Boundary.connected``).
    """
    region = loop_region(ring) if faces is None else faces
    lines = [shapely.LineString(s) for s in spikes(ring)]
    return shapely.unary_union([region, *lines]) if lines else region


def cable_velocity(robot: Point, control: Point, velocity: Point) -> float:
    """The paper's §V-B formula: ``v_c = ((c - r) . v_r) / |c - r|`` (0 when ``c == r``).

    >>> cable_velocity((0, 0), (3, 4), (5, 0))
    3.0
    """
    dx, dy = control[0] - robot[0], control[1] - robot[1]
    d = math.hypot(dx, dy)
    return 0.0 if d == 0 else (dx * velocity[0] + dy * velocity[1]) / d


def sample_motion(points: Sequence[Point], speed: float, dt: float) -> list[tuple[float, Point, Point]]:
    """``(t, position, velocity)`` at ``t = 0, dt, 2 dt, ...`` and at the arrival time.

    The robot moves at constant ``speed`` along the polyline and stops at its end (velocity 0
    there).  At a bend the velocity is that of the segment being entered.

    Parameters
    ----------
    points : sequence of (float, float)
        The polyline to follow.
    speed : float
        Units per second.
    dt : float
        Seconds between samples.

    Returns
    -------
    list of (float, Point, Point)
        Time, position and velocity of each sample.

    Raises
    ------
    CablebotError
        ``speed`` or ``dt`` is not positive.

    Examples
    --------
    >>> [(t, p) for t, p, _ in sample_motion([(0, 0), (2, 0)], 1.0, 0.75)]
    [(0.0, (0.0, 0.0)), (0.75, (0.75, 0.0)), (1.5, (1.5, 0.0)), (2.0, (2.0, 0.0))]
    """
    if not (speed > 0 and dt > 0):
        raise CablebotError(f"speed and time step must be positive, got speed={speed}, dt={dt}")
    pts = [as_point(p) for p in points]
    segs = [(pts[i], pts[i + 1], math.dist(pts[i], pts[i + 1])) for i in range(len(pts) - 1)]
    segs = [s for s in segs if s[2] > 0]
    total = sum(s[2] for s in segs)
    arrival = total / speed
    n = int(math.floor(arrival / dt + 1e-9))
    times = [k * dt for k in range(n + 1)]
    if arrival - times[-1] > 1e-9 * max(1.0, arrival):
        times.append(arrival)
    out: list[tuple[float, Point, Point]] = []
    k, before = 0, 0.0  # current segment and the arc length before it
    for t in times:
        s = min(t * speed, total)
        while k < len(segs) - 1 and s >= before + segs[k][2]:
            before += segs[k][2]
            k += 1
        if not segs or t >= arrival:
            out.append((t, pts[-1], (0.0, 0.0)))
            continue
        (ax, ay), (bx, by), ln = segs[k]
        u = (s - before) / ln
        vel = (speed * (bx - ax) / ln, speed * (by - ay) / ln)
        out.append((t, (ax + u * (bx - ax), ay + u * (by - ay)), vel))
    return out


class WorkspaceMotion:
    """Paths and cables inside one workspace (§V).

    ``paths[i]`` is the boundary path from anchor ``i`` to anchor ``i + 1`` (a
    ``core.workspace.Boundary``'s ``paths``).  ``graph`` is the environment's visibility graph
    (built with the anchors when omitted); query points are added to it only temporarily.
    ``self.polygon`` is the closed workspace, :func:`workspace_region`: the enclosed faces (the
    ``polygon`` argument, computed when omitted) and the spikes out to anchors.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    paths : sequence of HomotopyPath
        The boundary: ``paths[i]`` runs from anchor ``i`` to anchor ``i + 1`` (mod n, from 0).
    graph : VisibilityGraph or None
        The environment's visibility graph, with the anchors among its vertices (built when None).
    polygon : shapely.Geometry or None
        The region the boundary encloses, without the spikes (computed from ``paths`` when None).

    Raises
    ------
    NoPathError
        ``graph`` is omitted and an anchor is not a free point of ``env``.

    Examples
    --------
    >>> from cablebot.core import WorkspaceMotion, boundary_from_cables, load_level
    >>> lv = load_level("paper-fig7")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> ws.contains(lv.robot), ws.contains((150, 180)), ws.contains((150, 80))
    (True, True, False)
    >>> [str(w) for w in ws.cable_words(lv.robot)]  # anchor -> robot
    ['(empty)', 'a^-1', 'g b', 'g']
    >>> p = ws.path((30, 60), (150, 180))  # up between a and b, round b's corners
    >>> str(p.word), round(p.length, 3), p.points
    ('b^-1 g^-1', 172.105, ((30.0, 60.0), (65.0, 110.0), (85.0, 135.0), (150.0, 180.0)))
    """

    def __init__(
        self,
        env: Environment,
        paths: Sequence[HomotopyPath],
        graph: VisibilityGraph | None = None,
        polygon: shapely.Geometry | None = None,
    ) -> None:
        self.env = env
        self.paths = tuple(paths)
        self.anchors: tuple[Point, ...] = tuple(p.points[0] for p in self.paths)
        self.ring, self.anchor_ring = boundary_ring(self.paths), anchor_positions(self.paths)
        self.polygon = workspace_region(self.ring, polygon)
        self.graph = graph if graph is not None else VisibilityGraph(env, self.anchors)
        self.tolerance = TOLERANCE * max(env.width, env.height)

    @classmethod
    def of(cls, env: Environment, boundary: BoundaryLike, graph: VisibilityGraph | None = None) -> WorkspaceMotion:
        """For a ``Boundary`` (its ``paths``, and its ``polygon`` when it has one)."""
        return cls(env, boundary.paths, graph, polygon=getattr(boundary, "polygon", None))

    # ------------------------------------------------------------------ the boundary
    def contains(self, p: Sequence[float]) -> bool:
        """Is ``p`` in the closed workspace (within the tolerance)?"""
        return bool(self.polygon.distance(shapely.Point(p[0], p[1])) <= self.tolerance)

    def require_inside(self, what: str, p: Sequence[float]) -> Point:
        pt = as_point(p)
        if not self.contains(pt):
            raise OutsideWorkspaceError(f"{what} ({pt[0]:g}, {pt[1]:g}) is outside the workspace")
        return pt

    def alternative_point(self, p: Sequence[float], *, below: bool = False) -> RingPosition:
        """The boundary point directly above ``p`` (or below), ``p'`` (``p''``) of Fig. 12."""
        px, py = as_point(p)
        sign = -1.0 if below else 1.0
        best: RingPosition | None = None
        n = len(self.ring)
        for k in range(n):
            (ax, ay), (bx, by) = self.ring[k], self.ring[(k + 1) % n]
            if ax == bx:
                if ax != px:
                    continue
                lo, hi = (ay, by) if sign * ay <= sign * by else (by, ay)  # lo: nearest end from p
                if sign * (hi - py) < -self.tolerance:
                    continue
                y = lo if sign * (lo - py) >= 0 else py
                t = 0.0 if by == ay else (y - ay) / (by - ay)
            elif min(ax, bx) <= px <= max(ax, bx):
                t = (px - ax) / (bx - ax)
                y = ay + t * (by - ay)
                if sign * (y - py) < -self.tolerance:
                    continue
            else:
                continue
            if best is None or sign * (y - best.point[1]) < 0:
                best = RingPosition(k, t, (px, y))
        if best is None:
            raise OutsideWorkspaceError(f"({px:g}, {py:g}) has no boundary point {'below' if below else 'above'} it")
        return best

    def walk(self, a: RingPosition, b: RingPosition) -> list[Point]:
        """The boundary polyline from ``a`` forward (in anchor order) to ``b``."""
        n = len(self.ring)
        if a.edge == b.edge and a.t <= b.t:
            return [a.point, b.point]
        pts = [a.point]
        k = a.edge
        while True:
            k = (k + 1) % n
            pts.append(self.ring[k])
            if k == b.edge:
                break
        pts.append(b.point)
        return pts

    def anchor_position(self, i: int) -> RingPosition:
        k = self.anchor_ring[i]
        return RingPosition(k, 0.0, self.ring[k])

    def walk_word(self, a: RingPosition, b: RingPosition) -> Word:
        """h-signature of the boundary walk from ``a`` to ``b``."""
        return Word.from_codes(polyline_codes(self.walk(a, b), self.env.reps), self.env.ids)

    # ------------------------------------------------------------------ §V-A
    def class_between(self, start: Sequence[float], goal: Sequence[float], *, below: bool = False) -> Word:
        """The goal word ``h(s' g')`` for paths inside the workspace from ``start`` to ``goal``."""
        s = self.require_inside("start", start)
        g = self.require_inside("goal", goal)
        return self.walk_word(self.alternative_point(s, below=below), self.alternative_point(g, below=below))

    def path(self, start: Sequence[float], goal: Sequence[float]) -> HomotopyPath:
        """The shortest path inside the workspace: ``P(s, g, h(s' g'))`` (§V-A)."""
        word = self.class_between(start, goal)
        s, g = as_point(start), as_point(goal)
        if s == g:
            return HomotopyPath(word, 0.0, (s,), ())
        return shortest_in_class(self.graph, s, g, word)

    # ------------------------------------------------------------------ §V-B
    def cable_word(self, i: int, robot: Sequence[float], above: RingPosition | None = None) -> Word:
        """The class of cable ``i``: the boundary walk from anchor ``i`` to the robot's ``r'``."""
        r = self.require_inside("robot", robot)
        return self.walk_word(self.anchor_position(i), above or self.alternative_point(r))

    def cable_words(self, robot: Sequence[float]) -> list[Word]:
        """Every cable's class from one walk round the boundary (Fig. 13).

        From the robot's ``r'`` the walk meets the anchors one after another; the word up to
        anchor ``i`` is ``h(r' c_i)``, and cable ``i`` runs the other way: ``h(c_i r') = h(r' c_i)^-1``.
        """
        r = self.require_inside("robot", robot)
        above = self.alternative_point(r)
        n = len(self.ring)
        pts = [above.point]
        codes: list[int] = []
        prefix: dict[int, tuple[int, ...]] = {}
        k = above.edge
        for _ in range(n):
            k = (k + 1) % n
            codes.extend(segment_codes(pts[-1], self.ring[k], self.env.reps))
            pts.append(self.ring[k])
            prefix[k] = reduce_codes(codes)
        if above.t == 0.0:  # r' is the ring vertex itself: its anchor needs no walk
            prefix[above.edge] = ()
        return [
            Word.from_codes(prefix[k], self.env.ids).inverse() for k in self.anchor_ring
        ]

    def cable(self, i: int, robot: Sequence[float]) -> HomotopyPath:
        """Cable ``i``'s configuration: the shortest path in its class from anchor ``i`` to the robot."""
        return self.cables(robot, [i])[0]

    def cables(self, robot: Sequence[float], which: Sequence[int] | None = None) -> list[HomotopyPath]:
        """Configurations of the cables ``which`` (all by default), anchor to robot (§V-B).

        The robot is added to the visibility graph once and every cable is searched to it.
        """
        r = self.require_inside("robot", robot)
        ids = range(len(self.anchors)) if which is None else which
        every = self.cable_words(r)
        words = [every[i] for i in ids]
        g = self.graph
        n = len(g)
        try:
            rv = g.add_point(r)
            out = []
            for i, word in zip(ids, words, strict=True):
                c = self.anchors[i]
                if c == r:
                    out.append(HomotopyPath(word, 0.0, (c, r), ()))
                    continue
                vid = g.find(c)
                if vid is None:
                    raise NoPathError(f"anchor c{i + 1} {c} is not a vertex of the visibility graph")
                out.append(shortest_in_class(g, vid, rv, word))
            return out
        finally:
            g.truncate(max(n, g.n_fixed))

    @cached_property
    def tracker(self) -> CableTracker:
        """The fast cable solver for this workspace (built on first use)."""
        return CableTracker(self)

    def cables_at(
        self, robot: Sequence[float], velocity: Sequence[float] = (0.0, 0.0), *, fast: bool = False
    ) -> tuple[CableState, ...]:
        """Every cable's state with the robot at ``robot`` moving at ``velocity`` (§V-B).

        ``fast=False`` follows the paper (class from the boundary walk, then the h-augmented
        search); ``fast=True`` uses :class:`CableTracker`, which gives the same cables.
        """
        r = as_point(robot)
        v = as_point(velocity)
        out = []
        for i, p in enumerate(self.tracker.cables(r) if fast else self.cables(r)):
            pts = tuple(reversed(p.points))
            control = pts[1]
            word = p.word.inverse()  # the search ran anchor -> robot; the cable reads robot -> anchor
            out.append(CableState(i, pts, p.length, cable_velocity(r, control, v), control, word))
        return tuple(out)

    def samples(self, points: Sequence[Point], speed: float, dt: float, *, fast: bool = True) -> tuple[Sample, ...]:
        """The motion along ``points`` sampled every ``dt`` at ``speed``, with all cables."""
        return tuple(
            Sample(t, r, self.cables_at(r, v, fast=fast)) for t, r, v in sample_motion(points, speed, dt)
        )


class CableTracker:
    """Fast exact cables for a moving robot: shortest paths inside the workspace polygon.

    Inside a workspace the shortest path in a cable's class (§V-B) is the shortest path inside
    the workspace (module docstring), so Dijkstra trees from every anchor over the in-workspace
    graph (:func:`workspace_graph`) give each cable as ``min_v d_i(v) + |v r|`` over the
    vertices ``v`` that the robot sees inside the workspace.  One vectorised ``covers`` test per
    robot position replaces a graph insertion and one h-augmented search per cable; the tests
    check that both give the same cables.

    Parameters
    ----------
    motion : WorkspaceMotion
        The workspace: its polygon, anchors and tolerance give the in-workspace graph.

    Raises
    ------
    OutsideWorkspaceError
        An anchor lies outside the workspace's closed region.

    Examples
    --------
    >>> from cablebot.core import CableTracker, WorkspaceMotion, boundary_from_cables, load_level
    >>> lv = load_level("paper-fig7")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> cables = CableTracker(ws).cables(lv.robot)  # anchor -> robot, as WorkspaceMotion.cables
    >>> [(str(c.word), round(c.length, 3)) for c in cables]
    [('(empty)', 84.853), ('a^-1', 161.55), ('g b', 214.363), ('g', 152.425)]
    >>> cables[2].points
    ((200.0, 200.0), (85.0, 135.0), (65.0, 110.0), (60.0, 60.0))
    """

    def __init__(self, motion: WorkspaceMotion) -> None:
        self.motion = motion
        env = motion.env
        wg = workspace_graph(env, motion.polygon, motion.anchors, graph=VisibilityGraph(env))
        self.points = np.asarray(wg.points, float).reshape(-1, 2)
        self.trees = [dijkstra_tree(wg.adjacency, q) for q in wg.query]
        self.dist = [np.asarray(d, float) for d, _ in self.trees]
        self.grown = motion.polygon.buffer(motion.tolerance)
        shapely.prepare(self.grown)

    def cables(self, robot: Sequence[float]) -> list[HomotopyPath]:
        """Every cable, anchor to robot, as in :meth:`WorkspaceMotion.cables`."""
        r = self.motion.require_inside("robot", robot)
        pts = self.points
        gap = np.hypot(pts[:, 0] - r[0], pts[:, 1] - r[1])
        segs = shapely.linestrings(np.stack([np.broadcast_to(np.asarray(r), pts.shape), pts], axis=1))
        seen = shapely.covers(self.grown, segs) | (gap == 0)
        out = []
        for i, (dist, pred) in enumerate(zip(self.dist, (p for _, p in self.trees), strict=True)):
            total = np.where(seen, dist + gap, math.inf)
            v = int(np.argmin(total))
            if math.isinf(total[v]):
                raise NoPathError(f"cable b{i + 1}: the robot at {r} sees no vertex of the workspace")
            chain = [v]
            while pred[chain[-1]] >= 0:
                chain.append(pred[chain[-1]])
            path = [as_point(pts[k]) for k in reversed(chain)]
            if path[-1] != r or len(path) == 1:
                path.append(r)
            word = Word.from_codes(polyline_codes(path, self.motion.env.reps), self.motion.env.ids)
            out.append(HomotopyPath(word, float(total[v]), tuple(path), ()))
        return out
