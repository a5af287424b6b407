"""The torques a pressing segment adds to both arms, for the dynamic level.

A compliant segment with a ``press_force`` (the squeegee on the pan) has the executor feed a
downward force ``F`` forward at the pressing arm's tool point (:mod:`yori.engine.runtime.command`):
that arm's commanded torque gains ``J_tcp^T [0, 0, -F]``. What it presses on takes ``F``
downwards at that point; when an arm holds it (``ControlMode.against``) that arm must hold
against it, and its torque gains ``J_p^T [0, 0, F]``, with ``J_p`` the Jacobian of the holding
arm's chain at the contact point ``p`` (its tool point's, shifted: ``v_p = v_o - [p - o]x w``).
The waist sees both forces at the same point, which cancel there, so only the arms' joints
change. Planned torques plus these are what the guard will compare with its limits.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.robot.model import RobotModel

__all__ = ["press_torques"]

FloatArray = NDArray[np.float64]


def _skew(v: FloatArray) -> FloatArray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def press_torques(
    model: RobotModel, full_q: FloatArray, joint_names: tuple[str, ...], modes: Mapping[str, Any]
) -> FloatArray | None:
    """(N, len(joint_names)) torques the presses of ``modes`` add along the configurations
    ``full_q`` (N, model.nq), or None when no arm presses."""
    pressing = [(arm, m) for arm, m in modes.items() if float(getattr(m, "press_force", 0.0)) > 0]
    if not pressing:
        return None
    desc = model.description
    column = {name: i for i, name in enumerate(joint_names)}
    out = np.zeros((full_q.shape[0], len(joint_names)))
    for arm, mode in pressing:
        force = np.array([0.0, 0.0, float(mode.press_force) + float(mode.preload)])
        chains = [(arm, -force)]
        if mode.against is not None and mode.against != arm:
            chains.append((mode.against, force))
        for k, q in enumerate(full_q):
            p = model.fk(q, f"{arm}_tcp")[:3, 3]
            for chain, f in chains:
                J = model.jacobian(q, f"{chain}_tcp")
                o = model.fk(q, f"{chain}_tcp")[:3, 3]
                Jp = J[:3] - _skew(p - o) @ J[3:]
                tau = Jp.T @ f
                for j in desc.chain_indices(chain)[1:]:  # the arm's joints (not the waist)
                    name = desc.joint_names[j]
                    if name in column:
                        out[k, column[name]] += tau[j]
    return out
