"""Budgets, ``--best`` and ``--stream`` on the command line: one place for every long computation.

``workspaces``, ``expect``, ``tour`` and ``design`` share these flags.  Every run is bounded by
default: :data:`DEFAULT_SECONDS` of wall time and :data:`DEFAULT_MEMORY_MB` of resident memory
(the process's own resident size, read from ``/proc/self/statm``; not its address space).
``--budget 0`` / ``--memory 0`` lift a limit.  A run a budget stopped exits 0 with what it found,
``"complete": false`` in JSON, and says so on stderr (``stopped at the memory budget: 2,314
found, not complete; --budget / --memory to change``) unless ``--quiet``.

While a run works, a one-line status is redrawn on stderr for a person at a terminal (best so
far and its gap to the bound for ``--best``; classes and workspaces found for the full list).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from cablebot.core import (
    BestReport,
    BestResult,
    Boundary,
    Budget,
    Enumeration,
    Level,
    SearchBudget,
    best_workspaces,
    require_limit,
    stream_workspaces,
)
from cablebot.core import EnumerationProgress as Progress

from .. import progress as bars

DEFAULT_SECONDS = 120.0
"""Default wall-clock budget of one command's search (``--budget``), in seconds."""
DEFAULT_MEMORY_MB = 2048.0
"""Default ceiling on the process's resident memory (``--memory``), in megabytes."""
HINT = "--budget / --memory to change"
MAX_BUDGET = 1e7
"""Seconds (about 116 days): a longer budget overflows the clock's timeouts; 0 means no limit."""


def _limit(what: str, maximum: float = math.inf) -> Callable[[str], float]:
    """argparse type: a finite number >= 0 (0: no limit), at most ``maximum``."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what} (0 for no limit), got {text[:40]!r}") from None
        if not (math.isfinite(value) and value >= 0):
            raise argparse.ArgumentTypeError(f"must be 0 (no limit) or a positive number, got {text[:40]!r}")
        if value > maximum:
            raise argparse.ArgumentTypeError(f"{value:g} {what} is more than {maximum:g}: 0 means no limit")
        return value
    return parse


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:40]!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, got {text[:40]!r}")
    return value


def add_budget_args(parser: argparse.ArgumentParser, *, best: bool = False, seconds: bool = True) -> None:
    """``--budget`` (unless the command has its own), ``--memory``; with ``best``: ``--best K``, ``--stream``."""
    if seconds:
        parser.add_argument("--budget", type=_limit("seconds", MAX_BUDGET), default=DEFAULT_SECONDS, metavar="SECONDS",
                            help=f"stop the search after this long and report what was found, marked "
                            f"incomplete (default {DEFAULT_SECONDS:g}; 0: no limit)")
    parser.add_argument("--memory", type=_limit("megabytes"), default=DEFAULT_MEMORY_MB, metavar="MB",
                        help=f"stop when the process's resident memory reaches this many megabytes "
                        f"(default {DEFAULT_MEMORY_MB:g}; 0: no limit)")
    if best:
        parser.add_argument("--best", type=_count, metavar="K",
                            help="only the best K, by a best-first search that proves them best "
                            "(\"complete\": true) without listing every workspace")
        parser.add_argument("--stream", action="store_true",
                            help="print JSON lines as results are found (with --best: each workspace "
                            "entering the best K, then a last line with the bound and the gap)")


def search_budget(args: argparse.Namespace) -> SearchBudget | None:
    """The flags as a :class:`SearchBudget` (ceiling on resident memory), or None for no limit."""
    seconds = getattr(args, "budget", None) or None
    megabytes = getattr(args, "memory", None) or None
    return SearchBudget(seconds, megabytes) if seconds or megabytes else None


def _growth_budget(args: argparse.Namespace) -> Budget | None:
    """The same limits for :func:`enumerate_workspaces`, which counts memory as growth of the peak."""
    b = search_budget(args)
    return None if b is None else b.as_growth()


def which_budget(args: argparse.Namespace, elapsed: float) -> str:
    """Which limit a stopped run met: "the time budget" or "the memory budget"."""
    seconds = getattr(args, "budget", None)
    return "the time budget" if seconds and elapsed >= seconds else "the memory budget"


def say_stopped(command: str, what: str, found: int, extra: str = "") -> None:
    """The stderr line of a run a budget stopped (silent with ``--quiet``)."""
    if not bars.is_quiet():
        print(f"cablebot {command}: stopped at {what}: {found:,} found, not complete{extra}; {HINT}",
              file=sys.stderr, flush=True)


def enumerate_level(level: Level, limit: float | None, args: argparse.Namespace, command: str,
                    on_new: Callable[[list[Boundary]], None] | None = None) -> Enumeration:
    """Every valid workspace of ``level`` up to ``limit`` (the level's own by default), on the budget.

    ``on_new`` sees the workspaces of each report as they are found (``--stream``)."""
    lim = require_limit(level, limit)
    status = _Status(command)
    t0 = time.monotonic()
    found: list[Boundary] = []
    last: Progress | None = None
    try:
        for last in stream_workspaces(level.environment, level.anchors, lim, budget=_growth_budget(args)):
            status.show(last)
            found.extend(last.new)
            if on_new is not None and last.new:
                status.clear()
                on_new(list(last.new))
    finally:
        status.clear()
    assert last is not None  # the stream always ends with a report
    found.sort(key=Boundary.sort_key)
    run = Enumeration(found, last.complete, replace(last, new=()))
    if not run.complete:
        what = "cancelled" if run.progress.stopped == "cancelled" else which_budget(args, time.monotonic() - t0)
        upto = f" (all up to length {run.progress.length:.6g} of {lim:.6g})" if run.progress.length > 0 else ""
        say_stopped(command, what, len(run.workspaces), upto)
    return run


def best_of_level(level: Level, limit: float | None, args: argparse.Namespace, command: str,
                  objective: str, line: Callable[[BestReport], list[dict[str, Any]]] | None = None) -> BestResult:
    """The best ``args.best`` workspaces for ``objective``, on the budget; ``line`` turns each
    report into the ``--stream`` JSON lines (printed at once)."""
    lim = require_limit(level, limit)
    status = _Status(command)

    def show(r: BestReport) -> None:
        status.show(r)
        if line is not None and r.new:
            status.clear()
            for obj in line(r):
                print(json.dumps(obj), flush=True)

    try:
        run = best_workspaces(level, args.best, objective=objective, budget=search_budget(args),
                              limit=lim, progress=show)
    finally:
        status.clear()
    if not run.complete:
        r = run.report
        gap = f"; best so far within {100 * r.gap:.1f} % of the bound {r.bound:.6g}" if r.best else ""
        if r.convex is not None:
            gap += f" (the best whose loop does not touch itself, convex bays: {r.convex:.6g}, proven)"
        say_stopped(command, r.stopped or "the budget", len(r.best), gap)
    return run


class _Status:
    """A status line redrawn in place on a terminal's stderr (nothing elsewhere or with --quiet)."""

    def __init__(self, command: str) -> None:
        self.command = command
        self.shown = bars.bars_shown()
        self.width = 0

    def show(self, p: Progress | BestReport) -> None:
        if not self.shown:
            return
        text = f"cablebot {self.command}: {p}"
        self.width = max(self.width, len(text))
        sys.stderr.write("\r" + text.ljust(self.width))
        sys.stderr.flush()

    def clear(self) -> None:
        if self.shown and self.width:
            sys.stderr.write("\r" + " " * self.width + "\r")
            sys.stderr.flush()
            self.width = 0
