"""Computed torque from task-space accelerations (seed Pseudocode 2, line 3).

Each arm's tool frame follows ``a* = xdd_d + Kp e + Kd de``; with both arms sharing the
waist the stacked problem (12 rows, 11 joints) is solved in the least-squares sense,
regularised towards the joint-space computed-torque acceleration::

    ddq = argmin  sum_arm |J_arm ddq + Jdot_arm dq - a*_arm|^2 + lam |ddq - ddq*_joint|^2

which is ``J^-1 (xdd_d - Jdot dq)`` when an arm is square and regular (lam -> 0), and stays
well posed near singularities and for the redundant waist. Torques by RNEA with the torso
split of :class:`~yori.control.inverse_dynamics.TorsoSplit`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from yori.control.controller import Controller
from yori.control.gains import per_joint
from yori.control.inverse_dynamics import TorsoSplit, rnea_split
from yori.control.reference import Reference
from yori.control.task import target_from_joints, task_state
from yori.hardware.backend import JointCommand, JointState
from yori.robot.description import ARMS
from yori.robot.model import RobotModel

__all__ = ["TaskSpaceInverseDynamicsController"]


class TaskSpaceInverseDynamicsController(Controller):
    """Task-space computed torque for the arms in ``arms`` (tool frame ``{arm}_{frame}``)."""

    name: ClassVar[str] = "task_inverse_dynamics"

    def __init__(
        self,
        model: RobotModel,
        arms: Sequence[str] = ARMS,
        kp_task: ArrayLike = 400.0,
        kd_task: ArrayLike = 40.0,
        kp_joint: ArrayLike = 400.0,
        kd_joint: ArrayLike = 40.0,
        regularisation: float = 1e-3,
        alpha: Mapping[str, float] | None = None,
        frame: str = "tcp",
    ) -> None:
        self.model = model
        self.arms = tuple(arms)
        self.kp_task = per_joint(kp_task, 6, "kp_task")
        self.kd_task = per_joint(kd_task, 6, "kd_task")
        self.kp_joint = per_joint(kp_joint, model.nq, "kp_joint")
        self.kd_joint = per_joint(kd_joint, model.nq, "kd_joint")
        self.lam = float(regularisation)
        self.split = TorsoSplit(model, alpha)
        self.frame = frame

    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        q, dq = state.q, state.dq
        n = self.model.nq
        joint_acc = (
            reference.ddq + self.kp_joint * (reference.q - q) + self.kd_joint * (reference.dq - dq)
        )
        lhs = self.lam * np.eye(n)
        rhs = self.lam * joint_acc
        forces = np.zeros(n)
        for arm in self.arms:
            frame = f"{arm}_{self.frame}"
            target = reference.tasks.get(arm) or target_from_joints(self.model, reference, frame)
            ts = task_state(self.model, q, dq, frame, target)
            acc = np.concatenate([target.acceleration, target.angular_acceleration])
            a_star = acc + self.kp_task * ts.error + self.kd_task * ts.velocity_error
            rows = slice(0, 6) if target.rotation is not None else slice(0, 3)
            jac = ts.jacobian[rows]
            bias = self.model.jacobian_dot_times_v(q, dq, frame)[rows]
            lhs += jac.T @ jac
            rhs += jac.T @ (a_star[rows] - bias)
            if target.force is not None:
                forces += ts.jacobian.T @ target.force
        ddq = np.asarray(np.linalg.solve(lhs, rhs), dtype=np.float64)
        tau, _ = rnea_split(self.model, self.split, q, dq, ddq)
        return JointCommand.torque(tau + forces)
