"""A cable as a chain of short segment bodies, reeled in and out by a winch (docs/design.md §5).

The chain runs from the winch at the anchor (control point ``c_i``, paper §II) to the robot.
Links are rigid segments of length ``link`` joined by pivot joints; the robot end is pivoted to
the robot's centre.  Between the anchor and the first link the winch acts through a spring: a
force-limited PD servo on the paid-out length.  With ``n`` links out and commanded length
``L`` the rope's target is ``s = L - n * link``; the winch pulls the first link towards the
anchor with ``T0 + k (gap - s)`` (clamped to ``[0, max_force]``) and damps the difference
between the gap's rate and the commanded rate (pymunk solves that damping implicitly, so it is
stable however light the link).  When ``s`` is negative and the first link has reached the
anchor, that link is removed (reel in); when the first link has been pulled more than a link
and a quarter away, a link is inserted (reel out); both are checked once a frame.

A hard rope constraint per winch would over-constrain the robot (four lengths for two degrees
of freedom): any small inconsistency (chain stretch, the radius model) makes the winches fight
at their force caps.  A stiff spring turns that into small, proportional forces.  A winch
commanded far too short pulls with its full force: that is how cables are settled and kept
taut while obstacles move.

Tension is never read from joint impulses (they are unreliable across wraps); the cable's
geometry is what the snapshots report.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pymunk

from cablebot.core import (
    CablebotError,
    Level,
    Point,
    Sample,
    VisibilityGraph,
    homotopy_word,
    sample_motion,
    shortest_in_class,
)

__all__ = ["Servo", "Winch", "walk_joints", "rope_length", "Drive", "drive_from_plan", "straight_drive"]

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


@dataclass(frozen=True)
class Servo:
    """The winch servo: pretension ``T0``, stiffness ``k`` (force per unit of length error),
    damping (force per unit of rate error) and the force cap."""

    pretension: float = 30.0
    stiffness: float = 1000.0
    damping: float = 20.0
    max_force: float = 300.0


class Winch:
    """One cable: its chain of links, the spring at the anchor and the commanded length.

    ``layout`` is the cable's initial polyline from the robot to the anchor.  Links are kept
    in ``self.links`` from the anchor towards the robot; each link body has its local end
    ``(-h, 0)`` towards the anchor and ``(+h, 0)`` towards the robot.  ``command`` is the length
    to pay out and ``command_rate`` its time derivative (for the damping).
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
        shape_filter: pymunk.ShapeFilter,
        servo: Servo = Servo(),
        dt: float = 1 / 480,
    ) -> None:
        self.space = space
        self.anchor = (float(anchor[0]), float(anchor[1]))
        self.link = link
        self.radius = radius
        self.mass = mass_per_length * link
        self.servo = servo
        self.dt = dt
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
        # the spool moves along the cable at the commanded reel rate, so that the spring's
        # damping acts on the rate error rather than on reeling itself
        self._spool = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._spool.position = self.anchor
        space.add(self._spool)
        self.command = self.length_paid()
        self.command_rate = 0.0
        self._steps = 0
        self._spring = self._make_spring(self.links[0])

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

    def _make_spring(self, body: pymunk.Body) -> pymunk.DampedSpring:
        sv = self.servo
        spring = pymunk.DampedSpring(self._spool, body, (0, 0), (-self.link / 2, 0), 0.0, sv.stiffness, sv.damping)

        def force(_: pymunk.DampedSpring, dist: float) -> float:
            # the spool has moved along the cable since the frame began: add that back
            gap = dist + self._steps * self.dt * self.command_rate
            self._steps += 1
            return -self._pull(gap)

        spring.force_func = force
        self.space.add(spring)
        return spring

    def _pull(self, gap: float) -> float:
        sv = self.servo
        target = self.command - len(self.links) * self.link
        return min(max(sv.pretension + sv.stiffness * (gap - target), 0.0), sv.max_force)

    def tension(self) -> float:
        """The winch's pull now, from the spring's geometry (its stretch), not joint impulses."""
        return self._pull(self.gap())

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
        self.space.remove(self._spring, pivot, body, *body.shapes)
        self._spring = self._make_spring(self.links[0])

    def _insert_first(self) -> None:
        first = self.links[0]
        far = self.near_end()
        d = self.gap()
        ux, uy = (far[0] - self.anchor[0]) / d, (far[1] - self.anchor[1]) / d
        near = (self.anchor[0] + ux * (d - self.link), self.anchor[1] + uy * (d - self.link))
        body = self._new_link(near, far)
        body.velocity = first.velocity_at_local_point((-self.link / 2, 0))
        pivot = pymunk.PivotJoint(body, first, (self.link / 2, 0), (-self.link / 2, 0))
        self.space.remove(self._spring)
        self.space.add(pivot)
        self.links.insert(0, body)
        self._pivots.insert(0, pivot)
        self._spring = self._make_spring(body)

    def steer(self) -> None:
        """Once a frame, before its steps: insert or remove whole links, put the spool back at
        the anchor and point its velocity along the cable at the commanded reel rate (so that
        the spring's damping acts on the rate error; pymunk solves it implicitly)."""
        self._relink()
        x, y = self.near_end()
        ax, ay = self.anchor
        d = math.hypot(x - ax, y - ay)
        r = self.command_rate / d if d > 0 else 0.0
        self._spool.position = self.anchor
        self._spool.velocity = ((x - ax) * r, (y - ay) * r)
        self._steps = 0

    def _relink(self) -> None:
        ax, ay = self.anchor
        while True:
            x, y = self.near_end()
            d = math.hypot(x - ax, y - ay)
            if d > self.link * (1.0 + _REMOVE_GAP):
                self._insert_first()
            elif (
                d < _REMOVE_GAP * self.link
                and len(self.links) > 1
                and self.command < len(self.links) * self.link
            ):
                self._remove_first()
            else:
                return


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
def _leg_time(d: float, speed: float, accel: float) -> float:
    """Time to cover ``d`` from rest to rest with a trapezoidal speed profile."""
    if d * accel >= speed * speed:
        return d / speed + speed / accel
    return 2.0 * math.sqrt(d / accel)


