"""Tours keep the cables' classes (issue 23, item 1): the cables' own workspace unless told otherwise.

A cable cannot change class without moving, so ``plan_tour`` plans in the workspace the level's
cables define (§IV-A); a tour elsewhere happens only when asked and says which cables re-rig.
The oracle for "keeps its class" is the word of the level's own cable polylines
(``homotopy_word``), against the words of the tour's first sample.
"""

from __future__ import annotations

import functools
import json
import re
from dataclasses import replace

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment
from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import Level, load_level
from cablebot.core.motion import OutsideWorkspaceError, WorkspaceMotion
from cablebot.core.rerig import TasksOutsideError, holds, workspace_rerig
from cablebot.core.tour import plan_tour
from cablebot.core.workspace import level_workspaces, valid_boundaries
from cablebot.sandbox.cli import main
from tests.scenes import random_environment


def first_words(plan) -> list[str]:
    return [str(c.word) for c in plan.samples[0].cables]


def level_words(level: Level) -> list[str]:
    return [str(homotopy_word(c, level.environment)) for c in level.cables]


@pytest.fixture(scope="module")
def fig7():
    level = load_level("paper-fig7")  # cables (empty) | a | b^-1 g^-1 | g^-1: their own workspace is #5
    return level, level_workspaces(level)


def test_tour_stays_in_the_cables_own_workspace(fig7):
    level, ws = fig7
    inside = replace(level, tasks=((30.0, 30.0), (110.0, 50.0)))  # both in #5 (and in #2, #3)
    plan = plan_tour(inside, boundaries=ws, dt=1.0)
    assert plan.workspace == 4 and plan.rerig == ()
    assert first_words(plan) == level_words(level) == ["(empty)", "a", "b^-1 g^-1", "g^-1"]


def test_tasks_outside_the_cables_workspace_are_refused_by_name(fig7):
    level, ws = fig7
    outside = replace(level, tasks=((30.0, 30.0), (150.0, 110.0)))  # t2 lies in #2, not in #5
    with pytest.raises(TasksOutsideError, match=re.escape(
            "t2 (150, 110) is outside the workspace the cables define (#5: a | a^-1 b^-1 g^-1 | g b g^-1 | g)")) as e:
        plan_tour(outside, boundaries=ws, dt=1.0)
    assert e.value.tasks == (1,) and e.value.workspace == 4
    assert isinstance(e.value, OutsideWorkspaceError)


def test_without_a_list_the_refusal_still_numbers_the_workspaces(fig7):
    """plan_tour(level) with no boundaries said '(not listed within the limit: ...)' and 'no listed
    workspace holds them all' (with workspace None) where the list says #5 and #2: the refusal
    lists the workspaces itself, so it gives the same answer with or without them."""
    level, ws = fig7
    outside = replace(level, tasks=((30.0, 30.0), (150.0, 110.0)))
    with pytest.raises(TasksOutsideError) as listed:
        plan_tour(outside, boundaries=ws, dt=1.0)
    with pytest.raises(TasksOutsideError) as unlisted:
        plan_tour(outside, dt=1.0)
    assert str(unlisted.value) == str(listed.value) and "not listed" not in str(unlisted.value)
    assert unlisted.value.workspace == listed.value.workspace == 4 and "--workspace" in str(unlisted.value)


def test_another_workspace_only_when_asked_and_it_says_which_cables_rerig(fig7):
    level, ws = fig7
    outside = replace(level, tasks=((30.0, 30.0), (150.0, 110.0)))
    plan = plan_tour(outside, workspace=1, boundaries=ws, dt=1.0)
    assert plan.workspace == 1 and plan.rerig
    before, after = level_words(level), first_words(plan)
    assert {r.cable for r in plan.rerig} == {i for i in range(4) if before[i] != after[i]}
    assert workspace_rerig(level, ws[1]) == plan.rerig and workspace_rerig(level, ws[4]) == ()
    for r in plan.rerig:
        assert (str(r.before), str(r.after)) == (before[r.cable], after[r.cable])
        assert r.to_json() == {"cable": r.cable, "from": before[r.cable], "to": after[r.cable]}


