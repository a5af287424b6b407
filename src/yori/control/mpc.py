"""Jerk-optimised dynamic MPC (seed 2.3.3) as a :class:`Controller`.

Every ``solve_every`` ticks the QP of :mod:`yori.control.mpc_qp` is solved from the measured
state (the initial-state constraint that gives the seed's smooth recovery) over ``horizon``
steps of ``step`` seconds, linearised about the reference. Between solves the plan is
followed by computed torque with light PD on the plan (the plan itself is the feedback).
If a solve fails (infeasible initial state, iteration limit) the previous plan is kept, or the
reference itself is followed; :attr:`last_status` says which.

Example::

    mpc = JerkMPCController(model, trajectory, horizon=20, step=0.01)
    loop.run(mpc, trajectory)
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.control.controller import Controller
from yori.control.gains import per_joint
from yori.control.inverse_dynamics import TorsoSplit, rnea_split
from yori.control.mpc_condensed import CondensedMPC
from yori.control.mpc_qp import MPCBounds, MPCWeights, QPLayout, build_pattern, values
from yori.control.reference import Reference, ReferenceSource, full_sampler
from yori.hardware.backend import JointCommand, JointState
from yori.robot.model import RobotModel

__all__ = ["JerkMPCController", "MPCBounds", "MPCPlan", "MPCWeights"]

FloatArray = NDArray[np.float64]


class MPCPlan:
    """A solved horizon: states (N+1, n) and accelerations (N, n) from time ``t0``."""

    def __init__(
        self, t0: float, step: float, q: FloatArray, dq: FloatArray, a: FloatArray, tau: FloatArray
    ) -> None:
        self.t0, self.step, self.q, self.dq, self.a, self.tau = t0, step, q, dq, a, tau

    def at(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(q, dq, ddq) of the plan at time ``t``.

        The acceleration ramps linearly from ``a_k`` to ``a_{k+1}`` within a step (the QP's
        jerk), so the torque has no steps at the knots; q and dq integrate that ramp.
        """
        k = int(np.clip((t - self.t0) // self.step, 0, self.a.shape[0] - 1))
        s = t - (self.t0 + k * self.step)
        a0 = self.a[k]
        j = (self.a[min(k + 1, self.a.shape[0] - 1)] - a0) / self.step
        q = self.q[k] + self.dq[k] * s + a0 * s * s / 2.0 + j * s**3 / 6.0
        return q, self.dq[k] + a0 * s + j * s * s / 2.0, a0 + j * s


class JerkMPCController(Controller):
    """Seed eq. 2.34-2.37 on OSQP; the arms' tool points are the task (``frames``)."""

    name: ClassVar[str] = "mpc"

    def __init__(
        self,
        model: RobotModel,
        reference: ReferenceSource | Callable[[float], Reference],
        *,
        horizon: int = 20,
        step: float = 0.01,
        solve_every: int = 10,
        weights: MPCWeights | None = None,
        bounds: MPCBounds | None = None,
        frames: Sequence[str] = ("left_tcp", "right_tcp"),
        kp: float = 100.0,
        kd: float = 20.0,
        control_dt: float = 0.001,
        eps: float = 1e-4,
        max_iter: int = 5000,
    ) -> None:
        self.model = model
        d = model.description
        self.sample = (
            full_sampler(reference, d.joint_names)  # type: ignore[arg-type]
            if hasattr(reference, "sample")
            else reference
        )
        self.layout = QPLayout(model.nq, horizon, step)
        self.weights = weights or MPCWeights()
        self.bounds = bounds or MPCBounds(
            q_min=d.lower,
            q_max=d.upper,
            dq_max=d.velocity_limit,
            ddq_max=np.full(model.nq, 50.0),
            tau_max=d.effort_limit,
        )
        self.frames = tuple(frames)
        self.solve_every = max(1, int(solve_every))
        self.kp = per_joint(kp, model.nq, "kp")
        self.kd = per_joint(kd, model.nq, "kd")
        self.control_dt = control_dt
        self.split = TorsoSplit(model)
        self.eps, self.max_iter = eps, max_iter
        self._condensed = CondensedMPC(self.layout, self.weights)
        self._solver: Any = None
        self._pattern: Any = None
        self.reset()

    def reset(self) -> None:
        self.plan: MPCPlan | None = None
        self.last_status = "not solved"
        self.last_iterations = 0
        self.solve_times: list[float] = []
        self._tick = 0
        self._a_prev = np.zeros(self.model.nq)
        self._cache: dict[int, tuple[Reference, FloatArray]] = {}

    # the QP ------------------------------------------------------------------------------
    def _knots(self, t0: float) -> tuple[list[Reference], FloatArray]:
        """The reference at the N+1 knots from ``t0`` and the bias ``h`` at the first N.

        Knots are kept by time: a controller that solves once per step (``solve_every`` ticks
        of ``control_dt`` = ``step``) samples and evaluates one new knot per solve.
        """
        L = self.layout
        keys = [round((t0 + k * L.dt) * 1e6) for k in range(L.N + 1)]
        for key in [k for k in self._cache if k < keys[0]]:
            del self._cache[key]
        out = []
        for k, key in enumerate(keys):
            if key not in self._cache:
                r = self.sample(t0 + k * L.dt)
                self._cache[key] = (r, self.model.nonlinear(r.q, r.dq))
            out.append(self._cache[key])
        return [r for r, _ in out], np.array([h for _, h in out[:-1]])

    def solve(
        self, t0: float, q: FloatArray, dq: FloatArray, *, condensed: bool = True
    ) -> MPCPlan | None:
        """Solve the horizon from (q, dq) at time ``t0``; the plan, or None if it failed.

        Linearisation: the task Jacobian and the mass matrix at the first knot, held over the
        horizon (:mod:`yori.control.mpc_condensed`); the bias at every knot. The condensed
        minimiser is the answer when it keeps every bound; otherwise OSQP solves the bounded
        QP, warm-started from it, within ``max_iter`` iterations at ``eps`` (abs and rel).
        ``condensed=False`` always solves the bounded QP (the same optimum when no bound is
        active: tests and benchmarks compare the two).
        """
        start = time.perf_counter()
        refs, bias = self._knots(t0)
        m = self.model
        jac = np.vstack([m.jacobian(refs[0].q, f)[:3] for f in self.frames])
        mass = m.mass_matrix(refs[0].q)
        ref = (
            np.array([r.q for r in refs[1:]]),
            np.array([r.dq for r in refs[1:]]),
            np.array([r.ddq for r in refs[:-1]]),
        )
        free = self._condensed.minimise(jac, mass, (q, dq), self._a_prev, ref)
        tau = free.a @ mass.T + bias
        if condensed and free.within(self.bounds, tau):
            self.solve_times.append(time.perf_counter() - start)
            self.last_status = "solved (no bound active)"
            self.last_iterations = self._condensed.iterations
            return MPCPlan(t0, self.layout.dt, free.q, free.dq, free.a, tau)
        plan = self._solve_bounded(t0, refs, jac, mass, bias, free.stacked(), (q, dq))
        self.solve_times.append(time.perf_counter() - start)
        return plan

    def _solve_bounded(
        self,
        t0: float,
        refs: list[Reference],
        jac: FloatArray,
        mass: FloatArray,
        bias: FloatArray,
        guess: FloatArray,
        x0: tuple[FloatArray, FloatArray],
    ) -> MPCPlan | None:
        """The bounded QP on OSQP (one sparsity pattern: set up once, then values only)."""
        osqp = require("osqp")
        L, w, n, N = self.layout, self.weights, self.layout.n, self.layout.N
        jacs = np.broadcast_to(jac, (N, *jac.shape))
        masses = np.broadcast_to(mass, (N, n, n))
        p_vals, a_vals = values(L, w, jacs, masses)
        c = np.zeros(L.nz)
        hq = w.task * jac.T @ jac + w.joint * np.eye(n)
        for k in range(1, N + 1):
            s = 2.0 * (w.terminal if k == N else 1.0)
            c[L.q(k)] = -s * hq @ refs[k].q
            c[L.v(k)] = -s * w.velocity * refs[k].dq
        ha = 2.0 * w.torque * mass.T @ mass
        for k in range(N):
            c[L.a(k)] = -ha @ refs[k].ddq
        c[L.a(0)] += -2.0 * (w.jerk / L.dt**2) * self._a_prev
        lo, hi = self._bounds(*x0, bias)
        if self._solver is None:
            p_pat, a_pat, _ = build_pattern(L)
            self._pattern = (p_pat, a_pat)
            self._solver = osqp.OSQP()
            self._solver.setup(
                p_pat.matrix(p_vals),
                c,
                a_pat.matrix(a_vals),
                lo,
                hi,
                warm_starting=True,
                verbose=False,
                eps_abs=self.eps,
                eps_rel=self.eps,
                max_iter=self.max_iter,
                polishing=True,
            )
        else:
            p_pat, a_pat = self._pattern
            self._solver.update(q=c, l=lo, u=hi, Px=p_vals[p_pat.perm], Ax=a_vals[a_pat.perm])
        self._solver.warm_start(x=guess)
        res = self._solver.solve(raise_error=False)
        self.last_status = str(res.info.status)
        self.last_iterations = int(res.info.iter)
        if res.x is None or not self.last_status.startswith("solved"):
            return None
        z = np.asarray(res.x, dtype=float)
        xs = z[: L.n_state].reshape(N + 1, 2 * n)
        acc = z[L.n_state :].reshape(N, n)
        return MPCPlan(t0, L.dt, xs[:, :n], xs[:, n:], acc, acc @ mass.T + bias)

    def _bounds(
        self, q: FloatArray, dq: FloatArray, bias: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        L, b, N = self.layout, self.bounds, self.layout.N
        x0 = np.concatenate([q, dq])
        dyn = np.zeros(2 * L.n * N)
        box_lo = np.concatenate(
            [np.tile(np.concatenate([b.q_min, -b.dq_max]), N), np.tile(-b.ddq_max, N)]
        )
        box_hi = np.concatenate(
            [np.tile(np.concatenate([b.q_max, b.dq_max]), N), np.tile(b.ddq_max, N)]
        )
        tau_lo = (-b.tau_max[None, :] - bias).ravel()
        tau_hi = (b.tau_max[None, :] - bias).ravel()
        lo = np.concatenate([x0, dyn, box_lo, tau_lo])
        hi = np.concatenate([x0, dyn, box_hi, tau_hi])
        return lo, hi

    # the controller ----------------------------------------------------------------------
    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        t = reference.t
        if self._tick % self.solve_every == 0:
            plan = self.solve(t, state.q, state.dq)
            if plan is not None:
                self.plan = plan
        self._tick += 1
        if self.plan is not None and t < self.plan.t0 + self.layout.N * self.layout.dt:
            q_p, dq_p, a_p = self.plan.at(t)
        else:
            q_p, dq_p, a_p = reference.q, reference.dq, reference.ddq
        self._a_prev = a_p
        ddq = a_p + self.kp * (q_p - state.q) + self.kd * (dq_p - state.dq)
        tau, _ = rnea_split(self.model, self.split, state.q, state.dq, ddq)
        return JointCommand.torque(tau)
