"""A tour stopped or finished leaves the robot where the plan has it, and the next plan starts there."""

from __future__ import annotations

import pytest

from cablebot.core import load_level
from cablebot.sandbox.controller.controller import Controller


@pytest.fixture
def controller():
    c = Controller(load_level("paper-fig7"), recompute="sync")
    c.add_task((60, 30))
    c.add_task((100, 60))
    yield c
    c.close()


def test_a_finished_tour_leaves_the_robot_at_the_plans_end(controller) -> None:
    plan = controller.plan()
    pb = controller.playback
    pb.paused = False
    for _ in range(200):  # frames of 1/60 s: float sums stop the clock a hair short of the end
        pb.advance(1 / 60)
    assert pb.finished
    assert pb.sample().robot == plan.samples[-1].robot
    controller.end_tour()
    assert controller.model.robot == pytest.approx(plan.path[-1], abs=1e-9)


def test_the_scene_as_a_level_has_the_robot_where_the_tour_left_it(controller) -> None:
    controller.plan()
    pb = controller.playback
    pb.t = pb.duration / 3  # a tour stopped a third of the way
    controller.end_tour()
    level = controller.model.to_level()
    assert level.robot == controller.model.robot
    assert all(tuple(c[0]) == tuple(level.robot) for c in level.cables)
    controller.plan()  # plans from there (was: "cables[0]: must start at the robot")
    assert controller.playback is not None
