"""Lessons: steps with a text and a check, part of the level format (docs/design.md §5, §6).

A level may carry ``"lesson": {"steps": [...]}``.  Each step has a ``text`` for the student and
one ``check``, a predicate over what the student has done so far (:class:`Progress`, filled in
by the front end from its model):

``{"sketch_word": "a b^-1"}``
    the last finished sketch's reduced word (§II-C) is this one (``""`` is the empty word);
    ``"min_crossings": k`` also asks for at least ``k`` ray crossings before reduction, so that a
    step can ask for cancellations;
``{"workspace_area_above": 20000}``
    the highlighted workspace (§III-H) encloses more than this area;
``{"ray_crossed": {"obstacle": "a", "ray": "b"}}``
    obstacle ``a``'s representative point has crossed ``b``'s ray since the step began (§IV-C).

A step may also ask for a prediction first: ``"predict": {"cable": 1}`` (cables count from 1,
like everything a person reads): the student types the word cable ``b1`` will have once the
check is met, and the feedback compares it with the word the model really gives the cable.
Validation names the field and the reason, like the rest of the level (words must be readable
and use the level's obstacle ids; cables must exist).

>>> from cablebot.core.environment import Environment, Obstacle
>>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
>>> lesson = parse_lesson({"steps": [{"text": "Draw a", "check": {"sketch_word": "a"}}]}, env, 0)
>>> step = lesson.steps[0]
>>> step.met(Progress(sketch_words=(Word.parse("a"),), sketch_crossings=(1,)))
True
>>> step.met(Progress())
False
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .environment import Environment
from .errors import InvalidLevelError, InvalidWordError
from .freegroup import Word
from .level_checks import check_keys, read_list, read_number, read_object, read_string

__all__ = ["Check", "Step", "Lesson", "Progress", "parse_lesson", "CHECKS"]

CHECKS = ("sketch_word", "workspace_area_above", "ray_crossed")
"""The kinds of check a lesson step can have."""


@dataclass(frozen=True)
class Progress:
    """What the student has done, as the front end saw it (all counts from 1 for people)."""

    sketch_words: tuple[Word, ...] = ()
    """Reduced words of the finished sketches, the latest last."""
    sketch_crossings: tuple[int, ...] = ()
    """Their numbers of ray crossings before reduction."""
    workspace_area: float | None = None
    """The highlighted workspace's area."""
    ray_crossings: tuple[tuple[str, str], ...] = ()
    """``(obstacle, ray owner)`` for every ray a representative point crossed this step."""
    cable_words: tuple[Word, ...] = ()
    prediction: Word | None = None


@dataclass(frozen=True)
class Check:
    """One predicate of :data:`CHECKS` with its parameters."""

    kind: str
    word: Word | None = None
    min_crossings: int = 0
    area: float = 0.0
    obstacle: str = ""
    ray: str = ""

    def met(self, p: Progress) -> bool:
        if self.kind == "sketch_word":
            return bool(p.sketch_words) and p.sketch_words[-1] == self.word and \
                (p.sketch_crossings[-1] if p.sketch_crossings else 0) >= self.min_crossings
        if self.kind == "workspace_area_above":
            return p.workspace_area is not None and p.workspace_area > self.area
        return (self.obstacle, self.ray) in p.ray_crossings

    def describe(self, p: Progress) -> str:
        """What the student did that meets the check, in words."""
        if self.kind == "sketch_word":
            n = p.sketch_crossings[-1] if p.sketch_crossings else 0
            return f"your path crossed {n} ray{'s' if n != 1 else ''} and its word is " \
                   f"{self.word or '(empty)'}"
        if self.kind == "workspace_area_above":
            return f"this workspace's area {p.workspace_area or 0:,.0f} is more than {self.area:,.0f}"
        return f"{self.obstacle}'s point crossed {self.ray}'s ray"

    def to_dict(self) -> dict[str, Any]:
        if self.kind == "sketch_word":
            d: dict[str, Any] = {"sketch_word": str(self.word)}
            if self.min_crossings:
                d["min_crossings"] = self.min_crossings
            return d
        if self.kind == "workspace_area_above":
            return {"workspace_area_above": self.area}
        return {"ray_crossed": {"obstacle": self.obstacle, "ray": self.ray}}


