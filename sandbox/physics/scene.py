"""The physics scene: cables as chains that wrap the polygons, winches that drive the robot.

docs/design.md §5.  Obstacles are static pymunk polygons (kinematic while a scenario moves them, paper
§IV-C); concave ones are split into convex pieces, because pymunk's ``Poly`` silently takes the
convex hull of its points.  Each cable is a :class:`~cablebot.sandbox.physics.winch.Winch`: a chain of short
segment bodies from the anchor to the robot.  Cables collide with obstacles only (collision
categories), never with each other or the robot.

Stepping is fixed (``fps`` frames, each of ``substeps`` equal steps, the number of substeps from
the stability rule ``dt * sqrt(T / mu) / link <= 0.2`` for the winch force ``T``) and
single-threaded, and scenes are built from scratch, so runs are bit-identical.

Snapshots are plain dataclasses: the robot, each cable as a polyline from the robot to its anchor
(the same orientation as ``Level.cables``, so ``core.homotopy.homotopy_word`` reads the cable's
h-signature, §II-C), its bend points (obstacle corners it touches) and contact points.

``max_penetration`` is recorded after every frame from pymunk's contact distances between cable
links and obstacles: how far a rounded link (its radius included) reaches into a polygon.
:meth:`Scene.geometric_penetration` computes the same depth with shapely (radius minus the
distance from a link's centre line to the polygon); the tests check the two agree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pymunk
import pymunk.batch
import shapely

from cablebot.core import (
    CablebotError,
    Environment,
    Level,
    NoPathError,
    Obstacle,
    Point,
    Scenario,
    VisibilityGraph,
    homotopy_word,
    shortest_in_class,
)

from .winch import Drive, Servo, Winch

__all__ = [
    "PhysicsConfig",
    "CableSnapshot",
    "Snapshot",
    "Scene",
    "convex_pieces",
    "buffered",
    "initial_layouts",
    "Run",
    "Player",
    "settle",
    "run_scenario",
    "run_drive",
]

OBSTACLE, CABLE, ROBOT = 0b001, 0b010, 0b100


@dataclass(frozen=True)
class PhysicsConfig:
    """Physical parameters (units of the level; seconds).  Defaults are the measured stable set."""

    link: float = 2.0
    radius: float = 0.5
    mass_per_length: float = 0.01
    fps: int = 60
    substeps: int | None = None
    """Steps per frame; ``None`` picks the fewest that satisfy the stability rule."""
    iterations: int = 10
    damping: float = 0.5
    winch_force: float = 300.0
    """The winch force cap, and the tension used by the stability rule."""
    winch_pretension: float = 30.0
    winch_stiffness: float = 1000.0
    winch_damping: float = 20.0
    robot_mass: float = 1.0
    robot_radius: float = 0.5
    stability: float = 0.2
    collision_slop: float = 0.02
    moving_substeps: int = 16
    """At least this many substeps while obstacles move: contacts with a moving (kinematic)
    polygon need them (measured on paper-fig10 at 10 to 20 units/s: deepest contact about 0.45
    with 8 substeps, 0.13 with 16, 0.06 with 32)."""

    def steps_per_frame(self) -> int:
        """Substeps per frame: given, or from ``dt * sqrt(T / mu) / link <= stability``."""
        if self.substeps is not None:
            return self.substeps
        wave = math.sqrt(self.winch_force / self.mass_per_length)
        dt_max = self.stability * self.link / wave
        return max(1, math.ceil((1.0 / self.fps) / dt_max - 1e-9))


@dataclass(frozen=True)
class CableSnapshot:
    """One physical cable: ``points`` from the robot to the anchor."""

    points: tuple[Point, ...]
    length: float
    command: float
    """The length the winch is told to pay out (0 while it just pulls)."""
    tension: float
    """The winch's pull, from the geometry of its spring (joint impulses are unreliable)."""
    links: int
    bends: tuple[Point, ...]
    contacts: tuple[Point, ...]


