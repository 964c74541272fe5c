"""The controller's design actions: the rig design what-if (paper §VII).

``d`` searches the best winch positions in the background and opens the panel; shift-``d``
scores by the next objective; in the open panel the digits choose a design, enter applies it
(one undo step), escape closes it.  Dragging a winch shows its heat strip
(:func:`~cablebot.sandbox.controller.whatif.begin_drag`); :meth:`DesignActions.show_strip` keeps
one on screen.  The state is :class:`~cablebot.sandbox.model.design.WhatIf`.
"""

from __future__ import annotations

from typing import Any

from cablebot.core import CablebotError

from .base import ControllerBase, action

__all__ = ["DesignActions"]


class DesignActions(ControllerBase):
    """The design panel and the heat strip."""

    @action
    def design(self) -> list[str]:
        """Start the search for the best winch positions and open the panel; returns its lines."""
        self.whatif.start_design()
        self.message = "design: searching the best winch positions (esc: cancel)"
        return self.whatif.panel_lines()

    @action
    def cycle_objective(self) -> str:
        """Score designs and strips by the next objective the scene supports."""
        name = self.whatif.cycle_objective()
        self.message = f"design objective: {name}"
        return name

    @action
    def choose_design(self, k: int) -> None:
        """Mark design ``k`` (0-based, shown as k+1) in the open panel."""
        self.whatif.choose(int(k))
        self.message = f"design {self.whatif.chosen + 1} chosen (enter: apply)"

    @action
    def apply_design(self) -> bool:
        """Put the chosen design's winches into the scene (one undo step); True if they moved."""
        if self.whatif.result is None:
            raise CablebotError("the design search is still running" if self.whatif.design is not None
                                else "run the design search first (d, or the design button)")
        self.end_tour()
        changed = self.whatif.apply()
        self.message = self.whatif.message
        return changed

    @action
    def close_design(self) -> None:
        self.whatif.close_panel()
        self.message = "design panel closed"

    def panel_key(self, name: str) -> bool:
        """A key of the open design panel (digits choose, enter applies, escape closes); False if
        the panel is closed or ``name`` is none of those."""
        if not self.whatif.panel_open:
            return False
        if len(name) == 1 and name in "123456789":
            self.choose_design(int(name) - 1)
        elif name == "return":
            self.apply_design()
        elif name == "escape":
            self.close_design()
        else:
            return False
        return True

    @action
    def show_strip(self, i: int) -> Any:
        """The heat strip of winch ``i`` (0-based, c{i+1}), as a drag of it shows it, kept on
        screen until the next drag or :meth:`clear_strip`."""
        if not 0 <= i < len(self.model.anchors):
            raise CablebotError(f"no winch c{i + 1}; the scene has {len(self.model.anchors)}")
        self.message = f"heat strip of winch c{i + 1} ({self.whatif.objective})"
        return self.whatif.strip_for(i)

    @action
    def clear_strip(self) -> None:
        self.whatif.clear_strip()
