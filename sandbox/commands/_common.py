"""Argument types and output helpers shared by the sub-commands."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from cablebot.core import CablebotError, Level, load_level, require_limit

from ..progress import default_output, is_quiet, unwritable


def point_arg(text: str) -> tuple[float, float]:
    """argparse type for ``X,Y`` (two finite numbers)."""
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y (two numbers), got {_shown(text)!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise argparse.ArgumentTypeError(f"expected X,Y with finite numbers, got {_shown(text)!r}")
    return (x, y)


def bounded_number(lo: float, hi: float, *, integer: bool = False) -> Callable[[str], float]:
    """argparse type: a finite number (an integer with ``integer``) in ``[lo, hi]``."""
    def parse(text: str) -> float:
        try:
            x = int(text) if integer and len(text) < 30 else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {'an integer' if integer else 'a number'}, got {_shown(text)!r}") from None
        if not (math.isfinite(x) and lo <= x <= hi):
            raise argparse.ArgumentTypeError(f"{_shown(text)} is outside [{lo:g}, {hi:g}]")
        return x
    return parse


def positive_number(what: str = "a number") -> Callable[[str], float]:
    """argparse type: a finite number above zero (``what`` names it in the error)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {_shown(text)!r}") from None
        if not (value > 0 and math.isfinite(value)):
            raise argparse.ArgumentTypeError(f"must be a positive number, got {_shown(text)!r}")
        return value
    return parse


def output_file(text: str) -> str:
    """argparse type for a file to write (``-o``, ``--gif``, ``--save``, ``--csv``): refused at
    once, in one line, when it cannot be written (see :func:`unwritable`)."""
    why = unwritable(text)
    if why is not None:
        raise argparse.ArgumentTypeError(f"cannot write {_shown(text)!r}: {why}")
    return text


def output_with(*suffixes: str) -> Callable[[str], str]:
    """:func:`output_file` that also wants one of ``suffixes`` (``output_with(".gif")``)."""
    def parse(text: str) -> str:
        output_file(text)
        if not text.lower().endswith(suffixes):
            raise argparse.ArgumentTypeError(f"{_shown(text)!r}: the file must end in {' or '.join(suffixes)}")
        return text
    return parse


def output_folder(text: str) -> Path:
    """argparse type for a folder to write into (``screenshots --out``, ``notebook -o``)."""
    why = unwritable(text, folder=True)
    if why is not None:
        raise argparse.ArgumentTypeError(f"cannot write into {_shown(text)!r}: {why}")
    return Path(text)


def note(text: str) -> None:
    """Something a person must know about the result (on stderr, unless ``--quiet``)."""
    if not is_quiet():
        print(f"note: {text}", file=sys.stderr, flush=True)


def checked_default(filename: str) -> Path:
    """``cablebot-out/FILENAME`` (made when needed), refused at once when that folder cannot be written."""
    out = default_output(filename)
    why = unwritable(out.parent, folder=True)
    if why is not None:
        raise UsageError(f"cannot write the default output {str(out)!r}: {why}; name another with -o")
    return out


def check_output(path: str | os.PathLike[str], what: str) -> None:
    """:func:`unwritable` for a path read from a file (a script's screenshot, say): raises :class:`UsageError`."""
    why = unwritable(path)
    if why is not None:
        raise UsageError(f"{what}: cannot write {_shown(os.fspath(path))!r}: {why}")


_ROLE = re.compile(r":[a-z]+:`~?([^`]+)`")
_LITERAL = re.compile(r"``([^`]+)``")


def plain_text(text: str | None) -> str | None:
    """A docstring as ``--help`` shows it: reST roles and literals as plain words.

    >>> plain_text("``cablebot notebook`` copies :mod:`cablebot.sandbox` notebooks")
    'cablebot notebook copies cablebot.sandbox notebooks'
    """
    if text is None:
        return None
    return _LITERAL.sub(r"\1", _ROLE.sub(r"\1", text)).replace("::\n", ":\n")


def negative_values(argv: Sequence[str]) -> list[str]:
    """``--start -5,10`` as ``--start=-5,10``: argparse would take ``-5,10`` for an option."""
    out: list[str] = []
    for tok in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and re.match(r"^-[\d.]", tok):
            out[-1] = f"{out[-1]}={tok}"
        else:
            out.append(tok)
    return out


class OneLineParser(argparse.ArgumentParser):
    """Usage errors on one line (``cablebot path: error: ... (see --help)``), exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {_shown(message, 200)} (see {self.prog} --help)\n")


def _shown(text: str, most: int = 60) -> str:
    return text if len(text) <= most else text[: most - 20] + "..." + text[-10:]


def add_level_arg(parser: argparse.ArgumentParser, *, optional: bool = False) -> None:
    help_ = "level file, or the name of a built-in level (e.g. paper-fig7)"
    if optional:
        parser.add_argument("level", nargs="?", default="paper-fig7", help=help_ + " [paper-fig7]")
    else:
        parser.add_argument("level", help=help_)


def open_level(args: argparse.Namespace) -> Level:
    """The level the command names; a command with ``--mu`` left out takes the level's friction."""
    level = load_level(args.level)
    if "mu" in args and args.mu is None:
        args.mu = level.mu
    return level


def add_limit_arg(parser: argparse.ArgumentParser) -> None:
    """``--limit L`` for every command that lists or draws workspaces (the rule: ``core/limits.py``)."""
    parser.add_argument("--limit", type=bounded_number(1e-9, 1e12), metavar="L",
                        help="workspace length limit (default: the level's \"limit\"; a level without "
                        "one needs it)")


def limited_level(args: argparse.Namespace) -> Level:
    """The level with the limit to use (``--limit``, else its own); a level with neither is refused."""
    level = open_level(args)
    return dataclasses.replace(level, limit=require_limit(level, args.limit))


def print_json(obj: Any) -> None:
    json.dump(obj, sys.stdout, indent=None, separators=(",", ":"))
    sys.stdout.write("\n")


def rounded(points: Any, ndigits: int | None = None) -> list[list[float]]:
    """Points as JSON-friendly lists: full precision (``--json`` never rounds), or ``ndigits``."""
    if ndigits is None:
        return [[float(x), float(y)] for x, y in points]
    return [[round(float(x), ndigits), round(float(y), ndigits)] for x, y in points]


def source_checkout() -> Path | None:
    """The repository's root when cablebot runs from a source checkout (an editable install), else None.

    A wheel installs this file as ``cablebot/sandbox/commands/_common.py`` in site-packages, where
    no ``pyproject.toml`` sits two folders up; in the repository it is ``sandbox/commands/``.
    """
    root = Path(__file__).resolve().parents[2]
    return root if (root / "pyproject.toml").is_file() and (root / "sandbox" / "commands").is_dir() else None


class UsageError(CablebotError):
    """A request that cannot be served as asked (exit code 2)."""
