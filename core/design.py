"""Designing the rig: where to put the winches (control points) along the walls.

The paper fixes the control points and names "optimization of location of control points" as
future research (§VII).  This module searches for it, evaluating every candidate placement
exactly with the planner:

* ``"area"``: the largest valid workspace with boundary length at most ``L`` (§III-F..H);
* ``"cover-tasks"``: the largest one enclosing every task point (§IV-B);
* ``"expected-area"``: the best expected area under the level's scenarios (§IV-C-3);
* ``"feasible-area"``: the largest wrench-feasible area (issue 25: the part of a workspace where
  the cables hold the load within the winch limits, :func:`cablebot.core.feasible.wrench_feasible_map`);
* ``"cable-length"``: the shortest cables (sum of the §IV-C-4 maximum cable lengths) the
  largest workspace needs, among placements whose largest workspace has at least ``min_area``.

A placement lists its anchors in order along the boundary (docs/design.md §6), in the level's own
direction; some anchors may be held fixed.  Candidates sit on a grid of perimeter positions on
the chosen walls; this module states the problem and scores one placement exactly
(:func:`evaluate`), :mod:`cablebot.core.design_search` searches the placements.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass, replace

from .best_report import SearchBudget
from .boundary import Boundary
from .environment import Environment
from .errors import CablebotError, InvalidLevelError
from .geometry import Point, as_point
from .level import Level, Scenario
from .perimeter import perimeter_parameter
from .perimeter import perimeter_point as wall_point
from .reconfigure import expectations, max_cable_lengths
from .workspace import covering, valid_boundaries
from .wrench import Limits

__all__ = [
    "WALLS", "OBJECTIVES", "DesignError", "DesignProblem", "Evaluation",
    "evaluate", "evaluate_many", "evaluate_all", "winch_positions", "wall_point", "wall_parameter",
    "is_clockwise",
]

WALLS = ("bottom", "right", "top", "left")
"""The rectangle's walls in the order of the perimeter parameter (anticlockwise from (0, 0))."""

OBJECTIVES = {"area": 1, "expected-area": 1, "cover-tasks": 1, "cable-length": -1, "feasible-area": 1}
"""Each objective and its sense: +1 is maximised, -1 minimised."""

Progress = Callable[["Evaluation", int, int], None]
"""Called after each evaluation with it, the number done so far and the number submitted."""


class DesignError(CablebotError):
    """A design request that cannot be served (bad walls, anchors, objective or step)."""


class PlacementStopped(CablebotError):
    """One placement's search ran out of its budget before it was proven."""


def wall_parameter(p: Sequence[float], width: float, height: float) -> float:
    """Arc length from ``(0, 0)`` anticlockwise to the boundary point ``p``.

    Parameters
    ----------
    p : (float, float)
        A wall point.
    width, height : float
        The room's size.

    Returns
    -------
    float
        The perimeter parameter.

    Raises
    ------
    DesignError
        ``p`` is not on the walls.

    Examples
    --------
    >>> wall_parameter((200, 50), 200, 100), wall_parameter((0, 0), 200, 100)
    (250.0, 0.0)
    """
    x, y = float(p[0]), float(p[1])
    t = perimeter_parameter((x, y), width, height)
    if t is None:
        raise DesignError(f"({x:g}, {y:g}) is not on the boundary of the {width:g} x {height:g} room")
    return float(t)


def is_clockwise(anchors: Sequence[Sequence[float]], width: float, height: float) -> bool:
    """Are the anchors listed clockwise along the boundary (the paper's numbering, docs/design.md §6)?

    With fewer than three anchors the direction is not defined and the paper's (clockwise) is used.
    """
    ts = [wall_parameter(a, width, height) for a in anchors]
    n = len(ts)
    if n < 3:
        return True
    descents = sum(ts[(i + 1) % n] < ts[i] for i in range(n))
    return descents != 1


def _wall_range(wall: str, w: float, h: float) -> tuple[float, float]:
    starts = {"bottom": 0.0, "right": w, "top": w + h, "left": 2 * w + h}
    lengths = {"bottom": w, "right": h, "top": w, "left": h}
    return starts[wall], starts[wall] + lengths[wall]


