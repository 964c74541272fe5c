"""A lesson step's check, what the student has done (:class:`Progress`), and the words for both.

The checks (the kinds :data:`CHECKS`, parsed by :mod:`cablebot.core.lesson`):

``sketch_word``
    the last finished sketch's reduced word (§II-C); ``min_crossings`` asks for at least that
    many ray crossings before reduction (a step about cancellation), ``closed`` for a loop;
``compare``
    the last comparison of two sketches with the same ends said ``homotopic`` (same word) and
    ``homologous`` (same H-signature) as asked (§II-C's homotopy versus homology);
``pulled_taut``
    the latest sketch was pulled taut and its word (which the pull keeps) is this one (§II-D);
``workspace_area_above``, ``workspace_side``, ``workspaces_at_least``, ``workspaces_at_most``
    the highlighted workspace's area, one of its sides' words (§III, Proposition 1), the number
    of valid workspaces under the limit L (§III-H);
``ray_crossed``
    an obstacle's representative point crossed another's ray since the step began (§IV-C);
``tasks_at_least``, ``tour_complete``
    task points placed, a tour played to its end (§V, §VI).

Feedback counts what it names: one ray crossed twice is "crossed a's ray twice", never "crossed 2
rays" (:func:`crossing_phrase`).

>>> crossing_phrase(("a", "a^-1"))
"crossed a's ray twice (a a^-1)"
>>> crossing_phrase(("a", "b^-1"))
"crossed a's ray once and b's ray once (a b^-1)"
>>> crossing_phrase(())
'crossed no ray'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .freegroup import Word

__all__ = ["CHECKS", "ACTIONS", "Progress", "Check", "crossing_phrase", "shown_word"]

CHECKS = ("sketch_word", "compare", "pulled_taut", "workspace_area_above", "workspace_side", "workspaces_at_least",
          "workspaces_at_most", "ray_crossed", "tasks_at_least", "tour_complete")
"""The kinds of check a lesson step can have."""

ACTIONS = {
    "sketch": "sketch mode on / off",
    "pull_taut": "pull the latest sketch taut",
    "compare": "compare the last two sketches",
    "clear_sketches": "clear the sketches",
    "next_workspace": "show the next valid workspace",
    "lower_limit": "lower the length limit L by 5 %",
    "raise_limit": "raise the length limit L by 5 %",
    "predict": "type a prediction of a cable's word",
    "play_tour": "plan the tour and play it",
    "info": "show the level's description",
    "next_lesson": "open the next lesson",
}
"""The neutral actions a lesson's text names as ``{sketch}``; each front end renders the name as
its own control: the window's key (``w``), the widget's button (``sketch a path``)."""


def shown_word(w: Word | None) -> str:
    """A word as people read it: ``(empty)`` for the empty word."""
    return "(empty)" if w is None or not w else str(w)


def _times(n: int) -> str:
    return {1: "once", 2: "twice"}.get(n, f"{n} times")


def crossing_phrase(letters: tuple[str, ...]) -> str:
    """How many times the path crossed each ray, with the letters in order (§II-C)."""
    if not letters:
        return "crossed no ray"
    counts: dict[str, int] = {}
    for x in letters:
        owner = x.split("^")[0]
        counts[owner] = counts.get(owner, 0) + 1
    parts = [f"{o}'s ray {_times(n)}" for o, n in counts.items()]
    joined = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return f"crossed {joined} ({' '.join(letters)})"


@dataclass(frozen=True)
class Progress:
    """What the student has done, as the front end saw it (all counts from 1 for people).

    ``cablebot.core`` exports it as ``LessonProgress``; front ends build it with
    :func:`cablebot.core.lesson.lesson_progress`.

    Parameters
    ----------
    sketch_words : tuple of Word
        Reduced words of the finished sketches, the latest last.
    sketch_crossings : tuple of int
        Each finished sketch's number of ray crossings before reduction.
    workspace_area : float or None
        The highlighted workspace's area (None: none highlighted).
    ray_crossings : tuple of (str, str)
        ``(obstacle, ray owner)`` for every ray a representative point crossed this step (§IV-C).
    cable_words : tuple of Word
        The cables' words now, cable ``b1`` first (index 0).
    prediction : Word or None
        The word the student predicted for the step's cable (None: none typed).
    sketch_letters : tuple of tuple of str
        Each finished sketch's raw letters in crossing order (``("a", "a^-1")``).
    sketch_closed : tuple of bool
        Whether each finished sketch ends where it started (a loop).
    comparison : (bool, bool) or None
        The last comparison's ``(homotopic, homologous)``; None before any, or after a new sketch.
    taut_word : Word or None
        The word of the sketch last pulled taut (None: none pulled since the last sketch).
    workspace_count : int or None
        How many valid workspaces the limit L allows (None while they are being computed).
    tasks : int
        How many task points the scene has (placed so far).
    tour_done : bool
        Whether a tour has been played to its end.
    workspace_words : tuple of Word or None
        The highlighted workspace's side words, ``c1 -> c2`` first (None: none highlighted).

    Examples
    --------
    >>> from cablebot.core import LessonProgress, load_level
    >>> step = load_level("lesson-5-workspaces").lesson.steps[0]
    >>> step.check.to_dict(), LessonProgress().workspace_area
    ({'workspace_area_above': 20000.0}, None)
    >>> step.met(LessonProgress()), step.met(LessonProgress(workspace_area=25600.0))
    (False, True)
    """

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
    sketch_letters: tuple[tuple[str, ...], ...] = ()
    """The raw letters of each finished sketch in crossing order (``("a", "a^-1")``)."""
    sketch_closed: tuple[bool, ...] = ()
    """Does each finished sketch end where it started (a loop)?"""
    comparison: tuple[bool, bool] | None = None
    """The last comparison's ``(homotopic, homologous)``, None before any (or after a new sketch)."""
    taut_word: Word | None = None
    """The word of the sketch last pulled taut (None: none pulled since the last sketch)."""
    workspace_count: int | None = None
    """How many valid workspaces the limit L allows (None while they are being computed)."""
    tasks: int = 0
    tour_done: bool = False
    workspace_words: tuple[Word, ...] | None = None
    """The highlighted workspace's side words, c1 -> c2 first."""


