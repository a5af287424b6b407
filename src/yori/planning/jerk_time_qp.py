"""The fixed-T convex subproblem of the jerk/time NLP (:mod:`yori.planning.jerk_time_nlp`).

For a fixed duration T the cost (squared jerk, optional reference tracking) is quadratic in the
samples q and every constraint but the torque is linear; the RNEA torques are linearised around
the current iterate with pinocchio's analytic derivatives (``computeRNEADerivatives``), inside a
trust region. The QP is solved by DAQP (dense active set, with the fixed end/via samples
eliminated; default) or OSQP. :meth:`JerkTimeQP.solve_at` iterates this (sequential convex
programming) until the step is small and the exact torques fit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import scipy.sparse as sp
from numpy.typing import NDArray

from yori._optional import require
from yori.planning.limits import JointLimits, LimitKind
from yori.robot.model import RobotModel

__all__ = ["JerkTimeQP", "JerkTimeSettings", "stencils"]

FloatArray = NDArray[np.float64]
EPS = 1e-5
SCALING = 10


@dataclass(frozen=True)
class JerkTimeSettings:
    """Weights and solver settings. ``lambda_time=None``: ``time_weight * 6 J0 / T0`` (with
    ``J0`` the warm start's jerk cost at its duration ``T0``), which puts the unconstrained
    optimum at ``T0`` when ``time_weight = 1`` (``J ~ T^-6`` for a fixed shape)."""

    n_samples: int = 50
    lambda_jerk: float = 1.0
    lambda_time: float | None = None
    time_weight: float = 0.25
    lambda_ref: float = 0.0
    constrain: tuple[LimitKind, ...] = (
        LimitKind.VELOCITY,
        LimitKind.ACCELERATION,
        LimitKind.TORQUE,
    )
    trust_region: float = 0.2
    max_sqp: int = 8
    step_tol: float = 1e-4
    torque_tol: float = 1e-4
    t_range: tuple[float, float] = (0.7, 1.5)
    t_xatol: float = 0.01
    qp_solver: str = "daqp"  # or "osqp"


def stencils(N: int) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
    """D1 (N,N), D2 (N,N) (times dt, dt^2) and D3 (N-1,N) (times dt^3) of eq. 2.39-2.40."""
    D1 = sp.lil_matrix((N, N))
    D2 = sp.lil_matrix((N, N))
    for i in range(1, N - 1):
        D1[i, i - 1], D1[i, i + 1] = -0.5, 0.5
        D2[i, i - 1], D2[i, i], D2[i, i + 1] = 1.0, -2.0, 1.0
    D1[0, 0], D1[0, 1] = -1.0, 1.0
    D1[N - 1, N - 2], D1[N - 1, N - 1] = -1.0, 1.0
    D2[0, 0], D2[0, 1], D2[0, 2] = 1.0, -2.0, 1.0
    D2[N - 1, N - 3], D2[N - 1, N - 2], D2[N - 1, N - 1] = 1.0, -2.0, 1.0
    D2c = D2.tocsr()
    D3 = (D2c[1:] - D2c[:-1]).tocsr()
    return D1.tocsr(), D2c, D3


class JerkTimeQP:
    """The fixed-T convex subproblem with a constant sparsity pattern."""

    def __init__(
        self,
        q_start: FloatArray,
        q_end: FloatArray,
        lim: JointLimits,
        model: RobotModel,
        joint_idx: list[int],
        held_q: FloatArray,
        vias: Sequence[tuple[int, FloatArray]],
        q_ref: FloatArray,
        s: JerkTimeSettings,
    ) -> None:
        self.N, self.n = q_ref.shape
        N, n = self.N, self.n
        self.lim, self.model, self.idx, self.held, self.s = lim, model, joint_idx, held_q, s
        self.pdata = model.model.createData()
        D1, D2, D3 = stencils(N)
        In = sp.identity(n, format="csr")
        self.K1, self.K2, self.K3 = (sp.kron(D, In, format="csr") for D in (D1, D2, D3))
        self.q_ref = q_ref.reshape(-1)
        # variable bounds: limits, fixed end samples, vias
        lo = np.tile(lim.lower, N)
        hi = np.tile(lim.upper, N)
        fixed = {0: q_start, 1: q_start, 2: q_start, N - 3: q_end, N - 2: q_end, N - 1: q_end}
        for k, qv in vias:
            fixed[k] = qv
        for k, qv in fixed.items():
            lo[k * n : (k + 1) * n] = qv
            hi[k * n : (k + 1) * n] = qv
        self.lo, self.hi = lo, hi
        self.use_tau = LimitKind.TORQUE in s.constrain
        # torque Jacobian pattern: block (i, c) for c in the stencil columns of row i
        self.cols = [sorted({c for c in (i - 1, i, i + 1) if 0 <= c < N}) for i in range(N)]
        self.cols[0], self.cols[N - 1] = [0, 1, 2], [N - 3, N - 2, N - 1]
        rows, cidx = [], []
        for i in range(N):
            for c in self.cols[i]:
                r, cc = np.meshgrid(np.arange(n) + i * n, np.arange(n) + c * n, indexing="ij")
                rows.append(r.ravel())
                cidx.append(cc.ravel())
        self.tau_rows, self.tau_cols = np.concatenate(rows), np.concatenate(cidx)
        self.D1d, self.D2d = D1.toarray(), D2.toarray()
        self.solver = None
        self.qp_solves = 0

    def jerk_cost(self, x: FloatArray, T: float) -> float:
        dt = T / (self.N - 1)
        return float(np.sum((self.K3 @ x) ** 2) / dt**6)

    def torques(self, x: FloatArray, T: float) -> FloatArray:
        dt = T / (self.N - 1)
        q = x.reshape(self.N, self.n)
        v = (self.K1 @ x).reshape(self.N, self.n) / dt
        a = (self.K2 @ x).reshape(self.N, self.n) / dt**2
        out = np.empty_like(q)
        qf, vf, af = self.held.copy(), np.zeros_like(self.held), np.zeros_like(self.held)
        for i in range(self.N):
            qf[self.idx], vf[self.idx], af[self.idx] = q[i], v[i], a[i]
            out[i] = self.model.rnea(qf, vf, af)[self.idx]
        return out

    def _tau_linearisation(self, x: FloatArray, T: float) -> tuple[FloatArray, FloatArray]:
        """Torques at x and the values of dtau/dx in the fixed pattern order."""
        dt = T / (self.N - 1)
        N, n, idx = self.N, self.n, self.idx
        q = x.reshape(N, n)
        v = (self.K1 @ x).reshape(N, n) / dt
        a = (self.K2 @ x).reshape(N, n) / dt**2
        arm = np.asarray(self.model.model.armature)[idx]
        tau = np.empty((N, n))
        vals = []
        qf, vf, af = self.held.copy(), np.zeros_like(self.held), np.zeros_like(self.held)
        for i in range(N):
            qf[idx], vf[idx], af[idx] = q[i], v[i], a[i]
            dq_, dv_, da_ = pin.computeRNEADerivatives(self.model.model, self.pdata, qf, vf, af)
            tau[i] = np.asarray(self.pdata.tau)[idx] + arm * a[i]
            Jq = np.asarray(dq_)[np.ix_(idx, idx)]
            Jv = np.asarray(dv_)[np.ix_(idx, idx)]
            Ja = np.asarray(da_)[np.ix_(idx, idx)]
            Ja = np.triu(Ja) + np.triu(Ja, 1).T + np.diag(arm)
            for c in self.cols[i]:
                blk = Jv * (self.D1d[i, c] / dt) + Ja * (self.D2d[i, c] / dt**2)
                if c == i:
                    blk = blk + Jq
                vals.append(blk.ravel())
        return tau, np.concatenate(vals)

    def _assemble(self, tau_vals: FloatArray | None) -> sp.csc_matrix:
        NN = self.N * self.n
        blocks = [sp.identity(NN, format="csr"), self.K1, self.K2]
        if self.use_tau:
            data = np.ones(self.tau_rows.size) if tau_vals is None else tau_vals
            # unique markers keep the pattern even where a value is zero
            blocks.append(sp.csr_matrix((data, (self.tau_rows, self.tau_cols)), shape=(NN, NN)))
        return sp.vstack(blocks, format="csc")

    def solve_qp(self, x_bar: FloatArray, T: float, radius: float) -> tuple[FloatArray | None, str]:
        osqp = require("osqp")
        s, N, n = self.s, self.N, self.n
        dt = T / (N - 1)
        scale = 1.0 / max(self.jerk_cost(x_bar, T), 1e-9)  # conditioning: cost ~ 1 at x_bar
        P = (2 * s.lambda_jerk * scale / dt**6) * (self.K3.T @ self.K3)
        P = P + sp.identity(N * n) * (2 * s.lambda_ref * scale + 1e-9)
        qv = -2 * s.lambda_ref * scale * self.q_ref
        lo = np.maximum(self.lo, x_bar - radius)
        hi = np.minimum(self.hi, x_bar + radius)
        fixed = self.lo == self.hi
        lo[fixed], hi[fixed] = self.lo[fixed], self.hi[fixed]
        vmax = np.tile(self.lim.velocity, N) * dt
        amax = np.tile(self.lim.acceleration, N) * dt**2
        big = 1e9
        if LimitKind.VELOCITY not in s.constrain:
            vmax = vmax * 0 + big
        if LimitKind.ACCELERATION not in s.constrain:
            amax = amax * 0 + big
        low, up = [lo, -vmax, -amax], [hi, vmax, amax]
        tau_vals = None
        if self.use_tau:
            tau, tau_vals = self._tau_linearisation(x_bar, T)
            Jt = sp.csr_matrix((tau_vals, (self.tau_rows, self.tau_cols)), shape=(N * n, N * n))
            off = Jt @ x_bar - tau.reshape(-1)
            tmax = np.tile(self.lim.torque, N)
            low.append(-tmax + off)
            up.append(tmax + off)
        A = self._assemble(tau_vals)
        lvec, uvec = np.concatenate(low), np.concatenate(up)
        self.qp_solves += 1
        if s.qp_solver == "daqp":
            return self._solve_daqp(P, qv, A, lvec, uvec, x_bar, fixed)
        Pu = sp.triu(P, format="csc")
        solver = osqp.OSQP()
        solver.setup(
            Pu,
            qv,
            A,
            lvec,
            uvec,
            verbose=False,
            eps_abs=EPS,
            eps_rel=EPS,
            polish=True,
            scaling=SCALING,
            max_iter=20000,
        )
        solver.warm_start(x=x_bar)
        res = solver.solve()
        status = str(res.info.status)
        if res.x is None or "solved" not in status or ("inaccurate" in status and res.x is None):
            return None, status
        if "infeasible" in status:
            return None, status
        return np.asarray(res.x, dtype=float), status

    def _solve_daqp(
        self,
        P: sp.spmatrix,
        qv: FloatArray,
        A: sp.spmatrix,
        lvec: FloatArray,
        uvec: FloatArray,
        x_bar: FloatArray,
        fixed: NDArray[np.bool_],
    ) -> tuple[FloatArray | None, str]:
        """Dense active-set solve with the fixed samples eliminated (well conditioned, fast)."""
        daqp = require("daqp")
        NN = self.N * self.n
        free = ~fixed
        xf = np.where(fixed, self.lo, 0.0)
        Pd = P.toarray()
        H = Pd[np.ix_(free, free)]
        f = qv[free] + Pd[np.ix_(free, fixed)] @ xf[fixed]
        G = A[NN:].toarray()  # general rows (the first NN rows are the variable bounds)
        off = G[:, fixed] @ xf[fixed]
        Gz = np.ascontiguousarray(G[:, free])
        keep = (uvec[NN:] - lvec[NN:]) < 1e8  # drop rows that were left unconstrained
        bu = np.concatenate([uvec[:NN][free], (uvec[NN:] - off)[keep]])
        bl = np.concatenate([lvec[:NN][free], (lvec[NN:] - off)[keep]])
        z, _, flag, _ = daqp.solve(
            np.ascontiguousarray(H),
            np.ascontiguousarray(f),
            np.ascontiguousarray(Gz[keep]),
            np.ascontiguousarray(bu),
            np.ascontiguousarray(bl),
            np.zeros(bu.size, dtype=np.int32),
            primal_start=np.ascontiguousarray(x_bar[free]),
        )
        if flag != 1 or z is None:
            return None, f"daqp exit {flag}"
        x = xf.copy()
        x[free] = z
        return x, "solved"

    def solve_at(self, T: float, x0: FloatArray) -> tuple[FloatArray, float, str]:
        """SCP at fixed T: (x, worst torque ratio, status)."""
        x = x0.copy()
        r = self.s.trust_region
        tmax = np.tile(self.lim.torque, self.N)
        ratio = float("inf")
        status = "not run"
        for _ in range(self.s.max_sqp):
            xn, status = self.solve_qp(x, T, r)
            if xn is None:
                return x, float("inf"), status
            step = float(np.max(np.abs(xn - x)))
            ratio = (
                float(np.max(np.abs(self.torques(xn, T).reshape(-1)) / tmax))
                if self.use_tau
                else 0.0
            )
            x = xn
            if step < self.s.step_tol and ratio <= 1 + self.s.torque_tol:
                break
            if ratio > 1 + self.s.torque_tol:
                r = max(0.5 * r, 0.01)  # linearisation poor: smaller steps
        return x, ratio, status
