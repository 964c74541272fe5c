"""The notebook widget's what-if controls: scenario playback (§IV-C) and the rig design what-if.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget`, with the app's behaviour
(:mod:`cablebot.sandbox.controller.whatif` is the code both share):

- **scenarios** (the app's ``m``, space, ``,`` ``.``, arrows): pick one of the level's potential
  configurations (or all in turn), play / pause, step from stage to stage (a point crossing a
  ray, Table I's rows), scrub the clock with a slider, stop; :meth:`WhatIfControls.play_scenarios`,
  :meth:`~WhatIfControls.step_stage`, :meth:`~WhatIfControls.scrub`, :meth:`~WhatIfControls.run_scenarios`;
- **drag what-if**: dragging an obstacle lists its stages and words on the canvas; dragging a
  winch shows the heat strip of its positions along the walls (:meth:`~WhatIfControls.show_strip`
  keeps one on screen for a script);
- **design** (the app's ``d`` / shift-``d``): search the best winch positions in the
  background, choose one, apply it (:meth:`~WhatIfControls.design`, :meth:`~WhatIfControls.apply_design`).

In a kernel the scenarios play on a timer and the strip and sweep fill in as they arrive;
elsewhere the methods wait for their results, so a script reads them at once.
"""

from __future__ import annotations

import html
import time
from collections.abc import Sequence
from typing import Any

from cablebot.core import CablebotError
from cablebot.sandbox.controller.whatif import scenario_choices, start_scenarios, tick_scenarios
from cablebot.sandbox.model.design import WhatIf

from .host import WidgetHost, running_loop
from .tour import TICK

__all__ = ["WhatIfControls"]

POLL = 0.05
"""Seconds between looks for finished strip cells and sweep results."""


