"""Where a run's records go: :class:`LogSink`, what the executor writes to.

The MCAP writer (:class:`yori.telemetry.writer.RunLog`) and the physics level's in-memory
recorder (:class:`yori.engine.validation.physics_probe.Recorder`) both satisfy it, so the
physics dry run sees exactly what a logged run records. A method that returns ``bool`` says
whether the record was kept (a sink downsamples at its own rates); ``records_motion`` says
whether it keeps the motion channels at all.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from yori.hardware.backend import BackendFault, JointCommand, JointState

__all__ = ["LogSink"]


@runtime_checkable
class LogSink(Protocol):
    """The records of a run (joint states and commands at 1 kHz, poses, events, faults)."""

    records_motion: bool
    """False for a sink that keeps no joint states, commands or poses (the physics level's
    recorder): the executor then does not compute them, 1000 times a simulated second."""

    def joint_state(self, state: JointState) -> bool: ...

    def joint_command(
        self, t: float, command: JointCommand, applied: ArrayLike | None = None
    ) -> bool: ...

    def tool_pose(self, arm: str, t: float, T: ArrayLike, frame_id: str = "body") -> bool: ...

    def object_pose(self, name: str, t: float, T: ArrayLike, frame_id: str = "world") -> bool: ...

    def event(self, kind: Any, t: float | None = None, **fields: Any) -> None: ...

    def fault(self, t: float, fault: BackendFault, *, as_event: bool = True) -> None: ...

    def appliance(
        self, t: float, appliance: str, type_name: str, status: Mapping[str, Any]
    ) -> bool: ...
