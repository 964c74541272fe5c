"""What the notebook widget's control panels ask of the widget that hosts them.

:class:`~cablebot.sandbox.notebook.widget.CablebotWidget` mixes in the tour, scene-editing,
sketch and what-if panels; each builds its ipywidgets, wires them to the controller's actions
through :meth:`WidgetHost._do` (the action, then the widget's refresh) and shows the controller's
state in them.  This base class names what they share once (the widget defines it), so a panel is
type-checked on its own.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import Any, TypeVar

from cablebot.sandbox.controller.controller import Controller

__all__ = ["WidgetHost", "running_loop", "TICK"]

TICK = 1 / 30
"""Seconds between frames while something plays in a kernel (and the step of the scripted runs)."""

R = TypeVar("R")


class WidgetHost:
    """The widget's side of its panels: state they read and calls they make."""

    controller: Controller
    level: Any
    w: Any  # ipywidgets, imported by the widget (untyped: its controls are Any)

    def redraw(self) -> None:
        raise NotImplementedError

    def _quiet(self, fn: Callable[[], None]) -> None:
        """Run ``fn`` (which sets controls) without the controls' own callbacks firing."""
        raise NotImplementedError

    def _guard(self, fn: Callable[..., Any], *args: Any) -> None:
        """Call ``fn``, showing a :class:`~cablebot.core.errors.CablebotError` as the message."""
        raise NotImplementedError

    def load(self, level: Any) -> None:
        """Open another level (the widget defines it)."""
        raise NotImplementedError

    def _do(self, fn: Callable[..., R], *args: Any, selected: str | None = None, **kwargs: Any) -> R:
        """Call a controller action, then refresh the controls and the canvas."""
        raise NotImplementedError

    def _show_status(self, error: bool = False) -> None:
        raise NotImplementedError

    def _show_whatif(self) -> None:
        raise NotImplementedError

    def _sync_tour_controls(self) -> None:
        raise NotImplementedError

    def _sync_sketch_controls(self) -> None:
        raise NotImplementedError

    def _sync_obstacles(self, selected: str | None) -> None:
        """The obstacle picker lists the scene's obstacles, ``selected`` chosen."""
        raise NotImplementedError

    def mouse_down(self, x: float, y: float, button: int = 1) -> None:
        raise NotImplementedError

    def mouse_move(self, x: float, y: float) -> None:
        raise NotImplementedError

    def mouse_up(self, x: float | None = None, y: float | None = None) -> None:
        raise NotImplementedError


def running_loop() -> asyncio.AbstractEventLoop | None:
    """The kernel's running event loop, or None outside one (a plain script, a test)."""
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None
