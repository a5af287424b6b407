"""The seed's friction-aware grip law (Noh, UCLA 2024, section 4.4.1), evaluated from an IMU.

The gripper frame: fingers close along y (the left finger on +y, the right on -y), they point
along -z. An accelerometer on the gripper reads the specific force ``s = a - g`` (at rest, level:
``+9.81`` along z). The force the grip must exert on a held object of mass ``m`` is ``m s``:

- its component along the closing axis, ``F_load = m |s_y|``, presses the object onto one finger
  -- the *dominant* finger (the indicators ``delta_left`` / ``delta_right`` of the seed pick it:
  the right finger when the grip must push the object toward +y, else the left);
- the rest, ``F_net = m |(s_x, s_z)|``, lies in the finger faces and must be carried by friction
  at the two fingers.

Seed step 3 then asks of each finger ``|F_net / (2 mu)|`` -- and of the dominant one at least
``F_load`` -- and step 4 multiplies both by the safety factor (3). Re-evaluated every control tick
from the IMU, the grip follows the orientation (and, with the accelerometer, the wrist's own
acceleration) instead of squeezing for the worst case all the time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from yori.exceptions import InfeasibleError, InvalidInputError

__all__ = [
    "GRAVITY",
    "SAFETY_FACTOR",
    "GripForces",
    "check_hold",
    "grip_forces",
    "hold_margin",
    "level_grip_force",
]

GRAVITY = 9.81
SAFETY_FACTOR = 3.0
"""The seed's safety factor (4.4.1 step 4)."""


@dataclass(frozen=True)
class GripForces:
    """Per-finger grip forces (N) and which finger carries the load."""

    left: float
    right: float
    dominant: str
    """``left`` or ``right`` (the seed's indicator that is 1)."""
    load: float
    """F_load: the load along the closing axis, N."""
    shear: float
    """F_net: the load in the finger faces that friction carries, N."""

    @property
    def squeeze(self) -> float:
        """What a coupled parallel gripper must apply: the larger finger force."""
        return max(self.left, self.right)


def grip_forces(
    mass: float, mu: float, specific_force: ArrayLike, safety_factor: float = SAFETY_FACTOR
) -> GripForces:
    """The seed's per-finger grip forces for ``mass`` kg held with friction ``mu``, given the
    gripper IMU's specific force (m/s^2, gripper frame; see the module docstring)."""
    if not mu > 0.0:
        raise InvalidInputError(f"friction coefficient must be positive, got {mu}")
    if mass < 0.0:
        raise InvalidInputError(f"object mass must be non-negative, got {mass} kg")
    s = np.asarray(specific_force, dtype=float).reshape(3)
    load = mass * abs(float(s[1]))
    shear = mass * float(np.hypot(s[0], s[2]))
    dominant = "right" if s[1] > 0.0 else "left"
    friction_share = abs(shear / (2.0 * mu))
    heavy = max(friction_share, load)
    left = heavy if dominant == "left" else friction_share
    right = heavy if dominant == "right" else friction_share
    return GripForces(safety_factor * left, safety_factor * right, dominant, load, shear)


def level_grip_force(mass: float, mu: float, safety_factor: float = SAFETY_FACTOR) -> float:
    """Grip force per finger with the gripper level and still (the object's weight all in the
    finger faces): ``SF * m g / (2 mu)``."""
    return grip_forces(mass, mu, (0.0, 0.0, GRAVITY), safety_factor).squeeze


def hold_margin(
    mass: float,
    true_mu: float,
    law_mu: float,
    specific_force: ArrayLike,
    safety_factor: float = SAFETY_FACTOR,
    max_force: float | None = None,
) -> float:
    """Friction capacity over shear load (quasi-static) when a coupled parallel gripper squeezes
    as the law asks with ``law_mu`` and the contact's real coefficient is ``true_mu``: above 1
    the object stays, below 1 it slips. ``max_force`` caps the squeeze (the gripper's rating)."""
    forces = grip_forces(mass, law_mu, specific_force, safety_factor)
    squeeze = forces.squeeze if max_force is None else min(forces.squeeze, max_force)
    if forces.shear <= 0.0:
        return float("inf")
    return 2.0 * true_mu * squeeze / forces.shear


def check_hold(
    name: str,
    mass: float,
    true_mu: float,
    law_mu: float,
    specific_forces: ArrayLike,
    safety_factor: float = SAFETY_FACTOR,
    max_force: float | None = None,
) -> float:
    """The smallest :func:`hold_margin` over a held object's IMU samples (N, 3); an
    :class:`InfeasibleError` naming the object, the coefficients and the force when the grip
    would slip at some sample (what a physics validation reports)."""
    samples = np.asarray(specific_forces, dtype=float).reshape(-1, 3)
    margins = [hold_margin(mass, true_mu, law_mu, s, safety_factor, max_force) for s in samples]
    k = int(np.argmin(margins))
    if margins[k] < 1.0:
        f = grip_forces(mass, law_mu, samples[k], safety_factor)
        squeeze = f.squeeze if max_force is None else min(f.squeeze, max_force)
        raise InfeasibleError(
            f"{name} ({mass * 1000:.0f} g) would slip in the grip at sample {k}: the law asks "
            f"{squeeze:.1f} N per finger for mu {law_mu:.3f}, but the contact's mu is "
            f"{true_mu:.3f}, so friction carries {2 * true_mu * squeeze:.2f} N of a "
            f"{f.shear:.2f} N load (give the grasp a lower 'friction' or more safety factor)"
        )
    return float(margins[k])
