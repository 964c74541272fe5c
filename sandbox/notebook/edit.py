"""The notebook widget's scene-building panel: drop, draw, reshape and delete obstacles, resize the
room, undo, redo, save.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget`; each control is one action
of the controller (:class:`~cablebot.sandbox.controller.edit.EditActions`), itself the
front-end-neutral edit of :mod:`cablebot.sandbox.model.editing` (every edit is checked by the
level parser, so a refusal names its reason and the scene always saves as a loadable level).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cablebot.sandbox.model.editing import SHAPES

from .host import WidgetHost

__all__ = ["EditControls"]


class EditControls(WidgetHost):
    """Scene-editing controls for the widget."""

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

    def _wire_edit(self) -> None:
        g = self._guard
        clicks: list[tuple[Any, Any]] = [
            (self.drop_button, lambda: self.drop_shape(self.shape_picker.value)),
            (self.grow_button, lambda: self.resize_obstacle(self.obstacle_picker.value, 1.1)),
            (self.shrink_button, lambda: self.resize_obstacle(self.obstacle_picker.value, 1 / 1.1)),
            (self.remove_obstacle_button, lambda: self.remove_obstacle(self.obstacle_picker.value)),
            (self.close_button, self.finish_shape),
            (self.room_button, lambda: self.resize_room(self.room_w.value, self.room_h.value)),
            (self.undo_button, self.undo), (self.redo_button, self.redo),
            (self.save_button, lambda: self.save(self.save_path.value))]
        for button, act in clicks:
            button.on_click(lambda _b, act=act: g(act))

    def _edit_box(self) -> Any:
        w = self.w
        return w.VBox([
            w.HBox([self.shape_picker, self.drop_button, self.close_button]),
            w.HBox([self.obstacle_picker, self.grow_button, self.shrink_button, self.remove_obstacle_button]),
            w.HBox([self.room_w, self.room_h, self.room_button]),
            w.HBox([self.undo_button, self.redo_button, self.save_path, self.save_button])])

    def drop_shape(self, kind: str, center: Sequence[float] | None = None, size: float | None = None) -> str:
        """Drop a square, triangle or L (at ``center``, else the first free spot); returns its id."""
        oid = str(self._do(self.controller.drop_shape, kind, center, size))
        self._quiet(lambda: self._sync_obstacles(oid))  # the picker selects the new obstacle
        return oid

    def add_obstacle(self, points: Sequence[Sequence[float]]) -> str:
        oid = str(self._do(self.controller.add_obstacle, points))
        self._quiet(lambda: self._sync_obstacles(oid))
        return oid

    def finish_shape(self) -> str:
        """Close the obstacle whose corners were clicked with the *edit shape* tool."""
        return str(self._do(self.controller.finish_shape))

    def remove_obstacle(self, oid: str | None) -> None:
        self._do(self.controller.remove_obstacle, str(oid))

    def resize_obstacle(self, oid: str | None, factor: float) -> None:
        self._do(self.controller.resize_obstacle, str(oid), factor, selected=oid)

    def move_vertex(self, oid: str, i: int, p: Sequence[float]) -> None:
        """Move corner ``i`` (0-based) of obstacle ``oid`` to ``p``; refused with the reason."""
        self._do(self.controller.move_vertex, oid, i, p)

    def resize_room(self, width: float, height: float) -> None:
        self._do(self.controller.resize_room, width, height)

    def undo(self) -> bool:
        return bool(self._do(self.controller.undo))

    def redo(self) -> bool:
        return bool(self._do(self.controller.redo))

    def save(self, path: str | Path) -> Path:
        """Save the scene as a level file (:func:`cablebot.core.level.save_level`); returns the path
        (an existing file is overwritten when asked twice, as in the window)."""
        return Path(self._do(self.controller.save, path))
