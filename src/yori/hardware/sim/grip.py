"""A friction-limited hold in MuJoCo: the weld that latches a gripped object, judged every step.

A grasped object (not a tool-changer tool) is held by the latch's weld equality as before, but
after every physics step :func:`watch` reads the weld's constraint force (MuJoCo's
``efc_force`` rows of that equality: the force the hold exerts on the object, world frame) and
splits it against the gripper: the fingers close along the tool point's y axis, so the part of
the load across that axis lies in the finger faces and only friction carries it, up to
``2 mu F`` (two fingers, squeeze ``F`` each, ``mu`` the object's contact coefficient in the
scene: its geoms' sliding friction, which wins every contact by priority). While the load stays
above that for more than :data:`SLIP_DEBOUNCE_S`, the grip has let go: the backend frees the
body (it slips out and falls) and records a :class:`Slip`.

Assumptions (docs/learning.md): the squeeze is the constant the grasp law commanded at the
grasp; the torque the weld transmits is not judged (pads of finite area resist it); a load along
the closing axis is carried by the dominant finger's normal force, not by friction.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from yori._optional import require

__all__ = ["SLIP_DEBOUNCE_S", "GripWatch", "Slip", "watch", "weld_force"]

SLIP_DEBOUNCE_S = 0.02
"""How long the load may exceed the friction capacity before the object is let go, s (a
one-step spike of the soft weld's force is not a slip)."""


@dataclass(frozen=True)
class Slip:
    """An object the friction grip could not hold."""

    t: float
    arm: str
    body: str
    load: float
    """Peak load in the finger faces over the debounce window, N."""
    capacity: float
    """2 mu_true F, N."""
    force: float
    true_mu: float
    law_mu: float


@dataclass
class GripWatch:
    """One friction-held object: its weld, the squeeze, the coefficients, the time over."""

    arm: str
    body: str
    eq: int
    force: float
    true_mu: float
    law_mu: float
    over: int = 0
    peak: float = 0.0

    @property
    def capacity(self) -> float:
        return 2.0 * self.true_mu * self.force


def body_friction(model: Any, body: int) -> float:
    """The object's contact coefficient: the largest sliding friction of its collision geoms."""
    geoms = [
        g
        for g in range(model.ngeom)
        if int(model.geom_bodyid[g]) == body
        and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]
    return max((float(model.geom_friction[g, 0]) for g in geoms), default=0.0)


def weld_force(data: Any, eq: int) -> np.ndarray:
    """World-frame force (N) of weld equality ``eq`` from the last step's constraint solve."""
    mujoco = require("mujoco")
    n = int(data.nefc)
    rows = np.flatnonzero(
        (data.efc_type[:n] == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (data.efc_id[:n] == eq)
    )
    if rows.size < 3:
        return np.zeros(3)
    return np.asarray(data.efc_force[rows[:3]], dtype=float)


def watch(g: GripWatch, data: Any, tcp_rotation: np.ndarray, debounce_ticks: int) -> Slip | None:
    """Judge one step of ``g`` (module docstring); a :class:`Slip` once it let go."""
    f = weld_force(data, g.eq)
    closing = np.asarray(tcp_rotation, dtype=float)[:, 1]
    face = float(np.linalg.norm(f - float(f @ closing) * closing))
    if face <= g.capacity:
        g.over, g.peak = 0, 0.0
        return None
    g.over += 1
    g.peak = max(g.peak, face)
    if g.over < debounce_ticks:
        return None
    return Slip(float(data.time), g.arm, g.body, g.peak, g.capacity, g.force, g.true_mu, g.law_mu)
