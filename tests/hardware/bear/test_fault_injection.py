"""Fault injection on the synchronous emulated bus: every fault ends in damping within a bound.

Each test injects one fault, runs the 1 kHz cycle, and checks (a) the firmware of the bus is in
torque_enable = 3 (damping) within the stated number of ticks, (b) the fault code and a reason
naming the joint are in the driver's fault log and in the log output.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np
import pytest

from yori.hardware.bear.driver import BusStatus
from yori.hardware.bear.emulator_bus import FaultInjector
from yori.hardware.bear.faults import BearStartupError, FaultCode, FaultLimits
from yori.hardware.bear.firmware import BearFirmware
from yori.hardware.bear.registers import ErrorBit, TorqueEnable

from .conftest import Rig, make_rig, nodes


def run_until_damping(
    rig: Rig,
    max_ticks: int,
    command: Callable[[int], tuple[float, float, float, float]] | None = None,
    reachable: Callable[[BearFirmware], bool] = lambda fw: True,
) -> int:
    """Cycles until every (reachable) node is damping; returns the number of ticks it took."""
    n = len(rig.driver.nodes)
    for k in range(1, max_ticks + 1):
        tau, q, kp, kd = command(k) if command else (0.0, 0.0, 20.0, 1.0)
        z = np.zeros(n)
        rig.driver.cycle(np.full(n, tau), np.full(n, q), z, np.full(n, kp), np.full(n, kd))
        fws = [fw for fw, _ in rig.robot.nodes if reachable(fw)]
        if all(fw.torque_enable is TorqueEnable.DAMPING for fw in fws):
            return k
    raise AssertionError(f"no damping within {max_ticks} ticks; faults {rig.driver.fault_log}")


def first(rig: Rig) -> tuple[str, str]:
    f = rig.driver.fault_log[0]
    return f.code, f.reason


@pytest.fixture(autouse=True)
def _log(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.WARNING, logger="yori.hardware.bear")


def test_random_frame_loss_5_percent(caplog: pytest.LogCaptureFixture) -> None:
    rig = make_rig(injector=FaultInjector(seed=7))
    rig.hold(10)
    rig.injector.drop_probability = 0.05
    ticks = run_until_damping(rig, 100)  # bound: the 100-tick miss window
    code, reason = first(rig)
    assert code in (FaultCode.MISSING_REPLIES, FaultCode.REPLY_TIMEOUT)
    assert "missing" in reason or "no reply" in reason
    assert ticks <= 100 and "-> damping" in caplog.text


def test_node_silent_10ms() -> None:
    rig = make_rig()
    rig.hold(10)
    t = rig.robot.t
    rig.injector.silent[3] = (t, t + 0.010)
    ticks = run_until_damping(rig, 10, reachable=lambda fw: fw.bear_id != 3)
    assert ticks <= 3  # 3 missed replies, then the E-stop in the same tick
    assert first(rig) == (FaultCode.REPLY_TIMEOUT, "j3: no reply for 3 ticks")
    # the silent node hears the repeated E-stop as soon as it is back (10 ms + 1 tick)
    assert run_until_damping(rig, 12) <= 11 - ticks


def test_stale_reply() -> None:
    rig = make_rig()
    rig.hold(10)
    rig.injector.stale.add(4)
    assert run_until_damping(rig, 2) == 1
    code, reason = first(rig)
    assert code == FaultCode.STALE_REPLY and reason.startswith("j4: reply seq")


def test_overheating_actuator() -> None:
    rig = make_rig()
    rig.hold(1)
    rig.fw(2).thermal.extra_heat = 3000.0  # ~100 K/s
    crossed = None
    n = len(rig.driver.nodes)
    for k in range(1, 2000):
        rig.driver.cycle(np.zeros(n), np.zeros(n), np.zeros(n), np.full(n, 20.0), np.ones(n))
        if crossed is None and rig.fw(2).thermal.temperature >= 74.5:
            crossed = k  # the reply rounds to whole degrees
        if rig.fw(2).torque_enable is TorqueEnable.DAMPING:
            break
    assert crossed is not None and k - crossed <= 1
    code, reason = first(rig)
    assert code == FaultCode.OVER_TEMPERATURE and reason.startswith("j2: winding 7")


def test_goal_over_current_limit_is_clamped_then_faults() -> None:
    rig = make_rig()
    rig.hold(5)
    # 30 N m / 0.5 N m/A = 60 A against a 20 A limit: BEAR would silently ignore that goal
    ticks = run_until_damping(rig, 30, lambda k: (30.0, 0.0, 0.0, 0.0))
    assert ticks == FaultLimits().overcurrent_ticks
    code, reason = first(rig)
    assert code == FaultCode.OVER_CURRENT and "over the limit 20.00 A" in reason


def test_host_clamp_reaches_firmware() -> None:
    rig = make_rig()
    n = len(rig.driver.nodes)
    rig.driver.cycle(np.full(n, 30.0))
    assert rig.fw(2).s("goal_iq") == pytest.approx(20.0)  # clamped, not ignored


def test_joint_past_limit_in_mode3() -> None:
    rig = make_rig()
    ticks = run_until_damping(rig, 1000, lambda k: (0.3, 0.0, 0.0, 0.0))
    code, reason = first(rig)
    assert code == FaultCode.POSITION_LIMIT and "past [-1.000, 1.000]" in reason
    q = rig.robot.plant.q
    assert np.all(q > 1.02) and np.all(q < 1.04)  # caught within a tick of the margin
    assert ticks < 1000


def test_velocity_limit() -> None:
    rig = make_rig()
    run_until_damping(rig, 1000, lambda k: (3.0, 0.0, 0.0, 0.0))
    assert first(rig)[0] == FaultCode.VELOCITY_LIMIT


def test_bus_off_estop_retried_until_the_bus_recovers() -> None:
    rig = make_rig()
    rig.hold(5)
    rig.injector.bus_off_frames = 5
    ticks = run_until_damping(rig, 10)
    assert ticks <= 6  # 5 refused transmissions, the E-stop goes out on the next
    assert first(rig)[0] == FaultCode.BUS_OFF


def test_raising_listener() -> None:
    rig = make_rig(startup=False)
    rig.bus.blocking = True
    from yori.hardware.bear.transport import CanTransport

    transport = CanTransport(rig.bus, use_notifier=True)
    rig.driver.transport = transport
    rig.driver.startup()
    rig.hold(3)
    calls = []

    def bad_listener(msg: object) -> None:
        calls.append(msg)
        raise RuntimeError("logger full")

    transport.add_listener(bad_listener)
    try:
        ticks = run_until_damping(rig, 5)
        assert ticks <= 2
        code, reason = first(rig)
        assert code == FaultCode.LISTENER_ERROR and "logger full" in reason
    finally:
        transport.close()


def test_dead_notifier() -> None:
    rig = make_rig(startup=False)
    rig.bus.blocking = True
    from yori.hardware.bear.transport import CanTransport

    transport = CanTransport(rig.bus, use_notifier=True)
    rig.driver.transport = transport
    rig.driver.startup()
    transport._notifier.stop()  # the thread ends: nothing is read any more
    try:
        assert run_until_damping(rig, 3) == 1
        assert first(rig)[0] == FaultCode.NOTIFIER_DEAD
    finally:
        transport.close()


@pytest.mark.parametrize(
    ("inject", "code"),
    [
        (lambda r: r.injector.duplicate.add(3), FaultCode.DUPLICATE_REPLY),
        (lambda r: r.injector.corrupt.add(3), FaultCode.CORRUPT_FRAME),
        (lambda r: setattr(r.injector, "error_frames", 1), FaultCode.CAN_ERROR_FRAME),
        (lambda r: r.fw(3).set_torque_enable(0), FaultCode.ENABLE_MISMATCH),
        (lambda r: r.fw(3).cfg.__setitem__(0x01, 2.0), FaultCode.MODE_MISMATCH),
        (lambda r: setattr(r.fw(3), "flags", ErrorBit.HARDWARE), FaultCode.ERROR_BIT),
        (lambda r: setattr(r.fw(3), "supply_voltage", 15.0), FaultCode.VOLTAGE),
    ],
)
def test_immediate_faults(inject: Callable[[Rig], None], code: FaultCode) -> None:
    rig = make_rig()
    rig.hold(5)
    inject(rig)
    assert run_until_damping(rig, 3) == 1
    assert first(rig)[0] == code


def test_tracking_error() -> None:
    rig = make_rig()
    ticks = run_until_damping(rig, 200, lambda k: (0.0, 0.5, 0.05, 0.0))
    assert first(rig)[0] == FaultCode.TRACKING_ERROR and ticks == FaultLimits().tracking_ticks


def test_loop_overrun() -> None:
    t = [0.0]

    def clock() -> float:
        t[0] += 0.004  # several calls per tick: periods > 10 ms
        return t[0]

    rig = make_rig(limits=FaultLimits(), startup=True)
    rig.driver.clock = clock
    ticks = run_until_damping(rig, 10)
    assert first(rig)[0] == FaultCode.LOOP_OVERRUN and ticks <= 4


def test_damping_then_torque_off() -> None:
    rig = make_rig(limits=FaultLimits(max_period=None, damping_ticks=20))
    rig.hold(3)
    rig.driver.safe_stop("operator")
    assert rig.fw(2).torque_enable is TorqueEnable.DAMPING
    assert rig.fw(2).c("d_gain_force") == pytest.approx(FaultLimits().damping_gain)
    rig.hold(20)
    assert rig.driver.status is BusStatus.DISABLED
    assert all(fw.torque_enable is TorqueEnable.OFF for fw, _ in rig.robot.nodes)


def test_startup_id_conflict() -> None:
    with pytest.raises(BearStartupError, match="2 nodes answer to id 3"):
        make_rig(extra_nodes=[BearFirmware(3)])


def test_startup_config_not_applied() -> None:
    specs = nodes((2,), current=500.0)  # beyond limit_i_max's 100 A range: firmware ignores
    with pytest.raises(BearStartupError, match=r"limit_i_max = 500\.0 read back as 20\.0"):
        make_rig((2,), node_specs=specs)


def test_startup_missing_node_and_old_firmware() -> None:
    with pytest.raises(BearStartupError, match="BEAR id 5 silent"):
        make_rig((2,), node_specs=nodes((2, 5)))
    rig = make_rig((2,), startup=False)
    rig.fw(2).version = (0, 9, 0)
    with pytest.raises(BearStartupError, match="firmware"):
        rig.driver.startup()
