"""A cable as a chain of short segment bodies, reeled in and out by a winch (DESIGN §5).

The chain runs from the winch at the anchor (control point ``c_i``, paper §II) to the robot.
Links are rigid segments of length ``link`` joined by pivot joints; the robot end is pivoted to
the robot's centre.  Between the anchor and the first link sits a *rope*: a slide joint with
``min = 0`` and ``max = gap``, the fractional part of the paid-out length.  The winch holds a
commanded length ``L``: each step it sets ``gap = L - n * link``; when the gap would go below
zero and the first link has reached the anchor, that link is removed (reel in), and when the
first link has been pulled more than a whole link away from the anchor, a link is inserted
(reel out).  The slide joint's ``max_force`` is the winch's force cap, so a winch commanded
far too short pulls with a constant tension (used to settle cables and while obstacles move),
and one commanded the planner's length acts as a stiff, force-limited position servo.

Tension is never read from joint impulses (they are unreliable across wraps); the cable's
geometry is what the snapshots report.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pymunk

from core.errors import CablebotError
from core.geometry import Point
from core.homotopy import homotopy_word
from core.level import Level
from core.motion import CableState, Sample, sample_motion
from core.search import shortest_in_class
from core.visibility import VisibilityGraph

__all__ = ["Winch", "walk_joints", "rope_length", "Drive", "drive_from_samples", "leg_end_times", "straight_drive"]

_REMOVE_GAP = 0.25
"""A link is reeled in once its near end is within this fraction of a link of the anchor."""


def _root_ahead(c: Point, p: Point, q: Point, r: float, u_min: float) -> float | None:
    """Smallest ``u >= u_min`` in [0, 1] with ``|p + u (q - p) - c| == r``, or ``None``."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    fx, fy = p[0] - c[0], p[1] - c[1]
    a = dx * dx + dy * dy
    if a == 0.0:
        return None
    b = 2 * (fx * dx + fy * dy)
    disc = b * b - 4 * a * (fx * fx + fy * fy - r * r)
    if disc < 0:
        return None
    s = math.sqrt(disc)
    for u in sorted(((-b - s) / (2 * a), (-b + s) / (2 * a))):
        if u_min <= u <= 1.0:
            return u
    return None


def walk_joints(points: Sequence[Point], link: float) -> list[Point]:
    """Joint positions along ``points``, starting at ``points[0]``, exactly ``link`` apart.

    Each next joint is the first point further along the polyline at Euclidean distance
    ``link`` from the current one, so rigid links fit the layout without strain.  The walk
    stops when the rest of the polyline lies within one link of the last joint.

    >>> [tuple(round(v, 6) for v in p) for p in walk_joints([(0, 0), (5, 0)], 2.0)]
    [(0.0, 0.0), (2.0, 0.0), (4.0, 0.0)]
    """
    pts = [(float(x), float(y)) for x, y in points]
    joints = [pts[0]]
    seg, u = 0, 0.0
    while True:
        c = joints[-1]
        for i in range(seg, len(pts) - 1):
            root = _root_ahead(c, pts[i], pts[i + 1], link, u if i == seg else 0.0)
            if root is not None:
                seg, u = i, root
                p, q = pts[i], pts[i + 1]
                joints.append((p[0] + u * (q[0] - p[0]), p[1] + u * (q[1] - p[1])))
                break
        else:
            return joints


