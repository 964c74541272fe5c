"""The lesson course (levels/lesson-*.json) checked at the core level: every step met by its
scripted solution and not before, near misses refused with a reason, the course in order.

The student here is :class:`tests.lesson_course.CoreStudent` (core functions only, no front end);
the window and the widget play the same :data:`tests.lesson_course.SOLUTIONS` in their own tests.
"""

from __future__ import annotations

import pytest

from cablebot.core.freegroup import Word
from cablebot.core.lesson import ACTIONS, Progress, Step
from cablebot.core.level import builtin_levels, load_level
from tests.lesson_course import COURSE, MISSES, SOLUTIONS, CoreStudent


def _play_to(name: str, index: int) -> tuple[CoreStudent, tuple[Step, ...]]:
    """A student who has met the steps before ``index`` (each by its solution)."""
    level = load_level(name)
    student, steps = CoreStudent(level), level.lesson.steps
    for k in range(index):
        student.play(SOLUTIONS[name][k])
        assert steps[k].met(student.progress()), (name, k)
        student.new_step()
    return student, steps


def test_the_course_is_seven_lessons_in_order_with_enough_steps():
    lessons = sorted(p.stem for p in builtin_levels() if p.stem.startswith("lesson-"))
    assert sorted(COURSE) == lessons and len(lessons) >= 5
    for here, there in zip(COURSE, COURSE[1:]):
        assert load_level(here).lesson.next == there  # "next lesson" at the end of each
    assert load_level(COURSE[-1]).lesson.next is None
    assert sum(len(load_level(n).lesson.steps) for n in COURSE) >= 15


@pytest.mark.parametrize("name", COURSE)
def test_each_step_is_met_by_its_solution_and_not_before(name):
    level = load_level(name)
    steps = level.lesson.steps
    assert len(SOLUTIONS[name]) == len(steps)
    student = CoreStudent(level)
    for k, (step, inputs) in enumerate(zip(steps, SOLUTIONS[name])):
        for i, item in enumerate(inputs):
            assert not step.met(student.progress()), (name, k, i, "met before its inputs were done")
            student.play([item])
        assert step.met(student.progress()), (name, k, step.check, student.progress())
        assert step.feedback(student.progress())
        student.new_step()


@pytest.mark.parametrize("name, index", [(n, i) for n, d in MISSES.items() for i in d])
def test_near_misses_do_not_meet_the_step_and_say_why(name, index):
    student, steps = _play_to(name, index)
    student.play(MISSES[name][index])
    p = student.progress()
    assert not steps[index].met(p)
    miss = steps[index].miss(p)
    if steps[index].check.kind in ("sketch_word", "compare"):
        assert miss is not None and miss.startswith("not yet: ")
        said = miss.split(". Hint:")[0]
        assert said.count("its word is") <= 1, miss  # 'its word is a: its word is a, the step asks ...'
        if steps[index].hint:
            assert steps[index].hint in miss


def test_crossing_counts_count_crossings_per_ray():
    """One ray crossed twice is "a's ray twice", not "2 rays" (the issue's example)."""
    student, steps = _play_to("lesson-2-cancellation", 0)
    student.play(SOLUTIONS["lesson-2-cancellation"][0])
    text = steps[0].feedback(student.progress())
    assert "crossed a's ray twice (a a^-1)" in text and "2 rays" not in text
    student, steps = _play_to("lesson-1-words", 2)
    student.play(SOLUTIONS["lesson-1-words"][2])
    assert "crossed a's ray once and b's ray once (a b^-1)" in steps[2].feedback(student.progress())


def test_the_hint_of_lesson_1_step_3_describes_a_path_that_works():
    """The hint says: after a's ray, come back under a, then cross b's ray above b. The solution
    path does exactly that, and a path that goes under b instead (the old hint) writes b."""
    level = load_level("lesson-1-words")
    step = level.lesson.steps[2]
    assert "under a" in step.hint and "under b" not in step.hint
    student = CoreStudent(level)
    student.play([("sketch", [(100, 160), (30, 160), (30, 40), (170, 40), (170, 160), (120, 160)])])
    assert str(student.progress().sketch_words[-1]) == "a b"  # under b to its right: b, not b^-1


def test_texts_name_only_known_actions_and_render_per_front_end():
    names = {a: f"<{a}>" for a in ACTIONS}
    for name in COURSE:
        lesson = load_level(name).lesson
        for step in lesson.steps:
            shown = Step.render(step.text, names)
            assert "{" not in shown and "}" not in shown
            assert all(f"<{a}>" in shown for a in step.actions() if "{" + a + "}" in step.text)
        assert lesson.actions() <= set(ACTIONS)


def test_prediction_step_compares_with_the_point_push():
    student, steps = _play_to("lesson-6-moving", 1)
    student.play(SOLUTIONS["lesson-6-moving"][1])
    p = student.progress()
    assert p.cable_words[1] == Word.parse("a")  # back over b's ray: b^-1 a b -> a
    assert steps[1].feedback(p).startswith("right: you predicted a")


def test_progress_defaults_meet_nothing():
    for name in COURSE:
        for step in load_level(name).lesson.steps:
            assert not step.met(Progress())
