"""CRC-16/CCITT-FALSE, the checksum of appliance bus frames.

Polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR. The catalogued check
value (CRC of ``b"123456789"``) is 0x29B1. It is the standard library's ``binascii.crc_hqx``
with 0xFFFF as the initial value: C, where the former pure-Python table loop cost ~4 us a
frame (the simulated bus checks four frames a poll, 50 polls a simulated second).
"""

from __future__ import annotations

import binascii

__all__ = ["crc16_ccitt"]


def crc16_ccitt(data: bytes | bytearray | memoryview, crc: int = 0xFFFF) -> int:
    """CRC-16/CCITT-FALSE of ``data``; pass a previous result as ``crc`` to continue it."""
    return binascii.crc_hqx(data, crc)
