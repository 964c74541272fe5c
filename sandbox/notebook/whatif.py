"""The notebook widget's what-if panel: scenario playback (§IV-C) and the rig design what-if (§VII).

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget` over the controller's
actions (:class:`~cablebot.sandbox.controller.scenarios.ScenarioActions`,
:class:`~cablebot.sandbox.controller.design.DesignActions`), the window's ``m``, space, ``,``
``.``, arrows and ``d``:

- **scenarios**: pick one of the level's potential configurations (or all in turn), play /
  pause, step from stage to stage (a point crossing a ray, Table I's rows), scrub the clock with
  a slider, stop; :meth:`WhatIfControls.play_scenarios`, :meth:`~WhatIfControls.step_stage`,
  :meth:`~WhatIfControls.scrub`, :meth:`~WhatIfControls.run_scenarios`;
- **drag what-if**: dragging an obstacle lists its stages and words on the canvas; dragging a
  winch shows the heat strip of its positions along the walls (:meth:`~WhatIfControls.show_strip`
  keeps one on screen for a script);
- **design**: search the best winch positions in the background, choose one, apply it
  (:meth:`~WhatIfControls.design`, :meth:`~WhatIfControls.apply_design`).

In a kernel the scenarios play on the widget's timer and the strip and sweep fill in as they
arrive; elsewhere the methods wait for their results, so a script reads them at once.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

from cablebot.sandbox.controller.whatif import scenario_choices

from .host import TICK, WidgetHost, running_loop

__all__ = ["WhatIfControls"]


class WhatIfControls(WidgetHost):
    """Scenario and design controls for the widget."""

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
        self._clock_shown = -1.0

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
        return self.w.VBox([self._scenario_box(), self._design_box()])

    def _scenario_box(self) -> Any:
        w = self.w
        return w.VBox([
            w.HBox([self.scenario_picker, self.scenario_play_button, self.stage_back_button,
                    self.stage_next_button, self.scenario_stop_button], layout=w.Layout(flex_flow="row wrap")),
            self.scenario_clock])

    def _design_box(self) -> Any:
        w = self.w
        return w.VBox([
            w.HBox([self.design_button, self.objective_button, self.design_picker, self.apply_button,
                    self.close_design_button], layout=w.Layout(flex_flow="row wrap")),
            self.design_html])

    def _new_whatif(self) -> None:
        """The scenario picker for the freshly loaded level."""
        options = [(label, k) for k, (label, _) in enumerate(scenario_choices(self.level))]
        self.scenario_picker.options = options if self.level.scenarios else []

    def _picked(self) -> list[str] | None:
        return scenario_choices(self.level)[self.scenario_picker.value or 0][1]

    # -- scenarios (§IV-C) ----------------------------------------------------------------
    def play_scenarios(self, which: Sequence[str | int] | None = None, *, physics: bool | None = None) -> Any:
        """Play the level's scenarios (all, or ``which`` by name or 0-based index) on the
        highlighted workspace; returns the player (:class:`~cablebot.sandbox.model.scenarios.ScenarioPlayer`)."""
        sp = self._do(self.controller.play_scenarios, which, physics=physics)
        self._quiet(lambda: self._pick(which))
        return sp

    def _pick(self, which: Sequence[str | int] | None) -> None:
        """The picker shows the choice just started."""
        names = [s.name for s in self.level.scenarios]
        chosen = None if which is None else [names[x] if isinstance(x, int) else str(x) for x in which]
        for k, (_, c) in enumerate(scenario_choices(self.level)):
            if c == chosen:
                self.scenario_picker.value = k

    def _pick_scenario(self, k: int | None) -> None:
        """Another choice in the picker: it plays at once if scenarios are playing."""
        if k is not None and self.controller.model.scenario is not None:
            self.play_scenarios(scenario_choices(self.level)[k][1])

    def toggle_scenarios(self) -> None:
        """Play / pause the scenarios (the picked one, started if none plays; from the start once done)."""
        if self.controller.model.scenario is None:
            self.play_scenarios(self._picked())
        else:
            self._do(self.controller.toggle_scenarios)

    def step_stage(self, direction: int = 1) -> float:
        """Pause and jump to the next (``-1``: previous) stage or result; returns the clock."""
        self.controller.ensure_scenarios(self._picked())
        return float(self._do(self.controller.step_stage, direction))

    def scrub(self, t: float) -> None:
        """Set the scenarios' clock to ``t`` seconds (paused)."""
        self.controller.ensure_scenarios(self._picked())
        self._do(self.controller.scrub, t)

    def _clock_moved(self, t: float) -> None:
        """The slider moved.  The browser echoes the clock the kernel showed (rounded to the
        slider's step): that is no scrub, which would pause the playback; a larger jump is."""
        if abs(t - self._clock_shown) > 1.5 * self.scenario_clock.step:
            self.scrub(t)

    def run_scenarios(self, seconds: float) -> None:
        """Play ``seconds`` of the scenarios at once (scripts; the timer does it live)."""
        self.controller.ensure_scenarios(self._picked())
        self._do(self.controller.run_scenarios, seconds, TICK)

    def stop_scenarios(self) -> None:
        self._do(self.controller.stop_scenarios)

    # -- the rig design what-if ----------------------------------------------------------
    def show_strip(self, i: int) -> Any:
        """The heat strip of winch ``i`` (0-based, c{i+1}), as a drag of it shows it, kept on
        screen until the next drag or :meth:`clear_strip`; it waits for all cells (a drag does not)."""
        strip = self._do(self.controller.show_strip, i)
        self._wait_whatif(True)
        return strip

    def clear_strip(self) -> None:
        self._do(self.controller.clear_strip)

    def design(self, wait: bool = True) -> list[str]:
        """Search the best winch positions for the scene and open the panel; returns its lines.
        ``wait=False`` (the button) lets a kernel fill the panel in as the sweep goes."""
        self._do(self.controller.design)
        self._wait_whatif(wait)
        return list(self.controller.whatif.panel_lines())

    def cycle_objective(self) -> str:
        """Score designs and strips by the next objective the scene supports."""
        return str(self._do(self.controller.cycle_objective))

    def choose_design(self, k: int | None) -> None:
        if k is not None:
            self._do(self.controller.choose_design, int(k))

    def apply_design(self) -> bool:
        """Put the chosen design's winches into the scene (one undo step); True if they moved."""
        return bool(self._do(self.controller.apply_design))

    def close_design(self) -> None:
        self._do(self.controller.close_design)

    def _wait_whatif(self, wait: bool) -> None:
        """Outside a kernel (or when asked) the strip and the sweep are waited for."""
        if wait or running_loop() is None:
            self.controller.whatif.settle()
            self.redraw()

    def _show_whatif(self) -> None:
        """The design panel's text and choices, and the scenario clock, beside the canvas."""
        wi = self.controller.whatif
        self.design_html.value = f"<pre>{html.escape(chr(10).join(wi.panel_lines()))}</pre>" if wi.panel_open else ""
        self.objective_button.description = f"objective: {wi.objective}"
        options = [(f"{k + 1}", k) for k in range(len(wi.result.best))] if wi.result is not None else []
        if list(self.design_picker.options) != options:
            self.design_picker.options = options
        self.design_picker.value = wi.chosen if options else None
        sp = self.controller.model.scenario
        if sp is not None:
            self._show_clock(sp)

    def _show_clock(self, sp: Any) -> None:
        """The slider at the player's clock, rounded to its step (the browser has nothing to round)."""
        step = self.scenario_clock.step
        self.scenario_clock.max = max(sp.duration, step)
        self._clock_shown = self.scenario_clock.value = round(round(sp.t / step) * step, 6)
