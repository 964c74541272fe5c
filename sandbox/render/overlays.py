"""Overlays on a drawn scene: a scenario's ghosts, motion and stages; text panels (§IV-C; docs/design.md §5).

:func:`draw_overlays` is the last thing :func:`cablebot.sandbox.render.scene.draw_scene` paints;
the scenario sheets (:mod:`.scenarios`) draw obstacle motions with :func:`draw_motion`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cablebot.core import Environment, Point, Scenario, loop_region
from cablebot.sandbox.model.scenarios import ScenarioFrame

from .canvas import Canvas, Color
from .legend import wrap
from .palette import INK, MUTED, obstacle_color

__all__ = ["draw_overlays", "draw_motion", "HEAD"]

GHOST = (120, 120, 130)
MARKER = (255, 250, 225)
PANEL_BG = (255, 255, 255, 185)
HEAD = (150, 70, 0)


def _color(env: Environment, oid: str) -> Color:
    i = env.ids.index(oid)
    return obstacle_color(i)


def draw_overlays(c: Canvas, scenario: Any, drag_panel: Sequence[str], text: bool = True) -> None:
    """The scenario overlay (when ``scenario`` is a :class:`ScenarioFrame`) and the drag what-if
    panel; ``text=False`` leaves out their text boxes (the window shows them beside the room)."""
    f = scenario
    if isinstance(f, ScenarioFrame):
        if f.phase != "expectation":
            _ghosts(c, f.start, f.environment)
            if f.scenario is not None:
                draw_motion(c, f.start, f.scenario, label=False)
            for e in f.events:
                _marker(c, e.where, str(e.number))
            for p, label in face_labels(f):
                c.text(p, label, color=HEAD, size=FACE_SIZE, background=(255, 255, 255, 200))
        if text:
            _text_panel(c, f.lines, big=f.phase == "expectation")
    if drag_panel and text:
        _text_panel(c, drag_panel, big=False)


def _ghosts(c: Canvas, start: Environment, now: Environment) -> None:
    """Dashed outlines where the obstacles started (those that have moved)."""
    for o in start.obstacles:
        if now.obstacle(o.id).rep != o.rep:
            c.polyline(o.points, GHOST, width=2, closed=True, dashed=True)
            c.circle(o.rep, 3, fill=GHOST)


def motion_paths(env: Environment, sc: Scenario) -> list[tuple[str, list[Point]]]:
    """Each moving obstacle's path: its representative point through the waypoints (§IV-C)."""
    out = []
    for oid, waypoints in sc.moves.items():
        if waypoints:
            x, y = env.obstacle(oid).rep
            out.append((oid, [(x, y)] + [(x + dx, y + dy) for dx, dy in waypoints]))
    return out


def scenario_arrows(scenario: Any) -> list[list[Point]]:
    """The motion arrows :func:`draw_overlays` draws for ``scenario`` (world polylines; none for
    the closing panel or a drag): the label placer keeps the labels off them."""
    f = scenario
    if not isinstance(f, ScenarioFrame) or f.phase == "expectation" or f.scenario is None:
        return []
    return [pts for _oid, pts in motion_paths(f.start, f.scenario)]


def draw_motion(c: Canvas, env: Environment, sc: Scenario, *, label: bool) -> None:
    """Each moving obstacle's path (its representative point through the waypoints), arrowed."""
    for oid, pts in motion_paths(env, sc):
        col = _color(env, oid)
        if len(pts) > 2:
            c.polyline(pts[:-1], col, width=2, dashed=True)
        c.arrow(pts[-2], pts[-1], col, width=2)
        if label:
            c.text(pts[-1], sc.name, color=col, size=18, anchor="midleft",
                   background=(255, 255, 255, 200))


FACE_SIZE = 18


def face_labels(scenario: Any) -> list[tuple[Point, str]]:
    """Each face's area at a point inside it, when the scenario's deformed loop pinches into
    several (world point, text); the label placer keeps the cable labels off them."""
    f = scenario
    if not isinstance(f, ScenarioFrame) or f.phase == "expectation" or f.configuration is None:
        return []
    faces = list(getattr(loop_region(f.ring), "geoms", []))
    points = [face.representative_point() for face in faces] if len(faces) > 1 else []
    return [((p.x, p.y), f"face {k + 1}: {face.area:.2f}") for k, (p, face) in enumerate(zip(points, faces))]


def _marker(c: Canvas, p: Point, text: str) -> None:
    c.circle(p, 9, fill=MARKER, outline=INK, width=2)
    c.text(p, text, color=INK, size=16)


def _text_panel(c: Canvas, lines: Sequence[str], *, big: bool) -> None:
    """Lines of text in a translucent box under the title (centred and larger when ``big``)."""
    if not lines:
        return
    w, h = c.view.size
    size, step = (22, 26) if big else (17, 19)
    chars = max(20, int((w - 40) / (0.5 * size)))
    rows = [(i, part) for i, line in enumerate(lines) for part in wrap(line, chars)]
    height = 12 + step * len(rows)
    top = max(32, (h - height) // 2) if big else 32
    c.panel((8, top, w - 16, height), (*PANEL_BG[:3], 240) if big else PANEL_BG)
    for k, (i, part) in enumerate(rows):
        col = HEAD if i == 0 else INK if big or not part.startswith("    ") else MUTED
        c.text((18, top + 6 + step * k + step // 2), part, color=col, size=size, anchor="midleft",
               screen=True)
