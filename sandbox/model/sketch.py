"""Sketch mode: draw a path by hand and watch its h-signature arise (paper §II-C, §II-D).

A :class:`Sketch` is a path drawn point by point.  Every ray crossing is recorded where it
happens: a numbered badge (1, 2, ... in crossing order), the letter it writes (``a`` for
right to left, ``a^-1`` for left to right, docs/design.md §3) and its position.  The raw word is
every letter in order; a letter that meets its inverse on top of the reduction stack cancels
it (free reduction, as it happens); what is left is the reduced word, the h-signature, and
its exponent sums are the H-signature.

:meth:`Sketchpad.pull_taut` then shrinks the path to the shortest path of its class
(:func:`cablebot.core.search.shortest_in_class`, §II-D) through frames in which the word never
changes while the length falls: frame ``k`` is the shortest path in the prefix's class from the
start to the point reached at ``k/n`` of the sketch's length, followed by the rest of the sketch.
Each frame is the sketch with a prefix replaced by a homotopic path, so it is in the sketch's
class; and moving the cut point by ``d`` lengthens the taut prefix by at most ``d`` while the
rest loses exactly ``d``, so the length never grows.

Two sketches with the same ends compare as homotopic (same reduced word), homologous only (same
H-signature, different words: the commutator ``a b a^-1 b^-1`` against the empty word), or
neither.  Everything here is front-end neutral: the app and the notebook call the same
:class:`Sketchpad` methods on ``model.sketch``; :func:`cablebot.sandbox.render.sketch.draw_sketch` draws it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from cablebot.core import (
    CablebotError,
    Environment,
    Point,
    VisibilityGraph,
    Word,
    homotopy_word,
    polyline_length,
    segment_codes,
    shortest_in_class,
)

__all__ = ["Crossing", "Sketch", "Comparison", "Sketchpad", "TautFrames", "pull_taut",
           "letter", "format_homology", "EMPTY"]

SKETCH_HIDES = frozenset({"workspaces", "cables", "statics", "tour", "tasks", "robot"})
"""Layers sketch mode leaves out, so that the sketch, the rays and the obstacles stand out."""

EMPTY = "(empty)"
MAX_SKETCHES = 4
"""Four sketches are kept, each with its number and colour for as long as it is shown."""
TAUT_SECONDS = 2.0
"""How long the pull-taut animation plays."""


def letter(code: int, ids: Sequence[str]) -> str:
    """The letter a signed 1-based code writes: ``a`` or ``a^-1``."""
    name = ids[abs(code) - 1]
    return name if code > 0 else f"{name}^-1"


def format_homology(vec: Sequence[int], ids: Sequence[str]) -> str:
    """``H(a, b) = (1, -1)``: the exponent sum of each obstacle's letter."""
    return f"H({', '.join(ids)}) = ({', '.join(str(int(v)) for v in vec)})"


@dataclass(frozen=True)
class Crossing:
    """One ray crossing of a sketch: ``number`` counts from 1 in crossing order."""

    number: int
    code: int
    letter: str
    point: Point


