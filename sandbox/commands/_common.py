"""Argument types and output helpers shared by the sub-commands."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from cablebot.core import CablebotError, Level, load_level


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
    """argparse type for a file to write: its folder must exist (commands never create folders)."""
    folder = os.path.dirname(text) or "."
    if not os.path.isdir(folder):
        raise argparse.ArgumentTypeError(f"folder {_shown(folder)!r} does not exist (create it first)")
    return text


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
    return load_level(args.level)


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
