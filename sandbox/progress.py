"""What the command line tells a person about long work and the files it writes.

One place for three habits of the ``cablebot`` tool:

* :func:`progress` wraps an iterable in a tqdm bar on **stderr**; the bar is silent when stderr is
  not a terminal (pipes, CI, tests) or when the user asked for ``--quiet``;
* :func:`wrote` announces each written file by its path (``wrote PATH``), on stderr so that a
  command's stdout (tables, JSON) stays machine-readable; ``--quiet`` silences it too;
* :func:`default_output` is where a file goes when the user did not name one: ``./cablebot-out/``
  in the current folder (ignored by the repository's ``.gitignore``), never the installed package;
* :func:`unwritable` says why a file cannot be written, before any work (every command's
  outputs, the window's and the notebook's saves and screenshots);
* :func:`count` writes a number with its noun in the right number (``1 task``, ``2 tasks``).

``cablebot --quiet`` calls :func:`set_quiet` before the sub-command runs.
"""

from __future__ import annotations

import os
import sys
import tempfile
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


def unwritable(path: str | os.PathLike[str], *, folder: bool = False) -> str | None:
    """Why ``path`` cannot be written (``None`` when it can), found before any work is done.

    ``folder=False``: ``path`` names a file; its folder must exist (commands never create
    folders you name), ``path`` must not be a folder or a special file, and the folder must
    take a new file.  ``folder=True``: ``path`` is a folder to write into, existing or to be
    made in an existing parent.  Whether a folder takes a file is tried for real (a probe file
    made and removed at once): permission bits say nothing for root, nor for ``/proc`` or a
    read-only mount.
    """
    text = os.fspath(path)
    if not text:
        return "an empty name"
    if len(text) > 4000 or any(len(part) > 255 for part in text.split(os.sep)):
        return "the name is too long (at most 255 characters a folder or file, 4000 in all)"
    if folder:
        if os.path.isdir(text):
            return _probe(text)
        if os.path.exists(text):
            return f"{_short(text)!r} is a file, not a folder"
        parent = os.path.dirname(os.path.normpath(text)) or "."
        if not os.path.isdir(parent):
            return f"folder {_short(parent)!r} does not exist (create it first)"
        return _probe(parent)
    if os.path.isdir(text):
        return f"{_short(text)!r} is a folder: name a file in it"
    where = os.path.dirname(text) or "."
    if not os.path.isdir(where):
        return (f"{_short(where)!r} is not a folder" if os.path.exists(where)
                else f"folder {_short(where)!r} does not exist (create it first)")
    if os.path.exists(text) and not os.path.isfile(text):
        return f"{_short(text)!r} is not a regular file"
    if os.path.isfile(text) and not os.access(text, os.W_OK):
        return f"no permission to overwrite {_short(text)!r}"
    return _probe(where)


def _probe(folder: str) -> str | None:
    try:
        fd, name = tempfile.mkstemp(dir=folder, prefix=".cablebot-probe-")
    except OSError as exc:
        return f"folder {_short(folder)!r} takes no new file ({exc.strerror or type(exc).__name__})"
    os.close(fd)
    os.unlink(name)
    return None


def _short(text: str, most: int = 60) -> str:
    return text if len(text) <= most else text[: most - 20] + "..." + text[-10:]
