"""The window's modes and their keys, and each front end's name for a lesson's actions.

Six modes, one mode bar (docs/design.md §5, issue 22): what a person can do is what the current mode
offers, and the help lists only that (at most :data:`MAX_ROWS` rows), one key per meaning. A
lesson's text names actions neutrally (``{sketch}``, :data:`cablebot.core.lesson.ACTIONS`);
:data:`WINDOW_NAMES` renders them as the window's keys, :data:`WIDGET_NAMES` as the widget's
buttons.

>>> MODE_KEYS["sketch"], WINDOW_NAMES["compare"], WIDGET_NAMES["compare"]
('w', 'c', '"compare"')
"""

from __future__ import annotations

from cablebot.core import LESSON_ACTIONS as ACTIONS

__all__ = ["MODES", "MODE_KEYS", "MODE_HELP", "COMMON_HELP", "MAX_ROWS", "WINDOW_NAMES",
           "WIDGET_NAMES", "WIDGET_BUTTONS", "mode_bar", "help_rows"]

MODES = ("explore", "edit", "sketch", "tour", "scenarios", "design")
MODE_KEYS = {"explore": "x", "edit": "e", "sketch": "w", "tour": "r", "scenarios": "m", "design": "d"}
"""The key that enters each mode (``escape`` stops what plays, then goes back to explore)."""
MAX_ROWS = 12

COMMON_HELP = (("h", "this help (the keys of this mode)"), ("i", "the level's description on / off"),
               ("q", "quit (asks first when edits are unsaved)"))
MODE_HELP: dict[str, tuple[tuple[str, str], ...]] = {
    "explore": (
        ("drag", "move an obstacle (workspaces follow) or slide a winch"),
        ("click", "add a winch (near a wall) or a task"),
        ("right-click", "remove a winch or a task"),
        ("tab / shift-tab", "next / previous workspace"),
        ("[ / ]", "lower / raise L by 5 %"),
        ("1 .. 0", "layers on / off (0: robot)"),
        ("f", "wrench layer: where the cables hold the load"),
        ("ctrl-s", "save the level"),
        ("p", "screenshot (PNG)"),
    ),
    "edit": (
        ("drag", "move an obstacle's corner"),
        ("click", "place the corners of a new obstacle"),
        ("enter", "close the obstacle being drawn"),
        ("right-click", "remove an obstacle"),
        ("o / t / l", "drop a square / triangle / L under the pointer"),
        (", / .", "shrink / grow the obstacle under the pointer"),
        ("delete", "remove the obstacle under the pointer"),
        ("ctrl-z", "undo"),
        ("ctrl-shift-z", "redo"),
        ("e / x", "leave edit mode (back to explore)"),
    ),
    "sketch": (
        ("drag", "draw a path: each ray crossing writes a letter"),
        ("t", "pull the latest path taut"),
        ("c", "compare the last two paths"),
        ("right-click", "clear the paths"),
        ("enter", "type a prediction (lesson)"),
        ("w / x", "leave sketch mode (back to explore)"),
    ),
    "tour": (
        ("click", "add a task"),
        ("right-click", "remove a task"),
        ("space", "plan the tour and play / pause"),
        ("n", "one step (paused)"),
        ("- / =", "slower / faster"),
        ("y", "physics on / off"),
        ("escape", "stop the tour"),
    ),
    "scenarios": (
        ("m", "next choice: all scenarios, each alone, off"),
        ("space", "play / pause"),
        (", / .", "previous / next stage"),
        ("left / right", "back / forward 0.5 s"),
        ("y", "physics on / off"),
        ("escape", "stop"),
    ),
    "design": (
        ("d", "search the best winch positions"),
        ("shift-d", "next objective"),
        ("1 .. 9", "choose a design"),
        ("enter", "apply the chosen design"),
        ("drag a winch", "its heat strip along the walls"),
        ("escape", "close the design panel"),
    ),
}

WINDOW_NAMES = {"sketch": "w", "pull_taut": "t", "compare": "c", "clear_sketches": "right-click",
                "next_workspace": "tab", "lower_limit": "[", "raise_limit": "]", "predict": "enter",
                "play_tour": "space", "info": "i", "next_lesson": "ctrl-n"}
"""A lesson action as the window's key."""
WIDGET_BUTTONS = {"sketch": "sketch a path", "pull_taut": "pull taut", "compare": "compare",
                  "clear_sketches": "clear sketches", "next_workspace": "next ▶", "lower_limit": "L −5 %",
                  "raise_limit": "L +5 %", "predict": "predict", "play_tour": "plan tour",
                  "info": "about this level", "next_lesson": "next lesson ▶"}
"""A lesson action as the widget's button (its label)."""
WIDGET_NAMES = {**{k: f'"{v}"' for k, v in WIDGET_BUTTONS.items()},
                "play_tour": '"plan tour", then "▶ play / pause"'}
"""The button as a lesson's text names it (in quotes)."""


def mode_bar() -> list[str]:
    """The mode bar's labels: ``"w sketch"``."""
    return [f"{MODE_KEYS[m]} {m}" for m in MODES]


def help_rows(mode: str) -> list[tuple[str, str]]:
    """The help of one mode: its keys, then the keys every mode has."""
    return [*MODE_HELP[mode], *COMMON_HELP]


assert set(WINDOW_NAMES) == set(ACTIONS) == set(WIDGET_BUTTONS), "every lesson action has a key and a button"
