"""Scene building (add, delete, reshape obstacles, resize the room) with undo and redo, through the
model, the app's keys and mouse, and the notebook widget; every edited scene saves to a loadable level."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

from cablebot.core.level import load_level, parse_level, save_level
from cablebot.sandbox.model.editing import SHAPES, EditError, shape_points
from cablebot.sandbox.model.model import Model


def _loadable(m: Model) -> None:
    """The oracle for "always loadable": the level check itself, on the settled scene."""
    m.settle()
    level = m.to_level()
    assert parse_level(level.to_dict()) == level


def _cables_clear(m: Model) -> None:
    """No settled cable passes through an obstacle (shapely), and each runs robot -> its anchor."""
    m.settle()
    for c, a in zip(m.cables, m.anchors):
        assert c[0] == m.robot and c[-1] == a
        for o in m.env.obstacles:
            inner = o.polygon.buffer(-1e-6)
            assert not LineString(c).intersects(inner), (o.id, c)


@pytest.fixture
def model():
    m = Model(load_level("paper-fig7"))
    yield m
    m.close()


@pytest.mark.parametrize("kind", sorted(SHAPES))
def test_dropped_shapes_are_obstacles_of_their_size(model, kind):
    oid = model.drop_shape(kind, (100, 60), 20)
    o = model.env.obstacle(oid)
    assert oid == "c" and Polygon(o.points).equals(Polygon(shape_points(kind, (100, 60), 20)))
    assert Polygon(o.points).contains(Polygon([o.rep, o.rep, o.rep]).centroid.buffer(1e-9))
    _loadable(model)
    _cables_clear(model)


def test_a_cable_under_a_new_obstacle_slides_off_and_wraps_it(model):
    """b3 runs from the robot over b's top to c3; a block dropped on it: b3 now wraps the block."""
    before = [str(w) for w in model.words()]
    model.add_obstacle([(95, 70), (115, 70), (115, 90), (95, 90)])
    model.settle()
    after = [str(w) for w in model.words()]
    assert after != before and "c" in after[2]
    _cables_clear(model)


def test_corners_clicked_one_by_one_make_an_obstacle():
    from cablebot.sandbox.model.pointer import Pointer

    m = Model(load_level("paper-fig7"))
    p = Pointer(m)
    p.tool = "edit"
    for corner in [(140, 60), (170, 60), (155, 90)]:
        p.press(corner, radius=2)
    assert len(p.draft) == 3 and p.draft_paths()
    assert p.press((140.5, 60.5), radius=2) == "added obstacle c"
    assert m.env.obstacle("c").points == ((140.0, 60.0), (170.0, 60.0), (155.0, 90.0))
    assert "free space" in p.press((100, 105), radius=2)  # a corner inside b is refused
    _loadable(m)


def test_corner_drags_are_refused_with_the_reason(model):
    a = model.env.obstacle("a")
    with pytest.raises(EditError, match="obstacle b: overlaps obstacle a"):
        model.move_vertex("a", 1, (90, 115))  # (55, 115) into b
    with pytest.raises(EditError, match="crosses or touches itself"):
        model.move_vertex("a", 0, (60, 127))  # across the opposite side
    with pytest.raises(EditError, match="robot"):
        model.move_vertex("a", 0, (65, 40))  # over the robot at (60, 60)
    assert model.env.obstacle("a") == a
    model.move_vertex("a", 0, (15, 110))
    assert model.env.obstacle("a").points[0] == (15.0, 110.0)
    _loadable(model)


def test_removing_an_obstacle_drops_its_letter(model):
    assert "b" in str(model.words()[2])
    model.remove_obstacle("b")
    model.settle()
    assert all("b" not in str(w) for w in model.words()) and model.env.ids == ("a", "g")
    _cables_clear(model)
    with pytest.raises(EditError, match="no obstacle 'b'"):
        model.remove_obstacle("b")


def test_resizing_the_room_keeps_anchors_on_their_walls(model):
    model.resize_room(300, 240)
    assert model.anchors == [(0, 0), (0, 240.0), (300.0, 240.0), (300.0, 0)]
    _loadable(model)
    _cables_clear(model)
    with pytest.raises(EditError, match="outside the bounds"):
        model.resize_room(150, 240)  # g reaches x = 160


def test_an_edit_drops_the_expectations_and_blocked_scenarios():
    m = Model(load_level("paper-fig10"))
    assert m.level.expect and len(m.level.scenarios) == 3
    m.remove_obstacle("g")
    assert not m.level.expect and len(m.level.scenarios) == 3  # g never moves
    m.remove_obstacle("b")  # P2 moves b; without it P1 and P3 no longer sum to probability 1
    assert m.level.scenarios == ()
    _loadable(m)


