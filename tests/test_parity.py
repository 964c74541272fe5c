"""Parity: the pygame window and the notebook widget, given the same actions, end in the same state.

docs/design.md §5: every rule of the sandbox lives once, in the controller; the window and the
widget only translate their events.  Hypothesis draws random action sequences (obstacle and winch
drags, clicks that add or remove anchors and tasks, workspace steps, tour requests, L, undo, lesson
predictions) on a few levels; each action goes to the window as scripted pygame events (frames of
zero length, so no tour advances behind the widget's back) and to the widget as it would arrive
from a person: canvas events for the mouse and the keys it shares with the window ([ ], ctrl-z),
its buttons and controls for the rest.  After every
action both must agree on the obstacles, anchors, tasks, L, cable words, workspaces, the
highlighted workspace, the tour, the lesson's progress and the status message.

Two examples are written out: the bugs this test was written to catch (a tour outside the cables'
own workspace, which the window refused and the widget planned; lessons 2 and 3, which the widget
never checked after a workspace step or a drag).  The default run is a handful of sequences
(seconds); ``HYPOTHESIS_PROFILE=thorough`` runs a hundred.
"""

from __future__ import annotations

import math
import os
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core import load_level, nearest_perimeter_parameter, perimeter_point

pygame = pytest.importorskip("pygame")
pytest.importorskip("ipycanvas")

SIZE = 600
LEVELS = ("one-square", "paper-fig7", "lesson-5-workspaces", "lesson-6-moving")
EXAMPLES = 100 if os.environ.get("HYPOTHESIS_PROFILE") == "thorough" else 5

PREDICTIONS = ("a", "b^-1 a b", "a b", "(empty)")


class Window:
    """The pygame app, headless, driven by events."""

    def __init__(self, name: str) -> None:
        from cablebot.sandbox.app.window import App

        self.app = App(load_level(name), headless=True, size=(SIZE, SIZE), recompute="sync", physics=False)

    @property
    def front(self) -> Any:
        return self.app

    def px(self, p: tuple[float, float]) -> tuple[int, int]:
        x, y = self.app.view.to_screen(p)
        return (round(x), round(y))

    def _frame(self, *events: Any) -> None:
        self.app.frame(list(events), dt=0.0)

    def _mouse(self, kind: int, pos: tuple[int, int], button: int = 1) -> Any:
        if kind == pygame.MOUSEMOTION:
            return pygame.event.Event(kind, pos=pos, rel=(0, 0), buttons=(1, 0, 0))
        return pygame.event.Event(kind, pos=pos, button=button)

    def drag(self, path: list[tuple[int, int]]) -> None:
        self._frame(self._mouse(pygame.MOUSEBUTTONDOWN, path[0]))
        for p in path[1:]:
            self._frame(self._mouse(pygame.MOUSEMOTION, p))
        self._frame(self._mouse(pygame.MOUSEBUTTONUP, path[-1]))

    def click(self, pos: tuple[int, int], button: int) -> None:
        self._frame(self._mouse(pygame.MOUSEBUTTONDOWN, pos, button))
        self._frame(self._mouse(pygame.MOUSEBUTTONUP, pos, button))

    def key(self, name: str, *, shift: bool = False, ctrl: bool = False, char: str = "") -> None:
        mod = (pygame.KMOD_SHIFT if shift else 0) | (pygame.KMOD_CTRL if ctrl else 0)
        self._frame(pygame.event.Event(pygame.KEYDOWN, key=pygame.key.key_code(name), mod=mod, unicode=char))

    def workspace_step(self, step: int) -> None:
        self.key("tab", shift=step < 0)

    def tour(self) -> None:
        self.key("space")

    def stop(self) -> None:
        self.key("escape")

    def limit(self, up: bool) -> None:
        self.key("]" if up else "[")

    def undo(self) -> None:
        self.key("z", ctrl=True)

    def predict(self, text: str) -> None:
        self.key("return")
        if not self.app.controller.typing:  # refused (no step asks): a person reads why and stops
            return
        for ch in text:  # what is typed is the event's text; the key code only names space
            self.key("space" if ch == " " else "a", char=ch)
        self.key("return")

    def close(self) -> None:
        self.app.close()


