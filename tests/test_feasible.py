"""The wrench-feasible map inside a workspace (core.feasible, issue 25).

The vectorised field is checked pose by pose against the tracker's cables and ``statics.hold``
(wraps, friction exponents, margins), and the refined map's area against a uniform grid four times
finer, within the error bound the map reports.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from cablebot.core import WorkspaceMotion, boundary_from_cables, level_workspaces, load_level
from cablebot.core.feasible import MarginField, wrench_feasible_map
from cablebot.core.statics import hold
from cablebot.core.wraps import cable_wraps
from cablebot.core.wrench import HOLD, Limits, load_force

LOAD = Limits(1.0, 100.0, load_force(10.0, (0.0, -9.81)))


@pytest.fixture(scope="module")
def fig7_cables():
    lv = load_level("paper-fig7")
    b = boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables)
    return lv, WorkspaceMotion.of(lv.environment, b)


def inside_points(ws, k, seed):
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = ws.polygon.bounds
    p = np.column_stack([rng.uniform(x0, x1, 6 * k), rng.uniform(y0, y1, 6 * k)])
    return p[shapely.contains_xy(ws.polygon, p[:, 0], p[:, 1])][:k]


@pytest.mark.parametrize("which", [0, 2, 4])
def test_field_controls_and_margins_equal_the_pointwise_hold(which):
    lv = load_level("paper-fig7")
    ws = WorkspaceMotion.of(lv.environment, level_workspaces(lv)[which])
    mu = {"a": 0.2, "b": 0.5, "g": 0.1}
    field = MarginField(ws, LOAD, mu)
    pts = inside_points(ws, 60, which)
    ctrl, expo = field.controls(pts)
    margins, ok = field.margins(pts)
    for p, c, k, m, o in zip(pts, ctrl, expo, margins, ok):
        cables = ws.cables_at(tuple(p), fast=True)
        assert [tuple(field.vertices[v]) for v in c] == [cb.control_point for cb in cables]
        assert k == pytest.approx([cable_wraps(lv.environment, cb.points).friction_exponent(mu) for cb in cables])
        h = hold(lv.environment, tuple(p), cables, LOAD, mu)
        assert (m, o) == (pytest.approx(h.capacity_margin), h.feasible)


def test_refined_map_is_within_its_error_bound_of_a_four_times_finer_grid(fig7_cables):
    _, ws = fig7_cables
    coarse = wrench_feasible_map(ws, LOAD, step=4.0, levels=2)
    fine = wrench_feasible_map(ws, LOAD, step=1.0, levels=0)
    assert coarse.area == fine.area == 16200.0
    assert 0.2 * coarse.area < coarse.feasible_area < 0.8 * coarse.area
    assert abs(coarse.feasible_area - fine.feasible_area) <= coarse.error
    assert coarse.samples < 0.6 * fine.samples  # the refinement samples the edge, not the whole


def test_friction_and_tighter_limits_shrink_the_feasible_part(fig7_cables):
    _, ws = fig7_cables
    base = wrench_feasible_map(ws, LOAD, step=4.0, levels=1).feasible_area
    rough = wrench_feasible_map(ws, LOAD, 0.5, step=4.0, levels=1).feasible_area
    held = wrench_feasible_map(ws, LOAD, 0.5, step=4.0, levels=1, mode=HOLD).feasible_area
    weak = wrench_feasible_map(ws, Limits(1.0, 60.0, LOAD.force), step=4.0, levels=1).feasible_area
    assert rough < base < held  # moving against friction needs more, holding still is helped by it
    assert weak < base


def test_no_load_no_bounds_every_workspace_is_wholly_feasible():
    lv = load_level("two-obstacles")
    for b in level_workspaces(lv)[:3]:
        m = wrench_feasible_map(WorkspaceMotion.of(lv.environment, b), Limits(), step=5.0, levels=1)
        assert m.feasible_area == pytest.approx(b.area) and m.error == 0.0


def test_design_objective_is_the_largest_feasible_area_over_every_workspace():
    """The design's pruned search (largest workspaces first) equals the brute force over all of them."""
    from cablebot.core.design import DesignProblem, evaluate
    from cablebot.core.environment import Environment, Obstacle
    from cablebot.core.workspace import valid_boundaries

    env = Environment(100, 100, (Obstacle.make("a", [(40, 40), (60, 40), (60, 60), (40, 60)], (50, 50)),))
    limits = Limits(0.5, 60.0, load_force(4.0, (0.0, -9.81)))
    problem = DesignProblem(env, 4, 600.0, "feasible-area", wrench=limits, map_step=4.0)
    e = evaluate(problem, [0, 100, 200, 300])
    every = [wrench_feasible_map(WorkspaceMotion.of(env, b), limits, step=4.0).feasible_area
             for b in valid_boundaries(env, e.anchors, 600.0)]
    assert len(every) > 1 and e.value == pytest.approx(max(every))
    assert e.value < e.boundary.area


def test_design_objective_maps_past_the_largest_workspace_when_a_smaller_one_holds_more():
    """paper-fig7 with its own winches, a 10 kg robot and winches up to 100: workspace #2 holds more
    than the largest (#1), so the objective must map beyond the best-area workspace."""
    from cablebot.core.design import DesignProblem, evaluate

    lv = load_level("paper-fig7")
    limits = Limits(0.0, 100.0, load_force(10.0, (0.0, -9.81)))
    problem = DesignProblem(lv.environment, 4, float(lv.limit), "feasible-area", wrench=limits, map_step=4.0)
    e = evaluate(problem, [0, 200, 400, 600])
    assert e.anchors == tuple(lv.anchors)
    ws = level_workspaces(lv)
    every = [wrench_feasible_map(WorkspaceMotion.of(lv.environment, b), limits, step=4.0).feasible_area for b in ws]
    best = int(np.argmax(every))
    assert best > 0 and ws[best].area < ws[0].area  # the largest workspace is not the one that holds most
    assert e.value == pytest.approx(every[best]) and e.boundary.words == ws[best].words
