"""The notebook widget's scene editing: drop, draw, reshape and delete obstacles, resize the room,
undo, redo, save.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget`; each method is the widget's side of
the front-end-neutral edit in :mod:`cablebot.sandbox.model.editing` (every edit is checked by the
level parser, so a refusal names its reason and the scene always saves as a loadable level).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cablebot.core import CablebotError, save_level
from cablebot.sandbox.model.editing import SHAPES

from .host import WidgetHost

__all__ = ["EditControls"]


class EditControls(WidgetHost):
    """Scene-editing controls for the widget; it provides the model, the pointer and the redraw."""

    pointer: Any

    def _build_edit_controls(self) -> None:

        w, small = self.w, self.w.Layout(width="auto")
        self.shape_picker = w.Dropdown(options=list(SHAPES), layout=w.Layout(width="100px"))
        self.drop_button = w.Button(description="drop", layout=small)
        self.obstacle_picker = w.Dropdown(description="obstacle", layout=w.Layout(width="160px"))
        self.grow_button, self.shrink_button, self.remove_obstacle_button = (
            w.Button(description=d, layout=small) for d in ("grow", "shrink", "delete"))
        self.close_button = w.Button(description="close the drawn shape", layout=small)
        narrow = {"description_width": "initial"}
        self.room_w = w.FloatText(description="room", layout=w.Layout(width="120px"), style=narrow)
        self.room_h = w.FloatText(description="x", layout=w.Layout(width="90px"), style=narrow)
        self.room_button = w.Button(description="resize room", layout=small)
        self.undo_button, self.redo_button = (w.Button(description=d, layout=small) for d in ("undo", "redo"))
        self.save_path = w.Text(value="my-level.json", layout=w.Layout(width="160px"))
        self.save_button = w.Button(description="save", layout=small)

    def _edit_box(self) -> Any:
        w = self.w
        return w.VBox([
            w.HBox([self.shape_picker, self.drop_button, self.close_button]),
            w.HBox([self.obstacle_picker, self.grow_button, self.shrink_button, self.remove_obstacle_button]),
            w.HBox([self.room_w, self.room_h, self.room_button]),
            w.HBox([self.undo_button, self.redo_button, self.save_path, self.save_button])])

    def drop_shape(self, kind: str, center: Sequence[float] | None = None, size: float | None = None) -> str:
        """Drop a square, triangle or L (at ``center``, else the first free spot); returns its id."""
        oid = self.model.drop_shape(kind, center, size)
        self.message = f"added obstacle {oid} ({kind})"
        self._edited(selected=oid)
        return oid

    def add_obstacle(self, points: Sequence[Sequence[float]]) -> str:
        oid = self.model.add_obstacle(points)
        self.message = f"added obstacle {oid}"
        self._edited(selected=oid)
        return oid

    def finish_shape(self) -> str:
        """Close the obstacle whose corners were clicked with the *edit shape* tool."""
        if not self.pointer.draft:
            raise CablebotError("click the corners of a new obstacle first (tool: edit shape)")
        self.message = self.pointer.finish()
        self._edited()
        return self.model.env.ids[-1]

    def remove_obstacle(self, oid: str | None) -> None:
        self.model.remove_obstacle(str(oid))
        self.message = f"removed obstacle {oid}"
        self._edited()

    def resize_obstacle(self, oid: str | None, factor: float) -> None:
        self.model.resize_obstacle(str(oid), factor)
        self._edited(selected=oid)

    def move_vertex(self, oid: str, i: int, p: Sequence[float]) -> None:
        """Move corner ``i`` (0-based) of obstacle ``oid`` to ``p``; refused with the reason."""
        self.model.move_vertex(oid, i, p)
        self._edited()

    def resize_room(self, width: float, height: float) -> None:
        self.model.resize_room(width, height)
        self.message = f"room {width:g} x {height:g}"
        self._edited()

    def undo(self) -> bool:
        done = self.model.undo()
        self.message = "undone" if done else "nothing to undo"
        self._edited()
        return done

    def redo(self) -> bool:
        done = self.model.redo()
        self.message = "redone" if done else "nothing to redo"
        self._edited()
        return done

    def save(self, path: str | Any) -> Any:
        """Save the scene as a level file (:func:`cablebot.core.level.save_level`); returns the path."""

        self.model.settle()
        out = save_level(self.model.to_level(), path)
        self.message = f"saved {out}"
        self._show_status()
        return out
