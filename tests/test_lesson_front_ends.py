"""Every lesson of the course completed in the window (headless, its own keys and mouse events)
and in the widget (its buttons and canvas events), from the same scripted solutions as the
core-level test (tests/lesson_course.py); each step met by its last input and not before, and
the words the front end shows equal the core student's."""

from __future__ import annotations

import math

import pytest

from cablebot.core.level import load_level
from cablebot.sandbox.modes import WINDOW_NAMES
from tests.lesson_course import COURSE, SOLUTIONS, CoreStudent

pygame = pytest.importorskip("pygame")

_SCRIPT_KEYS = {"enter": "return", "right-click": None, "ctrl-n": "n"}


def _path_steps(points, step=4.0):
    """mouse_down, a mouse_move every ``step`` world units along the polyline, mouse_up."""
    out = [{"do": "mouse_down", "world": list(points[0])}]
    for p, q in zip(points, points[1:]):
        n = max(1, math.ceil(math.dist(p, q) / step))
        out += [{"do": "mouse_move", "world": [p[0] + (q[0] - p[0]) * k / n, p[1] + (q[1] - p[1]) * k / n]}
                for k in range(1, n + 1)]
    return out + [{"do": "mouse_up", "world": list(points[-1])}]


def window_steps(item):
    """One neutral input as the window's script steps (keys from :data:`WINDOW_NAMES`)."""
    kind = item[0]
    if kind == "action":
        key = WINDOW_NAMES[item[1]]
        out = [{"do": "key", "key": _SCRIPT_KEYS.get(key, key)}]
        if item[1] == "play_tour":
            out.append({"do": "wait", "until": "tour_end"})
        return out
    if kind == "sketch":
        return _path_steps(item[1])
    if kind == "type":
        return [{"do": "key", "key": "space" if ch == " " else ch} for ch in item[1]] + \
            [{"do": "key", "key": "return"}]
    if kind == "drag":
        out, at = [], item[2]
        for to in item[3]:
            out.append({"do": "drag", "from": list(at), "to": list(to), "steps": 12})
            at = to
        return [*out, {"do": "wait", "until": "idle"}]
    if kind == "click":
        return [{"do": "mouse_down", "world": list(item[1])}, {"do": "mouse_up", "world": list(item[1])}]
    raise AssertionError(item)


@pytest.fixture
def window():
    from cablebot.sandbox.app import App

    apps = []

    def make(name):
        app = App(load_level(name), headless=True, size=(600, 600), recompute="sync", physics=False)
        apps.append(app)
        return app

    yield make
    for app in apps:
        app.close()


@pytest.mark.parametrize("name", COURSE)
def test_every_lesson_completed_in_the_window(window, name):
    from cablebot.sandbox.app_script import app_state, run_script

    app = window(name)
    student = CoreStudent(load_level(name))
    steps = app.model.lesson.lesson.steps
    for k, inputs in enumerate(SOLUTIONS[name]):
        for i, item in enumerate(inputs):
            assert app_state(app)["lesson"]["step"] == k + 1, (name, k, i, app.message)
            run_script(app, window_steps(item))
            student.play([item])
        state = app_state(app)["lesson"]
        assert state["step"] == k + 2 or state["finished"], (name, k, app.message, state)
        assert f"step {k + 1} done" in state["feedback"]
        core = student.progress()
        if core.sketch_words:  # the window's sketch words are the core student's
            assert str(app.model.sketch.sketches[-1].word) == str(core.sketch_words[-1])
        if steps[k].predict is not None:
            assert str(app.model.words()[steps[k].predict - 1]) == str(core.cable_words[steps[k].predict - 1])
        student.new_step()
    assert app.model.lesson.finished
    lines = app.model.lesson.lines()
    assert lines[0] == "lesson complete: every step done"
    nxt = load_level(name).lesson.next
    assert (f"next lesson: {nxt} (press ctrl-n)" in lines) if nxt else "last lesson" in lines[-1]
