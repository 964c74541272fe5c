"""The scene of a level as loaded, for the command line and the screenshots (docs/design.md §5).

:func:`level_scene` builds the front-end-neutral :class:`~cablebot.sandbox.model.model.Model`
of a level, settles its recompute and turns it into the renderer's
:class:`~cablebot.sandbox.render.scene.Scene`; the renderer itself never builds a model.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cablebot.core import CablebotError, Level, Point, VisibilityGraph, best_expectation
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.render.scenarios import scenario_sheet
from cablebot.sandbox.render.scene import DEFAULT_LAYERS, Scene, render_surface, statics_arrows

__all__ = ["best_expected", "level_picture", "level_scene"]


def best_expected(level: Any, workspaces: Sequence[Any]) -> int:
    """Index of the workspace with the largest expected area over the level's scenarios (§IV-C-3)."""
    best = best_expectation(level.environment, level.anchors, workspaces, level.scenarios)
    words = [tuple(w.words) for w in workspaces]
    return words.index(tuple(best.current.words))


def level_scene(level: Any, *, workspace: int | None = None,
                layers: frozenset[str] | set[str] = DEFAULT_LAYERS, model: Any = None,
                load: tuple[Any, Any, str] | None = None) -> Scene:
    """The scene of a level as loaded: its valid workspaces (the cables' own one highlighted
    unless ``workspace`` is given), taut cables with their words, statics at the robot (holding
    ``load``, ``(Limits, mu, mode)``, when one is given)."""
    m = model if model is not None else Model(level)
    m.settle()
    if workspace is not None:
        if not 0 <= workspace < len(m.workspaces):
            n = len(m.workspaces)
            raise CablebotError(f"--workspace {workspace + 1}: the level has {n} valid "
                                f"workspaces (#1 .. #{n})")
        m.selected = workspace
    elif m.own is None and level.scenarios and m.workspaces:
        m.selected = best_expected(level, m.workspaces)
    graph = None
    if "graph" in layers:
        graph = VisibilityGraph(m.env, m.anchors)
    cables = [tuple(c) for c in m.cables]
    forces: list[tuple[Point, Point]] = []
    label = ""
    if "statics" in layers and m.robot is not None and cables:
        forces, label = statics_arrows(m.robot, cables, m.env, load=load)
    status = m.error or f"L = {m.limit:g}.  {level.description}"
    return Scene(m.env, tuple(m.anchors), title=level.title or level.name, tasks=tuple(m.tasks),
                 robot=m.robot, cables=cables, workspaces=m.workspaces,
                 highlight=m.selected if m.workspaces else None, graph=graph, forces=forces,
                 statics=label, status=status, own=m.own,
                 lesson=m.lesson.lines() if m.lesson is not None else ())


def level_picture(level: Level) -> Any:
    """A level's screenshot: its scenario set as small multiples when it has scenarios, else
    the level as loaded (:func:`level_scene`)."""
    if level.scenarios:
        return scenario_sheet(level)
    return render_surface(level_scene(level))
