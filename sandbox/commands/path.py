"""``cablebot path``: shortest paths between two points in successive homotopy classes (§II-D)."""

from __future__ import annotations

import argparse
import itertools

from cablebot.core import SearchBudgetError, VisibilityGraph, Word, shortest_in_class, successive_classes

from ._common import UsageError, add_level_arg, open_level, point_arg, print_json, rounded

MAX_CLASSES = 1000
"""The most classes ``--classes`` lists."""
MAX_STATES = 400_000
"""The most search states a ``--word`` query keeps (a few hundred MB)."""


def _count(k: int) -> str:
    return str(k) if k < 10**12 else f"with {len(str(k))} digits"


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "path",
        help="shortest paths in successive homotopy classes, or in one given class",
        description="Shortest paths from START to GOAL in the level's environment, one per homotopy "
        "class, in increasing length (the h-augmented search of §II-D).",
    )
    add_level_arg(p)
    p.add_argument("--start", type=point_arg, required=True, metavar="X,Y")
    p.add_argument("--goal", type=point_arg, required=True, metavar="X,Y")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--classes", type=int, default=1, metavar="K",
                       help="number of homotopy classes to list (default 1)")
    which.add_argument("--word", metavar="W", help="one class, by its h-signature, e.g. 'a b^-1'")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    level = open_level(args)
    graph = VisibilityGraph(level.environment)
    if args.word is not None:
        try:
            paths = [shortest_in_class(graph, args.start, args.goal, Word.parse(args.word), max_states=MAX_STATES)]
        except SearchBudgetError as exc:
            raise UsageError(f"{exc} (--word with {len(Word.parse(args.word))} letters); ask for a shorter "
                             "word (the bound is cablebot.sandbox.commands.path.MAX_STATES)") from None
    else:
        if args.classes < 1:
            raise UsageError(f"--classes must be at least 1, got {args.classes}")
        if args.classes > MAX_CLASSES:
            raise UsageError(f"--classes {_count(args.classes)} is more than the {MAX_CLASSES} one query may list "
                             "(each class costs the search of all shorter ones); ask for fewer")
        paths = list(itertools.islice(successive_classes(graph, args.start, args.goal), args.classes))
    if args.json:
        print_json({"paths": [
            {"word": str(p.word), "length": float(p.length), "points": rounded(p.points)}
            for p in paths
        ]})
        return 0
    print(f"{'#':>3}  {'length':>10}  {'word':<24} points")
    for i, p in enumerate(paths, 1):
        pts = " ".join(f"({x:g},{y:g})" for x, y in p.points)
        print(f"{i:>3}  {p.length:>10.2f}  {str(p.word) or '(empty)':<24} {pts}")
    return 0
