"""The controller's tour actions: plan, play / pause, step, speed, stop, physics (paper §VI, §V-B).

The one rule of tours is :func:`check_tour`: a tour moves the robot inside the workspace its
cables define (§IV-A).  A cable cannot change class without moving, so a tour in another
workspace is refused, not faked; the window and the notebook both ask here.
"""

from __future__ import annotations

import time
from typing import Any

from cablebot.core import CablebotError, TourPlan, plan_tour
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.progress import count

from .base import ControllerBase, action

__all__ = ["TourActions", "check_tour", "STEP_SECONDS", "SPEEDS"]

STEP_SECONDS = 1 / 6
"""How far one step of a paused tour advances it (the window's ``n``, the notebook's *step*)."""
SPEEDS = (0.25, 16.0)
"""The slowest and fastest playback speed."""


def check_tour(model: Any) -> None:
    """Why no tour can be planned in the model's highlighted workspace, as a
    :class:`~cablebot.core.errors.CablebotError` (nothing when one can).

    A tour needs a robot and tasks, and it runs in the cables' own workspace (§IV-A): its sides
    are the classes the cables are in, and a cable cannot change class without moving.  Every
    task must lie in that workspace."""
    m = model
    if m.robot is None:
        raise CablebotError("this level has no robot: nothing to play")
    if not m.tasks:
        raise CablebotError("there are no tasks: click in free space to add some, then plan")
    if m.own is None:
        raise CablebotError("no tour: the cables' own workspace is not listed (longer than L "
                            "or invalid); raise L with ] until it is")
    if m.selected != m.own:
        raise CablebotError(
            f"no tour in workspace #{m.selected + 1}: its sides need other cable classes, and "
            f"a cable cannot change class without moving; tab to #{m.own + 1}, the cables' own")
    outside = [i for i, t in enumerate(m.tasks) if not m.workspaces[m.own].contains(t)]
    if outside:
        listed = ", ".join(f"t{i + 1} ({m.tasks[i][0]:g}, {m.tasks[i][1]:g})" for i in outside)
        raise CablebotError(f"{listed} outside the cables' own workspace #{m.own + 1}: move or remove "
                            f"{'it' if len(outside) == 1 else 'them'}")


class TourActions(ControllerBase):
    """Planning and playing the multi-task tour (§VI) in the cables' own workspace."""

    @action
    def plan(self) -> TourPlan:
        """Plan the tour in the highlighted workspace (§VI), paused at its start."""
        m = self.model
        m.settle(partial=True)  # the cables' own workspace is enough to plan in
        if not m.workspaces:
            m.settle()
        self.end_tour()
        m.settle()
        check_tour(m)
        level = m.to_level()
        t0 = time.perf_counter()
        plan = plan_tour(level, workspace=m.selected, boundaries=m.workspaces)
        self.plan_seconds = time.perf_counter() - t0
        m.stop_scenarios()  # a tour and the scenarios do not play at once
        self.playback = Playback(level, plan, physics=self.physics)
        self.playback.paused = True
        self._plan_edits = m.edits
        self.message = self.playback.physics_error or (
            f"tour: {count(len(plan.order), 'task')}, length {plan.length:.1f}")
        return plan

    @property
    def _current(self) -> bool:
        """Is the tour planned for the scene as it is, and not over?"""
        pb = self.playback
        return pb is not None and not pb.finished and self._plan_edits == self.model.edits

    @action
    def play(self) -> Playback:
        """Play the tour (planned again when the scene changed or it ended)."""
        if not self._current:
            self.plan()
        assert self.playback is not None
        self.playback.paused = False
        return self.playback

    @action
    def toggle_play(self) -> None:
        """Play / pause (the window's space bar, the notebook's play button)."""
        pb = self.playback
        if self._current and pb is not None and not pb.paused:
            pb.paused = True
            self.message = "tour paused (space: play)"
        elif self._current and pb is not None:
            pb.paused = False
            self.message = "tour playing (space: pause)"
        else:
            self.play()

    @action
    def pause(self) -> None:
        if self.playback is not None:
            self.playback.paused = True
            self.message = "tour paused (space: play)"

    @action
    def step(self) -> None:
        """One step of a paused tour, planned first if there is none (the window's ``n``)."""
        if self.playback is None:
            self.plan()
        assert self.playback is not None
        self.playback.paused = True
        self.playback.advance(STEP_SECONDS, force=True)
        self.message = f"tour step: t = {self.playback.t:.1f} s"

    @action
    def set_speed(self, factor: float) -> None:
        """Play ``factor`` times faster (the window's ``-`` / ``=``)."""
        if self.playback is None:
            raise CablebotError("plan a tour first (space)")
        self.playback.speed = max(SPEEDS[0], min(SPEEDS[1], self.playback.speed * factor))
        self.message = f"speed {self.playback.speed:g}x"

    @action
    def stop(self) -> None:
        """Stop the tour (the robot and cables stay where it left them) and the scenarios."""
        touring = self.playback is not None
        self.end_tour()
        self.model.stop_scenarios()
        self.message = ("tour stopped: the robot and cables stay where it left them" if touring
                        else "stopped")

    @action
    def set_physics(self, on: bool) -> None:
        """Physics for the next tour and scenarios: pymunk cables pull the robot (§V-B)."""
        self.physics = bool(on)
        self.message = f"physics {'on' if self.physics else 'off'} (next tour or scenarios)"

    @action
    def run_tour(self, seconds: float, tick: float) -> None:
        """Play ``seconds`` of the tour at once in steps of ``tick`` (scripts; a timer does it live)."""
        if self.playback is None:
            self.plan()
        assert self.playback is not None
        for _ in range(max(1, round(seconds / tick))):
            self.playback.advance(tick, force=True)
