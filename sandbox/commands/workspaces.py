"""``cablebot workspaces``: every valid workspace, the one from the cables, or those covering tasks (§III-IV)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from cablebot.core import (
    BestReport,
    Boundary,
    Environment,
    Level,
    Ranked,
    boundary_from_cables,
    cable_wraps,
    check_anchors,
    covering,
    limit_hint,
    require_limit,
)

from ._budget import add_budget_args, best_of_level, enumerate_level
from ._common import UsageError, add_level_arg, bounded_number, open_level, positive_number, print_json, rounded


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "workspaces",
        help="valid workspaces of a level, largest first",
        description="Every valid workspace boundary whose length is at most L (Alg. 1 and 2, "
        "paper section III), sorted by area, largest first. Path i runs from anchor i to anchor "
        "i+1; its word is its h-signature.",
    )
    add_level_arg(p)
    p.add_argument("--limit", type=positive_number("a length"), metavar="L",
                   help="boundary length limit (default: the level's \"limit\")")
    p.add_argument("--from-cables", action="store_true",
                   help="only the workspace of the level's initial cables (section IV-A)")
    p.add_argument("--cover-tasks", action="store_true",
                   help="only the workspaces enclosing every task point (section IV-B)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    add_budget_args(p, best=True)
    from ._loads import add_load_args

    add_load_args(p)  # with a load, limits or friction: each workspace's wrench-feasible part (issue 25)
    p.add_argument("--step", type=bounded_number(0.01, 1e6), default=2.0, metavar="H",
                   help="with a load: the wrench-feasible map's cell size before refinement (default 2)")
    p.set_defaults(run=run)


def find(level: Level, args: argparse.Namespace) -> list[Boundary]:
    """The workspaces the options ask for (raises :class:`UsageError` for impossible requests).

    ``args.complete`` is set to whether the list is all of them (False when the budget stopped it).
    """
    args.complete = True
    check_anchors(level.anchors)
    if args.best is not None and args.from_cables:
        raise UsageError("--best and --from-cables ask for different things: the cables' workspace is one")
    if args.cover_tasks and not level.tasks:
        raise UsageError(f"level {level.name!r} has no task points: --cover-tasks needs them")
    if args.best is not None:
        objective = "cover-tasks" if args.cover_tasks else "area"
        env = level.environment

        def line(r: BestReport) -> list[dict[str, Any]]:
            return [{"rank": _rank(r, x), **entry_json(x.boundary, env)} for x in r.new]

        best = best_of_level(level, args.limit, args, "workspaces", objective, line if args.stream else None)
        args.complete, args.report = best.complete, best.report
        return [x.boundary for x in best.best]
    if args.from_cables:
        if not level.cables or level.robot is None:
            raise UsageError(f"level {level.name!r} has no cables: --from-cables needs a robot and a cable per anchor")
        found = [boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)]
    else:
        tasks = level.tasks if args.cover_tasks else ()

        def print_new(bs: list[Boundary]) -> None:
            for b in covering(bs, tasks):
                print(json.dumps(entry_json(b, level.environment)), flush=True)

        run = enumerate_level(level, args.limit, args, "workspaces", print_new if args.stream else None)
        found, args.complete = run.workspaces, run.complete
    if args.cover_tasks:
        found = covering(found, level.tasks)
    return found


def _rank(r: BestReport, x: Ranked) -> int:
    """1-based place of ``x`` among the best so far of report ``r``."""
    return 1 + next(i for i, y in enumerate(r.best) if y is x)


def entry_json(b: Boundary, env: Environment | None = None) -> dict[str, Any]:
    """One workspace in the JSON schema of the issue: words, length, area, paths, boundary; with
    ``env``, each path's wraps (the corners it bends round, issue 25)."""
    return {
        "words": [str(w) for w in b.words],
        "length": float(b.length),
        "area": float(b.area),
        "faces": list(b.faces),
        "connected": b.connected,
        "paths": [rounded(p.points) for p in b.paths],
        **({} if env is None else {"wraps": [cable_wraps(env, p.points).as_json() for p in b.paths]}),
        "boundary": rounded(b.ring),
    }


def as_json(boundaries: list[Boundary], complete: bool = True, report: BestReport | None = None,
            env: Environment | None = None) -> dict[str, Any]:
    """The JSON schema of the issue: words, length, area, paths, boundary; ``complete`` is False
    when a budget stopped the enumeration (the list is then a part of the valid workspaces).
    With ``--best`` also the ``bound`` no other workspace exceeds and the ``gap`` to it; with ``env``
    each path's wraps."""
    out: dict[str, Any] = {"complete": complete}
    if report is not None:
        out.update(best_json(report))
    out["workspaces"] = [entry_json(b, env) for b in boundaries]
    return out


