"""Scripted input for the headless app: how tests (and demos) drive it like a person.

A script is a JSON list of steps.  Points are ``"world": [x, y]`` (level units, y up) or
``"screen": [x, y]`` (pixels).  Steps:

``{"do": "mouse_down", "world": [x, y], "button": 1}``  (also ``mouse_move``, ``mouse_up``;
    ``"screen"`` points are window pixels)
``{"do": "drag", "from": [x, y], "to": [x, y], "steps": 20}``  down, ``steps`` moves (one a
    frame, world points unless ``"screen": true``), up
``{"do": "key", "key": "tab", "mod": "shift"}``  a key press by pygame name (``mod`` optional:
    ``shift``, ``ctrl``)
``{"do": "wait", "frames": 30}`` or ``{"do": "wait", "until": "idle" | "tour_end"}``
``{"do": "screenshot", "path": "out.png"}``  waits for pending recomputes (and the wrench layer's
    map) first, so shots are deterministic; ``"until": "idle"`` waits for them too
``{"do": "dump", "path": "state.json"}``  the app's state as JSON (see :func:`app_state`)

Each step takes one frame, except waits and drags.  Frames run back to back at a fixed
simulated ``1/60`` s, so a headless run reproduces the same frames every time.  While a wait for
``idle`` finds background work running, it sleeps :data:`IDLE_POLL_SECONDS` between frames: frames
spun back to back hold the interpreter lock so tightly that a worker thread (the heat strip, the
design sweep) gets almost none of it, and a strip of 0.2 s took minutes.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from cablebot.core import CablebotError
from cablebot.sandbox.progress import wrote

__all__ = ["load_script", "run_script", "app_state", "ScriptError"]

MAX_WAIT_FRAMES = 100_000
IDLE_POLL_SECONDS = 0.002  # a wait for idle leaves the worker threads this much time a frame
MAX_DRAG_STEPS = 10_000


class ScriptError(CablebotError):
    """A malformed script step (names the step and the problem)."""


def load_script(path: str | Path) -> list[dict[str, Any]]:
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScriptError(f"no script file {str(p)!r}") from None
    except UnicodeDecodeError as exc:
        raise ScriptError(f"{p.name} is not UTF-8 text (byte {exc.start}): save the script as UTF-8") from None
    except json.JSONDecodeError as exc:
        raise ScriptError(f"{p.name} is not valid JSON: {exc}") from None
    except (OSError, ValueError, RecursionError) as exc:
        raise ScriptError(f"cannot read script {p.name}: {str(exc)[:120]}") from None
    if not isinstance(data, list) or not all(isinstance(s, dict) for s in data):
        raise ScriptError(f"{p.name}: a script is a JSON list of objects")
    return data


def app_state(app: Any) -> dict[str, Any]:
    """What a test wants to check: workspaces (words, area, length), cables, anchors, tour."""
    m = app.model
    m.settle()
    pb = app.playback
    state: dict[str, Any] = {
        "obstacles": {o.id: list(o.rep) for o in m.env.obstacles},
        "anchors": [list(a) for a in m.anchors],
        "tasks": [list(t) for t in m.tasks],
        "limit": m.limit,
        "selected": m.selected,
        "workspaces": [{"words": [str(w) for w in b.words], "area": round(b.area, 6),
                        "length": round(b.length, 6)} for b in m.workspaces],
        "cable_words": [str(w) for w in m.words()],
        "frames": app.frames,
        "layers": sorted(app.layers),
        "message": app.message,
        "sketch": m.sketch.state(),
        "lesson": m.lesson.state() if m.lesson is not None else None,
    }
    if m.scenario is not None:
        state["scenario"] = m.scenario.state_dict()
    if pb is not None:
        robot, _cables, done = pb.state()
        state["tour"] = {"t": pb.t, "duration": pb.duration, "finished": pb.finished,
                         "robot": list(robot), "tasks_done": sorted(done),
                         "order": list(pb.plan.order), "length": pb.plan.length,
                         "cable_words": pb.words(), "rerig": [r.to_json() for r in pb.plan.rerig]}
    return state


def _point(step: Mapping[str, Any], app: Any, key: str = "") -> tuple[int, int]:
    if key:
        p, screen = step[key], bool(step.get("screen"))
    elif "world" in step:
        p, screen = step["world"], False
    elif "screen" in step:
        p, screen = step["screen"], True
    else:
        raise ScriptError(f"step {dict(step)} needs a 'world' or 'screen' point")
    if not (isinstance(p, Sequence) and len(p) == 2 and all(_finite(v) for v in p)):
        raise ScriptError(f"step {_shown(step)}: a point is [x, y] with finite numbers")
    if screen:  # window pixels
        return (round(float(p[0])), round(float(p[1])))
    s = app.view.to_screen(p)
    return (round(s[0] * app.zoom), round(s[1] * app.zoom))


def _mouse(app: Any, kind: str, pos: tuple[int, int], button: int = 1) -> Any:
    pg = app.pg
    t = {"mouse_down": pg.MOUSEBUTTONDOWN, "mouse_up": pg.MOUSEBUTTONUP, "mouse_move": pg.MOUSEMOTION}[kind]
    if kind == "mouse_move":
        return pg.event.Event(t, pos=pos, rel=(0, 0), buttons=(1, 0, 0))
    return pg.event.Event(t, pos=pos, button=button)


def _key(app: Any, step: Mapping[str, Any]) -> Any:
    pg = app.pg
    try:
        code = pg.key.key_code(str(step["key"]))
    except (KeyError, ValueError):
        raise ScriptError(f"step {dict(step)}: unknown key") from None
    mods = {"shift": pg.KMOD_SHIFT, "ctrl": pg.KMOD_CTRL, "": 0}
    mod = 0
    for m in str(step.get("mod", "")).split("+"):
        if m not in mods:
            raise ScriptError(f"step {dict(step)}: unknown modifier {m!r}")
        mod |= mods[m]
    return pg.event.Event(pg.KEYDOWN, key=code, mod=mod, unicode="")


def _frames(app: Any, step: Mapping[str, Any]) -> Iterator[list[Any]]:
    """The events of each frame this step takes."""
    do = step.get("do")
    if do in ("mouse_down", "mouse_up", "mouse_move"):
        yield [_mouse(app, do, _point(step, app), _count(step, "button", 1, 1, 5))]
    elif do == "drag":
        a, b = _point(step, app, "from"), _point(step, app, "to")
        n = _count(step, "steps", 20, 1, MAX_DRAG_STEPS)
        yield [_mouse(app, "mouse_down", a)]
        for k in range(1, n + 1):
            yield [_mouse(app, "mouse_move", (round(a[0] + (b[0] - a[0]) * k / n),
                                              round(a[1] + (b[1] - a[1]) * k / n)))]
        yield [_mouse(app, "mouse_up", b)]
    elif do == "key":
        yield [_key(app, step)]
    elif do == "wait":
        yield from _wait(app, step)
    elif do == "screenshot":
        app.model.settle()
        c = app.controller
        c.wrench.settle(c.model, "wrench" in c.layers)  # the wrench layer's map too, so the shot shows it
        wrote(app.screenshot(_target(step, None)))
        yield []
    elif do == "dump":
        path = Path(_target(step, "state.json") or "state.json")
        try:
            path.write_text(json.dumps(app_state(app), indent=1))
        except OSError as exc:
            raise ScriptError(f"step {_shown(step)}: cannot write {path}: {exc.strerror}") from None
        wrote(path)
        yield []
    else:
        raise ScriptError(f"unknown step {dict(step)}: 'do' is one of mouse_down, mouse_move, "
                          "mouse_up, drag, key, wait, screenshot, dump")


def _wait(app: Any, step: Mapping[str, Any]) -> Iterator[list[Any]]:
    until = step.get("until")
    if until is None:
        for _ in range(_count(step, "frames", 1, 0, MAX_WAIT_FRAMES)):
            yield []
        return
    if until not in ("idle", "tour_end"):
        raise ScriptError(f"step {dict(step)}: 'until' is 'idle' or 'tour_end'")
    for _ in range(MAX_WAIT_FRAMES):
        whatif = getattr(app, "whatif", None)  # the design what-if's heat strip and sweep count too
        c = app.controller
        c.wrench.heat(c.model, "wrench" in c.layers)  # the map is asked for by a frame: ask, so its making counts
        busy = c.wrench.busy  # and the wrench layer's map
        if until == "idle" and not app.model.pending and not (whatif is not None and whatif.busy) and not busy:
            return
        if until == "tour_end" and (app.playback is None or app.playback.finished):
            return
        if until == "idle":
            time.sleep(IDLE_POLL_SECONDS)
        yield []
    raise ScriptError(f"step {dict(step)}: still waiting after {MAX_WAIT_FRAMES} frames")


def _finite(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) < 1e9 and math.isfinite(v)


def _count(step: Mapping[str, Any], key: str, default: int, lo: int, hi: int) -> int:
    """An integer field of a step within ``[lo, hi]`` (bounded work for every step)."""
    v = step.get(key, default)
    if not (isinstance(v, int) and not isinstance(v, bool) and lo <= v <= hi):
        raise ScriptError(f"step {_shown(step)}: {key!r} must be an integer from {lo} to {hi}")
    return v


def _target(step: Mapping[str, Any], default: str | None) -> str | None:
    """A file a step writes: a string whose folder exists (scripts never create folders)."""
    path = step.get("path", default)
    if path is None:
        return None
    if not isinstance(path, str) or not Path(path).parent.is_dir():
        raise ScriptError(f"step {_shown(step)}: 'path' must be a file in an existing folder")
    return path


def _shown(step: Mapping[str, Any]) -> str:
    text = repr(dict(step))
    return text if len(text) <= 120 else text[:100] + "...}"


def run_script(app: Any, steps: Sequence[Mapping[str, Any]], *, dt: float = 1 / 60) -> None:
    """Play the steps through the app's own event handling, one frame at a time."""
    for step in steps:
        for events in _frames(app, step):
            app.frame(events, dt)
            if not app.running:
                return
