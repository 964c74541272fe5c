"""Statics (§III-A..C): states from cable directions, and non-negative tensions.

Oracle: for direction vectors ``d_i`` (integer, not normalised), tensions ``F >= 0`` not all zero
with ``sum F_i d_i / |d_i| = 0`` exist iff the origin is in the convex hull of the ``d_i``, and the
directions positively span the plane iff it is in the hull's interior (shapely, exact on integers).
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from cablebot.core.statics import (
    BOUNDARY,
    INTERIOR,
    TOUCHING,
    classify,
    classify_cables,
    nnls,
    positively_spanning,
    tension_distribution,
    unit_directions,
)
from tests.test_motion import fig7  # noqa: F401  (fixture)

vectors = st.lists(
    st.tuples(st.integers(-20, 20), st.integers(-20, 20)).filter(lambda v: v != (0, 0)),
    min_size=1, max_size=7,
)


def hull_oracle(vs) -> tuple[bool, bool]:
    """(origin in the closed hull, origin in the open hull)."""
    hull = shapely.MultiPoint([tuple(map(float, v)) for v in vs]).convex_hull
    o = shapely.Point(0, 0)
    return bool(hull.covers(o)), bool(hull.geom_type == "Polygon" and hull.contains(o))


@pytest.mark.parametrize(
    ("targets", "state", "span"),
    [
        ([(10, 0), (-10, 5), (-10, -5)], INTERIOR, "plane"),            # cables on all sides
        ([(0, 10), (10, 0), (0, -10), (-10, 0)], INTERIOR, "plane"),    # four corners
        ([(10, 0), (-10, 0)], BOUNDARY, "line"),                        # Fig. 6b: two opposite
        ([(10, 0), (-10, 0), (0, 10)], BOUNDARY, "line"),               # Fig. 6c: a third on one side
        ([(10, 5), (10, -5), (3, 9)], BOUNDARY, "half-plane"),          # all on one side
        ([(5, 5)], BOUNDARY, "half-plane"),
    ],
)
def test_known_configurations(targets, state, span):
    s = classify((0, 0), targets)
    assert (s.state, s.span) == (state, span)
    if span == "half-plane":
        assert s.tensions is None
    else:
        f = np.asarray(s.tensions)
        assert (f >= 0).all() and f.sum() == pytest.approx(1)
        assert np.abs(np.asarray(s.directions).T @ f).max() < 1e-9


def test_opposite_pair_shares_the_tension_equally():
    s = classify((0, 0), [(10, 0), (-3, 0)])
    assert s.tensions == pytest.approx((0.5, 0.5))


@given(vectors)
def test_spanning_and_tensions_match_convex_hull_oracle(vs):
    e = unit_directions((0, 0), vs)
    closed, open_ = hull_oracle(vs)
    assert positively_spanning(e) == open_
    f = tension_distribution(e)
    assert (f is not None) == closed
    if f is not None:
        assert (f >= 0).all()
        assert np.abs(e.T @ f).max() < 1e-8 and f.sum() == pytest.approx(1)


@given(vectors, st.tuples(st.integers(-5, 5), st.integers(-5, 5)))
def test_tensions_against_a_load(vs, load):
    """With a load ``w``: ``sum F_i e_i = -w`` solvable iff ``-w`` is in the cone of the e_i."""
    e = unit_directions((0, 0), vs)
    f = tension_distribution(e, load)
    # oracle: NNLS residual vs a brute-force check on pairs (a planar cone is spanned by two rays)
    target = -np.asarray(load, float)
    feasible = not target.any() or any(
        _in_cone(e[i], e[j], target) for i in range(len(e)) for j in range(len(e))
    )
    if not np.asarray(load).any():
        return  # covered by the normalised test above
    assert (f is not None) == feasible
    if f is not None:
        assert (f >= 0).all() and np.abs(e.T @ f - target).max() < 1e-8


def _in_cone(a, b, t) -> bool:
    m = np.column_stack([a, b])
    if abs(np.linalg.det(m)) < 1e-12:
        # collinear rays: t must lie along a (or b) with a non-negative multiple
        for u in (a, b):
            if abs(u[0] * t[1] - u[1] * t[0]) < 1e-9 and u @ t >= 0:
                return True
        return False
    x = np.linalg.solve(m, t)
    return bool((x >= -1e-9).all())


def test_nnls_matches_brute_force_on_small_problems():
    rng = np.random.default_rng(0)
    for _ in range(50):
        A = rng.normal(size=(3, 4))
        b = rng.normal(size=3)
        x = nnls(A, b)
        assert (x >= 0).all()
        best = np.inf
        for mask in range(1, 16):  # brute force over supports
            cols = [j for j in range(4) if mask >> j & 1]
            z = np.linalg.lstsq(A[:, cols], b, rcond=None)[0]
            if (z >= -1e-12).all():
                best = min(best, float(np.linalg.norm(A[:, cols] @ z - b)))
        best = min(best, float(np.linalg.norm(b)))
        assert np.linalg.norm(A @ x - b) == pytest.approx(best, abs=1e-9)


def test_touching_an_obstacle(fig7):  # noqa: F811
    env, _, m = fig7
    robot = (55.0, 130.0)  # on obstacle a's right side, part of the boundary
    s = classify_cables(robot, m.cables_at(robot), env)
    assert s.state == TOUCHING and s.touching
    free = classify_cables((100.0, 60.0), m.cables_at((100.0, 60.0)), env)
    assert free.state == INTERIOR and not free.touching


def test_workspace_boundary_is_a_boundary_state(fig7):  # noqa: F811
    """On the open part of the boundary the two neighbouring cables are opposite (§III-D)."""
    env, _, m = fig7
    for robot in [(100.0, 200.0), (132.5, 50.0), (27.5, 57.5)]:
        assert m.contains(robot)
        s = classify_cables(robot, m.cables_at(robot), env)
        assert s.state == BOUNDARY and s.span == "line", robot


def test_workspace_interior_is_interior(fig7):  # noqa: F811
    env, b, m = fig7
    rng = np.random.default_rng(1)
    inner = b.polygon.buffer(-2.0)
    n = 0
    while n < 15:
        p = (float(rng.uniform(0, 200)), float(rng.uniform(0, 200)))
        if inner.contains(shapely.Point(p)):
            assert classify_cables(p, m.cables_at(p), env).state == INTERIOR, p
            n += 1
