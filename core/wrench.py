"""Wrench feasibility of the robot held by taut cables: tension limits, loads, friction (§III-B).

At the robot cable ``i`` pulls with tension ``T_i`` along the unit vector ``e_i`` towards its temporary
control point (§III-B, §V-B).  An external force ``f`` (a mass times gravity, or a task force) is held
when ``E T + f = 0`` with ``E = [e_1 ... e_n]`` and ``lo_i <= T_i <= hi_i``.  The tensions that the
cables can apply form the zonotope ``Z = {E T : lo <= T <= hi}``; the pose is *wrench-feasible* when
the required wrench ``w = -f`` lies in ``Z``.

* **Capacity margin** (the quality measure): ``min_u (h_Z(u) - u . w)`` over the unit normals ``u`` of
  ``Z``'s edges -- the distance from ``w`` to the edge of ``Z`` (positive inside, in force units).  A
  planar zonotope's edges are translates of its generators, so its normals are ``+-perp(e_j)`` and the
  margin is closed-form and vectorised over many poses (:func:`capacity_margin`).
* **Held with no load**: with ``w = 0`` and no tension floor the zero tensions are in ``Z``; the robot is
  held only when the cables can pull it taut in every direction, i.e. when they positively span the
  plane (wrench closure, §III-B): then, and only then, the margin is positive.
* **Winch limits and friction**: the winch limits ``[t_min, t_max]`` act at the winch.  A cable turning
  by ``theta`` over corners with friction ``mu`` changes tension by up to ``e^(mu theta)`` on the way
  (``core.wraps``).  To move the robot a winch must both haul in (``W = T e^(mu theta) <= t_max``) and pay
  out (``W = T e^(-mu theta) >= t_min``), so the robot-side bounds are
  ``[t_min e^(mu theta), t_max e^(-mu theta)]`` (``mode="move"``, the default); merely holding still
  they widen to ``[t_min e^(-mu theta), t_max e^(mu theta)]`` (``mode="hold"``).
* **Distribution**: the minimum 2-norm tensions in the bounds (CASPR's default), a small QP: HiGHS's LP
  says whether it is feasible, its planar dual gives the exact minimum (:func:`min_norm_tensions`).

>>> e = np.array([[-0.6, 0.8], [0.6, 0.8]])  # two cables, 53.13 degrees above the horizontal
>>> t = min_norm_tensions(e, [0, 0], [np.inf, np.inf], [0.0, 9.81])
>>> [round(float(v), 4) for v in t]   # m g / (2 sin alpha) each, m = 1
[6.1312, 6.1312]
>>> round(float(capacity_margin(e, [0, 0], [10, 10], [0, 9.81])), 4)
3.714
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import linprog

from .errors import CablebotError

Array = npt.NDArray[np.float64]

__all__ = ["MOVE", "HOLD", "Limits", "load_force", "robot_bounds", "capacity_margin", "is_feasible",
           "feasible_tensions", "min_norm_tensions", "shortfall"]

MOVE = "move"
HOLD = "hold"


@dataclass(frozen=True)
class Limits:
    """Winch tension limits (the same for every winch, or one per winch) and the load at the robot.

    ``force`` is the external force on the robot: ``mass * gravity`` plus any task force.

    Parameters
    ----------
    t_min : float or tuple of float
        The lowest winch tension, for every winch or one per winch (finite, at least 0).
    t_max : float or tuple of float
        The highest winch tension, likewise (may be inf).
    force : (float, float)
        The external force on the robot (:func:`load_force`).

    Raises
    ------
    CablebotError
        The limits break ``0 <= t_min <= t_max`` with ``t_min`` finite, or the force is not finite.

    Examples
    --------
    >>> from cablebot.core import Limits, load_force
    >>> lim = Limits(0.0, 100.0, load_force(mass=2.0, force=(5.0, 0.0)))
    >>> lim.force, lim.wrench.tolist()  # the cables must supply minus the load
    ((5.0, -19.62), [-5.0, 19.62])
    >>> Limits(5.0, 1.0)
    Traceback (most recent call last):
    ...
    cablebot.core.errors.CablebotError: tension limits need 0 <= t_min <= t_max, t_min finite; got 5.0, 1.0
    """

    t_min: float | tuple[float, ...] = 0.0
    t_max: float | tuple[float, ...] = math.inf
    force: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        lo, hi = np.atleast_1d(self.t_min).astype(float), np.atleast_1d(self.t_max).astype(float)
        if (lo < 0).any() or np.isnan(lo).any() or np.isnan(hi).any() or (hi < lo).any() or np.isinf(lo).any():
            raise CablebotError(
                f"tension limits need 0 <= t_min <= t_max, t_min finite; got {self.t_min}, {self.t_max}")
        if not all(math.isfinite(v) for v in self.force):
            raise CablebotError(f"the force must be finite, got {self.force}")

    @property
    def wrench(self) -> Array:
        """``w = -f``: what the cables must supply."""
        return -np.asarray(self.force, float)

    def per_cable(self, n: int) -> tuple[Array, Array]:
        """``(t_min, t_max)`` as arrays of length ``n``."""
        lo = np.broadcast_to(np.asarray(self.t_min, float), (n,)).copy()
        hi = np.broadcast_to(np.asarray(self.t_max, float), (n,)).copy()
        return lo, hi


def load_force(mass: float = 0.0, gravity: Sequence[float] = (0.0, -9.81), force: Sequence[float] = (0.0, 0.0)
               ) -> tuple[float, float]:
    """The external force at the robot: ``mass * gravity + force``.

    Parameters
    ----------
    mass : float
        The robot's mass (with its payload).
    gravity : (float, float)
        The gravity vector (y up: ``(0, -9.81)``).
    force : (float, float)
        A task force on the robot.

    Returns
    -------
    (float, float)
        The total external force.

    Examples
    --------
    >>> from cablebot.core import load_force
    >>> load_force(mass=2.0)
    (0.0, -19.62)
    >>> load_force(2.0, force=(5.0, 0.0))  # plus a task force pushing right
    (5.0, -19.62)
    """
    return (float(mass * gravity[0] + force[0]), float(mass * gravity[1] + force[1]))


def robot_bounds(t_min: Array, t_max: Array, exponent: Array, mode: str = MOVE) -> tuple[Array, Array]:
    """Robot-side tension bounds from winch limits and each cable's ``sum mu theta`` (module docstring)."""
    k = np.asarray(exponent, float)
    if mode == MOVE:
        return t_min * np.exp(k), t_max * np.exp(-k)
    if mode == HOLD:
        return t_min * np.exp(-k), t_max * np.exp(k)
    raise CablebotError(f"mode must be {MOVE!r} or {HOLD!r}, got {mode!r}")


