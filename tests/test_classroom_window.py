"""The window in a classroom (issue 22): sizes measured in its pixels on a 1280 x 720 projector,
a window that never exceeds the display and lays itself out again when resized, the room that
stays put in sketch mode, ``q`` that asks before unsaved edits are lost, four sketches kept with
their numbers and colours, and a scenario clock that says how much slower than real time it runs.

Text sizes are measured, not read from the layout's constants: the message and a body block are
given a line of capitals, the window is drawn and zoomed as it is shown, and the height of the ink
in those blocks is compared with the cap height of the shipped TTF at the promised pixel size
(read with pillow's FreeType, independently of pygame).
"""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cablebot.core.level import load_level
from cablebot.sandbox.app.layout import FILL, fit_window, projector
from tests.test_sketch import _drag_steps

pygame = pytest.importorskip("pygame")

CAPS = "HHHH HHHH"


def _cap_ratio() -> float:
    """DejaVu Sans Condensed's cap height over its em, measured by pillow's FreeType."""
    from PIL import ImageFont

    from cablebot.sandbox.render.fonts import REGULAR

    box = ImageFont.truetype(str(REGULAR), 200).getbbox("H")
    return (box[3] - box[1]) / 200


def _ink_runs(surface, rect, ink, paper):
    """Heights of the runs of rows inside ``rect`` (window pixels) with a pixel nearer ``ink``
    than ``paper`` (the zoom blurs edges: the midpoint is the glyph's edge)."""
    x0, y0, w, h = rect

    def inky(px):
        return sum((a - b) ** 2 for a, b in zip(px[:3], ink)) < sum((a - b) ** 2 for a, b in zip(px[:3], paper))

    rows = [any(inky(surface.get_at((x, y))) for x in range(x0 + 2, x0 + w - 2)) for y in range(y0 + 2, y0 + h - 2)]
    runs, n = [], 0
    for r in [*rows, False]:
        if r:
            n += 1
        elif n:
            runs.append(n)
            n = 0
    return runs


def _window_rect(app, kind):
    [(x, y, w, h)] = [r for k, r in app.painted.rects if k == kind]
    z = app.zoom
    return (round(x * z), round(y * z), round(w * z), round(h * z))


def test_projector_text_is_at_least_18_px_and_the_message_24_px():
    from cablebot.sandbox.app.layout import _STYLE, BODY_SIZE, MESSAGE_BG, MESSAGE_INK
    from cablebot.sandbox.app.window import App

    level = dataclasses.replace(load_level("lesson-1-words"), description=CAPS)
    app = App(level, headless=True, recompute="sync", physics=False, projector=True, size=(1280, 720))
    try:
        assert app.window.get_size() == (1280, 720)
        app.show_info = True
        app.frame(events=[])
        app.message = CAPS  # after the frame's own messages
        app.frame(events=[])
        cap = _cap_ratio()
        message = _ink_runs(app.window, _window_rect(app, "message"), MESSAGE_INK, MESSAGE_BG)
        [info] = [r for k, r in app.painted.rects if k == "info"]
        z = app.zoom
        body = _ink_runs(app.window, tuple(round(v * z) for v in info), (20, 22, 30), (255, 255, 255))
    finally:
        app.close()
    assert len(message) == 1 and message[0] >= 24 * cap - 1, (message, 24 * cap)
    assert body[-1] >= 18 * cap - 1, (body, 18 * cap)  # the description's line of capitals
    assert _STYLE["lesson"][0] == _STYLE["info"][0] == BODY_SIZE, "the lesson's text is body text too"


@given(st.tuples(st.integers(320, 2400), st.integers(240, 1600)), st.floats(0.25, 4),
       st.tuples(st.integers(640, 3840), st.integers(480, 2160)))
def test_the_window_never_exceeds_the_display(logical, zoom, desktop):
    size, k = fit_window(logical, zoom, desktop)
    assert size == logical and k <= zoom
    assert round(size[0] * k) <= desktop[0] * FILL + 1 and round(size[1] * k) <= desktop[1] * FILL + 1
    (w, h), z = projector(desktop)
    assert round(w * z) <= desktop[0] and round(h * z) <= desktop[1]


