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
    from cablebot.sandbox.render.scene import Scene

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


CONCEPT_START, CONCEPT_GOAL = (100.0, 185.0), (185.0, 185.0)
CONCEPT_PATHS = (
    # under b, round the right: crosses no ray above its point, the empty word
    ((100, 185), (100, 30), (185, 30), (185, 185)),
    # round a (a), round b (b), back over a (a^-1) and over b (b^-1): the commutator
    ((100, 185), (25, 185), (25, 50), (165, 50), (165, 170), (85, 170), (85, 75), (32, 75),
     (32, 160), (120, 160), (155, 160), (155, 180), (185, 185)),
)
"""The concept picture's two paths, drawn as sketches: same ends, same H-signature (0, 0),
words ``(empty)`` and ``a b a^-1 b^-1``."""


def concept_scene() -> Scene:
    """Homotopy vs homology (§II-C) in the two-obstacles level: two sketched paths, same ends.

    The empty word and the commutator ``a b a^-1 b^-1`` have the same H-signature (exponent
    sums 0, 0) but different h-signatures: only the reduced word tells them apart, which is
    why workspaces are built from words (Proposition 1), not from homology.  The paths are
    drawn as sketch mode draws them: arrows along them, every ray crossing numbered in order.
    """
    from cablebot.core import load_level
    from cablebot.sandbox.model.sketch import Sketchpad
    from cablebot.sandbox.render.scene import Scene

    env = load_level("two-obstacles").environment
    pad = Sketchpad(lambda: env)
    for path in CONCEPT_PATHS:
        pad.begin(path[0])
        for p in path[1:]:
            if not pad.draw_to(p) and pad.sketches[-1].end != p:
                raise RuntimeError(f"concept path blocked at {p}: {pad.message}")
        pad.end()
    verdict = pad.compare().explain()
    return Scene(env, (), title="Homotopy (h-signature) vs homology (H-signature)", sketch=pad,
                 status=f"Two paths from the left dot to the right circle. Sketch 2 crosses the rays in "
                        f"the order 1, 2, 3, 4, writing a b a^-1 b^-1; sketch 1 crosses none. "
                        f"They are {verdict}.")


def run(args: argparse.Namespace) -> int:
    from cablebot.core import builtin_levels, load_level
    from cablebot.sandbox.controller.scene import level_picture
    from cablebot.sandbox.render.scene import render_surface, save_png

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
        layers = frozenset({"rays", "obstacles", "sketch", "info"})
        wrote(save_png(render_surface(concept_scene(), layers), args.out / "concept-homotopy.png"))
        app_tour_shot(args.out / "app-tour.png")  # the script's screenshot step says "wrote"
        app_sketch_shot(args.out / "app-sketch.png")
        from .design import strip_shot

        strip_shot(args.out / "app-design-strip.png")
    return 0


def app_tour_shot(path: Path) -> Path:
    """The app half way through the paper-fig15 tour, the robot pulled by its winches."""
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.core import load_level
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig15"), headless=True, recompute="sync")
    try:
        run_script(app, [{"do": "key", "key": "space"}, {"do": "key", "key": "="},
                         {"do": "key", "key": "="}, {"do": "wait", "frames": 240},
                         {"do": "screenshot", "path": str(path)}])
    finally:
        app.close()
    return path


SKETCH_PATH = ((100, 160), (30, 160), (30, 50), (170, 50), (170, 160), (100, 160), (100, 50),
               (20, 50), (20, 170), (100, 170))
"""A drag crossing a's ray right to left, b's right to left, a's left to right: ``a b a^-1``."""


def app_sketch_shot(path: Path) -> Path:
    """Sketch mode in the two-obstacles level, half way through pulling ``a b a^-1`` taut."""
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.core import load_level
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("two-obstacles"), headless=True, recompute="sync", physics=False)
    steps: list[dict[str, object]] = [{"do": "key", "key": "w"},
                                      {"do": "mouse_down", "world": list(SKETCH_PATH[0])}]
    for p, q in zip(SKETCH_PATH, SKETCH_PATH[1:]):
        steps += [{"do": "mouse_move", "world": [p[0] + (q[0] - p[0]) * k / 20,
                                                 p[1] + (q[1] - p[1]) * k / 20]} for k in range(1, 21)]
    steps += [{"do": "mouse_up", "world": list(SKETCH_PATH[-1])}, {"do": "key", "key": "t"},
              {"do": "wait", "frames": 60}, {"do": "screenshot", "path": str(path)}]
    try:
        run_script(app, steps)
    finally:
        app.close()
    return path
