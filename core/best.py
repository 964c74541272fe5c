"""The best workspaces without listing them all: best first, proven when complete (§III-F..H, §IV).

The paper's applications ask for the best workspace -- the largest (§III-H), the largest that
covers the tasks (§IV-B), the largest expected area under moving obstacles (§IV-C).  Listing
every valid workspace first grows exponentially with the slack of ``L``; this module keeps only
the best ``k`` and skips the geometry of every choice that cannot enter them:

* **Lazy classes.**  Each anchor pair's untangled classes come from the resumable class search
  of :mod:`cablebot.core.untangled`, pulled in length bands (Alg. 1, deepened as in
  :mod:`cablebot.core.enumeration`): after the band ending at ``L_k`` every valid workspace no
  longer than ``L_k`` has been considered, so a run stopped early holds the best of those.
* **Areas without geometry.**  The shoelace area is a sum of per-side terms (one per class the
  exclusion filter keeps, computed once, :func:`cablebot.core.bounds.side_term`), so the
  candidates the meet-in-the-middle join returns (Alg. 2, Proposition 1), a block of choices at
  a time, get their areas from ``n`` array additions.  Only those that can still enter the best
  ``k`` are checked, in decreasing area: their words exactly (Proposition 1), then their
  crossings (§III-E), the costly part.
* **Admissible bounds.**  Whatever has not been considered is bounded by the relaxations of
  :mod:`cablebot.core.bounds`: the free area, the per-side maxima (exact over the classes found
  that the exclusion filter keeps, since the others are in no valid loop; Dido's bound for a
  pair's classes not yet found), and the exclusion bound on the loop's length (no valid
  workspace at all when it exceeds ``L``).  A run is ``complete`` -- proven -- when
  every band is done or when the ``k``-th best beats the bound.

Ties are broken as :meth:`Boundary.sort_key` does (area, then length, then words), so the result
equals the head of the full enumeration's list.  Budgets (:class:`SearchBudget`) bound the wall
time and the process's resident memory; a stopped run still reports the best so far, the bound
and the gap.

>>> from cablebot.core.environment import Environment, Obstacle
>>> square = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))
>>> env = Environment(200, 200, (square,))
>>> run = best_workspaces_in(env, [(0, 0), (0, 200), (200, 200), (200, 0)], 1000, 2)
>>> run.complete, [r.value for r in run.best], [" | ".join(map(str, r.boundary.words)) for r in run.best]
(True, [25600.0, 25600.0], ['(empty) | (empty) | (empty) | (empty)', '(empty) | a^-1 | (empty) | a'])
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from .bays import corner_rig, simple_boundaries
from .best_report import (
    OBJECTIVES,
    BestReport,
    BestResult,
    Judge,
    Objective,
    Ranked,
    SearchBudget,
    SearchGuard,
    resident_megabytes,
)
from .boundary import Boundary, loop_crosses, make_boundary
from .bounds import ClassFilter, chord_term, dido, exclusion_length, side_caps, trail_term
from .enumeration import _TOL, _kept, _Pair, _steps, _Stop
from .environment import Environment
from .errors import InvalidLevelError
from .geometry import Point
from .homotopy import path_signatures
from .join import JoinTooLarge, candidate_blocks, closes
from .level import Level, Scenario
from .limits import require_limit
from .rig import WorkspaceError, anchor_ids, check_anchors, rig_graph
from .untangled import ClassSearch, remaining_lengths, shortest_length, unwind
from .visibility import VisibilityGraph

__all__ = ["Objective", "OBJECTIVES", "SearchBudget", "Ranked", "BestReport", "BestResult", "resident_megabytes",
           "stream_best", "best_workspaces", "best_workspaces_in"]

_FLUSH = 4096  # candidate choices gathered before their crossings are checked, largest first
_CHUNK = 50_000  # classes filtered or termed between two looks at the budget


# ------------------------------------------------------------------------------- the search
@dataclass
class _Top:
    """The best ``k`` entries so far, best first, each keyed by its sides' words."""

    k: int
    entries: list[tuple[tuple[tuple[int, ...], ...], Ranked]] = field(default_factory=list)
    """Each entry's key (its sides' class words, as codes: one workspace, whoever found it) and rank."""

    @property
    def full(self) -> bool:
        return len(self.entries) >= self.k

    def floor(self) -> float:
        """Value below which nothing can enter: the ``k``-th value (rounded as the sort keys
        round) less a margin for the two roundings of an area (per-side terms, the ring's)."""
        if not self.full:
            return -math.inf
        v = round(self.entries[-1][1].value, 6)
        return v - 1e-6 * max(1.0, abs(v))

    def holds(self, key: tuple[tuple[int, ...], ...]) -> bool:
        return any(c == key for c, _ in self.entries)

    def add(self, key: tuple[tuple[int, ...], ...], r: Ranked) -> bool:
        """Insert; True when the entry is among the best ``k``."""
        self.entries.append((key, r))
        self.entries.sort(key=lambda e: e[1].sort_key())
        del self.entries[self.k:]
        return any(c == key for c, _ in self.entries)

    def ranked(self) -> tuple[Ranked, ...]:
        return tuple(r for _, r in self.entries)