@dataclass(frozen=True)
class DesignProblem:
    """What is designed: ``n_anchors`` winches on ``walls`` of ``env``, some ``fixed`` (§VII).

    ``fixed`` are boundary points that every design keeps; the other ``n_anchors - len(fixed)``
    are free.  ``clockwise`` is the listing direction of the designs' anchors.  ``tasks``
    serve ``"cover-tasks"``, ``scenarios`` ``"expected-area"``; ``min_area`` bounds
    ``"cable-length"`` designs from below (a workspace of no area needs no cable).

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    n_anchors : int
        Winches in each design, the fixed ones included (at least 2).
    limit : float
        The length limit L on a workspace's boundary (positive).
    objective : str
        ``"area"``, ``"expected-area"``, ``"cover-tasks"``, ``"cable-length"`` or ``"feasible-area"``.
    fixed : tuple of (float, float)
        Wall points every design keeps as anchors.
    walls : tuple of str
        The walls the free anchors may sit on, of ``"bottom"``, ``"right"``, ``"top"``, ``"left"``.
    tasks : tuple of (float, float)
        Task points for ``"cover-tasks"`` (§IV-B).
    scenarios : tuple of Scenario
        Potential obstacle motions for ``"expected-area"`` (§IV-C).
    clockwise : bool
        List each design's anchors clockwise along the walls (the paper's way); False: anticlockwise.
    min_area : float
        ``"cable-length"``: the least area the largest workspace must have.
    wrench : Limits or None
        ``"feasible-area"``: winch tension limits and the load (None: ``Limits()``).
    mu : float or mapping of str to float
        ``"feasible-area"``: capstan friction on wrapped corners, one coefficient or one per obstacle id.
    mode : str
        ``"feasible-area"``: ``"move"`` or ``"hold"`` tension bounds (:mod:`cablebot.core.wrench`).
    map_step : float
        ``"feasible-area"``: the map's coarse cell size (level units).
    placement_budget : SearchBudget or None
        Seconds and resident memory one placement's search may take (None: no limit).

    Raises
    ------
    DesignError
        An unknown objective or wall, a limit that is not positive, fewer than two anchors, too many
        or repeated fixed anchors, a fixed anchor off the walls, ``"cover-tasks"`` without tasks or
        ``"expected-area"`` without scenarios.

    Examples
    --------
    >>> from cablebot.core import DesignProblem, Environment
    >>> p = DesignProblem(Environment(10.0, 10.0), 4, 100.0, fixed=((0.0, 0.0),))
    >>> p.n_free, p.positions(5.0)  # perimeter parameters, anticlockwise from (0, 0)
    (3, [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0])
    >>> p.anchors([10.0, 20.0, 30.0])  # listed clockwise, the paper's way
    ((0.0, 0.0), (0.0, 10.0), (10.0, 10.0), (10.0, 0.0))
    >>> DesignProblem(Environment(10.0, 10.0), 4, 100.0, objective="speed")
    Traceback (most recent call last):
    ...
    cablebot.core.design.DesignError: unknown objective 'speed': use one of area, expected-area, ...
    """

    env: Environment
    n_anchors: int
    limit: float
    objective: str = "area"
    fixed: tuple[Point, ...] = ()
    walls: tuple[str, ...] = WALLS
    tasks: tuple[Point, ...] = ()
    scenarios: tuple[Scenario, ...] = ()
    clockwise: bool = True
    min_area: float = 0.0
    wrench: Limits | None = None
    """``"feasible-area"``: the ``core.wrench.Limits`` (winch limits and load) the cables must hold."""
    mu: float | Mapping[str, float] = 0.0
    """``"feasible-area"``: capstan friction on the wrapped corners (``core.wraps``), one or per obstacle."""
    mode: str = "move"
    """``"feasible-area"``: ``"move"`` (winches haul and pay out) or ``"hold"`` (``core.wrench``)."""
    map_step: float = 4.0
    """``"feasible-area"``: the map's cell size (``core.feasible``; refined twice along the edge)."""
    placement_budget: SearchBudget | None = None
    """Wall-clock seconds and resident-memory megabytes one placement's search may take (None: no
    limit).  A placement it stops is not scored (``Evaluation.stopped``): its best so far is unproven."""

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise DesignError(f"unknown objective {self.objective!r}: use one of {', '.join(OBJECTIVES)}")
        if not self.limit > 0:
            raise DesignError(f"the length limit must be positive, got {self.limit!r}")
        bad = [w for w in self.walls if w not in WALLS]
        if bad or not self.walls:
            raise DesignError(f"unknown wall(s) {', '.join(bad) or '(none given)'}: use {', '.join(WALLS)}")
        if self.n_anchors < 2:
            raise DesignError(f"a workspace needs at least two anchors, asked for {self.n_anchors}")
        if len(self.fixed) > self.n_anchors:
            raise DesignError(f"{len(self.fixed)} fixed anchors but only {self.n_anchors} in all")
        if len(set(self.fixed)) != len(self.fixed):
            raise DesignError("a fixed anchor is given twice")
        for p in self.fixed:
            wall_parameter(p, self.env.width, self.env.height)  # raises when off the boundary
        if self.objective == "cover-tasks" and not self.tasks:
            raise DesignError("objective cover-tasks needs task points")
        if self.objective == "expected-area" and not self.scenarios:
            raise DesignError("objective expected-area needs scenarios (potential obstacle motions, §IV-C)")

    @staticmethod
    def from_level(level: Level, **kwargs: object) -> DesignProblem:
        """A problem on a level's room with its tasks, scenarios, limit and anchor direction.

        ``kwargs`` override the fields; ``n_anchors`` defaults to the level's anchor count.
        """
        env = level.environment
        fields: dict[str, object] = {
            "env": env, "n_anchors": len(level.anchors), "tasks": level.tasks, "scenarios": level.scenarios,
            "clockwise": is_clockwise(level.anchors, env.width, env.height),
        }
        if level.limit is not None:
            fields["limit"] = float(level.limit)
        fields.update(kwargs)
        if "limit" not in fields:
            raise InvalidLevelError("limit", f"level {level.name!r} sets no length limit: give one")
        return DesignProblem(**fields)  # type: ignore[arg-type]

    @property
    def n_free(self) -> int:
        return self.n_anchors - len(self.fixed)

    @property
    def sense(self) -> int:
        return OBJECTIVES[self.objective]

    def positions(self, spacing: float) -> list[float]:
        """Perimeter parameters of the grid points on the chosen walls, ``spacing`` apart on each
        wall from its start, its end corner included; fixed anchors and points touching an
        obstacle (a winch cannot sit in one) are left out."""
        if not spacing > 0:
            raise DesignError(f"the grid step must be positive, got {spacing!r}")
        w, h = self.env.width, self.env.height
        taken = {wall_parameter(p, w, h) for p in self.fixed}
        out: set[float] = set()
        for wall in self.walls:
            lo, hi = _wall_range(wall, w, h)
            k = math.floor((hi - lo) / spacing + 1e-9)
            out.update(t for t in (*(lo + j * spacing for j in range(k + 1)), hi) if self._free(t))
        per = 2 * (w + h)
        return sorted({position_key(t % per) for t in out} - {position_key(t) for t in taken}, key=float)

    def _free(self, t: float) -> bool:
        import shapely

        p = shapely.Point(*wall_point(t, self.env.width, self.env.height))
        return not any(o.polygon.intersects(p) for o in self.env.obstacles)

    def anchors(self, free: Sequence[float]) -> tuple[Point, ...]:
        """The design's anchors: fixed and free merged in order along the boundary, starting
        from the one nearest ``(0, 0)`` anticlockwise, listed in the problem's direction."""
        w, h = self.env.width, self.env.height
        ts = sorted({*(wall_parameter(p, w, h) for p in self.fixed), *(float(t) for t in free)})
        if len(ts) != self.n_anchors:
            raise DesignError(f"a design needs {self.n_anchors} distinct anchors, got {len(ts)}")
        if self.clockwise:
            ts = ts[:1] + ts[:0:-1]
        return tuple(wall_point(t, w, h) for t in ts)


