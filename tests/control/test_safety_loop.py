"""The safety guard trips on each injected violation; the loop ends in damping with the reason."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from tests.control.helpers import start_q

from yori.control.controller import Controller
from yori.control.events import ControlEvent, FaultCode, FaultEvent, LoopEvent, LoopEventKind
from yori.control.inverse_dynamics import InverseDynamicsController
from yori.control.loop import ControlLoop, LoopStatus
from yori.control.reference import Reference
from yori.control.safety import SafetyGuard
from yori.hardware.backend import JointCommand, JointState
from yori.hardware.sim import MujocoBackend
from yori.robot.model import RobotModel

N = 11
MODEL = RobotModel.load()


class _Torque(Controller):
    """Gravity compensation plus a fixed extra torque (to drive joints into violations)."""

    name = "test_torque"

    def __init__(self, extra: np.ndarray) -> None:
        self.extra = extra

    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        return JointCommand.torque(MODEL.gravity(state.q) + self.extra)


def _one_hot(i: int, value: float) -> np.ndarray:
    v = np.zeros(N)
    v[i] = value
    return v


Setup = Callable[[MujocoBackend, SafetyGuard], None]


def _nothing(sim: MujocoBackend, guard: SafetyGuard) -> None:
    return None


CASES: list[tuple[FaultCode, Controller, Callable[[float], Reference], Setup]] = [
    # elbow driven past its upper limit (1.65 rad) with a tracking limit out of the way
    (
        FaultCode.POSITION_LIMIT,
        _Torque(_one_hot(3, 8.0)),
        lambda t: Reference.hold(start_q(), t),
        lambda sim, g: setattr(
            g,
            "limits",
            g.limits.__class__(
                **{**g.limits.__dict__, "tracking_error": 10.0, "velocity": np.full(N, 100.0)}
            ),
        ),
    ),
    (
        FaultCode.VELOCITY_LIMIT,
        _Torque(_one_hot(5, 1.0)),
        lambda t: Reference.hold(start_q(), t),
        lambda sim, g: setattr(
            g, "limits", g.limits.__class__(**{**g.limits.__dict__, "tracking_error": 10.0})
        ),
    ),
    (
        FaultCode.TORQUE_LIMIT,
        _Torque(_one_hot(1, 80.0)),
        lambda t: Reference.hold(start_q(), t),
        _nothing,
    ),
    (
        FaultCode.TRACKING_ERROR,
        InverseDynamicsController(MODEL),
        lambda t: Reference.hold(start_q() + _one_hot(2, min(t, 0.05) * 10.0), t),
        _nothing,
    ),
    (
        FaultCode.STALE_STATE,
        InverseDynamicsController(MODEL),
        lambda t: Reference.hold(start_q(), t),
        lambda sim, g: sim.inject_stale(10),
    ),
    (
        FaultCode.ESTOP,
        InverseDynamicsController(MODEL),
        lambda t: Reference.hold(start_q(), t),
        lambda sim, g: g.trigger_estop("operator"),
    ),
]


@pytest.mark.parametrize(
    ("code", "controller", "reference", "setup"), CASES, ids=[c[0].value for c in CASES]
)
def test_guard_trips_and_loop_ends_in_damping(
    code: FaultCode,
    controller: Controller,
    reference: Callable[[float], Reference],
    setup: Setup,
) -> None:
    events: list[ControlEvent] = []
    with MujocoBackend(q0=start_q()) as sim:
        guard = SafetyGuard.for_robot()
        setup(sim, guard)
        loop = ControlLoop(sim, guard, events=events.append, stop_duration=0.3)
        result = loop.run(controller, reference, duration=2.0)
        assert result.status is LoopStatus.FAULTED
        assert result.fault is not None and result.fault.code is code
        assert result.ticks < 2000
        assert sim.stopped is not None and code.value in sim.stopped
        # the robot ends in damping: the last applied torque is the damping law -kd dq
        before = sim.read_state()
        sim.write_command(JointCommand.torque(np.full(N, 3.0)))  # ignored: damping is latched
        kd = np.where(sim.description.effort_limit > 20.0, 5.0, 0.2)
        peak = sim.description.effort_limit
        np.testing.assert_allclose(sim.read_state().tau, np.clip(-kd * before.dq, -peak, peak))
        assert np.all(np.abs(before.dq) < 5.0)  # the damping stop is stable
    faults = [e for e in events if isinstance(e, FaultEvent)]
    kinds = [e.kind for e in events if isinstance(e, LoopEvent)]
    assert len(faults) == 1 and faults[0].reason
    assert kinds == [LoopEventKind.STARTED, LoopEventKind.FAULTED, LoopEventKind.STOPPED]


def test_backend_fault_trips() -> None:
    with MujocoBackend(q0=start_q()) as sim:
        bad = JointCommand.torque(np.full(N, np.nan))
        sim.write_command(bad)  # the sim reports a non-finite command as a backend fault
        result = ControlLoop(sim).run(
            InverseDynamicsController(MODEL), lambda t: Reference.hold(start_q(), t), 0.1
        )
    assert result.fault is not None and result.fault.code is FaultCode.BACKEND_FAULT


def test_clean_run_completes_with_events() -> None:
    events: list[ControlEvent] = []
    with MujocoBackend(q0=start_q()) as sim:
        result = ControlLoop(sim, events=events.append).run(
            InverseDynamicsController(MODEL), lambda t: Reference.hold(start_q(), t), 0.05
        )
    assert result.status is LoopStatus.COMPLETED and result.ticks == 50
    assert [e.kind for e in events if isinstance(e, LoopEvent)] == [
        LoopEventKind.STARTED,
        LoopEventKind.COMPLETED,
    ]


def test_realtime_pacing_counts_deadline_misses() -> None:
    """A fake clock that jumps 2 ms per reading makes every tick late."""
    now = [0.0]

    def clock() -> float:
        now[0] += 0.002
        return now[0]

    slept: list[float] = []
    with MujocoBackend(q0=start_q()) as sim:
        loop = ControlLoop(sim, realtime=True, clock=clock, sleep=slept.append)
        result = loop.run(
            InverseDynamicsController(MODEL), lambda t: Reference.hold(start_q(), t), 0.01
        )
    assert result.deadline_misses == 10 and not slept


def test_exception_in_controller_safe_stops() -> None:
    class Boom(Controller):
        def compute(self, state: JointState, reference: Reference) -> JointCommand:
            raise RuntimeError("boom")

    with MujocoBackend() as sim:
        with pytest.raises(RuntimeError):
            ControlLoop(sim).run(Boom(), lambda t: Reference.hold(np.zeros(N), t), 0.01)
        assert sim.stopped is not None


def test_the_fused_check_finds_what_the_checks_one_by_one_find() -> None:
    # states around every limit (and past it by an ulp), non-finite values, no command or
    # reference: check() must give the very finding of the former sequence of checks
    guard = SafetyGuard.for_robot()
    lim = guard.limits
    rng = np.random.default_rng(7)
    seen: set[FaultCode | None] = set()
    for k in range(4000):
        q = rng.uniform(lim.lower, lim.upper)
        dq = rng.uniform(-lim.velocity, lim.velocity) * 0.9
        tau = rng.uniform(-lim.torque, lim.torque) * 0.9
        ref = q + rng.uniform(-0.2, 0.2, N)
        i, kind = int(rng.integers(N)), int(rng.integers(9))
        edge = np.nextafter if rng.random() < 0.5 else (lambda x, _y: x)
        if kind == 1:
            q[i] = edge(lim.upper[i] + lim.position_margin, np.inf)
        elif kind == 2:
            q[i] = edge(lim.lower[i] - lim.position_margin, -np.inf)
        elif kind == 3:
            dq[i] = edge(lim.velocity[i], np.inf) * rng.choice([-1.0, 1.0])
        elif kind == 4:
            tau[i] = edge(lim.torque[i], np.inf) * rng.choice([-1.0, 1.0])
        elif kind == 5:
            ref[i] = q[i] + edge(lim.tracking_error, np.inf) * rng.choice([-1.0, 1.0])
        elif kind == 6:
            (q, dq, tau, ref)[int(rng.integers(4))][i] = rng.choice([np.nan, np.inf, -np.inf])
        state = JointState(k * 1e-3, q, dq, np.zeros(N))
        command = None if rng.random() < 0.1 else JointCommand.torque(tau)
        zeros = np.zeros(N)
        reference = None if rng.random() < 0.1 else Reference(k * 1e-3, ref, zeros, zeros)
        with np.errstate(invalid="ignore", over="ignore"):
            found = guard.check(state, command, reference)
            former = guard._violation(state, command, reference)
        assert found == former, (k, found, former)
        seen.add(None if found is None else found.code)
    assert {None, FaultCode.POSITION_LIMIT, FaultCode.VELOCITY_LIMIT} <= seen
    assert {FaultCode.TORQUE_LIMIT, FaultCode.TRACKING_ERROR, FaultCode.INVALID_STATE} <= seen
