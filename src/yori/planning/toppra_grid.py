"""TOPP-RA on a straight joint line with its constraints computed for the whole grid at once.

On the line ``q(s) = q0 + s d`` (``d = q1 - q0``, ``q' = d``, ``q'' = 0``) the three limits the
``toppra`` timing law keeps are, with ``u = s''`` and ``x = s'^2`` (Pham and Pham 2018):

- velocity ``|d_j| s' <= v_j``: the bound ``x <= min_j (v_j / |d_j|)^2`` (toppra's ``xbound``);
- acceleration ``|d_j u| <= a_j``: the bound ``|u| <= min_j a_j / |d_j|`` (``ubound``);
- RNEA torque ``tau(s) = a(s) u + b(s) x + c(s)`` within ``[-tau_max, tau_max]``, with
  ``a = M(q) d``, ``b = C(q, d) d`` and ``c = g(q)`` (the payload in the model, armature in
  ``M``): three pinocchio calls per grid point, ``c = rnea(q, 0, 0)``,
  ``a = rnea(q, 0, d) - c``, ``b = rnea(q, d, 0) - c``, exact since ``rnea`` is linear in the
  acceleration and quadratic in the velocity.

:class:`LineConstraint` hands these arrays to toppra as one precomputed canonical linear
constraint (``F = [I; -I]``, the same at every point), solved by the Seidel solver; the number of
grid points grows with the line's length (:func:`gridpoints`). Nothing here builds a Python
object per grid point, and toppra's own trajectory (a spline the timing law does not use) is
never built: :func:`line_profile` returns the grid and the path speeds there. Food lying loose
on a held container (:class:`LooseLoad`) adds rows: its acceleration ``p'(s) u + p''(s) x``
along :data:`DIRECTIONS` within what friction allows (:func:`loose_rows`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.planning.limits import JointLimits
from yori.robot.model import RobotModel

__all__ = [
    "LineConstraint",
    "LooseLoad",
    "gravity_along",
    "gridpoints",
    "line_dynamics",
    "line_profile",
    "loose_rows",
]

FloatArray = NDArray[np.float64]

MIN_POINTS = 31
"""Grid points on the shortest lines."""
MAX_POINTS = 101
"""Grid points on the longest lines (the former fixed grid)."""
POINT_SPACING = 0.015
"""Largest joint displacement (rad) between neighbouring grid points, up to :data:`MAX_POINTS`."""


_AXES = np.array(
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 0], [1, 0, 1], [1, 0, -1], [0, 1, 1]]
    + [[0, 1, -1], [1, 1, 1], [1, 1, -1], [1, -1, 1], [1, -1, -1]],
    dtype=float,
)
DIRECTIONS = _AXES / np.linalg.norm(_AXES, axis=1)[:, None]
"""The 13 directions (cube faces, edges, corners) along which a loose point's acceleration is
bounded: a polytope around the ball of the allowed acceleration (the duration fit checks the
norm itself)."""

Rows = Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]


@dataclass(frozen=True)
class LooseLoad:
    """Points fixed in robot frames (food lying loose on a held container) and the largest
    acceleration (m/s^2) a motion may give each: ``points[i]`` in ``frames[i]``."""

    frames: tuple[str, ...]
    points: FloatArray
    allowed: FloatArray

    @property
    def key(self) -> tuple[object, ...]:
        return (self.frames, self.points.tobytes(), self.allowed.tobytes())


def loose_rows(path: Any, model: RobotModel, loose: LooseLoad) -> Rows:
    """``s -> (a, b, bound)``: the accelerations ``p'(s) u + p''(s) x`` of the loose points
    along :data:`DIRECTIONS`, each within ``+-bound`` (``p`` by forward kinematics at ``s``,
    its derivatives by finite differences over the grid)."""

    def rows(s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        Q, _d, _idx = _full(path, model, s)
        h = float(s[1] - s[0])
        a, b, bound = [], [], []
        for frame, point, allowed in zip(loose.frames, loose.points, loose.allowed, strict=True):
            P = np.array([(model.fk(q, frame) @ np.append(point, 1.0))[:3] for q in Q])
            d1 = np.gradient(P, h, axis=0)
            a.append(d1 @ DIRECTIONS.T)
            b.append(np.gradient(d1, h, axis=0) @ DIRECTIONS.T)
            bound.append(np.full(len(DIRECTIONS), float(allowed)))
        return np.hstack(a), np.hstack(b), np.concatenate(bound)

    return rows


def gridpoints(d: FloatArray) -> int:
    """Grid points on a line whose joints move by ``d``: one every :data:`POINT_SPACING` rad
    of the joint that moves most, between :data:`MIN_POINTS` and :data:`MAX_POINTS`."""
    n = int(np.ceil(float(np.max(np.abs(d))) / POINT_SPACING - 1e-9)) + 1
    return int(np.clip(n, MIN_POINTS, MAX_POINTS))


def _full(path: Any, model: RobotModel, s: FloatArray) -> tuple[FloatArray, FloatArray, list[int]]:
    """(len(s), nq) configurations along the line (held joints at ``held_q``), the full-size
    direction ``d`` and the line's joint indices in the model."""
    idx = [model.joint_names.index(j) for j in path.joint_names]
    base = np.zeros(model.nq) if path.held_q is None else np.asarray(path.held_q, dtype=float)
    Q = np.tile(base, (s.size, 1))
    Q[:, idx] = path.q0 + np.outer(s, path.q1 - path.q0)
    d = np.zeros(model.nq)
    d[idx] = path.q1 - path.q0
    return Q, d, idx