class Widget:
    """The notebook widget, driven by canvas events and its controls."""

    def __init__(self, name: str) -> None:
        from cablebot.sandbox.notebook import CablebotWidget

        self.w = CablebotWidget(name, size=SIZE, recompute="sync")

    @property
    def front(self) -> Any:
        return self.w

    def _canvas(self, event: str, pos: tuple[int, int]) -> None:
        self.w.canvas._handle_frontend_event(None, {"event": event, "x": pos[0], "y": pos[1]}, [])

    def drag(self, path: list[tuple[int, int]]) -> None:
        self._canvas("mouse_down", path[0])
        for p in path[1:]:
            self._canvas("mouse_move", p)
        self._canvas("mouse_up", path[-1])

    def click(self, pos: tuple[int, int], button: int) -> None:
        tool = self.w.tool.value
        self.w.tool.value = "remove" if button == 3 else "drag / add"
        self._canvas("mouse_down", pos)
        self._canvas("mouse_up", pos)
        self.w.tool.value = tool

    def workspace_step(self, step: int) -> None:
        (self.w.next_button if step > 0 else self.w.prev_button).click()

    def tour(self) -> None:
        self.w.play_button.click()

    def stop(self) -> None:
        self.w.stop_button.click()

    def _key(self, key: str, *, ctrl: bool = False) -> None:
        self.w.canvas._handle_frontend_event(
            None, {"event": "key_down", "key": key, "shift_key": False, "ctrl_key": ctrl, "meta_key": False}, [])

    def limit(self, up: bool) -> None:
        self._key("]" if up else "[")

    def undo(self) -> None:
        self._key("z", ctrl=True)

    def predict(self, text: str) -> None:
        self.w.prediction.value = text
        self.w.predict_button.click()

    def close(self) -> None:
        self.w.model.close()
        self.w.whatif.close()


def state(front: Any) -> dict[str, Any]:
    """What a person sees of a front end's sandbox, and what it says."""
    m = front.model
    m.settle()
    pb = front.playback
    lesson = m.lesson.state() if m.lesson is not None else None
    return {
        "obstacles": {o.id: tuple(round(v, 6) for v in o.rep) for o in m.env.obstacles},
        "anchors": [tuple(a) for a in m.anchors],
        "tasks": [tuple(t) for t in m.tasks],
        "limit": m.limit,
        "cable words": [str(w) for w in m.words()],
        "workspaces": [tuple(str(w) for w in b.words) for b in m.workspaces],
        "highlighted": m.selected if m.workspaces else None,
        "tour": None if pb is None else (tuple(pb.plan.order), pb.paused),
        "lesson": None if lesson is None else (lesson["step"], lesson["finished"], lesson["prediction"]),
        "message": front.message,
    }


# -- actions: each becomes the same world points for both front ends --------------------------
def _path(win: Window, a: tuple[float, float], b: tuple[float, float], steps: int) -> list[tuple[int, int]]:
    pts = [(a[0] + (b[0] - a[0]) * k / steps, a[1] + (b[1] - a[1]) * k / steps) for k in range(steps + 1)]
    return [win.px(p) for p in pts]


def apply(action: tuple[Any, ...], win: Window, wid: Widget) -> None:
    """Do ``action`` on both front ends (the window's pixels are the widget's: same view)."""
    kind, *args = action
    m = win.app.model
    env = m.env
    if kind == "drag obstacle":
        k, dx, dy = args
        if not env.ids:
            return
        zx, zy = env.obstacle(env.ids[k % len(env.ids)]).rep
        path = _path(win, (zx, zy), (zx + dx, zy + dy), 4)
        for front in (win, wid):
            front.drag(path)
    elif kind == "drag winch":
        k, dt = args
        if not m.anchors:
            return
        a = m.anchors[k % len(m.anchors)]
        t = nearest_perimeter_parameter(a, env.width, env.height)
        path = _path(win, a, perimeter_point(t + dt, env.width, env.height), 1)
        path = [path[0], *(win.px(perimeter_point(t + dt * s / 4, env.width, env.height)) for s in range(1, 5))]
        for front in (win, wid):
            front.drag(path)
    elif kind == "click":
        fx, fy, button = args
        pos = win.px((fx * env.width, fy * env.height))
        for front in (win, wid):
            front.click(pos, button)
    elif kind == "click wall":
        ft, button = args
        pos = win.px(perimeter_point(ft * 2 * (env.width + env.height), env.width, env.height))
        for front in (win, wid):
            front.click(pos, button)
    else:
        for front in (win, wid):
            getattr(front, kind)(*args)


