"""Every valid workspace, anytime: streamed as found, with progress, cancellable, on a budget (§III-F..H).

This is the fast route through Algorithms 1 and 2.  For each neighbouring anchor pair the
untangled classes come from the goal-directed search of :mod:`cablebot.core.untangled`, capped
by Alg. 1's early stop (lines 4-7) from the start: each pair's shortest path is known before any
class search runs (one Dijkstra from each anchor), so pair ``i`` is searched only up to
``L - sum of the other pairs' shortest paths``.  Alg. 2 is a meet-in-the-middle join over
length-sorted class lists that never builds what it rejects: the half products are enumerated
depth first and cut as soon as a length exceeds what is left, one half is indexed by its
reduced word, and the other half is streamed against the index.

Anytime.  :func:`stream_workspaces` yields :class:`Progress` reports.  It deepens the limit in
``levels`` steps (``L_1 < L_2 < ... < L``): after step ``k`` every valid workspace no longer
than ``L_k`` has been streamed, so a run stopped early still returns all the shortest ones.
A :class:`Budget` (seconds, megabytes) or a ``cancelled`` callable stop the run; the last report
then says ``stopped at budget: N found, not complete``.  :func:`enumerate_workspaces` collects a
run into one sorted list with its completeness.

>>> from cablebot.core.environment import Environment, Obstacle
>>> square = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))
>>> env = Environment(200, 200, (square,))
>>> run = enumerate_workspaces(env, [(0, 0), (0, 200), (200, 200), (200, 0)], 1000)
>>> run.complete, [b.area for b in run.workspaces]
(True, [25600.0, 25600.0, 25600.0, 25600.0])
>>> str(run.progress)
'done: 4 workspaces, complete (classes per pair 2/2/2/2)'
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace

from .boundary import Boundary, loop_crosses, make_boundary
from .environment import Environment
from .errors import InvalidLevelError
from .freegroup import Word
from .join import JoinTooLarge, matches
from .rig import WorkspaceError, anchor_ids, check_anchors, rig_graph
from .search import HomotopyPath
from .untangled import ClassSearch, Trail, remaining_lengths, shortest_length, unwind
from .visibility import VisibilityGraph

__all__ = ["Budget", "Progress", "Enumeration", "stream_workspaces", "enumerate_workspaces"]

_TOL = 1e-9  # the length tolerance of Alg. 1's early stop and Alg. 2's limit (as the reference)
_POLL = 256  # loop iterations between checks of the clock, the memory and the cancel flag


@dataclass(frozen=True)
class Budget:
    """Limits of one run: wall-clock ``seconds`` and growth of the peak memory in ``megabytes``.

    Parameters
    ----------
    seconds : float or None
        Wall-clock seconds the run may take (None: no limit).
    megabytes : float or None
        Growth of the process's peak resident memory the run may take, in megabytes (None: no limit).

    Raises
    ------
    WorkspaceError
        A limit that is given but not positive.

    Examples
    --------
    >>> from cablebot.core import Budget, enumerate_workspaces, load_level
    >>> lv = load_level("one-square")
    >>> run = enumerate_workspaces(lv.environment, lv.anchors, 1000, budget=Budget(seconds=5))
    >>> run.complete, len(run.workspaces)
    (True, 4)
    >>> Budget(seconds=0)
    Traceback (most recent call last):
        ...
    cablebot.core.rig.WorkspaceError: the budget's seconds must be positive, got 0
    """

    seconds: float | None = None
    megabytes: float | None = None

    def __post_init__(self) -> None:
        for name in ("seconds", "megabytes"):
            v = getattr(self, name)
            if v is not None and not v > 0:
                raise WorkspaceError(f"the budget's {name} must be positive, got {v!r}")


@dataclass(frozen=True)
class Progress:
    """One report of a run: what is known so far, and the workspaces ``new`` since the last one.

    Parameters
    ----------
    classes : tuple of int
        Untangled classes found so far per anchor pair (pair ``i`` runs from anchor ``i`` to ``i + 1``, from 0).
    pairs_done : int
        Pairs whose classes are all known up to the current step's length.
    found : int
        Valid workspaces streamed so far.
    length : float
        Every valid workspace no longer than this has been streamed.
    limit : float
        The run's length limit L.
    seconds : float
        Wall-clock seconds since the run started.
    new : tuple of Boundary
        Workspaces found since the previous report.
    complete : bool
        Every valid workspace within ``limit`` has been streamed.
    stopped : str or None
        ``"budget"`` or ``"cancelled"`` when the run ended early; None otherwise.

    Examples
    --------
    >>> from cablebot.core import enumerate_workspaces, load_level
    >>> lv = load_level("paper-fig7")
    >>> last = enumerate_workspaces(lv.environment, lv.anchors, 1000).progress
    >>> last.found, last.classes, last.complete
    (5, (4, 4, 4, 4), True)
    >>> str(last), last.brief()
    ('done: 5 workspaces, complete (classes per pair 4/4/4/4)', 'all 5 workspaces')
    >>> str(enumerate_workspaces(lv.environment, lv.anchors, 1000, cancelled=lambda: True).progress)
    'stopped at cancelled: 0 found, not complete'
    """

    classes: tuple[int, ...]
    """Untangled classes found so far per anchor pair (path ``i`` runs from anchor ``i`` to ``i+1``)."""
    pairs_done: int
    """Pairs whose classes are all known up to the current step's length."""
    found: int
    """Valid workspaces streamed so far."""
    length: float
    """Every valid workspace no longer than this has been streamed."""
    limit: float
    seconds: float
    new: tuple[Boundary, ...] = ()
    complete: bool = False
    stopped: str | None = None
    """``"budget"`` or ``"cancelled"`` when the run ended early."""

    def __str__(self) -> str:
        counts = "/".join(map(str, self.classes))
        found = f"{self.found} workspace{'' if self.found == 1 else 's'}"
        if self.complete:
            return f"done: {found}, complete (classes per pair {counts})"
        if self.stopped is not None:
            upto = f"; complete up to length {self.length:.6g} of {self.limit:.6g}" if self.length > 0 else ""
            return f"stopped at {self.stopped}: {self.found} found, not complete{upto}"
        n = len(self.classes)
        return (f"searching: pairs {self.pairs_done}/{n} done, classes per pair {counts}, "
                f"{found} found, complete up to length {self.length:.6g}")


    def brief(self) -> str:
        """A few words for a status line."""
        if self.complete:
            return f"all {self.found} workspaces"
        if self.stopped is not None:
            return f"stopped at {self.stopped}: {self.found} found, not complete"
        upto = f", all up to length {self.length:.0f}" if self.length > 0 else ""
        counts = "/".join(map(str, self.classes))
        return f"listing... {self.found} found{upto} (pairs {self.pairs_done}/{len(self.classes)}, classes {counts})"


