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
the scale when there is no external load (scipy's NNLS).  Tension limits, loads and friction at the
wrapped corners: :func:`hold` here, on top of ``core.wrench`` and ``core.wraps``.

>>> s = classify((0, 0), [(1, 0), (-1, 1), (-1, -1)])
>>> s.state, [round(f, 4) for f in s.tensions]
('interior', [0.4142, 0.2929, 0.2929])
>>> classify((0, 0), [(1, 0), (-1, 0)]).state, classify((0, 0), [(1, 1), (1, -1)]).tensions
('boundary', None)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.optimize
import shapely

from .environment import Environment
from .geometry import Point, as_point
from .motion import CableState
from .wraps import CableWraps, cable_wraps, cables_cross
from .wrench import MOVE, Limits, capacity_margin, is_feasible, min_norm_tensions, robot_bounds, shortfall

Array = npt.NDArray[np.float64]

__all__ = [
    "INTERIOR", "BOUNDARY", "TOUCHING", "Statics", "unit_directions", "max_angular_gap",
    "positively_spanning", "nnls", "tension_distribution", "classify", "classify_cables",
    "CableHold", "Holding", "cable_directions", "hold",
]

INTERIOR = "interior"
BOUNDARY = "boundary"
TOUCHING = "touching"


@dataclass(frozen=True)
class Statics:
    """The robot's static state and a non-negative tension distribution (``None`` if none exists).

    ``span`` is ``"plane"`` (positively spanning), ``"line"`` (the directions span one line through
    the robot, balanced by opposite cables) or ``"half-plane"`` (all on one side, unbalanced).

    Parameters
    ----------
    state : str
        ``"interior"``, ``"boundary"`` or ``"touching"`` (§III-B, §III-C).
    span : str
        ``"plane"``, ``"line"`` or ``"half-plane"``.
    directions : tuple of (float, float)
        Unit vectors from the robot towards each control point (zero-length ones dropped).
    tensions : tuple of float or None
        Non-negative tensions summing to 1 that balance the directions; ``None`` when none exist.
    touching : bool
        Whether the robot is on an obstacle's edge or corner.

    Examples
    --------
    >>> from cablebot.core import classify
    >>> s = classify((0, 0), [(1, 0), (-1, 0)])  # two opposite cables
    >>> s.state, s.span, [round(t, 3) for t in s.tensions]
    ('boundary', 'line', [0.5, 0.5])
    >>> classify((0, 0), [(1, 1), (1, -1)]).span  # both pull to the right: unbalanced
    'half-plane'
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


def nnls(A: Array, b: Array) -> Array:
    """Non-negative least squares ``argmin |A x - b|`` over ``x >= 0`` (scipy's Lawson-Hanson).

    >>> nnls(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([2.0, -1.0])).tolist()
    [2.0, 0.0]
    """
    x: Array = scipy.optimize.nnls(np.asarray(A, float), np.asarray(b, float))[0]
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

    Examples
    --------
    >>> import numpy as np
    >>> from cablebot.core import tension_distribution
    >>> up = np.array([[-0.6, 0.8], [0.6, 0.8]])  # two cables pulling up-left and up-right
    >>> tension_distribution(up, (0.0, -9.81)).round(3).tolist()  # holding 1 kg
    [6.131, 6.131]
    >>> print(tension_distribution(up))  # no load: nothing balances them
    None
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

    Examples
    --------
    >>> from cablebot.core import Environment, Obstacle, classify
    >>> classify((5, 5), [(0, 0), (10, 5), (0, 10)]).state
    'interior'
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> s = classify((4, 5), [(0, 0), (0, 10)], env=env)  # on the square's left edge
    >>> s.state, s.span, s.tensions
    ('touching', 'half-plane', None)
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


@dataclass(frozen=True)
class CableHold:
    """One cable holding the robot: its class, wraps, robot-side bounds and tension, winch side.

    ``hold`` is the range of winch tensions that keeps ``tension`` at the robot without slipping over
    the corners, ``[T e^(-mu theta), T e^(mu theta)]``; ``haul`` the winch tension to reel in, ``T e^(mu theta)``.

    Parameters
    ----------
    word : str
        The cable's h-signature as text, robot -> winch.
    wraps : CableWraps
        The corners it wraps.
    exponent : float
        The friction exponent ``sum_k mu_k theta_k`` over those corners.
    bounds : (float, float)
        The robot-side tension bounds ``(lo, hi)`` from the limits and friction (``hi`` may be inf).
    tension : float or None
        The robot-side tension; ``None`` when the load is not held.

    Examples
    --------
    >>> from cablebot.core import Limits, WorkspaceMotion, boundary_from_cables, hold, load_force, load_level
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> h = hold(lv.environment, (60, 100), ws.cables_at((60, 100)), Limits(0.0, 100.0, load_force(2.0)), mu=0.3)
    >>> c = h.cables[2]  # under two corners of the square to the winch at (200, 200); haul = hold[1]
    >>> round(c.exponent, 3), round(c.bounds[1], 3), round(c.tension, 3), [round(w, 3) for w in c.hold]
    (0.53, 58.834, 20.81, [12.243, 35.371])
    """

    word: str
    wraps: CableWraps
    exponent: float
    bounds: tuple[float, float]
    tension: float | None

    @property
    def hold(self) -> tuple[float, float] | None:
        if self.tension is None:
            return None
        return (self.tension * math.exp(-self.exponent), self.tension * math.exp(self.exponent))

    @property
    def haul(self) -> float | None:
        return None if self.tension is None else self.tension * math.exp(self.exponent)


@dataclass(frozen=True)
class Holding:
    """The robot at ``point`` held by its cables against ``limits.force`` (§III-B with limits and loads).

    Parameters
    ----------
    point : (float, float)
        The robot's position.
    feasible : bool
        Whether the cables hold the load within their bounds.
    capacity_margin : float
        Distance from the required wrench to the edge of the tension zonotope (positive inside; may be infinite).
    cables : tuple of CableHold
        One per cable, in cable order.
    crossings : tuple of (int, int)
        Pairs ``(i, j)``, ``i < j``, of cables that cross properly (0-based).
    mode : str
        ``"move"`` or ``"hold"``: which robot-side bounds apply.
    reason : str
        Why the load is not held; empty when it is.

    Examples
    --------
    >>> from cablebot.core import Limits, WorkspaceMotion, boundary_from_cables, hold, load_force, load_level
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> h = hold(lv.environment, lv.robot, ws.cables_at(lv.robot), Limits(0.0, 100.0, load_force(mass=5.0)))
    >>> h.feasible, round(h.capacity_margin, 3), [round(t, 3) for t in h.tensions], h.crossings, h.reason
    (True, 111.928, [0.0, 28.921, 28.921, 0.0], (), '')
    """

    point: Point
    feasible: bool
    capacity_margin: float
    cables: tuple[CableHold, ...]
    crossings: tuple[tuple[int, int], ...]
    mode: str
    reason: str = ""
    """Why the load is not held (``core.wrench.shortfall``); empty when it is."""

    @property
    def tensions(self) -> tuple[float, ...] | None:
        ts = [c.tension for c in self.cables]
        return None if any(t is None for t in ts) else tuple(float(t) for t in ts if t is not None)

    def as_json(self) -> dict[str, object]:
        """The ``cablebot statics --json`` document (issue 25's keys; indices count from 0)."""
        return {
            "point": [self.point[0], self.point[1]], "feasible": self.feasible, "mode": self.mode,
            "tensions": None if self.tensions is None else list(self.tensions),
            "capacity_margin": _finite_or_none(self.capacity_margin),
            "crossings": [list(p) for p in self.crossings], "reason": self.reason or None,
            "cables": [{
                "word": c.word, "wraps": c.wraps.as_json(), "wrap_angle": c.wraps.wrap_angle,
                "friction_exponent": c.exponent, "bounds": [c.bounds[0], _finite_or_none(c.bounds[1])],
                "free_segment": [list(p) for p in c.wraps.free_segment],
                "winch_tension": None if c.tension is None else {"hold": list(c.hold or ()), "haul": c.haul},
            } for c in self.cables],
        }


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def cable_directions(robot: Sequence[float], controls: Sequence[Sequence[float]]) -> Array:
    """``(n, 2)`` unit vectors from the robot to each control point (a zero row where they coincide)."""
    r: Array = np.asarray(as_point(robot), dtype=np.float64)
    d: Array = np.asarray(controls, dtype=np.float64).reshape(-1, 2) - r
    n: Array = np.hypot(d[:, 0], d[:, 1])
    out: Array = np.divide(d, n[:, None], out=np.zeros_like(d), where=n[:, None] > 0)
    return out


def hold(
    env: Environment,
    robot: Sequence[float],
    cables: Sequence[CableState],
    limits: Limits | None = None,
    mu: float | Mapping[str, float] = 0.0,
    mode: str = MOVE,
) -> Holding:
    """Can the cables (``WorkspaceMotion.cables_at``, robot -> winch) hold the load at ``robot``?

    The minimum 2-norm robot-side tensions within the bounds that ``limits`` and the friction over
    each cable's wrapped corners give (``core.wrench``), the capacity margin, and whether cables cross.

    Parameters
    ----------
    env : Environment
        The obstacles (for the corners each cable wraps).
    robot : (x, y)
        The robot's position.
    cables : sequence of CableState
        The cables at that position, robot -> winch.
    limits : Limits, optional
        Winch tension limits and the load; None: no limits, no load.
    mu : float or mapping of obstacle id to float
        Friction coefficient over wrapped corners (one for all, or per obstacle).
    mode : {"move", "hold"}
        Bounds for moving the robot (narrower with friction) or for holding it still.

    Returns
    -------
    Holding
        Whether it is held, the tensions, the capacity margin, crossing cables and the reason when not.

    Examples
    --------
    >>> from cablebot.core import Limits, WorkspaceMotion, boundary_from_cables, hold, load_force, load_level
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> cables = ws.cables_at(lv.robot)  # the robot at (100, 40), cables straight to the corners
    >>> strong, weak = (hold(lv.environment, lv.robot, cables, Limits(0.0, t, load_force(5.0))) for t in (100.0, 10.0))
    >>> strong.feasible, weak.feasible, weak.reason  # 5 kg on winches of at most 100, then 10
    (True, False, 'b2 would need 28.92 > 10; b3 would need 28.92 > 10')
    """
    r = as_point(robot)
    limits = limits or Limits()
    wraps = [cable_wraps(env, c.points) for c in cables]
    k = np.array([w.friction_exponent(mu) for w in wraps])
    t_min, t_max = limits.per_cable(len(cables))
    lo, hi = robot_bounds(t_min, t_max, k, mode)
    e = cable_directions(r, [c.control_point for c in cables])
    w = limits.wrench
    margin = float(capacity_margin(e, lo, hi, w))
    ok = bool(is_feasible(margin, lo, w)) and bool(np.all(lo <= hi))
    t = min_norm_tensions(e, lo, hi, w) if ok else None
    return Holding(
        r, ok, margin,
        tuple(CableHold(str(c.word), wr, float(ki), (float(a), float(b)), None if t is None else float(ti))
              for c, wr, ki, a, b, ti in zip(cables, wraps, k, lo, hi, t if t is not None else [None] * len(k))),
        tuple(cables_cross([c.points for c in cables])), mode, "" if ok else shortfall(e, lo, hi, w),
    )
