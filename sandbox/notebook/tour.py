"""The notebook widget's tour controls (paper §VI, §V-B): plan, play / pause, step, speed, physics.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget` with the app's controls
(:mod:`cablebot.sandbox.model.playback` plays the plan): space is :meth:`TourControls.toggle_play`,
``n`` :meth:`~TourControls.step`, ``-`` / ``=`` :meth:`~TourControls.slower` /
:meth:`~TourControls.faster`, ``y`` :meth:`~TourControls.set_physics`, escape
:meth:`~TourControls.stop`.  In a kernel the tour plays on a timer; :meth:`~TourControls.run`
plays it at once (scripts, stored notebooks).
"""

from __future__ import annotations

import time
from typing import Any

from cablebot.core import CablebotError, plan_tour
from cablebot.sandbox.model.playback import Playback

from .host import WidgetHost

__all__ = ["TourControls", "TICK"]

TICK = 1 / 30
"""Seconds between tour frames while playing (and the step of :meth:`TourControls.run`)."""


class TourControls(WidgetHost):
    """Tour playback for the widget; it provides the model, the controls and the redraw."""

    playback: Playback | None
    physics_box: Any
    _plan_edits: int
    _last_tick: float

    def plan(self) -> Any:
        """Plan the tour in the highlighted workspace (§VI), ready to play from its start."""

        m = self.model
        m.settle()
        if m.robot is None:
            raise CablebotError(f"level {self.level.name!r} has no robot: no tour")
        if not m.tasks:
            raise CablebotError("there are no tasks: click in free space to add some, then plan")
        outside = [i for i, t in enumerate(m.tasks) if m.workspaces and not m.workspaces[m.selected].contains(t)]
        if outside:
            listed = ", ".join(f"t{i + 1} ({m.tasks[i][0]:g}, {m.tasks[i][1]:g})" for i in outside)
            raise CablebotError(f"{listed} outside workspace #{m.selected + 1}: move or remove "
                                f"{'it' if len(outside) == 1 else 'them'}, or highlight another workspace")
        level = m.to_level()
        plan = plan_tour(level, workspace=m.selected, boundaries=m.workspaces)
        m.stop_scenarios()  # a tour and the scenarios do not play at once, as in the app
        self.playback = Playback(level, plan, physics=self.physics_box.value)
        self.playback.paused = True
        self._plan_edits = m.edits
        self.message = self.playback.physics_error or (
            f"tour: {len(plan.order)} tasks, length {plan.length:.1f}")
        self.redraw()
        return plan

    def play(self) -> None:
        """Play the tour (planning it first if the scene changed), on a timer in a kernel."""
        if self.playback is None or self._plan_edits != self.model.edits or self.playback.finished:
            self.plan()
        assert self.playback is not None
        self.playback.paused = False
        self._last_tick = time.perf_counter()
        self._later("tour", TICK, self._tour_timer)
        self.redraw()

    def pause(self) -> None:
        if self.playback is not None:
            self.playback.paused = True
            self.redraw()

    def toggle_play(self) -> None:
        """Play / pause, as the app's space bar."""
        if self.playback is not None and not self.playback.paused and not self.playback.finished:
            self.pause()
        else:
            self.play()

    def step(self) -> None:
        """One step of a paused tour (the app's ``n``)."""
        if self.playback is None:
            self.plan()
        assert self.playback is not None
        self.playback.paused = True
        self.playback.advance(10 * TICK / 2, force=True)
        self.redraw()

    def _set_speed(self, factor: float) -> None:
        if self.playback is None:
            raise CablebotError("plan a tour first")
        self.playback.speed = max(0.25, min(16.0, self.playback.speed * factor))
        self.message = f"speed {self.playback.speed:g}x"
        self.redraw()

    def slower(self) -> None:
        self._set_speed(0.5)

    def faster(self) -> None:
        self._set_speed(2.0)

    def stop(self) -> None:
        self.playback = None
        self.redraw()

    def set_physics(self, on: bool) -> None:
        """Physics for the next tour: pymunk cables pull the robot (§V-B) instead of the plan's samples."""
        self._quiet(lambda: setattr(self.physics_box, "value", bool(on)))
        self.message = f"physics {'on' if on else 'off'} (next tour)"
        if self.playback is not None:
            self.plan()
        self.redraw()

    def run(self, seconds: float) -> None:
        """Play the tour for ``seconds`` of its time at once (scripts; the timer does it live)."""
        if self.playback is None:
            self.plan()
        assert self.playback is not None
        for _ in range(max(1, round(seconds / TICK))):
            self.playback.advance(TICK, force=True)
        self.redraw()

    def _tour_timer(self) -> None:
        pb = self.playback
        if pb is None or pb.paused or pb.finished:
            return
        now = time.perf_counter()
        pb.advance(min(0.2, now - self._last_tick))
        self._last_tick = now
        self.redraw()
        self._later("tour", TICK, self._tour_timer)

