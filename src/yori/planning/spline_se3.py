"""A quintic spline in SE(3) through Cartesian waypoints (seed 2.4.2, Fig. 2.36).

Each pose is written in six coordinates relative to the first waypoint ``T0``: the position and
the rotation vector ``r_k = log(R0^T R_k)`` (the body-frame orientation offset). The spline is the
C2 piecewise quintic through these coordinates that starts and ends at rest and minimises the
integrated squared jerk (the same problem as :func:`yori.planning.min_jerk.min_jerk_through_vias`,
solved per coordinate), and the pose is ``R(t) = R0 exp([r(t)])``, ``p(t)`` as interpolated.
The rotation-vector chart is smooth while every orientation is within pi of ``R0`` (checked).
The spline is parameterised by time ``t`` in [0, duration]; as a geometric path it is used with
``s = t / duration``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError
from yori.planning.ik.se3 import log3
from yori.planning.min_jerk import optimal_fractions, through_vias_coefficients

__all__ = ["SE3QuinticSpline", "exp3"]

FloatArray = NDArray[np.float64]


def exp3(w: ArrayLike) -> FloatArray:
    """Rotation matrices ``exp([w])`` for rotation vectors ``w`` (..., 3) (Rodrigues)."""
    wv = np.asarray(w, dtype=float)
    th = np.linalg.norm(wv, axis=-1)[..., None, None]
    K = np.zeros((*wv.shape[:-1], 3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -wv[..., 2], wv[..., 1], -wv[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = wv[..., 2], -wv[..., 1], wv[..., 0]
    small = th < 1e-8
    ths = np.where(small, 1.0, th)
    a = np.where(small, 1.0 - th**2 / 6.0, np.sin(ths) / ths)
    b = np.where(small, 0.5 - th**2 / 24.0, (1.0 - np.cos(ths)) / ths**2)
    return np.eye(3) + a * K + b * (K @ K)


@dataclass(frozen=True)
class SE3QuinticSpline:
    """Piecewise quintic through poses: ``knots`` (K,) times, ``coeffs`` (K-1, 6, 6)."""

    base: FloatArray  # 4x4, the first waypoint
    knots: FloatArray
    coeffs: FloatArray
    waypoints: FloatArray  # (K, 4, 4)

    @classmethod
    def through(
        cls,
        poses: Sequence[ArrayLike] | ArrayLike,
        duration: float = 1.0,
        fractions: Sequence[float] | None = None,
    ) -> SE3QuinticSpline:
        """The minimum-jerk quintic spline through ``poses`` (K >= 2 homogeneous 4x4).

        ``fractions`` splits ``duration`` over the segments (default: the jerk-optimal split).
        """
        P = np.asarray(poses, dtype=float)
        if P.ndim != 3 or P.shape[1:] != (4, 4) or P.shape[0] < 2:
            raise InvalidInputError("SE(3) spline needs at least two 4x4 poses")
        if duration <= 0.0:
            raise InvalidInputError(f"duration must be positive, got {duration}")
        R0 = P[0, :3, :3]
        rel = []
        for k, T in enumerate(P):
            w = log3(R0.T @ T[:3, :3])
            if np.linalg.norm(w) > np.pi - 1e-3:
                raise InvalidInputError(
                    f"waypoint {k} is rotated by ~pi from the first: the rotation-vector chart "
                    "is singular there; insert an intermediate waypoint"
                )
            rel.append(np.concatenate([T[:3, 3], w]))
        X = np.array(rel)
        if fractions is None:
            # balance positions (m) against rotations (rad): 1 rad ~ 0.3 m of tool motion
            scale = np.array([1.0, 1.0, 1.0, 0.3, 0.3, 0.3])
            f = optimal_fractions(X * scale)
        else:
            f = np.asarray(fractions, dtype=float)
            if f.shape != (P.shape[0] - 1,) or np.any(f <= 0):
                raise InvalidInputError(f"need {P.shape[0] - 1} positive segment fractions")
            f = f / f.sum()
        h = f * duration
        c, _ = through_vias_coefficients(X, h)
        knots = np.concatenate([[0.0], np.cumsum(h)])
        return cls(P[0].copy(), knots, c, P.copy())

    @property
    def duration(self) -> float:
        return float(self.knots[-1])

    def coordinates(self, t: ArrayLike, order: int = 0) -> FloatArray:
        """The six coordinates (position, rotation vector) or their time derivative, (..., 6)."""
        tt = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        seg = np.clip(np.searchsorted(self.knots, tt, side="right") - 1, 0, len(self.knots) - 2)
        h = (self.knots[seg + 1] - self.knots[seg])[..., None]
        s = (tt - self.knots[seg])[..., None] / h
        c = self.coeffs[seg]  # (..., 6, 6)
        out = np.zeros(c.shape[:-1])
        for k in range(order, 6):
            fac = float(np.prod(np.arange(k - order + 1, k + 1)))
            out = out + fac * c[..., k] * s ** (k - order)
        return out / h**order

    def poses(self, t: ArrayLike) -> FloatArray:
        """Homogeneous poses (..., 4, 4) at times ``t``."""
        x = self.coordinates(t)
        T = np.zeros((*x.shape[:-1], 4, 4))
        T[..., :3, :3] = self.base[:3, :3] @ exp3(x[..., 3:])
        T[..., :3, 3] = x[..., :3]
        T[..., 3, 3] = 1.0
        return T

    def pose(self, t: float) -> FloatArray:
        return self.poses(np.asarray(t, dtype=float))