def test_undo_and_redo_every_kind_of_edit(model):
    states = [model.scene_state()]
    edits = [
        lambda: model.drop_shape("triangle", (150, 60), 20),
        lambda: model.move_vertex("c", 2, (150, 75)),
        lambda: model.resize_obstacle("c", 1.2),
        lambda: model.move_obstacle("a", 0, 20),
        lambda: model.add_anchor((100, 0)),
        lambda: model.slide_anchor(4, (120, 0)),
        lambda: model.add_task((60, 30)),
        lambda: model.remove_task(0),
        lambda: model.set_limit(1200),
        lambda: model.remove_obstacle("b"),
        lambda: model.resize_room(220, 220),
        lambda: model.remove_anchor(4),
    ]
    for edit in edits:
        edit()
        model.settle()
        states.append(model.scene_state())
    assert all(a != b for a, b in zip(states, states[1:]))  # every edit changed the scene
    for want in reversed(states[:-1]):
        assert model.undo()
        assert model.scene_state() == want
    assert not model.undo()
    for want in states[1:]:
        assert model.redo()
        model.settle()
        assert (model.env, model.anchors, model.tasks, model.limit) == (
            want.env, list(want.anchors), list(want.tasks), want.limit)
    assert not model.redo()


def test_a_drag_is_one_undo_step(model):
    from cablebot.sandbox.model.pointer import Pointer

    p = Pointer(model)
    start = model.env.obstacle("a")
    p.press((35, 125), radius=2)
    for k in range(1, 11):
        p.move((35, 125 + 2 * k))
    p.release()
    assert model.env.obstacle("a").rep == (35, 145)
    assert model.undo() and model.env.obstacle("a") == start


def test_app_keys_edit_undo_redo_and_save(tmp_path):
    pytest.importorskip("pygame")
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig7"), headless=True, size=(500, 500), recompute="sync", physics=False,
              save_path=tmp_path / "edited.json")
    try:
        run_script(app, [
            {"do": "mouse_move", "world": [150, 60]},
            {"do": "key", "key": "o"},  # a square under the pointer
            {"do": "key", "key": "e"},  # the edit tool
            {"do": "mouse_down", "world": [30, 30]}, {"do": "mouse_down", "world": [50, 30]},
            {"do": "mouse_down", "world": [40, 45]}, {"do": "key", "key": "return"},
            {"do": "key", "key": "z", "mod": "ctrl"},
            {"do": "key", "key": "z", "mod": "ctrl+shift"},
            {"do": "key", "key": "right", "mod": "ctrl"},
            {"do": "screenshot", "path": str(tmp_path / "edit.png")},
        ])
        env = app.model.env
        assert env.ids == ("a", "b", "g", "c", "d") and env.width == 220
        sq = env.obstacle("c").polygon
        assert sq.contains(Polygon([(149, 59), (151, 59), (151, 61)]))
        assert app.view.width == 220
        run_script(app, [{"do": "key", "key": "s", "mod": "ctrl"}])
        saved = load_level(tmp_path / "edited.json")
        assert saved.environment == app.model.env
        app.pointer.hover = (155, 60)
        run_script(app, [{"do": "key", "key": "delete"}])
        assert "c" not in app.model.env.ids
    finally:
        app.close()


def test_widget_edits_with_controls_and_mouse(tmp_path):
    pytest.importorskip("ipycanvas")
    from cablebot.sandbox.notebook.widget import CablebotWidget

    w = CablebotWidget("paper-fig7", size=480)
    w.shape_picker.value = "triangle"
    w.drop_button.click()
    oid = w.model.env.ids[-1]
    assert oid == "c" and w.obstacle_picker.value == "c"
    w.grow_button.click()
    w.tool.value = "edit shape"
    corner = w.model.env.obstacle("a").points[0]
    w.drag(corner, (corner[0] - 5, corner[1] - 5), steps=3)
    assert w.model.env.obstacle("a").points[0] == (corner[0] - 5, corner[1] - 5)
    w.drag((corner[0] - 5, corner[1] - 5), (100, 105), steps=3)  # across a's own side: refused
    assert "cannot move corner 1 of obstacle a" in w.status.value and "crosses" in w.status.value
    assert w.model.env.obstacle("a").points[0] == (43.5, 108.5)  # the last allowed point
    w.room_w.value, w.room_h.value = 240, 200
    w.room_button.click()
    assert w.model.env.width == 240 and w.view.width == 240
    w.undo_button.click()
    assert w.model.env.width == 200
    w.redo_button.click()
    assert w.model.env.width == 240
    w.remove_obstacle_button.click()
    assert "c" not in w.model.env.ids
    w.tool.value = "drag / add"
    w._on_mouse_move(*w.view.to_screen((150, 60)))  # hovering (no drag), then a key on the canvas
    w.canvas._handle_frontend_event(None, {"event": "key_down", "key": "t", "shift_key": False,
                                           "ctrl_key": False, "meta_key": False}, [])
    tri = w.model.env.obstacle(w.model.env.ids[-1])
    assert tri.polygon.contains(Polygon([(149, 59), (151, 59), (151, 61)]))
    w.canvas._handle_frontend_event(None, {"event": "key_down", "key": "e", "shift_key": False,
                                           "ctrl_key": False, "meta_key": False}, [])
    assert w.tool.value == "edit shape" and w.pointer.tool == "edit"
    path = w.save(tmp_path / "mine.json")
    assert load_level(path).environment == w.model.env


