"""Shared helpers for the benchmark scripts (run by hand, never by the default test command).

Each script owns one section of ``RESULTS.md`` between ``<!-- bench:NAME -->`` markers.  A run
prints its sections (Markdown tables, readable in a terminal) on stdout; it rewrites its own
section of the tracked RESULTS.md only when asked (``cablebot bench NAME --write``, which sets
``CABLEBOT_BENCH_WRITE=1``), so scripts can be re-run independently and a trial run changes nothing.
A script whose peers need their own environment lists them in ``PEERS`` (see ``cablebot bench``).
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

RESULTS = Path(__file__).with_name("RESULTS.md")
WRITE_ENV = "CABLEBOT_BENCH_WRITE"
"""Set to ``1`` (``cablebot bench --write``) to record the sections in RESULTS.md."""


def median_time(fn: Callable[[], Any], repeat: int = 5, clock: Callable[[], float] = time.perf_counter) -> float:
    """Median time of ``fn()`` over ``repeat`` runs, in seconds (wall clock unless ``clock`` is given)."""
    times = []
    for _ in range(repeat):
        t = clock()
        fn()
        times.append(clock() - t)
    return statistics.median(times)


def cpu_time(fn: Callable[[], Any], repeat: int = 3) -> float:
    """Median process (CPU) time: wall times on a shared machine include other people's work."""
    return median_time(fn, repeat, time.process_time)


def machine() -> str:
    """Interpreter, architecture and numpy (peers' environments may pin another numpy)."""
    import numpy

    return (f"{platform.python_implementation()} {platform.python_version()}, {platform.machine()}, "
            f"numpy {numpy.__version__}")


def note(row: Any) -> None:
    """One measured row as it comes in, on stderr (the tables follow on stdout)."""
    items = row.items() if isinstance(row, dict) else enumerate(row)
    cells = (f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in items)
    print("  " + " | ".join(cells), file=sys.stderr, flush=True)


def table(header: list[str], rows: list[list[Any]]) -> str:
    """A Markdown table."""
    def cell(v: Any) -> str:
        return f"{v:.4g}" if isinstance(v, float) else str(v)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def write_section(name: str, body: str) -> None:
    """Print the section ``name``; with ``CABLEBOT_BENCH_WRITE=1`` also replace (or append) it in RESULTS.md."""
    print(f"\n{body.strip()}\n", flush=True)
    if os.environ.get(WRITE_ENV) != "1":
        print(f"(RESULTS.md unchanged: cablebot bench --write records section {name!r})", file=sys.stderr)
        return
    record_section(name, body)
    print(f"wrote {RESULTS} (section {name!r})", file=sys.stderr)


def record_section(name: str, body: str) -> None:
    """Replace (or append) the section ``name`` of RESULTS.md with ``body``."""
    start, end = f"<!-- bench:{name} -->", f"<!-- /bench:{name} -->"
    header = "# Benchmark results\n\nEach section: the command that produced it, then its table.\n"
    text = RESULTS.read_text() if RESULTS.exists() else header
    block = f"{start}\n{body.strip()}\n{end}"
    if start in text and end in text:
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        text = head + block + tail
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    RESULTS.write_text(text)


def load_average() -> str:
    """The machine's 1, 5 and 15 minute load averages, for the tables' captions."""
    import os

    try:
        return ", ".join(f"{v:.1f}" for v in os.getloadavg())
    except OSError:
        return "n/a"
