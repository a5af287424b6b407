"""Bumpless transfer when an arm goes from compliant to stiff control.

A compliant arm gives way by design (a toss, a press, a catch), so when its next segment is
stiff the planned reference can be centimetres from where the arm is: inverse dynamics would
answer that step with ``M kp e`` -- 200 N m on a shoulder for 0.1 rad. Instead the reference
the stiff controller tracks starts where the arm is and joins the plan along a minimum-jerk
blend of :data:`HANDOVER_S` seconds (from the arm's position and velocity, at rest on the
plan at its end).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from yori.control.reference import Reference

if TYPE_CHECKING:
    from yori.skills.context import Runtime

__all__ = ["HANDOVER_S", "Handover"]

FloatArray = NDArray[np.float64]
HANDOVER_S = 0.4
"""How long (s) a stiff arm takes to rejoin its plan after a compliant segment."""


class Handover:
    """Tracks each arm's control mode and blends the reference after compliant -> stiff."""

    def __init__(self, arm_joints: Mapping[str, list[int]], duration: float = HANDOVER_S) -> None:
        self.arm_joints = arm_joints
        self.duration = duration
        self._modes: dict[str, str] = {}
        self._blends: dict[str, tuple[float, FloatArray]] = {}
        """arm -> (start time, [position offset; velocity offset]) of a running blend."""

    def reference(self, rt: Runtime) -> Reference:
        """The reference the controllers track this tick (the plan's, blended where an arm has
        just turned stiff)."""
        for arm, mode in rt.modes.items():
            if self._modes.get(arm) == "compliant" and mode.kind == "stiff":
                offset = np.zeros((2, rt.q_ref.size))
                idx = self.arm_joints[arm]
                offset[0, idx] = rt.state.q[idx] - rt.q_ref[idx]
                offset[1, idx] = rt.state.dq[idx] - rt.dq_ref[idx]
                self._blends[arm] = (rt.t, offset)
            self._modes[arm] = mode.kind
        if not self._blends:
            return Reference(rt.t, rt.q_ref, rt.dq_ref, rt.ddq_ref)
        q, dq, ddq = rt.q_ref.copy(), rt.dq_ref.copy(), rt.ddq_ref.copy()
        T = self.duration
        for arm, (t0, offset) in list(self._blends.items()):
            s = (rt.t - t0) / T
            if s >= 1.0 or rt.modes.get(arm) is None or rt.modes[arm].kind != "stiff":
                del self._blends[arm]
                continue
            e0, v0 = offset[0], offset[1] * T
            # quintic Hermite: starts at the offset and its velocity, ends at rest on the plan
            h0 = 1 - 10 * s**3 + 15 * s**4 - 6 * s**5
            h1 = s - 6 * s**3 + 8 * s**4 - 3 * s**5
            dh0, dh1 = -30 * s**2 + 60 * s**3 - 30 * s**4, 1 - 18 * s**2 + 32 * s**3 - 15 * s**4
            ddh0, ddh1 = -60 * s + 180 * s**2 - 120 * s**3, -36 * s + 96 * s**2 - 60 * s**3
            q += e0 * h0 + v0 * h1
            dq += (e0 * dh0 + v0 * dh1) / T
            ddq += (e0 * ddh0 + v0 * ddh1) / T**2
        return Reference(rt.t, q, dq, ddq)
