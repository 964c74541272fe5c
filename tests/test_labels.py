"""Pictures a student can follow: no label overlaps another label or a marker (issue 14).

Every built-in screenshot's scene is drawn on the recording canvas; each text call becomes a
box (its position, anchor, size and background, with the text-size estimate of
``sandbox/render/labels.py``, itself checked against pygame's real font metrics below), each marker
(anchors, tasks, the robot, representative points, crossing badges, path and tour ends) a box
too, and no two may overlap.  The boxes are recomputed from the trace, not taken from the
placer, so the placer is checked from outside.
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cablebot.core.level import builtin_levels, load_level
from cablebot.sandbox.controller.scene import level_scene
from cablebot.sandbox.render.canvas import RecordingCanvas
from cablebot.sandbox.render.fonts import em_px, pygame_font
from cablebot.sandbox.render.labels import LabelPlacer, around, circle_rect, overlap, text_rect, text_size
from cablebot.sandbox.render.scene import DEFAULT_LAYERS, draw_scene, info_fit, make_view
from tests.test_sketch import _drag_steps

pygame = pytest.importorskip("pygame")

MARKER_LAYERS = {"anchors", "tasks", "robot", "obstacles", "sketch", "tour"}


def _view(scene, layers, size=(800, 800)):
    n_lines, n_rows = info_fit(scene, layers, size)
    return make_view(scene.environment, size, sketch=scene.sketch is not None,
                     status_lines=n_lines, legend_rows=n_rows, lesson=bool(scene.lesson))


def _boxes(canvas):
    """Label boxes and marker boxes of a recorded drawing (screen pixels)."""
    v = canvas.view
    markers, labels, centres = [], [], set()
    for call in canvas.calls:
        if call.layer not in MARKER_LAYERS:
            continue
        if call.op == "circle" and call.args["fill"] is not None or call.op == "circle" and call.layer == "sketch":
            c = v.to_screen(call.args["center"])
            markers.append((circle_rect(c, call.args["radius"]), call))
            centres.add((round(c[0], 3), round(c[1], 3)))
        elif call.op == "polygon" and call.layer in ("tasks", "tour"):
            xs, ys = zip(*(v.to_screen(p) for p in call.args["points"]))
            markers.append(((min(xs), min(ys), max(xs), max(ys)), call))
    for call in canvas.calls:
        if call.op != "text" or call.layer == "info" or not call.args["text"]:
            continue
        a = call.args
        pos = a["pos"] if a["screen"] else v.to_screen(a["pos"])
        if (round(pos[0], 3), round(pos[1], 3)) in centres and a["anchor"] == "center":
            continue  # a badge's own number, inside its badge
        labels.append((text_rect(pos, a["text"], a["size"], a["anchor"], a["background"] is not None), call))
    return labels, markers


def _scenes():
    out = []
    for path in builtin_levels():
        out.append((path.stem, level_scene(load_level(path)), DEFAULT_LAYERS))
    from cablebot.sandbox.commands.screenshots import concept_scene

    out.append(("concept-homotopy", concept_scene(), frozenset({"rays", "obstacles", "sketch", "info"})))
    return out


def _app_scenes():
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App
    from tests.test_sketch import A_B_AINV, _drag_steps

    app = App(load_level("paper-fig15"), headless=True, recompute="sync", physics=False)
    try:
        run_script(app, [{"do": "key", "key": "space"}])
        app.playback.t = 0.3 * app.playback.duration  # mid-tour: some tasks done
        tour = app.scene()
        assert tour.tasks_done and tour.tour
        tour_view = app.view
    finally:
        app.close()
    app = App(load_level("two-obstacles"), headless=True, recompute="sync", physics=False)
    try:
        run_script(app, [{"do": "key", "key": "w"}, *_drag_steps(A_B_AINV)])
        sketch, sketch_view = app.scene(), app.view
    finally:
        app.close()
    return [("app-tour", tour, tour_view), ("app-sketch", sketch, sketch_view)]


@pytest.fixture(scope="module")
def drawings():
    out = []
    for name, scene, layers in _scenes():
        canvas = RecordingCanvas(_view(scene, layers))
        draw_scene(canvas, scene, layers)
        out.append((name, canvas))
    for name, scene, view in _app_scenes():
        canvas = RecordingCanvas(view)
        draw_scene(canvas, scene, DEFAULT_LAYERS)
        out.append((name, canvas))
    return out


def test_no_label_overlaps_another_label_or_a_marker(drawings):
    problems = []
    for name, canvas in drawings:
        labels, markers = _boxes(canvas)
        assert labels and markers, name
        for (r1, c1), (r2, c2) in itertools.combinations(labels, 2):
            if overlap(r1, r2) > 0:
                problems.append(f"{name}: label {c1.args['text']!r} overlaps label {c2.args['text']!r}")
        for (r1, c1), (r2, c2) in itertools.product(labels, markers):
            if overlap(r1, r2) > 0:
                problems.append(f"{name}: label {c1.args['text']!r} ({c1.layer}) covers a "
                                f"{c2.layer} marker at {c2.args.get('center')}")
    assert not problems, "\n".join(problems)


def test_text_size_estimate_bounds_the_real_font(drawings):
    pygame.font.init()
    fonts = {}
    for name, canvas in drawings:
        for call in canvas.in_layer("", "text") + [c for c in canvas.calls if c.op == "text"]:
            text, size = call.args["text"], call.args["size"]
            font = fonts.setdefault(size, pygame_font(em_px(size)))  # what the canvas draws with
            w, h = font.size(text)
            ew, eh = text_size(text, size)
            assert w <= ew and h <= eh + 4, (name, text, size, (w, h), (ew, eh))


def test_placer_takes_the_first_free_candidate_and_avoids_obstacles():
    p = LabelPlacer((0, 0, 400, 400))
    p.block_circle((100, 100), 10)
    cands = around((100, 100), 12)
    first = p.place(cands, "t1", 18)
    assert first == cands[0]
    second = p.place(cands, "t2", 18)  # the first spot is taken now
    assert second != first and overlap(text_rect(*second[:1], "t2", 18, second[1]),
                                       text_rect(*first[:1], "t1", 18, first[1])) == 0
    p.avoid((100, 80, 200, 100))  # an obstacle up and to the right
    third = p.place(around((100, 100), 12, rings=2), "t3", 18)
    assert overlap(text_rect(third[0], "t3", 18, third[1]), (100, 80, 200, 100)) == 0


def test_out_of_bounds_candidates_lose():
    p = LabelPlacer((0, 0, 100, 100))
    pos, anchor = p.place([((99, 50), "midleft"), ((50, 50), "center")], "long label", 20)
    assert pos == (50, 50)


def _first_fit(placed, markers, soft, bounds, labels):
    """Reference placement: plain Python over every box, no memo (the greedy rule of the
    module docstring): the first candidate clear of all taken boxes, in bounds and off the
    boxes to avoid; else the least (hard, soft) overlap, earliest first."""
    taken = list(markers)
    for cands, text, size in labels:
        costs = []
        for pos, anchor in cands:
            r = text_rect(pos, text, size, anchor)
            area = (r[2] - r[0]) * (r[3] - r[1])
            hard = sum(overlap(r, b) for b in taken) + area - overlap(r, bounds)
            costs.append((hard, sum(overlap(r, b) for b in soft), r))
        free = [i for i, (h, s, _r) in enumerate(costs) if h <= 1e-9 and s <= 1e-9]
        best = free[0] if free else min(range(len(costs)), key=lambda i: costs[i][:2])
        placed.append((best, costs))
        taken.append(costs[best][2])
    return placed


def _placed(markers, soft, bounds, labels):
    p = LabelPlacer(bounds)
    for m in markers:
        p.block(m)
    for s in soft:
        p.avoid(s)
    return [p.place(cands, text, size) for cands, text, size in labels]


@pytest.mark.parametrize("seed", range(6))
def test_placer_matches_plain_first_fit_before_and_after_a_marker_moves(seed):
    """The memo looks only at boxes near a label's candidates: its placements must equal a
    plain first fit over every box, also when one marker moved between two frames (a drag)."""
    import random

    rnd = random.Random(seed)
    bounds = (0.0, 0.0, 300.0, 300.0)
    pts = [(rnd.uniform(0, 300), rnd.uniform(0, 300)) for _ in range(12)]
    soft = [(x - 20, y - 15, x + 25, y + 10) for x, y in (rnd.choice(pts) for _ in range(4))]
    labels = [(around(p, 10, rings=2), f"o{i}", rnd.choice((18, 24))) for i, p in enumerate(pts)]
    for frame in range(4):
        k = rnd.randrange(len(pts))  # a drag: one marker (and its label's candidates) moves
        pts[k] = (pts[k][0] + rnd.uniform(-15, 15), pts[k][1] + rnd.uniform(-15, 15))
        labels[k] = (around(pts[k], 10, rings=2), labels[k][1], labels[k][2])
        markers = [circle_rect(p, 5) for p in pts]
        got = _placed(markers, soft, bounds, labels)
        for (cands, _t, _s), g, (best, costs) in zip(labels, got, _first_fit([], markers, soft, bounds, labels)):
            i = cands.index(g)
            assert i == best or costs[i][:2] == pytest.approx(costs[best][:2], abs=1e-6), (frame, i, best)


def test_a_moved_marker_re_places_only_the_labels_it_can_reach(monkeypatch):
    """A drag moves one marker: labels whose candidates cannot reach it keep their placement
    from the memo; only the moved marker's own label is worked out again."""
    from cablebot.sandbox.render import labels as mod

    calls = []
    choose = mod.LabelPlacer._choose
    monkeypatch.setattr(mod.LabelPlacer, "_choose", lambda self, *a: calls.append(1) or choose(self, *a))
    pts = [(50.5, 50.5), (250.5, 50.5), (50.5, 250.5), (250.5, 250.5)]

    def frame():
        p = LabelPlacer((0, 0, 300, 300))
        for q in pts:
            p.block_circle(q, 6)
        return [p.place(around(q, 11), f"memo-{i}", 18) for i, q in enumerate(pts)]

    frame()
    pts[3] = (243.25, 257.75)  # the dragged marker
    calls.clear()
    frame()
    assert len(calls) == 1
    calls.clear()
    frame()  # the same frame again: nothing to work out
    assert calls == []


