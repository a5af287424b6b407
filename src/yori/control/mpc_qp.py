"""The QP of the jerk-optimised dynamic MPC (seed eq. 2.34-2.37) on OSQP, fixed sparsity.

Decision vector ``z = [x_0 .. x_N, a_0 .. a_{N-1}]`` with ``x_k = [q_k; dq_k]`` and the joint
acceleration ``a_k`` as input, over ``N`` steps of ``dt``::

    min  sum_{k=1..N} |J_k (q_k - q^_k)|^2_Qe + w_q |q_k - q^_k|^2 + w_v |dq_k - dq^_k|^2
       + sum_{k=0..N-1} |M^_k (a_k - a^_k)|^2_Qu + |(a_k - a_{k-1}) / dt|^2_Qj
    s.t. x_0 = x_current                                  (initial-state constraint)
         q_{k+1} = q_k + dt dq_k + dt^2/2 a_k,  dq_{k+1} = dq_k + dt a_k
         q_min <= q_k <= q_max,  |dq_k| <= dq_max   (k >= 1),  |a_k| <= a_max
         tau_min <= M^_k a_k + h^_k <= tau_max                (torque, linearised dynamics)

Everything with a hat is evaluated on the reference (eq. 2.35: the task error linearised with
the Jacobian at the nominal configuration; the torque linearised as ``M(q^) a + h(q^, dq^)``).
The torque term penalises the deviation from the reference torque rather than the torque
itself (eq. 2.34's ``u^T Q_u u`` would pull the arm off the reference to save holding torque).
``a_{-1}`` is the acceleration applied before the solve, so the jerk term spans solves.
Only the numbers change between solves, so OSQP is set up once and warm-started.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

__all__ = ["MPCBounds", "MPCWeights", "QPLayout", "build_pattern"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MPCWeights:
    """Cost weights (scalars, applied per coordinate)."""

    task: float = 1e4
    """Qe on the tool-point position error of each arm, 1/m^2."""
    joint: float = 1e2
    """w_q: joint-space regulariser of the position error, 1/rad^2."""
    velocity: float = 1.0
    """w_v on the velocity error, s^2/rad^2."""
    torque: float = 1e-3
    """Qu on the torque deviation from the reference torque, 1/(N m)^2."""
    jerk: float = 1e-5
    """Qj on the joint jerk, s^6/rad^2."""
    terminal: float = 10.0
    """Multiplier of the state terms at the last step."""


@dataclass(frozen=True)
class MPCBounds:
    """Bounds per joint (description order)."""

    q_min: FloatArray
    q_max: FloatArray
    dq_max: FloatArray
    ddq_max: FloatArray
    tau_max: FloatArray


class QPLayout:
    """Index bookkeeping and the fixed sparsity pattern of one horizon."""

    def __init__(self, n: int, horizon: int, dt: float) -> None:
        self.n, self.N, self.dt = n, horizon, dt
        self.nx = 2 * n
        self.n_state = (horizon + 1) * self.nx
        self.nz = self.n_state + horizon * n

    def q(self, k: int) -> slice:
        return slice(k * self.nx, k * self.nx + self.n)

    def v(self, k: int) -> slice:
        return slice(k * self.nx + self.n, (k + 1) * self.nx)

    def a(self, k: int) -> slice:
        start = self.n_state + k * self.n
        return slice(start, start + self.n)


def _dense(rows: slice, cols: slice, upper: bool) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    r, c = np.meshgrid(
        np.arange(rows.start, rows.stop), np.arange(cols.start, cols.stop), indexing="ij"
    )
    if upper:
        keep = r <= c
        return r[keep], c[keep]
    return r.ravel(), c.ravel()


def _diag(rows: slice, cols: slice) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    return np.arange(rows.start, rows.stop), np.arange(cols.start, cols.stop)


@dataclass
class _Pattern:
    rows: NDArray[np.int64]
    cols: NDArray[np.int64]
    shape: tuple[int, int]
    perm: NDArray[np.int64]

    def matrix(self, values: FloatArray) -> Any:
        m = sparse.csc_matrix(
            (np.arange(1, self.rows.size + 1, dtype=float), (self.rows, self.cols)),
            shape=self.shape,
        )
        m.data = values[self.perm]
        return m


def _pattern(
    parts: list[tuple[NDArray[np.int64], NDArray[np.int64]]], shape: tuple[int, int]
) -> _Pattern:
    rows = np.concatenate([p[0] for p in parts])
    cols = np.concatenate([p[1] for p in parts])
    order = sparse.csc_matrix((np.arange(1, rows.size + 1, dtype=float), (rows, cols)), shape=shape)
    if order.nnz != rows.size:  # pragma: no cover - construction guarantees no duplicates
        raise RuntimeError("MPC QP pattern has duplicate entries")
    return _Pattern(rows, cols, shape, order.data.astype(np.int64) - 1)


def build_pattern(layout: QPLayout) -> tuple[_Pattern, _Pattern, int]:
    """Sparsity of P (upper triangle) and A, in the order :func:`values` fills them."""
    L, n, N = layout, layout.n, layout.N
    p_parts = []
    for k in range(1, N + 1):
        p_parts.append(_dense(L.q(k), L.q(k), upper=True))
        p_parts.append(_diag(L.v(k), L.v(k)))
    for k in range(N):
        p_parts.append(_dense(L.a(k), L.a(k), upper=True))
        if k > 0:
            p_parts.append(_diag(L.a(k - 1), L.a(k)))
    a_parts = []
    row = 0
    rows_x0 = slice(0, L.nx)
    a_parts.append(_diag(rows_x0, slice(0, L.nx)))  # x_0 = x_current
    row = L.nx
    for k in range(N):  # dynamics, 2n rows per step
        rq, rv = slice(row, row + n), slice(row + n, row + 2 * n)
        a_parts += [_diag(rq, L.q(k + 1)), _diag(rq, L.q(k)), _diag(rq, L.v(k)), _diag(rq, L.a(k))]
        a_parts += [_diag(rv, L.v(k + 1)), _diag(rv, L.v(k)), _diag(rv, L.a(k))]
        row += 2 * n
    a_parts.append(_diag(slice(row, row + L.nz - L.nx), slice(L.nx, L.nz)))  # box bounds
    row += L.nz - L.nx
    for k in range(N):  # torque rows
        a_parts.append(_dense(slice(row, row + n), L.a(k), upper=False))
        row += n
    return _pattern(p_parts, (L.nz, L.nz)), _pattern(a_parts, (row, L.nz)), row


def values(
    layout: QPLayout,
    weights: MPCWeights,
    jac: FloatArray,
    mass: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """P and A values in pattern order. ``jac`` (N, m, n) task Jacobians at k = 1..N,
    ``mass`` (N, n, n) mass matrices at k = 0..N-1."""
    L, n, N, dt = layout, layout.n, layout.N, layout.dt
    iu = np.triu_indices(n)
    eye = np.eye(n)
    wj = weights.jerk / dt**2
    p_vals = []
    for k in range(1, N + 1):
        scale = weights.terminal if k == N else 1.0
        h = 2.0 * scale * (weights.task * jac[k - 1].T @ jac[k - 1] + weights.joint * eye)
        p_vals.append(h[iu])
        p_vals.append(np.full(n, 2.0 * scale * weights.velocity))
    for k in range(N):
        terms = 2.0 if k < N - 1 else 1.0
        h = 2.0 * weights.torque * mass[k].T @ mass[k] + 2.0 * wj * terms * eye
        p_vals.append(h[iu])
        if k > 0:
            p_vals.append(np.full(n, -2.0 * wj))
    a_vals = [np.ones(L.nx)]
    one = np.ones(n)
    for _ in range(N):
        a_vals += [one, -one, -dt * one, -0.5 * dt * dt * one, one, -one, -dt * one]
    a_vals.append(np.ones(L.nz - L.nx))
    for k in range(N):
        a_vals.append(mass[k].ravel())
    return np.concatenate(p_vals), np.concatenate(a_vals)