@dataclass(frozen=True)
class Snapshot:
    """The scene at one frame."""

    time: float
    robot: Point
    robot_angle: float
    cables: tuple[CableSnapshot, ...]
    offsets: Mapping[str, Point]
    max_penetration: float


# -- geometry helpers ---------------------------------------------------------------------
def _cross(o: Point, a: Point, b: Point) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _in_triangle(p: Point, a: Point, b: Point, c: Point) -> bool:
    return _cross(a, b, p) >= 0 and _cross(b, c, p) >= 0 and _cross(c, a, p) >= 0


def _ear_clip(pts: Sequence[Point]) -> list[list[int]]:
    """Triangles (index triples, CCW) of a simple CCW polygon without flat vertices."""
    idx = list(range(len(pts)))
    tris: list[list[int]] = []
    while len(idx) > 3:
        m = len(idx)
        for k in range(m):
            a, b, c = idx[k - 1], idx[k], idx[(k + 1) % m]
            if _cross(pts[a], pts[b], pts[c]) <= 0:
                continue
            others = (pts[j] for j in idx if j not in (a, b, c))
            if any(p not in (pts[a], pts[b], pts[c]) and _in_triangle(p, pts[a], pts[b], pts[c]) for p in others):
                continue
            tris.append([a, b, c])
            idx.pop(k)
            break
        else:
            raise CablebotError("cannot split the polygon into convex pieces (is it simple?)")
    tris.append(idx)
    return tris


def _convex(pts: Sequence[Point], cycle: Sequence[int]) -> bool:
    m = len(cycle)
    return all(_cross(pts[cycle[k - 1]], pts[cycle[k]], pts[cycle[(k + 1) % m]]) >= 0 for k in range(m))


def _merge(a: list[int], b: list[int]) -> list[int] | None:
    """``a`` and ``b`` glued along a shared edge (``u -> v`` in ``a``, ``v -> u`` in ``b``)."""
    for i in range(len(a)):
        u, v = a[i], a[(i + 1) % len(a)]
        if u in b and b[(b.index(u) - 1) % len(b)] == v:
            j = b.index(u)
            a_part = [a[(i + 1 + k) % len(a)] for k in range(len(a))]  # v ... u
            b_part = [b[(j + k) % len(b)] for k in range(1, len(b) - 1)]  # after u, before v
            return a_part + b_part
    return None


def convex_pieces(points: Sequence[Sequence[float]]) -> list[tuple[Point, ...]]:
    """Split a simple polygon into convex pieces (ear clipping, then Hertel-Mehlhorn merging).

    Pymunk's ``Poly`` takes the convex hull of its vertices, so a concave obstacle (docs/design.md §5)
    must be given as a union of convex pieces.  Diagonals are removed greedily while the merged
    piece stays convex, which leaves at most four times the optimal number of pieces.

    >>> [len(p) for p in convex_pieces([(0, 0), (4, 0), (4, 4), (0, 4)])]
    [4]
    >>> len(convex_pieces([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)]))
    2
    """
    pts = [(float(x), float(y)) for x, y in points]
    if sum(_cross((0.0, 0.0), pts[k - 1], pts[k]) for k in range(len(pts))) < 0:
        pts.reverse()
    keep = [k for k in range(len(pts)) if _cross(pts[k - 1], pts[k], pts[(k + 1) % len(pts)]) != 0]
    pts = [pts[k] for k in keep]
    pieces = _ear_clip(pts)
    merged = True
    while merged:
        merged = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                cand = _merge(pieces[i], pieces[j])
                if cand is not None and _convex(pts, cand):
                    pieces[i] = cand
                    pieces.pop(j)
                    merged = True
                    break
            if merged:
                break
    return [tuple(pts[k] for k in piece) for piece in pieces]


def buffered(env: Environment, distance: float, quad_segs: int = 8) -> Environment:
    """``env`` with every obstacle grown by ``distance`` (round corners); ids and reps kept.

    The shortest path in a class in the grown environment is the length of a taut cable of
    radius ``distance`` (an independent oracle for the physical cable, and a layout that starts
    clear of the obstacles).
    """
    obs = []
    for o in env.obstacles:
        ring = o.polygon.buffer(distance, quad_segs=quad_segs).exterior.coords[:-1]
        obs.append(Obstacle.make(o.id, ring, o.rep))
    return Environment(env.width, env.height, tuple(obs))


