"""The anytime workspace enumeration on the command line: ``--budget``, progress on stderr.

``workspaces`` and ``expect`` share it.  While the run works a one-line status (classes per
pair, pairs done, workspaces found) is redrawn on stderr for a person at a terminal; a run the
budget stopped always says so on stderr (``stopped at budget: N found, not complete``) unless
``--quiet``, so a partial list is never mistaken for the whole one.
"""

from __future__ import annotations

import argparse
import sys

from cablebot.core import Budget, Enumeration, Level, enumerate_workspaces
from cablebot.core import EnumerationProgress as Progress

from .. import progress as bars
from ._common import UsageError, positive_number


def add_budget_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--budget", type=positive_number(), metavar="SECONDS",
                        help="stop the enumeration after this long and report what was found "
                        "(the list is then marked incomplete; default: no limit)")
    parser.add_argument("--memory", type=positive_number(), metavar="MB",
                        help="stop when the enumeration has grown the process's peak memory by this much")


def enumerate_level(level: Level, limit: float | None, args: argparse.Namespace, command: str) -> Enumeration:
    """Every valid workspace of ``level`` up to ``limit`` (the level's own by default), on the budget."""
    lim = level.limit if limit is None else limit
    if lim is None:
        raise UsageError(f"level {level.name!r} sets no \"limit\": give one with --limit L")
    seconds, megabytes = getattr(args, "budget", None), getattr(args, "memory", None)
    budget = Budget(seconds, megabytes) if seconds is not None or megabytes is not None else None
    status = _Status(command)
    try:
        run = enumerate_workspaces(level.environment, level.anchors, lim, budget=budget,
                                   progress=status.show)
    finally:
        status.clear()
    if not run.complete and not bars.is_quiet():
        print(f"cablebot {command}: {run.progress}", file=sys.stderr, flush=True)
    return run


class _Status:
    """A status line redrawn in place on a terminal's stderr (nothing elsewhere or with --quiet)."""

    def __init__(self, command: str) -> None:
        self.command = command
        self.shown = bars.bars_shown()
        self.width = 0

    def show(self, p: Progress) -> None:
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
