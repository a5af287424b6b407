"""RS-485 (the transport today's BEARs ship with) through pyserial and a USB2BEAR dongle.

:class:`Rs485Client` speaks the native packets of :mod:`yori.hardware.bear.rs485`: PING,
READ/WRITE of either bank, SAVE_CFG and BULK_COMM. WRITE and SAVE have no reply on RS-485, so
:meth:`Rs485Client.write` reads the register back to acknowledge it. :class:`EmulatedSerial`
is a pyserial-like port answered by emulated firmware (for tests and ``--emulate``).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

from yori._optional import require
from yori.hardware.bear import rs485
from yori.hardware.bear.firmware import BearFirmware
from yori.hardware.bear.registers import Bank, by_address, lookup
from yori.hardware.bear.registers_io import WriteAck

__all__ = ["EmulatedSerial", "Rs485Client", "open_serial"]


def open_serial(port: str, baudrate: int = 8_000_000, timeout: float = 0.01) -> Any:
    """A pyserial port at BEAR's 8N1 framing."""
    serial = require("serial")
    return serial.Serial(port, baudrate, bytesize=8, parity="N", stopbits=1, timeout=timeout)


class Rs485Client:
    """Register access over RS-485; ``port`` is a pyserial ``Serial`` or anything alike."""

    def __init__(self, port: Any, timeout: float = 0.01) -> None:
        self.port = port
        self.timeout = timeout

    def _exchange(self, packet: bytes, replies: int = 1) -> list[rs485.StatusPacket]:
        self.port.reset_input_buffer()
        self.port.write(packet)
        if replies == 0:
            return []
        buf, out = b"", list[rs485.StatusPacket]()
        deadline = time.perf_counter() + self.timeout
        while len(out) < replies and time.perf_counter() < deadline:
            buf += self.port.read(self.port.in_waiting or 1)
            packets, buf = rs485.split_packets(buf)
            for raw in packets:
                try:
                    out.append(rs485.parse_status(raw))
                except rs485.PacketError:
                    continue
        return out

    def ping(self, bear_id: int) -> int | None:
        """The node's error byte, or None when it does not answer."""
        got = self._exchange(rs485.encode_ping(bear_id))
        return got[0].error if got else None

    def read(self, bear_id: int, name: str) -> float:
        from yori.hardware.bear.faults import BearFaultError

        reg = lookup(name)
        got = self._exchange(rs485.encode_read(bear_id, reg.bank, [reg.name]))
        if not got:
            raise BearFaultError(f"BEAR id {bear_id}: no RS-485 reply reading {reg.name}")
        return got[0].values([reg])[0]

    def write(self, bear_id: int, name: str, value: float) -> WriteAck:
        """WRITE (no reply on RS-485) then READ back as the acknowledgement."""
        reg = lookup(name)
        self._exchange(rs485.encode_write(bear_id, reg.bank, [(reg.name, value)]), replies=0)
        return WriteAck(reg, float(value), self.read(bear_id, reg.name), 0x80)

    def save(self, bear_id: int) -> None:
        self._exchange(rs485.encode_save(bear_id), replies=0)

    def bulk(
        self,
        ids: Sequence[int],
        read: Sequence[str],
        write: Sequence[str] = (),
        data: Sequence[Sequence[float]] = (),
    ) -> dict[int, tuple[int, list[float]]]:
        """BULK_COMM: ``{id: (error, values)}`` for the nodes that answered."""
        packet = rs485.encode_bulk_comm(ids, read, write, data)
        if not read:
            self._exchange(packet, replies=0)
            return {}
        regs = [lookup(n) for n in read]
        return {p.bear_id: (p.error, p.values(regs)) for p in self._exchange(packet, len(ids))}


class EmulatedSerial:
    """A pyserial-like port whose writes are answered by firmware models (RS-485 semantics)."""

    def __init__(self, firmwares: Mapping[int, BearFirmware]) -> None:
        self.firmwares = dict(firmwares)
        self._rx = b""

    @property
    def in_waiting(self) -> int:
        return len(self._rx)

    def reset_input_buffer(self) -> None:
        self._rx = b""

    def read(self, n: int = 1) -> bytes:
        out, self._rx = self._rx[:n], self._rx[n:]
        return out

    def close(self) -> None:
        pass

    def write(self, packet: bytes) -> int:
        bear_id, inst, params = packet[2], packet[4], bytes(packet[5:-1])
        if rs485.checksum(packet[2:-1]) != packet[-1]:
            return len(packet)  # a corrupted packet is dropped by the firmware
        if inst == rs485.Instruction.BULK_COMM:
            self._bulk(params)
            return len(packet)
        fw = self.firmwares.get(bear_id)
        if fw is None:
            return len(packet)
        bank = (
            Bank.CONFIG
            if inst in (rs485.Instruction.READ_CFG, rs485.Instruction.WRITE_CFG)
            else Bank.STATUS
        )
        if inst == rs485.Instruction.PING:
            self._rx += rs485.encode_status(bear_id, fw.error, bytes(fw.version) + b"\x00")
        elif inst in (rs485.Instruction.READ_STAT, rs485.Instruction.READ_CFG):
            data = b""
            for addr in params:
                found = fw.read(bank, addr)
                data += found[0].encode(found[1]) if found else bytes(4)
            self._rx += rs485.encode_status(bear_id, fw.error, data)
        elif inst in (rs485.Instruction.WRITE_STAT, rs485.Instruction.WRITE_CFG):
            for k in range(0, len(params), 5):
                reg = by_address(bank, params[k])
                if reg is not None:
                    fw.write(bank, reg.address, reg.decode(params[k + 1 : k + 5]))
        elif inst == rs485.Instruction.SAVE_CFG:
            fw.save()
        elif inst == rs485.Instruction.SET_POSI:
            fw.set_position(lookup("goal_position").decode(params[:4]))
        return len(packet)

    def _bulk(self, p: bytes) -> None:
        n_ids, nw, nr = p[0], p[1] & 0x0F, p[1] >> 4
        raddr, waddr = p[2 : 2 + nr], p[2 + nr : 2 + nr + nw]
        k = 2 + nr + nw
        for _ in range(n_ids):
            bear_id, values = p[k], p[k + 1 : k + 1 + 4 * nw]
            k += 1 + 4 * nw
            fw = self.firmwares.get(bear_id)
            if fw is None:
                continue
            for j, addr in enumerate(waddr):
                reg = by_address(Bank.STATUS, addr)
                if reg is not None:
                    fw.write(Bank.STATUS, addr, reg.decode(values[4 * j : 4 * j + 4]))
            data = b""
            for addr in raddr:
                found = fw.read(Bank.STATUS, addr)
                data += found[0].encode(found[1]) if found else bytes(4)
            self._rx += rs485.encode_status(bear_id, fw.error, data)