def _convex_corners(o: Obstacle) -> list[Point]:
    pts = o.points
    m = len(pts)
    return [pts[k] for k in range(m) if _cross(pts[k - 1], pts[k], pts[(k + 1) % m]) > 0]


# -- the scene ----------------------------------------------------------------------------
class Scene:
    """A pymunk space holding one level's obstacles, robot and cables (docs/design.md §5).

    ``layouts[i]`` is cable ``i``'s initial polyline from the robot to ``anchors[i]``.
    ``moving`` lists obstacle ids that get kinematic bodies (they can be moved with
    :meth:`move_obstacles`); the others are static.  With ``pinned`` the robot is held at its
    position by a pivot joint (the winches then only tighten the cables).
    """

    def __init__(
        self,
        env: Environment,
        anchors: Sequence[Point],
        robot: Point,
        layouts: Sequence[Sequence[Point]],
        config: PhysicsConfig = PhysicsConfig(),
        *,
        moving: Sequence[str] = (),
        pinned: bool = True,
    ) -> None:
        if len(layouts) != len(anchors):
            raise CablebotError(f"{len(layouts)} cable layouts for {len(anchors)} anchors")
        unknown = sorted(set(moving) - set(env.ids))
        if unknown:
            raise CablebotError(f"no obstacle {', '.join(map(repr, unknown))} to move")
        self.env = env
        self.anchors = tuple((float(x), float(y)) for x, y in anchors)
        self.config = config
        self.substeps = config.steps_per_frame()
        if moving:
            self.substeps = max(self.substeps, config.moving_substeps)
        self.frame = 0
        self.space = pymunk.Space()
        self.space.iterations = config.iterations
        self.space.damping = config.damping
        self.space.collision_slop = config.collision_slop
        self.offsets: dict[str, Point] = {o.id: (0.0, 0.0) for o in env.obstacles}
        self._movers = {oid: self._add_obstacle(env.obstacle(oid), kinematic=True) for oid in moving}
        for o in env.obstacles:
            if o.id not in self._movers:
                self._add_obstacle(o, kinematic=False)
        self.robot = self._add_robot(robot)
        self._holder: pymunk.PivotJoint | None = None
        self.pin(pinned)
        cable_filter = pymunk.ShapeFilter(categories=CABLE, mask=OBSTACLE)
        self.winches = [
            Winch(
                self.space, a, layout, self.robot, link=config.link, radius=config.radius,
                mass_per_length=config.mass_per_length, shape_filter=cable_filter,
                servo=Servo(config.winch_pretension, config.winch_stiffness, config.winch_damping,
                            config.winch_force),
                dt=1.0 / (config.fps * self.substeps),
            )
            for a, layout in zip(self.anchors, layouts, strict=True)
        ]
        self._deepest = 0.0
        self._buffer = pymunk.batch.Buffer()
        self._robot_id = self.robot.id

    @classmethod
    def from_level(
        cls,
        level: Level,
        config: PhysicsConfig = PhysicsConfig(),
        *,
        moving: Sequence[str] = (),
        pinned: bool = True,
    ) -> Scene:
        """The level's scene, each cable laid out taut in its class around obstacles grown by
        twice the cable radius, so that it starts clear of every obstacle."""
        if level.robot is None or not level.cables:
            raise CablebotError(f"level {level.name!r} has no robot and cables to simulate")
        return cls(
            level.environment, level.anchors, level.robot, initial_layouts(level, config),
            config, moving=moving, pinned=pinned,
        )

    # -- building -------------------------------------------------------------------------
    def _add_obstacle(self, o: Obstacle, *, kinematic: bool) -> pymunk.Body:
        body = pymunk.Body(body_type=pymunk.Body.KINEMATIC) if kinematic else self.space.static_body
        shapes = []
        for piece in convex_pieces(o.points):
            shape = pymunk.Poly(body, piece)
            shape.friction = 0.0
            shape.filter = pymunk.ShapeFilter(categories=OBSTACLE, mask=CABLE | ROBOT)
            shapes.append(shape)
        self.space.add(*([body] if kinematic else []), *shapes)
        return body

    def _add_robot(self, p: Point) -> pymunk.Body:
        cfg = self.config
        body = pymunk.Body(cfg.robot_mass, pymunk.moment_for_circle(cfg.robot_mass, 0, cfg.robot_radius))
        body.position = (float(p[0]), float(p[1]))
        shape = pymunk.Circle(body, cfg.robot_radius)
        shape.filter = pymunk.ShapeFilter(categories=ROBOT, mask=OBSTACLE)
        self.space.add(body, shape)
        return body

    def pin(self, pinned: bool) -> None:
        """Hold the robot where it is (``True``) or let the cables move it (``False``)."""
        if self._holder is not None:
            self.space.remove(self._holder)
            self._holder = None
        if pinned:
            self.robot.velocity = (0.0, 0.0)
            self._holder = pymunk.PivotJoint(self.space.static_body, self.robot, self.robot.position)
            self.space.add(self._holder)

    # -- driving --------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.frame / self.config.fps

    def set_lengths(self, lengths: Sequence[float], rates: Sequence[float] | None = None) -> None:
        """Command every winch's paid-out length (``0`` pulls with the full winch force) and
        its rate of change (default zero)."""
        for k, (w, length) in enumerate(zip(self.winches, lengths, strict=True)):
            w.command = float(length)
            w.command_rate = 0.0 if rates is None else float(rates[k])

    def move_obstacles(self, offsets: Mapping[str, Point]) -> None:
        """Move kinematic obstacles so that they reach ``offsets`` at the end of the next frame."""
        dt = 1.0 / self.config.fps
        for oid, (dx, dy) in offsets.items():
            if oid not in self._movers:
                raise CablebotError(f"obstacle {oid!r} is not movable in this scene")
            ox, oy = self.offsets[oid]
            self._movers[oid].velocity = ((dx - ox) / dt, (dy - oy) / dt)
            self.offsets[oid] = (float(dx), float(dy))

    def step(self, frames: int = 1) -> None:
        """Advance ``frames`` fixed frames, then record the deepest link penetration."""
        dt = 1.0 / (self.config.fps * self.substeps)
        for _ in range(frames):
            for w in self.winches:
                w.steer()
            for _ in range(self.substeps):
                self.space.step(dt)
            for oid, body in self._movers.items():
                body.position = self.offsets[oid]  # remove integration drift
                body.velocity = (0.0, 0.0)
            self.frame += 1
            self._track()

    # -- reading --------------------------------------------------------------------------
    def environment(self) -> Environment:
        """The environment with the obstacles where they are now (moved reps and rays)."""
        return self.env.moved({k: v for k, v in self.offsets.items() if v != (0.0, 0.0)})

    def _segments_near(self, o: Obstacle) -> np.ndarray[Any, np.dtype[np.float64]]:
        """Centre lines ``(k, 2, 2)`` of the links whose bounding boxes touch ``o``'s."""
        (x0, y0), (x1, y1) = np.min(o.points, axis=0), np.max(o.points, axis=0)
        bb = pymunk.BB(float(x0), float(y0), float(x1), float(y1))
        rows = []
        for shape in self.space.bb_query(bb, pymunk.ShapeFilter(mask=CABLE)):
            body = shape.body
            if isinstance(shape, pymunk.Segment) and body is not None:
                a, b = body.local_to_world(shape.a), body.local_to_world(shape.b)
                rows.append((a.x, a.y, b.x, b.y))
        return np.array(rows, dtype=float).reshape(-1, 2, 2)

    def geometric_penetration(self) -> float:
        """Deepest link overlap with any obstacle now, from shapely distances (an oracle for
        the contact depths :meth:`step` records)."""
        r, deepest = self.config.radius, 0.0
        for o in self.environment().obstacles:
            segs = self._segments_near(o)
            if len(segs) == 0:
                continue
            lines = shapely.linestrings(segs)
            d = shapely.distance(lines, o.polygon)
            deepest = max(deepest, float(r - d.min()))
            if (d == 0).any():
                inside = shapely.intersection(lines[d == 0], o.polygon)
                pts = shapely.points(shapely.get_coordinates(inside))
                deepest = max(deepest, r + float(shapely.distance(pts, o.polygon.exterior).max()))
        return deepest

    def contact_penetration(self) -> float:
        """Deepest cable-obstacle contact of the last step, from pymunk's contact distances."""
        buf = self._buffer
        buf.clear()
        fields = pymunk.batch.ArbiterFields
        pymunk.batch.get_space_arbiters(
            self.space,
            fields.BODY_A_ID | fields.BODY_B_ID | fields.CONTACT_COUNT | fields.DISTANCE_1 | fields.DISTANCE_2,
            buf,
        )
        ints = np.frombuffer(buf.int_buf(), dtype=np.uintp).reshape(-1, 3)
        cable = (ints[:, 0] != self._robot_id) & (ints[:, 1] != self._robot_id)
        if not cable.any():
            return 0.0
        dist = np.frombuffer(buf.float_buf(), dtype=float).reshape(-1, 2).copy()
        dist[ints[:, 2] < 2, 1] = 0.0
        return max(0.0, float(-dist[cable].min()))

    def _track(self) -> None:
        self._deepest = max(self._deepest, self.contact_penetration())

    @property
    def max_penetration(self) -> float:
        """Deepest any link reached into any obstacle so far (0 when never touching)."""
        return self._deepest

    def cable_points(self, i: int) -> tuple[Point, ...]:
        """Cable ``i`` as a polyline from the robot to its anchor."""
        rp = self.robot.position
        return ((rp.x, rp.y), *self.winches[i].joints(), self.winches[i].anchor)

    def _bends(self, points: Sequence[Point], env: Environment) -> tuple[Point, ...]:
        line = shapely.LineString(points)
        tol = self.config.radius * 1.5
        found = []
        for o in env.obstacles:
            for c in _convex_corners(o):
                pc = shapely.Point(c)
                if line.distance(pc) <= tol:
                    found.append((line.project(pc), c))
        return tuple(c for _, c in sorted(found))

    def _contacts(self, i: int) -> tuple[Point, ...]:
        out: list[Point] = []

        def collect(arb: pymunk.Arbiter) -> None:
            for cp in arb.contact_point_set.points:
                out.append((cp.point_a.x, cp.point_a.y))

        for b in self.winches[i].links:
            b.each_arbiter(collect)
        return tuple(out)

    def snapshot(self) -> Snapshot:
        """Plain data for the current frame."""
        env = self.environment()
        cables = []
        for i, w in enumerate(self.winches):
            pts = self.cable_points(i)
            length = sum(math.dist(pts[k], pts[k + 1]) for k in range(len(pts) - 1))
            cables.append(
                CableSnapshot(
                    pts, length, w.command, w.tension(), len(w.links), self._bends(pts, env), self._contacts(i)
                )
            )
        rp = self.robot.position
        return Snapshot(
            self.time, (rp.x, rp.y), self.robot.angle, tuple(cables), dict(self.offsets),
            self.max_penetration,
        )

    def words(self) -> list[str]:
        """The h-signature of every physical cable, read with the current rays (§II-C)."""
        env = self.environment()
        return [str(homotopy_word(self.cable_points(i), env)) for i in range(len(self.winches))]


