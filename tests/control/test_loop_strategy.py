"""``ControlLoop.drive``: a run's own strategy around read -> compute -> guard -> write."""

from __future__ import annotations

from typing import Any

import numpy as np
from tests.control.helpers import start_q

from yori.control.events import FaultEvent
from yori.control.inverse_dynamics import InverseDynamicsController
from yori.control.loop import ControlLoop, LoopStatus
from yori.control.reference import Reference
from yori.control.safety import SafetyGuard
from yori.hardware.backend import JointCommand, JointState
from yori.hardware.sim import MujocoBackend
from yori.robot.model import RobotModel

MODEL = RobotModel.load()


class _Hold:
    """Holds the start pose; skips ``skip`` ticks after tick 10, asks to stop at ``stop_at``."""

    name = "hold"

    def __init__(self, stop_at: float | None, done_at: int | None = None, skip: int = 0) -> None:
        self.ctrl = InverseDynamicsController(MODEL)
        self.stop_at, self.done_at, self.skip = stop_at, done_at, skip
        self.seen: list[int] = []
        self.vetted: list[FaultEvent | None] = []

    def reference(self, k: int, t: float, state: JointState) -> Reference:
        self.seen.append(k)
        return Reference.hold(start_q(), t)

    def command(self, state: JointState, reference: Reference) -> JointCommand:
        return self.ctrl.compute(state, reference)

    def vet(self, t: float, fault: FaultEvent | None, backend_faults: list[Any]) -> bool:
        self.vetted.append(fault)
        return self.stop_at is not None and t >= self.stop_at - 1e-9

    def written(self, k: int, t: float, state: JointState, command: JointCommand) -> bool:
        return self.done_at is not None and k >= self.done_at

    def next_tick(self, k: int) -> int:
        return k + self.skip if k == 10 else k


def test_a_strategy_skips_ticks_and_ends_the_run() -> None:
    with MujocoBackend(q0=start_q()) as sim:
        strategy = _Hold(stop_at=None, done_at=50, skip=20)
        result = ControlLoop(sim, SafetyGuard.for_robot()).drive(strategy)
        q_end = sim.read_state().q
    assert result.status is LoopStatus.COMPLETED
    assert strategy.seen[:11] == list(range(11)) and strategy.seen[11] == 31  # 20 skipped
    assert strategy.seen[-1] == 50 and len(strategy.seen) == 31
    assert result.ticks == 51
    assert all(f is None for f in strategy.vetted)  # the guard found nothing while holding
    assert float(np.max(np.abs(q_end - start_q()))) < 1e-3


def test_a_strategy_stop_is_not_a_fault_and_leaves_the_stop_to_the_run() -> None:
    reasons: list[str] = []
    with MujocoBackend(q0=start_q()) as sim:
        real_stop = sim.safe_stop
        sim.safe_stop = lambda reason: (reasons.append(reason), real_stop(reason))[1]  # type: ignore[method-assign]
        loop = ControlLoop(sim, SafetyGuard.for_robot())
        result = loop.drive(_Hold(stop_at=0.03), stop_on_fault=False)
        assert result.status is LoopStatus.STOPPED and result.fault is None
        assert result.ticks == 30  # stopped before tick 30's write
        assert reasons == []  # no damping stop of its own: the run decides
        loop.damping_stop("run wound down", ticks=5)
        assert reasons == ["run wound down"]


def test_a_guard_finding_damping_stops_by_default() -> None:
    reasons: list[str] = []
    guard = SafetyGuard.for_robot()
    with MujocoBackend(q0=start_q()) as sim:
        real_stop = sim.safe_stop
        sim.safe_stop = lambda reason: (reasons.append(reason), real_stop(reason))[1]  # type: ignore[method-assign]
        strategy = _Hold(stop_at=None, done_at=100)
        guard.trigger_estop()
        result = ControlLoop(sim, guard).drive(strategy)
        assert len(reasons) == 1 and reasons[0].startswith("estop")
    assert result.status is LoopStatus.FAULTED and result.ticks == 0
    assert result.fault is not None and strategy.vetted == [result.fault]