@dataclass(frozen=True)
class Check:
    """One predicate of :data:`CHECKS` with its parameters."""

    kind: str
    word: Word | None = None
    min_crossings: int = 0
    area: float = 0.0
    obstacle: str = ""
    ray: str = ""
    closed: bool = False
    count: int = 0
    homotopic: bool = False
    homologous: bool = False

    def met(self, p: Progress) -> bool:
        k = self.kind
        if k == "sketch_word":
            return self._sketch_problem(p) is None
        if k == "compare":
            return p.comparison == (self.homotopic, self.homologous)
        if k == "pulled_taut":
            return p.taut_word is not None and p.taut_word == self.word
        if k == "workspace_area_above":
            return p.workspace_area is not None and p.workspace_area > self.area
        if k == "workspace_side":
            return p.workspace_words is not None and self.word in p.workspace_words
        if k in ("workspaces_at_least", "workspaces_at_most"):
            n = p.workspace_count
            return n is not None and (n >= self.count if k == "workspaces_at_least" else n <= self.count)
        if k == "tasks_at_least":
            return p.tasks >= self.count
        if k == "tour_complete":
            return p.tour_done
        return (self.obstacle, self.ray) in p.ray_crossings

    def _sketch_problem(self, p: Progress) -> str | None:
        """Why the last sketch does not meet a ``sketch_word`` check (None: it does)."""
        if not p.sketch_words:
            return "no sketch yet"
        word, n = p.sketch_words[-1], (p.sketch_crossings[-1] if p.sketch_crossings else 0)
        if self.closed and not (p.sketch_closed and p.sketch_closed[-1]):
            return "the path does not end where it started: close the loop"
        if word != self.word:
            return f"the step asks for {shown_word(self.word)}"  # the phrase before it says the word
        if n < self.min_crossings:
            return f"it crossed only {n} of the {self.min_crossings} rays asked for"
        return None

    def _sketch_phrase(self, p: Progress) -> str:
        letters = p.sketch_letters[-1] if p.sketch_letters else ()
        n = p.sketch_crossings[-1] if p.sketch_crossings else len(letters)
        what = crossing_phrase(letters) if letters or not n else f"made {n} ray crossings"
        shape = "loop" if self.closed else "path"
        word = shown_word(p.sketch_words[-1]) if p.sketch_words else "(none)"
        return f"your {shape} {what} and its word is {word}"

    def describe(self, p: Progress) -> str:
        """What the student did that meets the check, in words."""
        k = self.kind
        if k == "sketch_word":
            return self._sketch_phrase(p)
        if k == "compare":
            return {(True, True): "compare: same word, so homotopic (and homologous)",
                    (False, True): "compare: the same H-signature but different words: homologous, "
                                   "not homotopic",
                    (False, False): "compare: different words and different H-signatures"}.get(
                        (self.homotopic, self.homologous), "compare")
        if k == "pulled_taut":
            return f"pulled taut, the word {shown_word(self.word)} stayed while the length fell"
        if k == "workspace_area_above":
            return f"this workspace's area {p.workspace_area or 0:,.0f} is more than {self.area:,.0f}"
        if k == "workspace_side":
            sides = p.workspace_words or ()
            i = sides.index(self.word) + 1 if self.word in sides else 0
            product = Word()
            for w in sides:
                product = product * w
            return (f"side c{i} -> c{i % len(sides) + 1} winds round {shown_word(self.word)}, and the sides' "
                    f"words {' . '.join(shown_word(w) for w in sides)} multiply to {shown_word(product)}")
        if k in ("workspaces_at_least", "workspaces_at_most"):
            return f"L allows {p.workspace_count} valid workspaces"
        if k == "tasks_at_least":
            return f"{p.tasks} task points placed"
        if k == "tour_complete":
            return "the robot visited every task"
        return f"{self.obstacle}'s point crossed {self.ray}'s ray"

    def miss(self, p: Progress) -> str | None:
        """Why the student's latest attempt does not meet the check yet (None: nothing to say)."""
        if self.kind == "sketch_word":
            why = self._sketch_problem(p)
            return None if why is None or not p.sketch_words else f"{self._sketch_phrase(p)}, but {why}"
        if self.kind == "compare" and p.comparison is not None and not self.met(p):
            homotopic, homologous = p.comparison
            said = "homotopic" if homotopic else "homologous but not homotopic" if homologous else \
                "neither homotopic nor homologous"
            return f"compare says the two paths are {said}"
        return None

    def to_dict(self) -> dict[str, Any]:
        k = self.kind
        if k == "sketch_word":
            d: dict[str, Any] = {"sketch_word": str(self.word)}
            if self.min_crossings:
                d["min_crossings"] = self.min_crossings
            if self.closed:
                d["closed"] = True
            return d
        if k == "compare":
            return {"compare": {"homotopic": self.homotopic, "homologous": self.homologous}}
        if k in ("pulled_taut", "workspace_side"):
            return {k: str(self.word)}
        if k == "workspace_area_above":
            return {"workspace_area_above": self.area}
        if k in ("workspaces_at_least", "workspaces_at_most", "tasks_at_least"):
            return {k: self.count}
        if k == "tour_complete":
            return {"tour_complete": True}
        return {"ray_crossed": {"obstacle": self.obstacle, "ray": self.ray}}
