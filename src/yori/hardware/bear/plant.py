"""A tiny physics stand-in for tests: independent rigid joints, no gravity, exact integration.

The BEAR emulator drives any :class:`~yori.hardware.backend.Backend` with torque commands;
this one needs no MuJoCo. Each joint is ``I ddq = tau`` with ``tau`` held constant over a
period, integrated exactly::

    dq' = dq + tau / I * dt,    q' = q + dq * dt + tau / (2 I) * dt^2
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from yori.hardware.backend import Backend, FloatArray, JointCommand, JointState

__all__ = ["RigidJointPlant"]


class RigidJointPlant(Backend):
    """Independent joints with inertia ``inertia`` (kg m^2), frictionless and gravity-free."""

    def __init__(
        self,
        joint_names: Sequence[str],
        inertia: float | Sequence[float] = 0.05,
        dt: float = 0.001,
        q0: Sequence[float] | None = None,
    ) -> None:
        self.joint_names = tuple(joint_names)
        self.dt = float(dt)
        self.inertia = np.broadcast_to(np.asarray(inertia, dtype=float), (self.n,)).copy()
        self._q0 = np.zeros(self.n) if q0 is None else np.asarray(q0, dtype=float).copy()
        self._connected = False
        self.stop_reasons: list[str] = []

    def connect(self) -> None:
        self.t = 0.0
        self.q: FloatArray = self._q0.copy()
        self.dq: FloatArray = np.zeros(self.n)
        self.tau: FloatArray = np.zeros(self.n)
        self._connected = True

    def read_state(self) -> JointState:
        return JointState(self.t, self.q.copy(), self.dq.copy(), self.tau.copy())

    def write_command(self, command: JointCommand) -> None:
        tau = command.effort(self.q, self.dq)
        acc = tau / self.inertia
        self.q = self.q + self.dq * self.dt + 0.5 * acc * self.dt**2
        self.dq = self.dq + acc * self.dt
        self.tau = tau
        self.t += self.dt

    def safe_stop(self, reason: str) -> None:
        self.stop_reasons.append(reason)

    def close(self) -> None:
        self._connected = False
