"""The one control profile every backend runs: stiff gains, the compliant arm, the guard.

The executor builds its controllers and its safety guard from here, whatever the backend
(MuJoCo, emulated BEAR buses, real BEAR buses), and the dynamic level of ``validate`` predicts
the guard's torque check from the same numbers (:func:`torque_allowance`)::

    profile = ControlProfile.for_robot(description)
    stiff = InverseDynamicsController(model, kp=profile.kp, kd=profile.kd)
    guard = SafetyGuard(profile.limits, description.joint_names)

Stiff gains are in acceleration units (scaled by the mass matrix): the light wrists get a
higher bandwidth, else their tiny inertia leaves a held load's modelling error (a 0.2 N m
gravity-torque error: 2 cm of a basket's centre of mass) as 0.3 rad of roll. The compliant arm:
low rotational stiffness and an apparent inertia that matches the Koala wrist; the joint damping
it reflects is bounded per mode for a loop one tick late (:mod:`yori.control.discrete`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.control.gains import joint_gains
from yori.control.impedance import ArmImpedance, ImpedanceController
from yori.control.safety import SafetyLimits
from yori.robot.description import RobotDescription, load_description
from yori.robot.model import RobotModel

__all__ = ["TRACKING_ALLOWANCE", "ControlProfile"]

FloatArray = NDArray[np.float64]

TRACKING_ALLOWANCE = 0.005
"""Tracking error (rad) the dynamic level allows for when it predicts the guard's torque
check: the stiff loop's feedback at this error, through the mass matrix, comes on top of the
planned (RNEA) torque (the warm-up tracks within 0.4 mrad on either backend)."""


@dataclass(frozen=True)
class ControlProfile:
    """Gains, compliant-arm parameters and guard limits for one robot."""

    kp: FloatArray
    kd: FloatArray
    limits: SafetyLimits
    rotational_stiffness: float = 5.0
    damping_ratio: float = 1.0
    apparent_inertia: float = 0.002
    null_damping: float = 0.05
    dt: float = 0.001

    @classmethod
    def for_robot(cls, description: RobotDescription | None = None) -> ControlProfile:
        d = description or load_description()
        return cls(
            kp=joint_gains(d, 900.0, 3600.0),
            kd=joint_gains(d, 60.0, 120.0),
            limits=SafetyLimits.from_description(d, tracking_error=0.35),
        )

    def compliant_arm(self, stiffness: float) -> ArmImpedance:
        """The impedance of an arm in a compliant segment of translational ``stiffness``."""
        return ArmImpedance.make(
            stiffness,
            self.rotational_stiffness,
            damping_ratio=self.damping_ratio,
            apparent_inertia=self.apparent_inertia,
        )

    def impedance(self, model: RobotModel, stiffness: dict[str, float]) -> ImpedanceController:
        """The impedance law for the compliant arms (arm -> translational stiffness)."""
        arms = {arm: self.compliant_arm(k) for arm, k in stiffness.items()}
        return ImpedanceController(model, arms, null_damping=self.null_damping, dt=self.dt)

    def torque_allowance(self, mass_diagonal: FloatArray) -> FloatArray:
        """Per joint: the stiff loop's feedback torque at :data:`TRACKING_ALLOWANCE` (N m)."""
        return np.asarray(self.kp * TRACKING_ALLOWANCE * mass_diagonal, dtype=float)
