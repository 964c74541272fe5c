"""``cablebot screenshots``: regenerate every ``screenshots/<level>.png`` from the built-in levels.

In a source checkout the default folder is the repository's ``screenshots/`` (the golden images of
the render tests); from an installed wheel it is ``./screenshots`` in the current folder, never
the installed package.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from cablebot.sandbox.render import Scene

from ..progress import progress, wrote
from ._common import source_checkout

_ROOT = source_checkout()
SCREENSHOTS = (_ROOT / "screenshots") if _ROOT else Path("screenshots")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("screenshots", help="regenerate screenshots/<level>.png for every level",
                       description="Render every built-in level headless into screenshots/<level>.png, the golden "
                       "images of the render tests (--out: another folder).")
    p.add_argument("--out", type=Path, default=SCREENSHOTS, help=f"folder [{SCREENSHOTS}]")
    p.add_argument("--only", nargs="*", metavar="LEVEL", help="just these level names")
    p.set_defaults(run=run)


CONCEPT_PATHS = (("", (20, 140, 60)), ("a b a^-1 b^-1", (200, 30, 30)))
"""Words of the concept picture's paths: the same H-signature (0, 0), not the same h-signature."""


def concept_scene() -> Scene:
    """Homotopy vs homology (§II-C) in the two-obstacles level: two paths, same ends.

    The empty word and the commutator ``a b a^-1 b^-1`` have the same H-signature (exponent
    sums 0, 0) but different h-signatures: only the reduced word tells them apart, which is
    why workspaces are built from words (Proposition 1), not from homology.
    """
    from cablebot.core.homotopy import homology_vector
    from cablebot.core.level import load_level
    from cablebot.core.search import shortest_in_class
    from cablebot.core.visibility import VisibilityGraph
    from cablebot.sandbox.render import Scene
    level = load_level("two-obstacles")
    env = level.environment
    g = VisibilityGraph(env)
    start, goal = (10.0, 20.0), (190.0, 180.0)
    paths = []
    for word, color in CONCEPT_PATHS:
        p = shortest_in_class(g, start, goal, word)
        h = tuple(int(v) for v in homology_vector(p.points, env))
        paths.append((p.points, f"h = {word or '(empty)'}   H = {h}", color))
    return Scene(env, (), title="Homotopy (h-signature) vs homology (H-signature)", paths=paths,
                 status="Paths from the bottom-left to the top-right point. Green and red have "
                        "the same H-signature (0, 0) but different words: they are not homotopic.")


def run(args: argparse.Namespace) -> int:
    from cablebot.core.level import builtin_levels, load_level
    from cablebot.sandbox.render import render_surface, save_png
    from cablebot.sandbox.render_scenarios import level_picture

    from ._common import UsageError

    paths = builtin_levels()
    if args.only:
        names = {p.stem: p for p in paths}
        missing = [n for n in args.only if n not in names]
        if missing:
            raise UsageError(f"no built-in level named {', '.join(missing)}; have {', '.join(names)}")
        paths = [names[n] for n in args.only]
    for p in progress(paths, desc="screenshots", unit="level"):
        level = load_level(p)
        wrote(save_png(level_picture(level), args.out / f"{p.stem}.png"))
    if not args.only:
        layers = frozenset({"rays", "obstacles", "tour", "info"})
        wrote(save_png(render_surface(concept_scene(), layers), args.out / "concept-homotopy.png"))
        wrote(app_tour_shot(args.out / "app-tour.png"))
        from .design import strip_shot

        wrote(strip_shot(args.out / "app-design-strip.png"))
    return 0


def app_tour_shot(path: Path) -> Path:
    """The app half way through the paper-fig15 tour, the robot pulled by its winches."""
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.core.level import load_level
    from cablebot.sandbox.app import App
    from cablebot.sandbox.app_script import run_script

    app = App(load_level("paper-fig15"), headless=True, recompute="sync")
    try:
        run_script(app, [{"do": "key", "key": "space"}, {"do": "key", "key": "="},
                         {"do": "key", "key": "="}, {"do": "wait", "frames": 240},
                         {"do": "screenshot", "path": str(path)}])
    finally:
        app.close()
    return path