def gravity_along(path: Any, model: RobotModel, s: FloatArray) -> FloatArray:
    """(len(s), n) gravity torques of the line's joints at path positions ``s``."""
    pin = require("pinocchio")
    Q, _d, idx = _full(path, model, s)
    m, data = model.model, model.data
    G = np.array([pin.computeGeneralizedGravity(m, data, q) for q in Q])
    return G[:, idx]


def line_dynamics(
    path: Any, model: RobotModel, s: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(a, b, c)``, each (len(s), n): ``tau = a u + b x + c`` on the line at ``s`` (module
    docstring)."""
    pin = require("pinocchio")
    Q, d, idx = _full(path, model, s)
    m, data = model.model, model.data
    z = np.zeros(model.nq)
    C = np.array([pin.rnea(m, data, q, z, z) for q in Q])
    A = np.array([pin.rnea(m, data, q, z, d) for q in Q]) - C
    B = np.array([pin.rnea(m, data, q, d, z) for q in Q]) - C
    return A[:, idx], B[:, idx], C[:, idx]


def _constraint_class() -> Any:
    constraint = require("toppra.constraint")

    class _Line(constraint.LinearConstraint):  # type: ignore[misc, name-defined]
        def __init__(self, params: tuple[Any, ...]) -> None:
            super().__init__()
            self.params = params
            self.identical = True

        def compute_constraint_params(self, path: Any, gridpoints: Any, *args: Any, **kw: Any):  # type: ignore[no-untyped-def]
            if len(gridpoints) != self.params[0].shape[0]:
                raise ValueError("LineConstraint: computed for another grid")
            return self.params

    return _Line


_CLASS: list[Any] = []


def LineConstraint(params: tuple[Any, ...]) -> Any:
    """A toppra canonical linear constraint returning the precomputed ``params``
    (``a, b, c, F, g, ubound, xbound`` of :meth:`LinearConstraint.compute_constraint_params`)."""
    if not _CLASS:
        _CLASS.append(_constraint_class())
    return _CLASS[0](params)


def _params(
    path: Any, lim: JointLimits, model: RobotModel | None, ss: FloatArray, extra: Rows | None
) -> tuple[Any, ...]:
    """The constraint arrays of the line on the grid ``ss`` (module docstring), with the
    ``extra`` rows (:func:`loose_rows`)."""
    N = ss.size
    d = np.abs(path.q1 - path.q0)
    moving = d > 1e-12
    sd_max = float(np.min(lim.velocity[moving] / d[moving]))
    u_max = float(np.min(lim.acceleration[moving] / d[moving]))
    xbound = np.tile([0.0, sd_max**2], (N, 1))
    ubound = np.tile([-u_max, u_max], (N, 1))
    if model is None:  # a vacuous row: toppra needs a canonical constraint with rows
        a = b = c = np.zeros((N, 1))
        F, g = np.array([[1.0], [-1.0]]), np.array([1.0, 1.0])
    else:
        a, b, c = line_dynamics(path, model, ss)
        n = a.shape[1]
        F = np.vstack([np.eye(n), -np.eye(n)])
        g = np.concatenate([lim.torque, lim.torque])
    if extra is not None:
        ea, eb, bound = extra(ss)
        a, b, c = np.hstack([a, ea]), np.hstack([b, eb]), np.hstack([c, np.zeros_like(ea)])
        hi = np.concatenate([g[: len(g) // 2], bound]) if model is not None else bound
        F = np.vstack([np.eye(hi.size), -np.eye(hi.size)])
        g = np.concatenate([hi, hi])
        if model is None:
            a, b, c = a[:, 1:], b[:, 1:], c[:, 1:]  # the vacuous row out
    return a, b, c, F, g, ubound, xbound


def _algorithm_class() -> Any:
    """toppra's ``TOPPRA`` with the Seidel solver wrapper built directly (what its constructor
    does for ``solver_wrapper="seidel"``, without probing the importable solvers each time)."""
    algorithm = require("toppra.algorithm")
    base = require("toppra.algorithm.algorithm")
    seidel = require("toppra.solverwrapper.cy_seidel_solverwrapper")

    class _Seidel(algorithm.TOPPRA):  # type: ignore[misc, name-defined]
        def __init__(self, constraints: list[Any], path: Any, gridpoints: FloatArray) -> None:
            base.ParameterizationAlgorithm.__init__(self, constraints, path, gridpoints)
            self.solver_wrapper = seidel.seidelWrapper(
                self.constraints, self.path, self.gridpoints, solve_lp1d=True
            )

    return _Seidel


_ALGORITHM: list[Any] = []


class _Path:
    """The duck-typed geometric path toppra's algorithm stores (the constraint is precomputed,
    so only the interval and the degrees of freedom are read)."""

    def __init__(self, dof: int) -> None:
        self.dof = dof
        self.path_interval = np.array([0.0, 1.0])


def line_profile(
    path: Any,
    lim: JointLimits,
    model: RobotModel | None,
    points: int | None = None,
    extra: Rows | None = None,
) -> tuple[FloatArray | None, FloatArray | None, str]:
    """TOPP-RA's grid ``s_i`` on the line ``path`` and the path speeds ``ds/dt`` there, rest
    to rest (None, None when infeasible), and toppra's return code. ``points``: grid points
    (None: :func:`gridpoints` of the line); ``extra``: more constraint rows
    (:func:`loose_rows`)."""
    if not _ALGORITHM:
        _ALGORITHM.append(_algorithm_class())
    n = points if points is not None else gridpoints(path.q1 - path.q0)
    ss = np.linspace(0.0, 1.0, n)
    cons = LineConstraint(_params(path, lim, model, ss, extra))
    inst = _ALGORITHM[0]([cons], _Path(path.n), ss)
    _sdd, sd, _v = inst.compute_parameterization(0.0, 0.0)
    code = str(inst.problem_data.return_code)
    if sd is None or not np.all(np.isfinite(sd)):
        return None, None, code
    return ss, np.maximum(np.asarray(sd, dtype=float), 0.0), code