@given(st.lists(st.text(alphabet="abmwW il.,|:()0123456789^-", min_size=1, max_size=12), max_size=40),
       st.sampled_from([14, 17, 18, 20]), st.integers(40, 800))
def test_wrap_px_is_the_greedy_wrap_measured_line_by_line(words, size, width):
    """Widths kept word by word equal the whole line's measure: every line fits (a word wider
    than the line is cut between characters, so only a single character can be wider), nothing
    is lost, and the next line's first word would not have fitted on it."""
    from cablebot.sandbox.render.legend import wrap_px

    lines = wrap_px(" ".join(words), size, width)
    assert "".join("".join(lines).split()) == "".join(" ".join(words).split())
    for i, line in enumerate(lines):
        assert text_size(line, size)[0] <= width or len(line) == 1
        if i + 1 < len(lines):
            assert text_size(line + " " + lines[i + 1].split()[0], size)[0] > width


def test_a_word_wider_than_the_panel_is_cut_not_run_off() -> None:
    # #25 left this: the message panel ran a long path (coordinates without spaces) off its edge
    from cablebot.sandbox.render.legend import wrap_px

    word = "(12.5,40.0)->(80.0,110.0)->(150.0,40.0)->(190.0,180.0)" * 3
    lines = wrap_px(f"tour path {word} done", 18, 300)
    assert len(lines) > 3 and all(text_size(line, 18)[0] <= 300 for line in lines)
    assert "".join(lines).replace(" ", "") == f"tourpath{word}done"


