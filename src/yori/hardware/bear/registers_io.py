"""Register transactions over YORI CAN frames: ping, scan, read, write (acknowledged), save."""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass

from yori.exceptions import InvalidInputError
from yori.hardware.bear import can_frames as cf
from yori.hardware.bear.faults import BearFaultError
from yori.hardware.bear.registers import Bank, Register, lookup
from yori.hardware.bear.transport import FrameTransport

__all__ = ["PingInfo", "RegisterClient", "WriteAck"]

_NAK_REASONS = {1: "unknown register", 2: "read-only register", 3: "bad opcode"}


@dataclass(frozen=True)
class PingInfo:
    """A node's answer to PING."""

    bear_id: int
    layout_version: int
    firmware: tuple[int, int, int]
    error: int


@dataclass(frozen=True)
class WriteAck:
    """The acknowledgement of a write: the value the node read back."""

    register: Register
    requested: float
    value: float
    error: int

    @property
    def applied(self) -> bool:
        """Whether the node holds exactly what was written (compared as encoded bytes)."""
        return self.register.encode(self.requested) == self.register.encode(self.value)


class RegisterClient:
    """Request/reply register access; every request is matched by id, op, address and tag."""

    def __init__(self, transport: FrameTransport, timeout: float = 0.05, retries: int = 2):
        self.transport = transport
        self.timeout = timeout
        self.retries = retries
        self._tag = 0

    def _transact(
        self,
        bear_id: int,
        op: cf.RegisterOp,
        address: int = 0,
        raw: bytes = bytes(4),
        collect_all: bool = False,
    ) -> list[cf.RegisterReply]:
        for _ in range(self.retries + 1):
            self._tag = (self._tag + 1) & 0xFF
            tag = self._tag
            self.transport.send(cf.make_register_request(bear_id, op, address, tag, raw))
            replies: list[cf.RegisterReply] = []
            deadline = time.perf_counter() + self.timeout
            while True:
                rx = self.transport.recv(max(0.0, deadline - time.perf_counter()))
                if rx is None:
                    break
                if rx.is_error_frame:
                    continue
                try:
                    msg = cf.parse_frame(rx.arbitration_id, rx.data)
                except cf.FrameError:
                    continue
                if (
                    isinstance(msg, cf.RegisterReply)
                    and msg.bear_id == bear_id
                    and msg.tag == tag
                    and msg.op is op
                    and msg.address == address
                ):
                    replies.append(msg)
                    if not collect_all:
                        break
            if replies:
                return replies
        return []

    def _one(self, bear_id: int, op: cf.RegisterOp, address: int, raw: bytes) -> cf.RegisterReply:
        replies = self._transact(bear_id, op, address, raw)
        if not replies:
            raise BearFaultError(f"BEAR id {bear_id}: no reply to {op.name} {address:#04x}")
        r = replies[0]
        if r.nak:
            why = _NAK_REASONS.get(r.raw[0], f"code {r.raw[0]}")
            raise BearFaultError(f"BEAR id {bear_id}: {op.name} {address:#04x} refused: {why}")
        return r

    def ping(self, bear_id: int) -> list[PingInfo]:
        """All answers to a PING of ``bear_id`` (more than one = an id conflict)."""
        return [
            PingInfo(r.bear_id, r.raw[0], (r.raw[1], r.raw[2], r.raw[3]), r.error)
            for r in self._transact(bear_id, cf.RegisterOp.PING, collect_all=True)
        ]

    def scan(self, ids: Iterable[int]) -> dict[int, list[PingInfo]]:
        """Ping every id; ids that answered, with all their answers."""
        out = {}
        for bear_id in ids:
            found = self.ping(bear_id)
            if found:
                out[bear_id] = found
        return out

    def read(self, bear_id: int, name: str) -> float:
        """Read one register (by name or alias)."""
        reg = lookup(name)
        op = cf.RegisterOp.READ_CFG if reg.bank is Bank.CONFIG else cf.RegisterOp.READ_STAT
        return reg.decode(self._one(bear_id, op, reg.address, bytes(4)).raw)

    def write(self, bear_id: int, name: str, value: float) -> WriteAck:
        """Write one register; the reply carries the value read back after the write."""
        reg = lookup(name)
        if not reg.writable:
            raise InvalidInputError(f"register {reg.name!r} is read-only")
        op = cf.RegisterOp.WRITE_CFG if reg.bank is Bank.CONFIG else cf.RegisterOp.WRITE_STAT
        r = self._one(bear_id, op, reg.address, reg.encode(value))
        return WriteAck(reg, float(value), reg.decode(r.raw), r.error)

    def save(self, bear_id: int) -> None:
        """SAVE_CFG (acknowledged)."""
        self._one(bear_id, cf.RegisterOp.SAVE_CFG, 0, bytes(4))

    def set_torque(self, torque_enable: int, bear_id: int = cf.BROADCAST) -> None:
        """NMT enable / disable / damping (no reply; verify with ``read``)."""
        self.transport.send(cf.make_nmt(torque_enable, bear_id))