@dataclass(frozen=True)
class Enumeration:
    """The outcome of a run: the workspaces found, largest first, and whether that is all of them.

    Parameters
    ----------
    workspaces : list of Boundary
        The valid workspaces found, largest first (:meth:`Boundary.sort_key`).
    complete : bool
        Whether that is every valid workspace within the limit.
    progress : EnumerationProgress
        The run's last report (its ``new`` emptied).

    Examples
    --------
    >>> from cablebot.core import enumerate_workspaces, load_level
    >>> lv = load_level("three-winches")
    >>> run = enumerate_workspaces(lv.environment, lv.anchors, 1000)
    >>> run.complete, [b.area for b in run.workspaces], run.progress.found
    (True, [15000.0, 10500.0, 9900.0], 3)
    """

    workspaces: list[Boundary]
    complete: bool
    progress: Progress


class _Stop(Exception):
    """Raised inside a run when the budget is spent or the caller cancelled."""

    def __init__(self, why: str) -> None:
        super().__init__(why)
        self.why = why


@dataclass
class _Guard:
    """Checks the clock, the memory and the cancel flag every :data:`_POLL` calls."""

    budget: Budget | None
    cancelled: Callable[[], bool] | None
    start: float = field(default_factory=time.monotonic)
    rss0: float = 0.0
    ticks: int = 0
    stopped: str | None = None

    def __post_init__(self) -> None:
        if self.budget is not None and self.budget.megabytes is not None:
            self.rss0 = _peak_megabytes()

    def __call__(self) -> bool:
        """True once the run must stop (also remembered in ``stopped``)."""
        if self.stopped is not None:
            return True
        if self.cancelled is not None and self.cancelled():
            self.stopped = "cancelled"
        b = self.budget
        if b is not None and self.stopped is None:
            if b.seconds is not None and time.monotonic() - self.start > b.seconds:
                self.stopped = "budget"
            elif b.megabytes is not None and _peak_megabytes() - self.rss0 > b.megabytes:
                self.stopped = "budget"
        return self.stopped is not None

    def check(self) -> None:
        """Raise :class:`_Stop` when the run must stop."""
        if self():
            raise _Stop(self.stopped or "budget")

    def tick(self) -> None:
        """:meth:`check` every :data:`_POLL` calls (cheap enough for inner loops)."""
        self.ticks += 1
        if self.ticks % _POLL == 0:
            self.check()

    @property
    def seconds(self) -> float:
        return time.monotonic() - self.start