@pytest.mark.parametrize("seed", range(3))
def test_obstacle_boxes_to_avoid_are_the_boxes_of_their_screen_points(seed):
    """The placer's boxes to avoid come from each polygon's world bounds: they must be the
    boxes of the obstacle's corners on screen (the flip of y included)."""
    from cablebot.sandbox.render.labels import scene_placer
    from cablebot.sandbox.render.scene import Scene
    from tests.scenes import random_environment

    env = random_environment(12, seed)
    view = make_view(env, (700, 640))
    p = scene_placer(view, Scene(env, ()), {"obstacles"}, 170, 110)
    got = p._boxes["soft"][: p._count["soft"]].tolist()
    for box, o in zip(got, env.obstacles, strict=True):
        xs, ys = zip(*(view.to_screen(q) for q in o.points))
        assert box == [min(xs), min(ys), max(xs), max(ys)]


# -- panels (issue 22): nothing a person must read covers a label, a ray letter or an anchor ----------
PANEL_STATES = [
    ("lesson-1-words", [{"do": "key", "key": "w"}, *_drag_steps([(100, 160), (30, 160)])]),
    ("two-obstacles", [{"do": "key", "key": "h"}, {"do": "key", "key": "i"}]),
    ("paper-fig10", [{"do": "key", "key": "m"}, {"do": "wait", "frames": 90}]),
    ("paper-fig10", [{"do": "mouse_down", "world": [35, 125]}, {"do": "mouse_move", "world": [35, 150]},
                     *({"do": "mouse_move", "world": [35 + 10 * k, 150]} for k in range(1, 9))]),  # mid-drag
    ("lesson-6-moving", [{"do": "key", "key": "return"}]),
    ("cluttered-20", []),
]


