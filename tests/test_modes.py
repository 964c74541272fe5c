"""The window's modes (sandbox/modes.py): short help per mode, one key per meaning, every
lesson action named in both front ends."""

from __future__ import annotations

import pytest

from cablebot.core.lesson import ACTIONS, Step
from cablebot.core.level import load_level
from cablebot.sandbox.model.modes import (
    MAX_ROWS,
    MODE_HELP,
    MODE_KEYS,
    MODES,
    WIDGET_NAMES,
    WINDOW_NAMES,
    help_rows,
    mode_bar,
)
from tests.lesson_course import COURSE


@pytest.mark.parametrize("mode", MODES)
def test_each_mode_help_is_short_and_one_key_per_meaning(mode):
    rows = help_rows(mode)
    assert len(rows) <= MAX_ROWS + 3  # the mode's keys plus h, i, q
    assert len(MODE_HELP[mode]) <= MAX_ROWS
    keys = [k for k, _ in rows]
    meanings = [m for _, m in rows]
    assert len(set(keys)) == len(keys) and len(set(meanings)) == len(meanings)
    assert not any(" in sketch mode" in m or "lesson:" in m for m in meanings)  # no mode qualifiers


@pytest.mark.parametrize("mode", [m for m in MODES if m != "explore"])
def test_each_modes_help_says_how_to_leave_it(mode):
    """A student in sketch mode read no way out in its help (the message said it, then went)."""
    assert any("leave" in what or "stop" in what or "close" in what for _k, what in MODE_HELP[mode]), mode


def test_mode_keys_are_distinct_and_not_reused_inside_a_mode_for_something_else():
    assert len(set(MODE_KEYS.values())) == len(MODES)
    for mode in MODES:
        for key, _ in MODE_HELP[mode]:
            other = [m for m, k in MODE_KEYS.items() if k == key and m != mode]
            assert not other, f"{key} in {mode} would also enter {other}"
    assert mode_bar()[2] == "w sketch"


def test_every_lesson_text_renders_in_both_front_ends():
    assert set(WINDOW_NAMES) == set(WIDGET_NAMES) == set(ACTIONS)
    for name in COURSE:
        for step in load_level(name).lesson.steps:
            window, widget = Step.render(step.text, WINDOW_NAMES), Step.render(step.text, WIDGET_NAMES)
            if "{" in step.text:
                assert window != widget  # "press w" in the window, "press \"sketch a path\"" in the widget


def test_every_key_is_in_the_help_of_some_mode() -> None:
    # #22: a key nobody can find is a control nobody uses (f, the wrench layer, and p were in none)
    from cablebot.sandbox.app.window import WINDOW_KEYS
    from cablebot.sandbox.controller.keys import KEYS

    shown = " ".join(k for m in MODES for k, _ in help_rows(m)).replace("/", " ").split()
    shown += [str(i % 10) for i in range(1, 11)]  # "1 .. 0"
    names = {"return": "enter", "space": "space", "-": "-", "=": "="}
    missing = [k for k in [*KEYS, *WINDOW_KEYS] if names.get(k, k) not in shown and k not in MODE_KEYS.values()]
    assert not missing, missing
    assert "f1" not in WINDOW_KEYS  # one key per meaning: h is the help
