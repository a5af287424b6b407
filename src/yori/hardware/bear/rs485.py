"""The native BEAR RS-485 packet codec (PyBEAR / BEAR SDK manual), pure functions.

Instruction packet ``FF FF ID LEN INST params... CHK`` with ``LEN = len(params) + 2`` and
``CHK = 255 - (sum(ID .. last param) mod 256)``. Status (reply) packet
``FF FF ID LEN ERR data... CHK``. Register values are four little-endian bytes (u32 or f32).

Example (the BEAR manual's)::

    >>> encode_write(2, Bank.STATUS, [("goal_position", 11.0)]).hex(" ").upper()
    'FF FF 02 07 03 05 00 00 30 41 7D'
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

from yori.exceptions import HardwareError, InvalidInputError
from yori.hardware.bear.registers import Bank, Register, lookup

__all__ = [
    "BROADCAST_ID",
    "HEADER",
    "MAX_BULK_REGISTERS",
    "Instruction",
    "PacketError",
    "StatusPacket",
    "checksum",
    "decode_bulk_reply",
    "encode_bulk_comm",
    "encode_packet",
    "encode_ping",
    "encode_read",
    "encode_save",
    "encode_set_position",
    "encode_status",
    "encode_write",
    "parse_status",
    "split_packets",
]

HEADER = b"\xff\xff"
BROADCAST_ID = 0xFE
MAX_BULK_REGISTERS = 15


class Instruction(enum.IntEnum):
    """RS-485 instruction codes."""

    PING = 0x01
    READ_STAT = 0x02
    WRITE_STAT = 0x03
    READ_CFG = 0x04
    WRITE_CFG = 0x05
    SAVE_CFG = 0x06
    SET_POSI = 0x08
    BULK_COMM = 0x12


#: Instructions that the firmware does not answer.
NO_REPLY = frozenset({Instruction.WRITE_STAT, Instruction.WRITE_CFG, Instruction.SAVE_CFG})


class PacketError(HardwareError):
    """A malformed packet: bad header, length or checksum."""


def checksum(body: bytes | Sequence[int]) -> int:
    """BEAR checksum of ``ID .. last parameter``: ``255 - (sum mod 256)``."""
    return 0xFF - (sum(body) & 0xFF)


def _check_id(bear_id: int) -> None:
    if not 0 <= bear_id <= 0xFE:
        raise InvalidInputError(f"BEAR id {bear_id} outside 0..254 (0xFE is broadcast)")


def encode_packet(bear_id: int, instruction: int, params: bytes = b"") -> bytes:
    """One instruction packet."""
    _check_id(bear_id)
    body = bytes([bear_id, len(params) + 2, instruction]) + bytes(params)
    if len(params) + 2 > 0xFF:
        raise InvalidInputError(f"packet too long: {len(params)} parameter bytes")
    return HEADER + body + bytes([checksum(body)])


def encode_status(bear_id: int, error: int, data: bytes = b"") -> bytes:
    """One status (reply) packet, as the firmware sends it."""
    body = bytes([bear_id, len(data) + 2, error & 0xFF]) + bytes(data)
    return HEADER + body + bytes([checksum(body)])


def encode_ping(bear_id: int) -> bytes:
    """PING: the node answers with an empty status packet (its error byte)."""
    return encode_packet(bear_id, Instruction.PING)


def _registers(bank: Bank, names: Sequence[str]) -> list[Register]:
    regs = [lookup(n) for n in names]
    for r in regs:
        if r.bank is not bank:
            raise InvalidInputError(f"register {r.name!r} is in the {r.bank.value} bank")
    return regs


def encode_read(bear_id: int, bank: Bank, names: Sequence[str]) -> bytes:
    """READ_STAT / READ_CFG of one or more registers (reply: their values in order)."""
    regs = _registers(bank, names)
    inst = Instruction.READ_CFG if bank is Bank.CONFIG else Instruction.READ_STAT
    return encode_packet(bear_id, inst, bytes(r.address for r in regs))


def encode_write(bear_id: int, bank: Bank, values: Sequence[tuple[str, float]]) -> bytes:
    """WRITE_STAT / WRITE_CFG of ``(register, value)`` pairs (no reply)."""
    regs = _registers(bank, [n for n, _ in values])
    params = b"".join(
        bytes([r.address]) + r.encode(v) for r, (_, v) in zip(regs, values, strict=True)
    )
    inst = Instruction.WRITE_CFG if bank is Bank.CONFIG else Instruction.WRITE_STAT
    return encode_packet(bear_id, inst, params)


def encode_save(bear_id: int) -> bytes:
    """SAVE_CFG: copy the configuration bank to flash (no reply)."""
    return encode_packet(bear_id, Instruction.SAVE_CFG)


def encode_set_position(bear_id: int, position: float) -> bytes:
    """SET_POSI: make the present position read ``position`` (adjusts homing_offset)."""
    return encode_packet(bear_id, Instruction.SET_POSI, lookup("goal_position").encode(position))


def encode_bulk_comm(
    ids: Sequence[int],
    read: Sequence[str],
    write: Sequence[str] = (),
    data: Sequence[Sequence[float]] = (),
) -> bytes:
    """BULK_COMM to broadcast: every node in ``ids`` writes ``write`` then replies ``read``.

    Parameters: ``n_ids, (n_write | n_read << 4), read addrs, write addrs`` then per node
    ``id, 4 bytes per written register``. At most 15 registers each way.
    """
    if len(read) > MAX_BULK_REGISTERS or len(write) > MAX_BULK_REGISTERS:
        raise InvalidInputError(f"BULK_COMM takes at most {MAX_BULK_REGISTERS} registers each way")
    rregs = _registers(Bank.STATUS, read)
    wregs = _registers(Bank.STATUS, write)
    if wregs and len(data) != len(ids):
        raise InvalidInputError(
            f"BULK_COMM needs one data row per id ({len(ids)}), got {len(data)}"
        )
    params = bytearray([len(ids), len(wregs) | (len(rregs) << 4)])
    params += bytes(r.address for r in rregs) + bytes(r.address for r in wregs)
    for k, bear_id in enumerate(ids):
        _check_id(bear_id)
        params.append(bear_id)
        if wregs:
            params += b"".join(r.encode(v) for r, v in zip(wregs, data[k], strict=True))
    return encode_packet(BROADCAST_ID, Instruction.BULK_COMM, bytes(params))


@dataclass(frozen=True)
class StatusPacket:
    """A parsed reply: node id, error byte, raw data bytes."""

    bear_id: int
    error: int
    data: bytes

    def values(self, registers: Sequence[Register]) -> list[float]:
        """Decode ``data`` as consecutive 4-byte values of ``registers``."""
        if len(self.data) != 4 * len(registers):
            raise PacketError(
                f"reply from id {self.bear_id} has {len(self.data)} data bytes, "
                f"expected {4 * len(registers)}"
            )
        return [r.decode(self.data[4 * i : 4 * i + 4]) for i, r in enumerate(registers)]


def parse_status(packet: bytes) -> StatusPacket:
    """Parse and check one status packet (header, length, checksum)."""
    if len(packet) < 6 or packet[:2] != HEADER:
        raise PacketError(f"not a BEAR packet: {packet.hex(' ')}")
    length = packet[3]
    if len(packet) != length + 4:
        raise PacketError(f"length byte {length} does not match {len(packet)} bytes")
    body = packet[2:-1]
    if checksum(body) != packet[-1]:
        raise PacketError(f"checksum {packet[-1]:#04x} != {checksum(body):#04x}: {packet.hex(' ')}")
    return StatusPacket(packet[2], packet[4], bytes(packet[5:-1]))


def split_packets(stream: bytes) -> tuple[list[bytes], bytes]:
    """Cut a byte stream into whole packets; returns (packets, unconsumed tail).

    Garbage before a header is skipped (the bus is half-duplex; echoes and noise happen).
    """
    packets: list[bytes] = []
    i = 0
    while True:
        start = stream.find(HEADER, i)
        if start < 0:
            return packets, stream[len(stream) - 1 :] if stream.endswith(b"\xff") else b""
        if start + 4 > len(stream):
            return packets, stream[start:]
        end = start + 4 + stream[start + 3]
        if end > len(stream):
            return packets, stream[start:]
        packets.append(stream[start:end])
        i = end


def decode_bulk_reply(
    stream: bytes, ids: Sequence[int], read: Sequence[str]
) -> dict[int, tuple[int, list[float]]]:
    """Per-node replies of a BULK_COMM: ``{id: (error, values)}`` (missing ids absent)."""
    regs = _registers(Bank.STATUS, read)
    packets, _ = split_packets(stream)
    out: dict[int, tuple[int, list[float]]] = {}
    for raw in packets:
        try:
            pkt = parse_status(raw)
        except PacketError:
            continue
        if pkt.bear_id in ids:
            out[pkt.bear_id] = (pkt.error, pkt.values(regs))
    return out