def best_json(r: BestReport) -> dict[str, Any]:
    """The search's standing: incumbent value, admissible bound, relative gap, why it stopped."""
    return {"incumbent": r.best[0].value if r.best else None, "bound": float(r.bound), "gap": float(r.gap),
            "stopped": r.stopped, "considered_up_to_length": float(r.length), "convex_best": r.convex}


def _none_found(level: Level, args: argparse.Namespace) -> str:
    """Why the list is empty, with the length that would admit a workspace when the limit is the reason."""
    if not args.complete:
        return "no valid workspace found before the budget ran out (not complete)"
    if args.cover_tasks:
        return "no valid workspace covers every task"
    if args.from_cables:
        return "no valid workspace"
    lim = require_limit(level, args.limit)
    return f"no valid workspace within L = {lim:g}: {limit_hint(level.environment, level.anchors)}"


def feasible_maps(level: Level, found: list[Boundary], args: argparse.Namespace) -> list[Any] | None:
    """Each workspace's wrench-feasible map (``core.feasible``) under the load options, or None when the
    command line names no load, limits or friction.  A workspace whose cables cannot be tracked gets
    the reason (a string) instead of a map."""
    from ._loads import check_mu, limits_of, loaded

    if not loaded(args):
        return None
    from cablebot.core import HOLD, MOVE, CablebotError, WorkspaceMotion, wrench_feasible_map

    from ..progress import progress

    limits = limits_of(args)
    check_mu(level, args.mu)
    out: list[Any] = []
    for b in progress(found, total=len(found), desc="wrench-feasible maps", unit="workspace"):
        try:
            out.append(wrench_feasible_map(WorkspaceMotion.of(level.environment, b), limits, args.mu, step=args.step,
                                           mode=HOLD if args.hold else MOVE))
        except CablebotError as exc:
            out.append(f"no wrench-feasible map: {exc}")
    return out


def _print_maps(found: list[Boundary], maps: list[Any], args: argparse.Namespace) -> None:
    """``workspace #1: area 23,833; wrench-feasible 17,210 (72 %) +- 120`` per workspace, then the load
    and how the maps were sampled."""
    from cablebot.core import HOLD, MOVE

    from ._loads import area_line, limits_of, limits_text, sampling_text

    for i, (b, m) in enumerate(zip(found, maps), 1):
        print(f"workspace #{i}: area {b.area:,.0f}; {m}" if isinstance(m, str) else area_line(f"workspace #{i}", m))
    print(f"  {limits_text(limits_of(args), args.mu, HOLD if args.hold else MOVE)}")
    sample = next((m for m in maps if not isinstance(m, str)), None)
    if sample is not None:
        print(f"  {sampling_text(sample, samples=False)}")


def _with_maps(doc: dict[str, Any], maps: list[Any] | None, args: argparse.Namespace) -> dict[str, Any]:
    """The JSON document with each workspace's ``wrench`` map (or ``wrench_error``) and the ``load``."""
    if maps is None:
        return doc
    from cablebot.core import HOLD, MOVE

    from ._loads import limits_of, map_json

    limits = limits_of(args)
    hi = float(limits.t_max)  # type: ignore[arg-type]
    doc["load"] = {"force": list(limits.force), "tension_min": limits.t_min, "tension_max": hi if hi < float("inf")
                   else None, "mu": args.mu, "mode": HOLD if args.hold else MOVE}
    for entry, m in zip(doc["workspaces"], maps):
        entry.update({"wrench_error": m} if isinstance(m, str) else {"wrench": map_json(m)})
    return doc


def run(args: argparse.Namespace) -> int:
    level = open_level(args)
    args.report = None
    from ._loads import loaded

    if args.stream and loaded(args):
        raise UsageError("--stream prints workspaces as they are found; the load options map each one "
                         "afterwards: leave out --stream (or the load options)")
    found = find(level, args)
    maps = feasible_maps(level, found, args)
    if args.stream:
        if args.report is not None:
            print(json.dumps({"complete": args.complete, **best_json(args.report)}), flush=True)
        else:
            print(json.dumps({"complete": args.complete, "found": len(found)}), flush=True)
        return 0
    if args.json:
        print_json(_with_maps(as_json(found, args.complete, args.report, level.environment), maps, args))
        return 0
    if not found:
        print(_none_found(level, args))
        return 0
    print(f"{'#':>3}  {'area':>10}  {'length':>9}  words (path i: anchor i -> i+1)")
    for i, b in enumerate(found, 1):
        words = " | ".join(str(w) or "(empty)" for w in b.words)
        print(f"{i:>3}  {b.area:>10.1f}  {b.length:>9.2f}  {words}"
              + ("" if b.connected else f"   ({b.describe_area()})"))
    if args.report is not None:
        print(f"{'proven best' if args.complete else 'not complete'}: {args.report}")
    elif not args.complete:
        print(f"not complete: the budget stopped the search after {len(found)} workspaces")
    if maps is not None:
        _print_maps(found, maps, args)
    return 0
