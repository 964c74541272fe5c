"""Lessons: steps with a text and a check, part of the level format (docs/design.md §5, §6).

A level may carry ``"lesson": {"steps": [...], "next": "lesson-2-cancellation"}``.  Each step has
a ``text`` for the student, one ``check`` (a predicate over what the student has done so far,
:class:`Progress`, filled in by the front end from its model; the kinds and their words are in
:mod:`cablebot.core.lesson_checks`) and optionally a ``hint``, shown when an attempt misses.
``next`` names the lesson a course takes after this one.

Texts name controls by neutral action names in braces, ``"press {sketch}"``: each front end
renders them as its own control (:meth:`Step.render`; the window's key ``w``, the widget's button
``sketch a path``), and :meth:`Lesson.actions` tells a front end which controls the lesson uses.

A step may also ask for a prediction first: ``"predict": {"cable": 1}`` (cables count from 1,
like everything a person reads): the student types the word cable ``b1`` will have once the
check is met, and the feedback compares it with the word the model really gives the cable.
Validation names the field and the reason, like the rest of the level (words must be readable
and use the level's obstacle ids; cables must exist; actions must be known).

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
>>> lesson = parse_lesson({"steps": [{"text": "Press {sketch}, draw a", "check": {"sketch_word": "a"}}]}, env, 0)
>>> step = lesson.steps[0]
>>> step.met(Progress(sketch_words=(Word.parse("a"),), sketch_crossings=(1,)))
True
>>> step.met(Progress())
False
>>> step.render(step.text, {"sketch": "w"}), sorted(lesson.actions())
('Press w, draw a', ['sketch'])
"""

from __future__ import annotations

import re
import string
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .environment import Environment
from .errors import InvalidLevelError, InvalidWordError
from .freegroup import Word
from .lesson_checks import ACTIONS, CHECKS, Check, Progress, shown_word
from .level_checks import check_keys, read_list, read_number, read_object, read_string

__all__ = ["Check", "Step", "Lesson", "Progress", "parse_lesson", "lesson_progress", "CHECKS", "ACTIONS"]

_NAME = re.compile(r"^[a-z0-9][a-z0-9_-]*$")


def _fields(text: str) -> list[str]:
    """The ``{action}`` names in a text (``{{`` is a literal brace)."""
    return [f for _lit, f, _spec, _conv in string.Formatter().parse(text) if f is not None]


@dataclass(frozen=True)
class Step:
    """A text, a check, optionally a hint and a cable whose next word the student predicts.

    Parameters
    ----------
    text : str
        What the student reads; ``{action}`` names a control (:meth:`render`).
    check : Check
        The predicate over what the student has done (``LessonProgress``) that the step asks for.
    predict : int or None
        The cable (counted from 1: ``b1``) whose next word the student predicts first; None: no prediction.
    hint : str
        Shown after an attempt that misses (``""``: none).

    Examples
    --------
    >>> from cablebot.core import Word, lesson_progress, load_level
    >>> step = load_level("lesson-1-words").lesson.steps[2]
    >>> step.check.to_dict(), step.predict, step.render("Press {sketch}", {"sketch": "w"})
    ({'sketch_word': 'a b^-1'}, None, 'Press w')
    >>> drawn = lesson_progress([(Word.parse("a"), 1)], None, [], [], None, sketch_letters=[("a",)])
    >>> step.met(drawn), step.miss(drawn)
    (False, "not yet: your path crossed a's ray once (a) and its word is a, but the step asks for a b^-1. Hint: ...")
    >>> step.feedback(lesson_progress([(Word.parse("a b^-1"), 2)], None, [], [], None, sketch_letters=[("a", "b^-1")]))
    "your path crossed a's ray once and b's ray once (a b^-1) and its word is a b^-1: well done"
    """

    text: str
    check: Check
    predict: int | None = None
    """1-based cable number."""
    hint: str = ""

    def met(self, p: Progress) -> bool:
        return self.check.met(p)

    def actions(self) -> set[str]:
        """The neutral actions the step's text and hint name (a prediction adds ``predict``)."""
        out = set(_fields(self.text)) | set(_fields(self.hint))
        return out | {"predict"} if self.predict is not None else out

    @staticmethod
    def render(text: str, names: Mapping[str, str]) -> str:
        """The text with each ``{action}`` replaced by the front end's name for its control."""
        return text.format_map(dict(names))

    def feedback(self, p: Progress) -> str:
        """What to tell the student once the check is met."""
        if self.predict is None:
            return f"{self.check.describe(p)}: well done"
        have = p.cable_words[self.predict - 1] if len(p.cable_words) >= self.predict else None
        shown = shown_word(have) if have is not None else "unknown"
        if p.prediction is None:
            return f"cable b{self.predict}'s word is now {shown} (next time, predict it first)"
        said = shown_word(p.prediction)
        if p.prediction == have:
            return f"right: you predicted {said} and cable b{self.predict}'s word is {shown}"
        return f"not quite: you predicted {said}, but cable b{self.predict}'s word is {shown}"

    def miss(self, p: Progress) -> str | None:
        """What to say after an attempt that does not meet the check (with the hint), or None."""
        why = self.check.miss(p)
        if why is None:
            return None
        return f"not yet: {why}" + (f". Hint: {self.hint}" if self.hint else "")

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"text": self.text, "check": self.check.to_dict()}
        if self.hint:
            d["hint"] = self.hint
        if self.predict is not None:
            d["predict"] = {"cable": self.predict}
        return d


