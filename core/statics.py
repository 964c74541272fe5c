"""Statics of the robot held by taut cables (paper §III-A to §III-C, Fig. 6).

At the robot each taut cable pulls along a unit vector ``e_i`` (towards its temporary control
point, the cable's bend nearest the robot).  Equilibrium needs tensions ``F_i >= 0``, not all zero,
with ``sum F_i e_i = 0`` (§III-B).

* **interior** state: the directions positively span the plane (the origin is strictly inside
  their convex hull), so the robot can be pushed in every direction (Fig. 6a);
* **boundary state in the open area**: the directions lie in a closed half-plane -- they span a
  line (Fig. 6b, c: two opposite cables balance) or all point to one side, which no non-negative
  tensions can balance (§III-C 1);
* **touching an obstacle**: the robot is on an obstacle's edge or corner, whose contact force
  may carry the net cable force (§III-C 2, Fig. 6d).

The tension distribution solves the small non-negative least-squares problem
``min |A F - b|, F >= 0`` with ``A = [e_1 ... e_n; 1 ... 1]``, ``b = (-load, 1)``: the last row fixes
the scale when there is no external load.  Lawson-Hanson's active-set NNLS is implemented here
with numpy (a handful of cables; scipy is not a dependency).

>>> s = classify((0, 0), [(1, 0), (-1, 1), (-1, -1)])
>>> s.state, [round(f, 4) for f in s.tensions]
('interior', [0.4142, 0.2929, 0.2929])
>>> classify((0, 0), [(1, 0), (-1, 0)]).state, classify((0, 0), [(1, 1), (1, -1)]).tensions
('boundary', None)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import shapely

from .environment import Environment
from .geometry import Point, as_point

Array = npt.NDArray[np.float64]

__all__ = [
    "INTERIOR", "BOUNDARY", "TOUCHING", "Statics", "unit_directions", "max_angular_gap",
    "positively_spanning", "nnls", "tension_distribution", "classify", "classify_cables",
]

INTERIOR = "interior"
BOUNDARY = "boundary"
TOUCHING = "touching"


@dataclass(frozen=True)
class Statics:
    """The robot's static state and a non-negative tension distribution (``None`` if none exists).

    ``span`` is ``"plane"`` (positively spanning), ``"line"`` (the directions span one line through
    the robot, balanced by opposite cables) or ``"half-plane"`` (all on one side, unbalanced).
    """

    state: str
    span: str
    directions: tuple[Point, ...]
    tensions: tuple[float, ...] | None
    touching: bool


def unit_directions(robot: Sequence[float], targets: Sequence[Sequence[float]]) -> Array:
    """``(n, 2)`` unit vectors from ``robot`` to each target (zero-length ones dropped)."""
    r: Array = np.asarray(as_point(robot), dtype=np.float64)
    d: Array = np.asarray(targets, dtype=np.float64).reshape(-1, 2) - r
    n: Array = np.hypot(d[:, 0], d[:, 1])
    keep = n > 0
    out: Array = d[keep] / n[keep, None]
    return out


def max_angular_gap(directions: Array) -> float:
    """Largest angle between angularly consecutive directions (``2 pi`` for a single one).

    >>> round(max_angular_gap(np.array([[1, 0], [0, 1], [-1, 0]])), 4)
    3.1416
    """
    if len(directions) == 0:
        return 2 * math.pi
    a = np.sort(np.arctan2(directions[:, 1], directions[:, 0]))
    gaps = np.diff(np.concatenate([a, [a[0] + 2 * math.pi]]))
    return float(gaps.max())


def positively_spanning(directions: Array, *, tol: float = 1e-9) -> bool:
    """Do the directions positively span the plane (every angular gap below ``pi``)?"""
    return len(directions) >= 3 and max_angular_gap(directions) < math.pi - tol


def nnls(A: Array, b: Array, *, max_iter: int = 200) -> Array:
    """Lawson-Hanson non-negative least squares: ``argmin |A x - b|`` over ``x >= 0``.

    >>> nnls(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([2.0, -1.0])).tolist()
    [2.0, 0.0]
    """
    m, n = A.shape
    x = np.zeros(n)
    passive = np.zeros(n, bool)
    tol = 10 * np.finfo(float).eps * max(1.0, float(np.abs(A).max(initial=0.0))) * max(m, n)
    for _ in range(max_iter):
        w = A.T @ (b - A @ x)
        if passive.all() or (w[~passive] <= tol).all():
            break
        j = int(np.argmax(np.where(passive, -np.inf, w)))
        passive[j] = True
        while True:
            z = np.zeros(n)
            z[passive] = np.linalg.lstsq(A[:, passive], b, rcond=None)[0]
            if (z[passive] > tol).all():
                x = z
                break
            bad = passive & (z <= tol)
            alpha = float(np.min(x[bad] / (x[bad] - z[bad])))
            x = x + alpha * (z - x)
            passive &= x > tol
            x[~passive] = 0.0
    return x


def tension_distribution(
    directions: Array, load: Sequence[float] = (0.0, 0.0), *, tol: float = 1e-9
) -> Array | None:
    """Tensions ``F >= 0`` with ``sum F_i e_i + load = 0`` (summing to 1 when ``load`` is zero).

    ``None`` when no such tensions exist (the residual exceeds ``tol``).

    Parameters
    ----------
    directions : numpy.ndarray
        Unit vectors from the robot along each taut cable, shape ``(n, 2)``.
    load : (float, float)
        An external force on the robot (default none).
    tol : float
        Largest residual force accepted.

    Returns
    -------
    numpy.ndarray or None
        The tensions, one per cable, or ``None`` when no non-negative tensions balance the load.
    """
    e = np.asarray(directions, float).reshape(-1, 2)
    if len(e) == 0:
        return None
    f = np.asarray(load, float)
    if not f.any():
        A = np.vstack([e.T, np.ones(len(e))])
        b = np.array([0.0, 0.0, 1.0])
    else:
        A, b = e.T, -f
    x = nnls(A, b)
    scale = max(1.0, float(np.abs(b).max()))
    return x if float(np.abs(A @ x - b).max()) <= tol * scale else None


def classify(
    robot: Sequence[float],
    targets: Sequence[Sequence[float]],
    *,
    env: Environment | None = None,
    tol: float = 1e-9,
) -> Statics:
    """The static state at ``robot`` with taut cables pulling towards ``targets`` (§III-A..C).

    ``targets`` are the cables' temporary control points.  With ``env`` given, a robot on an
    obstacle's edge or corner is in the touching state, whatever the directions.

    Parameters
    ----------
    robot : (float, float)
        The robot's position.
    targets : sequence of (float, float)
        Each cable's control point.
    env : Environment, optional
        The obstacles, to detect the touching state.
    tol : float
        Tolerance of the spanning test.

    Returns
    -------
    Statics
        The state (interior, boundary or touching) and the tensions.
    """
    r = as_point(robot)
    e = unit_directions(r, targets)
    tensions = tension_distribution(e, tol=tol)
    if positively_spanning(e, tol=tol):
        span = "plane"
    elif tensions is not None:
        span = "line"
    else:
        span = "half-plane"
    touching = bool(env is not None and env.obstacles and _on_obstacle(env, r, tol))
    state = TOUCHING if touching else (INTERIOR if span == "plane" else BOUNDARY)
    return Statics(
        state, span, tuple((float(x), float(y)) for x, y in e),
        None if tensions is None else tuple(float(v) for v in tensions), touching,
    )


def _on_obstacle(env: Environment, p: Point, tol: float) -> bool:
    scale = max(env.width, env.height)
    return bool(env.solid.boundary.distance(shapely.Point(*p)) <= tol * scale)


def classify_cables(robot: Sequence[float], cables: Sequence[object], env: Environment | None = None) -> Statics:
    """:func:`classify` for ``core.motion.CableState`` objects (their ``control_point``)."""
    return classify(robot, [c.control_point for c in cables], env=env)  # type: ignore[attr-defined]
