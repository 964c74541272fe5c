"""What the command line tells a person about long work and the files it writes.

One place for three habits of the ``cablebot`` tool:

* :func:`progress` wraps an iterable in a tqdm bar on **stderr**; the bar is silent when stderr is
  not a terminal (pipes, CI, tests) or when the user asked for ``--quiet``;
* :func:`wrote` announces each written file by its path (``wrote PATH``), on stderr so that a
  command's stdout (tables, JSON) stays machine-readable; ``--quiet`` silences it too;
* :func:`default_output` is where a file goes when the user did not name one: ``./cablebot-out/``
  in the current folder (ignored by the repository's ``.gitignore``), never the installed package;
* :func:`count` writes a number with its noun in the right number (``1 task``, ``2 tasks``).

``cablebot --quiet`` calls :func:`set_quiet` before the sub-command runs.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

_quiet = False


def set_quiet(flag: bool = True) -> None:
    """Silence progress bars and file announcements for the rest of the process (``--quiet``)."""
    global _quiet
    _quiet = bool(flag)


def is_quiet() -> bool:
    return _quiet


def bars_shown() -> bool:
    """Progress bars are drawn only for a person watching a terminal, and never with ``--quiet``."""
    return not _quiet and sys.stderr.isatty()


def progress(items: Iterable[T], *, total: int | None = None, desc: str | None = None,
             unit: str = "it") -> Iterator[T]:
    """Yield ``items`` while drawing a progress bar on stderr (nothing at all when not shown)."""
    if not bars_shown():
        yield from items
        return
    from tqdm import tqdm  # imported only when a bar is drawn: the planner commands start fast

    yield from tqdm(items, total=total, desc=desc, unit=unit, file=sys.stderr, leave=False,
                    dynamic_ncols=True)


def wrote(path: str | os.PathLike[str]) -> Path:
    """Announce a file the command wrote (``wrote PATH`` on stderr) and return its path."""
    path = Path(path)
    if not _quiet:
        print(f"wrote {path}", file=sys.stderr, flush=True)
    return path


OUTPUT_DIR = Path("cablebot-out")
"""Folder (relative to the current one) for files the user did not name."""


def default_output(filename: str) -> Path:
    """``cablebot-out/FILENAME`` under the current folder: obvious to find, and git ignores it."""
    return OUTPUT_DIR / filename


def count(n: int, noun: str, plural: str | None = None) -> str:
    """``count(1, "task") == "1 task"``, ``count(3, "task") == "3 tasks"``, ``count(0, "task") == "0 tasks"``.

    >>> count(1, "workspace"), count(2, "workspace"), count(2, "joint"), count(2, "sample")
    ('1 workspace', '2 workspaces', '2 joints', '2 samples')
    >>> count(2, "frame", "frames"), count(1, "vertex", "vertices"), count(3, "vertex", "vertices")
    ('2 frames', '1 vertex', '3 vertices')
    """
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"
