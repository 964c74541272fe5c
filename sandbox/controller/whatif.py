"""The what-if overlays of a live scene, the same in every front end (docs/design.md §5: one model, several canvases).

The pygame app and the notebook widget both show, over the model's scene,

- the **drag what-if** of §IV-C: while an obstacle is dragged, the stages (a point crossing a
  ray) and the words they produce (:class:`~cablebot.sandbox.model.scenarios.DragWhatIf`);
- the **heat strip** of the rig design what-if: while a winch is dragged, the score of every
  position along the walls (:class:`~cablebot.sandbox.model.design.WhatIf`);
- **scenario playback** (§IV-C, Table I): the level's potential configurations played on the
  selected workspace (:class:`~cablebot.sandbox.model.scenarios.ScenarioPlayer`).

:func:`begin_drag` and :func:`end_drag` bracket a mouse drag, :func:`overlay` dresses the scene,
:func:`scenario_choices` lists what the scenario picker (the app's ``m``) offers and
:func:`scenario_state` words the player's clock for the status line.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from cablebot.sandbox.render.scenarios import playback_scene
from cablebot.sandbox.render.scene import Scene

__all__ = ["begin_drag", "end_drag", "overlay", "scenario_choices", "scenario_state", "start_scenarios",
           "tick_scenarios"]


def begin_drag(model: Any, whatif: Any, drag: Any) -> None:
    """A drag started: a winch gets its heat strip, an obstacle its drag what-if."""
    if drag is None:
        return
    if drag.kind == "anchor":
        whatif.strip_for(drag.key)
    elif drag.kind == "obstacle":
        model.start_drag_whatif(drag.key)


def end_drag(model: Any, whatif: Any) -> str | None:
    """The drag ended: both what-ifs are dropped; the message says what the obstacle's drag did."""
    w = model.drag_whatif
    msg = None
    if w is not None and w.events:
        msg = f"drag of {w.oid}: {len(w.events)} stage(s), last: {w.events[-1].short}"
    model.end_drag_whatif()
    whatif.clear_strip()
    return msg


def overlay(scene: Scene, model: Any, whatif: Any) -> Scene:
    """``scene`` with the drag panel, the heat strip and, while scenarios play, their frame."""
    panel = model.drag_whatif.lines() if model.drag_whatif is not None else ()
    scene = dataclasses.replace(scene, drag_panel=panel, strip=whatif.strip)
    if model.scenario is not None:
        scene = playback_scene(scene, model.scenario.frame())
    return scene


def scenario_choices(level: Any) -> list[tuple[str, list[str] | None]]:
    """What a person may play: all scenarios in turn, then each alone (label, ``which``)."""
    names = [s.name for s in level.scenarios]
    return [("all scenarios", None), *[(n, [n]) for n in names]]


def start_scenarios(model: Any, which: list[str] | list[int] | None, physics: bool) -> str:
    """Play ``which`` (None: all) on the model's selected workspace; the physics scene pushes
    the cables too when asked and there are cables to push.  Returns what the status line says."""
    physics = physics and model.robot is not None and bool(model.cables)
    model.play_scenarios(which, physics=physics)
    label = "all scenarios" if which is None else ", ".join(str(w) for w in which)
    return f"playing {label}, cables pushed by the {'physics and planner' if physics else 'planner'}"


def scenario_state(player: Any) -> str:
    """The player's clock for the status line: ``scenarios paused 3.2/14.0s``."""
    state = "done" if player.finished else "paused" if player.paused else "playing"
    return f"scenarios {state} {player.t:.1f}/{player.duration:.1f}s"


def tick_scenarios(model: Any, dt: float, edits: int | None) -> str | None:
    """Advance the scenarios by ``dt``; an edit since they started (``edits``) stops them, and
    the returned message says so (their stages were computed for the old scene)."""
    if model.scenario is None:
        return None
    if model.edits != edits:
        model.stop_scenarios()
        return "scene changed: scenarios stopped (play them again)"
    model.scenario.advance(dt)
    return None
