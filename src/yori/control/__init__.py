"""Joint-torque control: PD baseline, inverse dynamics, impedance, MPC, the guarded 1 kHz loop.

Controllers implement :class:`Controller` (``compute(state, reference) -> JointCommand``);
:class:`ControlLoop` runs one on a :class:`~yori.hardware.backend.Backend` with the
:class:`SafetyGuard` every tick. Nothing here imports MuJoCo or OSQP at module level.
"""

from yori.control.controller import Controller
from yori.control.events import (
    ControlEvent,
    EventSink,
    FaultCode,
    FaultEvent,
    LoopEvent,
    LoopEventKind,
)
from yori.control.impedance import ArmImpedance, ImpedanceController
from yori.control.inverse_dynamics import InverseDynamicsController, TorsoSplit
from yori.control.loop import ControlLoop, LoopResult, LoopStatus, Recording
from yori.control.mpc import JerkMPCController, MPCBounds, MPCPlan, MPCWeights
from yori.control.pd import PDController
from yori.control.reference import Reference, ReferenceSource, TaskTarget, full_sampler
from yori.control.safety import SafetyGuard, SafetyLimits
from yori.control.task_inverse_dynamics import TaskSpaceInverseDynamicsController

__all__ = [
    "ArmImpedance",
    "ControlEvent",
    "ControlLoop",
    "Controller",
    "EventSink",
    "FaultCode",
    "FaultEvent",
    "ImpedanceController",
    "InverseDynamicsController",
    "JerkMPCController",
    "LoopEvent",
    "LoopEventKind",
    "LoopResult",
    "LoopStatus",
    "MPCBounds",
    "MPCPlan",
    "MPCWeights",
    "PDController",
    "Recording",
    "Reference",
    "ReferenceSource",
    "SafetyGuard",
    "SafetyLimits",
    "TaskSpaceInverseDynamicsController",
    "TaskTarget",
    "TorsoSplit",
    "full_sampler",
]
