"""What the notebook widget's control mixins ask of the widget that hosts them.

:class:`~cablebot.sandbox.notebook.widget.CablebotWidget` mixes in the sketch, scene-editing, tour and
what-if controls; each reads the widget's model and level and calls back for a redraw, a quiet
update of its controls and a timer.  This base class names those calls once (the widget
defines them), so a mixin is type-checked on its own.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import Any

__all__ = ["WidgetHost", "running_loop"]


class WidgetHost:
    """The widget's side of its mixins: state they read and calls they make."""

    model: Any
    level: Any
    message: str
    w: Any  # ipywidgets, imported by the widget

    def redraw(self) -> None:
        raise NotImplementedError

    def _quiet(self, fn: Callable[[], None]) -> None:
        """Run ``fn`` (which sets controls) without the controls' own callbacks firing."""
        raise NotImplementedError

    def _later(self, name: str, delay: float, fn: Callable[[], None]) -> bool:
        """Call ``fn`` once after ``delay`` seconds on the kernel's loop; False outside a kernel."""
        raise NotImplementedError

    def _guard(self, fn: Callable[..., Any], *args: Any) -> None:
        """Call ``fn``, showing a :class:`~cablebot.core.errors.CablebotError` as the message."""
        raise NotImplementedError

    def _edited(self, selected: str | None = None) -> None:
        """After a scene edit: refresh the pickers (``selected`` the obstacle to select) and redraw."""
        raise NotImplementedError

    def _show_status(self, error: bool = False) -> None:
        raise NotImplementedError


def running_loop() -> asyncio.AbstractEventLoop | None:
    """The kernel's running event loop, or None outside one (a plain script, a test)."""
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None
