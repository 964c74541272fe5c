"""The physics half of scenario playback: cables pushed by really moving obstacles (§IV-C, docs/design.md §5).

A :class:`PhysicsTrack` keeps one pymunk scene (:mod:`cablebot.sandbox.physics.scene`) per scenario: the
robot is held, the winches keep the cables taut, and the scenario's obstacles are kinematic
bodies moved along their waypoints frame by frame, so the chains are pushed by the obstacles
themselves, not by the planner.  The playback asks for the cables at a scenario time ``s``; the
track steps its scene forward to ``s`` (going back means starting that scenario's scene again).
The words read off the chains are an independent check of the revision: they must equal the
revised words wherever no two rays coincide.
"""

from __future__ import annotations

from typing import Any

from cablebot.core import CablebotError, Level, Point, Scenario

from . import scene as physics
from .polyline import robot_first

__all__ = ["PhysicsTrack"]

SETTLE_SECONDS = 1.0
"""How long the winches pull before the obstacles start to move."""


class PhysicsTrack:
    """Physical cables of ``level`` under each scenario, ``move_seconds`` of motion each."""

    def __init__(self, level: Level, move_seconds: float) -> None:
        if level.robot is None or not level.cables:
            raise CablebotError(f"level {level.name!r} has no robot and cables to simulate")
        self.level = level
        self.config = physics.PhysicsConfig()
        self.frames = max(1, round(move_seconds * self.config.fps))
        self._scene: Any = None
        self._key: tuple[str, int] | None = None  # (scenario name, frames done)

    def _start(self, sc: Scenario) -> Any:
        scene = physics.Scene.from_level(self.level, self.config, moving=list(sc.moves))
        physics.settle(scene, SETTLE_SECONDS)
        return scene

    def cables_at(self, sc: Scenario, s: float) -> tuple[tuple[tuple[Point, ...], ...], float]:
        """The chains (robot first) when ``sc`` has run to time ``s``, and the deepest penetration."""
        target = round(min(max(s, 0.0), 1.0) * self.frames)
        if self._key is None or self._key[0] != sc.name or self._key[1] > target:
            self._scene, self._key = self._start(sc), (sc.name, 0)
        done = self._key[1]
        for f in range(done + 1, target + 1):
            self._scene.move_obstacles(sc.offsets_at(f / self.frames))
            self._scene.step()
        self._key = (sc.name, target)
        snap = self._scene.snapshot()
        cables = tuple(robot_first(c.points, snap.robot) for c in snap.cables)
        return cables, float(snap.max_penetration)