@dataclass(frozen=True)
class Evaluation:
    """One candidate: its free perimeter positions, anchors, objective value and workspace.

    ``value`` is ``None`` when the candidate is infeasible (``note`` says why); ``boundary`` is
    the workspace attaining the value (``None`` when there is none).

    Parameters
    ----------
    free : tuple of float
        Perimeter parameters of the free anchors (anticlockwise from ``(0, 0)``).
    anchors : tuple of (float, float)
        All the design's anchors, fixed and free, in the problem's direction.
    value : float or None
        The objective's value; None when the candidate is infeasible or unscored.
    boundary : Boundary or None
        The workspace behind ``value`` (None when there is none).
    note : str
        Why the candidate is infeasible or has no workspace (``""`` otherwise).
    stopped : bool
        The placement's search ran out of ``DesignProblem.placement_budget``.

    Examples
    --------
    >>> from cablebot.core import DesignProblem, Environment, evaluate
    >>> e = evaluate(DesignProblem(Environment(10.0, 10.0), 4, 100.0), [0.0, 10.0, 20.0, 30.0])
    >>> e.value, e.boundary.area, e.stopped
    (100.0, 100.0, False)
    >>> short = evaluate(DesignProblem(Environment(10.0, 10.0), 3, 10.0), [0.0, 10.0, 20.0])
    >>> short.value, short.boundary, short.note  # no loop of length 10 joins three corners
    (0.0, None, 'no valid workspace within the limit')
    """

    free: tuple[float, ...]
    anchors: tuple[Point, ...]
    value: float | None
    boundary: Boundary | None = None
    note: str = ""
    stopped: bool = False
    """The placement's search ran out of ``DesignProblem.placement_budget`` (``note`` says which)."""

    def rank_key(self, sense: int) -> tuple[bool, float, tuple[float, ...]]:
        """Best first: feasible, then by the objective, then by position (a total order)."""
        return (self.value is None, -sense * (self.value or 0.0), self.free)