def _leg_arc(t: float, d: float, speed: float, accel: float) -> float:
    """Distance covered after ``t`` on a leg of length ``d`` (trapezoidal profile)."""
    v = min(speed, math.sqrt(d * accel))
    ta, total = v / accel, _leg_time(d, speed, accel)
    if t <= 0:
        return 0.0
    if t >= total:
        return d
    if t < ta:
        return 0.5 * accel * t * t
    if t > total - ta:
        return d - 0.5 * accel * (total - t) ** 2
    return 0.5 * accel * ta * ta + v * (t - ta)


@dataclass(frozen=True)
class Drive:
    """Winch commands along a robot path: every cable's length as a function of arc length.

    ``lengths[k][i]`` is cable ``i``'s commanded length with the robot at ``robot[k]``, at arc
    length ``arcs[k]`` along its path; commands between samples are interpolated linearly.
    The robot comes to rest at each of ``stops`` (arc lengths of the leg ends, the last one the
    path's end), moving between them with a trapezoidal speed profile (``speed``, ``accel``),
    so every command is smooth in time.  Tracking errors are measured at the leg ends.
    """

    arcs: tuple[float, ...]
    robot: tuple[Point, ...]
    lengths: tuple[tuple[float, ...], ...]
    cables: tuple[tuple[Point, ...], ...]
    """The planned cables (robot to anchor) at the start: they fix each cable's class."""
    stops: tuple[float, ...]
    speed: float = 20.0
    accel: float = 20.0

    def _starts(self) -> list[float]:
        out, t, prev = [], 0.0, 0.0
        for stop in self.stops:
            out.append(t)
            t += _leg_time(stop - prev, self.speed, self.accel)
            prev = stop
        return [*out, t]

    @property
    def duration(self) -> float:
        return self._starts()[-1]

    @property
    def leg_ends(self) -> tuple[float, ...]:
        """The times at which the robot should come to rest at each leg's end."""
        return tuple(self._starts()[1:])

    def arc_at(self, t: float) -> float:
        """Arc length along the path at time ``t``."""
        starts, prev = self._starts(), 0.0
        for k, stop in enumerate(self.stops):
            if t < starts[k + 1]:
                return prev + _leg_arc(t - starts[k], stop - prev, self.speed, self.accel)
            prev = stop
        return self.arcs[-1]

    def target(self, t: float) -> Point:
        """The planned robot position at time ``t``."""
        s = self.arc_at(t)
        xs, ys = zip(*self.robot, strict=True)
        return (float(np.interp(s, self.arcs, xs)), float(np.interp(s, self.arcs, ys)))

    def commands(self, t: float) -> list[float]:
        """The commanded cable lengths at time ``t``."""
        s = self.arc_at(t)
        table = np.asarray(self.lengths)
        return [float(np.interp(s, self.arcs, table[:, i])) for i in range(table.shape[1])]


