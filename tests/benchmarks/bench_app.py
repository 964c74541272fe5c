"""Frame rate of the headless app while an obstacle is dragged in paper-fig7 (docs/design.md §5).

Obstacle ``a`` is dragged in a loop up over ``b``, right across the rays of ``b`` and ``g`` and
back, one mouse move per frame, through the app's own event handling.  Measured: frames per
second (uncapped, and capped at 60 like the window), workspace-list updates per second (a
recompute result arriving, §III-H), and the recompute time, for each place the recompute can
run: a worker process (the app's default), a worker thread (shares the interpreter lock with
the drawing), or synchronously inside the frame.

Run: ``python -m tests.benchmarks.bench_app``; ``--cluttered`` instead measures the level
``cluttered-20`` (issue 12) in fresh processes: time to the first frame, to the full workspace
list, and, while an obstacle is dragged, how often the cables' own workspace is updated.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from typing import Any

os.environ["SDL_VIDEODRIVER"] = "dummy"

from cablebot.core.level import load_level  # noqa: E402
from cablebot.sandbox.app.script import _mouse  # noqa: E402
from cablebot.sandbox.app.window import App  # noqa: E402

from ._results import machine, note, table, write_section  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PATH = [(35.0, 125.0), (35.0, 170.0), (150.0, 170.0), (35.0, 170.0)]
SPEED = 90.0  # world units a second: a brisk drag


def _positions(frames: int, fps: float) -> list[tuple[float, float]]:
    """The rep's target at each frame, walking the loop at ``SPEED``."""
    import math

    legs = list(zip(PATH[1:], PATH[2:] + PATH[1:2]))
    pts = [PATH[0], PATH[1]]
    while len(pts) < frames:
        for a, b in legs:
            n = max(1, round(math.dist(a, b) / (SPEED / fps)))
            pts += [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(1, n + 1)]
    return pts[:frames]


def run(mode: str, cap: bool, seconds: float = 4.0) -> dict[str, float]:
    app = App(load_level("paper-fig7"), headless=True, recompute=mode, physics=False)
    if mode == "process":  # let the worker start and import before timing
        app.model.move_obstacle("a", 0, 0.5)
        app.model.settle()
    pts = _positions(int(seconds * 60), 60.0)
    app.frame([_mouse(app, "mouse_down", tuple(round(v) for v in app.view.to_screen(pts[0])))])
    updates0, frame_times, recompute = app.model.updates, [], []
    t0 = time.perf_counter()
    for p in pts[1:]:
        t = time.perf_counter()
        before = app.model.updates
        app.frame([_mouse(app, "mouse_move", tuple(round(v) for v in app.view.to_screen(p)))])
        if app.model.updates != before and app.model.seconds is not None:
            recompute.append(app.model.seconds)
        frame_times.append(time.perf_counter() - t)
        if cap:
            app.pace()
        if time.perf_counter() - t0 > seconds:
            break
    wall = time.perf_counter() - t0
    frames = len(frame_times)
    updates = app.model.updates - updates0
    words = [str(w) for w in app.model.words()]
    app.close()
    return {"fps": frames / wall, "updates": updates / wall, "frame_ms": 1000 * statistics.median(frame_times),
            "p95_ms": 1000 * sorted(frame_times)[int(0.95 * (frames - 1))],
            "recompute_ms": 1000 * statistics.median(recompute) if recompute else float("nan"),
            "frames": frames, "words": " | ".join(words)}


def _load() -> str:
    try:
        return ", ".join(f"{v:.1f}" for v in os.getloadavg())
    except OSError:
        return "n/a"