ACTIONS = st.one_of(
    st.tuples(st.just("drag obstacle"), st.integers(0, 5), st.sampled_from([-40, -15, 0, 15, 40]),
              st.sampled_from([-30, 0, 10, 30])),
    st.tuples(st.just("drag winch"), st.integers(0, 5), st.sampled_from([-60.0, -20.0, 20.0, 60.0])),
    st.tuples(st.just("click"), st.floats(0.05, 0.95), st.floats(0.05, 0.95), st.sampled_from([1, 3])),
    st.tuples(st.just("click wall"), st.floats(0, 1), st.sampled_from([1, 3])),
    st.tuples(st.just("workspace_step"), st.sampled_from([1, -1])),
    st.tuples(st.just("tour")),
    st.tuples(st.just("stop")),
    st.tuples(st.just("limit"), st.booleans()),
    st.tuples(st.just("undo")),
    st.tuples(st.just("predict"), st.sampled_from(PREDICTIONS)),
)


def _run(level: str, actions: list[tuple[Any, ...]], keys: tuple[str, ...] | None = None) -> None:
    """Apply ``actions`` to both front ends, comparing their states (only ``keys``, if given) after each."""
    win, wid = Window(level), Widget(level)
    try:
        assert state(wid.front) | {"message": ""} == state(win.front) | {"message": ""}, "loaded differently"
        for i, action in enumerate(actions):
            apply(action, win, wid)
            a, b = state(win.front), state(wid.front)
            diff = {k: (a[k], b[k]) for k in keys or a if a[k] != b[k]}
            assert not diff, f"after action {i + 1} {action}: window vs widget differ in {diff}"
    finally:
        win.close()
        wid.close()


@settings(max_examples=EXAMPLES)
@given(level=st.sampled_from(LEVELS), actions=st.lists(ACTIONS, min_size=1, max_size=4))
def test_window_and_widget_agree_on_every_action(level: str, actions: list[tuple[Any, ...]]) -> None:
    _run(level, actions)


def test_a_tour_outside_the_cables_own_workspace_is_refused_by_both() -> None:
    """one-square with one task, above the square, and workspace #3 highlighted (it holds the task,
    the cables' own #1 does not): both refuse, since a cable cannot change class without moving."""
    _run("one-square", [("click", 0.2, 0.2, 3), ("click", 0.8, 0.2, 3), ("click", 0.5, 0.8, 1),
                        ("workspace_step", 1), ("workspace_step", 1), ("tour",)],
         keys=("tasks", "highlighted", "tour"))


def test_lesson_5_is_checked_after_a_workspace_step() -> None:
    """Lesson 5 (workspaces) is met by stepping to a workspace larger than 20,000: the widget must check the
    lesson after that action, as the window does."""
    _run("lesson-5-workspaces", [("workspace_step", 1)] * 4, keys=("highlighted", "lesson"))


def test_lesson_6_is_checked_after_a_drag() -> None:
    """Lesson 6 (moving obstacles) is met by a prediction and a drag of a over b's ray: checked after the drag."""
    _run("lesson-6-moving", [("predict", "b^-1 a b"), ("drag obstacle", 0, 0, 25), ("drag obstacle", 0, 80, 0)],
         keys=("obstacles", "cable words", "lesson"))


def test_the_drivers_reach_both_front_ends() -> None:
    """Not vacuous: a drag moves the obstacle in both, a tab changes the highlight in both."""
    win, wid = Window("paper-fig7"), Widget("paper-fig7")
    try:
        before = state(win.front)
        apply(("drag obstacle", 0, 0, 20), win, wid)
        apply(("workspace_step", 1), win, wid)
        for front in (win.front, wid.front):
            s = state(front)
            assert s["obstacles"] != before["obstacles"] and s["highlighted"] != before["highlighted"]
            assert math.isclose(s["obstacles"]["a"][1], before["obstacles"]["a"][1] + 20, abs_tol=1.0)
    finally:
        win.close()
        wid.close()