@dataclass
class Sketch:
    """A path drawn point by point; crossings, cancellations and words kept up to date."""

    env: Environment
    points: list[Point]
    crossings: list[Crossing] = field(default_factory=list)
    cancellations: list[tuple[int, int]] = field(default_factory=list)
    """``(earlier, later)`` crossing numbers that cancelled each other, in the order it happened."""
    stack: list[int] = field(default_factory=list)
    """Numbers of the crossings still standing: the reduced word, letter by letter."""

    @property
    def start(self) -> Point:
        return self.points[0]

    @property
    def end(self) -> Point:
        return self.points[-1]

    def extend(self, p: Point) -> list[Crossing]:
        """Append ``p``; the crossings its segment adds, in order (they may cancel others)."""
        a = self.points[-1]
        if p == a:
            return []
        new: list[Crossing] = []
        for code in segment_codes(a, p, self.env.reps):
            z = self.env.reps[abs(code) - 1]
            t = (float(z[0]) - a[0]) / (p[0] - a[0])
            pos = (float(z[0]), a[1] + t * (p[1] - a[1]))
            c = Crossing(len(self.crossings) + 1, code, letter(code, self.env.ids), pos)
            self.crossings.append(c)
            new.append(c)
            top = self.crossings[self.stack[-1] - 1] if self.stack else None
            if top is not None and top.code == -code:
                self.stack.pop()
                self.cancellations.append((top.number, c.number))
            else:
                self.stack.append(c.number)
        self.points.append(p)
        return new

    def cancelled(self) -> set[int]:
        return {n for pair in self.cancellations for n in pair}

    @property
    def raw_word(self) -> str:
        """Every letter in crossing order, nothing cancelled."""
        return " ".join(c.letter for c in self.crossings) or EMPTY

    @property
    def word(self) -> Word:
        """The reduced word, the h-signature (§II-C)."""
        return Word.from_codes((self.crossings[n - 1].code for n in self.stack), self.env.ids)

    def homology(self) -> tuple[int, ...]:
        """The H-signature: exponent sums, in obstacle order (our sign, docs/design.md §3)."""
        return tuple(self.word.exponent_sums(self.env.ids))

    @property
    def closed(self) -> bool:
        """Does the sketch end where it started (a loop, Proposition 1)?"""
        return len(self.points) > 2 and self.points[0] == self.points[-1]

    @property
    def length(self) -> float:
        return polyline_length(self.points)

    def point_at(self, s: float) -> tuple[Point, int]:
        """The point at arc length ``s`` and the index of the first vertex after it."""
        acc = 0.0
        for i in range(len(self.points) - 1):
            p, q = self.points[i], self.points[i + 1]
            d = math.dist(p, q)
            if d > 0 and acc + d >= s:
                t = (s - acc) / d
                return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])), i + 1
            acc += d
        return self.points[-1], len(self.points)

    def describe(self) -> str:
        """``raw a b b^-1 (3 cancels 2) -> reduced a   H(a, b) = (1, 0)``."""
        gone = ", ".join(f"{b} cancels {a}" for a, b in self.cancellations)
        return (f"raw {self.raw_word}{f' ({gone})' if gone else ''}  ->  reduced "
                f"{self.word or EMPTY}   {format_homology(self.homology(), self.env.ids)}")


@dataclass(frozen=True)
class TautFrames:
    """The pull-taut animation: polylines, their words and lengths, frame by frame."""

    frames: tuple[tuple[Point, ...], ...]
    words: tuple[Word, ...]
    lengths: tuple[float, ...]


def pull_taut(sketch: Sketch, graph: VisibilityGraph, n: int = 40) -> TautFrames:
    """Frames from the sketch to the shortest path of its class; see the module docstring."""
    total = sketch.length
    frames: list[tuple[Point, ...]] = [tuple(sketch.points)]
    for k in range(1, n + 1):
        s = total * k / n
        cut, after = sketch.point_at(s)
        head = [*sketch.points[:after], cut] if k < n else list(sketch.points)
        word = homotopy_word(head, sketch.env)
        taut = shortest_in_class(graph, sketch.start, head[-1], word).points
        frames.append(tuple(taut) + tuple(sketch.points[after:]) if k < n else tuple(taut))
    words = tuple(homotopy_word(f, sketch.env) for f in frames)
    lengths = tuple(polyline_length(list(f)) for f in frames)
    return TautFrames(tuple(frames), words, lengths)


