"""Argument types and output helpers shared by the sub-commands."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from cablebot.core.errors import CablebotError
from cablebot.core.level import Level, load_level


def point_arg(text: str) -> tuple[float, float]:
    """argparse type for ``X,Y``."""
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y (two numbers), got {text!r}") from None
    return (x, y)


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


def rounded(points: Any, ndigits: int = 6) -> list[list[float]]:
    """Points as JSON-friendly lists with rounded floats."""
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
