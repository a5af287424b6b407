"""The appliance manager (seed Fig. 3.4): one module at a time, by ID, over a shared bus.

::

    bus = SimulatedBus.kitchen()                 # or SerialTransport("/dev/ttyUSB0")
    manager = ApplianceManager(bus)
    manager.open()                               # PING every module, check its type
    ticket = manager.send("deep_fryer", "heat", {"setpoint": 453.15})
    while not manager.check("deep_fryer.at_temperature"):
        bus.advance(0.1)                         # (simulation only) time passes
        manager.poll()                           # queued commands, then one status poll
    manager.faults                               # () unless a module stopped answering

Every request is retried ``retries`` times with the same sequence number (a module answers a
repeated command with its first reply, without doing it twice); a request left unanswered
after every attempt latches an :class:`ApplianceFault` (NO_REPLY) for that module. A status
reply with the module's error byte set latches a MODULE_ERROR fault. Faults stay until
:meth:`ApplianceManager.reset` (sends RESET) or :meth:`clear_fault`; the module keeps being
polled, so ``status`` shows when it answers again. Conditions are False for a faulted module
and until a status newer than the device's last accepted command has arrived.
"""

from __future__ import annotations

import enum
import logging
from collections import deque
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from yori.exceptions import HardwareError, InvalidInputError, UnknownNameError
from yori.hardware.appliances.catalog import ParamValue, appliance_type
from yori.hardware.appliances.device import ApplianceDevice, default_devices, devices_by_name
from yori.hardware.appliances.fault import ApplianceFault, ApplianceFaultError, FaultKind
from yori.hardware.appliances.messages import (
    TYPE_CODES,
    decode_nack,
    decode_ping_reply,
    decode_status,
    encode_command,
    type_name_of,
)
from yori.hardware.appliances.protocol import Frame, FrameDecoder, Opcode, encode_frame
from yori.hardware.appliances.status import ApplianceStatus, ModuleError
from yori.hardware.appliances.transport import Transport

__all__ = ["ApplianceManager", "CommandOutcome", "CommandState", "ManagerStats"]

log = logging.getLogger(__name__)


class CommandState(enum.StrEnum):
    QUEUED = "queued"
    ACCEPTED = "accepted"
    """The module acknowledged the command."""
    REJECTED = "rejected"
    """The module refused it (NACK): ``reason`` says why."""
    FAILED = "failed"
    """No reply after every retry (the module is in fault)."""


@dataclass(frozen=True)
class CommandOutcome:
    """What became of a command sent with :meth:`ApplianceManager.send`."""

    ticket: int
    device: str
    command: str
    params: Mapping[str, ParamValue]
    state: CommandState
    reason: str = ""
    time: float | None = None


@dataclass
class ManagerStats:
    transactions: int = 0
    retries: int = 0
    unanswered: int = 0
    frame_errors: int = 0
    nacks: int = 0


@dataclass
class _Pending:
    ticket: int
    device: ApplianceDevice
    command: str
    params: Mapping[str, ParamValue]
    payload: bytes = field(repr=False)


