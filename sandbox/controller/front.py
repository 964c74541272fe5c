"""What a front end shows of its controller, named once for the window and the widget.

:class:`FrontEnd` is the base of :class:`cablebot.sandbox.app.window.App` and
:class:`cablebot.sandbox.notebook.widget.CablebotWidget`: both hold a
:class:`~cablebot.sandbox.controller.controller.Controller` and let scripts and tests read its
state where they read it before the controller existed (``app.model``, ``w.playback``,
``w.message``).  Nothing here decides anything.
"""

from __future__ import annotations

from typing import Any

from cablebot.sandbox.model.design import WhatIf
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.model.pointer import Pointer

from .controller import Controller

__all__ = ["FrontEnd"]


class FrontEnd:
    """A window or widget over one :class:`Controller` (its attribute ``controller``)."""

    controller: Controller

    @property
    def model(self) -> Model:
        return self.controller.model

    @property
    def whatif(self) -> WhatIf:
        return self.controller.whatif

    @property
    def pointer(self) -> Pointer:
        return self.controller.pointer

    @property
    def playback(self) -> Playback | None:
        return self.controller.playback

    @property
    def layers(self) -> set[str]:
        return self.controller.layers

    @property
    def sketching(self) -> bool:
        return self.controller.sketching

    @property
    def paths(self) -> list[Any]:
        return self.controller.paths

    @property
    def save_error(self) -> str | None:
        return self.controller.save_error

    @property
    def message(self) -> str:
        return self.controller.message

    @message.setter
    def message(self, text: str) -> None:
        self.controller.message = text
