"""The frame's backdrop, kept between frames (docs/design.md §5; issue 12: 60 FPS while dragging).

The bottom of every picture is the background, the room's white rectangle and the valid
workspaces (§III-H): every one faintly, the chosen one highlighted.  While a person drags an
obstacle the workspaces stay the ones last computed until the worker's next result arrives, so
the backdrop of most frames is the backdrop of the frame before.  :class:`Backdrop` keeps a
copy of it and blits that instead of drawing it again; it redraws when anything it shows could
differ: the view (the room resized, sketch mode's panel), the list of workspaces (a new
result, an undo), the highlighted one, the "pending" dashes, or the workspaces layer switched.

The backdrop is what a fresh drawing gives because nothing else is drawn under it: it is the
first thing on a cleared surface, and the layers above it are drawn every frame.  Only the
app's pygame canvas uses it (a recording canvas must record every call).
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from typing import Any

__all__ = ["Backdrop"]


class Backdrop:
    """The cleared surface with the room and the workspaces drawn, copied for the next frame."""

    def __init__(self) -> None:
        self._key: tuple[Any, ...] | None = None
        self._shown: tuple[Any, ...] = ()
        self._copy: Any = None
        self.redraws = 0
        """How many times it was drawn rather than copied (the tests count them)."""

    def _same(self, key: tuple[Any, ...], shown: tuple[Any, ...]) -> bool:
        # workspaces by identity: a result's boundaries are new objects, and comparing them by
        # value would cost what drawing them costs
        return (key == self._key and len(shown) == len(self._shown)
                and all(a is b for a, b in zip(shown, self._shown)))

    def draw(self, canvas: Any, scene: Any, layers: Collection[str], paint: Callable[[], None]) -> None:
        """Blit the kept backdrop onto ``canvas.surface``, or run ``paint`` (which draws it) and
        keep a copy of what it drew."""
        surface = getattr(canvas, "surface", None)
        if surface is None or canvas.record:  # a trace holds every call, every frame
            paint()
            return
        shown = tuple(scene.workspaces) if "workspaces" in layers else ()
        key = (canvas.view, scene.highlight, scene.pending)  # the view holds the room and the size
        if self._copy is not None and self._same(key, shown):
            surface.blit(self._copy, (0, 0))
            return
        paint()
        if self._copy is None or self._copy.get_size() != surface.get_size():
            self._copy = surface.copy()
        else:
            self._copy.blit(surface, (0, 0))
        self._key, self._shown = key, shown
        self.redraws += 1