class ApplianceManager:
    """Sends commands and polls status of every appliance over one :class:`Transport`."""

    def __init__(
        self,
        transport: Transport,
        devices: Iterable[ApplianceDevice] | None = None,
        *,
        timeout: float = 0.02,
        retries: int = 2,
    ) -> None:
        if timeout <= 0.0 or retries < 0:
            raise InvalidInputError(f"timeout must be > 0 and retries >= 0 ({timeout}, {retries})")
        self.transport = transport
        self.devices = devices_by_name(default_devices() if devices is None else devices)
        self.timeout = timeout
        self.retries = retries
        self.stats = ManagerStats()
        self._decoder = FrameDecoder()
        self._seq = 0
        self._txn = 0
        self._queue: deque[_Pending] = deque()
        self._outcomes: dict[int, CommandOutcome] = {}
        self._next_ticket = 1
        self._status: dict[str, ApplianceStatus] = {}
        self._status_txn: dict[str, int] = {}
        self._fresh_after: dict[str, int] = {}
        self._faults: dict[str, ApplianceFault] = {}
        self.fault_log: list[ApplianceFault] = []
        """Every fault raised, in order (latched or already cleared)."""
        self._round_robin = deque(self.devices)

    # -- lifecycle ----------------------------------------------------------------------
    def open(self) -> tuple[ApplianceFault, ...]:
        """Open the transport and PING every device; returns the faults found."""
        self.transport.open()
        for device in self.devices.values():
            self.ping(device.name)
        return self.faults

    def close(self) -> None:
        self.transport.close()

    def device(self, name: str) -> ApplianceDevice:
        """The device ``name`` or :class:`UnknownNameError` listing the kitchen's devices."""
        try:
            return self.devices[name]
        except KeyError:
            raise UnknownNameError("appliance", name, self.devices) from None

    # -- commands -----------------------------------------------------------------------
    def send(self, device: str, command: str, params: Mapping[str, object] | None = None) -> int:
        """Validate and queue ``command`` (SI params); returns a ticket for :meth:`outcome`.

        Raises :class:`ApplianceCommandError` / :class:`UnknownNameError` for an invalid
        command; it is sent by the next :meth:`poll` (or :meth:`flush`).
        """
        target = self.device(device)
        kind = appliance_type(target.type_name)
        resolved = kind.validate(command, params or {})
        ticket = self._next_ticket
        self._next_ticket += 1
        payload = encode_command(target.type_name, command, resolved)
        pending = _Pending(ticket, target, command, MappingProxyType(resolved), payload)
        self._queue.append(pending)
        self._outcomes[ticket] = self._outcome(pending, CommandState.QUEUED)
        return ticket

    def outcome(self, ticket: int) -> CommandOutcome:
        """What became of the command with this ticket."""
        try:
            return self._outcomes[ticket]
        except KeyError:
            raise UnknownNameError(
                "command ticket", str(ticket), map(str, self._outcomes)
            ) from None

    def execute(
        self, device: str, command: str, params: Mapping[str, object] | None = None
    ) -> CommandOutcome:
        """:meth:`send` then :meth:`flush`: the command's outcome now."""
        ticket = self.send(device, command, params)
        self.flush()
        return self.outcome(ticket)

    def flush(self) -> None:
        """Send every queued command, in order, one transaction each."""
        while self._queue:
            pending = self._queue.popleft()
            reply = self._transact(pending.device, Opcode.COMMAND, pending.payload)
            if reply is None:
                state, reason = CommandState.FAILED, self._faults[pending.device.name].message
            elif reply.opcode == Opcode.COMMAND_ACK:
                state, reason = CommandState.ACCEPTED, ""
                self._fresh_after[pending.device.name] = self._txn
            else:
                nack = decode_nack(reply.payload)
                state = CommandState.REJECTED
                reason = f"{nack.reason.name.lower()}" + (f": {nack.text}" if nack.text else "")
                self.stats.nacks += 1
            self._outcomes[pending.ticket] = self._outcome(pending, state, reason)

    # -- status -------------------------------------------------------------------------
    def poll(self) -> ApplianceStatus | None:
        """Flush commands, then poll the status of the next device (round robin).

        Devices with a command accepted since their last status go first.
        """
        self.flush()
        if not self._round_robin:
            return None
        waiting = [n for n in self._round_robin if self._needs_status(n) and n not in self._faults]
        name = waiting[0] if waiting else self._round_robin[0]
        self._round_robin.remove(name)
        self._round_robin.append(name)
        return self.refresh(name)

    def poll_all(self) -> None:
        """Flush commands, then poll every device once."""
        self.flush()
        for name in list(self.devices):
            self.refresh(name)

    def refresh(self, device: str) -> ApplianceStatus | None:
        """Poll one device's status now; returns it, or None if it did not answer."""
        target = self.device(device)
        reply = self._transact(target, Opcode.STATUS, b"")
        if reply is None or reply.opcode != Opcode.STATUS_REPLY:
            return None
        try:
            error, values = decode_status(target.type_name, reply.payload)
        except HardwareError as exc:
            self._raise_fault(target, FaultKind.BAD_REPLY, f"status reply: {exc}")
            return None
        status = ApplianceStatus(
            target.name, target.type_name, target.module_id, self.transport.now(), error,
            MappingProxyType(values),
        )  # fmt: skip
        self._status[target.name] = status
        self._status_txn[target.name] = self._txn
        if error != ModuleError.NONE:
            self._raise_fault(target, FaultKind.MODULE_ERROR, f"module error: {error.describe()}")
        return status

    def ping(self, device: str) -> bool:
        """PING one device and check its type; True if it answered as the configured type."""
        target = self.device(device)
        reply = self._transact(target, Opcode.PING, b"")
        if reply is None or reply.opcode != Opcode.PING_REPLY:
            return False
        code, _version = decode_ping_reply(reply.payload)
        if code != TYPE_CODES[target.type_name]:
            try:
                found = type_name_of(code)
            except HardwareError:
                found = f"type code {code}"
            self._raise_fault(
                target, FaultKind.WRONG_TYPE, f"expected a {target.type_name}, found a {found}"
            )
            return False
        return True

    def status(self, device: str) -> ApplianceStatus | None:
        """The latest status of ``device`` (None before its first reply)."""
        return self._status.get(self.device(device).name)

    @property
    def statuses(self) -> Mapping[str, ApplianceStatus]:
        """Latest status of every device that has answered."""
        return MappingProxyType(dict(self._status))

    def condition(self, device: str, name: str) -> bool:
        """The named condition of ``device`` (catalog-checked); False while faulted or stale."""
        target = self.device(device)
        appliance_type(target.type_name).condition(name)
        status = self._status.get(target.name)
        if status is None or target.name in self._faults or self._needs_status(target.name):
            return False
        return status.flag(name)

    def check(self, expression: str) -> bool:
        """``'device.condition'``, as a recipe's ``wait: {until: ...}`` writes it."""
        device, dot, name = expression.partition(".")
        if not dot:
            raise InvalidInputError(f"condition {expression!r} must be 'device.condition'")
        return self.condition(device, name)

    # -- faults -------------------------------------------------------------------------
    @property
    def faults(self) -> tuple[ApplianceFault, ...]:
        """Latched faults, one per device at most."""
        return tuple(self._faults.values())

    def fault(self, device: str) -> ApplianceFault | None:
        return self._faults.get(self.device(device).name)

    def clear_fault(self, device: str) -> None:
        """Forget the latched fault of ``device`` on the host side."""
        self._faults.pop(self.device(device).name, None)

    def reset(self, device: str) -> bool:
        """Send RESET (clears the module's error byte, stops it) and clear the host fault."""
        target = self.device(device)
        reply = self._transact(target, Opcode.RESET, b"")
        if reply is None or reply.opcode != Opcode.RESET_REPLY:
            return False
        self.clear_fault(device)
        self._fresh_after[target.name] = self._txn
        return True

    def raise_for_faults(self) -> None:
        """Raise :class:`ApplianceFaultError` if any device is in fault."""
        if self._faults:
            raise ApplianceFaultError(self.faults)

    # -- internals ----------------------------------------------------------------------
    def _needs_status(self, name: str) -> bool:
        return self._status_txn.get(name, -1) <= self._fresh_after.get(name, -1)

    def _outcome(self, pending: _Pending, state: CommandState, reason: str = "") -> CommandOutcome:
        time = None if state is CommandState.QUEUED else self.transport.now()
        return CommandOutcome(
            pending.ticket, pending.device.name, pending.command, pending.params, state,
            reason, time,
        )  # fmt: skip

    def _raise_fault(self, device: ApplianceDevice, kind: FaultKind, message: str) -> None:
        current = self._faults.get(device.name)
        if current is not None and current.kind is kind:  # already latched
            return
        fault = ApplianceFault(device.name, device.module_id, kind, message, self.transport.now())
        self._faults[device.name] = fault
        self.fault_log.append(fault)
        log.warning("appliance fault: %s", fault)

    def _transact(self, device: ApplianceDevice, opcode: Opcode, payload: bytes) -> Frame | None:
        """One request/reply exchange with retries; None (and a NO_REPLY fault) on silence."""
        self._txn += 1
        self.stats.transactions += 1
        self._seq = (self._seq + 1) & 0xFF
        request = encode_frame(Frame(device.module_id, self._seq, opcode, payload))
        expected = (opcode.reply(), Opcode.NACK)
        attempts = 1 + self.retries
        for attempt in range(attempts):
            if attempt:
                self.stats.retries += 1
            self._decoder.reset()
            self.transport.write(request)
            deadline = self.transport.now() + self.timeout
            while (remaining := deadline - self.transport.now()) > 0.0:
                errors = self._decoder.errors
                frames = self._decoder.feed(self.transport.read(remaining))
                self.stats.frame_errors += self._decoder.errors - errors
                for frame in frames:
                    if (frame.module_id, frame.seq) == (device.module_id, self._seq) and (
                        frame.opcode in expected
                    ):
                        return frame
        self.stats.unanswered += 1
        self._raise_fault(
            device,
            FaultKind.NO_REPLY,
            f"no reply to {opcode.name} after {attempts} attempts "
            f"({self.timeout * 1e3:.0f} ms timeout each)",
        )
        return None
