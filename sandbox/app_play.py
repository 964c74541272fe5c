"""Tour playback for the app (paper §VI, §V-B; DESIGN §5).

A :class:`Playback` owns a planned :class:`core.tour.TourPlan` and a clock.  With physics on,
a pymunk scene (:mod:`sandbox.physics`) is built from the current cables and the winches are
commanded the planned cable lengths ``Sample.cables[i].length`` at every frame, so the robot is
really pulled along by its cables; otherwise the planned samples are shown directly.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import Any

from core.geometry import Point
from core.level import Level

__all__ = ["Playback", "robot_first"]


def robot_first(points: Sequence[Point], robot: Point) -> tuple[Point, ...]:
    """A cable polyline oriented from the robot to its anchor (the level's convention)."""
    pts = tuple((float(x), float(y)) for x, y in points)
    if pts and math.dist(pts[-1], robot) < math.dist(pts[0], robot):
        pts = pts[::-1]
    return pts


class Playback:
    """Play ``plan`` at ``speed`` times real time; :meth:`advance` by one frame of ``dt``."""

    def __init__(self, level: Level, plan: Any, *, physics: bool = False) -> None:
        self.plan = plan
        self.samples = plan.samples
        self.times = [s.t for s in self.samples]
        self.t = 0.0
        self.speed = 1.0
        self.paused = False
        self.scene: Any = None
        self.physics_error: str | None = None
        self.visits = self._visits(level.tasks)
        if physics:
            self._build_physics(level)

    def _build_physics(self, level: Level) -> None:
        try:
            from .physics import Scene

            self.scene = Scene.from_level(level, pinned=False)
        except Exception as exc:  # physics is optional: show the planned samples instead
            self.physics_error = f"physics off ({type(exc).__name__}: {exc})"
            self.scene = None

    @property
    def duration(self) -> float:
        return self.times[-1] if self.times else 0.0

    @property
    def finished(self) -> bool:
        return self.t >= self.duration

    def sample(self) -> Any:
        """The planned sample at the current time (the last one at or before it)."""
        i = max(0, bisect.bisect_right(self.times, self.t) - 1)
        return self.samples[i]

    def advance(self, dt: float, *, force: bool = False) -> None:
        """Move the clock one frame (``force`` single-steps while paused)."""
        if (self.paused and not force) or self.finished:
            return
        self.t = min(self.duration, self.t + dt * self.speed)
        if self.scene is not None:
            frames = max(1, round(self.speed))
            for _ in range(frames):
                self.scene.set_lengths(self._lengths(self.scene.time + 1 / self.scene.config.fps))
                self.scene.step(1)

    def _lengths(self, t: float) -> list[float]:
        i = max(0, bisect.bisect_right(self.times, t) - 1)
        return [c.length for c in self.samples[i].cables]

    def state(self) -> tuple[Point, list[tuple[Point, ...]], frozenset[int]]:
        """Robot position, cable polylines (robot first) and the number of tasks done."""
        s = self.sample()
        done = self.tasks_done()
        if self.scene is not None:
            snap = self.scene.snapshot()
            return snap.robot, [robot_first(c.points, snap.robot) for c in snap.cables], done
        return s.robot, [robot_first(c.points, s.robot) for c in s.cables], done

    def _visits(self, tasks: Sequence[Point]) -> list[tuple[float, int]]:
        """``(time, task index)`` of each task's first visit along the planned samples."""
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
        return frozenset(k for t, k in self.visits if t <= self.t + 1e-9)