def test_a_resized_window_lays_the_room_and_the_panel_out_again(make_app):
    app = make_app(load_level("two-obstacles"), panel=True)
    for size in [(1000, 600), (700, 900), (1600, 900)]:
        app.resize(size)
        app.frame(events=[])
        sx, sy, sw, sh = app.split.scene
        px, py, pw, ph = app.split.panel
        assert app.window.get_size() == size
        assert (sw + pw == size[0] and sh == ph == size[1]) if app.split.side else (sh + ph == size[1])
        corners = [app.view.to_screen(p) for p in [(0, 0), (app.model.env.width, app.model.env.height)]]
        assert all(0 <= x <= sw and 0 <= y <= sh for x, y in corners), (size, corners)


def test_sketch_mode_does_not_move_the_room(make_app):
    app = make_app(load_level("lesson-1-words"), panel=True)
    app.frame(events=[])
    before = (app.view.to_screen((0, 0)), app.view.to_screen((200, 200)))
    from cablebot.sandbox.app.script import run_script

    run_script(app, [{"do": "key", "key": "w"}, *_drag_steps([(100, 160), (30, 160)])])
    assert app.controller.sketching
    assert (app.view.to_screen((0, 0)), app.view.to_screen((200, 200))) == before


def test_q_with_unsaved_edits_asks_first_and_q_again_quits(make_app):
    from cablebot.sandbox.app.script import run_script

    app = make_app(load_level("two-obstacles"))
    run_script(app, [{"do": "key", "key": "o"}])  # an edit: a square dropped
    assert app.controller.unsaved
    run_script(app, [{"do": "key", "key": "q"}])
    assert app.running and "unsaved" in app.message and "ctrl-s" in app.message
    run_script(app, [{"do": "key", "key": "q"}])
    assert not app.running
    calm = make_app(load_level("two-obstacles"))
    run_script(calm, [{"do": "key", "key": "q"}])
    assert not calm.running, "nothing to lose: q quits at once"


def test_a_fifth_sketch_keeps_the_last_four_with_their_numbers_and_colours(make_app):
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.render.sketch import sketch_lines

    app = make_app(load_level("lesson-1-words"))
    run_script(app, [{"do": "key", "key": "w"}])
    seen = {}
    for k in range(5):
        y = 150 + 8 * k
        run_script(app, _drag_steps([(100, y), (30, y)]))
        for line, colour in sketch_lines(app.model.sketch):
            if line.startswith("sketch "):
                n = int(line.split()[1].rstrip(":"))
                assert seen.setdefault(n, colour) == colour, f"sketch {n} changed its colour"
    assert app.model.sketch.numbers == [2, 3, 4, 5]
    assert len({seen[n] for n in (2, 3, 4, 5)}) == 4, "four kept sketches, four colours"


def test_the_scenario_clock_says_how_much_slower_than_real_time(make_app):
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.side import side_sections

    app = make_app(load_level("paper-fig10"), panel=True)
    run_script(app, [{"do": "key", "key": "m"}, {"do": "wait", "frames": 10}])

    def clock(frame_seconds):
        app.frame_seconds = frame_seconds  # the work a frame took (the physics included)
        lines = [x for s in side_sections(app, app.scene()) if s.kind == "detail" for x in s.lines]
        return [x for x in lines if "real time" in x]

    assert clock(1 / 60) == [], "at 60 frames a second the clock runs at real time"
    # a frame of 1/15 s advances the clock one 1/60 s tick: a quarter of real time
    [line] = clock(1 / 15)
    assert "0.25 x real time" in line