@settings(max_examples=15, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(sorted(SHAPES)), st.floats(10, 190), st.floats(10, 190),
                          st.floats(5, 40)), min_size=1, max_size=4))
def test_random_drops_leave_a_loadable_scene_with_clear_cables(drops):
    m = Model(load_level("paper-fig7"))
    for kind, x, y, size in drops:
        try:
            m.drop_shape(kind, (x, y), size)
        except EditError as exc:
            assert str(exc).startswith("cannot add obstacle")
    _loadable(m)
    _cables_clear(m)
    path = save_level(m.to_level(), __import__("tempfile").mkdtemp() + "/x.json")
    assert load_level(path) == m.to_level()


def test_a_drop_that_seals_a_cables_class_is_refused() -> None:
    """Regression (a hypothesis example that hung in the recompute): the triangle touches
    obstacle a at the corner (55, 140) the cable to anchor 2 wraps, so the cable's class has no
    path left.  The drop is refused and nothing changes (a subprocess, so a hang cannot stall
    the suite)."""
    import subprocess
    import sys

    code = """
from cablebot.core.level import load_level
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.model.editing import EditError
m = Model(load_level("paper-fig7"))
m.drop_shape("square", (118.67010924824687, 39.767691863881595), 14.389359456652919)
before = m.env
try:
    m.drop_shape("triangle", (64.27387789950049, 147.68982756902818), 18.874853821533694)
except EditError as exc:
    print(exc, m.env == before, m.error)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == ("cannot add obstacle d: cable 2 would run through (55, 140), on the contact "
                                  "of obstacle a and obstacle d (contacts are solid, so its class has no path)"
                                  " True None"), out.stdout


def test_a_drop_whose_solid_seals_a_cables_gap_is_refused() -> None:
    """Regression (hypothesis, ``drops=[('L', 149.79, 30, 20)]``): the L stands on obstacle g's
    top edge, right under cable 4, which ran above g and below where the L's point now is; g and
    the L are one solid, so the cable's class has no path.  Refused, and nothing changes."""
    m = Model(load_level("paper-fig7"))
    before = (m.env, [list(c) for c in m.cables])
    with pytest.raises(EditError, match=r"^cannot add obstacle c: cable 4 \(word g\^-1\) would have no path"):
        m.drop_shape("L", (149.78998, 30.0), 20.0)
    assert (m.env, m.cables) == before
    m.drop_shape("L", (149.78998, 60.0), 20.0)  # clear of g: the same L is welcome higher up
    _cables_clear(m)


def test_o_drops_under_the_pointer_and_where_there_is_no_room_says_why(model):
    """Issue 22: ``o`` drops a square centred under the pointer; over an obstacle there is no room
    for it, and the message says so, why, and where the square went instead (never silently
    somewhere else)."""
    from shapely.geometry import Point

    from cablebot.sandbox.model.pointer import Pointer

    p = Pointer(model)
    p.hover = (100.0, 60.0)
    assert p.key("o") == "added obstacle c"
    assert Polygon(model.env.obstacle("c").points).contains(Point(100, 60))
    a = model.env.obstacle("a").rep
    p.hover = a
    msg = p.key("o")
    d = model.env.obstacle("d")
    assert not Polygon(d.points).contains(Point(*a)), "the square went elsewhere"
    assert msg.startswith("no room for a square under the pointer (the pointer is"), msg
    assert "obstacle a" in msg and f"added obstacle d at ({d.rep[0]:g}, {d.rep[1]:g}) instead" in msg
    p.hover = None  # the pointer off the room
    assert "the pointer is not over the room" in p.key("t")
    _loadable(model)