@dataclass(frozen=True)
class Lesson:
    """A level's teaching steps, taken in order, and the lesson a course takes next.

    Parameters
    ----------
    steps : tuple of Step
        The teaching steps, in order.
    next : str or None
        The name of the level a course takes next (None: the last one).

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lesson = load_level("lesson-1-words").lesson
    >>> len(lesson.steps), lesson.next, sorted(lesson.actions())
    (4, 'lesson-2-cancellation', ['next_lesson', 'sketch'])
    >>> [step.check.to_dict() for step in lesson.steps[:2]]
    [{'sketch_word': 'a'}, {'sketch_word': 'a^-1'}]
    """

    steps: tuple[Step, ...] = field(default=())
    next: str | None = None
    """The name of the lesson a course takes next (None: the last one)."""

    def actions(self) -> set[str]:
        """Every neutral action the lesson's steps name, plus ``next_lesson`` when there is one."""
        out: set[str] = set().union(*(s.actions() for s in self.steps))
        return out | {"next_lesson"} if self.next else out

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"steps": [s.to_dict() for s in self.steps]}
        if self.next:
            d["next"] = self.next
        return d


def parse_lesson(value: Any, env: Environment, cables: int, field: str = "lesson") -> Lesson:
    """Validate a lesson block against the level's obstacles and number of cables."""
    obj = read_object(value, field)
    check_keys(obj, field, ("steps",), ("next",))
    items = read_list(obj["steps"], f"{field}.steps", min_len=1, what="step")
    nxt = None
    if "next" in obj:
        nxt = read_string(obj["next"], f"{field}.next", nonempty=True)
        if not _NAME.match(nxt):
            raise InvalidLevelError(f"{field}.next", f"a level name (lower-case letters, digits, -), got {nxt!r}")
    return Lesson(tuple(_step(s, f"{field}.steps[{i}]", env, cables) for i, s in enumerate(items)), nxt)


def _text(obj: Mapping[str, Any], key: str, where: str) -> str:
    text = read_string(obj[key], f"{where}.{key}", nonempty=True)
    try:
        names = _fields(text)
    except ValueError as exc:
        raise InvalidLevelError(f"{where}.{key}", f"unbalanced braces ({exc}); write {{{{ for a brace") from None
    for name in names:
        if name not in ACTIONS:
            raise InvalidLevelError(f"{where}.{key}", f"no action {{{name}}}; the actions are "
                                    f"{', '.join(ACTIONS)}")
    return text


def _step(value: Any, where: str, env: Environment, cables: int) -> Step:
    obj = read_object(value, where)
    check_keys(obj, where, ("text", "check"), ("predict", "hint"))
    text = _text(obj, "text", where)
    hint = _text(obj, "hint", where) if "hint" in obj else ""
    check = _check(obj["check"], f"{where}.check", env)
    predict = None
    if "predict" in obj:
        p = read_object(obj["predict"], f"{where}.predict")
        check_keys(p, f"{where}.predict", ("cable",), ())
        predict = _count(p["cable"], f"{where}.predict.cable")
        if not 1 <= predict <= cables:
            have = f"cables b1 .. b{cables}" if cables else "no cables"
            raise InvalidLevelError(f"{where}.predict.cable", f"there is no cable b{predict}: the level has {have}")
    return Step(text, check, predict, hint)


_OPTIONS = {"sketch_word": ("min_crossings", "closed")}