def capacity_margin(directions: npt.ArrayLike, lo: npt.ArrayLike, hi: npt.ArrayLike, wrench: npt.ArrayLike) -> Array:
    """Signed distance from ``wrench`` to the edge of the zonotope ``{E T : lo <= T <= hi}``.

    Vectorised: ``directions`` ``(..., n, 2)`` unit vectors, ``lo``/``hi`` ``(..., n)`` (``hi`` may be
    ``inf``), ``wrench`` ``(..., 2)``.  ``+inf`` when ``Z`` is the whole plane, ``-inf`` with no cable.

    Parameters
    ----------
    directions : array_like, shape (..., n, 2)
        Unit vectors from the robot along each cable.
    lo, hi : array_like, shape (..., n)
        Robot-side tension bounds (``hi`` may be ``inf``).
    wrench : array_like, shape (..., 2)
        The wrench the cables must apply (minus the external force).

    Returns
    -------
    numpy.ndarray
        The margin per pose, in force units (positive: held with room to spare).

    Examples
    --------
    >>> import numpy as np
    >>> from cablebot.core import capacity_margin
    >>> e = np.array([[-0.6, 0.8], [0.6, 0.8]])  # two cables pulling up-left and up-right, at most 10 each
    >>> round(float(capacity_margin(e, [0, 0], [10, 10], [0.0, 9.81])), 3)  # 1 kg: held with 3.7 to spare
    3.714
    >>> round(float(capacity_margin(e, [0, 0], [10, 10], [0.0, 20.0])), 3)  # about 2 kg: 2.4 short
    -2.4
    """
    e = np.asarray(directions, float)
    if e.shape[-2] == 0:
        return np.full(e.shape[:-2], -np.inf)
    lo_, hi_ = np.broadcast_to(lo, e.shape[:-1]), np.broadcast_to(hi, e.shape[:-1])
    w = np.asarray(wrench, float)
    normals = np.stack([-e[..., 1], e[..., 0]], axis=-1)              # (..., n, 2): perp(e_j)
    normals = np.concatenate([normals, -normals], axis=-2)            # (..., 2n, 2)
    dots = np.einsum("...jk,...ik->...ji", normals, e)                # (..., 2n, n): u_j . e_i
    dots = np.where(np.abs(dots) < 1e-12, 0.0, dots)
    with np.errstate(invalid="ignore"):
        gain = np.where(dots > 0, hi_[..., None, :] * dots, lo_[..., None, :] * dots)
    gain = np.where(dots == 0, 0.0, gain)
    support = gain.sum(axis=-1)                                       # (..., 2n): h_Z(u_j)
    slack = support - np.einsum("...jk,...k->...j", normals, w)
    out: Array = np.min(slack, axis=-1)
    return out