@dataclass
class _Best:
    """Book-keeping of one :func:`stream_best` run."""

    g: VisibilityGraph
    pts: list[Point]
    pairs: list[_Pair]
    firsts: list[float]
    caps: list[float]
    limit: float
    judge: Judge
    guard: SearchGuard
    top: _Top
    interval: float
    terms: list[list[float]] = field(default_factory=list)
    termed: list[int] = field(default_factory=list)
    """Per pair, how many of its kept classes have their term in ``terms``."""
    extremes: list[list[float]] = field(default_factory=list)
    """Per pair, the largest and the smallest term of the kept classes termed so far."""
    kept: list[list[int]] = field(default_factory=list)
    """Per pair, the classes the exclusion filter keeps (indices into the pair's lists)."""
    filter: ClassFilter | None = None
    tvec: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    seen_classes: list[int] = field(default_factory=list)
    checked: int = 0
    length: float = 0.0
    fresh: list[Ranked] = field(default_factory=list)
    seen: set[tuple[int, ...]] = field(default_factory=set)
    last: float = field(default_factory=time.monotonic)
    convex: float | None = None
    """The best value among the workspaces with convex bays (:meth:`seed`), once known."""

    def report(self, *, complete: bool = False, stopped: str | None = None) -> BestReport:
        self.last = time.monotonic()
        best = self.top.ranked()
        # a stopped run reports at once: its bound takes Dido's for the classes not yet filtered
        bound = best[0].value if complete and best else (0.0 if complete else self.bound(cheap=stopped is not None))
        new = tuple(x for x in self.fresh if any(x is y for y in best))  # not those pushed out since
        self.fresh = []
        return BestReport(best, bound, complete, stopped, self.checked, self.limit if complete else self.length,
                          self.limit, self.guard.seconds, tuple(len(p.lengths) for p in self.pairs), new,
                          None if complete else self.convex)

    def bound(self, *, cheap: bool = False) -> float:
        """An upper bound on every valid workspace's value (the best so far, or one not considered)."""
        top = self.top.entries[0][1].value if self.top.entries else 0.0
        return max(top, self.unseen(cheap=cheap))

    def unseen(self, *, cheap: bool = False) -> float:
        """An upper bound on the workspaces not considered yet (see the module docstring).

        ``cheap``: a pair with classes not yet filtered and termed (a million of them take seconds)
        gets Dido's bound over its cap, which holds for every class it has."""
        cap = self.judge.cap
        if not self.judge.by_area:
            return cap
        if len(self.pts) == 2:
            # the two sides are classes w and w^-1 between the same anchors, whose shortest paths
            # are one path both ways (a class holds one taut path, :mod:`.untangled`): area 0
            return 0.0
        n = len(self.pts)
        sides = []
        for sign in (1.0, -1.0):
            total = 0.0
            for i, p in enumerate(self.pairs):
                a, b = self.pts[i], self.pts[(i + 1) % n]
                # Dido's bound for a side no longer than the pair's longest class, any class
                anyone = sign * chord_term(a, b) + dido(self.caps[i], math.dist(a, b))
                if cheap and self._pending(i):
                    total += anyone
                    continue
                self._terms(i)
                # over the classes the exclusion filter keeps (the others are in no valid loop)
                best = self.extremes[i][0 if sign > 0 else 1] * sign
                if not p.search.exhausted:
                    best = max(best, anyone)
                total += best
            sides.append(total)
        return min(cap, max(sides))

    def _terms(self, i: int) -> list[float]:
        """The shoelace term of every class of pair ``i`` found so far that :meth:`_kept` keeps
        (computed once each; NaN for the classes it drops, which no valid loop uses)."""
        while len(self.terms) <= i:
            self.terms.append([])
            self.termed.append(0)
            self.extremes.append([-math.inf, math.inf])
        got, p, pts = self.terms[i], self.pairs[i], self.g.points
        kept = self._kept(i)
        got.extend([math.nan] * (len(p.lengths) - len(got)))
        for start, end in self._chunks(self.termed[i], len(kept)):
            hi, lo = self.extremes[i]
            for k in kept[start:end]:
                term = got[k] = trail_term(p.trails[k], pts)
                hi, lo = max(hi, term), min(lo, term)
            self.extremes[i] = [hi, lo]
            self.termed[i] = end
        return got

    def _chunks(self, start: int, end: int) -> Iterator[tuple[int, int]]:
        """``[start, end)`` in pieces of :data:`_CHUNK`, the budget looked at between them (a
        million classes take seconds to filter or term)."""
        for lo in range(start, end, _CHUNK):
            if lo > start:
                self.guard.check()
            yield lo, min(end, lo + _CHUNK)

    def _pending(self, i: int) -> bool:
        """Has pair ``i`` classes that :meth:`_kept` and :meth:`_terms` have not seen yet?"""
        seen = self.seen_classes[i] if i < len(self.seen_classes) else 0
        return len(self.pairs[i].lengths) > seen or i >= len(self.termed)

    def _signature(self, i: int, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Class ``k`` of pair ``i``: its H-signature at each task (§IV-B) and which tasks lie on it
        (computed when a choice first needs it).

        A loop's H-signature is the sum of its sides' (one ray per task), so a choice covers the
        tasks when, task by task, the sum is non-zero or some side passes through the task --
        :meth:`Judge.rank`'s test, without building the loop.
        """
        got = self.tvec.get((i, k))
        if got is None:
            pts = self.g.points
            path = [pts[v] for v in unwind(self.pairs[i].trails[k])]
            vec, on = path_signatures([path], np.asarray(self.judge.tasks, dtype=float).reshape(-1, 2))
            got = self.tvec[(i, k)] = (vec[0], on[0])
        return got

    def _covers(self, choice: tuple[int, ...]) -> bool:
        sigs = [self._signature(i, k) for i, k in enumerate(choice)]
        total = sum(v for v, _ in sigs)
        on = np.logical_or.reduce([o for _, o in sigs])
        return bool(np.all((total != 0) | on))

    def _kept(self, i: int) -> list[int]:
        """The classes of pair ``i`` found so far that :class:`ClassFilter` keeps."""
        while len(self.kept) <= i:
            self.kept.append([])
        if self.filter is None:
            self.filter = ClassFilter(self.g.env, self.pts, self.firsts, self.limit)
            self.seen_classes = [0] * len(self.pairs)
        got, p = self.kept[i], self.pairs[i]
        for lo, hi in self._chunks(self.seen_classes[i], len(p.lengths)):
            ok = self.filter.keeps(i, p.lengths[lo:hi], p.codes[lo:hi])
            got.extend((lo + np.flatnonzero(ok)).tolist())
            self.seen_classes[i] = hi
        return got

    def step(self, step: float) -> Iterator[BestReport]:
        """Pull every pair's classes up to ``step``, then consider the choices they close."""
        shortest = sum(self.firsts)
        for i, p in enumerate(self.pairs):
            for _ in p.pulling(min(step - (shortest - self.firsts[i]), self.caps[i]) + _TOL, self.guard):
                if time.monotonic() - self.last > self.interval:
                    yield self.report()  # a long band: the bound and the best so far, unchanged, on time
            self.guard.check()  # before a report files the band's classes (a million take seconds)
            if time.monotonic() - self.last > self.interval:
                yield self.report()
        counts = _kept(self.pairs, step)
        if counts is None or not all(counts):
            self.length = step
            return
        keep = [[k for k in self._kept(i) if k < c] for i, c in enumerate(counts)]
        if not all(keep):
            self.length = step
            return
        lengths = [[p.lengths[k] for k in ks] for p, ks in zip(self.pairs, keep, strict=True)]
        codes = [[p.codes[k] for k in ks] for p, ks in zip(self.pairs, keep, strict=True)]
        terms = [np.asarray(self._terms(i), dtype=float) for i in range(len(self.pairs))]
        lens = [np.asarray(p.lengths, dtype=float) for p in self.pairs]
        parts: list[np.ndarray] = []
        gathered = 0
        for block in self._blocks(lengths, codes, [np.asarray(ks, dtype=np.intp) for ks in keep], step + _TOL):
            self.guard.tick()
            area = np.abs(_column_sum(terms, block))
            if self.judge.by_area:
                block, area = block[area >= self.top.floor()], area[area >= self.top.floor()]
            parts.append(np.column_stack([area, _column_sum(lens, block), block]))
            gathered += len(block)
            if gathered >= _FLUSH:
                yield from self._flush(np.concatenate(parts))
                parts, gathered = [], 0
        if parts:
            yield from self._flush(np.concatenate(parts))
        self.length = step

    def _blocks(self, lengths: list[list[float]], codes: list[list[tuple[int, ...]]], keep: list[np.ndarray],
                limit: float) -> Iterator[np.ndarray]:
        """The closing candidates of Alg. 2 (:func:`~cablebot.core.join.candidate_blocks`), as
        arrays of class indices of the pairs (one row per choice), in parts small enough.

        A join that would build more than :data:`~cablebot.core.join.MAX_ROWS` half choices
        raises before it yields anything; the longest list is then split in two and each part
        joined on its own (their choices are disjoint and together all of them).
        """
        gen = candidate_blocks(lengths, codes, limit, letters=len(self.g.env.obstacles), tick=self.guard.check)
        try:
            first = next(gen, None)
        except JoinTooLarge:
            j = max(range(len(lengths)), key=lambda i: len(lengths[i]))
            if len(lengths[j]) < 2:
                raise
            h = len(lengths[j]) // 2
            for part in (slice(0, h), slice(h, None)):
                yield from self._blocks([ln[part] if i == j else ln for i, ln in enumerate(lengths)],
                                        [c[part] if i == j else c for i, c in enumerate(codes)],
                                        [ks[part] if i == j else ks for i, ks in enumerate(keep)], limit)
            return
        for block in itertools.chain([] if first is None else [first], gen):
            yield np.column_stack([ks[block[:, i]] for i, ks in enumerate(keep)])

    def _flush(self, rows: np.ndarray) -> Iterator[BestReport]:
        """Check the gathered choices (rows: area, length, class indices), largest area first,
        while they can still enter the best ``k``."""
        order = np.lexsort((np.round(rows[:, 1], 6), -np.round(rows[:, 0], 6)))
        ids = self.g.env.ids
        codes = [p.codes for p in self.pairs]
        for row in rows[order].tolist():
            area, choice = row[0], tuple(int(k) for k in row[2:])
            if self.judge.by_area and area < self.top.floor():
                break  # the rest are smaller still
            if not closes(codes, choice):
                continue  # a collision of the join's keys: the words do not cancel
            key = tuple(codes[i][k] for i, k in enumerate(choice))
            if self.top.holds(key) or (not self.judge.by_area and choice in self.seen):
                continue
            if self.judge.objective == "cover-tasks" and not self._covers(choice):
                continue
            self.guard.tick()
            if not self.judge.by_area:
                self.seen.add(choice)
            b = make_boundary([self.pairs[i].path(self.g, ids, k) for i, k in enumerate(choice)])
            self.checked += 1
            if loop_crosses(b.ring):
                continue
            r = self.judge.rank(b)
            if r is not None and self.top.add(key, r):
                self.fresh.append(r)
            if time.monotonic() - self.last > self.interval or (self.fresh and self.interval == 0):
                yield self.report()

    def seed(self, found: Iterator[Boundary]) -> Iterator[BestReport]:
        """The best simple workspaces of a corner rig (:func:`~cablebot.core.bays.simple_boundaries`,
        checked as the join checks a choice) as the first incumbents, ranked, then reported at once.

        They are valid workspaces, so they may enter the best ``k``; they prove nothing (the
        pinched workspaces are not among them), so the length bands still run."""
        index = self.g.env.index
        for b in found:
            self.checked += 1
            r = self.judge.rank(b)
            if r is not None and self.convex is None:
                self.convex = r.value  # they come best first
            key = tuple(p.word.codes(index) for p in b.paths)
            if r is not None and not self.top.holds(key) and self.top.add(key, r):
                self.fresh.append(r)
        if self.fresh:
            yield self.report()

    def proven(self, step: float) -> bool:
        """The ``k``-th best beats everything not considered yet (all longer than ``step``, so
        on an equal value they rank after it)."""
        if not self.top.full:
            return False
        kth, bound = self.top.entries[-1][1], round(self.unseen(), 6)
        value = round(kth.value, 6)
        return value > bound or (value == bound and round(kth.boundary.length, 6) < round(step, 6))


def _searches(g: VisibilityGraph, pts: list[Point], limit: float,
              guard: SearchGuard) -> tuple[list[_Pair], list[float], list[float]]:
    """Each pair's resumable class search, capped by :func:`~cablebot.core.bounds.side_caps`
    (Alg. 1's early stop, tightened by what the other sides must exclude)."""
    n = len(pts)
    ids = anchor_ids(g, pts)
    rests = []
    for i in range(n):
        guard.check()
        rests.append(remaining_lengths(g, ids[(i + 1) % n]))
    firsts = [shortest_length(g, ids[i], rests[i]) for i in range(n)]
    caps = side_caps(g.env, pts, firsts, limit) if all(math.isfinite(f) for f in firsts) else firsts
    pairs = [_Pair(ClassSearch(g, ids[i], ids[(i + 1) % n], caps[i] + _TOL, rest=rests[i], cancelled=guard))
             for i in range(n)]
    return pairs, firsts, caps


def _column_sum(values: list[np.ndarray], block: np.ndarray) -> np.ndarray:
    """Per row of ``block`` (class indices, one column per pair), the sum of ``values[i][k]``."""
    total = np.zeros(len(block))
    for i, v in enumerate(values):
        total += v[block[:, i]]
    return total


def stream_best(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    limit: float,
    k: int = 1,
    *,
    objective: str = "area",
    tasks: Sequence[Sequence[float]] = (),
    scenarios: Sequence[Scenario] = (),
    graph: VisibilityGraph | None = None,
    budget: SearchBudget | None = None,
    cancelled: Callable[[], bool] | None = None,
    levels: int = 4,
    interval: float = 0.1,
) -> Iterator[BestReport]:
    """The best ``k`` valid workspaces of length at most ``limit``, anytime (see the module docstring).

    Yields a :class:`BestReport` at least every ``interval`` seconds while working and whenever
    workspaces enter the best ``k`` (in ``new``), then a last one that is ``complete`` or says
    why it ``stopped``.
    """
    pts = check_anchors(anchors)
    if not limit > 0:
        raise InvalidLevelError("limit", f"the length limit must be positive, got {limit!r}")
    if k < 1:
        raise WorkspaceError(f"k must be at least 1, got {k}")
    judge = Judge(env, pts, objective, tasks, scenarios)
    guard = SearchGuard(None, cancelled, limits=budget)
    g = rig_graph(env, pts, graph)
    try:
        pairs, firsts, caps = _searches(g, pts, limit, guard)
    except _Stop as stop:
        yield BestReport((), judge.cap, False, stop.why, 0, 0.0, limit, guard.seconds, (0,) * len(pts))
        return
    run = _Best(g, pts, pairs, firsts, caps, limit, judge, guard, _Top(k), interval)
    shortest = max(sum(firsts), exclusion_length(env, pts, firsts))
    slack = _TOL * max(1.0, limit) + 1e-6
    if not shortest <= limit + slack or any(not c >= f - slack for c, f in zip(caps, firsts, strict=True)):
        yield run.report(complete=True)  # no loop short enough can exclude every obstacle: none is valid
        return
    try:
        if judge.by_area and corner_rig(env, pts):
            tasks = judge.tasks if judge.objective == "cover-tasks" else []
            yield from run.seed(simple_boundaries(g, pts, limit, k, tasks=tasks, tick=guard.tick))
        for step in sorted(set(_steps(shortest, limit, levels))):
            yield from run.step(step)
            if step < limit and run.proven(step):
                break
    except (_Stop, JoinTooLarge) as stop:
        yield run.report(stopped=stop.why if isinstance(stop, _Stop) else "the join's row limit")
        return
    yield run.report(complete=True)


def best_workspaces_in(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    limit: float,
    k: int = 1,
    *,
    objective: str = "area",
    tasks: Sequence[Sequence[float]] = (),
    scenarios: Sequence[Scenario] = (),
    graph: VisibilityGraph | None = None,
    budget: SearchBudget | None = None,
    cancelled: Callable[[], bool] | None = None,
    progress: Callable[[BestReport], None] | None = None,
) -> BestResult:
    """The best ``k`` valid workspaces of an environment and its anchors (§III-H, §IV-B, §IV-C).

    Runs :func:`stream_best` to its end; ``progress`` sees every report.

    Parameters
    ----------
    env : Environment
        The obstacles and the room.
    anchors : sequence of (x, y)
        The winches, in boundary order.
    limit : float
        Length limit L on a workspace's boundary.
    k : int
        How many of the best to return (at least 1).
    objective : {"area", "cover-tasks", "expected-area"}
        What "best" means: the largest area, the largest holding every task, or the largest
        expected area under ``scenarios``.
    tasks : sequence of (x, y)
        Task points (for ``"cover-tasks"``).
    scenarios : sequence of Scenario
        Moving-obstacle scenarios (for ``"expected-area"``).
    graph : VisibilityGraph, optional
        A visibility graph of ``env`` already built.
    budget : SearchBudget, optional
        Time (seconds) and resident-memory (MB) ceilings; None: no limit.
    cancelled : callable, optional
        Polled while searching; True stops the search.
    progress : callable, optional
        Called with every :class:`BestReport`.

    Returns
    -------
    BestResult
        The best found, ``complete`` when proven, and the last report (bound, gap, why stopped).

    Raises
    ------
    InvalidLevelError
        ``limit`` is not positive.
    WorkspaceError
        ``k`` is less than 1 or the objective is unknown.

    Examples
    --------
    >>> from cablebot.core import best_workspaces_in, load_level
    >>> lv = load_level("one-square")
    >>> run = best_workspaces_in(lv.environment, lv.anchors, 1000, objective="cover-tasks", tasks=[(100, 150)])
    >>> run.complete, run.incumbent.value, [str(w) for w in run.incumbent.boundary.words]  # bottom side over the square
    (True, 25600.0, ['(empty)', 'a^-1', '(empty)', 'a'])
    """
    last: BestReport | None = None
    for last in stream_best(env, anchors, limit, k, objective=objective, tasks=tasks, scenarios=scenarios,
                            graph=graph, budget=budget, cancelled=cancelled):
        if progress is not None:
            progress(last)
    assert last is not None  # the stream always ends with a report
    return BestResult(list(last.best), last.complete, last)


def best_workspaces(
    level: Level, k: int = 1, *, objective: str = "area", budget: SearchBudget | None = None,
    limit: float | None = None, progress: Callable[[BestReport], None] | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> BestResult:
    """The best ``k`` workspaces of a level for an objective (§III-H ``"area"``, §IV-B
    ``"cover-tasks"``, §IV-C ``"expected-area"``), proven when ``complete``.

    Parameters
    ----------
    level : Level
        The scene (its tasks and scenarios serve the objectives that need them).
    k : int
        How many of the best to return (at least 1).
    objective : {"area", "cover-tasks", "expected-area"}
        What "best" means.
    budget : SearchBudget, optional
        Time and resident-memory ceilings; None: no limit.
    limit : float, optional
        Length limit L; the level's ``"limit"`` by default.
    progress : callable, optional
        Called with every :class:`BestReport` (incumbent, bound, gap) as the search runs.
    cancelled : callable, optional
        Polled while searching; True stops the search.

    Returns
    -------
    BestResult
        The best found, ``complete`` when proven best, and the last report.

    Raises
    ------
    InvalidLevelError
        Neither ``limit`` nor the level's limit is given (the message says the shortest valid
        workspace's length).

    Examples
    --------
    >>> from cablebot.core.level import load_level
    >>> run = best_workspaces(load_level("paper-fig7"), 2)
    >>> run.complete, [r.value for r in run.best]
    (True, [22662.5, 22587.5])
    """
    return best_workspaces_in(level.environment, level.anchors, require_limit(level, limit), k,
                              objective=objective, budget=budget, tasks=level.tasks,
                              scenarios=level.scenarios, progress=progress, cancelled=cancelled)
