"""Frame cost of scenario playback and of the drag what-if panel in the headless app (§IV-C).

Measured in fresh processes, three runs each (medians, and the spread of the medians):

* playback of all paper-fig10 scenarios through the app (``m``, then frames at 60 simulated
  frames a second to the end): median and p95 frame time, CPU time per frame; planner-only
  cables against physics-pushed chains;
* a drag of obstacle ``a`` over the rays of ``b`` and ``g`` and back (paper-fig10, sync
  recompute so the frame holds all the work), with the what-if panel against without it (today's
  code before the panel): the panel's cost per frame.

Run: ``cablebot bench scenario_play`` (``--write`` records the table in RESULTS.md)
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time

from ._results import machine, note, table, write_section

RUNS = 3
DRAG = [(35.0, 125.0), (35.0, 150.0), (145.0, 150.0), (35.0, 150.0)]


def _frames(app, events_for_frame, frames: int) -> tuple[list[float], list[float]]:
    walls, cpus = [], []
    for k in range(frames):
        t, c = time.perf_counter(), time.process_time()
        app.frame(events_for_frame(k))
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return walls, cpus


def _playback(physics: bool) -> dict[str, float]:
    from cablebot.core.level import load_level
    from cablebot.sandbox.app.script import _key
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig10"), headless=True, recompute="sync", physics=physics)
    app.frame([_key(app, {"key": "m"})])
    frames = round(app.model.scenario.duration * 60)
    walls, cpus = _frames(app, lambda k: [], frames)
    app.close()
    return _summary(walls, cpus)


def _drag(whatif: bool) -> dict[str, float]:
    from cablebot.core.level import load_level
    from cablebot.sandbox.app.script import _mouse
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig10"), headless=True, recompute="sync", physics=False)
    if not whatif:
        app.model.start_drag_whatif = lambda oid: None  # type: ignore[method-assign]
    pts = []
    for a, b in zip(DRAG, DRAG[1:]):
        pts += [(a[0] + (b[0] - a[0]) * k / 40, a[1] + (b[1] - a[1]) * k / 40) for k in range(1, 41)]
    screen = [tuple(round(v) for v in app.view.to_screen(p)) for p in [DRAG[0], *pts]]
    app.frame([_mouse(app, "mouse_down", screen[0])])
    walls, cpus = _frames(app, lambda k: [_mouse(app, "mouse_move", screen[k + 1])], len(pts))
    app.close()
    return _summary(walls, cpus)


def _summary(walls: list[float], cpus: list[float]) -> dict[str, float]:
    return {"median_ms": 1000 * statistics.median(walls),
            "p95_ms": 1000 * sorted(walls)[int(0.95 * (len(walls) - 1))],
            "cpu_ms": 1000 * statistics.median(cpus), "frames": len(walls)}


CASES = {
    "playback, planner": lambda: _playback(False),
    "playback, physics": lambda: _playback(True),
    "drag, no what-if": lambda: _drag(False),
    "drag, what-if panel": lambda: _drag(True),
}


def _fresh(case: str) -> dict[str, float]:
    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    out = subprocess.run([sys.executable, "-m", "tests.benchmarks.bench_scenario_play", "--one", case],
                         capture_output=True, text=True, env=env, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _load() -> str:
    try:
        return ", ".join(f"{v:.1f}" for v in os.getloadavg())
    except OSError:
        return "n/a"


def main() -> None:
    rows, medians = [], {}
    for case in CASES:
        runs = [_fresh(case) for _ in range(RUNS)]
        med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
        spread = max(r["median_ms"] for r in runs) - min(r["median_ms"] for r in runs)
        medians[case] = med
        rows.append([case, med["median_ms"], spread, med["p95_ms"], med["cpu_ms"], int(med["frames"])])
        note(rows[-1])
    ratio = medians["drag, what-if panel"]["cpu_ms"] / medians["drag, no what-if"]["cpu_ms"]
    phys = medians["playback, physics"]["cpu_ms"] / medians["playback, planner"]["cpu_ms"]
    body = (
        "## Scenario playback and the drag what-if panel: cost a frame\n\n"
        "Command: `cablebot bench scenario_play --write` (" + machine() + ", 2 shared "
        f"cores; {RUNS} fresh processes a case, medians)\n\n"
        "Headless app, paper-fig10, uncapped frames. Playback: all three scenarios to the end "
        "(`m`). Drag: `a` over the rays of `b` and `g` and back, sync recompute. Load average "
        f"while measuring: {_load()} (wall times include other processes' work: read the CPU "
        "column).\n\n"
        + table(["case", "median frame ms", "spread of medians ms", "p95 frame ms", "median CPU ms",
                 "frames"], rows)
        + f"\n\nCPU per frame, what-if panel / no panel: {ratio:.3g}; physics / planner playback: "
        f"{phys:.3g}."
    )
    write_section("scenario-play", body)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--one":
        os.environ["SDL_VIDEODRIVER"] = "dummy"
        print(json.dumps(CASES[sys.argv[2]]()))
    else:
        main()