def _drag(app: App, rep: tuple[float, float], seconds: float, cap: bool) -> dict[str, float]:
    """Drag from ``rep`` to and fro (12 units, a 2 s period) for ``seconds``: frame rate, frame
    times and how often a new scene version's result is shown."""
    import math

    shown, versions, times, cpu = app.model.shown, 0, [], []
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        x = rep[0] + 12 * math.sin(2 * math.pi * (time.perf_counter() - t0) / 2.0)
        t, c = time.perf_counter(), time.process_time()
        app.frame([_mouse(app, "mouse_move", tuple(round(v) for v in app.view.to_screen((x, rep[1]))))])
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
        if app.model.shown != shown:
            shown, versions = app.model.shown, versions + 1
        if cap:
            app.pace()
    wall = time.perf_counter() - t0
    times.sort()
    cpu.sort()
    return {"fps": len(times) / wall, "own_updates": versions / wall,
            "frame_ms": 1000 * statistics.median(times), "p95_ms": 1000 * times[int(0.95 * (len(times) - 1))],
            "cpu_ms": 1000 * statistics.median(cpu), "cpu_p95_ms": 1000 * cpu[int(0.95 * (len(cpu) - 1))]}


def cluttered_child(seconds: float = 4.0) -> None:
    """One fresh process: open cluttered-20, wait for the full list, then drag ``o19`` to and fro,
    first at the window's 60 FPS cap, then uncapped (as fast as frames go)."""
    c0, w0 = time.process_time(), time.perf_counter()
    app = App(load_level("cluttered-20"), headless=True, recompute="process", physics=False)
    app.frame([])
    first = {"first_wall": time.perf_counter() - w0, "first_cpu": time.process_time() - c0}
    while app.model.pending:
        app.frame([])
        app.pace()
    first["complete_wall"] = time.perf_counter() - w0
    rep = app.model.env.obstacle("o19").rep
    app.frame([_mouse(app, "mouse_down", tuple(round(v) for v in app.view.to_screen(rep)))])
    capped = _drag(app, rep, seconds, cap=True)
    free = {f"free_{k}": v for k, v in _drag(app, rep, seconds, cap=False).items()}
    app.close()
    print(json.dumps({**first, **capped, **free, "load": os.getloadavg()[0]}), flush=True)


KEYS = [("first_wall", "first frame s (wall)"), ("first_cpu", "first frame s (CPU)"),
        ("complete_wall", "full list s (wall)"), ("fps", "FPS while dragging (cap 60)"),
        ("frame_ms", "median frame ms (cap 60)"), ("p95_ms", "p95 frame ms (cap 60)"),
        ("cpu_ms", "median frame CPU ms (cap 60)"), ("cpu_p95_ms", "p95 frame CPU ms (cap 60)"),
        ("own_updates", "cables' workspace updates/s while dragging (cap 60)"),
        ("free_fps", "FPS while dragging (uncapped)"), ("free_frame_ms", "median frame ms (uncapped)"),
        ("free_p95_ms", "p95 frame ms (uncapped)"), ("free_cpu_ms", "median frame CPU ms (uncapped)"),
        ("free_cpu_p95_ms", "p95 frame CPU ms (uncapped)"),
        ("free_own_updates", "cables' workspace updates/s (uncapped)")]


def _scratch(prefix: str) -> str:
    """A temporary folder, removed when this process exits."""
    import atexit
    import shutil
    import tempfile

    path = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def _package_env(root: str) -> dict[str, str]:
    """An environment whose ``cablebot`` package is the code under ``root`` (a folder of
    symbolic links put first on ``PYTHONPATH``): both sides of a comparison import alike."""
    pkg = os.path.join(_scratch("cablebot-pkg-"), "cablebot")
    os.makedirs(pkg)
    for name in ("core", "sandbox", "levels"):
        os.symlink(os.path.join(root, name), os.path.join(pkg, name))
    return {**os.environ, "PYTHONPATH": os.path.dirname(pkg)}


