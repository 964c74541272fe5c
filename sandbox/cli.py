"""The ``cablebot`` command line.  Each sub-command lives in ``sandbox/commands/<name>.py``.

A command module defines ``register(subparsers)`` which adds its parser and sets
``run=<function(args) -> int>``.  Modules import heavy dependencies (pygame, pymunk) inside
``run`` so that ``cablebot --help`` and the planner commands start fast.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata
import pkgutil
import sys
from collections.abc import Sequence

from cablebot.core import CablebotError

from . import commands, progress
from .commands._common import OneLineParser, negative_values


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="cablebot",
        description="Workspace and motion planning for cable-controlled robots (Wang & Bhattacharya).",
    )
    parser.add_argument("--version", action="version", version=f"cablebot {version()}")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bars and no 'wrote PATH' lines on stderr (errors still print)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True, parser_class=OneLineParser)
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            importlib.import_module(f"{commands.__name__}.{info.name}").register(sub)
    for command in sub.choices.values():  # `cablebot render --quiet ...` works as well as `cablebot --quiet render`
        command.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                             help="no progress bars and no 'wrote PATH' lines")
    return parser


def version() -> str:
    """The installed distribution's version (editable or wheel)."""
    try:
        return importlib.metadata.version("cablebot")
    except importlib.metadata.PackageNotFoundError:  # imported from a checkout that was never installed
        return "unknown (not installed)"


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(negative_values(sys.argv[1:] if argv is None else argv))
    progress.set_quiet(args.quiet)
    try:
        return int(args.run(args) or 0)
    except CablebotError as exc:
        print(f"cablebot {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