def is_feasible(margin: npt.ArrayLike, lo: npt.ArrayLike, wrench: npt.ArrayLike, *, tol: float = 1e-9) -> Array:
    """Feasible poses from their margins: ``margin >= -tol``, or ``margin > tol`` when nothing loads the
    robot and no tension floor keeps it taut (then held means wrench closure, module docstring)."""
    m = np.asarray(margin, float)
    w = np.asarray(wrench, float)
    floorless = np.all(np.asarray(lo, float) <= 0, axis=-1) & np.all(w == 0, axis=-1)
    out: Array = np.where(floorless, m > tol, m >= -tol)
    return out


def feasible_tensions(directions: npt.ArrayLike, lo: npt.ArrayLike, hi: npt.ArrayLike, wrench: npt.ArrayLike
                      ) -> Array | None:
    """Some tensions in the bounds with ``E T = w`` (HiGHS LP maximising the smallest tension's
    distance from its floor, so that a floorless zero load asks for taut cables), or ``None``."""
    e = np.asarray(directions, float).reshape(-1, 2)
    n = len(e)
    if n == 0:
        return None
    lo_, hi_ = np.broadcast_to(np.asarray(lo, float), (n,)), np.broadcast_to(np.asarray(hi, float), (n,))
    w = np.asarray(wrench, float)
    cap = float(np.max(np.where(np.isfinite(hi_), hi_, 0.0), initial=0.0)) + float(np.abs(w).sum()) + 1.0
    # variables (T_1..T_n, s): maximise s with T_i - lo_i >= s, s <= cap (keeps the LP bounded)
    c = np.zeros(n + 1)
    c[-1] = -1.0
    a_ub = np.hstack([-np.eye(n), np.ones((n, 1))])
    a_eq = np.hstack([e.T, np.zeros((2, 1))])
    bounds = [(float(a), None if math.isinf(b) else float(b)) for a, b in zip(lo_, hi_)] + [(None, cap)]
    res = linprog(c, A_ub=a_ub, b_ub=-lo_, A_eq=a_eq, b_eq=w, bounds=bounds, method="highs")
    if res.status != 0:
        return None
    t: Array = np.asarray(res.x[:n], float)
    floorless = bool(np.all(lo_ <= 0) and not w.any())
    if floorless and res.x[-1] <= 1e-9 * cap:
        return None  # only the zero tensions balance: the robot is not held (no wrench closure)
    return t