def _check(value: Any, where: str, env: Environment) -> Check:
    obj = read_object(value, where)
    kinds = [k for k in CHECKS if k in obj]
    if len(kinds) != 1:
        raise InvalidLevelError(where, f"a check has exactly one of {', '.join(CHECKS)}, got "
                                f"{', '.join(map(str, obj)) or 'none'}")
    kind = kinds[0]
    check_keys(obj, where, (kind,), _OPTIONS.get(kind, ()))
    at = f"{where}.{kind}"
    if kind == "sketch_word":
        word = _word(obj[kind], at, env)
        least = _count(obj["min_crossings"], f"{where}.min_crossings") if "min_crossings" in obj else 0
        closed = _flag(obj["closed"], f"{where}.closed") if "closed" in obj else False
        return Check(kind, word=word, min_crossings=least, closed=closed)
    if kind in ("pulled_taut", "workspace_side"):
        return Check(kind, word=_word(obj[kind], at, env))
    if kind == "compare":
        c = read_object(obj[kind], at)
        check_keys(c, at, ("homotopic", "homologous"), ())
        homotopic, homologous = _flag(c["homotopic"], f"{at}.homotopic"), _flag(c["homologous"], f"{at}.homologous")
        if homotopic and not homologous:
            raise InvalidLevelError(at, "homotopic paths are always homologous (same word, same exponent sums)")
        return Check(kind, homotopic=homotopic, homologous=homologous)
    if kind == "workspace_area_above":
        return Check(kind, area=read_number(obj[kind], at, positive=True))
    if kind in ("workspaces_at_least", "workspaces_at_most", "tasks_at_least"):
        return Check(kind, count=_count(obj[kind], at))
    if kind == "tour_complete":
        if obj[kind] is not True:
            raise InvalidLevelError(at, f"must be true, got {obj[kind]!r}")
        return Check(kind)
    return _ray_check(obj[kind], at, env)


def _ray_check(value: Any, where: str, env: Environment) -> Check:
    r = read_object(value, where)
    check_keys(r, where, ("obstacle", "ray"), ())
    ids = _ids(r, where, env)
    if ids[0] == ids[1]:
        raise InvalidLevelError(where, "an obstacle cannot cross its own ray")
    return Check("ray_crossed", obstacle=ids[0], ray=ids[1])


def _flag(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise InvalidLevelError(where, f"must be true or false, got {value!r}")
    return value


def _ids(obj: Mapping[str, Any], where: str, env: Environment) -> tuple[str, str]:
    out = []
    for key in ("obstacle", "ray"):
        oid = read_string(obj[key], f"{where}.{key}", nonempty=True)
        if oid not in env.index:
            raise InvalidLevelError(f"{where}.{key}", f"no obstacle {oid!r}; the level has {', '.join(env.ids)}")
        out.append(oid)
    return out[0], out[1]


def _word(value: Any, where: str, env: Environment) -> Word:
    text = read_string(value, where)
    try:
        word = Word.parse(text)
        word.codes(env.index)
    except InvalidWordError as exc:
        raise InvalidLevelError(where, str(exc)) from None
    return word


def _count(value: Any, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise InvalidLevelError(where, f"must be a whole number >= 0, got {value!r}")
    return int(value)


def lesson_progress(sketches: Sequence[tuple[Word, int]], area: float | None,
                    ray_crossings: Sequence[tuple[str, str]], cable_words: Sequence[Word],
                    prediction: Word | None, *, sketch_letters: Sequence[tuple[str, ...]] = (),
                    sketch_closed: Sequence[bool] = (), comparison: tuple[bool, bool] | None = None,
                    taut_word: Word | None = None, workspace_count: int | None = None, tasks: int = 0,
                    tour_done: bool = False, workspace_words: Sequence[Word] | None = None) -> Progress:
    """A :class:`Progress` from plain values (the front ends' one way to build it).

    Parameters
    ----------
    sketches : sequence of (Word, int)
        Each finished sketch's reduced word and its number of ray crossings.
    area : float or None
        The selected workspace's area.
    ray_crossings : sequence of (str, str)
        ``(obstacle, ray)`` pairs crossed so far.
    cable_words : sequence of Word
        The cables' words now.
    prediction : Word or None
        The student's prediction.
    sketch_letters : sequence of tuple of str
        Each finished sketch's raw letters in crossing order.
    sketch_closed : sequence of bool
        Whether each finished sketch is a loop.
    comparison : (bool, bool) or None
        The last comparison's ``(homotopic, homologous)``.
    taut_word : Word or None
        The word of the sketch last pulled taut.
    workspace_count : int or None
        How many valid workspaces L allows (None while computing).
    tasks : int
        How many task points the scene has.
    tour_done : bool
        Whether a tour has run to its end.
    workspace_words : sequence of Word or None
        The highlighted workspace's side words.

    Returns
    -------
    Progress
        What the lesson's checks read.

    Examples
    --------
    >>> from cablebot.core import Word, lesson_progress, load_level
    >>> progress = lesson_progress([(Word.parse("a"), 1), (Word.parse("a b^-1"), 2)], None, [], [], None)
    >>> str(progress.sketch_words[-1]), progress.sketch_crossings, progress.workspace_area
    ('a b^-1', (1, 2), None)
    >>> load_level("lesson-1-words").lesson.steps[2].met(progress)  # "draw a path whose word is a b^-1"
    True
    """
    return Progress(tuple(w for w, _n in sketches), tuple(n for _w, n in sketches), area,
                    tuple(ray_crossings), tuple(cable_words), prediction, tuple(sketch_letters),
                    tuple(sketch_closed), comparison, taut_word, workspace_count, tasks, tour_done,
                    None if workspace_words is None else tuple(workspace_words))
