"""Time-optimal path parameterisation by reachability analysis (TOPP-RA, Pham and Pham 2018).

:func:`toppra_parameterize` times a :class:`~yori.planning.joint_path.JointPath` as fast as the
joint velocity, acceleration and (given a robot model) RNEA torque limits allow, with the
model's payload included in the torques (toppra's ``JointTorqueConstraint`` with the
:class:`~yori.robot.model.RobotModel` as the inverse dynamics; held joints stand still).

TOPP-RA enforces the constraints at its grid points; the returned :class:`Trajectory` is sampled
every ``dt`` and checked against the same limits. Where a sample between grid points overshoots
(by the discretisation), the limits handed to toppra are tightened by the overshoot and the
problem is solved again (at most ``max_refine`` times), so the result respects the limits it was
given on every sample. Failure is never ``None``: :class:`ParameterizationError` names the
toppra return code and the binding constraint (``"torque"`` when gravity alone exceeds a torque
limit somewhere on the path, else each constraint that is infeasible on its own, else
``"combined"``).

The acceleration of a TOPP-RA trajectory is piecewise constant in the path parameter's second
derivative, so its jerk (by finite differences of the samples) is large and grows as ``dt``
shrinks: that is the point of the seed's comparison (Fig. 2.42).
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InfeasibleError
from yori.planning.joint_path import JointPath
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = [
    "GeometricPath",
    "ParameterizationError",
    "inverse_dynamics",
    "solve_path",
    "toppra_parameterize",
    "velocity_profile",
]

FloatArray = NDArray[np.float64]


class GeometricPath(Protocol):
    """What TOPP-RA needs of a path: ``q(s)`` and its derivatives on [0, 1], its waypoints, its
    joints and the held configuration of the others (a :class:`JointPath`, a straight line)."""

    @property
    def joint_names(self) -> tuple[str, ...]: ...

    @property
    def held_q(self) -> FloatArray | None: ...

    @property
    def n(self) -> int: ...

    @property
    def ss(self) -> FloatArray: ...

    @property
    def q(self) -> FloatArray: ...

    def __call__(self, s: Any, order: int = 0) -> FloatArray: ...


class ParameterizationError(InfeasibleError):
    """TOPP-RA found no parameterisation; ``code`` is toppra's return code, ``constraint``
    the constraint that makes the path infeasible."""

    def __init__(self, message: str, code: str, constraint: str) -> None:
        super().__init__(message)
        self.code = code
        self.constraint = constraint


def _geometric_path(path: GeometricPath) -> Any:
    interp = require("toppra.interpolator")

    class _Path(interp.AbstractGeometricPath):  # type: ignore[misc, name-defined]
        def __call__(self, path_positions: Any, order: int = 0) -> FloatArray:
            return path(path_positions, order)

        @property
        def dof(self) -> int:
            return path.n

        @property
        def path_interval(self) -> FloatArray:
            return np.array([0.0, 1.0])

        @property
        def waypoints(self) -> tuple[FloatArray, FloatArray]:
            return path.ss, path.q

    return _Path()


def inverse_dynamics(path: GeometricPath, model: RobotModel) -> Any:
    """toppra's inverse-dynamics callable for ``path``'s joints (the others at ``held_q``)."""
    idx = [model.joint_names.index(j) for j in path.joint_names]
    base = np.zeros(model.nq) if path.held_q is None else np.asarray(path.held_q, dtype=float)

    def inv_dyn(q: FloatArray, v: FloatArray, a: FloatArray) -> FloatArray:
        qf, vf, af = base.copy(), np.zeros(model.nq), np.zeros(model.nq)
        qf[idx], vf[idx], af[idx] = q, v, a
        return model.rnea(qf, vf, af)[idx]

    return inv_dyn


def _solved(
    path: GeometricPath,
    lim: JointLimits,
    model: RobotModel | None,
    gridpoints: int,
    kinds: tuple[str, ...] = ("velocity", "acceleration", "torque"),
) -> tuple[Any, Any, str]:
    """(the TOPPRA instance, its constant-acceleration trajectory or None, the return code)."""
    ta = require("toppra")
    constraint = require("toppra.constraint")
    algorithm = require("toppra.algorithm")
    cons = []
    if "velocity" in kinds:
        cons.append(constraint.JointVelocityConstraint(np.c_[-lim.velocity, lim.velocity]))
    if "acceleration" in kinds:
        cons.append(
            constraint.JointAccelerationConstraint(np.c_[-lim.acceleration, lim.acceleration])
        )
    if model is not None and "torque" in kinds:
        cons.append(
            constraint.JointTorqueConstraint(
                inverse_dynamics(path, model), np.c_[-lim.torque, lim.torque], np.zeros(path.n)
            )
        )
    del ta
    grid = np.linspace(0.0, 1.0, gridpoints)
    inst = algorithm.TOPPRA(
        cons, _geometric_path(path), gridpoints=grid, parametrizer="ParametrizeConstAccel"
    )
    traj = inst.compute_trajectory(0.0, 0.0)
    return inst, traj, str(inst.problem_data.return_code)


def solve_path(
    path: GeometricPath,
    lim: JointLimits,
    model: RobotModel | None,
    gridpoints: int,
    kinds: tuple[str, ...] = ("velocity", "acceleration", "torque"),
) -> tuple[Any, str]:
    """toppra's time-optimal trajectory of ``path`` (None when infeasible) and return code."""
    _inst, traj, code = _solved(path, lim, model, gridpoints, kinds)
    return traj, code


