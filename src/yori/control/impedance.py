"""Task-space impedance per arm with the synchronisation force (seed Pseudocode 3).

For each arm ``a`` in ``arms`` (tool frame ``{a}_{frame}``, body-frame axes, [lin; ang])::

    F_a = M_d xdd_d + B_a (xd_d - xd) + K_a (x_d - x)          (line 3)
    F_left += F_sync,  F_right -= F_sync                        (lines 5-7)
    tau = h(q, dq) [+ M(q) ddq_ref] + sum_a J_a^T F_a - d_null dq + PD on the other joints

``F_sync = K_sync (dx_rel_d - dx_rel)`` with ``dx_rel = x_left - x_right`` keeps the two tool
points at their *desired* offset (the seed's ``K_sync (x_left - x_right)`` read as an error
around the commanded offset, with the sign that restores it). ``h = C dq + g`` is gravity and
Coriolis compensation from the model (with the payload it carries); ``feedforward`` adds the
reference acceleration through the mass matrix so the arm follows a moving reference without
stiffening. Joints in no controlled arm's chain get a joint PD to the reference.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.control.controller import Controller
from yori.control.discrete import DAMPING_STEP_LIMIT, damping_excess
from yori.control.gains import joint_gains, per_joint
from yori.control.reference import Reference
from yori.control.task import target_from_joints, task_state
from yori.exceptions import UnknownNameError
from yori.hardware.backend import JointCommand, JointState
from yori.robot.description import ARMS
from yori.robot.model import RobotModel

__all__ = ["DAMPING_UPDATE_TICKS", "ArmImpedance", "ImpedanceController"]

DAMPING_UPDATE_TICKS = 10
"""The damping cut (:mod:`yori.control.discrete`) is recomputed every this many ticks and
held in between: a generalised eigenproblem per tick would cost 0.1-0.2 ms of the 1 ms tick."""

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ArmImpedance:
    """Stiffness K (N/m, N m/rad), damping B (N s/m, N m s/rad) and desired mass of one arm."""

    stiffness: FloatArray
    damping: FloatArray
    mass: FloatArray

    @classmethod
    def make(
        cls,
        translational: float,
        rotational: float = 20.0,
        damping_ratio: float = 1.0,
        apparent_mass: float = 2.0,
        apparent_inertia: float = 0.05,
        desired_mass: ArrayLike = 0.0,
    ) -> ArmImpedance:
        """Diagonal K; B = 2 zeta sqrt(K m) for a nominal apparent mass/inertia of the arm."""
        k = np.array([translational] * 3 + [rotational] * 3, dtype=float)
        m = np.array([apparent_mass] * 3 + [apparent_inertia] * 3)
        return cls(
            stiffness=k,
            damping=2.0 * damping_ratio * np.sqrt(k * m),
            mass=per_joint(desired_mass, 6, "desired_mass"),
        )

    @classmethod
    def compliant(cls) -> ArmImpedance:
        """Yields to a hand push (200 N/m): grasping, sweeping, receiving."""
        return cls.make(200.0, 5.0)

    @classmethod
    def stiff(cls) -> ArmImpedance:
        """Holds against a push (3000 N/m): the stiff arm of a two-arm task.

        About the stiffest a 1 kHz loop keeps stable with the light Koala wrist.
        """
        return cls.make(3000.0, 50.0, damping_ratio=0.7, apparent_mass=1.0)


class ImpedanceController(Controller):
    """Dual-arm impedance (Pseudocode 3) over the 11 joints."""

    name: ClassVar[str] = "impedance"

    def __init__(
        self,
        model: RobotModel,
        arms: Mapping[str, ArmImpedance],
        sync_stiffness: ArrayLike | None = None,
        feedforward: bool = True,
        null_damping: ArrayLike = 0.5,
        joint_kp: ArrayLike | None = None,
        joint_kd: ArrayLike | None = None,
        frame: str = "tcp",
        dt: float | None = 0.001,
        damping_step_limit: float = DAMPING_STEP_LIMIT,
    ) -> None:
        """``dt`` (the loop period) bounds the joint-space damping per mode to what a loop with
        one tick of delay holds (:mod:`yori.control.discrete`); None leaves it unbounded."""
        for arm in arms:
            if arm not in ARMS:
                raise UnknownNameError("arm", arm, ARMS)
        self.model = model
        self.arms = dict(arms)
        self.sync = None if sync_stiffness is None else per_joint(sync_stiffness, 3, "sync")
        self.feedforward = feedforward
        n = model.nq
        self.null_damping = per_joint(null_damping, n, "null_damping")
        controlled = np.zeros(n, dtype=bool)
        for arm in self.arms:
            controlled[list(model.description.chain_indices(arm))] = True
        self.free_joints = ~controlled
        desc = model.description
        kp = joint_gains(desc, 400.0, 30.0) if joint_kp is None else joint_kp
        kd = joint_gains(desc, 30.0, 0.5) if joint_kd is None else joint_kd
        self.joint_kp = per_joint(kp, n, "joint_kp") * self.free_joints
        self.joint_kd = per_joint(kd, n, "joint_kd") * self.free_joints
        self.frame = frame
        self.dt = dt
        self.damping_step_limit = damping_step_limit
        self.last_wrenches: dict[str, FloatArray] = {}
        self.last_damping_cut: FloatArray | None = None
        """The joint damping taken out (N m s/rad; None: none), updated every
        :data:`DAMPING_UPDATE_TICKS` ticks."""
        self._cut_age = DAMPING_UPDATE_TICKS

    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        q, dq = state.q, state.dq
        model = self.model
        tau = model.nonlinear(q, dq)
        if self.feedforward:
            tau = tau + model.mass_matrix(q) @ reference.ddq
        wrenches: dict[str, FloatArray] = {}
        jacobians: dict[str, FloatArray] = {}
        positions: dict[str, tuple[FloatArray, FloatArray]] = {}
        damped: dict[str, tuple[FloatArray, FloatArray]] = {}
        for arm, imp in self.arms.items():
            frame = f"{arm}_{self.frame}"
            target = reference.tasks.get(arm) or target_from_joints(model, reference, frame)
            ts = task_state(model, q, dq, frame, target)
            acc = np.concatenate([target.acceleration, target.angular_acceleration])
            force = imp.mass * acc + imp.damping * ts.velocity_error + imp.stiffness * ts.error
            b = imp.damping
            if target.rotation is None:
                force[3:] = 0.0
                b = np.concatenate([b[:3], np.zeros(3)])
            wrenches[arm], jacobians[arm] = force, ts.jacobian
            damped[arm] = (ts.jacobian, b)
            positions[arm] = (ts.position, target.position)
        if self.sync is not None and len(wrenches) == 2:
            (x_l, xd_l), (x_r, xd_r) = positions["left"], positions["right"]
            f_sync = self.sync * ((xd_l - xd_r) - (x_l - x_r))
            wrenches["left"][:3] += f_sync
            wrenches["right"][:3] -= f_sync
        for arm, force in wrenches.items():
            tau = tau + jacobians[arm].T @ force
        tau = tau - self.null_damping * dq
        tau = tau + self.joint_kp * (reference.q - q) + self.joint_kd * (reference.dq - dq)
        if self._cut_age >= DAMPING_UPDATE_TICKS:  # the pose changes little in 10 ms
            self.last_damping_cut, self._cut_age = self._damping_cut(q, damped), 0
        self._cut_age += 1
        if self.last_damping_cut is not None:
            tau = tau - self.last_damping_cut @ (reference.dq - dq)
        self.last_wrenches = wrenches
        return JointCommand.torque(tau)

    def reset(self) -> None:
        self.last_damping_cut, self._cut_age = None, DAMPING_UPDATE_TICKS

    def joint_damping(self, damped: Mapping[str, tuple[FloatArray, FloatArray]]) -> FloatArray:
        """The joint-space damping this law applies, from each arm's (Jacobian, task damping):
        ``sum J^T B J`` + the null-space damping + the free joints' kd."""
        d = np.diag(self.null_damping + self.joint_kd)
        for jac, b in damped.values():
            d = d + jac.T @ (b[:, None] * jac)
        return d

    def _damping_cut(
        self, q: FloatArray, damped: Mapping[str, tuple[FloatArray, FloatArray]]
    ) -> FloatArray | None:
        if self.dt is None:
            return None
        damping = self.joint_damping(damped)
        return damping_excess(self.model.mass_matrix(q), damping, self.dt, self.damping_step_limit)