def _largest(problem: DesignProblem, anchors: Sequence[Point]) -> list[Boundary]:
    """Every valid workspace for the expected area; otherwise only the best (:mod:`.best`, proven)."""
    if problem.objective == "expected-area":
        return _every_workspace(problem, anchors)
    from .best import best_workspaces_in

    cover = problem.objective == "cover-tasks" and bool(problem.tasks)
    run = best_workspaces_in(problem.env, anchors, problem.limit, 1, objective="cover-tasks" if cover else "area",
                             tasks=problem.tasks if cover else (), budget=problem.placement_budget)
    if not run.complete:
        raise PlacementStopped(f"stopped at {run.report.stopped}: not proven")
    return [r.boundary for r in run.best]


def _every_workspace(problem: DesignProblem, anchors: Sequence[Point]) -> list[Boundary]:
    """Every valid workspace of a placement, on the placement's budget."""
    b = problem.placement_budget
    if b is None:
        return valid_boundaries(problem.env, anchors, problem.limit)
    from .enumeration import enumerate_workspaces

    run = enumerate_workspaces(problem.env, anchors, problem.limit, budget=b.as_growth())
    if not run.complete:
        raise PlacementStopped(f"stopped at the budget: {run.progress}")
    return sorted(run.workspaces, key=Boundary.sort_key)


def _objective(problem: DesignProblem, anchors: tuple[Point, ...]) -> tuple[float | None, Boundary | None, str]:
    ws = _largest(problem, anchors)
    kind = problem.objective
    if kind == "cover-tasks":
        ws = covering(ws, problem.tasks)
    if kind == "expected-area" and ws:
        best = expectations(problem.env, anchors, ws, problem.scenarios, cables=False)[0]
        return best.expected_area, best.current.boundary, ""
    if not ws:
        what = "covers every task" if kind == "cover-tasks" else "within the limit"
        return (None if kind == "cable-length" else 0.0), None, f"no valid workspace {what}"
    if kind == "feasible-area":
        return _feasible_area(problem, anchors, ws[0])
    if kind == "cable-length":
        big = ws[0]
        if not big.area > 0 or big.area < problem.min_area:
            return None, big, f"largest workspace {big.area:g} is below the minimum area {problem.min_area:g}"
        return float(sum(max_cable_lengths(problem.env, anchors, big.words))), big, ""
    return ws[0].area, ws[0], ""


