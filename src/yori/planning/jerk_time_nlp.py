"""The time-optimal, jerk-minimised trajectory optimisation of seed eq. 2.38-2.52.

Decision vector ``x = [T, q[0], ..., q[N-1]]``; ``dt = T / (N - 1)``; velocities and
accelerations by central differences (one-sided at the ends, eq. 2.39), jerk by forward
differences of the accelerations (eq. 2.40). Cost ``lambda_jerk * J_jerk + lambda_time * T`` with
``J_jerk = sum_i sum_j jerk[i, j]^2`` (eq. 2.41; we sum all N-1 differences, the seed stops one
short). Constraints: ``q[0] = q_start``, ``q[N-1] = q_end``, zero velocity and acceleration at
both ends (with the one-sided stencils: the first and last three samples equal the end points),
joint limits (2.45) and RNEA torque limits (2.46-2.47) with the model's payload; optionally
also the velocity/acceleration limits and via-point equalities (``q[k] = q_via``), and a term
``lambda_ref * sum |q[i] - q_ref[i]|^2`` tracking the warm start's path.

Solver (the issue's suggestion; SLSQP took over a minute at N=50 x 5): **sequential convex
programming on OSQP** for a fixed T -- the jerk cost and every constraint but the torque are
linear/quadratic in q for fixed T; the torques are linearised around the current iterate with
pinocchio's analytic RNEA derivatives (``computeRNEADerivatives``) inside a trust region, and
OSQP is warm-started with a fixed sparsity pattern (only the values change) -- and an **outer
1-D search on T** (bounded Brent on ``lambda_jerk J*(T) + lambda_time T``, infeasible T
penalised). The final T is raised, if needed, to the smallest value at which the final shape's
exact RNEA torques fit (feasibility is monotone in T for a fixed shape: ``tau = g + b / T^2``
is convex in ``1 / T^2``).

Warm start: any :class:`~yori.planning.trajectory.Trajectory` (TOPP-RA or minimum jerk),
resampled at N uniform times; its duration seeds T.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar

from yori.exceptions import InvalidInputError, NoSolutionFound
from yori.planning.jerk_time_qp import JerkTimeQP, JerkTimeSettings
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["JerkTimeResult", "JerkTimeSettings", "NLPInfeasibleError", "optimize_jerk_time"]

FloatArray = NDArray[np.float64]
EPS = 1e-5
SCALING = 10


class NLPInfeasibleError(NoSolutionFound):
    """No feasible trajectory was found; ``constraint`` names the binding one."""

    def __init__(self, message: str, constraint: str) -> None:
        super().__init__(message)
        self.constraint = constraint


@dataclass(frozen=True)
class JerkTimeResult:
    trajectory: Trajectory
    duration: float
    jerk_cost: float
    cost: float
    lambda_time: float
    solve_time: float
    qp_solves: int


def _feasible_scaling(prob: JerkTimeQP, x: FloatArray, T: float) -> float:
    """Smallest T' >= T at which the fixed shape x meets every constrained limit (bisection)."""

    def ok(t: float) -> bool:
        dt = t / (prob.N - 1)
        s, lim = prob.s, prob.lim
        if LimitKind.VELOCITY in s.constrain:
            v = np.abs(prob.K1 @ x) / dt
            if np.any(v > np.tile(lim.velocity, prob.N) * (1 + 1e-9)):
                return False
        if LimitKind.ACCELERATION in s.constrain:
            a = np.abs(prob.K2 @ x) / dt**2
            if np.any(a > np.tile(lim.acceleration, prob.N) * (1 + 1e-9)):
                return False
        if prob.use_tau:
            tau = np.abs(prob.torques(x, t))
            if np.any(tau > lim.torque * (1 + 1e-9)):
                return False
        return True

    if ok(T):
        return T
    hi = T
    for _ in range(30):
        hi *= 1.05
        if ok(hi):
            break
    else:
        raise NLPInfeasibleError("the optimised shape does not fit the torque limits", "torque")
    lo = hi / 1.05
    while hi - lo > 1e-5 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


