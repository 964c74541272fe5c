"""Run one measurement in a fresh Python process and read back what it printed (JSON).

A fresh process per run means no warm caches from earlier runs and an honest peak memory
(``resource.getrusage(...).ru_maxrss`` is the whole process's high-water mark).  A child prints one
JSON object on its last stdout line; :func:`measure_once` times a callable there.
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any


def peak_rss_mb() -> float:
    """This process's peak resident set so far, in MB (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def measure_once(fn: Callable[[], Any]) -> dict[str, Any]:
    """CPU and wall time of one call, with the process's peak RSS before and after (MB)."""
    before = peak_rss_mb()
    cpu, wall = time.process_time(), time.perf_counter()
    result = fn()
    out = {"cpu": time.process_time() - cpu, "wall": time.perf_counter() - wall,
           "rss_before": before, "rss_peak": peak_rss_mb()}
    return {"result": result, **out}


def run_fresh(module: str, args: Sequence[str], repeat: int, timeout: float = 900) -> list[dict[str, Any]]:
    """Run ``python -m module *args`` ``repeat`` times, each in a new process; their JSON results."""
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    out = []
    for _ in range(repeat):
        proc = subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True,
                              timeout=timeout, env=env, check=False)
        if proc.returncode != 0:
            raise RuntimeError(f"{module} {' '.join(args)} failed:\n{proc.stderr}")
        out.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    return out


def summary(runs: Sequence[dict[str, Any]], key: str) -> tuple[float, float, float]:
    """Median, minimum and maximum of ``key`` over the runs."""
    vals = [float(r[key]) for r in runs]
    return statistics.median(vals), min(vals), max(vals)
