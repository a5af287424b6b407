"""The one safety guard every tick runs through, for every backend (seed Fig. 3.5).

Checks, in this order: backend faults, E-stop, stale or invalid state, joint position,
velocity, commanded torque, tracking error. The first violation is returned as a
:class:`FaultEvent`; the control loop then switches to the damping stop.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.control.events import FaultCode, FaultEvent
from yori.control.gains import joint_gains
from yori.control.reference import Reference
from yori.hardware.backend import BackendFault, JointCommand, JointState
from yori.robot.description import RobotDescription, load_description

__all__ = ["SafetyGuard", "SafetyLimits"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SafetyLimits:
    """What the guard allows. Arrays are per joint in description order."""

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray
    torque: FloatArray
    tracking_error: float = 0.3
    """Largest |q_ref - q| of any joint, rad."""
    position_margin: float = 0.02
    """Slack beyond the joint limits before tripping, rad."""
    max_stale_ticks: int = 3
    """Consecutive ticks without a fresh state before tripping."""
    damping_gain: FloatArray | float = 5.0
    """kd of the damping stop per joint, N m s/rad (light joints need a small one at 1 kHz)."""

    @classmethod
    def from_description(
        cls,
        description: RobotDescription | None = None,
        *,
        velocity_scale: float = 1.0,
        torque_scale: float = 1.0,
        tracking_error: float = 0.3,
        max_stale_ticks: int = 3,
        damping_gain: float | None = None,
    ) -> SafetyLimits:
        """The robot's joint, velocity and peak-torque limits (optionally scaled).

        ``damping_gain`` None: 5 N m s/rad on the Panda joints, 0.2 on the Koala wrists.
        """
        d = description or load_description()
        kd = joint_gains(d, 5.0, 0.2) if damping_gain is None else damping_gain
        return cls(
            lower=d.lower,
            upper=d.upper,
            velocity=d.velocity_limit * velocity_scale,
            torque=d.effort_limit * torque_scale,
            tracking_error=tracking_error,
            max_stale_ticks=max_stale_ticks,
            damping_gain=kd,
        )


class SafetyGuard:
    """Stateful per-run checker. :meth:`trigger_estop` may be called from any thread."""

    def __init__(self, limits: SafetyLimits, joint_names: tuple[str, ...]) -> None:
        self.limits = limits
        self.joint_names = joint_names
        self._estop = threading.Event()
        self._estop_reason = ""
        self._stale = 0
        self._last_t: float | None = None
        self._low = limits.lower - limits.position_margin
        self._rows = np.empty((5, len(joint_names)))
        """Scratch for :meth:`_clear`'s five checks, one row each."""

    @classmethod
    def for_robot(
        cls,
        description: RobotDescription | None = None,
        *,
        velocity_scale: float = 1.0,
        torque_scale: float = 1.0,
        tracking_error: float = 0.3,
        max_stale_ticks: int = 3,
    ) -> SafetyGuard:
        """A guard with the robot's limits (see :meth:`SafetyLimits.from_description`)."""
        d = description or load_description()
        limits = SafetyLimits.from_description(
            d,
            velocity_scale=velocity_scale,
            torque_scale=torque_scale,
            tracking_error=tracking_error,
            max_stale_ticks=max_stale_ticks,
        )
        return cls(limits, d.joint_names)

    def reset(self) -> None:
        """Clear the stale counter (not the E-stop: that needs :meth:`clear_estop`)."""
        self._stale = 0
        self._last_t = None

    def trigger_estop(self, reason: str = "E-stop pressed") -> None:
        self._estop_reason = reason
        self._estop.set()

    def clear_estop(self) -> None:
        self._estop.clear()

    @property
    def estopped(self) -> bool:
        return self._estop.is_set()

    def _joint_fault(
        self, t: float, code: FaultCode, values: FloatArray, limits: FloatArray, what: str
    ) -> FaultEvent:
        i = int(np.argmax(np.abs(values) - limits))
        name = self.joint_names[i]
        return FaultEvent(
            t=t,
            code=code,
            reason=f"{what} of {name} is {values[i]:.4g}, limit {limits[i]:.4g}",
            joint=name,
            value=float(values[i]),
            limit=float(limits[i]),
        )

    def check(
        self,
        state: JointState,
        command: JointCommand | None,
        reference: Reference | None,
        backend_faults: list[BackendFault] | None = None,
    ) -> FaultEvent | None:
        """The first violation at this tick, or None."""
        lim, t = self.limits, state.t
        if backend_faults:
            f = backend_faults[0]
            return FaultEvent(t, FaultCode.BACKEND_FAULT, f"backend: {f.reason}", joint=f.joint)
        if self._estop.is_set():
            return FaultEvent(t, FaultCode.ESTOP, self._estop_reason or "E-stop")
        fresh = state.fresh and (self._last_t is None or state.t > self._last_t)
        self._stale = 0 if fresh else self._stale + 1
        self._last_t = state.t if fresh else self._last_t
        if self._stale > lim.max_stale_ticks:
            return FaultEvent(
                t,
                FaultCode.STALE_STATE,
                f"no fresh joint state for {self._stale} ticks (limit {lim.max_stale_ticks})",
                value=float(self._stale),
                limit=float(lim.max_stale_ticks),
            )
        if self._clear(state, command, reference):
            return None
        return self._violation(state, command, reference)

    def _clear(
        self, state: JointState, command: JointCommand | None, reference: Reference | None
    ) -> bool:
        """Whether every check of :meth:`_violation` passes, in a dozen array operations (the
        usual tick, 1000 times a second). Each row is one check as a difference that is
        positive exactly where that check trips (``a > b`` iff ``a - b > 0`` for finite
        floats; the position rows are the very differences :meth:`_violation` takes); a value
        that is not finite makes a row infinite or NaN, and the maximum then is not <= 0. The
        state rows come first, so the command and the error are only computed from a finite
        state (as :meth:`_violation` does)."""
        lim, rows, q = self.limits, self._rows, state.q
        np.subtract(self._low, q, out=rows[0])
        np.subtract(q, lim.upper, out=rows[1])
        rows[1] -= lim.position_margin
        np.abs(state.dq, out=rows[2])
        rows[2] -= lim.velocity
        if not rows[:3].max() <= 0.0:
            return False
        if command is None:
            rows[3] = -np.inf
        else:
            np.abs(command.effort(q, state.dq), out=rows[3])
            rows[3] -= lim.torque
        if reference is None:
            rows[4] = -np.inf
        else:
            np.subtract(reference.q, q, out=rows[4])
            np.abs(rows[4], out=rows[4])
            rows[4] -= lim.tracking_error
        return bool(rows[3:].max() <= 0.0)

    def _violation(
        self, state: JointState, command: JointCommand | None, reference: Reference | None
    ) -> FaultEvent | None:
        """The first of the state, command and reference checks that trips, or None."""
        lim, t = self.limits, state.t
        if not (np.isfinite(state.q).all() and np.isfinite(state.dq).all()):
            return FaultEvent(t, FaultCode.INVALID_STATE, "joint state is not finite")
        over = np.maximum(self._low - state.q, 0.0)
        over += np.maximum(state.q - lim.upper - lim.position_margin, 0.0)
        if (over > 0.0).any():
            i = int(np.argmax(over))
            name = self.joint_names[i]
            bound = lim.lower[i] if state.q[i] < lim.lower[i] else lim.upper[i]
            return FaultEvent(
                t,
                FaultCode.POSITION_LIMIT,
                f"position of {name} is {state.q[i]:.4g} rad, outside "
                f"[{lim.lower[i]:.4g}, {lim.upper[i]:.4g}]",
                joint=name,
                value=float(state.q[i]),
                limit=float(bound),
            )
        if (np.abs(state.dq) > lim.velocity).any():
            return self._joint_fault(
                t, FaultCode.VELOCITY_LIMIT, state.dq, lim.velocity, "velocity"
            )
        if command is not None:
            tau = command.effort(state.q, state.dq)
            if not np.isfinite(tau).all():
                return FaultEvent(t, FaultCode.TORQUE_LIMIT, "commanded torque is not finite")
            if (np.abs(tau) > lim.torque).any():
                return self._joint_fault(t, FaultCode.TORQUE_LIMIT, tau, lim.torque, "torque")
        if reference is not None:
            err = reference.q - state.q
            if (np.abs(err) > lim.tracking_error).any():
                track = np.full(err.size, lim.tracking_error)
                return self._joint_fault(t, FaultCode.TRACKING_ERROR, err, track, "tracking error")
        return None
