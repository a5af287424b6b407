"""The numerical kernels of the joint planner's IK: frame kinematics with the Jacobian in one
pinocchio pass, the task-priority tool-axis refinement, and small closed forms (3-vector cross
product, rotation vector, positive-definite inverse/solve) that skip numpy's wrapper checks (the
same numbers; the planner calls them thousands of times per dish)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from yori.robot.model import RobotModel

__all__ = ["cross3", "inv_pd", "kinematics", "refine_axis", "rotvec", "solve_pd"]

FloatArray = NDArray[np.float64]

_LINALG = getattr(np.linalg, "_umath_linalg", None)


def inv_pd(A: FloatArray) -> FloatArray:
    """``np.linalg.inv`` of a positive-definite float64 matrix: the gufunc it calls (the same
    numbers) without the wrapper's checks."""
    if _LINALG is None:
        return np.asarray(np.linalg.inv(A), dtype=float)
    return _LINALG.inv(A, signature="d->d")  # type: ignore[no-any-return]


def solve_pd(A: FloatArray, b: FloatArray) -> FloatArray:
    """``np.linalg.solve(A, b)`` for a positive-definite float64 ``A`` and a vector ``b`` (as
    :func:`inv_pd`)."""
    if _LINALG is None:
        return np.asarray(np.linalg.solve(A, b), dtype=float)
    return _LINALG.solve1(A, b, signature="dd->d")  # type: ignore[no-any-return]


def cross3(a: FloatArray, b: FloatArray) -> FloatArray:
    """``np.cross`` of two 3-vectors (the same products and differences, a tenth of the cost)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def rotvec(R: FloatArray) -> FloatArray:
    """Rotation vector (axis * angle) of a rotation matrix (closed form; scipy near pi)."""
    cos = float(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    skew = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if cos > 0.999999:  # small angle: log(R) ~ vee(R - R^T) / 2
        return 0.5 * skew
    if cos < -0.99:
        from scipy.spatial.transform import Rotation

        return np.asarray(Rotation.from_matrix(R).as_rotvec())
    angle = float(np.arccos(cos))
    return angle / (2.0 * np.sin(angle)) * skew


def kinematics(
    robot: RobotModel, q0: FloatArray, idx: list[int], frame: str
) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """``x -> (R, p, J)``: rotation, position and the 6 x len(idx) Jacobian of ``frame`` with
    the ``idx`` joints of ``q0`` set to ``x``. The same numbers as ``RobotModel.fk`` and
    ``RobotModel.jacobian`` (pinocchio's frame Jacobian runs the forward kinematics the
    placement then reuses: one pass instead of two, no 4x4 copies)."""
    model, data = robot.model, robot.data
    fid = robot.frame_id(frame)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    jacobian, placement = pin.computeFrameJacobian, pin.updateFramePlacement

    cols = np.asarray(idx, dtype=np.intp)

    def kinematics(x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        q = q0.copy()
        q[cols] = x
        J = jacobian(model, data, q, fid, world)[:, cols]
        T = np.asarray(placement(model, data, fid).homogeneous)  # a fresh array already
        return T[:3, :3], T[:3, 3], J

    return kinematics


def refine_axis(
    robot: RobotModel,
    q0: FloatArray,
    idx: list[int],
    frame: str,
    goal: FloatArray,
    axis: FloatArray,
    x: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    iterations: int = 100,
    damping: float = 1e-4,
) -> FloatArray:
    """Task-priority refinement (Siciliano-Slotine): hold the position, turn the tool axis
    towards ``axis`` as far as the position task's null space allows."""
    x = x.copy()
    kin = kinematics(robot, q0, idx, frame)
    eye3, eye_n = np.eye(3), np.eye(len(idx))
    damp, reg = damping * eye3, 1e-3 * eye3
    for _ in range(iterations):
        R, p, J = kin(x)
        z = R[:, 2]
        e_p = goal - p
        e_r = cross3(z, axis)
        Jp = J[:3]
        Jr = (eye3 - z[:, None] * z) @ J[3:]  # z[:, None] * z is np.outer(z, z)
        Jp_pinv = Jp.T @ inv_pd(Jp @ Jp.T + damp)
        dq1 = Jp_pinv @ e_p
        N = eye_n - Jp_pinv @ Jp
        JrN = Jr @ N
        dq2 = N @ JrN.T @ solve_pd(JrN @ JrN.T + reg, e_r - Jr @ dq1)
        step = dq1 + 0.5 * dq2
        biggest = float(np.abs(step).max())
        scale = min(1.0, 0.2 / max(biggest, 1e-12))
        step *= scale
        moved = np.minimum(np.maximum(x + step, lo), hi)  # np.clip, without its wrapper
        # at rest: the step (or, pressed against a joint limit, what the clip leaves of it)
        # is below 1e-7 rad
        done = float(np.abs(moved - x).max()) < 1e-7
        x = moved
        if done:
            break
    return x