def _feasible_area(problem: DesignProblem, anchors: Sequence[Point], largest: Boundary
                   ) -> tuple[float, Boundary, str]:
    """The largest wrench-feasible area over the valid workspaces (issue 25).  A workspace's feasible
    part is no larger than itself, so the workspaces are mapped largest first (the best ``k`` of
    :mod:`.best`, ``k`` doubling) until one is no larger than the best feasible area found."""
    from .best import best_workspaces_in
    from .feasible import wrench_feasible_map
    from .motion import WorkspaceMotion

    limits = problem.wrench if problem.wrench is not None else Limits()
    best, where = -1.0, largest
    done: set[tuple[str, ...]] = set()
    k = 1
    while True:
        run = None if k == 1 else best_workspaces_in(problem.env, anchors, problem.limit, k, objective="area",
                                                     budget=problem.placement_budget)
        if run is not None and not run.complete:
            raise PlacementStopped(f"stopped at {run.report.stopped}: not proven")
        ws = [largest] if run is None else [r.boundary for r in run.best]
        for b in ws:
            key = tuple(str(w) for w in b.words)
            if key in done:
                continue
            if b.area <= best:
                return best, where, ""
            done.add(key)
            m = wrench_feasible_map(WorkspaceMotion.of(problem.env, b), limits, problem.mu, step=problem.map_step,
                                    mode=problem.mode)
            if m.feasible_area > best:
                best, where = m.feasible_area, b
        if len(ws) < k:
            return best, where, ""  # every valid workspace is mapped
        k *= 2


def evaluate(problem: DesignProblem, free: Sequence[float]) -> Evaluation:
    """Evaluate one candidate exactly (a top-level function, so executors can pickle it).

    An anchor the planner refuses (outside the free space, swept over by a scenario) makes the
    candidate infeasible with the planner's message; nothing else is caught.

    Parameters
    ----------
    problem : DesignProblem
        The design problem.
    free : sequence of float
        Perimeter parameters of the free anchors.

    Returns
    -------
    Evaluation
        The anchors, the objective's value (or why the candidate is infeasible).

    Examples
    --------
    >>> from cablebot.core.environment import Environment
    >>> e = evaluate(DesignProblem(Environment(10, 10), 4, 100.0), [0, 10, 20, 30])
    >>> e.anchors, e.value
    (((0.0, 0.0), (0.0, 10.0), (10.0, 10.0), (10.0, 0.0)), 100.0)
    """
    key = tuple(float(t) for t in free)
    anchors = problem.anchors(key)
    try:
        value, boundary, note = _objective(problem, anchors)
    except PlacementStopped as exc:
        return Evaluation(key, anchors, None, None, str(exc), stopped=True)
    except CablebotError as exc:
        return Evaluation(key, anchors, None, None, str(exc))
    return Evaluation(key, anchors, value, boundary, note)


def evaluate_many(problem: DesignProblem, candidates: Sequence[Sequence[float]]) -> list[Evaluation]:
    """:func:`evaluate` over a chunk of candidates: one task for an executor, less overhead.

    Parameters
    ----------
    problem : DesignProblem
        The design problem.
    candidates : sequence of sequence of float
        Free-anchor parameters, one candidate each.

    Returns
    -------
    list of Evaluation
        One per candidate, in order.

    Examples
    --------
    >>> from cablebot.core import DesignProblem, Environment, evaluate_many
    >>> p = DesignProblem(Environment(10.0, 10.0), 4, 100.0)
    >>> evs = evaluate_many(p, [[0.0, 10.0, 20.0, 30.0], [0.0, 5.0, 20.0, 30.0]])
    >>> [(e.anchors[-1], e.value) for e in evs]  # the last winch in the corner, then mid-wall
    [((10.0, 0.0), 100.0), ((5.0, 0.0), 75.0)]
    """
    return [evaluate(problem, c) for c in candidates]


