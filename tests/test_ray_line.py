"""One rule for points exactly on a ray's line (issue 23, item 2; docs/design.md §7.1).

A point with ``x == zeta.x`` counts as right of the ray.  A level whose robot, tasks and anchors
sit on ray lines is accepted, and every reading of a cable's word agrees there: the level's
polylines, the boundary walk of §V-B (read the other way), the h-augmented search, the fast
tracker, the tour's samples and the picture.  A physical chain's robot end drifts; read from
the planner's robot point (``homotopy_word(..., base=...)``) it gives the planner's word.
"""

from __future__ import annotations

import pytest

from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import load_level, parse_level
from cablebot.core.motion import WorkspaceMotion
from cablebot.core.tour import plan_tour
from cablebot.core.workspace import boundary_from_cables

ROBOT = [100, 150]  # on a's ray (rep (100, 100)); tasks and anchors on a's and b's lines too


def on_rays_level():
    data = {
        "format": 1, "name": "on-rays", "bounds": [200, 200],
        "obstacles": [{"id": "a", "points": [[80, 80], [120, 80], [120, 120], [80, 120]], "rep": [100, 100]},
                      {"id": "b", "points": [[150, 30], [180, 30], [180, 50], [150, 50]], "rep": [160, 40]}],
        "anchors": [[0, 0], [0, 200], [100, 200], [160, 200], [200, 200], [200, 0], [100, 0]],
        "robot": ROBOT, "tasks": [[100, 170], [160, 170], [100, 130], [20, 150]], "limit": 1400,
    }
    cables = [[ROBOT, a] for a in data["anchors"]]
    cables[0] = [ROBOT, [80, 120], [0, 0]]
    cables[5] = [ROBOT, [120, 120], [180, 50], [200, 0]]
    cables[6] = [ROBOT, [120, 120], [120, 80], [100, 0]]
    data["cables"] = cables
    return parse_level(data)


def words(ws) -> list[str]:
    return [str(w) for w in ws]


def test_every_reading_of_a_cable_agrees_on_ray_lines():
    level = on_rays_level()
    env = level.environment
    own = words(homotopy_word(c, env) for c in level.cables)
    assert own == ["a", "a", "(empty)", "b^-1", "b^-1", "b^-1", "(empty)"]  # the robot counts as right of r_a
    m = WorkspaceMotion.of(env, boundary_from_cables(env, level.anchors, level.robot, level.cables))
    for p in (level.robot, *level.tasks):
        walk = words(w.inverse() for w in m.cable_words(p))  # the walk reads anchor -> robot
        search = [str(c.word) for c in m.cables_at(p)]
        fast = [str(c.word) for c in m.cables_at(p, fast=True)]
        polylines = [str(homotopy_word(c.points, env)) for c in m.cables_at(p, fast=True)]
        assert walk == search == fast == polylines, p
    assert words(w.inverse() for w in m.cable_words(level.robot)) == own


def test_a_closed_tour_through_points_on_rays_ends_with_the_words_it_began_with():
    level = on_rays_level()
    env = level.environment
    plan = plan_tour(level, dt=0.5)
    assert plan.rerig == ()
    begin = [str(c.word) for c in plan.samples[0].cables]
    assert begin == [str(homotopy_word(c, env)) for c in level.cables]
    assert [str(c.word) for c in plan.samples[-1].cables] == begin
    for s in plan.samples:
        assert [str(c.word) for c in s.cables] == [str(homotopy_word(c.points, env)) for c in s.cables], s.t


def test_the_picture_reads_the_level_words():
    from cablebot.sandbox.controller.scene import level_scene

    level = on_rays_level()
    assert level_scene(level).words() == [str(homotopy_word(c, level.environment)) for c in level.cables]


def test_a_word_read_from_the_planners_point_ignores_the_drift_across_a_ray():
    env = load_level("paper-fig15").environment  # a's ray is x = 100, above y = 30
    chain = [(99.88, 100.0), (50.0, 50.0), (0.0, 0.0)]  # a physical robot end a hair left of r_a
    assert str(homotopy_word(chain, env)) == "(empty)"
    assert str(homotopy_word(chain, env, base=(100.0, 100.0))) == "a"
    assert str(homotopy_word([(100.0, 100.0), (0.0, 0.0)], env)) == "a"  # the planned cable


@pytest.mark.parametrize("robot", [(100.0, 100.0), (100.0, 60.0)])
def test_settled_physics_chains_read_from_the_robot_point_give_the_planners_words(robot):
    physics = pytest.importorskip("cablebot.sandbox.physics.scene")
    from dataclasses import replace

    level = load_level("paper-fig15")
    level = replace(level, robot=robot)
    env = level.environment
    cfg = physics.PhysicsConfig()
    plan = plan_tour(replace(level, tasks=()), boundaries=None, dt=1.0)
    planned = [c.points for c in plan.samples[0].cables]
    scene = physics.Scene(env, level.anchors, robot, physics.initial_layouts(level, cfg, planned), cfg)
    physics.settle(scene, 0.5)
    got = [str(homotopy_word(scene.cable_points(i), env, base=robot)) for i in range(len(level.anchors))]
    assert got == [str(c.word) for c in plan.samples[0].cables]


def test_paper_fig15_closed_tour_with_physics_ends_with_the_words_it_began_with():
    """The issue's case, shortened to one task on ``a``'s ray: the physical robot ends a hair
    from (100, 100) across the ray's line; the picture and the summary still read the start's words."""
    pytest.importorskip("pymunk")
    from dataclasses import replace

    from cablebot.sandbox.app.script import app_state
    from cablebot.sandbox.app.window import App

    level = replace(load_level("paper-fig15"), tasks=((100.0, 140.0),))
    app = App(level, headless=True, recompute="sync", physics=True)
    try:
        begin = [str(w) for w in app.model.words()]
        assert app.scene().words() == begin == ["a", "a b", "d^-1", "(empty)"]
        pb = app.play()
        assert pb.scene is not None, pb.physics_error
        while not pb.finished:
            pb.advance(1 / 60)
        robot, chains, _ = pb.state()
        assert robot != (100.0, 100.0)  # the physics drifted: reading from its end would differ
        assert app.scene().words() == begin
        state = app_state(app)
        assert state["tour"]["cable_words"] == begin == state["cable_words"]
        app.end_tour()
        assert [str(w) for w in app.model.words()] == begin
    finally:
        app.close()
