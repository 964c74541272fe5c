"""The controller's scenario actions: play the level's potential configurations (paper §IV-C, Table I).

The window's ``m`` cycles all scenarios, each alone, off; space plays and pauses, ``,`` ``.`` step
from stage to stage (a point crossing a ray), the arrows scrub the clock.  The notebook's picker,
buttons and slider call the same methods.  An edit stops the scenarios (their stages were
computed for the old scene): :meth:`~cablebot.sandbox.controller.base.ControllerBase._after`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cablebot.core import CablebotError

from .base import ControllerBase, action
from .whatif import scenario_choices, start_scenarios

__all__ = ["ScenarioActions", "SCRUB_SECONDS"]

SCRUB_SECONDS = 0.5
"""How far one arrow key moves the scenarios' clock."""


class ScenarioActions(ControllerBase):
    """Scenario playback over the highlighted workspace."""

    @action
    def play_scenarios(self, which: Sequence[str | int] | None = None, *, physics: bool | None = None) -> Any:
        """Play the level's scenarios (all, or ``which`` by name or 0-based index) on the
        highlighted workspace; returns the :class:`~cablebot.sandbox.model.scenarios.ScenarioPlayer`."""
        if not self.level.scenarios:
            raise CablebotError(f"level {self.level.name!r} has no scenarios (potential configurations)")
        self.end_tour()  # a tour and the scenarios do not play at once
        on = self.physics if physics is None else physics
        chosen = None if which is None else list(which)
        self.message = start_scenarios(self.model, chosen, on)  # type: ignore[arg-type]
        self._scenario_edits = self.model.edits
        return self.model.scenario

    @action
    def cycle_scenarios(self) -> None:
        """The window's ``m``: all scenarios, then each alone, then off."""
        choices = [which for _, which in scenario_choices(self.level)]
        if not self.level.scenarios:
            raise CablebotError(f"level {self.level.name!r} has no scenarios (potential configurations)")
        self._scenario_choice = k = (self._scenario_choice + 1) % (len(choices) + 1)
        if k == len(choices):
            self.model.stop_scenarios()
            self.message = "scenarios off"
            return
        self.play_scenarios(choices[k])
        self.message += " (y: physics, m: next choice)"

    @action
    def ensure_scenarios(self, which: Sequence[str | int] | None = None) -> Any:
        """The scenarios playing, or ``which`` started paused (the notebook's stage buttons and
        slider work before its play button)."""
        if self.model.scenario is None:
            self.play_scenarios(which).paused = True
        return self.model.scenario

    def _player(self) -> Any:
        sp = self.model.scenario
        if sp is None:
            raise CablebotError("m plays the level's scenarios first")
        return sp

    @action
    def toggle_scenarios(self) -> None:
        """Play / pause the scenarios (from the start again once they are done)."""
        sp = self._player()
        if sp.finished:
            sp.scrub(0.0)
            sp.paused = False
        else:
            sp.toggle()
        self.message = f"scenarios {'paused' if sp.paused else 'playing'}"

    @action
    def step_stage(self, direction: int = 1) -> float:
        """Pause and jump to the next (``-1``: previous) stage or result; returns the clock."""
        t = float(self._player().step(direction))
        self.message = f"scenarios at {t:.1f} s"
        return t

    @action
    def scrub(self, t: float) -> None:
        """Set the scenarios' clock to ``t`` seconds (paused)."""
        sp = self._player()
        sp.paused = True
        sp.scrub(t)
        self.message = f"scenarios at {sp.t:.1f} s"

    @action
    def scrub_by(self, dt: float) -> None:
        """Move the scenarios' clock by ``dt`` seconds (the window's arrows; paused)."""
        self.scrub(self._player().t + dt)

    @action
    def stop_scenarios(self) -> None:
        self.model.stop_scenarios()
        self.message = "scenarios off"

    @action
    def run_scenarios(self, seconds: float, tick: float) -> None:
        """Play ``seconds`` of the scenarios at once in steps of ``tick`` (scripts)."""
        sp = self._player()
        sp.paused = False
        for _ in range(max(1, round(seconds / tick))):
            sp.advance(tick)
