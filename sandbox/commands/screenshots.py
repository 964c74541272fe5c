"""``cablebot screenshots``: regenerate every ``screenshots/<level>.png`` from ``levels/``."""

from __future__ import annotations

import argparse
from pathlib import Path

SCREENSHOTS = Path(__file__).resolve().parents[2] / "screenshots"


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("screenshots", help="regenerate screenshots/<level>.png for every level",
                       description="Render every built-in level (levels/*.json) headless into "
                       "screenshots/<level>.png, the golden images of the render tests.")
    p.add_argument("--out", type=Path, default=SCREENSHOTS, help=f"folder [{SCREENSHOTS}]")
    p.add_argument("--only", nargs="*", metavar="LEVEL", help="just these level names")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from core.level import builtin_levels, load_level
    from sandbox.render import level_scene, render_surface, save_png

    from ._common import UsageError

    paths = builtin_levels()
    if args.only:
        names = {p.stem: p for p in paths}
        missing = [n for n in args.only if n not in names]
        if missing:
            raise UsageError(f"no built-in level named {', '.join(missing)}; have {', '.join(names)}")
        paths = [names[n] for n in args.only]
    for p in paths:
        level = load_level(p)
        out = save_png(render_surface(level_scene(level)), args.out / f"{p.stem}.png")
        print(out)
    return 0
