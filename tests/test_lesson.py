"""Lessons (core/lesson.py): validated like the rest of the level, each step's check played in
the app as a person would, with feedback when it is met.

Each check is shown met by the action it asks for and not met by a near miss; the prediction
step's truth is the free-group revision of §IV-C (core/revision.py), an oracle independent of
the app's point-push of the cables.
"""

from __future__ import annotations

import copy
import json

import pytest

from cablebot.core.errors import InvalidLevelError
from cablebot.core.freegroup import Word
from cablebot.core.lesson import Progress, parse_lesson
from cablebot.core.level import LEVELS_DIR, load_level, parse_level
from cablebot.core.revision import revise
from cablebot.sandbox.app.script import app_state, run_script
from tests.lesson_course import COURSE

pygame = pytest.importorskip("pygame")

@pytest.fixture
def make_app():
    from cablebot.sandbox.app.window import App

    apps = []

    def make(name):
        app = App(load_level(name), headless=True, size=(600, 600), recompute="sync", physics=False)
        apps.append(app)
        return app

    yield make
    for app in apps:
        app.close()


def _lesson(app):
    return app_state(app)["lesson"]


def _move_a_over_b(app):
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 4},
                     {"do": "drag", "from": [35, 150], "to": [115, 150], "steps": 12},
                     {"do": "wait", "until": "idle"}])


@pytest.mark.parametrize("right", [True, False])
def test_lesson_3_predict_the_word_after_a_crosses_bs_ray(make_app, right):
    app = make_app("lesson-6-moving")
    before = app_state(app)["cable_words"][1]
    assert before == "a"
    truth = str(revise(Word.parse(before), "a", "b^-1"))  # a crosses r_b left to right
    guess = truth if right else "a"
    typed = [{"do": "key", "key": k} for k in guess.replace(" ", "|")]
    typed = [{"do": "key", "key": "space"} if s["key"] == "|" else s for s in typed]
    run_script(app, [{"do": "key", "key": "return"}, *typed, {"do": "key", "key": "return"}])
    assert _lesson(app)["prediction"] == guess
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 4}])
    assert _lesson(app)["step"] == 1  # rising crosses no ray
    run_script(app, [{"do": "drag", "from": [35, 150], "to": [115, 150], "steps": 12},
                     {"do": "wait", "until": "idle"}])
    assert _lesson(app)["step"] == 2
    assert app_state(app)["cable_words"][1] == truth
    verdict = "right: you predicted" if right else "not quite: you predicted a,"
    feedback = _lesson(app)["feedback"]
    assert verdict in feedback and truth in feedback
    assert any(verdict in line for line in app.scene().lesson)  # shown in the lesson panel


def test_lesson_3_without_prediction_still_tells_the_word(make_app):
    app = make_app("lesson-6-moving")
    _move_a_over_b(app)
    assert _lesson(app)["step"] == 2 and "next time, predict it first" in _lesson(app)["feedback"]


def test_a_prediction_that_cannot_be_read_is_refused(make_app):
    app = make_app("lesson-6-moving")
    run_script(app, [{"do": "key", "key": "return"}, {"do": "key", "key": "z"},
                     {"do": "key", "key": "return"}])
    assert "cannot read the prediction" in app.message and _lesson(app)["prediction"] is None


def test_each_check_kind_on_progress():
    env = load_level("lesson-6-moving").environment
    lesson = parse_lesson({"steps": [
        {"text": "t", "check": {"sketch_word": "a b^-1"}},
        {"text": "t", "check": {"sketch_word": "", "min_crossings": 2}},
        {"text": "t", "check": {"workspace_area_above": 20000}},
        {"text": "t", "check": {"ray_crossed": {"obstacle": "a", "ray": "b"}}}]}, env, 4)
    s1, s2, s3, s4 = lesson.steps
    assert s1.met(Progress((Word.parse("a b^-1"),), (2,))) and not s1.met(Progress((Word.parse("a"),), (1,)))
    assert s2.met(Progress((Word(),), (2,))) and not s2.met(Progress((Word(),), (0,)))
    assert s3.met(Progress(workspace_area=20000.5)) and not s3.met(Progress(workspace_area=20000))
    assert s4.met(Progress(ray_crossings=(("a", "b"),))) and not s4.met(Progress(ray_crossings=(("b", "a"),)))


