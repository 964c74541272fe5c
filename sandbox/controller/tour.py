"""The controller's tour actions: plan, play / pause, step, speed, stop, physics (paper §VI, §V-B).

The rule of tours is the planner's (:func:`cablebot.core.plan_tour`, docs/design.md §7.3): a tour
moves the robot inside the workspace its cables define (§IV-A), and it refuses, naming them, the
tasks outside it.  The sandbox's cables are physical and cannot be re-wound by a tour, so
:func:`check_tour` refuses a tour in another highlighted workspace, naming the re-rig the planner
finds it would need (:func:`cablebot.core.workspace_rerig`); the window and the notebook both ask here.
"""

from __future__ import annotations

import time
from typing import Any

from cablebot.core import (
    CablebotError,
    Level,
    OutsideWorkspaceError,
    TourPlan,
    describe_rerig,
    plan_tour,
    workspace_rerig,
)
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.progress import count

from .base import ControllerBase, action

__all__ = ["TourActions", "check_tour", "STEP_SECONDS", "SPEEDS"]

STEP_SECONDS = 1 / 6
"""How far one step of a paused tour advances it (the window's ``n``, the notebook's *step*)."""
SPEEDS = (0.25, 16.0)
"""The slowest and fastest playback speed."""


def check_tour(model: Any, level: Level) -> None:
    """Why no tour can be planned in the model's highlighted workspace, as a
    :class:`~cablebot.core.errors.CablebotError` (nothing when one can); ``level`` is the model's.

    A tour needs a robot and tasks, and the cables' own workspace listed (the picture
    highlights where the tour runs).  Another highlighted workspace needs other cable classes:
    the refusal names the cables that would change (the planner's re-rig).  Whether every task
    lies in the cables' own workspace is the planner's to say (:func:`cablebot.core.plan_tour`)."""
    m = model
    if m.robot is None:
        raise CablebotError("this level has no robot: nothing to play")
    if not m.tasks:
        raise CablebotError("there are no tasks: click in free space to add some, then plan")
    if m.own is None:
        raise CablebotError("no tour: the cables' own workspace is not listed (longer than L "
                            "or invalid); raise L with ] until it is")
    if m.selected != m.own:
        try:
            why = f"it re-rigs the cables ({describe_rerig(workspace_rerig(level, m.workspaces[m.selected]))})"
        except OutsideWorkspaceError:
            why = "it does not hold the robot"
        raise CablebotError(
            f"no tour in workspace #{m.selected + 1}: {why}, and a cable cannot change class without moving; "
            f"tab to #{m.own + 1}, the cables' own")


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
        level = m.to_level()
        check_tour(m, level)
        t0 = time.perf_counter()
        plan = plan_tour(level, boundaries=m.workspaces)  # the planner's rule: the cables' own workspace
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
        """Physics for the tour and the scenarios: pymunk cables pull the robot (§V-B).  A tour
        already planned is planned again with it, paused at its start."""
        self.physics = bool(on)
        state = "on" if self.physics else "off"
        if self.playback is not None:
            self.plan()
            self.message = f"physics {state}: the tour is planned again (space plays it)"
        else:
            self.message = f"physics {state} (next tour or scenarios)"

    @action
    def run_tour(self, seconds: float, tick: float) -> None:
        """Play ``seconds`` of the tour at once in steps of ``tick`` (scripts; a timer does it live)."""
        if self.playback is None:
            self.plan()
        assert self.playback is not None
        for _ in range(max(1, round(seconds / tick))):
            self.playback.advance(tick, force=True)
