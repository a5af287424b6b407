"""The firmware side of a simulated kitchen module: :class:`SimulatedModule`.

A simulated module answers frames addressed to its ID exactly as the microcontroller would
(PING, STATUS, COMMAND with the catalog's checks, RESET), and advances a small deterministic
physical model with :meth:`SimulatedModule.advance`. Subclasses implement three methods:
``apply`` (a validated command), ``integrate`` (physics over a short step) and ``values`` (the
catalog status fields). They register themselves in :data:`SIMULATED_MODULES` by type name.
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from typing import ClassVar, NamedTuple, TypeVar

from yori.hardware.appliances.catalog import DEFAULT_MODULE_IDS, ParamValue, appliance_type
from yori.hardware.appliances.messages import (
    PayloadError,
    decode_command,
    encode_nack,
    encode_ping_reply,
    encode_status,
)
from yori.hardware.appliances.protocol import Frame, NackReason, Opcode
from yori.hardware.appliances.status import ModuleError, StatusValue

__all__ = [
    "SIMULATED_MODULES",
    "CommandRefused",
    "SimulatedModule",
    "Timer",
    "register_module",
]


class CommandRefused(Exception):
    """Raised by ``apply`` for a valid command the module cannot do now (becomes a NACK)."""

    def __init__(self, message: str, reason: NackReason = NackReason.REFUSED) -> None:
        super().__init__(message)
        self.reason = reason


class _LastCommand(NamedTuple):
    seq: int
    payload: bytes
    reply: Frame


class Timer:
    """A countdown: ``done`` becomes True when a started timer reaches zero."""

    def __init__(self) -> None:
        self.remaining = 0.0
        self.done = False
        self.running = False

    def start(self, duration: float) -> None:
        self.remaining = float(duration)
        self.running = duration > 0.0
        self.done = False

    def cancel(self) -> None:
        self.remaining = 0.0
        self.running = False

    def step(self, dt: float) -> bool:
        """Advance by ``dt``; True exactly when the timer expires during this step."""
        if not self.running:
            return False
        self.remaining -= dt
        if self.remaining <= 1e-9:
            self.remaining = 0.0
            self.running = False
            self.done = True
            return True
        return False


class SimulatedModule(abc.ABC):
    """Base of every simulated module (firmware dispatch, sub-stepping, error byte)."""

    type_name: ClassVar[str]
    max_step: ClassVar[float] = 0.05
    """Longest physics step; :meth:`advance` sub-steps longer intervals."""

    def __init__(self, module_id: int | None = None) -> None:
        self.module_id = DEFAULT_MODULE_IDS[self.type_name] if module_id is None else module_id
        self.kind = appliance_type(self.type_name)
        self.error = ModuleError.NONE
        self.online = True
        """False makes the module silent (it ignores every frame): fault injection."""
        self.time = 0.0
        self.commands_applied: list[tuple[str, dict[str, ParamValue]]] = []
        """Every command carried out, in order (for tests and the physics check)."""
        self._last_command: _LastCommand | None = None

    # -- subclass interface ---------------------------------------------------------------
    @abc.abstractmethod
    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        """Carry out a catalog-valid command (raise :class:`CommandRefused` if impossible)."""

    @abc.abstractmethod
    def integrate(self, dt: float) -> None:
        """Advance the physical model by ``dt`` seconds (at most ``max_step``)."""

    @abc.abstractmethod
    def values(self) -> dict[str, StatusValue]:
        """Every catalog status field of this type."""

    def stop_all(self) -> None:  # noqa: B027 - optional hook
        """Bring actuators to rest (RESET); default: nothing moves."""

    # -- firmware -------------------------------------------------------------------------
    def advance(self, dt: float) -> None:
        """Advance time by ``dt`` seconds in steps of at most ``max_step``."""
        remaining = float(dt)
        while remaining > 1e-12:
            step = min(remaining, self.max_step)
            self.integrate(step)
            self.time += step
            remaining -= step

    def inject_error(self, error: ModuleError) -> None:
        """Latch error bits, as a firmware fault would (cleared by RESET)."""
        self.error |= error

    def handle(self, frame: Frame) -> Frame | None:
        """The reply to ``frame``, or None when the frame is not for this module."""
        if frame.module_id != self.module_id or not self.online:
            return None
        payload: bytes
        opcode: int
        try:
            if frame.opcode == Opcode.PING:
                opcode, payload = Opcode.PING_REPLY, encode_ping_reply(self.type_name)
            elif frame.opcode == Opcode.STATUS:
                opcode = Opcode.STATUS_REPLY
                payload = encode_status(self.type_name, self.error, self.values())
            elif frame.opcode == Opcode.COMMAND:
                last = self._last_command
                if last is not None and last.seq == frame.seq and last.payload == frame.payload:
                    return last.reply  # a retry of a command already done: same answer again
                name, params = decode_command(self.type_name, frame.payload)
                self.apply(name, params)
                self.commands_applied.append((name, params))
                opcode, payload = Opcode.COMMAND_ACK, frame.payload[:1]
            elif frame.opcode == Opcode.RESET:
                self.error = ModuleError.NONE
                self.stop_all()
                opcode, payload = Opcode.RESET_REPLY, b""
            else:
                opcode = Opcode.NACK
                payload = encode_nack(frame.opcode, NackReason.UNKNOWN_OPCODE)
        except PayloadError as exc:
            opcode = Opcode.NACK
            payload = encode_nack(frame.opcode, exc.reason, exc.detail, text=str(exc))
        except CommandRefused as exc:
            opcode = Opcode.NACK
            payload = encode_nack(frame.opcode, exc.reason, text=str(exc))
        reply = Frame(self.module_id, frame.seq, opcode, payload)
        if frame.opcode == Opcode.COMMAND:
            self._last_command = _LastCommand(frame.seq, frame.payload, reply)
        return reply


SIMULATED_MODULES: dict[str, type[SimulatedModule]] = {}
"""Simulated module class per appliance type name (filled by :func:`register_module`)."""

M = TypeVar("M", bound=type[SimulatedModule])


def register_module(cls: M) -> M:
    """Class decorator: make ``cls`` the simulated model of ``cls.type_name``."""
    appliance_type(cls.type_name)  # the name must be in the catalog
    SIMULATED_MODULES[cls.type_name] = cls
    return cls