@dataclass(frozen=True)
class Comparison:
    """Two sketches side by side: homotopic (same word), homologous (same H-signature)?"""

    same_ends: bool
    same_class: bool
    same_homology: bool
    words: tuple[Word, Word]
    homology: tuple[tuple[int, ...], tuple[int, ...]]

    def explain(self) -> str:
        w1, w2 = (str(w) or EMPTY for w in self.words)
        if not self.same_ends:
            return "the two sketches do not share their ends: draw the second from the first's " \
                   "start to its end (it snaps on)"
        if self.same_class:
            return f"same class: both words are {w1} (homotopic, so homologous too)"
        if self.same_homology:
            return (f"not homotopic ({w1} vs {w2}) but the same H-signature {self.homology[0]}: "
                    "homology cannot tell them apart, the word can")
        return f"different classes ({w1} vs {w2}) and different H-signatures"


class Sketchpad:
    """The sketches of one scene and the pull-taut animation: the Model-level API.

    ``env_of`` gives the scene's current environment; sketches drawn in another one (an
    obstacle has moved since) are dropped, with a message, rather than shown with stale words.
    """

    def __init__(self, env_of: Callable[[], Environment], snap_px: float = 3.0) -> None:
        self._env_of = env_of
        self.snap = snap_px
        self.sketches: list[Sketch] = []
        self.drawing = False
        self.message = ""
        self.taut: TautFrames | None = None
        self.taut_t = 0.0
        self.comparison: Comparison | None = None
        """The last comparison, until the next sketch begins."""
        self.comparisons = 0
        """How many comparisons were made (a lesson counts attempts)."""
        self.numbers: list[int] = []
        """Each kept sketch's number (1, 2, ... since the last clear): stable while it is shown."""
        self._graph: tuple[Environment, VisibilityGraph] | None = None

    # -- drawing -----------------------------------------------------------------
    def sync(self) -> None:
        env = self._env_of()
        if self.sketches and self.sketches[0].env is not env:
            self.clear()
            self.message = "the scene changed: sketches cleared (their words would be stale)"

    def graph(self) -> VisibilityGraph:
        env = self._env_of()
        if self._graph is None or self._graph[0] is not env:
            self._graph = (env, VisibilityGraph(env))
        return self._graph[1]

    def begin(self, p: Sequence[float], snap: float = 0.0) -> Sketch:
        """Start a new sketch at ``p`` (snapped onto the previous sketch's start within ``snap``)."""
        self.sync()
        env = self._env_of()
        pt = (float(p[0]), float(p[1]))
        if self.sketches and math.dist(pt, self.sketches[-1].start) <= snap:
            pt = self.sketches[-1].start
        why = env.why_not_free(pt)
        if why is not None:
            raise CablebotError(f"a sketch starts in free space: ({pt[0]:g}, {pt[1]:g}) is {why}")
        number = self.numbers[-1] + 1 if self.numbers else 1
        self.sketches = [*self.sketches[-(MAX_SKETCHES - 1):], Sketch(env, [pt])]
        self.numbers = [*self.numbers[-(MAX_SKETCHES - 1):], number]
        self.drawing, self.taut, self.comparison = True, None, None
        self.message = f"sketch {number}: drawing (word {EMPTY})"
        return self.sketches[-1]

    def draw_to(self, p: Sequence[float]) -> list[Crossing]:
        """Extend the sketch being drawn; a step into an obstacle is refused (the pen waits)."""
        if not self.drawing:
            return []
        sk = self.sketches[-1]
        pt = (float(p[0]), float(p[1]))
        if not self.graph().visible(sk.end, pt):
            self.message = "the path cannot go through an obstacle: go round it"
            return []
        new = sk.extend(pt)
        if new:
            self.message = self._crossing_message(sk, new)
        return new

    def _crossing_message(self, sk: Sketch, new: list[Crossing]) -> str:
        last = sk.cancellations[-1] if sk.cancellations else None
        c = new[-1]
        if last is not None and last[1] == c.number:
            first = sk.crossings[last[0] - 1]
            return (f"crossing {c.number} ({c.letter}) cancels crossing {first.number} "
                    f"({first.letter}): raw {sk.raw_word}, reduced {sk.word or EMPTY}")
        return f"crossing {c.number}: {c.letter}   raw {sk.raw_word}, reduced {sk.word or EMPTY}"

    def end(self, snap: float = 0.0) -> Sketch | None:
        """Finish the sketch (its end snapped onto the previous sketch's end within ``snap``)."""
        if not self.drawing:
            return None
        self.drawing = False
        sk = self.sketches[-1]
        # the end snaps onto the previous sketch's end (to compare) or, nearer, its own start (a loop)
        goals = [self.sketches[-2].end] if len(self.sketches) > 1 else []
        if len(sk.points) > 2:
            goals.append(sk.start)
        near = [g for g in goals if math.dist(sk.end, g) <= snap and self.graph().visible(sk.end, g)]
        if near and sk.end not in near:
            sk.extend(min(near, key=lambda g: math.dist(sk.end, g)))
        loop = " (a loop)" if sk.closed else ""
        self.message = f"sketch {self.numbers[-1]}{loop}: {sk.describe()}"
        return sk

    def clear(self) -> None:
        self.sketches, self.drawing, self.taut, self.taut_t = [], False, None, 0.0
        self.numbers, self.comparison = [], None
        self.message = "sketches cleared"

    # -- pull taut and compare -----------------------------------------------------
    def pull_taut(self, n: int = 40) -> TautFrames:
        """Compute the animation for the latest sketch and start playing it."""
        if not self.sketches or self.drawing:
            raise CablebotError("draw a sketch first (drag with the mouse), then pull it taut")
        self.sync()
        if not self.sketches:
            raise CablebotError(self.message)
        sk = self.sketches[-1]
        self.taut, self.taut_t = pull_taut(sk, self.graph(), n), 0.0
        lens = self.taut.lengths
        self.message = (f"pulling taut: word {sk.word or EMPTY} stays, length {lens[0]:.1f} -> "
                        f"{lens[-1]:.1f} (the shortest path of the class)")
        return self.taut

    def advance(self, dt: float) -> None:
        if self.taut is not None:
            self.taut_t = min(1.0, self.taut_t + dt / TAUT_SECONDS)

    @property
    def taut_index(self) -> int:
        if self.taut is None:
            return 0
        return round(self.taut_t * (len(self.taut.frames) - 1))

    def finish_taut(self) -> None:
        self.taut_t = 1.0

    def compare(self) -> Comparison:
        if len(self.sketches) < 2 or self.drawing:
            raise CablebotError("compare needs two finished sketches with the same ends")
        a, b = self.sketches[-2], self.sketches[-1]
        out = Comparison(a.start == b.start and a.end == b.end, a.word == b.word,
                         a.homology() == b.homology(), (a.word, b.word), (a.homology(), b.homology()))
        self.message = out.explain()
        self.comparison = out
        self.comparisons += 1
        return out

    def state(self) -> dict[str, Any]:
        """Plain data for scripts and tests (crossing numbers count from 1)."""
        out: dict[str, Any] = {"drawing": self.drawing, "message": self.message, "sketches": []}
        for i, sk in enumerate(self.sketches):
            out["sketches"].append({
                "points": [list(p) for p in sk.points],
                "badges": [{"number": c.number, "letter": c.letter, "point": list(c.point)}
                           for c in sk.crossings],
                "raw": sk.raw_word, "reduced": str(sk.word) or EMPTY,
                "homology": list(sk.homology()), "cancellations": [list(p) for p in sk.cancellations],
                "number": self.numbers[i] if i < len(self.numbers) else i + 1, "closed": sk.closed,
            })
        if self.taut is not None:
            out["taut"] = {"index": self.taut_index, "frames": len(self.taut.frames),
                           "lengths": list(self.taut.lengths),
                           "words": [str(w) or EMPTY for w in self.taut.words],
                           "shown": [list(p) for p in self.taut.frames[self.taut_index]]}
        return out
