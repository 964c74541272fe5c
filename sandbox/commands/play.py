"""cablebot play [LEVEL]: the interactive sandbox, or its headless forms.

With a display: a window (drag obstacles, anchors, tasks, tours; h for help).  With no
display (or --headless) and no script: render the level with its valid workspaces to
cablebot-out/LEVEL.png (or -o), print the workspace table and exit.  With --script FILE: play the
scripted input events headless (see sandbox/app/script.py), writing the screenshots the script
asks for.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, TypeVar

from ..progress import count, wrote
from ._common import (
    UsageError,
    add_level_arg,
    add_limit_arg,
    bounded_number,
    check_output,
    checked_default,
    limited_level,
    output_file,
    output_with,
)
from .render import size_arg

if TYPE_CHECKING:
    from cablebot.sandbox.app.window import App

AppT = TypeVar("AppT", bound="App")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("play", help="the interactive sandbox (window, or headless PNG + table)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_level_arg(p, optional=True)
    p.add_argument("--headless", action="store_true", help="no window even if a display exists")
    p.add_argument("--script", metavar="FILE", help="JSON list of input events to play (headless)")
    add_limit_arg(p)
    p.add_argument("-o", "--output", metavar="FILE.png", type=output_with(".png"),
                   help="headless: the picture to write [cablebot-out/LEVEL.png]")
    p.add_argument("--size", type=size_arg, default=None,
                   help="picture size WxH [800x800; the window: 1160x800, the room and its side panel]")
    p.add_argument("--zoom", type=bounded_number(0.25, 4), default=1.0,
                   help="window = size x zoom, text included; never larger than the display [1]")
    p.add_argument("--panel", action="store_true",
                   help="headless scripts: draw the window's side panel beside the room (mode bar, message, "
                   "lesson, the wrench layer's load), as a person sees the window; a window always has it")
    p.add_argument("--projector", action="store_true",
                   help="fill the display for a room: text scaled so that body text is at least 18 px "
                   "and the message 24 px at 1280x720")
    p.add_argument("--save", metavar="FILE", type=output_file,
                   help="where ctrl-s saves the level [cablebot-out/LEVEL-edited.json]")
    p.add_argument("--no-physics", action="store_true",
                   help="play tours from the planned samples instead of the pymunk scene")
    from ._loads import add_load_args

    add_load_args(p)  # a load, limits or friction: the wrench layer maps them (and is shown)
    p.add_argument("--recompute", choices=("process", "thread", "sync"), default="process",
                   help="where workspaces are recomputed while you edit: a worker process "
                   "(keeps the frame rate), a thread, or in the frame [process]")
    p.set_defaults(run=run)


def workspace_table(workspaces: Sequence[Any], selected: int | None = None) -> str:
    """The valid workspaces as ``cablebot workspaces`` prints them (``#`` = K + 1); ``*`` marks
    ``selected``."""
    lines = [f"  #  {'area':>10} {'length':>10}  words (path i: anchor i -> i+1)"]
    for k, b in enumerate(workspaces):
        words = " | ".join(str(w) or "(empty)" for w in b.words)
        mark = "*" if k == selected else " "
        lines.append(f"{k + 1:>3}{mark} {b.area:>10.1f} {b.length:>10.2f}  {words}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from cablebot.sandbox.app.window import has_display

    level = limited_level(args)
    headless = args.headless or not has_display()
    if headless:
        os.environ["SDL_VIDEODRIVER"] = "dummy"
    if args.script:
        return _scripted(args, level, headless)
    if headless:
        return _picture(args, level)
    import pygame

    from cablebot.sandbox.app.window import App

    try:
        app = _loaded(App(level, size=args.size, save_path=args.save, physics=not args.no_physics,
                          recompute=args.recompute, zoom=args.zoom, projector=args.projector), args)
    except pygame.error as exc:  # a DISPLAY that cannot be opened: fall back to the picture
        print(f"cannot open a window ({exc}); writing the picture instead", file=sys.stderr)
        os.environ["SDL_VIDEODRIVER"] = "dummy"
        return _picture(args, level)
    if pygame.display.get_driver() in ("dummy", "offscreen"):  # SDL found no usable screen
        app.close()
        print("no usable display; writing the picture instead", file=sys.stderr)
        return _picture(args, level)
    code = app.run()
    while app.next_level is not None:  # ctrl-n at the end of a lesson: the course goes on
        from cablebot.core import load_level

        app = _loaded(App(load_level(app.next_level), size=args.size, physics=not args.no_physics,
                          recompute=args.recompute, zoom=args.zoom, projector=args.projector), args)
        code = app.run()
    return code


def _loaded(app: AppT, args: argparse.Namespace) -> AppT:
    """``app`` with the command line's load in its wrench layer (when one is named)."""
    from cablebot.core import HOLD, MOVE

    from ._loads import check_mu, limits_of, loaded

    if loaded(args):
        try:
            mu = app.controller.level.mu if args.mu is None else args.mu  # --mu, else the level's
            check_mu(app.controller.level, mu)
            app.controller.set_load(limits_of(args), mu, HOLD if args.hold else MOVE)
        except BaseException:
            app.close()
            raise
    return app


def _picture(args: argparse.Namespace, level: Any) -> int:
    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.model.model import Model
    from cablebot.sandbox.render.scene import DEFAULT_LAYERS, render_surface, save_png

    from ._loads import load_of, loaded
    from .render import heat_for

    out = args.output or checked_default(f"{level.name}.png")
    model = Model(level)
    scene = level_scene(level, model=model, load=load_of(args))
    layers = DEFAULT_LAYERS
    if loaded(args) and scene.highlight is not None:  # the load's heat map over the highlighted workspace
        scene.heat, layers = heat_for(level, scene, args), DEFAULT_LAYERS | {"wrench"}
        scene.status = f"{scene.heat.label}.  {scene.status}"
    out = save_png(render_surface(scene, layers, size=args.size or (800, 800)), out)
    print(f"{level.title or level.name}: {count(len(model.workspaces), 'valid workspace')} with L = {model.limit:g}"
          + (f" ({model.error})" if model.error else ""))
    if model.workspaces:
        print(workspace_table(model.workspaces, model.selected))
        own = ""
        if model.own == model.selected:
            own = (": the workspace the level's cables define" if level.cables else
                   ": the workspace of straight cables (the level has no cables)")
        print(f"* highlighted in the picture{own}")
    print("no display: run with a display for the interactive window", file=sys.stderr)
    wrote(out)
    return 0


def _scripted(args: argparse.Namespace, level: Any, headless: bool) -> int:
    from cablebot.sandbox.app.script import app_state, load_script, run_script
    from cablebot.sandbox.app.window import App

    steps = load_script(args.script)
    for i, step in enumerate(steps, 1):  # every file the script writes, refused before it runs
        if step.get("do") in ("screenshot", "dump") and isinstance(step.get("path"), str):
            check_output(step["path"], f"script step {i} ({step['do']})")
    app = _loaded(App(level, size=args.size, headless=headless, save_path=args.save,
                      physics=not args.no_physics, recompute=args.recompute, zoom=args.zoom,
                      projector=args.projector, panel=True if args.panel else None), args)
    try:
        run_script(app, steps)
        if app.save_error:
            raise UsageError(f"ctrl-s: {app.save_error}")
        if not app.headless and app.running:
            return app.run()
        state = app_state(app)
        print(f"{count(app.frames, 'frame')}; {count(len(state['workspaces']), 'workspace')}; "
              f"cable words {' | '.join(w or '(empty)' for w in state['cable_words']) or '-'}")
        if args.output:
            wrote(app.screenshot(args.output))
    finally:
        app.close()
    return 0