@dataclass(frozen=True)
class Step:
    """A text, a check and optionally a cable whose next word the student predicts."""

    text: str
    check: Check
    predict: int | None = None
    """1-based cable number."""

    def met(self, p: Progress) -> bool:
        return self.check.met(p)

    def feedback(self, p: Progress) -> str:
        """What to tell the student once the check is met."""
        if self.predict is None:
            return f"{self.check.describe(p)}, well done"
        have = p.cable_words[self.predict - 1] if len(p.cable_words) >= self.predict else None
        shown = (str(have) or "(empty)") if have is not None else "unknown"
        if p.prediction is None:
            return f"cable b{self.predict}'s word is now {shown} (next time, predict it first)"
        said = str(p.prediction) or "(empty)"
        if p.prediction == have:
            return f"right: you predicted {said} and cable b{self.predict}'s word is {shown}"
        return f"not quite: you predicted {said}, but cable b{self.predict}'s word is {shown}"

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"text": self.text, "check": self.check.to_dict()}
        if self.predict is not None:
            d["predict"] = {"cable": self.predict}
        return d


@dataclass(frozen=True)
class Lesson:
    steps: tuple[Step, ...] = field(default=())

    def to_dict(self) -> dict[str, Any]:
        return {"steps": [s.to_dict() for s in self.steps]}


def parse_lesson(value: Any, env: Environment, cables: int, field: str = "lesson") -> Lesson:
    """Validate a lesson block against the level's obstacles and number of cables."""
    obj = read_object(value, field)
    check_keys(obj, field, ("steps",), ())
    items = read_list(obj["steps"], f"{field}.steps", min_len=1, what="step")
    return Lesson(tuple(_step(s, f"{field}.steps[{i}]", env, cables) for i, s in enumerate(items)))


def _step(value: Any, where: str, env: Environment, cables: int) -> Step:
    obj = read_object(value, where)
    check_keys(obj, where, ("text", "check"), ("predict",))
    text = read_string(obj["text"], f"{where}.text", nonempty=True)
    check = _check(obj["check"], f"{where}.check", env)
    predict = None
    if "predict" in obj:
        p = read_object(obj["predict"], f"{where}.predict")
        check_keys(p, f"{where}.predict", ("cable",), ())
        predict = _count(p["cable"], f"{where}.predict.cable")
        if not 1 <= predict <= cables:
            have = f"cables b1 .. b{cables}" if cables else "no cables"
            raise InvalidLevelError(f"{where}.predict.cable", f"there is no cable b{predict}: the level has {have}")
    return Step(text, check, predict)


def _check(value: Any, where: str, env: Environment) -> Check:
    obj = read_object(value, where)
    kinds = [k for k in CHECKS if k in obj]
    if len(kinds) != 1:
        raise InvalidLevelError(where, f"a check has exactly one of {', '.join(CHECKS)}, got "
                                f"{', '.join(map(str, obj)) or 'none'}")
    kind = kinds[0]
    check_keys(obj, where, (kind,), ("min_crossings",) if kind == "sketch_word" else ())
    if kind == "sketch_word":
        word = _word(obj[kind], f"{where}.sketch_word", env)
        least = _count(obj["min_crossings"], f"{where}.min_crossings") if "min_crossings" in obj else 0
        return Check(kind, word=word, min_crossings=least)
    if kind == "workspace_area_above":
        return Check(kind, area=read_number(obj[kind], f"{where}.{kind}", positive=True))
    r = read_object(obj[kind], f"{where}.ray_crossed")
    check_keys(r, f"{where}.ray_crossed", ("obstacle", "ray"), ())
    ids = _ids(r, f"{where}.ray_crossed", env)
    if ids[0] == ids[1]:
        raise InvalidLevelError(f"{where}.ray_crossed", "an obstacle cannot cross its own ray")
    return Check(kind, obstacle=ids[0], ray=ids[1])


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
                    prediction: Word | None) -> Progress:
    """A :class:`Progress` from plain values (the front ends' one way to build it)."""
    return Progress(tuple(w for w, _n in sketches), tuple(n for _w, n in sketches), area,
                    tuple(ray_crossings), tuple(cable_words), prediction)
