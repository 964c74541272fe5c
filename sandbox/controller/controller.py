"""The one controller behind the pygame window and the notebook widget (docs/design.md §5).

Every user action is one method of :class:`Controller`, with one rule set and one status
message; the window (:class:`cablebot.sandbox.app.window.App`) and the widget
(:class:`cablebot.sandbox.notebook.widget.CablebotWidget`) only turn their input events into
these calls and draw :meth:`~ControllerBase.scene`.  The methods come by concern:

========================  ==============================================================
:class:`EditActions`      the mouse (press, move, release), workspace choice, L, layers,
                          scene edits, undo / redo, save
:class:`TourActions`      plan, play / pause, step, speed, stop, physics (§VI)
:class:`TeachActions`     sketch mode, pull taut, compare, lesson predictions (§II-C)
:class:`ScenarioActions`  the level's scenarios (§IV-C)
:class:`DesignActions`    the design panel and heat strip (§VII)
========================  ==============================================================

and :meth:`Controller.key` maps a key name to one of them (:mod:`.keys`).  After every action the
shared rules run once (:func:`~cablebot.sandbox.controller.base.action`): a stale tour stops, an
edit stops the scenarios, the lesson is checked.
"""

from __future__ import annotations

from .base import ControllerBase, action
from .design import DesignActions
from .edit import EditActions
from .keys import KEYS, SKETCH_KEYS
from .scenarios import ScenarioActions
from .teach import TeachActions
from .tour import TourActions

__all__ = ["Controller", "ControllerBase", "action"]


class Controller(EditActions, TourActions, TeachActions, ScenarioActions, DesignActions):
    """One level in front of a person: ``Controller(level)``, then actions."""

    @action
    def key(self, name: str, *, ctrl: bool = False, shift: bool = False, char: str = "") -> bool:
        """A key pressed, by pygame name (``char`` its text, for a typed prediction); False when
        no action has it."""
        if self.typing:
            self.type_key(name, char)
            return True
        if self.panel_key(name):
            return True
        if self.sketching and name in SKETCH_KEYS:
            SKETCH_KEYS[name](self, shift)
            return True
        stage_key = self.model.scenario is not None and name in (",", ".")  # not an obstacle's size
        if not stage_key and self.edit_key(name, ctrl=ctrl, shift=shift):
            return True
        if ctrl:
            if name == "s":
                self.save()
                return True
            return False
        act = KEYS.get(name)
        if act is None:
            return False
        act(self, shift)
        return True