def _cumulative(points: Sequence[Point]) -> list[float]:
    out = [0.0]
    for k in range(len(points) - 1):
        out.append(out[-1] + math.dist(points[k], points[k + 1]))
    return out


def drive_from_plan(plan: object, radius: float, *, speed: float = 20.0, accel: float = 20.0) -> Drive:
    """A :class:`Drive` from a tour plan (``core.tour.TourPlan``: ``path`` and ``samples`` of
    §V-B cable states taken at constant speed), lengths corrected for the cable radius.

    The plan's timing is replaced by one that stops at every vertex of the path; the commands
    depend on where the robot is, not on when.
    """
    samples: Sequence[Sample] = plan.samples  # type: ignore[attr-defined]
    path: Sequence[Point] = plan.path  # type: ignore[attr-defined]
    cum = _cumulative(path)
    if len(samples) < 2 or cum[-1] <= 0:
        raise CablebotError("the tour plan has no motion to play")
    plan_speed = cum[-1] / samples[-1].t
    return Drive(
        tuple(min(s.t * plan_speed, cum[-1]) for s in samples),
        tuple(s.robot for s in samples),
        tuple(tuple(rope_length(c.points, radius) for c in s.cables) for s in samples),
        tuple(tuple(c.points) for c in samples[0].cables),
        tuple(c for c in cum[1:] if c > 0),
        speed,
        accel,
    )


def straight_drive(
    level: Level,
    waypoints: Sequence[Point],
    *,
    speed: float = 20.0,
    accel: float = 20.0,
    ds: float = 2.0,
    radius: float = 0.5,
) -> Drive:
    """Drive the robot along straight legs through ``waypoints`` (starting at ``level.robot``),
    each cable staying in the class it deforms into (its own class, not the global shortest).

    When the robot has travelled along ``pi``, cable ``i`` is homotopic to ``pi^-1`` followed by
    its initial path, so its word is ``h(pi)^-1 h(b_i)`` (§II-C); its length is the shortest path
    in that class (§V-B), corrected for the cable radius.  Lengths are sampled every ``ds``.
    """
    if level.robot is None:
        raise CablebotError(f"level {level.name!r} has no robot position")
    env = level.environment
    path: list[Point] = [level.robot, *((float(x), float(y)) for x, y in waypoints)]
    cum = _cumulative(path)
    g = VisibilityGraph(env, level.anchors)
    start_words = [homotopy_word(c, env) for c in level.cables]
    arcs, robots, lengths, first = [], [], [], None
    for k in range(len(path) - 1):
        for s, p, _ in sample_motion(path[k : k + 2], 1.0, ds)[(1 if k else 0) :]:
            moved = homotopy_word([*path[: k + 1], p], env).inverse()
            cables = [shortest_in_class(g, p, a, moved * w) for a, w in zip(level.anchors, start_words, strict=True)]
            first = first or tuple(c.points for c in cables)
            arcs.append(cum[k] + s)
            robots.append(p)
            lengths.append(tuple(rope_length(c.points, radius) for c in cables))
    assert first is not None
    return Drive(tuple(arcs), tuple(robots), tuple(lengths), first, tuple(cum[1:]), speed, accel)