def _peak_megabytes() -> float:
    try:
        import resource
    except ImportError:  # pragma: no cover - not on POSIX
        raise WorkspaceError("a memory budget needs the resource module (POSIX); give seconds only") from None
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


# ------------------------------------------------------------------------------------ Alg. 1
@dataclass
class _Pair:
    """The resumable class search of one anchor pair, in increasing length."""

    search: ClassSearch
    lengths: list[float] = field(default_factory=list)
    codes: list[tuple[int, ...]] = field(default_factory=list)
    trails: list[Trail] = field(default_factory=list)
    _paths: dict[int, HomotopyPath] = field(default_factory=dict)

    def pull(self, cap: float, guard: _Guard) -> None:
        """Take every class no longer than ``cap`` (the longer ones stay in the search)."""
        for _ in self.pulling(cap, guard):
            pass

    def pulling(self, cap: float, guard: _Guard) -> Iterator[None]:
        """:meth:`pull` in slices of the search, yielding between them (a caller may report)."""
        yield from self.search.sliced(cap)
        if self.search.stopped:
            raise _Stop(guard.stopped or "cancelled")
        for cost, codes, trail in self.search.taken:
            self.lengths.append(cost)
            self.codes.append(codes)
            self.trails.append(trail)

    def path(self, g: VisibilityGraph, ids: tuple[str, ...], k: int) -> HomotopyPath:
        """Class ``k`` as a :class:`HomotopyPath` (built when a boundary first uses it)."""
        got = self._paths.get(k)
        if got is None:
            vs = unwind(self.trails[k])
            got = HomotopyPath(Word.from_codes(self.codes[k], ids), self.lengths[k],
                               tuple(g.points[v] for v in vs), tuple(vs))
            self._paths[k] = got
        return got


def _kept(pairs: list[_Pair], limit: float) -> list[int] | None:
    """How many classes of each pair Alg. 1 keeps at ``limit`` (lines 4-7), or None for none at all."""
    if any(not p.lengths for p in pairs):
        return None
    firsts = [p.lengths[0] for p in pairs]
    total = sum(firsts)
    out = []
    for i, p in enumerate(pairs):
        lengths = p.lengths
        # the reference test, p.length + total - first <= limit + tol, on a sorted list
        k = len(lengths)
        while k and lengths[k - 1] + total - firsts[i] > limit + _TOL:
            k -= 1
        out.append(k)
    return out


# ------------------------------------------------------------------------------------ runs
def _steps(first: float, limit: float, levels: int) -> list[float]:
    """The deepening limits: ``levels`` lengths from just above the shortest loop up to ``limit``."""
    slack = limit - first
    return [first + slack * 2.0 ** (k - levels + 1) for k in range(levels - 1)] + [limit]