def velocity_profile(
    path: GeometricPath, lim: JointLimits, model: RobotModel | None, gridpoints: int
) -> tuple[FloatArray | None, FloatArray | None, str]:
    """TOPP-RA's grid points ``s_i`` and path speeds ``ds/dt`` there (None, None when
    infeasible), and the return code: the solution before toppra's slow evaluation."""
    inst, traj, code = _solved(path, lim, model, gridpoints)
    if traj is None:
        return None, None, code
    data = inst.problem_data
    return np.asarray(data.gridpoints, dtype=float), np.asarray(data.sd_vec, dtype=float), code


def _diagnose(path: JointPath, lim: JointLimits, model: RobotModel | None, gridpoints: int) -> str:
    if model is not None:
        inv = inverse_dynamics(path, model)
        z = np.zeros(path.n)
        for s in np.linspace(0.0, 1.0, 101):
            g = inv(path(s), z, z)
            bad = np.abs(g) > lim.torque
            if np.any(bad):
                j = int(np.flatnonzero(bad)[0])
                return (
                    f"torque: gravity alone needs {g[j]:+.2f} N m at {path.joint_names[j]} "
                    f"(limit {lim.torque[j]:.2f}) at s = {s:.2f}"
                )
    alone = [
        k
        for k in ("velocity", "acceleration", "torque")
        if (k != "torque" or model is not None)
        and solve_path(path, lim, model, gridpoints, (k,))[0] is None
    ]
    return ", ".join(alone) if alone else "combined"


def toppra_parameterize(
    path: JointPath,
    limits: JointLimits,
    model: RobotModel | None = None,
    *,
    gridpoints: int = 201,
    dt: float = 0.005,
    max_refine: int = 4,
    tol: float = 1e-6,
    label: str = "TOPP-RA",
) -> Trajectory:
    """The time-optimal rest-to-rest timing of ``path`` within ``limits`` (torque with ``model``).

    A path whose parameter speed vanishes at an end (e.g. one sampled from a rest-to-rest
    spline) is first re-fitted by chord length (:meth:`JointPath.by_arc_length`).

    Raises :class:`ParameterizationError` when the path cannot be parameterised.
    """
    lim = limits.subset(path.joint_names)
    speed = np.linalg.norm(path(np.array([0.0, 1.0]), 1), axis=1)
    mean = float(np.mean(np.linalg.norm(path(np.linspace(0.0, 1.0, 21), 1), axis=1)))
    if float(np.min(speed)) < 1e-2 * mean:
        path = path.by_arc_length()  # toppra needs q'(s) != 0 at the ends
    kinds = [LimitKind.VELOCITY, LimitKind.ACCELERATION]
    if model is not None:
        kinds.append(LimitKind.TORQUE)
    scale = {k: 1.0 for k in kinds}
    out: Trajectory | None = None
    for _ in range(max_refine + 1):
        work = lim.scaled(
            velocity=scale[LimitKind.VELOCITY],
            acceleration=scale[LimitKind.ACCELERATION],
            torque=scale.get(LimitKind.TORQUE, 1.0),
        )
        traj, code = solve_path(path, work, model, gridpoints)
        if traj is None:
            why = _diagnose(path, work, model, gridpoints)
            raise ParameterizationError(
                f"TOPP-RA failed ({code}); infeasible constraint: {why}", code, why.split(":")[0]
            )
        out = _sample(traj, path, dt, label)
        rep = out.check_limits(lim, model, kinds=kinds, tol=tol)
        if rep.ok:
            return out
        for m in rep.violations():
            scale[m.kind] *= (1.0 / m.ratio) * (1.0 - 1e-4)
    worst = out.check_limits(lim, model, kinds=kinds).worst if out is not None else None
    raise ParameterizationError(
        f"TOPP-RA result still over a limit after {max_refine} refinements: {worst}",
        "refinement",
        worst.kind.value if worst is not None else "unknown",
    )


def _sample(traj: Any, path: JointPath, dt: float, label: str) -> Trajectory:
    T = float(traj.duration)
    k = max(2, int(np.ceil(T / dt - 1e-9)))
    t = np.linspace(0.0, T, k + 1)
    q = np.asarray(traj(t), dtype=float)
    dq = np.asarray(traj(t, 1), dtype=float)
    ddq = np.asarray(traj(t, 2), dtype=float)
    jerk = np.gradient(ddq, t, axis=0)
    return Trajectory(t, q, dq, ddq, jerk, path.joint_names, path.held_q, label)
