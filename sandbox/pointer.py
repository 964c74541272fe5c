"""What the mouse does to a scene, the same in every front end (DESIGN §5: one model, several canvases).

A :class:`Pointer` turns presses, motions and releases at *world* points (y up, the level's
units) into :class:`~cablebot.sandbox.app_model.Model` calls.  The pygame app and the notebook
canvas convert their own events (window pixels, canvas pixels) with their
:class:`~cablebot.sandbox.view.View` and hand them here, so a drag on either pushes the cables
exactly alike (the model's point-push of §IV-C).

Button 1: press on an anchor and drag to slide it along the boundary; press on an obstacle and
drag to move it (the grab offset is kept, so the obstacle does not jump under the pointer);
click near the boundary to add an anchor; click in free space to add a task.  Button 3 (the
notebook's "remove" tool): remove the anchor or task under the pointer.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .app_model import Model

__all__ = ["Drag", "Pointer", "PICK_PX"]

PICK_PX = 12
"""How near (in screen pixels) a press must be to an anchor, a task or the boundary."""

WorldPoint = tuple[float, float]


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
        anchor = m.nearest(m.anchors, w, radius)
        task = m.nearest(m.tasks, w, radius)
        if button == 3:
            return self._remove(anchor, task)
        if button != 1:
            return None
        oid = m.obstacle_at(w)
        if anchor is not None:
            self.drag = Drag("anchor", anchor, w)
        elif oid is not None and task is None:
            rep = m.env.obstacle(oid).rep
            self.drag = Drag("obstacle", oid, (w[0] - rep[0], w[1] - rep[1]))
        elif self._near_boundary(w, radius):
            i = m.add_anchor(w)
            return f"added anchor c{i + 1} at ({m.anchors[i][0]:g}, {m.anchors[i][1]:g})"
        elif inside:
            m.add_task((round(w[0] * 2) / 2, round(w[1] * 2) / 2))
            return f"added task t{len(m.tasks)}"
        return None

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
        d = self.drag
        if d is None:
            return
        w = (float(w[0]), float(w[1]))
        if d.kind == "obstacle":
            rep = self.model.env.obstacle(d.key).rep
            target = (w[0] - d.last[0], w[1] - d.last[1])
            self.model.move_obstacle(d.key, target[0] - rep[0], target[1] - rep[1])
        elif self.model.slide_anchor(d.key, w):
            d.last = w

    def release(self) -> None:
        self.drag = None