def initial_layouts(
    level: Level, config: PhysicsConfig, cables: Sequence[Sequence[Point]] | None = None
) -> list[tuple[Point, ...]]:
    """Each cable's shortest path in its own class (robot to anchor) around obstacles grown by
    twice the cable radius; ``cables`` (robot to anchor polylines) default to the level's."""
    if level.robot is None:
        raise CablebotError(f"level {level.name!r} has no robot position")
    env = level.environment
    grown = VisibilityGraph(buffered(env, 2 * config.radius, quad_segs=2), level.anchors)
    out = []
    for cable, anchor in zip(cables or level.cables, level.anchors, strict=True):
        word = homotopy_word(cable, env)
        try:
            out.append(shortest_in_class(grown, level.robot, anchor, word).points)
        except NoPathError:
            out.append(tuple(cable))
    return out


# -- programs: settle, move obstacles, drive the robot -------------------------------------
@dataclass(frozen=True)
class Run:
    """The outcome of a program: the final snapshot, each cable's word, tracking errors."""

    snapshot: Snapshot
    words: tuple[str, ...]
    leg_errors: tuple[float, ...] = ()


def _finish(scene: Scene, errors: Sequence[float] = ()) -> Run:
    return Run(scene.snapshot(), tuple(scene.words()), tuple(errors))