def test_sketch_modes_help_beside_a_lesson_is_read_whole_on_a_projector():
    """lesson-1-words, w then h on a 1280 x 720 projector: the mode bar, the message, the lesson's
    step and sketch mode's keys all fit the side panel; none is cut short ("every ray ...")."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("lesson-1-words"), headless=True, recompute="sync", physics=False, projector=True,
              size=(1280, 720))
    try:
        run_script(app, [{"do": "key", "key": "w"}, {"do": "key", "key": "h"}])
        app.frame(events=[])
        kinds = [k for k, _r in app.painted.rects]
    finally:
        app.close()
    assert {"modes", "message", "lesson", "info"} <= set(kinds)
    assert app.painted.cut == []


def test_explore_modes_help_in_a_lesson_is_never_cut_on_a_projector():
    """lesson-1-words on a 1280 x 720 projector, h in explore mode, before and after a step's long
    feedback: every row of the help is drawn (the help came after the lesson and lost its last
    rows, 'i' and 'q', then 'p' 'h' 'i' 'q'); the lesson below it gives way instead."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.model.modes import help_rows
    from tests.lesson_course import SOLUTIONS

    app = App(load_level("lesson-1-words"), headless=True, recompute="sync", physics=False, projector=True,
              size=(1280, 720))
    try:
        first = [step for kind, arg in SOLUTIONS["lesson-1-words"][0] if kind != "action" for step in
                 (_drag_steps(arg) if not isinstance(arg, str) else [])]
        for script in ([{"do": "key", "key": "h"}],
                       [{"do": "key", "key": "h"}, {"do": "key", "key": "w"}, *first, {"do": "key", "key": "x"},
                        {"do": "key", "key": "h"}]):
            run_script(app, script)
            app.frame(events=[])
            c = _Recorder()
            from cablebot.sandbox.app.side import draw_side

            painted = draw_side(app, c, app.scene())
            assert app.show_help and "info" not in painted.cut, painted.cut
            drawn = " ".join(c.texts)
            assert all(f"{k}: " in drawn for k, _what in help_rows("explore")), drawn
    finally:
        app.close()


def test_compares_verdict_stays_in_the_message_panel_until_the_next_action(make_app):
    """Issue 22: the verdict is the lesson's key sentence; frames, recomputes and the clock do not
    overwrite it (the diagnostics have their own corner), the next action does."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.side import side_sections
    from tests.lesson_course import COMMUTATOR, LOW

    app = make_app(load_level("lesson-3-homology"), panel=True)
    run_script(app, [{"do": "key", "key": "w"}, *_drag_steps(LOW), *_drag_steps(COMMUTATOR),
                     {"do": "key", "key": "c"}])
    verdict = app.message
    assert "homologous, not homotopic" in verdict
    run_script(app, [{"do": "wait", "frames": 120}, {"do": "wait", "until": "idle"}])
    [message] = [s for s in side_sections(app, app.scene()) if s.kind == "message"]
    assert message.lines == [verdict]
    [diag] = [s for s in side_sections(app, app.scene()) if s.kind == "diag"]
    assert not any("recomputed" in x or "fps" in x for x in message.lines) and diag.lines
    run_script(app, [{"do": "key", "key": "t"}])  # the next action: pull taut
    assert app.message != verdict


class _Recorder:
    """A canvas that keeps the texts drawn (the panel's layout needs no pixels)."""

    def __init__(self) -> None:
        self.texts: list[str] = []

    def panel(self, rect, color) -> None:
        pass

    def text(self, at, text, **kw) -> None:
        self.texts.append(text)


def test_a_cut_sketch_list_keeps_the_newest_sketches():
    """#22 left this: with a lesson, the help and four sketches the panel cut the last block,
    which dropped the newest sketch; now the oldest lines give way."""
    from cablebot.sandbox.app.layout import Section, draw_panel

    sketches = [f"sketch {i}: raw a b a^-1 -> reduced a b a^-1 H(a, b) = (0, 1)" for i in range(1, 5)]
    sections = [Section("lesson", ["a step " * 30]), Section("detail", sketches, newest_last=True)]
    c = _Recorder()
    painted = draw_panel(c, (0, 0, 300, 260), sections)
    assert painted.cut == ["detail"]
    assert any(t.startswith("sketch 4") for t in c.texts)  # the newest is shown
    assert any(t.startswith("... ") and t.endswith("earlier lines") for t in c.texts)
    c = _Recorder()
    draw_panel(c, (0, 0, 300, 260), [sections[0], Section("detail", sketches)])
    assert not any(t.startswith("sketch 4") for t in c.texts)  # a plain block keeps its head
