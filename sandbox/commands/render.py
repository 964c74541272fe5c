"""``cablebot render LEVEL -o FILE.png``: draw a level with its valid workspaces (headless)."""

from __future__ import annotations

import argparse

from ..progress import default_output, wrote
from ._common import UsageError, add_level_arg, open_level, output_file

LAYER_HELP = ("comma-separated layers: 'all', 'default', an explicit list, or changes to the "
              "default such as '+graph,-rays'")


def size_arg(text: str) -> tuple[int, int]:
    """argparse type for ``WxH`` pixels."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH in pixels, e.g. 800x800, got {text!r}") from None
    if not (100 <= w <= 8000 and 100 <= h <= 8000):
        raise argparse.ArgumentTypeError(f"size {w}x{h} out of range (100 .. 8000 pixels a side)")
    return (w, h)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("render", help="render a level to a PNG (no window)",
                       description="Render a level with its valid workspaces, cables and words to a PNG.")
    add_level_arg(p)
    p.add_argument("-o", "--output", type=output_file, help="PNG file to write [cablebot-out/LEVEL.png]")
    from cablebot.sandbox.render.scene import LAYERS

    p.add_argument("--layers", help=LAYER_HELP + "; layers: " + ", ".join(LAYERS))
    p.add_argument("--workspace", type=int, metavar="K",
                   help="highlight workspace #K of `cablebot workspaces` (counts from 1)")
    p.add_argument("--size", type=size_arg, help="image size WxH [800x800]; for a scenario set, "
                   "each panel's size [600x600]")
    p.add_argument("--tour", action="store_true", help="also plan the tour and draw it")
    p.add_argument("--single", action="store_true",
                   help="a level with scenarios: draw the level alone, not its scenario set (the "
                   "current and each potential configuration side by side, paper Figs. 10-11)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.render.scene import parse_layers, render_surface, save_png

    level = open_level(args)
    out = args.output or default_output(f"{level.name}.png")
    if not str(out).lower().endswith(".png"):
        raise UsageError(f"-o {out}: the output must be a .png file")
    if level.scenarios and not (args.single or args.tour or args.workspace is not None):
        from cablebot.sandbox.render.scenarios import scenario_sheet

        wrote(save_png(scenario_sheet(level, panel=args.size or (600, 600)), out))
        return 0
    layers = parse_layers(args.layers)
    if args.workspace is not None and args.workspace < 1:
        raise UsageError(f"--workspace {args.workspace}: workspaces are numbered from #1")
    index = None if args.workspace is None else args.workspace - 1
    scene = level_scene(level, workspace=index, layers=layers)
    if args.tour:
        from cablebot.core import plan_tour

        if level.robot is None:
            raise UsageError(f"level {level.name!r} has no robot: no tour to draw")
        plan = plan_tour(level, workspace=scene.highlight, boundaries=scene.workspaces)
        scene.tour = plan.path
    wrote(save_png(render_surface(scene, layers, args.size or (800, 800)), out))
    return 0
