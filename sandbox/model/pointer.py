"""What the mouse does to a scene, the same in every front end (docs/design.md §5: one model, several canvases).

A :class:`Pointer` turns presses, motions and releases at *world* points (y up, the level's
units) into :class:`~cablebot.sandbox.model.model.Model` calls.  The pygame app and the notebook
canvas convert their own events (window pixels, canvas pixels) with their
:class:`~cablebot.sandbox.render.view.View` and hand them here, so a drag on either pushes the cables
exactly alike (the model's point-push of §IV-C).

Button 1: press on an anchor and drag to slide it along the boundary; press on an obstacle and
drag to move it (the grab offset is kept, so the obstacle does not jump under the pointer);
click near the boundary to add an anchor; click in free space to add a task.  Button 3 (the
notebook's "remove" tool): remove the anchor or task under the pointer.

With ``tool = "edit"`` (scene building, :mod:`cablebot.sandbox.model.editing`): drag an obstacle's
corner to reshape it; click corners of a new obstacle one by one and click the first again (or
call :meth:`Pointer.finish`) to add it; button 3 removes the obstacle under the pointer (or the
last corner of the one being drawn).  A drag is one undo step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .editing import EditError
from .model import Model

__all__ = ["Drag", "Pointer", "PICK_PX", "TOOLS", "EDIT_KEYS", "coalesce_motions"]

TOOLS = ("move", "edit")
"""What button 1 does: move things and add anchors/tasks, or build the scene."""

PICK_PX = 12
"""How near (in screen pixels) a press must be to an anchor, a task or the boundary."""

WorldPoint = tuple[float, float]

EDIT_KEYS = (
    ("ctrl-z / ctrl-shift-z", "undo / redo (every edit)"),
    ("e", "edit tool: drag corners, click corners of a new obstacle"),
    ("enter", "close the obstacle being drawn"),
    ("o / t / l", "drop a square / triangle / L (at the pointer)"),
    (", / .", "shrink / grow the obstacle under the pointer (no scenarios playing)"),
    ("delete", "remove the obstacle under the pointer"),
    ("ctrl-arrows", "room narrower / wider / shorter / taller"),
)
"""The scene-editing keys, as the app's help lists them."""
_KEY_NAMES = {"enter": "return", "arrowleft": "left", "arrowright": "right", "arrowup": "up",
              "arrowdown": "down"}
_ROOM = {"left": (1 / 1.1, 1.0), "right": (1.1, 1.0), "down": (1.0, 1 / 1.1), "up": (1.0, 1.1)}
_SHAPE_KEYS = {"o": "square", "t": "triangle", "l": "L"}
_EDIT_ACTIONS = {"e", "return", "delete", "backspace", ",", ".", *_SHAPE_KEYS}


@dataclass
class Drag:
    kind: str  # "obstacle" or "anchor"
    key: Any  # obstacle id or anchor index
    last: WorldPoint  # anchors: the last pointer point; obstacles: grab offset from rep


