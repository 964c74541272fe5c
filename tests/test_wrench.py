"""Statics with tension limits, loads and capstan friction (issue 25; core.wrench, core.statics.hold).

Analytic cases (two cables holding a mass, one wrap, no load and no bounds) and independent oracles
written apart from the solver: a brute-force vertex enumeration of ``{T : E T = w, lo <= T <= hi}``,
a separate HiGHS formulation (no objective, the equality as given), a brute-force KKT enumeration of
the minimum-norm QP, and shapely's distance to the zonotope built from its 2^n vertex sums; on random
scenes, the same LP set up from the cables' own polylines (directions, wrap angles, bounds) against
``statics.hold`` and the map's vectorised field.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from scipy.optimize import linprog

from cablebot.core import WorkspaceMotion, boundary_from_cables, load_level
from cablebot.core.environment import Environment, Obstacle
from cablebot.core.motion import CableState
from cablebot.core.statics import classify, hold, positively_spanning
from cablebot.core.wraps import cable_wraps, cables_cross, crossings
from cablebot.core.wrench import (
    HOLD,
    MOVE,
    Limits,
    capacity_margin,
    feasible_tensions,
    is_feasible,
    load_force,
    min_norm_tensions,
    robot_bounds,
)

G = 9.81


def units(angles):
    return np.column_stack([np.cos(angles), np.sin(angles)])


# ---------------------------------------------------------------- oracles, written apart from the solver
def vertex_oracle(e, lo, hi, w, tol=1e-9):
    """Is ``{T : E T = w, lo <= T <= hi}`` non-empty?  Enumerate its vertices: n - 2 tensions at a bound."""
    n = len(e)
    if n <= 2:
        free_sets = [tuple(range(n))]
    else:
        free_sets = list(itertools.combinations(range(n), 2))
    for free in free_sets:
        fixed = [i for i in range(n) if i not in free]
        for choice in itertools.product(*[(lo[i], hi[i]) for i in fixed]):
            rest = w - sum(c * e[i] for c, i in zip(choice, fixed))
            A = e[list(free)].T
            sol, *_ = np.linalg.lstsq(A, rest, rcond=None)
            if np.abs(A @ sol - rest).max() > tol * (1 + np.abs(w).max()):
                continue
            if all(lo[i] - tol <= s <= hi[i] + tol for s, i in zip(sol, free)):
                return True
    return False


def highs_oracle(e, lo, hi, w):
    res = linprog(np.zeros(len(e)), A_eq=e.T, b_eq=w, bounds=list(zip(lo, hi)), method="highs")
    return res.status == 0


def kkt_oracle(e, lo, hi, w, tol=1e-9):
    """The minimum-norm tensions by brute force over which bounds are active (KKT conditions)."""
    n, best = len(e), None
    options = [(0, 1, 2) if math.isfinite(hi[i]) else (0, 1) for i in range(n)]
    for act in itertools.product(*options):  # 0 free, 1 at lo, 2 at hi
        t = np.array([lo[i] if a == 1 else hi[i] if a == 2 else 0.0 for i, a in enumerate(act)])
        free = [i for i, a in enumerate(act) if a == 0]
        rest = w - e.T @ t
        if free:
            Ef = e[free].T                      # T_f = Ef^T lam
            lam, *_ = np.linalg.lstsq(Ef @ Ef.T, rest, rcond=None)
            t[free] = Ef.T @ lam
        if np.abs(e.T @ t - w).max() > 1e-7 or (t < lo - tol).any() or (t > hi + tol).any():
            continue
        if best is None or t @ t < best @ best - 1e-12:
            best = t
    return best


def zonotope_margin_oracle(e, lo, hi, w):
    verts = [e.T @ np.where(np.array(c), hi, lo) for c in itertools.product((0, 1), repeat=len(e))]
    hull = shapely.MultiPoint([tuple(v) for v in verts]).convex_hull
    p = shapely.Point(*w)
    d = hull.exterior.distance(p) if hull.geom_type == "Polygon" else hull.distance(p)
    return d if hull.geom_type == "Polygon" and hull.contains(p) else -d


def random_problem(rng, n, bounded=True):
    e = units(rng.uniform(0, 2 * math.pi, n))
    lo = rng.uniform(0, 2, n) * (rng.random(n) < 0.7)
    hi = lo + rng.uniform(0.5, 10, n) if bounded else np.full(n, np.inf)
    w = rng.normal(0, 6, 2)
    return e, lo, hi, w


# ---------------------------------------------------------------- analytic cases
@pytest.mark.parametrize("alpha_deg", [20, 45, 60, 80])
def test_two_cables_hold_a_mass_with_mg_over_2_sin_alpha(alpha_deg):
    """A robot hanging from two winches at (0, 100) and (200, 100): both cables at alpha above horizontal."""
    mass, alpha = 3.0, math.radians(alpha_deg)
    robot = (100.0, 100.0 - 100.0 * math.tan(alpha))
    env = Environment(200, 200)
    winches = [(0.0, 100.0), (200.0, 100.0)]
    cables = [CableState(i, (robot, a), math.dist(robot, a), 0.0, a) for i, a in enumerate(winches)]
    h = hold(env, robot, cables, Limits(force=load_force(mass, (0.0, -G))))
    expected = mass * G / (2 * math.sin(alpha))
    assert h.feasible
    assert h.tensions == pytest.approx([expected, expected], rel=1e-9)
    # with a limit just below the needed tension it fails, just above it holds
    assert not hold(env, robot, cables, Limits(0, expected * 0.999, load_force(mass, (0.0, -G)))).feasible
    assert hold(env, robot, cables, Limits(0, expected * 1.001, load_force(mass, (0.0, -G)))).feasible


def test_one_wrap_capstan_factor_is_e_to_the_mu_theta():
    """A cable from the robot over the apex (5, 2) of a triangle to its winch: e^(mu theta) exactly."""
    env = Environment(10, 10, (Obstacle.make("a", [(4, 1), (6, 1), (5, 2)], (5, 1.5)),))
    robot, apex, winch = (2.0, 1.0), (5.0, 2.0), (10.0, 0.0)
    theta = math.atan2(1, 3) + math.atan2(2, 5)  # rises at atan(1/3), falls at atan(2/5)
    w = cable_wraps(env, [robot, apex, winch])
    assert [(x.obstacle, x.corner) for x in w.wraps] == [("a", 2)]
    assert w.wrap_angle == pytest.approx(theta, rel=1e-12)
    for mu in (0.0, 0.1, 0.35, 1.0):
        assert w.capstan(mu) == pytest.approx(math.exp(mu * theta), rel=1e-12)
        assert w.capstan({"a": mu}) == pytest.approx(math.exp(mu * theta), rel=1e-12)
    assert w.capstan({"b": 1.0}) == 1.0


def test_winch_side_hold_range_and_haul():
    env = Environment(10, 10, (Obstacle.make("a", [(4, 1), (6, 1), (5, 2)], (5, 1.5)),))
    robot = (2.0, 1.0)
    cables = [CableState(0, (robot, (5.0, 2.0), (10.0, 0.0)), 0.0, 0.0, (5.0, 2.0)),
              CableState(1, (robot, (0.0, 10.0)), 0.0, 0.0, (0.0, 10.0)),
              CableState(2, (robot, (0.0, 0.0)), 0.0, 0.0, (0.0, 0.0))]
    mu = 0.4
    h = hold(env, robot, cables, Limits(1.0, 50.0, load_force(0.5, (0, -G))), mu)
    c = h.cables[0]
    k = mu * cable_wraps(env, cables[0].points).wrap_angle
    assert c.exponent == pytest.approx(k)
    assert c.bounds == pytest.approx((math.exp(k), 50.0 * math.exp(-k)))  # move: haul and pay out
    assert c.hold == pytest.approx((c.tension * math.exp(-k), c.tension * math.exp(k)))
    assert c.haul == pytest.approx(c.tension * math.exp(k))
    assert h.cables[1].exponent == 0.0 and h.cables[1].haul == pytest.approx(h.cables[1].tension)
    lo, hi = robot_bounds(np.array([1.0]), np.array([50.0]), np.array([k]), HOLD)
    assert (lo[0], hi[0]) == pytest.approx((math.exp(-k), 50 * math.exp(k)))


def test_no_load_no_bounds_feasible_equals_positively_spanning():
    rng = np.random.default_rng(7)
    for _ in range(400):
        n = int(rng.integers(1, 7))
        e = units(rng.uniform(0, 2 * math.pi, n))
        if rng.random() < 0.3:  # directions in a half-plane more often
            e = units(rng.uniform(0, math.pi, n))
        m = capacity_margin(e, np.zeros(n), np.full(n, np.inf), np.zeros(2))
        ok = bool(is_feasible(m, np.zeros(n), np.zeros(2)))
        assert ok == positively_spanning(e), e
        assert ok == (feasible_tensions(e, np.zeros(n), np.full(n, np.inf), np.zeros(2)) is not None)


@pytest.mark.parametrize("name", ["paper-fig7", "three-winches"])
def test_no_load_no_bounds_the_whole_workspace_is_feasible_and_positively_spanning(name):
    """Inside a valid workspace the robot is in the interior state (§III): the map and classify agree."""
    from cablebot.core import level_workspaces
    from cablebot.core.feasible import wrench_feasible_map

    lv = load_level(name)
    b = level_workspaces(lv)[0]
    ws = WorkspaceMotion.of(lv.environment, b)
    fm = wrench_feasible_map(ws, Limits(), step=5.0, levels=1)
    assert fm.feasible_area == pytest.approx(b.area)
    assert sum(leaf.area for leaf in fm.leaves) == pytest.approx(b.area)
    for leaf in fm.leaves[::37]:
        p = leaf.point
        assert leaf.feasible and classify(p, [c.control_point for c in ws.cables_at(p, fast=True)]).span == "plane"


# ---------------------------------------------------------------- against independent solvers
def test_feasibility_agrees_with_vertex_enumeration_and_a_separate_highs_formulation():
    rng = np.random.default_rng(25)
    feasible = 0
    for _ in range(300):
        n = int(rng.integers(2, 6))
        e, lo, hi, w = random_problem(rng, n)
        m = float(capacity_margin(e, lo, hi, w))
        if abs(m) < 1e-6:
            continue  # on the zonotope's edge: any answer is right within round-off
        ok = bool(is_feasible(m, lo, w))
        assert ok == vertex_oracle(e, lo, hi, w) == highs_oracle(e, lo, hi, w)
        assert ok == (feasible_tensions(e, lo, hi, w) is not None)
        feasible += ok
    assert 40 < feasible < 260  # both outcomes well represented


def test_capacity_margin_is_the_signed_distance_to_the_zonotope():
    rng = np.random.default_rng(3)
    for _ in range(200):
        e, lo, hi, w = random_problem(rng, int(rng.integers(2, 6)))
        m = float(capacity_margin(e, lo, hi, w))
        ref = zonotope_margin_oracle(e, lo, hi, w)
        if ref >= 0:
            assert m == pytest.approx(ref, abs=1e-9)
        else:
            assert m < 0 and m >= ref - 1e-9  # outside: the worst violated edge, at most the distance


def test_capacity_margin_vectorised_equals_one_by_one():
    rng = np.random.default_rng(4)
    probs = [random_problem(rng, 4) for _ in range(50)]
    E = np.stack([p[0] for p in probs])
    LO, HI, W = (np.stack([p[k] for p in probs]) for k in (1, 2, 3))
    many = capacity_margin(E, LO, HI, W)
    assert many == pytest.approx([float(capacity_margin(*p)) for p in probs])


@pytest.mark.parametrize("bounded", [True, False])
def test_min_norm_tensions_agree_with_brute_force_kkt(bounded):
    rng = np.random.default_rng(11 + bounded)
    checked = 0
    for _ in range(300):
        e, lo, hi, w = random_problem(rng, int(rng.integers(2, 6)), bounded)
        t = min_norm_tensions(e, lo, hi, w)
        ref = kkt_oracle(e, lo, hi, w)
        if abs(float(capacity_margin(e, lo, hi, w))) < 1e-6:
            continue
        assert (t is None) == (ref is None)
        if t is not None:
            assert np.abs(e.T @ t - w).max() < 1e-7 and (t >= lo - 1e-9).all() and (t <= hi + 1e-9).all()
            assert t @ t == pytest.approx(ref @ ref, rel=1e-6, abs=1e-9)
            checked += 1
    assert checked > 40


def test_limits_reject_bad_values():
    from cablebot.core.errors import CablebotError

    for bad in [dict(t_min=-1.0), dict(t_min=5.0, t_max=1.0), dict(force=(math.nan, 0.0)), dict(t_min=math.inf)]:
        with pytest.raises(CablebotError):
            Limits(**bad)
    with pytest.raises(CablebotError):
        robot_bounds(np.zeros(1), np.ones(1), np.zeros(1), "slide")
    assert MOVE == "move"


# ---------------------------------------------------------------- wraps and crossings on the paper's scene
def test_fig7_cables_wrap_the_corners_of_their_words():
    lv = load_level("paper-fig7")
    ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    cables = ws.cables_at(lv.robot, fast=True)
    wraps = [cable_wraps(lv.environment, c.points) for c in cables]
    got = [[(w.obstacle, lv.environment.obstacle(w.obstacle).points[w.corner]) for w in cw.wraps] for cw in wraps]
    assert got == [[], [("a", (55.0, 140.0))], [("b", (65.0, 110.0)), ("b", (85.0, 135.0))], [("g", (160.0, 20.0))]]
    for c, cw in zip(cables, wraps):
        dirs = np.diff(np.asarray(c.points), axis=0)
        ang = np.arctan2(dirs[:, 1], dirs[:, 0])
        ref = sum(abs((b - a + math.pi) % (2 * math.pi) - math.pi) for a, b in zip(ang, ang[1:]))
        assert cw.wrap_angle == pytest.approx(ref)
        assert cw.free_segment == (c.points[0], c.control_point)
    assert cables_cross([c.points for c in cables]) == []


def test_crossings_are_proper_only():
    a = [(0.0, 0.0), (10.0, 10.0)]
    assert crossings(a, [(0.0, 10.0), (10.0, 0.0)]) == [(0, 0)]
    assert crossings(a, [(0.0, 0.0), (10.0, 0.0)]) == []          # share an end (the robot)
    assert crossings(a, [(5.0, 5.0), (10.0, 0.0)]) == []          # touches at a point of a
    assert crossings([(0.0, 0.0), (4.0, 4.0), (8.0, 0.0)], [(0.0, 3.0), (8.0, 3.0)]) == [(0, 0), (1, 0)]
    assert cables_cross([a, [(0.0, 10.0), (10.0, 0.0)], [(20.0, 0.0), (20.0, 5.0)]]) == [(0, 1)]


# ---------------------------------------------------------------- random scenes, an LP written apart
def scene_lp_oracle(env, robot, cables, t_min, t_max, force, mu):
    """Is the load held by these cables (robot -> winch polylines)?  Everything from the polylines,
    apart from ``core.wraps``/``core.wrench``: directions to the first bend, wrap angles by arccos,
    the robot-side bounds of moving winches, then HiGHS on the plain feasibility LP and the vertex
    enumeration (with no load and no floor: an LP for taut tensions summing to 1, each at least 1e-6)."""
    e, k = [], []
    for pts in cables:
        p = np.asarray(pts, float)
        d = p[1] - p[0]
        e.append(d / np.linalg.norm(d))
        theta = 0.0
        for a, b, c in zip(p, p[1:], p[2:]):
            u, v = b - a, c - b
            theta += math.acos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1.0, 1.0))
        k.append(mu * theta)
    e, k = np.array(e), np.array(k)
    lo, hi = t_min * np.exp(k), t_max * np.exp(-k)
    w = -np.asarray(force, float)
    if (lo > hi).any():
        return False
    if t_min == 0 and not w.any():  # held with no load: taut cables balancing (wrench closure)
        res = linprog(np.zeros(len(e)), A_eq=np.vstack([e.T, np.ones(len(e))]), b_eq=[0, 0, 1],
                      bounds=[(1e-6, None)] * len(e), method="highs")
        return res.status == 0
    return highs_oracle(e, lo, hi, w) and vertex_oracle(e, lo, hi, w)


@pytest.mark.parametrize("seed", range(6))
def test_hold_and_the_map_agree_with_an_independent_lp_on_random_scenes(seed):
    """Random rooms (tests/scenes.py), their largest valid workspace, random points, loads, limits and
    friction: ``statics.hold`` and the map's vectorised field decide as the LP on the cables' own
    polylines does (points within 1e-6 of the zonotope's edge are skipped: either answer is right)."""
    from cablebot.core import valid_boundaries
    from cablebot.core.feasible import MarginField
    from tests.scenes import random_environment

    env = random_environment(3, seed, size=120)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    ws = valid_boundaries(env, anchors, 1.25 * 4 * s)
    assert ws
    motion = WorkspaceMotion.of(env, ws[0])
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = motion.polygon.bounds
    pts = [p for p in zip(rng.uniform(x0, x1, 200), rng.uniform(y0, y1, 200)) if motion.contains(p)][:25]
    cases = [(0.0, math.inf, (0.0, 0.0), 0.0), (1.0, 60.0, (0.0, -9.81 * 3), 0.2),
             (0.5, 40.0, (15.0, -20.0), 0.5)]
    checked = agreed_wrapped = held = 0
    for t_min, t_max, force, mu in cases:
        limits = Limits(t_min, t_max, force)
        field = MarginField(motion, limits, mu)
        margins, ok = field.margins(np.array(pts))
        for p, m, o in zip(pts, margins, ok):
            cables = motion.cables_at(p, fast=True)
            h = hold(env, p, cables, limits, mu)
            if abs(h.capacity_margin) < 1e-6 or abs(m) < 1e-6:
                continue
            want = scene_lp_oracle(env, p, [c.points for c in cables], t_min, t_max, force, mu)
            assert h.feasible == bool(o) == want, (seed, p, t_min, t_max, force, mu)
            checked += 1
            held += want
            agreed_wrapped += any(len(c.points) > 2 for c in cables)
    assert checked >= 40 and agreed_wrapped >= 10  # cables that wrap corners among them
    assert 25 < held < checked  # the loads are held at some points and not at others
