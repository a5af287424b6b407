"""CRC-16/CCITT-FALSE, the checksum of appliance bus frames.

Polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR. The catalogued check
value (CRC of ``b"123456789"``) is 0x29B1. Table-driven; pure Python.
"""

from __future__ import annotations

__all__ = ["crc16_ccitt"]

_POLY = 0x1021


def _make_table() -> tuple[int, ...]:
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ _POLY) if crc & 0x8000 else (crc << 1)
        table.append(crc & 0xFFFF)
    return tuple(table)


_TABLE = _make_table()


def crc16_ccitt(data: bytes | bytearray | memoryview, crc: int = 0xFFFF) -> int:
    """CRC-16/CCITT-FALSE of ``data``; pass a previous result as ``crc`` to continue it."""
    for byte in bytes(data):
        crc = ((crc << 8) & 0xFFFF) ^ _TABLE[((crc >> 8) ^ byte) & 0xFF]
    return crc
