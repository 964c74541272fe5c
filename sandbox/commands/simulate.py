"""``cablebot simulate``: run the physics scene headless and print the final snapshot (docs/design.md §5).

Without options the robot is held at the level's position and the winches pull the cables
taut for --seconds; --scenario NAME moves the obstacles along that scenario (§IV-C)
over --seconds with the cables kept taut; --tour plans the level's tour (§VI) and lets
the winches drive the robot through it.  The same input gives the same output, byte for byte.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from cablebot.core import CablebotError

from ..progress import count
from ._common import UsageError, add_level_arg, open_level, print_json, rounded

DEFAULT_SECONDS = 3.0
SCENARIO_SPEED = 10.0
"""Default obstacle speed (units per second) when ``--scenario`` is given without --seconds."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="run the physics scene (chains and winches) and print the final state",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
    )
    add_level_arg(p)
    p.add_argument(
        "--seconds", type=float, default=None,
        help=f"settling time [{DEFAULT_SECONDS:g}], or the scenario's motion time "
        f"[the longest obstacle path at {SCENARIO_SPEED:g} units/s]; not with --tour",
    )
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--tour", action="store_true", help="drive the robot through the level's planned tour")
    mode.add_argument("--scenario", metavar="NAME", help="move the obstacles along this scenario of the level")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


MAX_SECONDS = 120.0
"""The longest settling time ``--seconds`` accepts."""


def _travel(scenario: Any) -> float:
    """Length of the longest obstacle path of a scenario (waypoint offsets from the origin)."""
    longest = 0.0
    for waypoints in scenario.moves.values():
        pts = [(0.0, 0.0), *waypoints]
        longest = max(longest, sum(math.dist(a, b) for a, b in zip(pts, pts[1:], strict=False)))
    return longest


def _seconds(args: argparse.Namespace) -> float:
    if args.seconds is None:
        return DEFAULT_SECONDS
    if not args.seconds > 0 or args.seconds > MAX_SECONDS:
        raise UsageError(f"--seconds must be in (0, {MAX_SECONDS:g}], got {args.seconds:g} (each simulated second "
                         "runs hundreds of physics steps; the bound is cablebot.sandbox.commands.simulate.MAX_SECONDS)")
    return float(args.seconds)


def run(args: argparse.Namespace) -> int:
    from cablebot.sandbox.physics import scene as physics
    level = open_level(args)
    if args.tour and args.seconds is not None:
        raise UsageError("--seconds does not apply to --tour (the tour's timing is planned)")
    seconds = _seconds(args)
    config = physics.PhysicsConfig()
    errors: tuple[float, ...] = ()
    if args.tour:
        from cablebot.core import plan_tour
        from cablebot.sandbox.physics.winch import drive_from_plan

        if level.robot is None:
            raise CablebotError(f"level {level.name!r} has no robot position")
        drive = drive_from_plan(plan_tour(level), config.radius)
        layouts = physics.initial_layouts(level, config, drive.cables)
        scene = physics.Scene(level.environment, level.anchors, level.robot, layouts, config, pinned=False)
        result = physics.run_drive(scene, drive)
        errors = result.leg_errors
    elif args.scenario is not None:
        scenario = {s.name: s for s in level.scenarios}.get(args.scenario)
        if scenario is None:
            names = ", ".join(s.name for s in level.scenarios) or "none"
            raise UsageError(f"level {level.name!r} has no scenario {args.scenario!r} (it has: {names})")
        _require_cables(level)
        if args.seconds is None:
            seconds = max(1.0, _travel(scenario) / SCENARIO_SPEED)
        scene = physics.Scene.from_level(level, config, moving=sorted(scenario.moves))
        result = physics.run_scenario(scene, scenario, seconds)
    else:
        _require_cables(level)
        scene = physics.Scene.from_level(level, config)
        result = physics.settle(scene, seconds)
    out = _report(result, errors)
    if args.json:
        print_json(out)
    else:
        _print_text(level.name, out)
    return 0


def _require_cables(level: Any) -> None:
    if level.robot is None or not level.cables:
        raise UsageError(f"level {level.name!r} has no robot and cables to simulate (try --tour)")


def _report(result: Any, errors: tuple[float, ...]) -> dict[str, Any]:
    snap = result.snapshot
    out: dict[str, Any] = {
        "robot": rounded([snap.robot])[0],
        "cables": [
            {"points": rounded(c.points), "word": w, "length": float(c.length)}
            for c, w in zip(snap.cables, result.words, strict=True)
        ],
        "max_penetration": float(snap.max_penetration),
        "seconds": float(snap.time),
    }
    if errors:
        out["tracking_errors"] = [float(e) for e in errors]
    return out


def _print_text(name: str, out: dict[str, Any]) -> None:
    x, y = out["robot"]
    print(f"{name}: {out['seconds']:g} s simulated, robot at ({x:g}, {y:g})")
    for i, c in enumerate(out["cables"]):
        word = c["word"] or "(empty)"
        print(f"  cable {i + 1}: length {c['length']:.2f}, {count(len(c['points']) - 2, 'joint')}, word {word}")
    print(f"  max penetration {out['max_penetration']:.4f}")
    if "tracking_errors" in out:
        print("  tracking error at leg ends: " + ", ".join(f"{e:.3f}" for e in out["tracking_errors"]))