def min_norm_tensions(directions: npt.ArrayLike, lo: npt.ArrayLike, hi: npt.ArrayLike, wrench: npt.ArrayLike
                      ) -> Array | None:
    """The minimum 2-norm tensions in the bounds with ``E T = w`` (``None`` when none exist).

    HiGHS decides feasibility (:func:`feasible_tensions`); the QP is then solved exactly through its
    dual in the plane: ``T(lam) = clip(E^T lam, lo, hi)`` minimises the Lagrangian, and ``lam`` minimises
    the convex piecewise-quadratic ``psi(lam) = sum Psi_i(e_i . lam) - lam . w`` (``Psi_i' = clip``);
    a semismooth Newton method with backtracking finds it, ending on the exact active set.
    With a floorless zero load the minimum is zero; the robot is then held at the scale fixed by
    ``sum T = 1`` (the paper's §III-B normalisation), the least-norm distribution of that sum.

    Parameters
    ----------
    directions : array_like, shape (n, 2)
        Unit vectors from the robot along each cable.
    lo, hi : array_like, shape (n,)
        Robot-side tension bounds (``hi`` may be ``inf``).
    wrench : array_like, shape (2,)
        The wrench the cables must apply.

    Returns
    -------
    numpy.ndarray or None
        The tensions, or None when no tensions in the bounds hold the wrench.

    Raises
    ------
    CablebotError
        The Newton iteration did not converge (a numerical failure, reported rather than hidden).

    Examples
    --------
    >>> import numpy as np
    >>> from cablebot.core import min_norm_tensions
    >>> e = np.array([[1.0, 0.0], [-0.6, 0.8], [-0.6, -0.8]])  # three cables spanning the plane
    >>> min_norm_tensions(e, [1, 1, 1], [np.inf] * 3, [0.0, 0.0]).round(3).tolist()  # a floor of 1 each
    [1.2, 1.0, 1.0]
    >>> print(min_norm_tensions(e, [0, 0, 0], [5, 5, 5], [0.0, 30.0]))  # lifting 30 with at most 5 each
    None
    """
    e = np.asarray(directions, float).reshape(-1, 2)
    n = len(e)
    start = feasible_tensions(e, lo, hi, wrench)
    if start is None:
        return None
    lo_, hi_ = np.broadcast_to(np.asarray(lo, float), (n,)), np.broadcast_to(np.asarray(hi, float), (n,))
    a_eq, b_eq = e.T, np.asarray(wrench, float)
    if np.all(lo_ <= 0) and not b_eq.any():
        a_eq, b_eq = np.vstack([e.T, np.ones(n)]), np.array([0.0, 0.0, 1.0])
        if np.any(start / start.sum() > hi_):
            return None
    t = _dual_newton(a_eq, lo_, hi_, b_eq)
    scale = 1.0 + float(np.abs(b_eq).max()) + float(np.abs(t).max())  # near-collinear cables: huge tensions
    if float(np.abs(a_eq @ t - b_eq).max()) > 1e-8 * scale:
        raise CablebotError(f"the tension QP did not converge (residual {np.abs(a_eq @ t - b_eq).max():.3g}); "
                            f"a feasible point is {start.tolist()}")
    return t


def _dual_newton(a: Array, lo: Array, hi: Array, b: Array, iters: int = 200) -> Array:
    """``argmin |T|^2`` over ``a T = b, lo <= T <= hi`` (feasible) by semismooth Newton on the dual."""
    lam: Array = np.asarray(np.linalg.lstsq(a @ a.T, b, rcond=None)[0], float)

    def psi(x: Array) -> float:
        s = a.T @ x
        with np.errstate(invalid="ignore"):  # the unused branches of an unbounded cable
            q = np.where(s < lo, lo * s - lo**2 / 2, np.where(s > hi, hi * s - hi**2 / 2, s**2 / 2))
        return float(q.sum() - x @ b)

    for _ in range(iters):
        s = a.T @ lam
        t = np.clip(s, lo, hi)
        g = a @ t - b
        if float(np.abs(g).max()) <= 1e-12 * (1.0 + float(np.abs(b).max()) + float(np.abs(t).max())):
            break
        free = (s > lo) & (s < hi)
        h = a[:, free] @ a[:, free].T + 1e-12 * np.eye(len(b))
        d = -np.linalg.lstsq(h, g, rcond=None)[0]
        step, base, slope = 1.0, psi(lam), float(g @ d)
        while psi(lam + step * d) > base + 1e-4 * step * slope and step > 1e-20:
            step /= 2
        lam = lam + step * d
    out: Array = np.clip(a.T @ lam, lo, hi)
    return out


def shortfall(directions: npt.ArrayLike, lo: npt.ArrayLike, hi: npt.ArrayLike, wrench: npt.ArrayLike) -> str:
    """Why the load is not held, in words (cables numbered from 1): which ceiling is too low, the
    floors, or directions that cannot pull against the load at all."""
    e = np.asarray(directions, float).reshape(-1, 2)
    lo_ = np.broadcast_to(np.asarray(lo, float), (len(e),))
    hi_ = np.broadcast_to(np.asarray(hi, float), (len(e),))
    w = np.asarray(wrench, float)
    if (lo_ > hi_).any():
        i = int(np.argmax(lo_ > hi_))
        return f"b{i + 1}: friction leaves no tension (floor {lo_[i]:.4g} above ceiling {hi_[i]:.4g} at the robot)"
    free = np.full(len(e), np.inf)
    t = min_norm_tensions(e, lo_, free, w)
    if t is not None:
        over = [f"b{i + 1} would need {t[i]:.4g} > {hi_[i]:.4g}" for i in range(len(e)) if t[i] > hi_[i] * (1 + 1e-9)]
        return "; ".join(over) or "the ceilings are too low for any distribution"
    if min_norm_tensions(e, np.zeros(len(e)), free, w) is not None:
        return "the tension floors cannot all be met"
    if not w.any():
        return "the cables do not positively span the plane (no wrench closure)"
    return "the cables cannot pull against the load (it lies outside the cone of their directions)"
