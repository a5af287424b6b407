"""Foxglove's protobuf messages on the hot path, encoded here (``foxglove-sdk`` gives the schemas).

``/tf`` carries a ``foxglove.FrameTransforms`` of every frame 30 times a second. Building one
through the SDK's message objects costs ~0.4 ms (one Python object per field); the wire format
of these fixed-shape messages is a few ``struct.pack`` calls, so :class:`TransformEncoder`
writes it directly (every field explicit, which proto3 readers accept) and a test decodes its
bytes with the SDK's schema. Cold messages (the static ``SceneUpdate``) use the SDK's own
``encode()``.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from yori._optional import require

__all__ = ["TransformEncoder", "protobuf_channel", "timestamp_bytes"]

_VEC = struct.Struct("<BdBdBd")
_QUAT = struct.Struct("<BdBdBdBd")


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def _field(number: int, payload: bytes) -> bytes:
    """A length-delimited field (wire type 2)."""
    return _varint(number << 3 | 2) + _varint(len(payload)) + payload


def timestamp_bytes(ns: int) -> bytes:
    """A ``google.protobuf.Timestamp`` (seconds = 1, nanos = 2) of an epoch time in ns."""
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return b"\x08" + _varint(sec) + b"\x10" + _varint(nsec)


def protobuf_channel(message: str) -> tuple[str, str, bytes, str]:
    """(schema name, encoding, data, message encoding) of ``foxglove.<message>`` for MCAP."""
    schema = getattr(require("foxglove.messages"), message).get_schema()
    return schema.name, schema.encoding, bytes(schema.data), "protobuf"


class TransformEncoder:
    """``foxglove.FrameTransforms`` bytes for a fixed list of (parent, child) frame pairs.

    The message's bytes are a template per timestamp length (the names and field keys never
    change); each message copies it and scatters the stamp and the 7 doubles of every
    transform into their places with numpy, so a message of ~40 frames costs a few array
    operations instead of one Python call per field."""

    def __init__(self, pairs: Sequence[tuple[str, str]]) -> None:
        self.pairs = tuple(pairs)
        self._names = [_field(2, p.encode()) + _field(3, c.encode()) for p, c in self.pairs]
        self._layouts: dict[int, tuple[NDArray[np.uint8], NDArray[np.intp], NDArray[np.intp]]] = {}

    def _layout(self, n_stamp: int) -> tuple[NDArray[np.uint8], NDArray[np.intp], NDArray[np.intp]]:
        out = self._layouts.get(n_stamp)
        if out is not None:
            return out
        blank = _field(1, b"\0" * (n_stamp - 2))  # the stamp field's key + length + body
        chunks: list[bytes] = []
        stamp_at: list[int] = []
        value_at: list[int] = []
        pos = 0
        for names in self._names:
            body_len = len(blank) + len(names) + 2 + _VEC.size + 2 + _QUAT.size
            head = b"\x0a" + _varint(body_len)
            start = pos + len(head)
            stamp_at.extend(range(start, start + len(blank)))
            vec_at = start + len(blank) + len(names) + 2
            quat_at = vec_at + _VEC.size + 2
            for k in range(3):
                value_at.extend(range(vec_at + 1 + 9 * k, vec_at + 9 + 9 * k))
            for k in range(4):
                value_at.extend(range(quat_at + 1 + 9 * k, quat_at + 9 + 9 * k))
            chunks.append(head + blank + names + b"\x22\x1b" + _VEC.pack(0x09, 0, 0x11, 0, 0x19, 0))
            chunks.append(b"\x2a\x24" + _QUAT.pack(0x09, 0, 0x11, 0, 0x19, 0, 0x21, 0))
            pos += len(chunks[-2]) + len(chunks[-1])
        out = (
            np.frombuffer(b"".join(chunks), np.uint8).copy(),
            np.asarray(stamp_at, np.intp),
            np.asarray(value_at, np.intp),
        )
        self._layouts[n_stamp] = out
        return out

    def encode(self, ns: int, values: NDArray[np.float64]) -> bytes:
        """One message, all transforms stamped ``ns``: ``values`` (n_pairs, 7) holds each
        pair's translation x, y, z and rotation x, y, z, w, in the order of ``pairs``."""
        stamp = _field(1, timestamp_bytes(ns))
        template, stamp_at, value_at = self._layout(len(stamp))
        buf = template.copy()
        buf[stamp_at] = np.tile(np.frombuffer(stamp, np.uint8), len(self.pairs))
        buf[value_at] = np.ascontiguousarray(values, dtype="<f8").view(np.uint8).reshape(-1)
        return buf.tobytes()
