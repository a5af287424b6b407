"""The PD position baseline (what a BEAR position loop does), optionally with gravity."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from yori.control.controller import Controller
from yori.control.gains import joint_gains, per_joint
from yori.control.reference import Reference
from yori.hardware.backend import JointCommand, JointState
from yori.robot.model import RobotModel

__all__ = ["PDController"]


class PDController(Controller):
    """``tau = g_nominal(q) + kp (q_ref - q) + kd (dq_ref - dq)``.

    The PD part travels as mode-3 targets and gains (the actuator closes it); ``gravity`` is a
    model *without* the payload (the baseline does not know what it carries), None for pure PD.
    """

    name: ClassVar[str] = "pd"

    def __init__(
        self,
        model: RobotModel | None,
        kp: ArrayLike | None = None,
        kd: ArrayLike | None = None,
        n: int = 11,
    ) -> None:
        self.model = model
        desc = model.description if model is not None else None
        if desc is not None:
            n = desc.effort_limit.size
        self.kp = per_joint(
            kp if kp is not None else (joint_gains(desc, 600.0, 30.0) if desc else 300.0), n, "kp"
        )
        self.kd = per_joint(
            kd if kd is not None else (joint_gains(desc, 30.0, 0.5) if desc else 10.0), n, "kd"
        )

    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        tau_ff = self.model.gravity(state.q) if self.model is not None else np.zeros_like(state.q)
        return JointCommand(tau_ff=tau_ff, q=reference.q, dq=reference.dq, kp=self.kp, kd=self.kd)
