"""What the safety guard will see along a planned trajectory, before anything moves.

The guard trips when ``|tau_cmd| > limit`` (:class:`~yori.control.safety.SafetyGuard`). Along a
plan the stiff controller commands the trajectory's inverse dynamics (with the payload the arm
carries, as the executor models it) plus its feedback on the tracking error. The dynamic level
of ``validate`` calls :func:`guard_torque_trips` with the executor's own profile
(:class:`~yori.control.profile.ControlProfile`): the same limits, the same gains, and a
tracking error of :data:`~yori.control.profile.TRACKING_ALLOWANCE`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.control.profile import ControlProfile
from yori.robot.model import RobotModel

__all__ = ["GuardTrip", "guard_torque_trips"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class GuardTrip:
    """A joint whose predicted commanded torque exceeds the guard's limit."""

    joint: str
    index: int
    """Sample index along the trajectory."""
    planned: float
    """Inverse-dynamics torque of the plan there (N m, signed)."""
    allowance: float
    """Feedback torque for the allowed tracking error (N m, >= 0)."""
    limit: float

    @property
    def predicted(self) -> float:
        """Planned torque plus the allowance, in the planned torque's direction."""
        return self.planned + np.sign(self.planned) * self.allowance


def guard_torque_trips(
    model: RobotModel,
    q: FloatArray,
    tau: FloatArray,
    profile: ControlProfile,
    joint_names: tuple[str, ...],
) -> Iterator[GuardTrip]:
    """Per joint, its worst sample if there ``|tau| + allowance`` exceeds the guard's limit.

    ``q``, ``tau``: samples x joints of the trajectory (``joint_names``, the joints of one or
    both chains in any order) and its inverse-dynamics torques with the payload; ``model``
    carries that payload. Joints not in ``joint_names`` sit at zero (another chain's joints do
    not change this chain's mass matrix).
    """
    index = [model.description.joint_index(n) for n in joint_names]
    limit = profile.limits.torque[index]
    worst = np.argmax(np.abs(tau), axis=0)
    full = np.zeros(model.nq)
    for j, k in enumerate(worst):
        full[index] = q[k]
        m_jj = np.diag(model.mass_matrix(full))
        allowance = float(profile.torque_allowance(m_jj)[index[j]])
        if abs(float(tau[k, j])) + allowance > float(limit[j]):
            yield GuardTrip(joint_names[j], int(k), float(tau[k, j]), allowance, float(limit[j]))
