"""The notebook widget's tour panel (paper §VI, §V-B): plan, play / pause, step, speed, stop, physics.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget`: each button is one
action of the controller (:class:`~cablebot.sandbox.controller.tour.TourActions`), the window's
keys: space is :meth:`TourControls.toggle_play`, ``n`` :meth:`~TourControls.step`, ``-`` / ``=``
:meth:`~TourControls.slower` / :meth:`~TourControls.faster`, ``y`` :meth:`~TourControls.set_physics`,
escape :meth:`~TourControls.stop`.  In a kernel the tour plays on the widget's timer;
:meth:`~TourControls.run` plays it at once (scripts, stored notebooks).
"""

from __future__ import annotations

from typing import Any

from cablebot.sandbox.model.playback import Playback

from .host import TICK, WidgetHost

__all__ = ["TourControls"]


class TourControls(WidgetHost):
    """The tour's buttons and their methods."""

    def _build_tour_controls(self, physics: bool) -> None:
        w = self.w
        self.plan_button = w.Button(description="plan tour", button_style="primary")
        labels = ("▶ play / pause", "step", "slower", "faster", "stop")
        self.play_button, self.step_button, self.slower_button, self.faster_button, self.stop_button = (
            w.Button(description=d, layout=w.Layout(width="auto")) for d in labels)
        self.physics_box = w.Checkbox(description="physics (cables pull the robot)", value=physics)

    def _wire_tour(self) -> None:
        g = self._guard
        for button, act in ((self.plan_button, self.plan), (self.play_button, self.toggle_play),
                            (self.step_button, self.step), (self.slower_button, self.slower),
                            (self.faster_button, self.faster), (self.stop_button, self.stop)):
            button.on_click(lambda _b, act=act: g(act))
        self.physics_box.observe(lambda ch: g(self.set_physics, ch["new"]), names="value")

    def _tour_box(self) -> Any:
        w = self.w
        return w.VBox([w.HBox([self.plan_button, self.play_button, self.step_button, self.slower_button,
                               self.faster_button, self.stop_button]), self.physics_box])

    def _sync_tour_controls(self) -> None:
        self.physics_box.value = self.controller.physics

    def plan(self) -> Any:
        """Plan the tour in the highlighted workspace (§VI), ready to play from its start."""
        return self._do(self.controller.plan)

    def play(self) -> Playback:
        """Play the tour (planning it first if the scene changed), on a timer in a kernel."""
        return self._do(self.controller.play)

    def pause(self) -> None:
        self._do(self.controller.pause)

    def toggle_play(self) -> None:
        """Play / pause, as the app's space bar."""
        self._do(self.controller.toggle_play)

    def step(self) -> None:
        """One step of a paused tour (the app's ``n``)."""
        self._do(self.controller.step)

    def slower(self) -> None:
        self._do(self.controller.set_speed, 0.5)

    def faster(self) -> None:
        self._do(self.controller.set_speed, 2.0)

    def stop(self) -> None:
        """Stop the tour (the robot stays where it is) and the scenarios (the app's escape)."""
        self._do(self.controller.stop)

    def set_physics(self, on: bool) -> None:
        """Physics for the next tour: pymunk cables pull the robot (§V-B) instead of the plan's samples."""
        self._do(self.controller.set_physics, bool(on))

    def run(self, seconds: float) -> None:
        """Play the tour for ``seconds`` of its time at once (scripts; the timer does it live)."""
        self._do(self.controller.run_tour, seconds, TICK)
