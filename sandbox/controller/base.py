"""The controller's state and the rules every action shares (docs/design.md §5).

A :class:`ControllerBase` holds what a person is doing with one level, front-end neutral: the
:class:`~cablebot.sandbox.model.model.Model` and its :class:`~cablebot.sandbox.model.pointer.Pointer`,
the design what-if, the tour being played, the layers shown, sketch mode, and the one status
message.  Every user action is a method decorated with :func:`action`; after each one the rules
that no single action owns are applied, in one place:

- a tour whose scene changed under it stops (its plan no longer holds);
- an edit stops the scenarios (their stages were computed for the old scene);
- the lesson's step is checked (a workspace step or a drag can meet it, not only a sketch);
- a tour that the action stopped is said to have stopped where the robot was.

:meth:`ControllerBase.scene` builds the renderer's :class:`~cablebot.sandbox.render.scene.Scene`
and :meth:`ControllerBase.status` the status line; the window and the notebook both draw those.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Concatenate, ParamSpec, TypeVar

from cablebot.core import CablebotError, Level, Point, VisibilityGraph
from cablebot.sandbox.model.design import WhatIf
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.model.pointer import PICK_PX, Pointer
from cablebot.sandbox.model.sketch import SKETCH_HIDES
from cablebot.sandbox.physics.polyline import robot_first
from cablebot.sandbox.render.scene import DEFAULT_LAYERS, Scene, statics_arrows

from .cables import cable_lines, hovered_cable
from .whatif import overlay, scenario_state, tick_scenarios
from .wrench import WrenchLayer

__all__ = ["ControllerBase", "action", "WELCOME"]

WELCOME = "drag an obstacle or an anchor; click to add anchors and tasks"
"""The status message before the first action."""

P = ParamSpec("P")
R = TypeVar("R")
C = TypeVar("C", bound="ControllerBase")

LabelledPaths = list[tuple[list[Point], str, tuple[int, int, int]]]


def action(fn: Callable[Concatenate[C, P], R]) -> Callable[Concatenate[C, P], R]:
    """Mark a user action: a refusal (:class:`~cablebot.core.errors.CablebotError`) becomes the
    status message and is raised on; afterwards the shared rules run (:meth:`ControllerBase._after`).
    An action called by another runs its rules once, at the end of the outer one."""

    def run(self: C, /, *args: P.args, **kwargs: P.kwargs) -> R:
        if self._acting:
            return fn(self, *args, **kwargs)
        self._acting = True
        touring = self.touring
        try:
            return fn(self, *args, **kwargs)
        except CablebotError as exc:
            self.message = str(exc)
            raise
        finally:
            self._acting = False
            self._after(touring)

    functools.update_wrapper(run, fn)
    return run


MAPPING = "making the wrench layer's map..."
"""The status while the wrench layer's heat map is made on its worker thread."""


