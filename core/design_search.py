"""The design search: a coarse grid of winch placements, then local refinement (§VII's future work).

:func:`design_search` evaluates every placement of a :class:`~cablebot.core.design.DesignProblem`
on a coarse grid of perimeter positions, then refines the best ones locally (each free anchor
moved one grid step either way, the step halved down to the finest), and returns the best ``top``
designs, their workspaces and the whole landscape.  Candidates are independent, so they go
through any :class:`concurrent.futures.Executor` (a process pool, a Dask client's executor) and
the answer does not depend on which.

With no obstacle a workspace is the convex polygon of its anchors, so three anchors enclose at
most half the room, and every triangle on a whole wall reaches that.  (Among obstacles a side may
wrap round one and fold back, so the anchors' hull bounds nothing: three anchors on one wall of
three-winches enclose 3,900 with the words a, (empty), a^-1.)

>>> from cablebot.core.environment import Environment
>>> p = DesignProblem(Environment(200, 100), 3, 1000.0)
>>> r = design_search(p, step=100, top=2)
>>> [(e.anchors, e.value) for e in r.best]
[(((0.0, 0.0), (200.0, 100.0), (200.0, 0.0)), 10000.0), (((0.0, 0.0), (100.0, 100.0), (200.0, 0.0)), 10000.0)]
>>> r.stages, sum(e.value == 10000 for e in r.landscape)  # 3 apexes on each long wall tie
(('grid step 100: 20 placements',), 6)
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Iterable
from concurrent.futures import Executor
from dataclasses import dataclass, field

from .design import DesignError, DesignProblem, Evaluation, Progress, evaluate_all, position_key

__all__ = ["DesignResult", "design_search"]


@dataclass(frozen=True)
class DesignResult:
    """The outcome of :func:`design_search`.

    ``best`` holds the ``top`` best designs, best first; ``landscape`` every candidate evaluated
    (the grid first, then the refinement steps) -- the objective's landscape; ``stages`` says
    what each stage did; ``complete`` is False when the budget cut the search short, or when
    a placement's own search ran out of ``DesignProblem.placement_budget`` (that placement is
    unscored, ``Evaluation.stopped``).

    Parameters
    ----------
    problem : DesignProblem
        The problem searched.
    best : tuple of Evaluation
        The ``top`` best designs, best first.
    landscape : tuple of Evaluation
        Every candidate evaluated, in order: the grid, then the refinement steps.
    stages : tuple of str
        What each stage did (``"grid step 2.5: 14 placements"``).
    complete : bool
        False when the budget cut the search short or a placement's search ran out of its own.
    seconds : float
        Wall-clock seconds the search took.

    Examples
    --------
    >>> from cablebot.core import DesignProblem, Environment, design_search
    >>> p = DesignProblem(Environment(10.0, 10.0), 3, 100.0, fixed=((0.0, 0.0), (10.0, 0.0)))
    >>> r = design_search(p, step=2.5, top=2)
    >>> r.complete, r.stages, len(r.landscape)
    (True, ('grid step 2.5: 14 placements',), 14)
    >>> [(e.anchors[1], e.value) for e in r.best]  # the third winch on the top wall: half the room
    [((10.0, 10.0), 50.0), ((7.5, 10.0), 50.0)]
    """

    problem: DesignProblem
    best: tuple[Evaluation, ...]
    landscape: tuple[Evaluation, ...]
    stages: tuple[str, ...]
    complete: bool
    seconds: float


@dataclass
class _Sweep:
    """The state of one search: every evaluation so far, the deadline, where work goes."""

    problem: DesignProblem
    executor: Executor | None
    deadline: float | None
    progress: Progress | None
    in_flight: int = 8
    chunk: int = 1
    seen: dict[tuple[float, ...], Evaluation] = field(default_factory=dict)
    order: list[Evaluation] = field(default_factory=list)
    complete: bool = True

    def run(self, candidates: Iterable[tuple[float, ...]]) -> int:
        fresh = [c for c in dict.fromkeys(candidates) if c not in self.seen]
        evs, ok = evaluate_all(self.problem, fresh, executor=self.executor, deadline=self.deadline,
                               progress=self.progress, in_flight=self.in_flight, chunk=self.chunk)
        for e in evs:
            self.seen[e.free] = e
            self.order.append(e)
        self.complete = self.complete and ok
        return len(evs)

    def ranked(self) -> list[Evaluation]:
        return sorted(self.seen.values(), key=lambda e: e.rank_key(self.problem.sense))


def _grid_spacing(problem: DesignProblem, step: float, max_grid: int) -> float:
    """The finest ``step * 2^k`` whose grid has at most ``max_grid`` placements (and enough points)."""
    w, h = problem.env.width, problem.env.height
    spacing = step
    while 2 * spacing <= max(w, h) and math.comb(len(problem.positions(spacing)), problem.n_free) > max_grid:
        if len(problem.positions(2 * spacing)) < problem.n_free:
            break
        spacing *= 2
    return spacing


def _neighbours(
    problem: DesignProblem, free: tuple[float, ...], h: float, allowed: set[float]
) -> list[tuple[float, ...]]:
    """Each free anchor moved ``h`` along the boundary either way, where the grid allows."""
    per = 2 * (problem.env.width + problem.env.height)
    out = []
    for j, t in enumerate(free):
        for d in (-h, h):
            u = position_key((t + d) % per)
            rest = free[:j] + free[j + 1:]
            if u in allowed and u not in rest:
                out.append(tuple(sorted((*rest, u))))
    return out


def _refine(sweep: _Sweep, h: float, seeds: int) -> int:
    """Pattern search at grid step ``h`` from the best ``seeds`` designs so far; moves made."""
    allowed = {position_key(t) for t in sweep.problem.positions(h)}
    sense = sweep.problem.sense
    current = [e.free for e in sweep.ranked()[:seeds] if e.value is not None]
    moves = 0
    while current and sweep.complete:
        sweep.run(n for c in current for n in _neighbours(sweep.problem, c, h, allowed))
        moved = []
        for c in current:
            options = [sweep.seen[n] for n in _neighbours(sweep.problem, c, h, allowed) if n in sweep.seen]
            best = min([sweep.seen[c], *options], key=lambda e: e.rank_key(sense))
            if best.free != c and best.value != sweep.seen[c].value:
                moved.append(best.free)
        moves += len(moved)
        current = list(dict.fromkeys(moved))
    return moves


def design_search(
    problem: DesignProblem,
    *,
    step: float,
    coarse: float | None = None,
    top: int = 3,
    executor: Executor | None = None,
    budget: float | None = None,
    progress: Progress | None = None,
    max_grid: int = 400,
    in_flight: int = 8,
    chunk: int = 1,
) -> DesignResult:
    """The best ``top`` placements of the free anchors, coarse to fine (the paper's §VII future work).

    Every placement on a grid of ``coarse`` spacing (by default the finest ``step * 2^k`` with
    at most ``max_grid`` placements) is evaluated; then the best ``top`` are refined by
    pattern search, halving the grid step down to ``step``.  Each evaluation is exact
    (:func:`evaluate`); local refinement finds a local optimum of the fine grid, the global one
    whenever the coarse grid reaches its basin.  ``budget`` (seconds) stops the search: the
    result is the best found so far with ``complete=False``.  ``in_flight`` and ``chunk`` tune
    the executor's load (see :func:`evaluate_all`); they never change the answer.

    Parameters
    ----------
    problem : DesignProblem
        The room, the fixed and free anchors, the objective.
    step : float
        The finest grid step (perimeter units).
    coarse : float, optional
        The first grid's step.
    top : int
        How many designs to refine and return.
    executor : concurrent.futures.Executor, optional
        Where candidates run (default: here).
    budget : float, optional
        Seconds before the search stops with the best so far.
    progress : callable, optional
        Called after each scored placement with that :class:`Evaluation`, the number scored and the
        number submitted so far.
    max_grid : int
        Placements the coarse grid may hold.
    in_flight, chunk : int
        Executor load (never the answer).

    Returns
    -------
    DesignResult
        The best designs, the landscape, and whether the search completed.

    Raises
    ------
    DesignError
        A step that is not positive, ``top`` below 1, or too few grid points for the free anchors.

    Examples
    --------
    >>> from cablebot.core import DesignProblem, Environment, design_search
    >>> p = DesignProblem(Environment(10.0, 10.0), 3, 100.0, fixed=((0.0, 0.0), (10.0, 0.0)))
    >>> r = design_search(p, step=1.25, coarse=5.0, top=1)
    >>> r.stages
    ('grid step 5: 6 placements', 'refine step 2.5: 2 placements, 0 moves', 'refine step 1.25: 2 placements, 0 moves')
    >>> r.best[0].anchors, r.best[0].value
    (((0.0, 0.0), (10.0, 10.0), (10.0, 0.0)), 50.0)
    """
    if not step > 0:
        raise DesignError(f"the grid step must be positive, got {step!r}")
    if top < 1:
        raise DesignError(f"top must be at least 1, got {top}")
    t0 = time.monotonic()
    sweep = _Sweep(problem, executor, None if budget is None else t0 + budget, progress, in_flight, chunk)
    spacing = coarse if coarse is not None else _grid_spacing(problem, step, max_grid)
    grid = problem.positions(spacing)
    if len(grid) < problem.n_free:
        raise DesignError(f"{problem.n_free} free anchors but only {len(grid)} grid points on "
                          f"{', '.join(problem.walls)} at step {spacing:g}")
    count = sweep.run(tuple(position_key(t) for t in c) for c in itertools.combinations(grid, problem.n_free))
    stages = [f"grid step {spacing:g}: {count} placements"]
    h = spacing
    while sweep.complete and h > step * (1 + 1e-9):
        h = max(h / 2, step)
        before = len(sweep.order)
        moves = _refine(sweep, h, top)
        stages.append(f"refine step {h:g}: {len(sweep.order) - before} placements, {moves} moves")
    best = tuple(sweep.ranked()[:top])
    complete = sweep.complete and not any(e.stopped for e in sweep.order)
    return DesignResult(problem, best, tuple(sweep.order), tuple(stages), complete, time.monotonic() - t0)