class Pointer:
    """Mouse gestures on ``model``; each method returns a message for the status line (or None)."""

    def __init__(self, model: Model) -> None:
        self.model = model
        self.drag: Drag | None = None
        self.tool = "move"
        self.draft: list[WorldPoint] = []
        self.hover: WorldPoint | None = None

    @property
    def dragged_obstacle(self) -> str | None:
        """The id of the obstacle being dragged (the renderer outlines it)."""
        return self.drag.key if self.drag is not None and self.drag.kind == "obstacle" else None

    def press(self, w: Sequence[float], button: int = 1, *, radius: float,
              inside: bool = True) -> str | None:
        """A press at world point ``w``; ``radius`` is :data:`PICK_PX` in world units and
        ``inside`` says whether the press is over the drawn room (a task needs that)."""
        m = self.model
        w = (float(w[0]), float(w[1]))
        self.hover = w
        if self.tool == "edit":
            return self._press_edit(w, button, radius)
        anchor = m.nearest(m.anchors, w, radius)
        task = m.nearest(m.tasks, w, radius)
        if button == 3:
            return self._remove(anchor, task)
        if button != 1:
            return None
        oid = m.obstacle_at(w)
        if anchor is not None:
            self._start(Drag("anchor", anchor, w))
        elif oid is not None and task is None:
            rep = m.env.obstacle(oid).rep
            self._start(Drag("obstacle", oid, (w[0] - rep[0], w[1] - rep[1])))
        elif self._near_boundary(w, radius):
            i = m.add_anchor(w)
            return f"added anchor c{i + 1} at ({m.anchors[i][0]:g}, {m.anchors[i][1]:g})"
        elif inside:
            m.add_task((round(w[0] * 2) / 2, round(w[1] * 2) / 2))
            return f"added task t{len(m.tasks)}"
        return None

    def _start(self, drag: Drag) -> None:
        self.drag = drag
        self.model.history.begin()  # the whole drag is one undo step

    def _press_edit(self, w: WorldPoint, button: int, radius: float) -> str | None:
        m = self.model
        if button == 3:
            if self.draft:
                self.draft.pop()
                return f"new obstacle: {len(self.draft)} corners"
            oid = m.obstacle_at(w)
            if oid is not None:
                m.remove_obstacle(oid)
                return f"removed obstacle {oid}"
            return None
        if button != 1:
            return None
        corner = m.vertex_at(w, radius) if not self.draft else None
        if corner is not None:
            self._start(Drag("vertex", corner, w))
            return f"dragging corner {corner[1] + 1} of obstacle {corner[0]}"
        if len(self.draft) >= 3 and math.dist(self.draft[0], w) <= radius:
            return self.finish()
        snapped = (round(2 * w[0]) / 2, round(2 * w[1]) / 2)
        why = m.env.why_not_free(snapped)
        if why is not None:
            return f"a corner must be in free space: ({snapped[0]:g}, {snapped[1]:g}) is {why}"
        self.draft.append(snapped)
        return f"new obstacle: {len(self.draft)} corners (click the first corner again to close it)"

    def finish(self) -> str:
        """Add the obstacle whose corners were clicked (the app's enter key)."""
        pts, self.draft = self.draft, []
        try:
            oid = self.model.add_obstacle(pts)
        except Exception:
            self.draft = pts  # keep the corners: the person can fix the last one
            raise
        return f"added obstacle {oid}"

    def _remove(self, anchor: int | None, task: int | None) -> str | None:
        if anchor is not None:
            self.model.remove_anchor(anchor)
            return f"removed anchor c{anchor + 1}"
        if task is not None:
            self.model.remove_task(task)
            return f"removed task t{task + 1}"
        return None

    def _near_boundary(self, w: WorldPoint, r: float) -> bool:
        env = self.model.env
        x, y = w
        inside = -r <= x <= env.width + r and -r <= y <= env.height + r
        return inside and min(abs(x), abs(y), abs(env.width - x), abs(env.height - y)) <= r

    def move(self, w: Sequence[float]) -> None:
        """The pointer moved to ``w`` (drags follow it; otherwise nothing happens)."""
        w = (float(w[0]), float(w[1]))
        self.hover = w
        d = self.drag
        if d is None:
            return
        if d.kind == "vertex":
            self.model.move_vertex(d.key[0], d.key[1], w)
        elif d.kind == "obstacle":
            rep = self.model.env.obstacle(d.key).rep
            target = (w[0] - d.last[0], w[1] - d.last[1])
            self.model.move_obstacle(d.key, target[0] - rep[0], target[1] - rep[1])
        elif self.model.slide_anchor(d.key, w):
            d.last = w

    def key(self, name: str, *, ctrl: bool = False, shift: bool = False) -> str | None:
        """A scene-editing key (:data:`EDIT_KEYS`), by pygame or browser name; None if not one."""
        name = _KEY_NAMES.get(name.lower(), name.lower())
        m, here = self.model, self.hover
        if ctrl and name in ("z", "y"):
            redo = name == "y" or shift
            done = m.redo() if redo else m.undo()
            return ("redone" if redo else "undone") if done else f"nothing to {'redo' if redo else 'undo'}"
        if ctrl and name in _ROOM:
            fx, fy = _ROOM[name]
            m.resize_room(round(m.env.width * fx), round(m.env.height * fy))
            return f"room {m.env.width:g} x {m.env.height:g}"
        if ctrl or name not in _EDIT_ACTIONS:
            return None
        if name == "e":
            self.tool, self.draft = ("move" if self.tool == "edit" else "edit"), []
            return f"tool: {self.tool}"
        if name == "return":
            return self.finish() if self.draft else None
        if name in _SHAPE_KEYS:
            return self._drop(_SHAPE_KEYS[name], here)
        oid = m.obstacle_at(here) if here is not None else None
        if oid is None:
            return "point at an obstacle first"
        if name in ("delete", "backspace"):
            m.remove_obstacle(oid)
            return f"removed obstacle {oid}"
        m.resize_obstacle(oid, 1.1 if name == "." else 1 / 1.1)
        return f"resized obstacle {oid}"

    def draft_paths(self) -> list[tuple[list[WorldPoint], str, tuple[int, int, int]]]:
        """The obstacle being drawn, as a labelled path for :class:`~cablebot.sandbox.render.scene.Scene`."""
        if not self.draft:
            return []
        pts = self.draft + ([self.hover] if self.hover is not None else [])
        if len(pts) < 2:
            pts = pts * 2
        return [(pts, f"new obstacle ({len(self.draft)} corners)", (90, 90, 90))]

    def _drop(self, kind: str, p: WorldPoint | None) -> str:
        """``o`` / ``t`` / ``l``: the shape centred under the pointer; where there is no room for
        it, at the model's first free spot, and the message says why it is not under the pointer."""
        m = self.model
        why = self._not_here(p)
        if why is None and p is not None:
            try:
                return f"added obstacle {m.drop_shape(kind, p)}"
            except EditError as exc:  # it would overlap an obstacle, a cable's point, the wall ...
                why = str(exc)
        oid = m.drop_shape(kind)  # refused in turn (EditError, with its reason) if no spot is free
        x, y = m.env.obstacle(oid).rep
        return f"no room for a {kind} under the pointer ({why}): added obstacle {oid} at ({x:g}, {y:g}) instead"

    def _not_here(self, p: WorldPoint | None) -> str | None:
        """Why a shape cannot be centred at ``p`` (None: it may be tried there)."""
        if p is None:
            return "the pointer is not over the room"
        why = self.model.env.why_not_free(p)
        if why is not None:
            return f"the pointer is {why}"
        oid = self.model.obstacle_at(p)
        return None if oid is None else f"the pointer is on obstacle {oid}"

    def release(self) -> None:
        if self.drag is not None:
            self.model.history.end()
        self.drag = None


def coalesce_motions(events: Sequence[Any], motion: int) -> list[Any]:
    """``events`` with each run of consecutive mouse motions (type ``motion``) cut to its last:
    a window delivers several motions a frame while the mouse moves, and each one of a drag
    moves an obstacle, pushes the cables and reads the drag's stages; the frame shows only
    where the pointer ended.  Presses, releases and keys stay in their order."""
    return [ev for ev, nxt in zip(events, [*events[1:], None])
            if not (ev.type == motion and nxt is not None and nxt.type == motion)]