def _pair_searches(g: VisibilityGraph, ids: list[int], limit: float, guard: _Guard) -> tuple[list[_Pair], list[float]]:
    """Each pair's resumable class search, capped by Alg. 1's early stop, and its shortest path."""
    n = len(ids)
    rests = []
    for i in range(n):
        guard.check()
        rests.append(remaining_lengths(g, ids[(i + 1) % n]))
    firsts = [shortest_length(g, ids[i], rests[i]) for i in range(n)]
    others = [sum(firsts) - f for f in firsts]
    pairs = [_Pair(ClassSearch(g, ids[i], ids[(i + 1) % n], limit + _TOL - others[i], rest=rests[i],
                               cancelled=guard)) for i in range(n)]
    return pairs, firsts


def stream_workspaces(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    limit: float,
    *,
    graph: VisibilityGraph | None = None,
    budget: Budget | None = None,
    cancelled: Callable[[], bool] | None = None,
    levels: int = 4,
    interval: float = 0.1,
) -> Iterator[Progress]:
    """Stream the valid workspaces of total length at most ``limit`` (Alg. 1 + 2), anytime.

    Yields a :class:`Progress` at least every ``interval`` seconds while the run works and
    whenever workspaces were found (in ``new``), then a last one that is ``complete`` or says
    why it ``stopped``.  Results equal :func:`cablebot.core.workspace.valid_boundaries`'s.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    limit : float
        The length limit L.
    graph : VisibilityGraph, optional
        A graph of ``env`` with ``anchors`` to reuse.
    budget : Budget, optional
        Time and memory limits.
    cancelled : callable, optional
        Polled; returning true stops the run.
    levels : int
        Deepening steps of the limit.
    interval : float
        Seconds between progress reports.

    Yields
    ------
    Progress
        What is known so far and the workspaces new since the last report.

    Raises
    ------
    InvalidLevelError
        A limit that is not positive, or unusable anchors.
    WorkspaceError
        ``levels`` below 1.
    MemoryError
        Memory ran out without a budget to stop the run.

    Examples
    --------
    Two deepening steps; a long ``interval`` leaves one report per step and the last one:

    >>> from cablebot.core import load_level
    >>> lv = load_level("three-winches")
    >>> for p in stream_workspaces(lv.environment, lv.anchors, 1000, levels=2, interval=60):
    ...     print(round(p.length, 1), [b.area for b in p.new], p.complete)
    789.9 [15000.0] False
    1000 [9900.0, 10500.0] False
    1000 [] True
    """
    pts = check_anchors(anchors)
    if not limit > 0:
        raise InvalidLevelError("limit", f"the length limit must be positive, got {limit!r}")
    if levels < 1:
        raise WorkspaceError(f"levels must be at least 1, got {levels}")
    guard = _Guard(budget, cancelled)
    g = rig_graph(env, pts, graph)
    state = _Run(guard, limit, len(pts), interval)
    try:
        pairs, firsts = _pair_searches(g, anchor_ids(g, pts), limit, guard)
    except _Stop as stop:
        yield state.report(stopped=stop.why)
        return
    shortest = sum(firsts)
    if not shortest <= limit + _TOL * max(1.0, limit) + 1e-6:
        yield state.report(complete=True, length=limit)
        return
    try:
        for step in _steps(shortest, limit, levels):
            yield from state.deepen(g, pairs, firsts, step)
    except _Stop as stop:
        yield state.report(stopped=stop.why, pairs=pairs)
        return
    except JoinTooLarge:
        if budget is None:
            raise  # no budget was asked for: the caller learns why there is no answer
        yield state.report(stopped="budget", pairs=pairs)
        return
    yield state.report(complete=True, length=limit, pairs=pairs)