def _with_lesson(lesson):
    data = json.loads((LEVELS_DIR / "lesson-6-moving.json").read_text())
    data["lesson"] = lesson
    return data


@pytest.mark.parametrize("lesson, field, reason", [
    ({"steps": []}, "lesson.steps", "at least 1 step"),
    ({"steps": [{"text": "x", "check": {"sketch_word": "a z"}}]}, "lesson.steps[0].check.sketch_word", "'z'"),
    ({"steps": [{"text": "x", "check": {"sketch_word": "a", "workspace_area_above": 3}}]},
     "lesson.steps[0].check", "exactly one of"),
    ({"steps": [{"text": "x", "check": {}}]}, "lesson.steps[0].check", "exactly one of"),
    ({"steps": [{"text": "", "check": {"sketch_word": "a"}}]}, "lesson.steps[0].text", "empty"),
    ({"steps": [{"text": "x", "check": {"workspace_area_above": -1}}]},
     "lesson.steps[0].check.workspace_area_above", "positive"),
    ({"steps": [{"text": "x", "check": {"ray_crossed": {"obstacle": "a", "ray": "a"}}}]},
     "lesson.steps[0].check.ray_crossed", "its own ray"),
    ({"steps": [{"text": "x", "check": {"ray_crossed": {"obstacle": "a", "ray": "q"}}}]},
     "lesson.steps[0].check.ray_crossed.ray", "no obstacle 'q'"),
    ({"steps": [{"text": "x", "predict": {"cable": 5}, "check": {"sketch_word": "a"}}]},
     "lesson.steps[0].predict.cable", "no cable b5"),
    ({"steps": [{"text": "x", "check": {"sketch_word": "a"}, "hints": "no"}]}, "lesson.steps[0]",
     "unknown key 'hints'"),
    ({"steps": [{"text": "press {sketchh}", "check": {"sketch_word": "a"}}]}, "lesson.steps[0].text",
     "no action {sketchh}"),
    ({"steps": [{"text": "x", "hint": "press {", "check": {"sketch_word": "a"}}]}, "lesson.steps[0].hint",
     "unbalanced braces"),
    ({"steps": [{"text": "x", "check": {"compare": {"homotopic": True, "homologous": False}}}]},
     "lesson.steps[0].check.compare", "always homologous"),
    ({"steps": [{"text": "x", "check": {"compare": {"homotopic": 1, "homologous": True}}}]},
     "lesson.steps[0].check.compare.homotopic", "true or false"),
    ({"steps": [{"text": "x", "check": {"tour_complete": False}}]}, "lesson.steps[0].check.tour_complete",
     "must be true"),
    ({"steps": [{"text": "x", "check": {"sketch_word": "a", "closed": "yes"}}]}, "lesson.steps[0].check.closed",
     "true or false"),
    ({"steps": [{"text": "x", "check": {"workspaces_at_most": -2}}]}, "lesson.steps[0].check.workspaces_at_most",
     "whole number"),
    ({"steps": [{"text": "x", "check": {"pulled_taut": "q"}}]}, "lesson.steps[0].check.pulled_taut", "'q'"),
    ({"steps": [{"text": "x", "check": {"tasks_at_least": 1, "closed": True}}]}, "lesson.steps[0].check",
     "unknown key 'closed'"),
    ({"steps": [{"text": "x", "check": {"sketch_word": "a"}}], "next": "Lesson 2!"}, "lesson.next",
     "a level name"),
    ({"steps": [{"text": "x", "check": {"sketch_word": "a", "min_crossings": 1.5}}]},
     "lesson.steps[0].check.min_crossings", "whole number"),
])
def test_bad_lessons_name_the_field(lesson, field, reason):
    with pytest.raises(InvalidLevelError) as err:
        parse_level(_with_lesson(lesson))
    assert err.value.field == field and reason in err.value.reason


def test_lessons_round_trip_through_to_dict():
    for name in COURSE:
        level = load_level(name)
        again = parse_level(copy.deepcopy(level.to_dict()))
        assert again.lesson == level.lesson and again == level
