"""``cablebot workspaces``: every valid workspace, the one from the cables, or those covering tasks (§III-IV)."""

from __future__ import annotations

import argparse
from typing import Any

from cablebot.core import Boundary, Level, boundary_from_cables, check_anchors, covering

from ._budget import add_budget_args, enumerate_level
from ._common import UsageError, add_level_arg, open_level, positive_number, print_json, rounded


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "workspaces",
        help="valid workspaces of a level, largest first",
        description="Every valid workspace boundary whose length is at most L (Alg. 1 and 2, "
        "paper section III), sorted by area, largest first. Path i runs from anchor i to anchor "
        "i+1; its word is its h-signature.",
    )
    add_level_arg(p)
    p.add_argument("--limit", type=positive_number("a length"), metavar="L",
                   help="boundary length limit (default: the level's \"limit\")")
    p.add_argument("--from-cables", action="store_true",
                   help="only the workspace of the level's initial cables (section IV-A)")
    p.add_argument("--cover-tasks", action="store_true",
                   help="only the workspaces enclosing every task point (section IV-B)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    add_budget_args(p)
    p.set_defaults(run=run)


def find(level: Level, args: argparse.Namespace) -> list[Boundary]:
    """The workspaces the options ask for (raises :class:`UsageError` for impossible requests).

    ``args.complete`` is set to whether the list is all of them (False when the budget stopped it).
    """
    args.complete = True
    check_anchors(level.anchors)
    if args.from_cables:
        if not level.cables or level.robot is None:
            raise UsageError(f"level {level.name!r} has no cables: --from-cables needs a robot and a cable per anchor")
        found = [boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)]
    else:
        if args.limit is None and level.limit is None:
            raise UsageError(f"level {level.name!r} sets no \"limit\": give one with --limit L")
        run = enumerate_level(level, args.limit, args, "workspaces")
        found, args.complete = run.workspaces, run.complete
    if args.cover_tasks:
        if not level.tasks:
            raise UsageError(f"level {level.name!r} has no task points: --cover-tasks needs them")
        found = covering(found, level.tasks)
    return found


def as_json(boundaries: list[Boundary], complete: bool = True) -> dict[str, Any]:
    """The JSON schema of the issue: words, length, area, paths, boundary; ``complete`` is False
    when a budget stopped the enumeration (the list is then a part of the valid workspaces)."""
    return {"complete": complete, "workspaces": [
        {
            "words": [str(w) for w in b.words],
            "length": float(b.length),
            "area": float(b.area),
            "faces": list(b.faces),
            "connected": b.connected,
            "paths": [rounded(p.points) for p in b.paths],
            "boundary": rounded(b.ring),
        }
        for b in boundaries
    ]}


def run(args: argparse.Namespace) -> int:
    level = open_level(args)
    found = find(level, args)
    if args.json:
        print_json(as_json(found, args.complete))
        return 0
    if not found:
        print("no valid workspace" + (" covers every task" if args.cover_tasks else " within the limit")
              + ("" if args.complete else " found before the budget ran out (not complete)"))
        return 0
    print(f"{'#':>3}  {'area':>10}  {'length':>9}  words (path i: anchor i -> i+1)")
    for i, b in enumerate(found, 1):
        words = " | ".join(str(w) or "(empty)" for w in b.words)
        print(f"{i:>3}  {b.area:>10.1f}  {b.length:>9.2f}  {words}"
              + ("" if b.connected else f"   ({b.describe_area()})"))
    if not args.complete:
        print(f"not complete: the budget stopped the search after {len(found)} workspaces")
    return 0