def settle(scene: Scene, seconds: float) -> Run:
    """Hold the robot and let every winch pull with its full force for ``seconds``."""
    scene.pin(True)
    scene.set_lengths([0.0] * len(scene.winches))
    scene.step(round(seconds * scene.config.fps))
    return _finish(scene)


def run_scenario(scene: Scene, scenario: Scenario, seconds: float, settle_seconds: float = 1.0) -> Run:
    """Settle, move the obstacles along ``scenario`` (§IV-C) over ``seconds``, settle again.

    The robot is held and the winches keep the cables taut, so each cable is deformed by the
    moving obstacles without leaving its homotopy class.
    """
    settle(scene, settle_seconds)
    frames = max(1, round(seconds * scene.config.fps))
    for f in range(1, frames + 1):
        scene.move_obstacles(scenario.offsets_at(f / frames))
        scene.step()
    return settle(scene, settle_seconds)


class Player:
    """Plays a :class:`~cablebot.sandbox.physics.winch.Drive` on a scene one frame at a time (for front ends).

    Construction settles the cables with the robot held, then zeroes each winch once (the
    offset between its physical taut length and the planned one: chain stretch and the radius
    model); :meth:`advance` then commands the planned lengths and their rates (feed-forward)
    and records the tracking error whenever a leg end is passed.
    """

    def __init__(self, scene: Scene, drive: Drive, settle_seconds: float = 1.0) -> None:
        self.scene, self.drive = scene, drive
        rp = scene.robot.position
        if math.dist((rp.x, rp.y), drive.target(0.0)) > 1e-6 * max(1.0, scene.env.width):
            raise CablebotError(f"the drive starts at {drive.target(0.0)} but the robot is at {(rp.x, rp.y)}")
        settle(scene, settle_seconds)
        self.offsets = [w.length_paid() - c for w, c in zip(scene.winches, drive.commands(0.0), strict=True)]
        scene.pin(False)
        self.start = scene.frame
        self.pending = sorted(drive.leg_ends)
        self.errors: list[float] = []

    @property
    def t(self) -> float:
        """Time since the drive started."""
        return (self.scene.frame - self.start) / self.scene.config.fps

    @property
    def finished(self) -> bool:
        return self.t >= self.drive.duration - 1e-9

    def advance(self) -> None:
        """One frame of the drive."""
        fps = self.scene.config.fps
        t = self.t + 1 / fps
        now, before = self.drive.commands(t), self.drive.commands(t - 1 / fps)
        self.scene.set_lengths(
            [c + o for c, o in zip(now, self.offsets, strict=True)],
            [(a - b) * fps for a, b in zip(now, before, strict=True)],
        )
        self.scene.step()
        while self.pending and self.pending[0] <= self.t + 1e-9:
            rp = self.scene.robot.position
            self.errors.append(math.dist((rp.x, rp.y), self.drive.target(self.pending.pop(0))))


def run_drive(scene: Scene, drive: Drive, settle_seconds: float = 1.0) -> Run:
    """Settle, then free the robot and let the winches play ``drive`` to its end."""
    player = Player(scene, drive, settle_seconds)
    while not player.finished:
        player.advance()
    return _finish(scene, player.errors)
