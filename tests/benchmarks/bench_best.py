"""The best workspace without listing them all (issue 24): goals and the growth grid.

``python -m tests.benchmarks.bench_best`` runs, each in fresh processes (CPU = ``time.process_time``,
wall beside it, peak RSS of the whole process):

* the goals: ``--best 1`` proven on ``random_environment(n, seed)`` of tests/scenes.py with four
  corner winches and L = slack x room perimeter P, for 10 obstacles at 1.5P, 20 at 1.5P, 40 at
  1.25P, by area and covering three task points (:func:`scene_tasks`), seeds 0-2, medians;
* the growth grid (obstacles x slack): ``--best 1``, ``--best 10`` and the full list side by side,
  with the bound's gap where a run stops at its budget.

``--cell N SLACK SEED MODE`` is one child run (MODE: ``best1``, ``best10``, ``cover1``, ``full``, or
``first``: when the stream's first workspace came, and what the run had at its end).

``--first-vs ROOT`` measures the first incumbent on the goal cells, by area, in this checkout and in
ROOT, a checkout of earlier code (its ``.ci/mypy-root`` and tree first on ``PYTHONPATH``), each run in a
fresh process, the two alternating.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

from tests.benchmarks._fresh_process import peak_rss_mb, run_fresh
from tests.benchmarks._results import machine, note, table, write_section

SEEDS = (0, 1, 2)
GOALS = ((10, 1.5, 0.5), (20, 1.5, 5.0), (40, 1.25, 10.0))
GRID_N = (5, 10, 20, 40)
GRID_SLACK = (1.05, 1.1, 1.25, 1.5)
BUDGET = 30.0
"""Wall-clock budget of one child run (seconds); a run it stops reports its gap."""


def scene_tasks(env: object, seed: int) -> list[tuple[float, float]]:
    """Three task points near three corners (the first free point of a small grid round each)."""
    s = env.width  # type: ignore[attr-defined]
    out = []
    for fx, fy in ((0.1, 0.1), (0.9, 0.1), (0.9, 0.9)):
        for r in range(0, 40):
            p = (round(fx * s) + 0.5 + (r % 7 - 3) * 3, round(fy * s) + 0.5 + (r // 7 - 3) * 3)
            if env.contains_free(p):  # type: ignore[attr-defined]
                out.append(p)
                break
    return out


def cell(n: int, slack: float, seed: int, mode: str) -> None:
    """Child process: one scene, one mode; a JSON line."""
    from cablebot.core.best import SearchBudget, best_workspaces_in
    from cablebot.core.enumeration import Budget, enumerate_workspaces
    from tests.scenes import random_environment

    env = random_environment(n, seed)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    limit = slack * 4 * s
    before = peak_rss_mb()
    c, w = time.process_time(), time.perf_counter()
    if mode == "first":
        from cablebot.core.best import stream_best

        first, last = None, None
        for last in stream_best(env, anchors, limit, 1, budget=SearchBudget(BUDGET, 3000), interval=0.05):
            if first is None and last.best:
                first = {"first_cpu": time.process_time() - c, "first_wall": time.perf_counter() - w,
                         "first_value": last.best[0].value}
        assert last is not None
        out = {"complete": last.complete, "value": last.best[0].value if last.best else None, "gap": last.gap,
               "stopped": last.stopped, **(first or {"first_cpu": None, "first_wall": None, "first_value": None})}
    elif mode == "full":
        run = enumerate_workspaces(env, anchors, limit, budget=Budget(seconds=BUDGET))
        out = {"complete": run.complete, "value": run.workspaces[0].area if run.workspaces else None,
               "found": len(run.workspaces), "gap": None}
    else:
        k = 10 if mode == "best10" else 1
        tasks = scene_tasks(env, seed) if mode == "cover1" else ()
        r = best_workspaces_in(env, anchors, limit, k, objective="cover-tasks" if tasks else "area", tasks=tasks,
                               budget=SearchBudget(BUDGET, 3000))
        out = {"complete": r.complete, "value": r.best[0].value if r.best else None, "found": len(r.best),
               "gap": r.gap, "bound": r.bound, "stopped": r.report.stopped,
               "upto": r.report.length / (4 * s), "classes": list(r.report.classes)}
    out.update(cpu=time.process_time() - c, wall=time.perf_counter() - w, rss=peak_rss_mb(), rss_before=before)
    print(json.dumps(out), flush=True)


def _runs(n: int, slack: float, mode: str) -> list[dict[str, object]]:
    runs = []
    for seed in SEEDS:
        got = run_fresh("tests.benchmarks.bench_best", ["--cell", str(n), str(slack), str(seed), mode], 1)[0]
        note({"n": n, "slack": slack, "seed": seed, "mode": mode, **{k: v for k, v in got.items() if k != "classes"}})
        runs.append(got)
    return runs


def _med(runs: list[dict[str, object]], key: str) -> float:
    return statistics.median(float(r[key]) for r in runs)  # type: ignore[arg-type]


def _spread(runs: list[dict[str, object]], key: str) -> str:
    vals = [float(r[key]) for r in runs]  # type: ignore[arg-type]
    return f"{min(vals):.3g}-{max(vals):.3g}"


def _done(runs: list[dict[str, object]]) -> str:
    return f"{sum(bool(r['complete']) for r in runs)}/{len(runs)}"


def _gaps(runs: list[dict[str, object]]) -> str:
    gaps = [f"{100 * float(r['gap']):.0f} %" for r in runs if not r["complete"] and r.get("gap") is not None]  # type: ignore[arg-type]
    return ", ".join(gaps) or "-"


def goals() -> str:
    rows = []
    for n, slack, goal in GOALS:
        for mode in ("best1", "cover1"):
            runs = _runs(n, slack, mode)
            cpu = _med(runs, "cpu")
            proven = all(r["complete"] for r in runs)
            rows.append([n, slack, "area" if mode == "best1" else "cover-tasks", goal, round(cpu, 3),
                         _spread(runs, "cpu"), round(_med(runs, "wall"), 3), _done(runs),
                         round(max(float(r["rss"]) for r in runs), 1), _gaps(runs),  # type: ignore[arg-type]
                         "yes" if proven and cpu <= goal else "no"])
    return table(["obstacles", "L / P", "objective", "goal CPU s", "CPU s (median)", "CPU spread", "wall s",
                  "proven", "peak RSS MB", "gap where stopped", "met"], rows)


def grid(cells: list[tuple[int, float]] | None = None) -> str:
    rows = []
    for n in GRID_N:
        for slack in GRID_SLACK:
            if cells is not None and (n, slack) not in cells:
                continue
            row: list[object] = [n, slack]
            for mode in ("best1", "best10", "full"):
                runs = _runs(n, slack, mode)
                row += [round(_med(runs, "cpu"), 3), _done(runs)]
                if mode != "full":
                    row.append(_gaps(runs))
            rows.append(row)
    return table(["obstacles", "L / P", "--best 1 CPU s", "proven", "gap where stopped", "--best 10 CPU s",
                  "proven", "gap where stopped", "full list CPU s", "complete"], rows)


def _child(root: str | None, n: int, slack: float, seed: int) -> dict[str, object]:
    """One ``first`` child, in this checkout (``root`` None) or in the checkout ``root``."""
    import subprocess

    env = {**os.environ, "PYTHONHASHSEED": "0"}
    cwd = None
    if root is not None:
        env["PYTHONPATH"] = os.pathsep.join([os.path.join(root, ".ci", "mypy-root"), root])
        cwd = root
    proc = subprocess.run([sys.executable, "-m", "tests.benchmarks.bench_best", "--cell", str(n), str(slack), str(seed),
                           "first"], capture_output=True, text=True, env=env, cwd=cwd, timeout=600, check=True)
    got: dict[str, object] = json.loads(proc.stdout.strip().splitlines()[-1])
    return got


def first_vs(root: str) -> str:
    """The first incumbent and the end of a 30 s run, earlier code (``root``) beside this checkout."""
    rows = []
    for n, slack, _ in GOALS:
        for seed in SEEDS:
            prev, cur = _child(root, n, slack, seed), _child(None, n, slack, seed)
            note({"n": n, "slack": slack, "seed": seed, "previous": prev, "current": cur})

            def first(r: dict[str, object]) -> str:
                return "none" if r["first_cpu"] is None else \
                    f"{float(r['first_cpu']):.2f} s CPU ({float(r['first_wall']):.2f} wall): {r['first_value']}"  # type: ignore[arg-type]

            def end(r: dict[str, object]) -> str:
                return "proven" if r["complete"] else f"{r['value']}, gap {100 * float(r['gap']):.0f} %"  # type: ignore[arg-type]

            rows.append([n, slack, seed, first(prev), first(cur), end(prev), end(cur)])
    return table(["obstacles", "L / P", "seed", "first workspace, previous", "first workspace, now",
                  "at the end (30 s), previous", "at the end (30 s), now"], rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cell", nargs=4, metavar=("N", "SLACK", "SEED", "MODE"))
    parser.add_argument("--cells", nargs="*", metavar="N:SLACK", help="only these grid cells")
    parser.add_argument("--no-goals", action="store_true")
    parser.add_argument("--first-vs", metavar="ROOT", help="a checkout of earlier code to compare with")
    args = parser.parse_args()
    if args.first_vs:
        head = (f"`python -m tests.benchmarks.bench_best --first-vs ROOT` ({machine()}; load average "
                f"{os.getloadavg()[0]:.1f} at the start): the goal cells by area, seeds {list(SEEDS)}, each run a "
                f"fresh process with a {BUDGET:g} s budget, ROOT's code and this checkout's alternating.\n\n")
        write_section("best-first", "## The first workspace of a best-first run (issue 24)\n\n" + head
                      + first_vs(args.first_vs))
        return
    if args.cell:
        n, slack, seed, mode = args.cell
        cell(int(n), float(slack), int(seed), mode)
        return
    cells = [(int(c.split(":")[0]), float(c.split(":")[1])) for c in args.cells] if args.cells else None
    head = (f"`python -m tests.benchmarks.bench_best` ({machine()}; a shared 2-core machine, load average "
            f"{os.getloadavg()[0]:.1f} at the start). `random_environment(n, seed)` of tests/scenes.py, four corner "
            f"winches, L = slack x room perimeter P, seeds {list(SEEDS)}, every run in a fresh process with a "
            f"{BUDGET:g} s wall-clock budget (a run it stops is not proven; its gap is (bound - best) / bound). "
            "CPU = time.process_time; medians over the seeds, spread = min-max.\n\n")
    body = head
    if not args.no_goals:
        body += "Goals (`--best 1` proven):\n\n" + goals() + "\n\n"
    body += "Growth: `--best 1`, `--best 10` and the full list side by side:\n\n" + grid(cells) + "\n"
    print(body)
    write_section("best", "## The best workspace without listing them all (issue 24)\n\n" + body)


if __name__ == "__main__":
    sys.exit(main())
