"""``cablebot render LEVEL -o FILE.png``: draw a level with its valid workspaces (headless)."""

from __future__ import annotations

import argparse

from cablebot.core import describe_rerig

from ..progress import wrote
from ._common import UsageError, add_level_arg, add_limit_arg, checked_default, limited_level, note, output_with
from ._loads import load_of, loaded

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
    p.add_argument("-o", "--output", type=output_with(".png"), help="PNG file to write [cablebot-out/LEVEL.png]")
    add_limit_arg(p)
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
    from ._loads import add_load_args

    add_load_args(p)  # with a load or limits: the heat map of the capacity margin (the wrench layer)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.render.scene import parse_layers, render_surface, save_png

    level = limited_level(args)
    out = args.output or checked_default(f"{level.name}.png")
    if level.scenarios and not (args.single or args.tour or args.workspace is not None):
        from cablebot.sandbox.render.scenarios import scenario_sheet

        wrote(save_png(scenario_sheet(level, panel=args.size or (600, 600)), out))
        return 0
    layers = parse_layers(args.layers)
    if args.workspace is not None and args.workspace < 1:
        raise UsageError(f"--workspace {args.workspace}: workspaces are numbered from #1")
    index = None if args.workspace is None else args.workspace - 1
    scene = level_scene(level, workspace=index, layers=layers, load=load_of(args))
    if args.tour:
        from cablebot.core import plan_tour

        if level.robot is None:
            raise UsageError(f"level {level.name!r} has no robot: no tour to draw")
        plan = plan_tour(level, workspace=index, boundaries=scene.workspaces)
        scene.tour = plan.path
        if plan.workspace is not None:
            scene.highlight = plan.workspace
            if plan.rerig:  # only a tour in another workspace than the cables' own re-rigs them
                note(f"the tour in workspace #{plan.workspace + 1} re-rigs the cables: {describe_rerig(plan.rerig)}")
    asked = args.layers is not None and "wrench" in layers
    if (loaded(args) or asked) and scene.highlight is not None and (args.layers is None or asked):
        layers = layers | {"wrench"}  # a load named: its heat map is drawn unless --layers leaves it out
        scene.heat = heat_for(level, scene, args)
        scene.status = f"{scene.heat.label}.  {scene.status}"
    wrote(save_png(render_surface(scene, layers, args.size or (800, 800)), out))
    return 0


def heat_for(level: object, scene: object, args: argparse.Namespace) -> object:
    """The heat map of the capacity margin over the highlighted workspace (``cablebot statics --map``);
    with the layer asked for and no load named, the window's: no load, winch tensions in [0, 1]."""
    from cablebot.core import HOLD, MOVE, WorkspaceMotion, wrench_feasible_map
    from cablebot.sandbox.render.heat import heat_of

    from ._loads import area_line, check_mu, limits_text, map_limits

    check_mu(level, args.mu)  # type: ignore[arg-type]
    b = scene.workspaces[scene.highlight]  # type: ignore[attr-defined]
    motion = WorkspaceMotion.of(scene.environment, b)  # type: ignore[attr-defined]
    limits = map_limits(args)
    mode = HOLD if args.hold else MOVE
    fmap = wrench_feasible_map(motion, limits, args.mu, mode=mode)
    name = f"wrench layer, workspace #{scene.highlight + 1}"  # type: ignore[attr-defined]
    return heat_of(fmap, motion.polygon, f"{area_line(name, fmap)}; {limits_text(limits, args.mu, mode)}")
