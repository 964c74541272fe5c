"""Renderer: the view transform, draw traces of the scene content, golden screenshots, CLI."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import builtin_levels, load_level, parse_level
from cablebot.sandbox.cli import main
from cablebot.sandbox.controller.scene import level_scene
from cablebot.sandbox.render.canvas import RecordingCanvas
from cablebot.sandbox.render.palette import HIGHLIGHT_FILL, over_white
from cablebot.sandbox.render.scene import DEFAULT_LAYERS, LAYERS, draw_scene, make_view, parse_layers, render_surface
from cablebot.sandbox.render.view import View
from tests.scenes import SQUARE

pygame = pytest.importorskip("pygame")

ROOT = Path(__file__).resolve().parents[1]
SCREENSHOTS = ROOT / "screenshots"
TOLERANCE = 0.01
"""Largest share of pixels that may differ from the golden image (fonts, anti-aliasing)."""



@pytest.fixture(scope="module")
def square():
    return parse_level(SQUARE)


@pytest.fixture(scope="module")
def trace(square):
    canvas = RecordingCanvas(make_view(square.environment))
    scene = level_scene(square, layers=frozenset(LAYERS))
    draw_scene(canvas, scene, frozenset(LAYERS))
    return canvas, scene


@given(st.floats(0, 200), st.floats(0, 200), st.integers(200, 1600), st.integers(200, 1600))
def test_view_round_trip_and_y_up(x, y, w, h):
    v = View(200, 200, (w, h), margin=30, top=20, bottom=40)
    sx, sy = v.to_screen((x, y))
    bx, by = v.to_world((sx, sy))
    assert math.isclose(bx, x, abs_tol=1e-9) and math.isclose(by, y, abs_tol=1e-9)
    assert 0 <= sx <= w and 20 <= sy <= h - 40
    assert v.to_screen((x, y + 1))[1] < sy  # y up in the world is up on the screen


def test_view_keeps_aspect_ratio():
    v = View(400, 100, (800, 800), margin=0)
    (x0, y0), (x1, y1) = v.to_screen((0, 0)), v.to_screen((400, 100))
    assert math.isclose((x1 - x0) / (y0 - y1), 4.0)


def test_trace_obstacles_reps_and_rays(trace, square):
    canvas, _ = trace
    (o,) = square.environment.obstacles
    polys = canvas.in_layer("obstacles", "polygon")
    assert [p.args["points"] for p in polys] == [list(o.points)]
    assert [c.args["center"] for c in canvas.in_layer("obstacles", "circle")] == [o.rep]
    assert [t.args["text"] for t in canvas.in_layer("obstacles", "text")] == ["a"]
    (ray,) = canvas.in_layer("rays", "polyline")
    assert ray.args["points"] == [o.rep, (o.rep[0], 200.0)] and ray.args["dashed"]
    assert [t.args["text"] for t in canvas.in_layer("rays", "text")] == ["a"]


def test_trace_anchors_numbered_in_order(trace, square):
    canvas, _ = trace
    assert [c.args["center"] for c in canvas.in_layer("anchors", "circle")] == list(square.anchors)
    assert [t.args["text"] for t in canvas.in_layer("anchors", "text")] == ["c1", "c2", "c3", "c4"]


def test_trace_cables_carry_their_words(trace, square):
    canvas, scene = trace
    lines = canvas.in_layer("cables", "polyline")
    assert len(lines) == 4
    labels = [t.args["text"] for t in canvas.in_layer("cables", "text")]
    for i, line in enumerate(lines):
        pts = line.args["points"]
        assert pts[0] == square.robot and pts[-1] == square.anchors[i]
        word = str(homotopy_word(pts, square.environment)) or "(empty)"
        assert labels[i] == f"b{i + 1}: {word}"
        # the cable is taut in the level's own class
        assert homotopy_word(pts, square.environment) == homotopy_word(square.cables[i], square.environment)


def test_trace_workspaces_one_highlighted_with_area(trace):
    canvas, scene = trace
    (faint,) = canvas.in_layer("workspaces", "polygons")
    hi = canvas.in_layer("workspaces", "polygon")
    assert len(faint.args["polys"]) + 1 == len(scene.workspaces) >= 4  # four wrapped sides
    assert len(hi) == 1 and hi[0].args["fill"] == over_white(HIGHLIGHT_FILL)
    outlines = canvas.in_layer("workspaces", "polyline")
    assert outlines[-1].args["points"] == hi[0].args["points"] and outlines[-1].args["width"] == 3
    others = [b for k, b in enumerate(scene.workspaces) if k != scene.highlight]
    assert faint.args["polys"] == [[tuple(map(float, p)) for p in b.ring] for b in others]
    b = scene.workspaces[scene.highlight]
    assert hi[0].args["points"] == [tuple(map(float, p)) for p in b.ring]
    info = " ".join(t.args["text"] for t in canvas.in_layer("info", "text"))
    assert f"area {b.area:.0f}" in info and f"length {b.length:.1f}" in info
    assert f"workspace #{scene.highlight + 1}/{len(scene.workspaces)}" in info


def test_trace_tasks_robot_statics(trace, square):
    canvas, scene = trace
    assert [t.args["text"] for t in canvas.in_layer("tasks", "text")] == ["t1", "t2"]
    assert [c.args["center"] for c in canvas.in_layer("robot", "circle")] == [square.robot]
    arrows = canvas.in_layer("statics", "arrow")
    assert arrows and all(a.args["start"] == square.robot for a in arrows)
    # tensions balance: the arrow vectors sum to zero (§III-B, no external load)
    sx = sum(a.args["end"][0] - a.args["start"][0] for a in arrows)
    sy = sum(a.args["end"][1] - a.args["start"][1] for a in arrows)
    assert abs(sx) < 1e-6 and abs(sy) < 1e-6


def test_trace_graph_layer_draws_every_edge_once(square):
    scene = level_scene(square, layers=frozenset(LAYERS))
    canvas = RecordingCanvas(make_view(square.environment))
    draw_scene(canvas, scene, {"graph"})
    g = scene.graph
    assert len(canvas.in_layer("graph", "polyline")) == g.n_edges
    assert {c.layer for c in canvas.calls} == {"", "bounds", "graph"}


def test_layers_off_draw_nothing(square):
    scene = level_scene(square)
    canvas = RecordingCanvas(make_view(square.environment))
    draw_scene(canvas, scene, DEFAULT_LAYERS - {"cables", "rays"})
    assert not canvas.in_layer("cables") and not canvas.in_layer("rays")
    assert canvas.in_layer("obstacles")


@pytest.mark.parametrize("text, expected", [
    (None, DEFAULT_LAYERS),
    ("all", frozenset(LAYERS)),
    ("+graph", DEFAULT_LAYERS | {"graph"}),
    ("-rays,-info", DEFAULT_LAYERS - {"rays", "info"}),
    ("obstacles,anchors", frozenset({"obstacles", "anchors"})),
])
def test_parse_layers(text, expected):
    assert parse_layers(text) == expected


def test_parse_layers_rejects_unknown():
    from cablebot.core.errors import CablebotError

    with pytest.raises(CablebotError, match="unknown layer 'walls'"):
        parse_layers("obstacles,walls")


def _differing(a, b) -> float:
    """Share of pixels whose colour differs by more than 48 in some channel."""
    import numpy as np

    x = pygame.surfarray.array3d(a).astype(int)
    y = pygame.surfarray.array3d(b).astype(int)
    assert x.shape == y.shape, f"sizes differ: {x.shape} vs {y.shape}"
    return float(np.mean(np.abs(x - y).max(axis=2) > 48))


LEVELS = [p.stem for p in builtin_levels() if not load_level(p).scenarios]
"""Levels with scenarios are pictured as small multiples (tests/test_render_scenarios.py)."""


@pytest.mark.parametrize("name", LEVELS)
def test_golden_screenshot(name):
    golden = SCREENSHOTS / f"{name}.png"
    assert golden.exists(), f"{golden.name} missing: run `cablebot screenshots`"
    now = render_surface(level_scene(load_level(name)))
    ratio = _differing(now, pygame.image.load(str(golden)))
    assert ratio <= TOLERANCE, f"{name}: {ratio:.2%} of pixels differ; if intended, run `cablebot screenshots`"


def test_golden_comparison_sees_a_moved_obstacle(square):
    before = render_surface(level_scene(square))
    no_cables = {k: v for k, v in SQUARE.items() if k != "cables"}
    moved = parse_level({**no_cables, "obstacles": [{"id": "a", "rep": [70, 130],
                         "points": [[50, 110], [90, 110], [90, 150], [50, 150]]}]})
    assert _differing(before, render_surface(level_scene(moved))) > TOLERANCE
    assert _differing(before, render_surface(level_scene(square))) == 0.0  # deterministic


def test_render_command_writes_png(tmp_path, square):
    from cablebot.core.level import save_level

    path = save_level(square, tmp_path / "sq.json")
    out = tmp_path / "out.png"
    assert main(["render", str(path), "-o", str(out), "--layers", "all", "--size", "400x300",
                 "--workspace", "1"]) == 0
    assert pygame.image.load(str(out)).get_size() == (400, 300)


@pytest.mark.parametrize("args, fragment", [
    (["--workspace", "99"], "--workspace 99: the level has"),
    (["--layers", "nope"], "unknown layer 'nope'"),
    (["-o", "x.jpg"], "must be a .png"),
])
def test_render_command_errors(tmp_path, square, capsys, args, fragment):
    from cablebot.core.level import save_level

    path = save_level(square, tmp_path / "sq.json")
    assert main(["render", str(path), *args]) == 2
    assert fragment in capsys.readouterr().err


def test_render_command_unknown_level(capsys):
    assert main(["render", "no-such-level"]) == 2
    assert "no-such-level" in capsys.readouterr().err


def test_tour_gif_records_the_tour(tmp_path, square):
    from PIL import Image

    from cablebot.core.tour import plan_tour
    from cablebot.sandbox.render.gif import write_tour_gif

    plan = plan_tour(square)
    path = write_tour_gif(square, plan, tmp_path / "tour.gif", frames=12, size=(240, 240))
    with Image.open(path) as im:
        assert im.format == "GIF" and im.size == (240, 240)
        assert im.n_frames == min(12, len(plan.samples)) >= 2
        im.seek(0)
        first = im.convert("RGB").tobytes()
        im.seek(im.n_frames // 2)
        middle = im.convert("RGB").tobytes()
    assert first != middle  # the robot moved



def test_concept_picture_same_homology_different_words():
    """The two sketched paths: same ends, same H-signature, other words; crossings numbered."""
    from cablebot.core.homotopy import homology_vector
    from cablebot.sandbox.commands.screenshots import concept_scene

    scene = concept_scene()
    canvas = RecordingCanvas(make_view(scene.environment, sketch=True))
    draw_scene(canvas, scene, frozenset(LAYERS))
    lines = [c for c in canvas.in_layer("sketch", "polyline") if c.args["width"] == 3]
    assert len(lines) == 2
    env = scene.environment
    pts = [c.args["points"] for c in lines]
    assert pts[0][0] == pts[1][0] and pts[0][-1] == pts[1][-1]  # same ends
    words = [homotopy_word(p, env) for p in pts]
    homs = [tuple(homology_vector(p, env)) for p in pts]
    assert homs[0] == homs[1] == (0, 0) and words[0] != words[1]  # homologous, not homotopic
    assert [str(w) for w in words] == ["(empty)", "a b a^-1 b^-1"]
    texts = [t.args["text"] for t in canvas.in_layer("sketch", "text")]
    assert ["1", "2", "3", "4"] == [t for t in texts if t.isdigit()]  # crossings in order
    assert ["a", "b", "a^-1", "b^-1"] == [t for t in texts if t in ("a", "b", "a^-1", "b^-1")]
    assert canvas.in_layer("sketch", "arrow")  # which way each path runs
    assert "not homotopic" in scene.status and "same H-signature" in scene.status
    assert (SCREENSHOTS / "concept-homotopy.png").exists()


def test_screenshots_command_writes_the_golden_file_names(tmp_path):
    assert main(["screenshots", "--only", "one-square", "--out", str(tmp_path)]) == 0
    now = pygame.image.load(str(tmp_path / "one-square.png"))
    assert _differing(now, pygame.image.load(str(SCREENSHOTS / "one-square.png"))) <= TOLERANCE
    assert main(["screenshots", "--only", "no-such-level", "--out", str(tmp_path)]) == 2


def test_render_command_draws_the_tour(tmp_path, square, capsys):
    from cablebot.core.level import save_level

    path = save_level(square, tmp_path / "sq.json")
    plain, toured = tmp_path / "plain.png", tmp_path / "tour.png"
    assert main(["render", str(path), "-o", str(plain)]) == 0
    assert main(["render", str(path), "-o", str(toured), "--tour"]) == 0
    assert _differing(pygame.image.load(str(plain)), pygame.image.load(str(toured))) > 0


def test_view_doctest():
    import doctest

    import cablebot.sandbox.render.view

    assert doctest.testmod(cablebot.sandbox.render.view).failed == 0


def test_pending_recompute_dashes_the_highlight(square):
    scene = level_scene(square)
    scene.pending = True
    canvas = RecordingCanvas(make_view(square.environment))
    draw_scene(canvas, scene, {"workspaces"})
    assert canvas.in_layer("workspaces", "polyline")[-1].args["dashed"]


def test_scenario_level_without_cables_highlights_the_best_expected_workspace():
    from cablebot.core.level import load_level
    from cablebot.core.reconfigure import expectations
    from cablebot.sandbox.controller.scene import level_scene

    level = load_level("paper-fig11")
    scene = level_scene(level)
    ranked = expectations(level.environment, level.anchors, scene.workspaces, level.scenarios, cables=False)
    chosen = scene.workspaces[scene.highlight]
    assert tuple(chosen.words) == tuple(ranked[0].current.words)
    assert scene.highlight != 0  # not simply the largest current workspace
