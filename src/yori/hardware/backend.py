"""The one seam between control and the world: :class:`Backend`.

A tick of the 1 kHz control loop is::

    state = backend.read_state()        # newest measured state
    command = controller(state, ...)    # pure
    backend.write_command(command)      # ends the tick

In simulation ``write_command`` applies the command and advances the physics by one control
period (so a run is deterministic and as fast as the CPU allows); on hardware it sends the
command frames and the replies become the next ``read_state``.

Commands carry what a BEAR in mode 3 (direct force) accepts: a torque feed-forward plus optional
position/velocity targets and PD gains, all per joint, so the same command drives MuJoCo and
the actuators. The torque a joint receives is::

    tau = tau_ff + kp * (q_target - q) + kd * (dq_target - dq)

with missing targets/gains meaning zero. Joint order is the robot description's order
(waist, left 1-5, right 1-5 = BEAR ids 1..11).
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "Backend",
    "BackendFault",
    "FrictionGrip",
    "JointCommand",
    "JointState",
    "SimulatedCell",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class JointState:
    """Measured state of all joints at time ``t`` (seconds since connect)."""

    t: float
    q: FloatArray
    dq: FloatArray
    tau: FloatArray
    """Measured (hardware: iq * K_T) or applied (simulation) joint torque, N m."""
    temperature: FloatArray | None = None
    """Winding temperature per joint in degC where the backend measures it."""
    fresh: bool = True
    """False when this state was not refreshed this tick (a missing reply)."""

    def at(self, t: float) -> JointState:
        """This state stamped ``t``: ``dataclasses.replace(self, t=t)`` field for field, without
        its walk over the fields (the executor stamps every logged tick)."""
        return JointState(t, self.q, self.dq, self.tau, self.temperature, self.fresh)


@dataclass(frozen=True)
class JointCommand:
    """A mode-3 style joint command for every joint (see module docstring)."""

    tau_ff: FloatArray
    q: FloatArray | None = None
    dq: FloatArray | None = None
    kp: FloatArray | None = None
    kd: FloatArray | None = None

    @classmethod
    def torque(cls, tau: FloatArray) -> JointCommand:
        """Pure torque command (BEAR mode 0 semantics)."""
        return cls(tau_ff=np.asarray(tau, dtype=float))

    @classmethod
    def damping(cls, n: int, kd: float | FloatArray) -> JointCommand:
        """The safe-stop command: zero torque, zero velocity target, damping gain ``kd``."""
        return cls(
            tau_ff=np.zeros(n),
            dq=np.zeros(n),
            kd=np.broadcast_to(np.asarray(kd, dtype=float), (n,)).copy(),
        )

    def effort(self, q: FloatArray, dq: FloatArray) -> FloatArray:
        """The joint torque this command asks for at state (q, dq)."""
        tau = np.array(self.tau_ff, dtype=float, copy=True)
        if self.kp is not None and self.q is not None:
            tau += self.kp * (self.q - q)
        if self.kd is not None:
            target = self.dq if self.dq is not None else 0.0
            tau += self.kd * (target - dq)
        return tau


@dataclass(frozen=True)
class BackendFault:
    """A fault a backend detected (hardware error bits, lost replies, ...)."""

    joint: str | None
    reason: str
    code: str = "fault"
    details: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class FrictionGrip:
    """How a two-finger grip holds a latched object: by friction, not rigidly.

    A simulation holds the object only while the load in the finger faces stays within
    ``2 mu_true force`` (``mu_true``: the object's contact coefficient in the simulation);
    ``law_mu`` is the coefficient the grasp's force law assumed (reported when it slips)."""

    force: float
    """Squeeze per finger, N."""
    law_mu: float

    @classmethod
    def from_args(cls, args: Any) -> FrictionGrip | None:
        """The grip an attach action asks for (``grip_force`` and ``grip_friction`` in its
        arguments, as the ``grasp`` skill writes them), or None for a rigid latch."""
        if "grip_force" not in args:
            return None
        return cls(float(args["grip_force"]), float(args["grip_friction"]))


class SimulatedCell(abc.ABC):
    """What only a simulation of the cell can do: see every free body (tools, objects, food),
    latch and free them, throw one, tell whether everything is at rest.

    Hardware has no such view (it would need perception): its backend declares none
    (:meth:`Backend.cell` is None). The MuJoCo backend is one; an emulated BEAR backend on a
    MuJoCo plant offers its plant's.
    """

    @property
    @abc.abstractmethod
    def objects(self) -> tuple[str, ...]:
        """Names of the free bodies (what the arms can hold)."""

    @abc.abstractmethod
    def object_pose(self, name: str) -> FloatArray:
        """World pose (4x4) of body ``name``."""

    def object_poses(self, names: Sequence[str]) -> FloatArray:
        """World poses (k x 4 x 4) of the bodies ``names`` (a simulation reads them at once)."""
        return np.array([self.object_pose(name) for name in names], dtype=float).reshape(
            len(names), 4, 4
        )

    @abc.abstractmethod
    def object_centre(self, name: str) -> FloatArray:
        """World position of body ``name``'s centre of mass."""

    @abc.abstractmethod
    def held(self, arm: str) -> str | None:
        """The body ``arm`` has latched, if any."""

    @abc.abstractmethod
    def attach(self, arm: str, name: str, grip: FrictionGrip | None = None) -> None:
        """Latch body ``name`` to ``arm``'s tool point where it is now: rigidly (the tool
        changer), or held by friction only while ``grip`` can."""

    @abc.abstractmethod
    def detach(self, arm: str) -> None:
        """Free what ``arm`` holds."""

    @abc.abstractmethod
    def throw(self, name: str, position: ArrayLike, velocity: ArrayLike) -> None:
        """Put free body ``name`` at ``position`` (upright) flying at ``velocity`` (world)."""

    @abc.abstractmethod
    def at_rest(self, velocity: float) -> bool:
        """Whether every degree of freedom moves slower than ``velocity``."""

    @property
    @abc.abstractmethod
    def model(self) -> Any:
        """The ``mujoco.MjModel`` (for renderers)."""

    @property
    @abc.abstractmethod
    def data(self) -> Any:
        """The ``mujoco.MjData`` (for renderers)."""


class Backend(abc.ABC):
    """Where joint commands go and joint states come from (MuJoCo, BEAR bus, ...).

    Construction is cheap and does no I/O; :meth:`connect` acquires the resource. Backends are
    context managers: leaving the block calls :meth:`safe_stop` (if connected) and :meth:`close`.
    """

    #: Joint names in command/state order.
    joint_names: tuple[str, ...]
    #: Control period in seconds (1 ms for the 1 kHz loop).
    dt: float

    @abc.abstractmethod
    def connect(self) -> None:
        """Acquire the simulation or the hardware; after this, read_state works."""

    @abc.abstractmethod
    def read_state(self) -> JointState:
        """The newest measured joint state."""

    @abc.abstractmethod
    def write_command(self, command: JointCommand) -> None:
        """Send one command; ends the control tick (simulation: steps the physics)."""

    @abc.abstractmethod
    def safe_stop(self, reason: str) -> None:
        """Bring every joint to the safe state: damping, then torque off where supported."""

    @abc.abstractmethod
    def close(self) -> None:
        """Release the resource. Idempotent."""

    @property
    def simulated(self) -> bool:
        """Whether the robot itself is simulated (idle waits may then be fast-forwarded)."""
        return False

    #: Largest joint speed (rad/s) of a cell at rest, where the backend's own resolution sets
    #: it (None: the executor's default).
    rest_velocity: float | None = None

    def faults(self) -> list[BackendFault]:
        """Faults detected since the last call (and clears them). Default: none."""
        return []

    def cell(self) -> SimulatedCell | None:
        """The simulated cell behind this backend, if any. Default: none (hardware)."""
        return None

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joint_names)

    def __enter__(self) -> Backend:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        try:
            self.safe_stop("backend context closed")
        finally:
            self.close()