class Winch:
    """One cable: its chain of links, the rope joint at the anchor and the commanded length.

    ``layout`` is the cable's initial polyline from the robot to the anchor.  Links are kept
    in ``self.links`` from the anchor towards the robot; each link body has its local end
    ``(-h, 0)`` towards the anchor and ``(+h, 0)`` towards the robot.
    """

    def __init__(
        self,
        space: pymunk.Space,
        anchor: Point,
        layout: Sequence[Point],
        robot: pymunk.Body,
        *,
        link: float,
        radius: float,
        mass_per_length: float,
        max_force: float,
        shape_filter: pymunk.ShapeFilter,
    ) -> None:
        self.space = space
        self.anchor = (float(anchor[0]), float(anchor[1]))
        self.link = link
        self.radius = radius
        self.mass = mass_per_length * link
        self.max_force = max_force
        self.filter = shape_filter
        self.links: list[pymunk.Body] = []
        self._pivots: list[pymunk.PivotJoint] = []  # _pivots[k] joins links[k] to links[k + 1]
        joints = walk_joints(layout, link)
        if len(joints) < 2:
            raise CablebotError(
                f"the cable to anchor {self.anchor} is shorter than one link ({link:g} units)"
            )
        for k in range(len(joints) - 1, 0, -1):  # from the anchor end towards the robot
            self._append(joints[k], joints[k - 1])
        self._robot_pivot = pymunk.PivotJoint(self.links[-1], robot, (link / 2, 0), (0, 0))
        space.add(self._robot_pivot)
        self.command = self.length_paid()
        self._rope = self._make_rope(self.links[0], self.command - len(self.links) * link)

    # -- building -------------------------------------------------------------------------
    def _new_link(self, near: Point, far: Point) -> pymunk.Body:
        moment = pymunk.moment_for_segment(self.mass, (-self.link / 2, 0), (self.link / 2, 0), self.radius)
        body = pymunk.Body(self.mass, moment)
        body.position = ((near[0] + far[0]) / 2, (near[1] + far[1]) / 2)
        body.angle = math.atan2(far[1] - near[1], far[0] - near[0])
        shape = pymunk.Segment(body, (-self.link / 2, 0), (self.link / 2, 0), self.radius)
        shape.friction = 0.0
        shape.filter = self.filter
        self.space.add(body, shape)
        return body

    def _append(self, near: Point, far: Point) -> None:
        body = self._new_link(near, far)
        if self.links:
            pivot = pymunk.PivotJoint(self.links[-1], body, (self.link / 2, 0), (-self.link / 2, 0))
            self.space.add(pivot)
            self._pivots.append(pivot)
        self.links.append(body)

    def _make_rope(self, body: pymunk.Body, gap: float) -> pymunk.SlideJoint:
        rope = pymunk.SlideJoint(
            self.space.static_body, body, self.anchor, (-self.link / 2, 0), 0.0, max(gap, 0.0)
        )
        rope.max_force = self.max_force
        self.space.add(rope)
        return rope

    # -- geometry -------------------------------------------------------------------------
    def near_end(self) -> Point:
        """World position of the first link's end towards the anchor."""
        p = self.links[0].local_to_world((-self.link / 2, 0))
        return (p.x, p.y)

    def gap(self) -> float:
        """Current distance from the anchor to the first link (the rope's actual length)."""
        x, y = self.near_end()
        return math.hypot(x - self.anchor[0], y - self.anchor[1])

    def length_paid(self) -> float:
        """Cable paid out: whole links plus the rope's current length."""
        return len(self.links) * self.link + self.gap()

    def joints(self) -> list[Point]:
        """The link ends from the robot side to the anchor side (excluding robot and anchor)."""
        out = []
        for body in reversed(self.links):
            p = body.local_to_world((-self.link / 2, 0))
            out.append((p.x, p.y))
        return out

    # -- reeling --------------------------------------------------------------------------
    def _remove_first(self) -> None:
        body = self.links.pop(0)
        pivot = self._pivots.pop(0)
        self.space.remove(self._rope, pivot, body, *body.shapes)
        self._rope = self._make_rope(self.links[0], 0.0)

    def _insert_first(self) -> None:
        first = self.links[0]
        far = self.near_end()
        d = self.gap()
        ux, uy = (far[0] - self.anchor[0]) / d, (far[1] - self.anchor[1]) / d
        near = (self.anchor[0] + ux * (d - self.link), self.anchor[1] + uy * (d - self.link))
        body = self._new_link(near, far)
        body.velocity = first.velocity_at_local_point((-self.link / 2, 0))
        pivot = pymunk.PivotJoint(body, first, (self.link / 2, 0), (-self.link / 2, 0))
        self.space.remove(self._rope)
        self.space.add(pivot)
        self.links.insert(0, body)
        self._pivots.insert(0, pivot)
        self._rope = self._make_rope(body, 0.0)

    def update(self) -> None:
        """Apply the commanded length: insert or remove whole links, then set the rope."""
        # the hysteresis between the two thresholds stops a link being inserted and removed
        # again in the next step
        while self.gap() > self.link * (1.0 + _REMOVE_GAP):
            self._insert_first()
        while (
            len(self.links) > 1
            and self.command - len(self.links) * self.link < 0.0
            and self.gap() < _REMOVE_GAP * self.link
        ):
            self._remove_first()
        self._rope.max = max(self.command - len(self.links) * self.link, 0.0)


