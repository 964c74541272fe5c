"""``cablebot statics``: can the cables hold the robot, with tension limits, a load and friction (§III-B, §V-B)?

At a point (``--at``) the level's cables are moved there inside their own workspace (§V-B), each in its
class; the command prints whether they hold the load within the winch limits, the minimum 2-norm
tensions at the robot, the capacity margin, the corners each cable wraps and the winch-side tensions
(capstan friction, ``core.wraps``).  With ``--map`` it samples the whole workspace instead: its area
beside the wrench-feasible part, and a heat map of the capacity margin with ``-o``.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from cablebot.core import HOLD, MOVE, Level, Limits, WorkspaceMotion

from ..progress import wrote
from ._common import UsageError, add_level_arg, bounded_number, open_level, output_file, point_arg, print_json
from ._loads import (
    add_load_args,
    area_line,
    check_mu,
    limits_json,
    limits_of,
    limits_text,
    map_json,
    map_limits,
    sampling_text,
)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "statics",
        help="tensions, capacity margin and wraps of the cables holding a load; the wrench-feasible workspace",
        description="The level's cables moved to --at inside their own workspace (section V-B): can they "
        "hold the load (mass times gravity plus --force) with every winch tension in [--tension-min, "
        "--tension-max], with capstan friction --mu on the corners they wrap?  Prints the minimum "
        "2-norm tensions at the robot, the capacity margin (distance of the load to the edge of what "
        "the cables can pull, in force units), each cable's wraps and the winch-side tensions. "
        "--map samples the whole workspace instead (area, wrench-feasible area, heat map with -o).",
    )
    add_level_arg(p)
    p.add_argument("--at", type=point_arg, metavar="X,Y", help="the robot's point (default: the level's robot)")
    p.add_argument("--map", action="store_true", help="the wrench-feasible part of the whole workspace")
    p.add_argument("--workspace", type=int, metavar="K",
                   help="valid workspace #K of `cablebot workspaces LEVEL` (counts from 1; default: the "
                   "workspace of the level's cables)")
    p.add_argument("--step", type=bounded_number(0.01, 1e6), default=2.0, metavar="H",
                   help="--map: cell size in level units before refinement along the edge (default 2)")
    p.add_argument("-o", "--output", type=output_file, metavar="FILE.png", help="--map: write the heat map")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    add_load_args(p)
    p.set_defaults(run=run)


def workspace_of(level: Level, k: int | None) -> tuple[WorkspaceMotion, str, int | None]:
    """The chosen workspace's motion, how to name it, and its 0-based index (None: the cables' own)."""
    from cablebot.core import boundary_from_cables, level_workspaces

    from .tour import workspace_index

    if k is None and level.cables and level.robot is not None:
        b = boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)
        return WorkspaceMotion.of(level.environment, b), "the cables' workspace", None
    found = level_workspaces(level)
    if not found:
        raise UsageError(f"level {level.name!r} has no valid workspace within its limit")
    index = workspace_index(k if k is not None else 1, len(found)) or 0
    return WorkspaceMotion.of(level.environment, found[index]), f"workspace #{index + 1}", index


def run(args: argparse.Namespace) -> int:
    level = open_level(args)
    limits = limits_of(args)
    check_mu(level, args.mu)
    if args.output and not args.map:
        raise UsageError("-o writes the heat map of --map: add --map")
    motion, name, index = workspace_of(level, args.workspace)
    mode = HOLD if args.hold else MOVE
    if args.map:  # without a load, the window's map (unit winch limits), not a flat infinite one
        return _run_map(level, motion, name, index, map_limits(args), args, mode)
    at = args.at if args.at is not None else level.robot
    if at is None:
        raise UsageError(f"level {level.name!r} has no robot: give the point with --at X,Y")
    from cablebot.core import hold

    motion.require_inside("--at", at)
    h = hold(level.environment, at, motion.cables_at(at, fast=True), limits, args.mu, mode)
    if args.json:
        print_json({**h.as_json(), "workspace": index, "force": list(limits.force)})
    else:
        _print_hold(h, name, limits, args.mu)
    return 0


def _print_hold(h: Any, name: str, limits: Limits, mu: Any) -> None:
    print(f"point ({h.point[0]:g}, {h.point[1]:g}) in {name}; {limits_text(limits, mu, h.mode)}")
    margin = "inf" if math.isinf(h.capacity_margin) else f"{h.capacity_margin:.4g}"
    print(f"held: {'yes' if h.feasible else 'no: ' + h.reason}   capacity margin {margin}")
    print(f"{'cable':<6} {'word':<16} {'wrap':>7}  {'tension':>10}  {'winch hold':>21}  {'haul':>10}  wraps")
    for i, c in enumerate(h.cables, 1):
        t = "-" if c.tension is None else f"{c.tension:.4g}"
        rng = "-" if c.hold is None else f"[{c.hold[0]:.4g}, {c.hold[1]:.4g}]"
        haul = "-" if c.haul is None else f"{c.haul:.4g}"
        wraps = " ".join(f"{w.obstacle}#{w.corner + 1}({w.point[0]:g},{w.point[1]:g}) {math.degrees(w.angle):.1f}deg"
                         for w in c.wraps.wraps) or "-"
        print(f"b{i:<5} {c.word or '(empty)':<16} {math.degrees(c.wraps.wrap_angle):>6.1f}d  {t:>10}  {rng:>21}  "
              f"{haul:>10}  {wraps}")
    pairs = ", ".join(f"b{i + 1}-b{j + 1}" for i, j in h.crossings)
    print(f"cables crossing: {pairs or 'none'}")


def _run_map(level: Level, motion: WorkspaceMotion, name: str, index: int | None, limits: Limits,
             args: argparse.Namespace, mode: str) -> int:
    from cablebot.core import wrench_feasible_map

    m = wrench_feasible_map(motion, limits, args.mu, step=args.step, mode=mode)
    if args.output:
        from ._heatmap import write_heat_map

        wrote(write_heat_map(level, motion, m, index, args.output, limits_text(limits, args.mu, mode)))
    if args.json:
        print_json({"workspace": index, **map_json(m), "force": list(limits.force), "mode": mode,
                    **limits_json(limits, args.mu)})
        return 0
    print(area_line(name, m))
    print(f"  {limits_text(limits, args.mu, mode)}")
    print(f"  {sampling_text(m)}")
    return 0
