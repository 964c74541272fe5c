"""``cablebot render LEVEL -o FILE.png``: draw a level with its valid workspaces (headless)."""

from __future__ import annotations

import argparse

from ..progress import default_output, wrote
from ._common import UsageError, add_level_arg, open_level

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
    p.add_argument("-o", "--output", help="PNG file to write [cablebot-out/LEVEL.png]")
    from cablebot.sandbox.render import LAYERS

    p.add_argument("--layers", help=LAYER_HELP + "; layers: " + ", ".join(LAYERS))
    p.add_argument("--workspace", type=int, metavar="K",
                   help="highlight workspace #K of `cablebot workspaces` (counts from 1)")
    p.add_argument("--size", type=size_arg, default=(800, 800), help="image size WxH [800x800]")
    p.add_argument("--tour", action="store_true", help="also plan the tour and draw it")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from cablebot.sandbox.render import level_scene, parse_layers, render_surface, save_png

    level = open_level(args)
    layers = parse_layers(args.layers)
    if args.workspace is not None and args.workspace < 1:
        raise UsageError(f"--workspace {args.workspace}: workspaces are numbered from #1")
    index = None if args.workspace is None else args.workspace - 1
    scene = level_scene(level, workspace=index, layers=layers)
    if args.tour:
        from cablebot.core.tour import plan_tour

        if level.robot is None:
            raise UsageError(f"level {level.name!r} has no robot: no tour to draw")
        plan = plan_tour(level, workspace=scene.highlight, boundaries=scene.workspaces)
        scene.tour = plan.path
    out = args.output or default_output(f"{level.name}.png")
    if not str(out).lower().endswith(".png"):
        raise UsageError(f"-o {out}: the output must be a .png file")
    wrote(save_png(render_surface(scene, layers, args.size), out))
    return 0