def rope_length(points: Sequence[Point], radius: float) -> float:
    """Length of a cable of ``radius`` wrapped taut along the polyline ``points``.

    To first order in ``radius`` each bend of turning angle ``theta`` adds an arc
    ``radius * theta`` (the cable's centre line runs ``radius`` outside the corner).

    >>> round(rope_length([(0, 0), (10, 0), (10, 10)], 0.5), 4)
    20.7854
    """
    total = 0.0
    for k in range(len(points) - 1):
        total += math.dist(points[k], points[k + 1])
    for k in range(1, len(points) - 1):
        a, b, c = points[k - 1], points[k], points[k + 1]
        h1 = math.atan2(b[1] - a[1], b[0] - a[0])
        h2 = math.atan2(c[1] - b[1], c[0] - b[0])
        turn = (h2 - h1 + math.pi) % (2 * math.pi) - math.pi
        total += radius * abs(turn)
    return total


# -- commands over time ----------------------------------------------------------------------
@dataclass(frozen=True)
class Drive:
    """Winch commands over time: the robot's planned position and every cable's length.

    ``lengths[k][i]`` is cable ``i``'s length at ``times[k]``; between samples commands are
    interpolated linearly.  ``leg_ends`` are the times at which the robot should reach the end
    of a leg (where tracking errors are measured).
    """

    times: tuple[float, ...]
    robot: tuple[Point, ...]
    lengths: tuple[tuple[float, ...], ...]
    cables: tuple[tuple[Point, ...], ...]
    """The planned cables (robot to anchor) at ``times[0]``: they fix each cable's class."""
    leg_ends: tuple[float, ...] = ()

    @property
    def duration(self) -> float:
        return self.times[-1]

    def target(self, t: float) -> Point:
        """The planned robot position at time ``t``."""
        xs, ys = zip(*self.robot, strict=True)
        return (float(np.interp(t, self.times, xs)), float(np.interp(t, self.times, ys)))

    def commands(self, t: float) -> list[float]:
        """The commanded cable lengths at time ``t``."""
        table = np.asarray(self.lengths)
        return [float(np.interp(t, self.times, table[:, i])) for i in range(table.shape[1])]


def drive_from_samples(samples: Sequence[Sample], radius: float, leg_ends: Sequence[float] = ()) -> Drive:
    """A :class:`Drive` from planned samples (``core.motion.Sample``, §V-B), lengths corrected
    for the cable radius with :func:`rope_length`."""
    return Drive(
        tuple(float(s.t) for s in samples),
        tuple(s.robot for s in samples),
        tuple(tuple(rope_length(c.points, radius) for c in s.cables) for s in samples),
        tuple(tuple(c.points) for c in samples[0].cables),
        tuple(leg_ends),
    )


def leg_end_times(path: Sequence[Point], stops: Sequence[Point], speed: float) -> list[float]:
    """Arrival times (constant ``speed`` along ``path``) at each of ``stops`` in turn."""
    out, travelled, k = [], 0.0, 0
    for stop in stops:
        while k < len(path) - 1 and path[k] != stop:
            travelled += math.dist(path[k], path[k + 1])
            k += 1
        out.append(travelled / speed)
    return out


def straight_drive(
    level: Level, waypoints: Sequence[Point], speed: float, dt: float = 0.25, radius: float = 0.5
) -> Drive:
    """Drive the robot along straight legs through ``waypoints`` (starting at ``level.robot``),
    each cable staying in the class it deforms into (its own class, not the global shortest).

    When the robot has travelled along ``pi``, cable ``i`` is homotopic to ``pi^-1`` followed by
    its initial path, so its word is ``h(pi)^-1 h(b_i)`` (§II-C); its length is the shortest path
    in that class (§V-B), corrected for the cable radius.
    """
    if level.robot is None:
        raise CablebotError(f"level {level.name!r} has no robot position")
    env = level.environment
    path = [level.robot, *(tuple(map(float, p)) for p in waypoints)]
    cum = np.concatenate(([0.0], np.cumsum([math.dist(path[k], path[k + 1]) for k in range(len(path) - 1)])))
    g = VisibilityGraph(env, level.anchors)
    start_words = [homotopy_word(c, env) for c in level.cables]
    samples = []
    for t, p, _ in sample_motion(path, speed, dt):
        done = [q for q, c in zip(path, cum, strict=True) if c <= t * speed]
        moved = homotopy_word([*done, p], env).inverse()
        states = []
        for i, anchor in enumerate(level.anchors):
            hp = shortest_in_class(g, p, anchor, moved * start_words[i])
            states.append(CableState(i, hp.points, hp.length, 0.0, hp.points[1]))
        samples.append(Sample(t, p, tuple(states)))
    return drive_from_samples(samples, radius, [float(c) / speed for c in cum[1:]])
