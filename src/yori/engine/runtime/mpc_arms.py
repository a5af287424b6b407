"""The MPC on the arms whose segment asks for it (``ControlMode.mpc``, ``controller: mpc``).

Each such segment gets its own :class:`~yori.control.mpc.JerkMPCController` on the loaded
model (what the arm carries), built when the mode appears: its horizon looks ahead along the
segment's trajectory (``ControlMode.preview``, time from the segment's start, which is the
tick the mode appeared), and the joints of other arms are held at this tick's reference over
the horizon. The MPC's torques replace inverse dynamics' on that arm's joints; the waist
keeps the stiff law's torque (its split between the arms). What the MPC did is kept per arm
(:class:`MPCUse`) for the run's report: ticks, solves, solve times, the largest joint error.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from yori.control.mpc import JerkMPCController
from yori.control.reference import Reference, full_sampler
from yori.robot.model import RobotModel
from yori.skills.base import ControlKind, ControlMode

if TYPE_CHECKING:
    from yori.skills.context import Runtime

__all__ = ["MPCArms", "MPCUse"]

FloatArray = NDArray[np.float64]


@dataclass
class MPCUse:
    """What the MPC did on one arm over a run."""

    ticks: int = 0
    segments: int = 0
    solve_s: list[float] = field(default_factory=list)
    bounded: int = 0
    """Solves that needed the bounded QP (OSQP): a bound was active."""
    failed: int = 0
    max_error: float = 0.0
    """Largest |q_plan - q| (rad) over the arm's joints while the MPC controlled them."""

    def summary(self) -> dict[str, Any]:
        ms = np.array(self.solve_s) * 1e3
        return {
            "ticks": self.ticks,
            "segments": self.segments,
            "solves": int(ms.size),
            "bounded_solves": self.bounded,
            "failed_solves": self.failed,
            "median_solve_ms": float(np.median(ms)) if ms.size else 0.0,
            "max_solve_ms": float(ms.max()) if ms.size else 0.0,
            "max_joint_error_rad": self.max_error,
        }


class MPCArms:
    """The MPC controllers of the arms in ``mpc`` mode (module docstring)."""

    def __init__(self, arm_joints: Mapping[str, list[int]]) -> None:
        self.arm_joints = arm_joints
        self._active: dict[str, tuple[ControlMode, RobotModel, JerkMPCController, float]] = {}
        self._now: Reference | None = None
        self.use: dict[str, MPCUse] = {}

    def apply(self, rt: Runtime, model: RobotModel, ref: Reference, tau: FloatArray) -> None:
        """Overwrite ``tau`` on the joints of every arm in ``mpc`` mode with the MPC's torque."""
        self._now = ref
        for arm, mode in rt.modes.items():
            if mode.kind != ControlKind.MPC or mode.preview is None:
                self._active.pop(arm, None)
                continue
            mpc = self._controller(rt, arm, mode, model)
            solves = len(mpc.solve_times)
            out = mpc.compute(rt.state, ref).tau_ff
            idx = self.arm_joints[arm]
            tau[idx] = out[idx]
            use = self.use[arm]
            use.ticks += 1
            if len(mpc.solve_times) > solves:
                use.solve_s.append(mpc.solve_times[-1])
                use.bounded += not mpc.last_status.startswith("solved (no bound")
                use.failed += not mpc.last_status.startswith("solved")
            err = float(np.max(np.abs(ref.q[idx] - rt.state.q[idx])))
            use.max_error = max(use.max_error, err)

    def _controller(
        self, rt: Runtime, arm: str, mode: ControlMode, model: RobotModel
    ) -> JerkMPCController:
        active = self._active.get(arm)
        if active is not None and active[0] is mode and active[1] is model:
            return active[2]
        assert mode.preview is not None
        preview = full_sampler(mode.preview, model.joint_names)
        idx = self.arm_joints[arm]
        new_segment = active is None or active[0] is not mode
        t0 = rt.t if new_segment or active is None else active[3]  # a new load: same segment

        def sample(t: float) -> Reference:
            now = self._now
            ahead = preview(t - t0)
            if now is None:
                return ahead
            q, dq, ddq = now.q.copy(), np.zeros(now.q.size), np.zeros(now.q.size)
            q[idx], dq[idx], ddq[idx] = ahead.q[idx], ahead.dq[idx], ahead.ddq[idx]
            return Reference(t, q, dq, ddq)

        mpc = JerkMPCController(model, sample, control_dt=rt.backend.dt)
        self._active[arm] = (mode, model, mpc, t0)
        use = self.use.setdefault(arm, MPCUse())
        use.segments += new_segment
        return mpc
