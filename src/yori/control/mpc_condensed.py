"""The MPC's QP condensed onto the accelerations, with the inertia frozen over the horizon.

The states of :mod:`yori.control.mpc_qp`'s QP are a linear function of the initial state and
the accelerations (a double integrator per joint)::

    q_k = q_0 + k dt dq_0 + sum_{j<k} dt^2 (k - j - 1/2) a_j,   dq_k = dq_0 + dt sum_{j<k} a_j

so the cost is a quadratic ``a^T H a + 2 g^T a`` in the ``N n`` accelerations alone. With the
task Jacobian ``J`` and the mass matrix ``M`` taken at the horizon's first reference knot and
held over the horizon (the *frozen-inertia approximation*: over 0.2 s of a cooking motion the
configuration moves by a few hundredths of a radian, and the next solve re-linearises), the
Hessian is a sum of Kronecker products of small fixed time matrices and per-solve ``n x n``
blocks::

    H = (Cq^T S Cq) (x) (w_e J^T J + w_q I) + (w_v Cv^T S Cv + w_j D^T D) (x) I + I (x) w_u M^T M

(``S`` the terminal weighting, ``D`` the first difference). Its minimiser comes from
preconditioned conjugate gradients on the ``N x n`` matrix form (``H vec X = vec(A1 X B1 +
A2 X + X B3)``, no 220 x 220 matrix is formed): the preconditioner is ``H`` without the small
torque term, ``A1 (x) B1 + A2 (x) I``, inverted exactly through the generalised eigenvectors of
the fixed ``(A1, A2)`` (computed once) and the eigenvectors of ``B1`` (11 x 11, per solve); the
torque term is a fraction of ``A2``'s jerk and velocity terms, so a handful of iterations
reach ``tol``. Only small matrix products run per solve, which keeps it fast where a dense
factorisation would be at the mercy of a busy machine's BLAS threads. When no bound of the QP is active at that minimiser
it *is* the QP's optimum (a convex QP whose unconstrained minimiser is feasible); otherwise
the controller solves the bounded QP (:mod:`yori.control.mpc_qp`) on OSQP with the same
linearisation, warm-started from this minimiser.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import eigh

from yori.control.mpc_qp import MPCBounds, MPCWeights, QPLayout

__all__ = ["CondensedMPC", "HorizonPlan"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class HorizonPlan:
    """States ``q``, ``dq`` (N+1, n) from the initial state and accelerations ``a`` (N, n)."""

    q: FloatArray
    dq: FloatArray
    a: FloatArray

    def stacked(self) -> FloatArray:
        """The sparse QP's decision vector ``[x_0 .. x_N, a_0 .. a_{N-1}]``."""
        return np.concatenate([np.hstack([self.q, self.dq]).ravel(), self.a.ravel()])

    def within(self, bounds: MPCBounds, tau: FloatArray) -> bool:
        """Whether every bound of the QP holds (states from step 1 on, as in the QP)."""
        q, dq = self.q[1:], self.dq[1:]
        return bool(
            np.all(q >= bounds.q_min)
            and np.all(q <= bounds.q_max)
            and np.all(np.abs(dq) <= bounds.dq_max)
            and np.all(np.abs(self.a) <= bounds.ddq_max)
            and np.all(np.abs(tau) <= bounds.tau_max)
        )


class CondensedMPC:
    """The fixed time structure of one horizon; :meth:`minimise` per solve."""

    def __init__(
        self, layout: QPLayout, weights: MPCWeights, tol: float = 1e-9, max_iter: int = 60
    ) -> None:
        n, N, dt = layout.n, layout.N, layout.dt
        self.tol, self.max_iter = tol, max_iter
        k = np.arange(1, N + 1, dtype=float)[:, None]
        j = np.arange(N, dtype=float)[None, :]
        self.n, self.N, self.weights = n, N, weights
        self.cq = np.where(j < k, dt * dt * (k - j - 0.5), 0.0)  # (N, N): q_k from a_j
        self.cv = np.where(j < k, dt, 0.0)  # dq_k from a_j
        self.steps = k * dt  # (N, 1): q_k from dq_0
        s = np.ones(N)
        s[-1] = weights.terminal
        self.s = s[:, None]
        diff = np.eye(N) - np.eye(N, k=-1)
        self.wj = weights.jerk / dt**2
        self.h_task = self.cq.T @ (self.s * self.cq)
        self.h_diag = weights.velocity * self.cv.T @ (self.s * self.cv) + self.wj * diff.T @ diff
        self.eye_n = np.eye(n)
        self.mu, self.t = eigh(self.h_task, self.h_diag)  # t^T A1 t = diag(mu), t^T A2 t = I
        self.gram = self.t.T @ self.t
        self.iterations = 0

    def minimise(
        self,
        jac: FloatArray,
        mass: FloatArray,
        x0: tuple[FloatArray, FloatArray],
        a_prev: FloatArray,
        ref: tuple[FloatArray, FloatArray, FloatArray],
    ) -> HorizonPlan:
        """The unconstrained minimiser from ``x0 = (q_0, dq_0)``.

        ``jac`` (m, n) task Jacobian and ``mass`` (n, n) at the first knot; ``ref`` the
        reference ``(q^_1..N, dq^_1..N, a^_0..N-1)``, each (N, n); ``a_prev`` the
        acceleration applied before the solve (the jerk term's ``a_{-1}``).
        """
        w = self.weights
        q0, v0 = x0
        q_ref, v_ref, a_ref = ref
        wq = w.task * jac.T @ jac + w.joint * self.eye_n
        mtm = w.torque * mass.T @ mass
        e_q = q0 + self.steps * v0 - q_ref
        e_v = v0 - v_ref
        grad = self.cq.T @ (self.s * e_q) @ wq + w.velocity * self.cv.T @ (self.s * e_v)
        grad -= a_ref @ mtm
        grad[0] -= self.wj * a_prev
        a = self._solve(wq, mtm, -grad)
        q = np.vstack([q0, q0 + self.steps * v0 + self.cq @ a])
        dq = np.vstack([v0, v0 + self.cv @ a])
        return HorizonPlan(q, dq, a)

    def _solve(self, wq: FloatArray, mtm: FloatArray, rhs: FloatArray) -> FloatArray:
        """``X`` with ``A1 X wq + A2 X + X mtm = rhs`` by preconditioned conjugate gradients.

        In the basis ``X = t Z v^T`` (``v`` the eigenvectors of ``wq``) the operator is
        ``Z -> d * Z + G Z C`` with ``d = mu lam^T + 1``, ``G = t^T t``, ``C = v^T mtm v``;
        CG runs there with ``d`` as its (diagonal) preconditioner: two small products a step.
        """
        lam, v = np.linalg.eigh(wq)
        d = np.outer(self.mu, lam) + 1.0
        c = v.T @ mtm @ v
        g = self.gram
        b = self.t.T @ rhs @ v
        z = b / d
        r = b - (d * z + g @ z @ c)
        y = r / d
        p, ry = y, float(np.vdot(r, y))
        stop = (self.tol * float(np.linalg.norm(b))) ** 2
        it = 0
        while it < self.max_iter and float(np.vdot(r, r)) > stop:
            it += 1
            hp = d * p + g @ p @ c
            alpha = ry / float(np.vdot(p, hp))
            z = z + alpha * p
            r = r - alpha * hp
            y = r / d
            ry, ry_old = float(np.vdot(r, y)), ry
            p = y + (ry / ry_old) * p
        self.iterations = it
        return self.t @ z @ v.T
