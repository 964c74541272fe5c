"""Tour playback for the app and the notebook (paper §VI, §V-B; docs/design.md §5).

A :class:`Playback` owns a planned :class:`cablebot.core.tour.TourPlan` and a clock.  With physics on,
a pymunk scene is built with each cable laid out in its planned class and the physics
``Player`` (:mod:`cablebot.sandbox.physics.scene`) commands the winches the planned cable lengths, so the robot
is really pulled along by its cables (on the physics drive's own timing, which stops at every
vertex of the path); otherwise the planned samples are shown directly.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import Any

from cablebot.core import EMPTY, Level, Point, homotopy_word
from cablebot.sandbox.physics.polyline import robot_first

__all__ = ["Playback"]


class Playback:
    """Play ``plan`` at ``speed`` times real time; :meth:`advance` by one frame of ``dt``."""

    def __init__(self, level: Level, plan: Any, *, physics: bool = False) -> None:
        self.plan = plan
        self.env = level.environment
        self.samples = plan.samples
        self.times = [s.t for s in self.samples]
        self.t = 0.0
        self.speed = 1.0
        self.paused = False
        self.player: Any = None
        self.physics_error: str | None = None
        self.visits = self._visits(level.tasks)
        if physics:
            self._build_physics(level)

    def _build_physics(self, level: Level) -> None:
        try:
            from cablebot.sandbox.physics import scene as physics
            from cablebot.sandbox.physics.winch import drive_from_plan

            config = physics.PhysicsConfig()
            drive = drive_from_plan(self.plan, config.radius)
            layouts = physics.initial_layouts(level, config, drive.cables)
            assert level.robot is not None
            scene = physics.Scene(level.environment, level.anchors, level.robot, layouts, config,
                                  pinned=False)
            self.player = physics.Player(scene, drive)
        except Exception as exc:  # physics is optional: show the planned samples instead
            self.physics_error = f"physics off ({type(exc).__name__}: {exc})"
            self.player = None

    @property
    def scene(self) -> Any:
        return None if self.player is None else self.player.scene

    @property
    def duration(self) -> float:
        if self.player is not None:
            return float(self.player.drive.duration)
        return self.times[-1] if self.times else 0.0

    @property
    def finished(self) -> bool:
        return self.t >= self.duration - 1e-9

    def sample(self) -> Any:
        """The planned sample at the current time (the last one at or before it; the last one
        once finished, whose clock may stop a rounding error short of the last sample's time)."""
        if self.finished:
            return self.samples[-1]
        i = max(0, bisect.bisect_right(self.times, self._plan_time() + 1e-9) - 1)
        return self.samples[i]

    def _plan_time(self) -> float:
        """The plan's own time at the playback's time (the physics drive has its own timing)."""
        if self.player is None or not self.times:
            return self.t
        d = self.player.drive
        speed = d.arcs[-1] / self.times[-1] if self.times[-1] > 0 else 1.0
        return float(d.arc_at(self.t)) / speed

    def advance(self, dt: float, *, force: bool = False) -> None:
        """Move the clock one frame (``force`` single-steps while paused)."""
        if (self.paused and not force) or self.finished:
            return
        if self.player is None:
            self.t = min(self.duration, self.t + dt * self.speed)
            return
        for _ in range(max(1, round(self.speed * dt * self.player.scene.config.fps))):
            if self.player.finished:
                break
            self.player.advance()
        self.t = min(self.duration, self.player.t)

    def planned_robot(self) -> Point:
        """Where the plan has the robot now (the physical robot may lag behind it)."""
        if self.player is not None:
            x, y = self.player.drive.target(self.t)
        else:
            x, y = self.sample().robot
        return (float(x), float(y))

    def tracking_error(self) -> float | None:
        """Distance from the physical robot to the planned one (None without physics)."""
        if self.player is None:
            return None
        return math.dist(self.player.scene.snapshot().robot, self.planned_robot())

    def status_parts(self) -> list[str]:
        """The tour's part of a status line (the app's and the notebook's)."""
        state = "done" if self.finished else "paused" if self.paused else "playing"
        parts = [f"tour {state} {self.t:.1f}/{self.duration:.1f}s x{self.speed:g}"]
        err = self.tracking_error()
        if err is not None:
            parts.append(f"physics: robot {err:.1f} from the plan (hollow circle)")
        return parts

    def state(self) -> tuple[Point, list[tuple[Point, ...]], frozenset[int]]:
        """Robot position, cable polylines (robot first) and the tasks visited so far."""
        done = self.tasks_done()
        if self.player is not None:
            snap = self.player.scene.snapshot()
            return snap.robot, [robot_first(c.points, snap.robot) for c in snap.cables], done
        s = self.sample()
        return s.robot, [robot_first(c.points, s.robot) for c in s.cables], done

    def words(self) -> list[str]:
        """The cables' words now, each read from where the plan has the robot (docs/design.md §7.1).

        A physical chain's robot end drifts from the planned point, and across a ray's line
        that drift alone would change every word by a letter (paper-fig15's closed tour ends
        0.12 left of ``a``'s ray); read from the planned point, a chain homotopic to its planned
        cable reads the planner's word, so the picture, the status and the plan agree.
        """
        if self.player is None:
            return [str(c.word) or EMPTY for c in self.sample().cables]
        base = self.planned_robot()
        _, cables, _ = self.state()
        return [str(homotopy_word(c, self.env, base=base)) or EMPTY for c in cables]

    def _visits(self, tasks: Sequence[Point]) -> list[tuple[float, int]]:
        """``(plan time, task index)`` of each task's first visit along the planned samples."""
        out, start = [], 0
        for k in self.plan.order:
            if not 0 <= k < len(tasks):
                continue
            best = min(range(start, len(self.samples)), default=None,
                       key=lambda j: math.dist(self.samples[j].robot, tasks[k]))
            if best is None:
                break
            out.append((self.samples[best].t, k))
            start = best
        return out

    def tasks_done(self) -> frozenset[int]:
        """The task indices the robot has reached so far."""
        now = self._plan_time()
        return frozenset(k for t, k in self.visits if t <= now + 1e-9)
