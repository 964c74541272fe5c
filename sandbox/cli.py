"""The ``cablebot`` command line.  Each sub-command lives in ``sandbox/commands/<name>.py``.

A command module defines ``register(subparsers)`` which adds its parser and sets
``run=<function(args) -> int>``.  Modules import heavy dependencies (pygame, pymunk) inside
``run`` so that ``cablebot --help`` and the planner commands start fast.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

from cablebot.core.errors import CablebotError

from . import commands
from .commands._common import OneLineParser, negative_values


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="cablebot",
        description="Workspace and motion planning for cable-controlled robots (Wang & Bhattacharya).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True, parser_class=OneLineParser)
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            importlib.import_module(f"{commands.__name__}.{info.name}").register(sub)
    return parser




def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(negative_values(sys.argv[1:] if argv is None else argv))
    try:
        return int(args.run(args) or 0)
    except CablebotError as exc:
        print(f"cablebot {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
