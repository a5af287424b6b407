"""The WDLS backend: Pseudocode 1 (eq. 2.32 weights) on the stacked targets, all 11 joints.

Runs on any :class:`~yori.planning.ik.kinematics.Kinematics` (the DH chain by default, the
pinocchio :class:`yori.robot.model.RobotModel` as well). Targets on both arms share the waist
column of the stacked Jacobian, so the waist serves both at once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from yori.planning.ik.base import IKAttempt, IKSolver, IKTarget, register_backend
from yori.planning.ik.limits import JointLimits
from yori.planning.ik.se3 import pose_error_world
from yori.planning.ik.wdls import WDLSParams, wdls_solve

__all__ = ["WDLSIK"]

FloatArray = NDArray[np.float64]


@register_backend("wdls")
@dataclass
class WDLSIK(IKSolver):
    """Weighted damped least squares (seed Pseudocode 1) behind the common interface."""

    params: WDLSParams | None = None

    def _params(self) -> WDLSParams:
        base = self.params or WDLSParams()
        if self.params is None:
            tol = 0.1 * min(self.options.position_tolerance, self.options.rotation_tolerance)
            base = replace(
                base, max_iterations=self.options.max_iterations, tolerance=tol, stall_window=25
            )
        return base

    def solve_from(
        self, targets: Sequence[IKTarget], q0: FloatArray, limits: JointLimits
    ) -> IKAttempt:
        kin = self.kinematics

        def residual(q: FloatArray) -> tuple[FloatArray, FloatArray]:
            errs, jacs = [], []
            for t in targets:
                T = kin.fk(q, t.frame_name)
                J = kin.jacobian(q, t.frame_name)
                if t.pose is None:
                    errs.append(t.position_weight * (t.goal_position - T[:3, 3]))
                    jacs.append(t.position_weight * J[:3])
                else:
                    w = np.repeat([t.position_weight, t.orientation_weight], 3)
                    errs.append(w * pose_error_world(T, t.pose))
                    jacs.append(w[:, None] * J)
            return np.concatenate(errs), np.vstack(jacs)

        res = wdls_solve(residual, q0, limits.lower, limits.upper, self._params())
        note = "" if res.converged else f"WDLS stopped at |err| = {res.error_norm:.3g}"
        return IKAttempt(q=res.q, iterations=res.iterations, note=note)
