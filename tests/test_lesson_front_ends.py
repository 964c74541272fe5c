"""Every lesson of the course completed in the window (headless, its own keys and mouse events)
and in the widget (its buttons and canvas events), from the same scripted solutions as the
core-level test (tests/lesson_course.py); each step met by its last input and not before, and
the words the front end shows equal the core student's."""

from __future__ import annotations

import math

import pytest

from cablebot.core.lesson import Step
from cablebot.core.level import load_level
from cablebot.sandbox.model.modes import WIDGET_BUTTONS, WIDGET_NAMES, WINDOW_NAMES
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


@pytest.mark.parametrize("name", COURSE)
def test_every_lesson_completed_in_the_window(make_app, name):
    from cablebot.sandbox.app.script import app_state, run_script

    app = make_app(load_level(name))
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


def _canvas_path(w, points, step=10.0):
    """Canvas pixel events along the world polyline, as the browser sends them."""
    to = w.view.to_screen
    w.mouse_down(*to(points[0]))
    for p, q in zip(points, points[1:]):
        n = max(1, math.ceil(math.dist(p, q) / step))
        for k in range(1, n + 1):
            w.mouse_move(*to((p[0] + (q[0] - p[0]) * k / n, p[1] + (q[1] - p[1]) * k / n)))
    w.mouse_up()


def widget_play(w, item):
    """One neutral input through the widget's buttons and canvas events."""
    kind = item[0]
    if kind == "action":
        name = item[1]
        if name == "sketch":
            w.sketch_toggle.value = not w.sketch_toggle.value
        elif name == "play_tour":
            w.plan_button.click()
            w.play_button.click()
            while not w.playback.finished:
                w.run(1.0)
        elif name != "predict":  # predict: the student clicks into the text field
            button = {"pull_taut": w.taut_button, "compare": w.compare_button, "next_workspace": w.next_button,
                      "lower_limit": w.lower_button, "raise_limit": w.raise_button}[name]
            assert button.description == WIDGET_BUTTONS[name]
            button.click()
    elif kind == "sketch":
        _canvas_path(w, item[1])
    elif kind == "type":
        w.prediction.value = item[1]
        w.predict_button.click()
    elif kind == "drag":
        _canvas_path(w, [item[2], *item[3]])
        w.model.settle()
    elif kind == "click":
        x, y = w.view.to_screen(item[1])
        w.mouse_down(x, y)
        w.mouse_up(x, y)
    w.redraw()


@pytest.mark.parametrize("name", COURSE)
def test_every_lesson_completed_in_the_widget(make_widget, name):
    pytest.importorskip("ipywidgets")
    w = make_widget(name, size=500, recompute="sync", physics=False)
    steps = w.model.lesson.lesson.steps
    for k, inputs in enumerate(SOLUTIONS[name]):
        for i, item in enumerate(inputs):
            assert w.model.lesson.index == k, (name, k, i, w.message)
            widget_play(w, item)
        assert w.model.lesson.index == k + 1, (name, k, w.message, w.model.lesson.feedback)
        assert f"step {k + 1} done" in w.model.lesson.feedback
        if "{" in steps[k].text:  # the widget names its buttons, not the window's keys
            shown = w.model.lesson.text(steps[k])
            assert '"' in shown and shown == Step.render(steps[k].text, WIDGET_NAMES)
    assert w.model.lesson.finished
    nxt = load_level(name).lesson.next
    if nxt:
        w.next_lesson_button.click()
        assert w.level.name == nxt and w.model.lesson.index == 0
