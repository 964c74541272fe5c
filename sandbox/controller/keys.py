"""The controller's keys: one table from a key name to an action (docs/design.md §5).

Names are pygame's (``tab``, ``return``, ``space``, ``left``, ``[``); the notebook turns the
browser's (``Tab``, ``Enter``, `` ``, ``ArrowLeft``) into them.  A key goes, in this order, to a
prediction being typed, the open design panel, sketch mode's ``w`` / ``t`` / ``c``, the scene's
editing keys (:data:`~cablebot.sandbox.model.pointer.EDIT_KEYS`; ``,`` and ``.`` step the stages
instead while scenarios play) and then :data:`KEYS`.  The window adds its own (quit, help,
screenshot) before these.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cablebot.sandbox.render.scene import LAYERS

from .scenarios import SCRUB_SECONDS

__all__ = ["KEYS", "SKETCH_KEYS", "KeyAction", "HELP_KEYS", "browser_key"]

KeyAction = Callable[[Any, bool], None]
"""A key's action: ``(controller, shift) -> None``."""


def _space(c: Any, shift: bool) -> None:
    """Space plays and pauses the scenarios while they play, else the tour."""
    (c.toggle_scenarios if c.model.scenario is not None else c.toggle_play)()


def _stage(direction: int) -> KeyAction:
    return lambda c, shift: c.step_stage(direction)


def _layer(i: int) -> KeyAction:
    return lambda c, shift: c.toggle_layer(i)


KEYS: dict[str, KeyAction] = {
    "tab": lambda c, shift: c.cycle(-1 if shift else 1),
    "[": lambda c, shift: c.bump_limit(False),
    "]": lambda c, shift: c.bump_limit(True),
    "space": _space,
    "return": lambda c, shift: c.begin_prediction(),  # after the editing keys: a drawn shape closes first
    "n": lambda c, shift: c.step(),
    "-": lambda c, shift: c.set_speed(0.5),
    "=": lambda c, shift: c.set_speed(2.0),
    "y": lambda c, shift: c.set_physics(not c.physics),
    "escape": lambda c, shift: c.stop(),
    "m": lambda c, shift: c.cycle_scenarios(),
    ",": _stage(-1),
    ".": _stage(1),
    "left": lambda c, shift: c.scrub_by(-SCRUB_SECONDS),
    "right": lambda c, shift: c.scrub_by(SCRUB_SECONDS),
    "d": lambda c, shift: c.cycle_objective() if shift else c.design(),
    "w": lambda c, shift: c.set_sketching(not c.sketching),
    **{str((i + 1) % 10): _layer(i) for i in range(min(10, len(LAYERS)))},
}
"""What each key does (without ctrl); ``ctrl-s`` saves."""
SKETCH_KEYS: dict[str, KeyAction] = {
    "t": lambda c, shift: c.pull_taut(),
    "c": lambda c, shift: c.compare(),
}
"""Sketch mode's own keys (before the editing keys: ``t`` would drop a triangle)."""

HELP_KEYS = (
    ("tab / shift-tab", "next / previous workspace"),
    ("[ / ]", "L down / up by 5%"),
    ("space", "plan the tour and play / pause"),
    ("w", "sketch mode: drag to draw a path, see its ray crossings and word"),
    ("t / c", "in sketch mode: pull taut / compare the two sketches (right-click clears)"),
    ("enter", "lesson: type a prediction (enter again when done)"),
    ("d / shift-d", "design: best winch positions / next objective (drag a winch: heat strip)"),
    ("n", "single step (paused)"),
    ("- / =", "slower / faster"),
    ("y", "physics on / off for the tour and the scenarios"),
    ("escape", "stop the tour or the scenarios"),
    ("m", "scenarios (§IV-C): all, then each alone, then off; space pauses"),
    (", / .", "scenarios: previous / next stage (pauses)"),
    ("left / right", "scenarios: scrub back / forward 0.5 s"),
    ("1 .. 5", "layers: " + "  ".join(f"{i + 1} {n}" for i, n in enumerate(LAYERS[:5]))),
    ("6 .. 0", "layers: " + "  ".join(f"{(i + 6) % 10} {n}" for i, n in enumerate(LAYERS[5:10]))),
)
"""The keys above as the window's help lists them."""

_BROWSER = {"enter": "return", " ": "space", "arrowleft": "left", "arrowright": "right", "arrowup": "up",
            "arrowdown": "down", "esc": "escape"}


def browser_key(key: str) -> str:
    """A browser's ``KeyboardEvent.key`` as pygame names it (``Enter`` -> ``return``)."""
    return _BROWSER.get(key.lower(), key.lower())