def evaluate_all(
    problem: DesignProblem,
    candidates: Iterable[Sequence[float]],
    *,
    executor: Executor | None = None,
    deadline: float | None = None,
    progress: Progress | None = None,
    in_flight: int = 8,
    chunk: int = 1,
) -> tuple[list[Evaluation], bool]:
    """Evaluate candidates, in their order; ``(evaluations, complete)``.

    With an ``executor`` the candidates go in chunks of ``chunk`` (one task each) and at most
    ``in_flight`` tasks are submitted at once, so a ``deadline`` (a :func:`time.monotonic`
    instant) is respected to within one task: when it passes, queued work is cancelled and
    ``complete`` is False.  Results are returned in candidate order whatever order they finish
    in, so every executor gives the same answer.
    """
    todo = [tuple(float(t) for t in c) for c in candidates]
    if executor is None:
        return _evaluate_here(problem, todo, deadline, progress)
    tasks = [todo[i:i + chunk] for i in range(0, len(todo), max(1, chunk))]
    done: dict[int, list[Evaluation]] = {}
    pending: dict[Future[list[Evaluation]], int] = {}
    nxt, count = 0, 0
    try:
        while nxt < len(tasks) or pending:
            if deadline is not None and time.monotonic() >= deadline:
                break
            while nxt < len(tasks) and len(pending) < in_flight:
                pending[executor.submit(evaluate_many, problem, tasks[nxt])] = nxt
                nxt += 1
            timeout = None if deadline is None else max(0.0, deadline - time.monotonic())
            finished, _ = wait(list(pending), timeout=timeout, return_when=FIRST_COMPLETED)
            for f in finished:
                evs = done[pending.pop(f)] = f.result()
                for e in evs:
                    count += 1
                    if progress:
                        progress(e, count, len(todo))
    finally:  # the deadline, or an exception from a task or from ``progress`` (a cancel)
        for f in pending:
            f.cancel()
    out = [e for i in sorted(done) for e in done[i]]
    return out, len(out) == len(todo)


def _evaluate_here(
    problem: DesignProblem, todo: list[tuple[float, ...]], deadline: float | None, progress: Progress | None
) -> tuple[list[Evaluation], bool]:
    out: list[Evaluation] = []
    for c in todo:
        if deadline is not None and time.monotonic() >= deadline:
            return out, False
        out.append(evaluate(problem, c))
        if progress:
            progress(out[-1], len(out), len(todo))
    return out, True


def position_key(t: float) -> float:
    """A perimeter position rounded so that the same wall point found twice is one key."""
    return round(t, 9)


def winch_positions(
    problem: DesignProblem, anchors: Sequence[Sequence[float]], i: int, step: float
) -> tuple[DesignProblem, list[float]]:
    """Where anchor ``i`` can slide without passing its neighbours, and the problem to score it.

    The problem holds the other anchors fixed; the positions are perimeter parameters on its
    walls, ``step`` apart, strictly between the neighbours -- the heat strip of a dragged winch.

    Parameters
    ----------
    problem : DesignProblem
        The design problem.
    anchors : sequence of (float, float)
        All the anchors now.
    i : int
        The 0-based index of the dragged anchor.
    step : float
        Spacing of the positions (perimeter units).

    Returns
    -------
    tuple of (DesignProblem, list of float)
        The one-anchor problem and the positions to score.

    Raises
    ------
    DesignError
        There is no anchor ``i``.

    Examples
    --------
    >>> from cablebot.core import DesignProblem, Environment, evaluate_many, winch_positions
    >>> p = DesignProblem(Environment(10.0, 10.0), 4, 100.0)
    >>> sub, ts = winch_positions(p, [(0, 0), (0, 10), (10, 10), (10, 0)], 1, 2.5)  # drag the top-left winch
    >>> sub.fixed, ts  # along the top and left walls, between its neighbours
    (((0.0, 0.0), (10.0, 10.0), (10.0, 0.0)), [22.5, 25.0, 27.5, 30.0, 32.5, 35.0, 37.5])
    >>> [e.value for e in evaluate_many(sub, [[t] for t in ts])]  # the heat strip: best in the corner
    [62.5, 75.0, 87.5, 100.0, 87.5, 75.0, 62.5]
    """
    w, h = problem.env.width, problem.env.height
    pts = [as_point(a) for a in anchors]
    if not 0 <= i < len(pts):
        raise DesignError(f"there is no anchor {i + 1} (the design has {len(pts)})")
    others = tuple(pts[:i] + pts[i + 1:])
    sub = replace(problem, n_anchors=len(pts), fixed=others, clockwise=is_clockwise(pts, w, h))
    per = 2 * (w + h)
    here = wall_parameter(pts[i], w, h)
    a, b = wall_parameter(pts[i - 1], w, h), wall_parameter(pts[(i + 1) % len(pts)], w, h)
    if (here - a) % per > (b - a) % per:
        a, b = b, a  # the arc from a anticlockwise to b is the one holding anchor i
    span = (b - a) % per or per
    return sub, [t for t in sub.positions(step) if 0 < (t - a) % per < span]
