"""``cablebot bench``: run the benchmark scripts of ``tests/benchmarks`` (a source checkout)."""

from __future__ import annotations

import argparse
import subprocess
import sys

from cablebot.core.level import LEVELS_DIR

from ._common import UsageError

ROOT = LEVELS_DIR.parent
BENCH_DIR = ROOT / "tests" / "benchmarks"


def available() -> list[str]:
    return sorted(p.stem.removeprefix("bench_") for p in BENCH_DIR.glob("bench_*.py"))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="run benchmarks (writes tests/benchmarks/RESULTS.md)",
        description="Run benchmark scripts from tests/benchmarks (needs a source checkout and the "
        "'bench' extra: pip install -e '.[bench]'). Each script rewrites its own section of RESULTS.md.",
    )
    p.add_argument("names", nargs="*", metavar="NAME", help="benchmarks to run (default: all); --list shows them")
    p.add_argument("--list", action="store_true", help="list the available benchmarks")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if not BENCH_DIR.is_dir():
        raise UsageError(f"no benchmarks at {BENCH_DIR}: run from a source checkout (pip install -e .)")
    names = available()
    if args.list:
        print("\n".join(names))
        return 0
    unknown = sorted(set(args.names) - set(names))
    if unknown:
        raise UsageError(f"unknown benchmark {', '.join(unknown)}; available: {', '.join(names)}")
    code = 0
    for name in args.names or names:
        print(f"== bench {name}", flush=True)
        code |= subprocess.call([sys.executable, "-m", f"tests.benchmarks.bench_{name}"], cwd=ROOT)
    return code
