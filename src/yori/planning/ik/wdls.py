"""Weighted damped least squares IK: the seed's Pseudocode 1 with the joint-limit weight eq. 2.32.

Reading of the seed. Eq. 2.32 defines, per joint,
``w_i = 1 / ((q_i - qmin_i)^2 + eps) + 1 / ((qmax_i - q_i)^2 + eps)``, which *grows* towards a
limit. Pseudocode 1 as printed updates ``qdot = W J^T (J W J^T + lambda I)^-1 err``, which would
move a joint near its limit *more*. We read ``W`` as the metric of the weighted least-norm
problem ``min qdot^T W qdot + |J qdot - err|^2 / lambda`` (Chan & Dubey 1995), whose solution is

    qdot = W^-1 J^T (J W^-1 J^T + lambda I)^-1 err,

so a joint near a limit becomes stiff. As in Chan & Dubey, the penalty only applies to motion
*towards* the nearer limit: a joint moving away from it gets the mid-range weight (this is
``directional=True``; without it a joint that reached a limit would stay nearly frozen). Each
step is then Euler-integrated (``q += dt qdot``, Pseudocode 1 line 13), its size capped at
``max_step`` rad, and clamped to ``[qmin, qmax]`` so the iterate never leaves the limits.

The pose error is ``log6(T^-1 T_target)`` expressed in the body axes at the frame origin
(:func:`yori.planning.ik.se3.pose_error_world`), matching Jacobians ``[linear; angular]`` with
body-frame axes (the robot model's and :class:`~yori.planning.ik.kinematics.DHKinematics`').
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError
from yori.planning.ik.se3 import pose_error_world

__all__ = [
    "ResidualFn",
    "WDLSParams",
    "WDLSResult",
    "joint_limit_weight",
    "wdls_pose",
    "wdls_solve",
]

FloatArray = NDArray[np.float64]
_SOLVE1 = getattr(getattr(np.linalg, "_umath_linalg", None), "solve1", None)
"""The gufunc behind ``np.linalg.solve(A, vector)`` (None if numpy stops exposing it)."""
#: q -> (error vector m, Jacobian m x n) of the stacked task; error = what J qdot should produce.
ResidualFn = Callable[[FloatArray], tuple[FloatArray, FloatArray]]


@dataclass(frozen=True)
class WDLSParams:
    """Parameters of Pseudocode 1 (names as in the seed where it names them)."""

    max_iterations: int = 200  # n_iter
    dt: float = 1.0  # Euler step; 1 = a full damped Gauss-Newton step
    tolerance: float = 1e-10  # stop when |err| < tolerance (err mixes m and rad)
    damping: float = 1e-6  # lambda (constant part)
    adaptive_damping: float = 1.0  # lambda += adaptive_damping |err|^2 (Sugihara 2011)
    epsilon: float = 1e-3  # eps of eq. 2.32, rad^2
    max_step: float = 0.25  # cap on |dt qdot|_inf per iteration, rad
    directional: bool = True  # penalise only motion towards the nearer limit
    stall_window: int = 0  # > 0: give up when |err| fell < 5 % over this many iterations

    def __post_init__(self) -> None:
        if self.max_iterations < 1 or self.dt <= 0 or self.damping < 0 or self.epsilon <= 0:
            raise InvalidInputError(f"invalid WDLS parameters: {self}")


@dataclass(frozen=True)
class WDLSResult:
    """Outcome of one WDLS run (a value, never an exception)."""

    q: FloatArray
    converged: bool
    iterations: int
    error_norm: float


def joint_limit_weight(
    q: ArrayLike, lower: ArrayLike, upper: ArrayLike, epsilon: float
) -> FloatArray:
    """The diagonal of eq. 2.32 at ``q``."""
    qq = np.asarray(q, dtype=float)
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    return 1.0 / ((qq - lo) ** 2 + epsilon) + 1.0 / ((hi - qq) ** 2 + epsilon)


def _solve(A: FloatArray, b: FloatArray, damping: float) -> FloatArray:
    """``np.linalg.solve(A, b)`` for the damped ``A = J W^-1 J^T + damping I``: with damping > 0
    ``A`` is positive definite, so the gufunc behind ``np.linalg.solve`` is called directly (the
    same LAPACK routine, the same numbers, without the wrapper's checks: half its cost at 5x5)."""
    if damping > 0.0 and _SOLVE1 is not None:
        return _SOLVE1(A, b, signature="dd->d")  # type: ignore[no-any-return]
    return np.asarray(np.linalg.solve(A, b), dtype=float)


def _step(err: FloatArray, J: FloatArray, w_inv: FloatArray, damping: float) -> FloatArray:
    JW = J * w_inv  # J W^-1 (W diagonal)
    A = JW @ J.T
    A.flat[:: A.shape[0] + 1] += damping  # the diagonal (cheaper than diag_indices_from)
    return w_inv * (J.T @ _solve(A, err, damping))


def wdls_solve(
    residual: ResidualFn,
    q0: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    params: WDLSParams | None = None,
) -> WDLSResult:
    """Run Pseudocode 1 on a stacked task ``residual(q) -> (err, J)`` from ``q0``.

    ``q`` stays within ``[lower, upper]`` at every iteration (``q0`` is clamped first).
    """
    p = params or WDLSParams()
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    q = np.clip(np.asarray(q0, dtype=float).copy(), lo, hi)
    w_mid = joint_limit_weight(0.5 * (lo + hi), lo, hi, p.epsilon)
    mid = 0.5 * (lo + hi)
    eps = p.epsilon
    err_norm = float("inf")
    history: list[float] = []
    w_ = p.stall_window
    for i in range(p.max_iterations):
        err, J = residual(q)
        err_norm = math.sqrt(err @ err)  # == np.linalg.norm(err), without its overhead
        if err_norm < p.tolerance:
            return WDLSResult(q=q, converged=True, iterations=i, error_norm=err_norm)
        history.append(err_norm)
        if w_ and len(history) > w_ and err_norm > 0.95 * history[-1 - w_]:
            return WDLSResult(q=q, converged=False, iterations=i, error_norm=err_norm)
        lam = p.damping + p.adaptive_damping * err_norm * err_norm
        w = 1.0 / ((q - lo) ** 2 + eps) + 1.0 / ((hi - q) ** 2 + eps)  # joint_limit_weight
        dq = _step(err, J, 1.0 / w, lam)
        if p.directional:
            away = np.sign(dq) == np.sign(mid - q)  # moving away from the nearer limit
            if away.any():
                w = np.where(away, np.minimum(w, w_mid), w)
                dq = _step(err, J, 1.0 / w, lam)
        dq *= p.dt
        biggest = float(np.abs(dq).max()) if dq.size else 0.0
        if biggest > p.max_step:
            dq *= p.max_step / biggest
        q = np.minimum(np.maximum(q + dq, lo), hi)  # np.clip, without its wrapper
    err, _ = residual(q)
    err_norm = math.sqrt(err @ err)
    return WDLSResult(
        q=q,
        converged=err_norm < p.tolerance,
        iterations=p.max_iterations,
        error_norm=err_norm,
    )


def wdls_pose(
    fk: Callable[[FloatArray], FloatArray],
    jacobian: Callable[[FloatArray], FloatArray],
    T_target: ArrayLike,
    q0: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    params: WDLSParams | None = None,
    position_only: bool = False,
) -> WDLSResult:
    """WDLS for one frame given ``fk(q) -> 4x4`` and ``jacobian(q) -> 6 x n`` callbacks.

    ``position_only`` uses the translation rows only (``T_target[:3, 3]`` is the goal).
    """
    Tt = np.asarray(T_target, dtype=float)

    def residual(q: FloatArray) -> tuple[FloatArray, FloatArray]:
        T = fk(q)
        J = jacobian(q)
        if position_only:
            return Tt[:3, 3] - T[:3, 3], J[:3]
        return pose_error_world(T, Tt), J

    return wdls_solve(residual, q0, lower, upper, params)