def optimize_jerk_time(
    warm_start: Trajectory,
    limits: JointLimits,
    model: RobotModel,
    *,
    vias: Sequence[tuple[float, ArrayLike]] = (),
    settings: JerkTimeSettings | None = None,
    label: str = "jerk/time NLP",
) -> JerkTimeResult:
    """Solve eq. 2.48-2.52 from ``warm_start`` (its end points are the boundary conditions).

    ``vias``: (time fraction in [0, 1], configuration) pairs held as equalities at the nearest
    sample. Raises :class:`NLPInfeasibleError` when no T in the search range is feasible.

    Long because the outer search on T and the inner SQP share the warm start and the
    best-so-far bookkeeping.
    """
    t0 = time.perf_counter()
    s = settings or JerkTimeSettings()
    N = s.n_samples
    if N < 8:
        raise InvalidInputError(f"the NLP needs at least 8 samples, got {N}")
    names = warm_start.joint_names
    lim = limits.subset(names)
    idx = [model.joint_names.index(j) for j in names]
    held = np.zeros(model.nq) if warm_start.held_q is None else np.asarray(warm_start.held_q)
    T0 = warm_start.duration
    tt = warm_start.times[0] + np.linspace(0.0, T0, N)
    q_ref = warm_start.sample(tt)[0]
    via_idx = []
    for frac, qv in vias:
        k = round(float(frac) * (N - 1))
        if not 3 <= k <= N - 4:
            raise InvalidInputError(f"via point at fraction {frac} is too close to an end")
        via_idx.append((k, np.asarray(qv, dtype=float)))
        q_ref[k] = np.asarray(qv, dtype=float)
    q_ref[:3], q_ref[-3:] = q_ref[0], q_ref[-1]  # the end conditions
    prob = JerkTimeQP(q_ref[0], q_ref[-1], lim, model, idx, held, via_idx, q_ref, s)
    x0 = np.clip(q_ref.reshape(-1), prob.lo, prob.hi)
    cache: dict[float, tuple[FloatArray, float]] = {}
    x_t0, ratio_t0, _ = prob.solve_at(T0, x0)  # the smoothed warm start at its own duration
    cache[T0] = (x_t0, ratio_t0)
    best_x = [x_t0 if ratio_t0 <= 1 + s.torque_tol else x0]
    lam_t = s.lambda_time
    if lam_t is None:
        lam_t = s.time_weight * 6.0 * s.lambda_jerk * prob.jerk_cost(x_t0, T0) / T0

    def f(T: float) -> float:
        x, ratio, _ = prob.solve_at(T, best_x[0])
        J = prob.jerk_cost(x, T)
        cache[T] = (x, ratio)
        penalty = 0.0 if ratio <= 1 + s.torque_tol else 1e3 * (1.0 + ratio)
        if penalty == 0.0:
            best_x[0] = x
        return (s.lambda_jerk * J + lam_t * T) / (lam_t * T0) + penalty

    lo, hi = s.t_range[0] * T0, s.t_range[1] * T0
    res = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": s.t_xatol * T0})
    feas = [(T, v) for T, v in cache.items() if v[1] <= 1 + s.torque_tol]
    if not feas:
        raise NLPInfeasibleError(
            f"no feasible duration in [{lo:.3f}, {hi:.3f}] s (torque limits)", "torque"
        )
    T_best = min(
        feas, key=lambda kv: s.lambda_jerk * prob.jerk_cost(kv[1][0], kv[0]) + lam_t * kv[0]
    )[0]
    del res
    x = cache[T_best][0]
    # project the optimised shape onto the exact limits (linearisation error) by time scaling
    T_final = _feasible_scaling(prob, x, T_best)
    dt = T_final / (N - 1)
    q = x.reshape(N, -1)
    dq = (prob.K1 @ x).reshape(N, -1) / dt
    ddq = (prob.K2 @ x).reshape(N, -1) / dt**2
    jerk = np.vstack([np.diff(ddq, axis=0) / dt, np.zeros((1, len(names)))])
    jerk[-1] = jerk[-2]
    traj = Trajectory(np.linspace(0.0, T_final, N), q, dq, ddq, jerk, names, held, label)
    J = prob.jerk_cost(x, T_final)
    return JerkTimeResult(
        trajectory=traj,
        duration=T_final,
        jerk_cost=J,
        cost=s.lambda_jerk * J + lam_t * T_final,
        lambda_time=lam_t,
        solve_time=time.perf_counter() - t0,
        qp_solves=prob.qp_solves,
    )
