"""Computed-torque control with the shared torso (seed Pseudocode 2), joint space.

``ddq* = ddq_ref + kp (q_ref - q) + kd (dq_ref - dq)`` and ``tau = M ddq* + C dq + g (+ J^T F)``
by RNEA. The waist carries both arms: its torque is accumulated from per-arm shares, each the
waist-axis moment that arm's subtree transmits plus ``alpha_arm`` of the torso link's own
inertial torque, with the ``alpha`` normalised to sum 1 (Pseudocode 2, lines 1 and 5-8). With
an exact model the shares sum to the full-body waist torque, so the accumulation loses nothing.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from yori.control.controller import Controller
from yori.control.gains import joint_gains, per_joint
from yori.control.reference import Reference
from yori.exceptions import InvalidInputError
from yori.hardware.backend import JointCommand, JointState
from yori.robot.description import ARMS
from yori.robot.model import RobotModel

__all__ = ["InverseDynamicsController", "TorsoSplit"]

FloatArray = NDArray[np.float64]
_FIXED_AXIS = {f"JointModel{k}" for k in ("RX", "RY", "RZ", "PX", "PY", "PZ")} | {
    "JointModelRevoluteUnaligned",
    "JointModelPrismaticUnaligned",
}
"""Joint types whose motion subspace ``S`` is a constant of the model (not of ``q``)."""


class TorsoSplit:
    """Per-arm shares of the waist torque after an RNEA pass (Pseudocode 2, lines 5-8)."""

    def __init__(self, model: RobotModel, alpha: Mapping[str, float] | None = None) -> None:
        pm = model.model
        self.waist = pm.getJointId("waist")
        self.children = {
            arm: pm.getJointId(f"{arm}_shoulder_yaw") for arm in ARMS
        }  # first joint of each arm, child of the waist
        weights = {arm: 0.5 for arm in ARMS} if alpha is None else dict(alpha)
        total = sum(weights.get(arm, 0.0) for arm in ARMS)
        if total <= 0.0 or any(weights.get(a, 0.0) < 0.0 for a in ARMS):
            raise InvalidInputError(
                f"alpha must be non-negative with a positive sum, got {weights}"
            )
        self.alpha = {arm: weights.get(arm, 0.0) / total for arm in ARMS}
        self._axis: FloatArray | None = None
        if pm.joints[self.waist].shortname() in _FIXED_AXIS:  # read once, not every tick
            self._axis = np.array(model.data.joints[self.waist].S).ravel()

    def shares(self, model: RobotModel, armature_torque: float = 0.0) -> dict[str, float]:
        """Each arm's waist torque from the forces of the last RNEA in ``model.data``."""
        data = model.data
        axis = self._axis
        if axis is None:
            axis = np.array(data.joints[self.waist].S).ravel()
        f, placements = data.f, data.liMi
        total = float(axis @ f[self.waist].vector) + armature_torque
        sub = {
            arm: float(axis @ placements[j].act(f[j]).vector) for arm, j in self.children.items()
        }
        own = total - sum(sub.values())
        return {arm: sub[arm] + self.alpha[arm] * own for arm in ARMS}


def rnea_split(
    model: RobotModel, split: TorsoSplit, q: FloatArray, dq: FloatArray, ddq: FloatArray
) -> tuple[FloatArray, dict[str, float]]:
    """RNEA torques with the waist entry accumulated from the per-arm shares."""
    pm, data = model.model, model.data
    tau = np.array(pin.rnea(pm, data, q, dq, ddq))  # includes armature * ddq
    shares = split.shares(model, float(np.asarray(pm.armature)[0] * ddq[0]))
    tau[0] = sum(shares.values())
    return tau, shares


class InverseDynamicsController(Controller):
    """Joint-space computed torque with PD on the error (seed Pseudocode 2)."""

    name: ClassVar[str] = "inverse_dynamics"

    def __init__(
        self,
        model: RobotModel,
        kp: ArrayLike | None = None,
        kd: ArrayLike | None = None,
        alpha: Mapping[str, float] | None = None,
        frame: str = "tcp",
    ) -> None:
        self.model = model
        n = model.nq
        desc = model.description
        self.kp = per_joint(kp if kp is not None else joint_gains(desc, 900.0, 900.0), n, "kp")
        self.kd = per_joint(kd if kd is not None else joint_gains(desc, 60.0, 60.0), n, "kd")
        self.split = TorsoSplit(model, alpha)
        self.frame = frame
        self.last_shares: dict[str, float] = {}

    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        q, dq = state.q, state.dq
        ddq = reference.ddq + self.kp * (reference.q - q) + self.kd * (reference.dq - dq)
        tau, self.last_shares = rnea_split(self.model, self.split, q, dq, ddq)
        for arm, target in reference.tasks.items():
            if target.force is not None:
                tau += self.model.jacobian(q, f"{arm}_{self.frame}").T @ target.force
        return JointCommand.torque(tau)
