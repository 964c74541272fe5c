"""``cablebot expect``: workspaces under moving obstacles and their expected area (§IV-C)."""

from __future__ import annotations

import argparse
from typing import Any

from cablebot.core import Configuration, Expectation, Level, expectations, level_expectations
from cablebot.sandbox.model.scenarios import cable_length_sums

from ..progress import count, wrote
from ._budget import add_budget_args, enumerate_level
from ._common import UsageError, add_level_arg, bounded_number, open_level, print_json, rounded


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "expect",
        help="deformed workspaces, expected area and maximum cable lengths under the level's scenarios",
        description="For each boundary (the level's cables' workspace, or with --limit every valid "
        "workspace up to that length) and each potential obstacle configuration: the stages of "
        "the motion, the revised words, the new area and the maximum cable lengths; then the "
        "expected area and the boundary with the largest expectation (paper §IV-C).",
    )
    add_level_arg(p)
    p.add_argument("--limit", type=bounded_number(1e-9, 1e12), metavar="L",
                   help="evaluate every valid workspace up to total length L instead of the cables' one "
                   "(levels without cables use their own limit)")
    p.add_argument("--top", type=int, default=0, metavar="K",
                   help="show only the K boundaries with the largest expectation (default: all)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--gif", metavar="FILE", help="also write the scenario playback of the best "
                   "boundary as an animated GIF (stages announced, words revised, areas, expectation)")
    add_budget_args(p)
    p.set_defaults(run=run)


def _config_json(c: Configuration) -> dict[str, Any]:
    d: dict[str, Any] = {
        "name": c.name,
        "words": [str(w) for w in c.words],
        "area": float(c.area),
        "faces": list(c.boundary.faces),
        "connected": c.boundary.connected,
        "length": float(c.boundary.length),
        "cable_lengths": [float(x) for x in c.cable_lengths],
        "ring": rounded(c.boundary.ring),
    }
    if c.probability is not None:
        d["probability"] = c.probability
        d["stages"] = [str(s) for s in c.stages]
        d["history"] = [[str(w) for w in row] for row in c.history]
    return d


def _sums_json(e: Expectation) -> dict[str, Any] | None:
    """Both "max cable length" totals of §IV-C-4, each under a name that says what it sums."""
    if not e.max_cable_lengths:
        return None
    s = cable_length_sums(e)
    return {"per_configuration": {n: float(v) for n, v in s.per_configuration},
            "largest_configuration": s.largest_configuration,
            "largest_configuration_sum": float(s.largest_configuration_sum),
            "sum_of_cable_maxima": float(s.sum_of_cable_maxima)}


def _json(ranked: list[Expectation], source: str, complete: bool = True) -> dict[str, Any]:
    return {
        "source": source,
        "complete": complete,
        "boundaries": [
            {
                "current": _config_json(e.current),
                "scenarios": [_config_json(c) for c in e.scenarios],
                "expected_area": float(e.expected_area),
                "max_cable_lengths": [float(x) for x in e.max_cable_lengths],
                "cable_length_sums": _sums_json(e),
            }
            for e in ranked
        ],
        "best": 0 if ranked else None,
    }


def _words(c: Configuration) -> str:
    return " | ".join(str(w) for w in c.words)


def _print_config(c: Configuration) -> None:
    cables = " ".join(f"{x:.2f}" for x in c.cable_lengths)
    head = "current" if c.probability is None else f"{c.name} (p={c.probability:g})"
    print(f"  {head:<16} area {c.area:>10.2f}   cables {cables}  (sum {sum(c.cable_lengths):.2f})")
    if not c.boundary.connected:
        print(f"  {'':<16} pinched: {c.boundary.describe_area()}")
    print(f"  {'':<16} words {_words(c)}")
    if c.probability is not None:
        for s, row in zip(c.stages, c.history, strict=True):
            print(f"  {'':<16}   {str(s):<28} -> {' | '.join(str(w) for w in row)}")


def _print_sums(e: Expectation) -> None:
    if not e.max_cable_lengths:
        return
    s = cable_length_sums(e)
    lengths = " ".join(f"{x:.2f}" for x in e.max_cable_lengths)
    print(f"    largest configuration's cable length sum (the paper's \"max cable length sum\"): "
          f"{s.largest_configuration_sum:.2f} ({s.largest_configuration})")
    print(f"    each cable's max over all configurations: {lengths} "
          f"(sum of cable maxima {s.sum_of_cable_maxima:.2f})")


def _ranked(level: Level, args: argparse.Namespace) -> tuple[list[Expectation], str, bool]:
    """As :func:`level_expectations`, with every valid workspace enumerated on the budget."""
    if not level.scenarios or (level.cables and args.limit is None):
        ranked, source = level_expectations(level, limit=args.limit)
        return ranked, source, True
    run = enumerate_level(level, args.limit, args, "expect")
    return expectations(level.environment, level.anchors, run.workspaces, level.scenarios), "limit", run.complete


def run(args: argparse.Namespace) -> int:
    if args.top < 0:
        raise UsageError(f"--top must be at least 0, got {args.top}")
    if args.gif and not str(args.gif).lower().endswith(".gif"):
        raise UsageError(f"--gif {args.gif}: the output must be a .gif file")
    level = open_level(args)
    ranked, source, complete = _ranked(level, args)
    if args.gif and ranked:
        from cablebot.sandbox.render.scenarios import write_scenario_gif

        wrote(write_scenario_gif(level, args.gif, words=ranked[0].current.words))
    shown = ranked[: args.top] if args.top else ranked
    if args.json:
        print_json(_json(shown, source, complete))
        return 0
    what = "the cables' workspace" if source == "cables" else f"{len(ranked)} valid workspaces"
    if not complete:
        what += " (not complete: the budget stopped the search)"
    print(f"{level.name}: {what} under {count(len(level.scenarios), 'potential configuration')}")
    for k, e in enumerate(shown, 1):
        print(f"\n#{k}  expected area {e.expected_area:.2f}")
        _print_sums(e)
        for c in (e.current, *e.scenarios):
            _print_config(c)
    if ranked:
        print(f"\nbest: #1, expected area {ranked[0].expected_area:.2f}: {_words(ranked[0].current)}")
    return 0