class WhatIfControls(WidgetHost):
    """Scenario and design controls for the widget; it provides the model, the redraw and timers."""

    playback: Any
    physics_box: Any
    whatif: WhatIf

    # -- widgets ----------------------------------------------------------------------
    def _build_whatif_controls(self) -> None:
        w, small = self.w, self.w.Layout(width="auto")
        self.scenario_picker = w.Dropdown(description="scenario", layout=w.Layout(width="200px"))
        labels = ("▶ play / pause scenarios", "◀ stage", "stage ▶", "stop scenarios")
        self.scenario_play_button, self.stage_back_button, self.stage_next_button, self.scenario_stop_button = (
            w.Button(description=d, layout=small) for d in labels)
        self.scenario_clock = w.FloatSlider(description="t (s)", min=0, max=1, step=0.05, readout_format=".1f")
        self.design_button = w.Button(description="design winches", layout=small)
        self.objective_button = w.Button(description="objective: area", layout=small)
        self.design_picker = w.Dropdown(description="design", layout=w.Layout(width="150px"))
        self.apply_button, self.close_design_button = (
            w.Button(description=d, layout=small) for d in ("apply", "close"))
        self.design_html = w.HTML()

    def _wire_whatif(self) -> None:
        g = self._guard
        self.scenario_play_button.on_click(lambda _b: g(self.toggle_scenarios))
        self.stage_back_button.on_click(lambda _b: g(self.step_stage, -1))
        self.stage_next_button.on_click(lambda _b: g(self.step_stage, 1))
        self.scenario_stop_button.on_click(lambda _b: g(self.stop_scenarios))
        self.scenario_clock.observe(lambda ch: g(self._clock_moved, ch["new"]), names="value")
        self.scenario_picker.observe(lambda ch: g(self._pick_scenario, ch["new"]), names="value")
        self.design_button.on_click(lambda _b: g(self.design, False))
        self.objective_button.on_click(lambda _b: g(self.cycle_objective))
        self.design_picker.observe(lambda ch: g(self.choose_design, ch["new"]), names="value")
        self.apply_button.on_click(lambda _b: g(self.apply_design))
        self.close_design_button.on_click(lambda _b: g(self.close_design))

    def _whatif_box(self) -> Any:
        w = self.w
        return w.VBox([
            w.HBox([self.scenario_picker, self.scenario_play_button, self.stage_back_button,
                    self.stage_next_button, self.scenario_stop_button]),
            self.scenario_clock,
            w.HBox([self.design_button, self.objective_button, self.design_picker, self.apply_button,
                    self.close_design_button]),
            self.design_html])

    def _new_whatif(self) -> None:
        """A what-if for the freshly loaded model (its strip is scored on a worker thread)."""
        if hasattr(self, "whatif"):
            self.whatif.close()
        self.whatif = WhatIf(self.model, mode="thread")
        options = [(label, k) for k, (label, _) in enumerate(scenario_choices(self.level))]
        self._quiet(lambda: setattr(self.scenario_picker, "options", options if self.level.scenarios else []))

    # -- scenarios (§IV-C) ----------------------------------------------------------------
    def play_scenarios(self, which: Sequence[str | int] | None = None, *, physics: bool | None = None) -> Any:
        """Play the level's scenarios (all, or ``which`` by name or 0-based index) on the
        highlighted workspace; returns the player (:class:`~cablebot.sandbox.model.scenarios.ScenarioPlayer`)."""
        if not self.level.scenarios:
            raise CablebotError(f"level {self.level.name!r} has no scenarios (potential configurations)")
        self.playback = None  # a tour and the scenarios do not play at once, as in the app
        on = self.physics_box.value if physics is None else physics
        self.message = start_scenarios(self.model, None if which is None else list(which), on)
        self._scenario_edits = self.model.edits
        sp = self.model.scenario
        self._quiet(lambda: self._sync_clock(which))
        self._last_scenario_tick = time.perf_counter()
        self._later("scenario", TICK, self._scenario_timer)
        self.redraw()
        return sp

    def _sync_clock(self, which: Sequence[str | int] | None = None) -> None:
        """The slider's range and the picker's choice for the player just started."""
        sp = self.model.scenario
        if sp is None:
            return
        self._show_clock(sp)
        names = [s.name for s in self.level.scenarios]
        chosen = None if which is None else [names[x] if isinstance(x, int) else str(x) for x in which]
        for k, (_, c) in enumerate(scenario_choices(self.level)):
            if c == chosen:
                self.scenario_picker.value = k

    def _pick_scenario(self, k: int | None) -> None:
        """Another choice in the picker: it plays at once if scenarios are playing."""
        if k is not None and self.model.scenario is not None:
            self.play_scenarios(scenario_choices(self.level)[k][1])

    def _player(self) -> Any:
        sp = self.model.scenario
        if sp is None:
            choice = self.scenario_picker.value
            sp = self.play_scenarios(scenario_choices(self.level)[choice or 0][1])
            sp.paused = True
        return sp

    def toggle_scenarios(self) -> None:
        """Play / pause the scenarios (the picked one, started if none plays; from the start once done)."""
        sp = self.model.scenario
        if sp is None:
            self.play_scenarios(scenario_choices(self.level)[self.scenario_picker.value or 0][1])
            return
        if sp.finished:
            sp.scrub(0.0)
            sp.paused = False
        else:
            sp.toggle()
        self._last_scenario_tick = time.perf_counter()
        self._later("scenario", TICK, self._scenario_timer)
        self.redraw()

    def step_stage(self, direction: int = 1) -> float:
        """Pause and jump to the next (``-1``: previous) stage or result; returns the clock."""
        t = self._player().step(direction)
        self.redraw()
        return float(t)

    def scrub(self, t: float) -> None:
        """Set the scenarios' clock to ``t`` seconds (paused)."""
        sp = self._player()
        sp.paused = True
        sp.scrub(t)
        self.redraw()

    def _clock_moved(self, t: float) -> None:
        """The slider moved.  The browser echoes the clock the kernel showed (rounded to the
        slider's step): that is no scrub, which would pause the playback; a larger jump is."""
        if abs(t - getattr(self, "_clock_shown", -1.0)) > 1.5 * self.scenario_clock.step:
            self.scrub(t)

    def run_scenarios(self, seconds: float) -> None:
        """Play ``seconds`` of the scenarios at once (scripts; the timer does it live)."""
        sp = self._player()
        sp.paused = False
        for _ in range(max(1, round(seconds / TICK))):
            sp.advance(TICK)
        self.redraw()

    def stop_scenarios(self) -> None:
        self.model.stop_scenarios()
        self.redraw()

    def _tick_scenarios(self, dt: float) -> None:
        msg = tick_scenarios(self.model, dt, getattr(self, "_scenario_edits", None))
        if msg is not None:
            self.message = msg

    def _scenario_timer(self) -> None:
        sp = self.model.scenario
        if sp is None or sp.paused or sp.finished:
            return
        now = time.perf_counter()
        self._tick_scenarios(min(0.2, now - self._last_scenario_tick))
        self._last_scenario_tick = now
        self.redraw()
        self._later("scenario", TICK, self._scenario_timer)

    # -- the rig design what-if ----------------------------------------------------------
    def show_strip(self, i: int) -> Any:
        """The heat strip of winch ``i`` (0-based, c{i+1}), as a drag of it shows it, kept on
        screen until the next drag or :meth:`clear_strip`; it waits for all cells (a drag does not)."""
        if not 0 <= i < len(self.model.anchors):
            raise CablebotError(f"no winch c{i + 1}; the scene has {len(self.model.anchors)}")
        strip = self.whatif.strip_for(i)
        self._wait_whatif(True)
        return strip

    def clear_strip(self) -> None:
        self.whatif.clear_strip()
        self.redraw()

    def design(self, wait: bool = True) -> list[str]:
        """Search the best winch positions for the scene and open the panel; returns its lines.
        ``wait=False`` (the button) lets a kernel fill the panel in as the sweep goes."""
        self.whatif.start_design()
        self._wait_whatif(wait)
        return self.whatif.panel_lines()

    def cycle_objective(self) -> str:
        """Score designs and strips by the next objective the scene supports."""
        name = self.whatif.cycle_objective()
        self.message = f"design objective: {name}"
        self.redraw()
        return name

    def choose_design(self, k: int | None) -> None:
        if k is not None:
            self.whatif.choose(int(k))
            self.redraw()

    def apply_design(self) -> bool:
        """Put the chosen design's winches into the scene (one undo step); True if they moved."""
        if self.whatif.result is None:
            raise CablebotError("run the design search first (design winches)")
        changed = self.whatif.apply()
        self.message = self.whatif.message
        self._edited()
        return changed

    def close_design(self) -> None:
        self.whatif.close_panel()
        self.redraw()

    def _whatif_key(self, name: str, shift: bool) -> bool:
        """The app's scenario and design keys; True if ``name`` was one."""
        wi = self.whatif
        if wi.panel_open and (name in ("enter", "return", "escape") or name in "123456789" and len(name) == 1):
            if name in ("enter", "return"):
                self.apply_design()
            elif name == "escape":
                self.close_design()
            else:
                self.choose_design(int(name) - 1)
        elif self.model.scenario is not None and name in (",", ".", " ", "space"):
            if name in (",", "."):
                self.step_stage(-1 if name == "," else 1)
            else:
                self.toggle_scenarios()
        elif name == "d":
            self.message = f"design objective: {self.cycle_objective()}" if shift else self.message
            if not shift:
                self.design(wait=False)
        else:
            return False
        return True

    def _wait_whatif(self, wait: bool) -> None:
        if wait or running_loop() is None:
            self.whatif.settle()
        self.redraw()
        self._poll_whatif()

    def _poll_whatif(self) -> None:
        if self.whatif.poll():
            self.redraw()
        if self.whatif.busy:
            self._later("whatif", POLL, self._poll_whatif)

    def _show_whatif(self) -> None:
        """The design panel's text and choices, and the scenario clock, beside the canvas."""
        wi = self.whatif
        self.design_html.value = f"<pre>{html.escape(chr(10).join(wi.panel_lines()))}</pre>" if wi.panel_open else ""
        self.objective_button.description = f"objective: {wi.objective}"
        options = [(f"{k + 1}", k) for k in range(len(wi.result.best))] if wi.result is not None else []
        if list(self.design_picker.options) != options:
            self.design_picker.options = options
        self.design_picker.value = wi.chosen if options else None
        sp = self.model.scenario
        if sp is not None:
            self._show_clock(sp)

    def _show_clock(self, sp: Any) -> None:
        """The slider at the player's clock, rounded to its step (the browser has nothing to round)."""
        step = self.scenario_clock.step
        self.scenario_clock.max = max(sp.duration, step)
        self._clock_shown = self.scenario_clock.value = round(round(sp.t / step) * step, 6)