@dataclass
class _Run:
    """Book-keeping of one :func:`stream_workspaces` run."""

    guard: _Guard
    limit: float
    n: int
    interval: float
    seen: set[tuple[int, ...]] = field(default_factory=set)
    found: int = 0
    length: float = 0.0
    done: int = 0
    last: float = field(default_factory=time.monotonic)

    def report(self, *, pairs: list[_Pair] | None = None, new: tuple[Boundary, ...] = (),
               complete: bool = False, stopped: str | None = None, length: float | None = None) -> Progress:
        self.last = time.monotonic()
        classes = tuple(len(p.lengths) for p in pairs) if pairs else (0,) * self.n
        return Progress(classes, self.n if complete else self.done, self.found,
                        self.length if length is None else length, self.limit, self.guard.seconds,
                        new, complete, stopped)

    def deepen(self, g: VisibilityGraph, pairs: list[_Pair], firsts: list[float], step: float) -> Iterator[Progress]:
        """Pull every pair's classes up to ``step``, then join them; yields reports on the way."""
        shortest = sum(firsts)
        self.done = 0
        for i, p in enumerate(pairs):
            p.pull(step + _TOL - (shortest - firsts[i]), self.guard)
            self.done += 1
            if time.monotonic() - self.last > self.interval:
                yield self.report(pairs=pairs)
        counts = _kept(pairs, step)
        if counts is None or not all(counts):
            self.length = step
            return
        batch: list[Boundary] = []
        lengths = [p.lengths[:c] for p, c in zip(pairs, counts, strict=True)]
        ids = g.env.ids
        codes = [p.codes[:c] for p, c in zip(pairs, counts, strict=True)]
        for choice in matches(lengths, codes, step + _TOL, letters=len(g.env.obstacles), tick=self.guard.check):
            self.guard.tick()
            if choice in self.seen:
                continue
            self.seen.add(choice)
            b = make_boundary([pairs[i].path(g, ids, k) for i, k in enumerate(choice)])
            if loop_crosses(b.ring):
                continue
            batch.append(b)
            self.found += 1
            if time.monotonic() - self.last > self.interval:
                yield self.report(pairs=pairs, new=tuple(batch))
                batch = []
        self.length = step
        yield self.report(pairs=pairs, new=tuple(batch))


def enumerate_workspaces(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    limit: float,
    *,
    graph: VisibilityGraph | None = None,
    budget: Budget | None = None,
    cancelled: Callable[[], bool] | None = None,
    levels: int | None = None,
    progress: Callable[[Progress], None] | None = None,
) -> Enumeration:
    """Run :func:`stream_workspaces` to its end and collect the workspaces, largest first.

    Without a budget or a cancel flag the limit is not deepened (``levels=1``): the answer is
    the same, one join is cheaper than several.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    limit : float
        The length limit L.
    graph : VisibilityGraph, optional
        A graph of ``env`` with ``anchors`` to reuse.
    budget : Budget, optional
        Time and memory limits; the result then says whether it is complete.
    cancelled : callable, optional
        Polled; returning true stops the run.
    levels : int, optional
        Deepening steps of the limit.
    progress : callable, optional
        Receives each :class:`Progress`.

    Returns
    -------
    Enumeration
        The workspaces found, largest first, and whether the list is complete.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> lv = load_level("paper-fig7")
    >>> run = enumerate_workspaces(lv.environment, lv.anchors, 1000)
    >>> run.complete, [b.area for b in run.workspaces]
    (True, [22662.5, 22587.5, 18962.5, 17325.0, 16200.0])
    >>> [str(w) for w in run.workspaces[-1].words]  # the one the level's cables make
    ['a', 'a^-1 b^-1 g^-1', 'g b g^-1', 'g']
    """
    if levels is None:
        levels = 1 if budget is None and cancelled is None else 4
    out: list[Boundary] = []
    last: Progress | None = None
    for last in stream_workspaces(env, anchors, limit, graph=graph, budget=budget, cancelled=cancelled,
                                  levels=levels):
        out.extend(last.new)
        if progress is not None:
            progress(replace(last, new=()))
    assert last is not None  # the stream always ends with a report
    out.sort(key=Boundary.sort_key)
    return Enumeration(out, last.complete, replace(last, new=()))
