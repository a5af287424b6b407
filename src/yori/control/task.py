"""Task-space quantities of one arm's tool frame: pose error, velocity, Jacobian."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from yori.control.reference import Reference, TaskTarget
from yori.robot.model import RobotModel

__all__ = ["TaskState", "target_from_joints", "task_state"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TaskState:
    """Error and velocity of an arm's frame w.r.t. its target, body-frame axes, [lin; ang]."""

    error: FloatArray
    """[p_d - p; log(R_d R^T)] (6)."""
    velocity_error: FloatArray
    """[v_d - v; w_d - w] (6)."""
    jacobian: FloatArray
    """6 x n frame Jacobian."""
    position: FloatArray
    velocity: FloatArray
    """Measured [v; w] (6)."""


def target_from_joints(model: RobotModel, reference: Reference, frame: str) -> TaskTarget:
    """The task target implied by the joint reference (FK, J dq, J ddq + Jdot dq)."""
    pose = model.fk(reference.q, frame)
    jac = model.jacobian(reference.q, frame)
    vel = jac @ reference.dq
    acc = jac @ reference.ddq + model.jacobian_dot_times_v(reference.q, reference.dq, frame)
    return TaskTarget(
        position=pose[:3, 3],
        rotation=pose[:3, :3],
        velocity=vel[:3],
        angular_velocity=vel[3:],
        acceleration=acc[:3],
        angular_acceleration=acc[3:],
    )


def task_state(
    model: RobotModel, q: FloatArray, dq: FloatArray, frame: str, target: TaskTarget
) -> TaskState:
    """Pose and velocity error of ``frame`` at (q, dq) against ``target``."""
    pose = model.fk(q, frame)
    jac = model.jacobian(q, frame)
    vel = jac @ dq
    err = np.zeros(6)
    err[:3] = target.position - pose[:3, 3]
    if target.rotation is not None:
        err[3:] = pin.log3(target.rotation @ pose[:3, :3].T)
    verr = np.concatenate([target.velocity - vel[:3], target.angular_velocity - vel[3:]])
    if target.rotation is None:
        verr[3:] = 0.0
    return TaskState(
        error=err, velocity_error=verr, jacobian=jac, position=pose[:3, 3], velocity=vel
    )