class ControllerBase:
    """One level in front of a person, whatever draws it."""

    def __init__(self, level: Level, *, recompute: str = "sync", whatif: str | None = None,
                 physics: bool = False, message: str = WELCOME) -> None:
        self.level = level
        self.model = Model(level, mode=recompute)
        # the heat strip never blocks a frame: a "sync" model still scores it on a thread
        self.whatif = WhatIf(self.model, mode=whatif or ("thread" if recompute == "sync" else recompute))
        self.pointer = Pointer(self.model)
        self.wrench = WrenchLayer(mu=level.mu)  # the wrench layer's heat map, made on a worker thread
        self.playback: Playback | None = None
        self.layers: set[str] = set(DEFAULT_LAYERS)
        self.sketching = False
        self.physics = physics
        self.message = message
        self.paths: LabelledPaths = []
        """Extra paths drawn with a label (the notebook's :meth:`show_path`)."""
        self.pixel = 1.0
        """World units per screen pixel: the front end sets it from its view (pick radius, snaps)."""
        self.plan_seconds: float | None = None
        self.save_path: Path | None = None
        self.default_save = False  # only the default folder (./cablebot-out/) is created on save
        self.save_error: str | None = None  # why the last save did not happen (scripts exit 2 on it)
        self.saved_edits = self.model.edits  # the level as opened: nothing to save yet (q quits at once)
        self._may_overwrite: set[Path] = set()
        self._plan_edits = -1
        self._scenario_edits: int | None = None
        self._scenario_choice = -1
        self._acting = False
        self._graph: Any = None
        self._graph_key: Any = None
        self._statics_key: Any = None
        self._statics: tuple[list[Any], str] = ([], "")

    # -- the rules after every action -------------------------------------------------------
    @property
    def touring(self) -> bool:
        return self.playback is not None and not self.playback.finished

    @property
    def radius(self) -> float:
        """How near a press must be to pick a winch, a task or the boundary, in world units."""
        return PICK_PX * self.pixel

    def _after(self, touring: bool) -> None:
        m = self.model
        if self.playback is not None and self._plan_edits != m.edits:
            self.playback = None  # the scene changed under the tour: its plan no longer holds
            self.message = "scene changed: tour stopped (space plans it again)"
        said = tick_scenarios(m, 0.0, self._scenario_edits)
        if said is not None:
            self.message = said
        if m.lesson is not None and m.lesson.update(tour_done=self.tour_done):
            self.message = m.lesson.feedback
        if touring and self.playback is None and "tour stopped" not in self.message:
            self.message = f"tour stopped where the robot was; {self.message}"

    @property
    def tour_done(self) -> bool:
        """Has the tour played to its end (a lesson step can ask for that)?"""
        return self.playback is not None and self.playback.finished

    def end_tour(self) -> None:
        """Stop the tour and keep its state: the robot and cables stay where the tour left them
        (an edit starts from there)."""
        pb, self.playback = self.playback, None
        if pb is None:
            return
        s = pb.sample()
        self.model.place_robot(s.robot, [robot_first(c.points, s.robot) for c in s.cables])
        self._plan_edits = self.model.edits

    def tick(self, dt: float) -> bool:
        """Time passes by ``dt`` seconds: results arrive, the tour, the pull-taut animation and the
        scenarios advance, the lesson is checked.  True while something moves or is awaited."""
        m = self.model
        fresh = m.poll() | self.whatif.poll() | self.wrench.poll()
        if self.playback is not None and self._plan_edits != m.edits:
            self.playback = None
            self.message = "scene changed: tour stopped (space plans it again)"
        if self.playback is not None:
            self.playback.advance(dt)
        m.sketch.advance(dt)
        if m.lesson is not None and m.lesson.update(tour_done=self.tour_done):
            self.message = m.lesson.feedback
        self.message = tick_scenarios(m, dt, self._scenario_edits) or self.message
        return fresh or self.animating

    @property
    def animating(self) -> bool:
        """Is anything playing or pending (the notebook keeps its timer running meanwhile)?"""
        pb, sp, pad = self.playback, self.model.scenario, self.model.sketch
        return bool((pb is not None and not pb.paused and not pb.finished)
                    or (sp is not None and not sp.paused and not sp.finished)
                    or (pad.taut is not None and pad.taut_t < 1.0)
                    or self.model.pending or self.whatif.busy or self.wrench.busy)

    # -- what the front ends draw ---------------------------------------------------------
    def shown_layers(self) -> set[str]:
        """The layers drawn: sketch mode shows what words are made of (rays and obstacles), not
        the workspaces."""
        return self.layers - SKETCH_HIDES if self.sketching else set(self.layers)

    def scene(self, extra: Sequence[str] = ()) -> Scene:
        """The renderer's scene of the model now (the tour's robot while one plays); ``extra``
        goes on the status line (:meth:`status`)."""
        m, pb = self.model, self.playback
        robot, cables = m.robot, [tuple(c) for c in m.cables]
        done: frozenset[int] = frozenset()
        tour: tuple[Point, ...] = ()
        ghost = None
        if pb is not None:
            robot, cables, done = pb.state()
            tour = tuple(pb.plan.path)
            ghost = pb.planned_robot() if pb.scene is not None else None
        forces, label = self.forces(robot, cables)
        words = pb.words() if pb is not None else [str(w) for w in m.words()]
        scene = Scene(
            m.env, tuple(m.anchors), title=self.level.title or self.level.name, tasks=tuple(m.tasks),
            tasks_done=done, robot=robot, cables=cables, workspaces=m.workspaces,
            highlight=m.selected if m.workspaces else None, graph=self.graph(), tour=tour,
            forces=forces, statics=label, status=self.status(extra),
            selected=self.pointer.dragged_obstacle, own=m.own if pb is None else None, ghost=ghost,
            pending=m.pending, paths=self.pointer.draft_paths() + self.paths,
            cable_words=words, cable_panel=self.cable_panel(words),
            sketch=m.sketch if self.sketching else None,
            lesson=m.lesson.lines() if m.lesson is not None else (),
            heat=self.wrench.heat(m, "wrench" in self.layers),
        )
        return overlay(scene, m, self.whatif)

    def planned_cables(self) -> list[tuple[Point, ...]]:
        """The cables as planned, robot first: the model's, or the tour's sample while one plays
        (with the physics on, the drawn cables are chains; these are what the planner says)."""
        pb = self.playback
        if pb is None:
            return [tuple(c) for c in self.model.cables] if self.model.robot is not None else []
        s = pb.sample()
        return [robot_first(c.points, s.robot) for c in s.cables]

    @property
    def hovered(self) -> int | None:
        """The cable under the pointer (0-based), when no drag or sketch owns the pointer and the
        cables are drawn."""
        if self.pointer.drag is not None or self.sketching or "cables" not in self.layers:
            return None
        return hovered_cable(self.planned_cables(), self.pointer.hover, self.radius)

    def cable_panel(self, words: Sequence[str]) -> tuple[str, ...]:
        """The hovered cable's word, wraps, wrap angle, free segment and crossings (issue 25)."""
        i = self.hovered
        if i is None:
            return ()
        return cable_lines(self.model.env, self.planned_cables(), i, words[i] if i < len(words) else "",
                           self.wrench.mu)

    def graph(self) -> Any:
        """The visibility graph (§II-A) when its layer is on, rebuilt only when the scene changed."""
        if "graph" not in self.layers:
            return None
        key = (self.model.env, tuple(self.model.anchors))
        if key != self._graph_key:
            self._graph, self._graph_key = VisibilityGraph(*key), key
        return self._graph

    def forces(self, robot: Point | None, cables: Sequence[Sequence[Point]]) -> tuple[list[Any], str]:
        """The statics arrows (§III-A..C): the tensions holding the wrench layer's load when one is
        set (``set_load``), else the unloaded balance; while a drag changes the cables every frame,
        the last ones are kept until the release."""
        if "statics" not in self.layers or robot is None or not cables:
            return [], ""
        load = self.wrench.load
        key = (robot, tuple(tuple(c) for c in cables), self.model.env, load)
        if key != self._statics_key and (self.pointer.drag is None or not self._statics[0]):
            self._statics, self._statics_key = statics_arrows(robot, cables, self.model.env, load=load), key
        return self._statics

    def status(self, extra: Sequence[str] = ()) -> str:
        """The status line: the model's state, ``extra`` (the window's frame rate), the scenarios'
        clock, the tour's, and the message."""
        parts = [*self.model.status_parts(), *extra]
        if self.wrench.busy and "wrench" in self.layers:
            parts.append(MAPPING)  # live, not in the message: the message outlasts the map's making
        sp = self.model.scenario
        if sp is not None:
            parts.append(scenario_state(sp))
        pb = self.playback
        if pb is not None:
            parts += pb.status_parts()
            if self.plan_seconds is not None:
                parts.append(f"planned in {1000 * self.plan_seconds:.0f} ms")
        parts.append(self.message)
        return "  |  ".join(parts)

    def heat_label(self) -> list[str]:
        """What the wrench layer's map shows (the load, the limits, the areas), when it is drawn."""
        heat = self.wrench.heat(self.model, "wrench" in self.layers)
        return [heat.label] if heat is not None and heat.label else []

    def workspace_rows(self) -> list[tuple[str, str, float, float, str]]:
        """The valid workspaces (§III-H) as rows: mark (``>`` highlighted, ``*`` the cables' own,
        §IV-A), number from 1, area, length, the words of the sides c_i -> c_i+1."""
        m = self.model
        return [((">" if k == m.selected else " ") + ("*" if k == m.own else " "), f"{k + 1}", b.area, b.length,
                 " | ".join(str(x) for x in b.words)) for k, b in enumerate(m.workspaces)]

    def workspace_table(self) -> str:
        lines = [f"  #    {'area':>9} {'length':>8}  words of the sides c_i -> c_i+1"]
        lines += [f"{mark}{k:>3}  {area:>9.1f} {length:>8.1f}  {words}"
                  for mark, k, area, length, words in self.workspace_rows()]
        return "\n".join(lines)

    def close(self) -> None:
        self.whatif.close()
        self.wrench.close()
        self.model.close()