def _recorded_window(name, steps, size):
    """The window (side panel, projector layout at ``size``) after ``steps``; its scene recorded."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level(name), headless=True, recompute="sync", physics=False, panel=True, projector=True,
              size=size)
    try:
        run_script(app, steps)
        app.draw()
        canvas = RecordingCanvas(app.view)
        scene = app.scene()
        draw_scene(canvas, scene, app.controller.shown_layers())
        return app.split, app.painted, canvas
    finally:
        app.close()


@pytest.mark.parametrize("name, steps, size", [(n, s, (1280, 720)) for n, s in PANEL_STATES]
                         + [(*PANEL_STATES[1], (1920, 1080))],
                         ids=[f"{n}-{i}" for i, (n, _s) in enumerate(PANEL_STATES)] + ["two-obstacles-1080p"])
def test_no_panel_covers_a_label_a_ray_letter_or_an_anchor(name, steps, size):
    split, painted, canvas = _recorded_window(name, [dict(s) for s in steps], size)
    sx, sy, sw, sh = split.scene
    labels, markers = _boxes(canvas)
    anchors = [r for r, call in markers if call.layer == "anchors"]
    assert labels and anchors
    panels = [(kind, (x, y, x + w, y + h)) for kind, (x, y, w, h) in painted.rects]
    assert {k for k, _ in panels} >= {"modes", "diag"}
    # the scene draws no text box of its own over the room: lesson, sketch words, scenario, drag stages
    in_scene = [c for c in canvas.calls if c.op == "panel" and c.layer in ("scenario", "sketch")]
    assert not in_scene, [c.layer for c in in_scene]
    for rect, call in labels + [(r, None) for r in anchors]:
        what = call.args["text"] if call is not None else "an anchor"
        assert rect[2] <= sx + sw + 1, f"{what} sticks out of the room's part of the window into the panel"
        for kind, p in panels:
            assert overlap(rect, p) == 0, f"the {kind} panel covers {what!r}"


def _title_calls(canvas):
    return [c for c in canvas.calls if c.op == "text" and c.layer == "info" and tuple(c.args["pos"]) == (10, 14)]


@pytest.mark.parametrize("path", builtin_levels(), ids=lambda p: p.stem)
def test_every_title_is_read_whole_in_the_widgets_picture_and_on_a_projector(path):
    """Issue 22: no title is cut.  In the widget's 560-px picture the band above the room draws it
    whole at a size that fits; in the window on a 1280 x 720 projector (a 480-px-wide room at zoom
    1.5) too, or, when even the smallest title size is too wide, the side panel shows it whole."""
    from cablebot.sandbox.app.side import side_sections
    from cablebot.sandbox.app.window import App

    level = load_level(path)
    title = level.title or level.name
    scene = level_scene(level)
    canvas = RecordingCanvas(_view(scene, DEFAULT_LAYERS, (560, 560)))
    draw_scene(canvas, scene, DEFAULT_LAYERS)
    [call] = _title_calls(canvas)
    a = call.args
    assert a["text"] == title and a["size"] >= 18
    assert text_rect(a["pos"], a["text"], a["size"], a["anchor"])[2] <= 560 - 10, "the title runs off the picture"

    app = App(level, headless=True, recompute="sync", physics=False, panel=True, projector=True, size=(1280, 720))
    try:
        app.draw()
        scene = app.scene()
        canvas = RecordingCanvas(app.view)
        draw_scene(canvas, scene, app.controller.shown_layers())
        drawn = [c.args for c in _title_calls(canvas) if c.args["text"]]
        sections = [s for s in side_sections(app, scene) if s.kind in ("info", "lesson")]
        beside = [s for s in sections if title in s.lines or s.title == title]
        if drawn:
            [a] = drawn
            assert a["text"] == title and a["size"] >= 18
            right = text_rect(a["pos"], a["text"], a["size"], a["anchor"])[2]
            assert right <= app.split.scene[2], f"the title runs {right - app.split.scene[2]:.0f} px under the panel"
        else:
            assert beside, "the title is neither above the room nor beside it"
        assert not {"info", "lesson"} & set(app.painted.cut)
    finally:
        app.close()


def _crosses(rect, a, b):
    """Does the segment a-b (screen pixels) pass through the inside of ``rect``? Sampled every pixel."""
    import math

    n = max(1, math.ceil(math.dist(a, b)))
    return any(rect[0] < a[0] + (b[0] - a[0]) * k / n < rect[2] and rect[1] < a[1] + (b[1] - a[1]) * k / n < rect[3]
               for k in range(n + 1))


@pytest.mark.parametrize("frames", [90, 600])
@pytest.mark.parametrize("window", [True, False], ids=["projector-window", "picture"])
def test_no_scenario_arrow_runs_through_a_label(frames, window):
    """Issue 22: paper-fig10 playing its scenarios, the motion arrows (drawn over the scene) cross no
    cable label, ray letter or obstacle name: the placer takes them as lines to keep clear of."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.render.canvas import arrow_head

    app = App(load_level("paper-fig10"), headless=True, recompute="sync", physics=False, panel=window,
              projector=window, size=(1280, 720) if window else (800, 800))
    try:
        run_script(app, [{"do": "key", "key": "m"}])
        app.controller.run_scenarios(frames / 60, 1 / 60)  # the clock of `frames` frames, undrawn (13 s -> 1 s)
        assert app.model.scenario.t == pytest.approx((frames + 1) / 60)  # as after the frames
        canvas = RecordingCanvas(app.view)
        draw_scene(canvas, app.scene(), app.controller.shown_layers())
    finally:
        app.close()
    v = canvas.view
    lines = []
    for call in canvas.calls:
        if call.layer == "scenario" and call.op == "arrow":
            s, e = v.to_screen(call.args["start"]), v.to_screen(call.args["end"])
            base, left, right = arrow_head(s, e)
            lines += [(s, e), (left, right), (left, e), (right, e)]
        elif call.layer == "scenario" and call.op == "polyline" and not call.args["closed"]:
            pts = [v.to_screen(p) for p in call.args["points"]]
            lines += list(zip(pts, pts[1:]))
    assert lines, "the scenario draws its motion arrows"
    labels, _markers = _boxes(canvas)
    assert any("b3:" in call.args["text"] for _r, call in labels)
    for rect, call in labels:
        if call.layer == "scenario":
            continue  # the overlay's own stage markers sit on the paths by design
        for a, b in lines:
            assert not _crosses(rect, a, b), f"a motion arrow runs through {call.args['text']!r}"