def _code_at(rev: str) -> dict[str, str]:
    """The environment of the repository's code at ``rev`` (a git archive in a temporary
    folder), to measure old against new."""
    root = _scratch("cablebot-")
    archive = subprocess.run(["git", "-C", REPO, "archive", rev], capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", root], input=archive, check=True)
    return _package_env(root)


def _child(env: dict[str, str] | None) -> dict[str, float]:
    out = subprocess.run([sys.executable, "-m", "tests.benchmarks.bench_app", "--cluttered-child"],
                         capture_output=True, text=True, timeout=300, env=env).stdout
    result: dict[str, float] = json.loads(out.strip().splitlines()[-1])
    return result


def _cells(results: list[dict[str, float]], key: str) -> list[Any]:
    vals = [r[key] for r in results]
    return [round(statistics.median(vals), 3), f"{min(vals):.3g}-{max(vals):.3g}"]


def cluttered(runs: int = 3, against: str | None = None) -> None:
    """``runs`` fresh processes of this code; with ``against``, as many of the code at that git
    revision, alternating (old, new, new, old, ...) so both see the same load."""
    old_env = _code_at(against) if against else None
    new_env = _package_env(REPO) if against else None
    results: list[dict[str, float]] = []
    old: list[dict[str, float]] = []
    for k in range(runs):
        # ABBA order: neither code always runs right after the other's (its worker exiting)
        for which in (("old", "new") if k % 2 == 0 else ("new", "old")) if old_env else ("new",):
            if which == "old":
                old.append(_child(old_env))
                print(against, old[-1], flush=True)
            else:
                results.append(_child(new_env))
                print("this code", results[-1], flush=True)
            time.sleep(1.0)  # let the last run's worker process go
    header = ["measure", "median", "spread"]
    if against:
        header = ["measure", "this code: median", "spread", f"{against}: median", "spread"]
    rows = [[label, *_cells(results, k), *(_cells(old, k) if old else [])] for k, label in KEYS]
    loads = [r["load"] for r in results + old]
    body = (
        "## cluttered-20 in the app (issue 12)\n\n"
        "Command: `python -m tests.benchmarks.bench_app --cluttered"
        + (f" --against {against}" if against else "") + "` (" + machine() + ", 2 shared cores). "
        f"Headless app, recompute in the streaming worker process, {runs} fresh processes (medians, "
        "min-max spread)" + (f", alternating (ABBA) with {runs} of the code at `{against}`" if against else "")
        + ". First frame: from constructing the app (level loaded) to the first drawn frame, "
        "which holds the cables' own workspace; full list: until all valid workspaces have streamed in. "
        "Then obstacle o19 is dragged to and fro (one mouse move a frame) for 4 s at the 60 FPS cap, "
        "then 4 s uncapped; an update is a new scene version's result shown. Goals: first frame <= 1 s, "
        "60 FPS, >= 10 updates/s. Load average (1 min) at the end of each run: "
        + f"{min(loads):.1f}-{max(loads):.1f}\n\n"
        + table(header, rows)
    )
    write_section("app-cluttered", body)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--cluttered", action="store_true", help="cluttered-20 in fresh processes")
    parser.add_argument("--cluttered-child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--against", metavar="REV", help="with --cluttered: also measure the code at "
                        "this git revision, alternating with this code")
    parser.add_argument("--runs", type=int, default=3, help="fresh processes per code (default 3)")
    args = parser.parse_args()
    if args.cluttered_child:
        cluttered_child()
        return
    if args.cluttered:
        cluttered(args.runs, args.against)
        return
    rows = []
    for mode in ("process", "thread", "sync"):
        for cap in (True, False):
            r = run(mode, cap)
            rows.append([mode, "60" if cap else "none", r["fps"], r["updates"],
                         r["frame_ms"], r["p95_ms"], r["recompute_ms"], r["frames"]])
            note([*rows[-1], r["words"]])
    body = (
        "Command: `python -m tests.benchmarks.bench_app` (" + machine() + ", 2 shared cores)\n\n"
        "Headless app, paper-fig7, obstacle `a` dragged in a loop across the rays of `b` and `g` "
        "(one mouse move a frame, 90 units/s). Goal: 60 FPS with the workspace list updating "
        ">= 20 times a second. Load average while measuring: " + _load() + "\n\n"
        + table(["recompute", "fps cap", "FPS", "workspace updates/s", "median frame ms", "p95 frame ms",
                 "median recompute ms", "frames"], rows)
    )
    write_section("app", body)


if __name__ == "__main__":
    main()
