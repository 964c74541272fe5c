"""Running the command line under hostile input: exit code, one-line error, nothing written,
bounded time and memory (issue 11, item 8)."""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

MEMORY_LIMIT = 3 * 2**30
"""Address space a fuzzed command may map; past it the run counts as a memory blow-up."""
TIME_LIMIT = 120.0
"""Wall seconds before a fuzzed command counts as a hang (the machine is shared: generous)."""


@dataclass
class Outcome:
    args: tuple[str, ...]
    code: int | None
    out: str
    err: str
    seconds: float
    written: list[str]

    @property
    def kind(self) -> str:
        """``clean`` (exit 0, or exit 2 with one line), ``traceback``, ``hang``, ``memory`` or ``messy``."""
        if self.code is None:
            return "hang"
        if "MemoryError" in self.err or self.code in (-9, -6):
            return "memory"
        if "Traceback" in self.err:
            return "traceback"
        if self.code == 0 or (self.code == 2 and len(self.err.strip().splitlines()) == 1 and not self.written):
            return "clean"
        return "messy"


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def run_cli(args: tuple[str, ...] | list[str], cwd: Path, *, timeout: float = TIME_LIMIT) -> Outcome:
    """Run ``cablebot ARGS`` in ``cwd``; report what it printed and which new files it left."""
    before = set(os.listdir(cwd))
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy", "PYTHONIOENCODING": "utf-8"}
    t0 = time.monotonic()
    try:
        p = subprocess.run([sys.executable, "-m", "cablebot.sandbox.cli", *args], cwd=cwd, env=env,
                           capture_output=True, text=True, errors="replace", timeout=timeout,
                           preexec_fn=_limits)
        code, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as exc:
        code, out, err = None, str(exc.stdout or ""), str(exc.stderr or "")
    written = sorted(set(os.listdir(cwd)) - before)
    outcome = Outcome(tuple(args), code, out, err, time.monotonic() - t0, written)
    _tally(outcome)
    return outcome


def _tally(outcome: Outcome) -> None:
    """With ``CABLEBOT_FUZZ_TALLY=FILE`` each run appends one JSON line (its kind and exit code):
    ``python -m tests.fuzzing FILE`` then prints the counts (inputs, clean errors, tracebacks, hangs)."""
    path = os.environ.get("CABLEBOT_FUZZ_TALLY")
    if path:
        with open(path, "a", encoding="utf-8") as f:
            f.write(json.dumps({"args": [a[:80] for a in outcome.args], "kind": outcome.kind, "code": outcome.code,
                                "seconds": round(outcome.seconds, 2)}, ensure_ascii=True) + "\n")


def summary(path: str) -> str:
    """The counts of a tally file: inputs, clean exits (0), clean errors (2, one line), and the rest by kind."""
    rows = [json.loads(line) for line in Path(path).read_text(encoding="utf-8").splitlines() if line]
    kinds = Counter(r["kind"] for r in rows)
    ok = sum(1 for r in rows if r["kind"] == "clean" and r["code"] == 0)
    slowest = max((r["seconds"] for r in rows), default=0.0)
    return (f"{len(rows)} inputs: {kinds['clean'] - ok} clean errors (exit 2, one line), {ok} clean exits (0), "
            f"{kinds['traceback']} tracebacks, {kinds['hang']} hangs, {kinds['memory']} memory blow-ups, "
            f"{kinds['messy']} messy; slowest {slowest:.1f} s")


if __name__ == "__main__":
    print(summary(sys.argv[1]))