@pytest.mark.parametrize("t", [5.0, 11.0, 18.0])
@pytest.mark.parametrize("window", [True, False], ids=["projector-window", "picture"])
def test_no_label_sits_under_a_face_area(t, window):
    """#22 (helper's look at paper-fig10 playing): at the end of each scenario the pinched loop's
    'face k: area' texts, drawn over the scene, covered b2's and b4's labels; the placer now keeps
    every label off them."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.render.overlays import face_labels

    app = App(load_level("paper-fig10"), headless=True, recompute="sync", physics=False, panel=window,
              projector=window, size=(1280, 720) if window else (800, 800))
    try:
        run_script(app, [{"do": "key", "key": "m"}])
        app.controller.scrub(t)
        canvas = RecordingCanvas(app.view)
        draw_scene(canvas, app.scene(), app.controller.shown_layers())
        faces = face_labels(app.scene().scenario)
    finally:
        app.close()
    assert len(faces) == 2
    labels, _markers = _boxes(canvas)
    face_boxes = [r for r, call in labels if call.args["text"].startswith("face ")]
    others = [(r, call.args["text"]) for r, call in labels if not call.args["text"].startswith("face ")]
    assert len(face_boxes) == 2 and any(text.startswith("b2") for _r, text in others)
    for f in face_boxes:
        for r, text in others:
            assert overlap(f, r) == 0, (text, r, f)
