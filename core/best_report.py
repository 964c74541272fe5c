"""What a best-first run reports, and what bounds it (docs/design.md §4; §III-H, §IV-B, §IV-C).

The objectives (:class:`Judge`: which valid workspaces count and what each is worth), the ranked
entries and the reports :func:`cablebot.core.best.stream_best` yields (the best so far, an
admissible bound, the gap), and the budgets of a run: wall-clock seconds and a ceiling on the
process's resident memory (:class:`SearchBudget`, checked by :class:`SearchGuard`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .boundary import Boundary
from .bounds import free_area
from .enumeration import Budget
from .enumeration import _Guard as _EnumerationGuard
from .environment import Environment
from .errors import InvalidLevelError
from .geometry import Point
from .homotopy import homology_vector
from .level import Scenario
from .rig import WorkspaceError

__all__ = ["Objective", "OBJECTIVES", "SearchBudget", "SearchGuard", "Ranked", "BestReport", "BestResult",
           "Judge", "resident_megabytes"]

Objective = Literal["area", "cover-tasks", "expected-area"]
OBJECTIVES: tuple[str, ...] = ("area", "cover-tasks", "expected-area")


def resident_megabytes() -> float:
    """The process's resident set size now (``/proc/self/statm``; the peak where that is missing).

    Returns
    -------
    float
        Megabytes (2**20 bytes) resident, what the ``--memory`` budget compares against.

    Examples
    --------
    >>> from cablebot.core import SearchBudget, resident_megabytes
    >>> now = resident_megabytes()
    >>> 1.0 < now < 1e6  # this interpreter, numpy and shapely: tens of megabytes
    True
    >>> round(SearchBudget(megabytes=now + 500).as_growth().megabytes, -2)  # the room left under a ceiling
    500.0
    """
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
        return pages * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError, AttributeError):  # pragma: no cover - not Linux
        import resource

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return float(peak) / (2**20 if os.uname().sysname == "Darwin" else 1024)


@dataclass(frozen=True)
class SearchBudget(Budget):
    """Limits of one best-first run: wall-clock ``seconds``, and ``megabytes`` of resident memory
    for the whole process (a ceiling, where :class:`~cablebot.core.enumeration.Budget` counts the
    growth of the peak); ``None``: no limit.

    Parameters
    ----------
    seconds : float or None
        Wall-clock seconds the run may take (None: no limit).
    megabytes : float or None
        Ceiling on the whole process's resident memory, in megabytes of 2**20 bytes (None: no limit).

    Raises
    ------
    WorkspaceError
        A limit that is given but not positive.

    Examples
    --------
    >>> from cablebot.core import SearchBudget, best_workspaces_in, load_level
    >>> lv = load_level("paper-fig7")
    >>> run = best_workspaces_in(lv.environment, lv.anchors, 1000, budget=SearchBudget(seconds=1e-6))
    >>> run.complete, run.report.stopped
    (False, 'the time budget')
    >>> SearchBudget(seconds=0)
    Traceback (most recent call last):
    ...
    cablebot.core.rig.WorkspaceError: the budget's seconds must be positive, got 0
    """

    def as_growth(self) -> Budget:
        """The same limits for :func:`~cablebot.core.enumeration.enumerate_workspaces`, which counts
        memory as the growth of the peak: the ceiling less what the process holds now (at least 1 MB)."""
        grow = None if self.megabytes is None else max(1.0, self.megabytes - resident_megabytes())
        return Budget(self.seconds, grow)


@dataclass
class SearchGuard(_EnumerationGuard):
    """:mod:`.enumeration`'s guard on a :class:`SearchBudget`: the memory limit is the process's
    resident size (not the growth of its peak), and ``stopped`` names the limit that ran out."""

    limits: SearchBudget | None = None

    def __post_init__(self) -> None:
        pass  # no baseline: the ceiling is on the resident size itself

    def __call__(self) -> bool:
        if self.stopped is not None:
            return True
        b = self.limits
        if self.cancelled is not None and self.cancelled():
            self.stopped = "cancelled"
        elif b is not None and b.seconds is not None and time.monotonic() - self.start > b.seconds:
            self.stopped = "the time budget"
        elif b is not None and b.megabytes is not None and resident_megabytes() > b.megabytes:
            self.stopped = "the memory budget"
        return self.stopped is not None


@dataclass(frozen=True)
class Ranked:
    """One of the best workspaces: its boundary and its objective ``value`` (area or expected area).

    Parameters
    ----------
    boundary : Boundary
        The workspace.
    value : float
        Its objective value: the area (``"area"``, ``"cover-tasks"``) or the expected area (``"expected-area"``).
    expectation : Expectation or None
        The :class:`~cablebot.core.reconfigure.Expectation` behind ``value`` for ``"expected-area"``; None otherwise.

    Examples
    --------
    >>> from cablebot.core import best_workspaces_in, load_level
    >>> lv = load_level("paper-fig10")
    >>> top = best_workspaces_in(lv.environment, lv.anchors, 1000, objective="expected-area",
    ...                          scenarios=lv.scenarios).best[0]
    >>> top.value, top.boundary.area, [str(w) for w in top.boundary.words]
    (22807.5, 22587.5, ['(empty)', 'g^-1', '(empty)', 'g'])
    >>> top.expectation.expected_area == top.value
    True
    """

    boundary: Boundary
    value: float
    expectation: object | None = None
    """The :class:`~cablebot.core.reconfigure.Expectation` for ``"expected-area"``."""

    def sort_key(self) -> tuple[float, float, tuple[str, ...]]:
        return (-round(self.value, 6), *self.boundary.sort_key()[1:])


@dataclass(frozen=True)
class BestReport:
    """What a run knows: the best ``k`` so far, and a bound no other workspace can exceed.

    Parameters
    ----------
    best : tuple of Ranked
        The best ``k`` workspaces so far, best first.
    bound : float
        No valid workspace outside ``best`` has a larger objective value (admissible).
    complete : bool
        Proven: ``best`` is the head of the full list.
    stopped : str or None
        The limit that ended the run early (``"the time budget"``, ``"the memory budget"``, ``"cancelled"``,
        ``"the join's row limit"``); None otherwise.
    checked : int
        Choices (one class per anchor pair) whose geometry was checked (crossings, tasks).
    length : float
        Every valid workspace no longer than this has been considered.
    limit : float
        The run's length limit L.
    seconds : float
        Wall-clock seconds since the run started.
    classes : tuple of int
        Classes found so far per anchor pair (pair ``i`` runs from anchor ``i`` to ``i + 1``, from 0).
    new : tuple of Ranked
        Workspaces that entered the best ``k`` since the previous report.
    convex : float or None
        A corner rig's best value among the workspaces whose bays are convex hulls (every simple
        one: :mod:`cablebot.core.bays`), proven among those; None when not known.

    Examples
    --------
    >>> from cablebot.core import best_workspaces_in, load_level
    >>> lv = load_level("one-square")
    >>> report = best_workspaces_in(lv.environment, lv.anchors, 1000, 2).report
    >>> str(report), report.complete, report.bound, report.gap
    ('done: the best 2, proven', True, 25600.0, 0.0)
    >>> report.incumbent.value, report.length
    (25600.0, 1000)
    """

    best: tuple[Ranked, ...]
    bound: float
    """No valid workspace outside ``best`` has a larger objective value (admissible)."""
    complete: bool
    """Proven: ``best`` is the head of the full list (every workspace considered, or bounded)."""
    stopped: str | None
    checked: int
    """Choices whose geometry was checked (crossings, tasks)."""
    length: float
    """Every valid workspace no longer than this has been considered."""
    limit: float
    seconds: float
    classes: tuple[int, ...]
    new: tuple[Ranked, ...] = ()
    """Workspaces that entered the best ``k`` since the previous report."""
    convex: float | None = None
    """A corner rig's best value among the workspaces whose bays are convex hulls -- every simple
    one (:mod:`cablebot.core.bays`) -- proven among those; None when not known."""

    @property
    def incumbent(self) -> Ranked | None:
        return self.best[0] if self.best else None

    @property
    def gap(self) -> float:
        """``(bound - best) / bound``: how far the best so far may be from the best (0 when proven)."""
        if self.complete:
            return 0.0
        top = self.best[0].value if self.best else 0.0
        return (self.bound - top) / self.bound if self.bound > 0 else 0.0

    def __str__(self) -> str:
        n = len(self.best)
        if self.complete:
            return f"done: the best {n}, proven" if n else "done: no valid workspace (proven)"
        top = f"best so far {self.best[0].value:.1f}, within {100 * self.gap:.1f} % of the bound {self.bound:.1f}" \
            if self.best else f"none found yet (bound {self.bound:.1f})"
        upto = f", all up to length {self.length:.6g} of {self.limit:.6g}" if self.length > 0 else ""
        if self.convex is not None:
            upto += f"; the best whose loop does not touch itself (convex bays) is {self.convex:.1f}, proven"
        if self.stopped is not None:
            return f"stopped at {self.stopped}: {n} found, not complete; {top}{upto}"
        return f"searching: {top}{upto} (classes per pair {'/'.join(map(str, self.classes))})"


# ------------------------------------------------------------------------------- objectives
class Judge:
    """The objective: which valid workspaces count and what each is worth (§III-H, §IV-B, §IV-C)."""

    def __init__(self, env: Environment, anchors: list[Point], objective: str,
                 tasks: Sequence[Sequence[float]], scenarios: Sequence[Scenario]) -> None:
        if objective not in OBJECTIVES:
            raise WorkspaceError(f"unknown objective {objective!r}: use {', '.join(OBJECTIVES)}")
        self.objective = objective
        self.tasks = [(float(t[0]), float(t[1])) for t in tasks]
        if objective == "cover-tasks" and not self.tasks:
            raise InvalidLevelError("tasks", "the cover-tasks objective needs task points")
        self.by_area = objective != "expected-area"
        self.cap = free_area(env)
        if not self.by_area:
            from .reconfigure import _Searcher
            from .stages import check_scenario

            if not scenarios:
                raise InvalidLevelError("scenarios", "the expected-area objective needs scenarios")
            for s in scenarios:
                check_scenario(env, s)
            self.env, self.anchors, self.scenarios = env, anchors, tuple(scenarios)
            self.moved = [_Searcher(env.moved(s.final_offsets()), anchors) for s in scenarios]
            self.here = _Searcher(env, anchors)
            # a deformed loop stays null-homotopic in its moved room: at most that room's free area
            self.cap = sum(s.probability * free_area(env.moved(s.final_offsets())) for s in scenarios)

    def rank(self, b: Boundary) -> Ranked | None:
        """The workspace's entry, or None when it does not count (a task outside)."""
        if self.objective == "cover-tasks":
            inner = [p for p in self.tasks if not b.on_ring(p)]
            if inner and not bool(np.all(homology_vector(b.closed(), inner) != 0)):
                return None
        if self.by_area:
            return Ranked(b, b.area)
        from .reconfigure import Expectation, _configuration, deform

        words = list(b.words)
        cur = _configuration("current", None, self.here, (), (), words, False)
        dep = tuple(deform(self.env, self.anchors, words, s, cables=False, search=m)
                    for s, m in zip(self.scenarios, self.moved, strict=True))
        e = Expectation(cur, dep)
        return Ranked(b, e.expected_area, e)


@dataclass(frozen=True)
class BestResult:
    """The outcome of a run: the best workspaces, whether that is proven, and the last report.

    Parameters
    ----------
    best : list of Ranked
        The best workspaces found, best first (at most ``k``).
    complete : bool
        Proven: ``best`` is the head of the full list (the last report's ``complete``).
    report : BestReport
        The run's last report (bound, gap, why it stopped).

    Examples
    --------
    >>> from cablebot.core import best_workspaces_in, load_level
    >>> lv = load_level("paper-fig7")
    >>> run = best_workspaces_in(lv.environment, lv.anchors, 1000, 3)
    >>> run.complete, [r.value for r in run.best], run.gap
    (True, [22662.5, 22587.5, 18962.5], 0.0)
    """

    best: list[Ranked]
    complete: bool
    report: BestReport

    @property
    def incumbent(self) -> Ranked | None:
        return self.best[0] if self.best else None

    @property
    def bound(self) -> float:
        return self.report.bound

    @property
    def gap(self) -> float:
        return self.report.gap
