"""``cablebot levels``: the built-in levels, each with its title (what ``LEVEL`` can name)."""

from __future__ import annotations

import argparse

from cablebot.core import builtin_levels, load_level

from ._common import print_json


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("levels", help="list the built-in levels with their titles",
                       description="The built-in levels (any command's LEVEL can name one), each with "
                       "its title; --json adds the description and what each level holds.")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    levels = [load_level(path) for path in builtin_levels()]
    if args.json:
        print_json([{"name": lv.name, "title": lv.title, "description": lv.description,
                     "obstacles": len(lv.environment.obstacles), "anchors": len(lv.anchors),
                     "tasks": len(lv.tasks), "cables": bool(lv.cables), "scenarios": len(lv.scenarios),
                     "lesson": lv.lesson is not None, "limit": lv.limit} for lv in levels])
        return 0
    width = max(len(lv.name) for lv in levels)
    for lv in levels:
        print(f"{lv.name:<{width}}  {lv.title}")
    return 0