def test_cli_tour_reports_the_rerig(capsys, tmp_path):
    level = load_level("paper-fig7")
    data = level.to_dict() | {"tasks": [[30, 30], [150, 110]]}
    path = tmp_path / "fig7-tasks.json"
    path.write_text(json.dumps(data))
    assert main(["tour", str(path), "--json", "--dt", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cablebot tour: error: t2 (150, 110) is outside the workspace the cables define (#5")
    assert err.rstrip().endswith("workspace #2 holds them all; a tour there re-rigs the cables "
                                 "(`cablebot tour --workspace 2`)")
    assert main(["tour", str(path), "--json", "--dt", "1", "--workspace", "2"]) == 0
    out = json.loads(capsys.readouterr().out)
    words = [c["word"] for c in out["samples"][0]["cables"]]
    assert out["rerig"] and all(words[r["cable"]] == r["to"] for r in out["rerig"])
    assert [r["from"] for r in out["rerig"]] == [level_words(level)[r["cable"]] for r in out["rerig"]]
    assert main(["tour", str(path), "--dt", "1", "--workspace", "2"]) == 0
    text = capsys.readouterr().out
    first = out["rerig"][0]
    assert f"re-rig    b{first['cable'] + 1}: {first['from']} -> {first['to']}" in text
    data["tasks"] = [[30, 30], [110, 50]]
    path.write_text(json.dumps(data))
    assert main(["tour", str(path), "--json", "--dt", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["workspace"] == 4 and out["rerig"] == []


# ---------------------------------------------------------------------------- random scenes


@functools.cache
def scene(seed: int) -> tuple[Environment, tuple, list]:
    env = random_environment(3, seed, concave=0.5)
    s = env.width
    anchors = ((0.0, 0.0), (0.0, s), (s, s), (s, 0.0))
    return env, anchors, valid_boundaries(env, anchors, 4.6 * s)


def free_point(env: Environment, motion: WorkspaceMotion, u: float, v: float) -> tuple[float, float] | None:
    p = (round(u * env.width, 3), round(v * env.height, 3))
    return p if motion.contains(p) and env.contains_free(p) else None


unit = st.floats(0.02, 0.98)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(seed=st.integers(0, 3), rig=st.integers(0, 5), ask=st.none() | st.integers(0, 5),
       robot=st.tuples(unit, unit), tasks=st.lists(st.tuples(unit, unit), max_size=2))
def test_random_scenes_first_sample_keeps_the_cables_words_unless_a_rerig_is_reported(seed, rig, ask, robot, tasks):
    """Cables rigged in a random workspace, tasks anywhere: without a re-rig the tour starts with
    the level's own cable words; with one, exactly the listed cables differ, as listed."""
    env, anchors, ws = scene(seed)
    if not ws:
        return
    own = WorkspaceMotion.of(env, ws[rig % len(ws)])
    r = free_point(env, own, *robot)
    if r is None:
        return
    cables = tuple(tuple(c.points) for c in own.cables_at(r))
    pts = [p for p in ((round(u * env.width, 3), round(v * env.height, 3)) for u, v in tasks) if env.contains_free(p)]
    level = Level("random", "", "", env, anchors, robot=r, cables=cables, tasks=tuple(pts), limit=4.6 * env.width)
    holding = [k for k, b in enumerate(ws) if holds(env, b, [r])]
    workspace = None if ask is None else holding[ask % len(holding)]
    try:
        plan = plan_tour(level, workspace=workspace, boundaries=ws, dt=2.0, speed=60.0)
    except OutsideWorkspaceError:
        return
    before, after = level_words(level), first_words(plan)
    if workspace is None:
        assert plan.rerig == () and plan.workspace == rig % len(ws)
    if not plan.rerig:
        assert after == before
    assert [r.cable for r in plan.rerig] == [i for i in range(len(before)) if before[i] != after[i]]
    assert all(str(x.after) == after[x.cable] for x in plan.rerig)


# ---------------------------------------------------------------------------- the front ends


def test_the_window_refuses_another_workspace_naming_the_rerig(make_app, fig7):
    from cablebot.core import describe_rerig
    from cablebot.sandbox.app.script import run_script

    level, ws = fig7
    level = replace(level, tasks=((30.0, 30.0),))  # in #2 and in #5
    app = make_app(level)
    run_script(app, [{"do": "key", "key": "tab"}, {"do": "key", "key": "tab"}, {"do": "key", "key": "space"}])
    assert app.model.selected == 1 and app.playback is None  # #2 holds the robot, #5 is the cables' own
    expected = describe_rerig(workspace_rerig(level, ws[1]))
    assert expected == "b2: a -> (empty); b3: b^-1 g^-1 -> g^-1"
    assert f"no tour in workspace #2: it re-rigs the cables ({expected})" in app.message
    assert "tab to #5, the cables' own" in app.message


def test_the_window_names_tasks_outside_the_cables_workspace_as_the_planner_does(make_app, fig7):
    level, ws = fig7
    app = make_app(replace(level, tasks=((30.0, 30.0), (150.0, 110.0))))
    app.model.settle()
    assert app.model.selected == app.model.own == 4
    from cablebot.sandbox.app.script import run_script

    run_script(app, [{"do": "key", "key": "space"}])
    assert app.playback is None
    assert "t2 (150, 110) is outside the workspace the cables define (#5" in app.message
