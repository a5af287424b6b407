"""Bus start-up: scan, firmware check, config write with read-back verify, goals := present,
mode, enable, verify. Any failure safe-stops the bus and raises :class:`BearStartupError`."""

from __future__ import annotations

from typing import TYPE_CHECKING

from yori.hardware.bear.can_frames import LAYOUT_VERSION
from yori.hardware.bear.faults import BearFaultError, BearStartupError, FaultCode, fault
from yori.hardware.bear.registers import Mode, TorqueEnable

if TYPE_CHECKING:
    from yori.hardware.bear.bus_types import NodeSpec
    from yori.hardware.bear.driver import BearBusDriver

__all__ = ["node_config", "run_startup"]

#: Watchdog written at start-up (us). BEAR documents it for mode 0 only: the host's own
#: reply checks are what protect mode 3.
WATCHDOG_US = 50_000


def node_config(node: NodeSpec) -> dict[str, float]:
    """The configuration registers start-up writes (then ``node.config`` overrides)."""
    cfg: dict[str, float] = {
        "mode": float(Mode.FORCE),
        "limit_i_max": node.current_limit,
        "limit_velocity_max": node.velocity_limit,
        "limit_position_min": node.lower,
        "limit_position_max": node.upper,
        "watchdog_timeout": WATCHDOG_US,
        "p_gain_force": 0.0,
        "i_gain_force": 0.0,
        "d_gain_force": 0.0,
    }
    cfg.update(node.config)
    return cfg


def _fail(driver: BearBusDriver, code: FaultCode, reason: str, joint: str | None) -> None:
    f = fault(code, reason, joint)
    driver.fault_log.append(f)
    driver._pending.append(f)
    try:
        driver.set_torque(TorqueEnable.OFF)
    finally:
        raise BearStartupError(f"bus {driver.name} start-up: {reason}")


def run_startup(driver: BearBusDriver) -> None:
    """Bring every node of ``driver`` to mode 3, enabled, holding its present position: the
    BEAR manual's order -- every node found and its firmware checked, torque off, then per
    node its configuration written and read back, goals := present, enabled and verified."""
    for node in driver.nodes:
        _scan(driver, node)
    driver.set_torque(TorqueEnable.OFF)
    try:
        for i, node in enumerate(driver.nodes):
            _configure(driver, i, node)
            _enable(driver, node)
    except BearStartupError:
        raise
    except BearFaultError as exc:
        _fail(driver, FaultCode.REPLY_TIMEOUT, str(exc), None)


def _scan(driver: BearBusDriver, node: NodeSpec) -> None:
    """Exactly one node answers to ``node``'s id, with a firmware and register layout this
    driver speaks."""
    answers = driver.ping(node.bear_id)
    if not answers:
        _fail(
            driver,
            FaultCode.NO_NODE,
            f"{node.joint}: BEAR id {node.bear_id} silent",
            node.joint,
        )
    if len(answers) > 1:
        _fail(
            driver,
            FaultCode.ID_CONFLICT,
            f"{node.joint}: {len(answers)} nodes answer to id {node.bear_id}",
            node.joint,
        )
    info = answers[0]
    if info.layout_version != LAYOUT_VERSION or info.firmware < driver.min_firmware:
        _fail(
            driver,
            FaultCode.FIRMWARE,
            f"{node.joint}: firmware {info.firmware} layout "
            f"v{info.layout_version}; need >= {driver.min_firmware}, layout "
            f"v{LAYOUT_VERSION}",
            node.joint,
        )


def _configure(driver: BearBusDriver, i: int, node: NodeSpec) -> None:
    """Torque off, :func:`node_config` written and read back, the goals set to hold the present
    position (the driver's belief of node ``i`` too)."""
    driver.write(node.bear_id, "torque_enable", TorqueEnable.OFF)
    for name, value in node_config(node).items():
        ack = driver.write(node.bear_id, name, value)
        if not ack.applied:
            _fail(
                driver,
                FaultCode.CONFIG_NOT_APPLIED,
                f"{node.joint}: {name} = {value} read back as {ack.value}",
                node.joint,
            )
    q = driver.read(node.bear_id, "present_position")
    for name, value in (("goal_iq", 0.0), ("goal_velocity", 0.0), ("goal_position", q)):
        if not driver.write(node.bear_id, name, value).applied:
            _fail(
                driver,
                FaultCode.CONFIG_NOT_APPLIED,
                f"{node.joint}: {name} refused",
                node.joint,
            )
    driver._q[i] = q


def _enable(driver: BearBusDriver, node: NodeSpec) -> None:
    """Torque on, then read back enabled and in force mode."""
    driver.write(node.bear_id, "torque_enable", TorqueEnable.ON)
    te = driver.read(node.bear_id, "torque_enable")
    if te != TorqueEnable.ON:
        _fail(
            driver,
            FaultCode.ENABLE_MISMATCH,
            f"{node.joint}: torque_enable reads {te:.0f} after enable",
            node.joint,
        )
    mode = driver.read(node.bear_id, "mode")
    if mode != Mode.FORCE:
        _fail(
            driver,
            FaultCode.MODE_MISMATCH,
            f"{node.joint}: mode reads {mode:.0f}",
            node.joint,
        )
