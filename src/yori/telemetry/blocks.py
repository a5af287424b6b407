"""Compact blocks of the 1 kHz joint channels: many ticks per message, binary, column-wise.

One JSON message per tick costs most of a 1 ms tick to encode and most of a log's bytes, so the
full-rate joint states and commands go into blocks of up to ``ticks`` samples
(``/joint_states/block``, ``/joint_commands/block``): a tick only copies its arrays into a
buffer; a full block (or one cut short by an event, a flush or the end of the log) is encoded
at once. Readers: :func:`decode_block` (``yori.telemetry.read_log`` uses it); Foxglove plots the
JSON ``/joint_states`` / ``/joint_commands`` the writer keeps at ``plot_rate``.

Block layout (message encoding ``yori.block/1``, little-endian, no schema record)::

    magic  4s  b"YJB1"
    kind   u8  0 joint states, 1 joint commands
    width  u8  bytes per value: 4 (float32) or 8 (float64)
    ticks  u16 samples in the block
    joints u16 values per sample
    fields u16 bit i set: field i of the kind's FIELDS is present
    t      f64[ticks]                  sample times, exact
    fresh  u8[ticks]                   joint states only
    then per present field: values[joints][ticks] (joint-major), byte-shuffled (all first
    bytes of the values, then all second bytes, ...), which zstd compresses 1.5-2x better
    than the plain floats of a smooth signal. NaN marks a value not given at that tick.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError

__all__ = [
    "BLOCK_ENCODING",
    "COMMAND_FIELDS",
    "STATE_FIELDS",
    "Block",
    "BlockBuffer",
    "decode_block",
]

BLOCK_ENCODING = "yori.block/1"
STATE_FIELDS = ("q", "dq", "tau", "temperature")
COMMAND_FIELDS = ("tau_ff", "q", "dq", "kp", "kd", "tau_applied")
_HEADER = struct.Struct("<4sBBHHH")
_MAGIC = b"YJB1"
FloatArray = NDArray[np.float64]


class Block:
    """A decoded block: ``t`` (n,), ``fields`` name -> (n, joints) (NaN where not given),
    ``fresh`` (n,) for joint states (None for commands)."""

    __slots__ = ("fields", "fresh", "kind", "t")

    def __init__(
        self,
        kind: int,
        t: FloatArray,
        fields: dict[str, FloatArray],
        fresh: NDArray[np.bool_] | None,
    ) -> None:
        self.kind = kind
        self.t = t
        self.fields = fields
        self.fresh = fresh


class BlockBuffer:
    """Collects up to ``ticks`` samples of one kind; :meth:`encode` empties it."""

    def __init__(self, kind: int, joints: int, ticks: int = 50, width: int = 4) -> None:
        if not 1 <= ticks <= 65535:
            raise InvalidInputError(f"telemetry: block_ticks must be 1..65535, got {ticks}")
        self.kind = kind
        self.names = STATE_FIELDS if kind == 0 else COMMAND_FIELDS
        self.joints = joints
        self.ticks = ticks
        self._dtype = np.dtype("<f4" if width == 4 else "<f8")
        self._t = np.empty(ticks)
        self._fresh = np.ones(ticks, dtype=np.uint8)
        self._values = np.full((len(self.names), ticks, joints), np.nan)
        self._present = [False] * len(self.names)
        self.n = 0
        self.t0 = 0.0

    def add(self, t: float, arrays: Sequence[ArrayLike | None], fresh: bool = True) -> bool:
        """Add one sample (one array or None per field); True when the block is full."""
        k = self.n
        if k == 0:
            self.t0 = t
        self._t[k] = t
        self._fresh[k] = fresh
        values, present = self._values, self._present
        for i, a in enumerate(arrays):
            if a is None:
                values[i, k] = np.nan
                continue
            try:
                values[i, k] = a
            except ValueError:
                n = np.size(a)
                raise InvalidInputError(
                    f"telemetry: {self.names[i]} has {n} values for {self.joints} joints"
                ) from None
            present[i] = True
        self.n = k + 1
        return self.n >= self.ticks

    def encode(self) -> bytes:
        """The block's bytes (see the module doc); the buffer is empty afterwards."""
        n = self.n
        mask = sum(1 << i for i, p in enumerate(self._present) if p)
        parts = [
            _HEADER.pack(_MAGIC, self.kind, self._dtype.itemsize, n, self.joints, mask),
            self._t[:n].astype("<f8").tobytes(),
        ]
        if self.kind == 0:
            parts.append(self._fresh[:n].tobytes())
        for i, present in enumerate(self._present):
            if present:
                cols = np.ascontiguousarray(self._values[i, :n].T, dtype=self._dtype)
                raw = cols.view(np.uint8).reshape(-1, self._dtype.itemsize)
                parts.append(raw.T.tobytes())
        self.n = 0
        self._present = [False] * len(self.names)
        self._values.fill(np.nan)
        return b"".join(parts)


def decode_block(data: bytes) -> Block:
    """The samples of one block message."""
    if len(data) < _HEADER.size:
        raise InvalidInputError("telemetry: a joint block shorter than its header")
    magic, kind, width, n, joints, mask = _HEADER.unpack_from(data)
    if magic != _MAGIC or kind not in (0, 1) or width not in (4, 8):
        raise InvalidInputError(f"telemetry: not a yori joint block (header {data[:8]!r})")
    names = STATE_FIELDS if kind == 0 else COMMAND_FIELDS
    at = _HEADER.size
    t = np.frombuffer(data, "<f8", n, at).astype(float)
    at += 8 * n
    fresh = None
    if kind == 0:
        fresh = np.frombuffer(data, np.uint8, n, at).astype(bool)
        at += n
    dtype = np.dtype("<f4" if width == 4 else "<f8")
    size = n * joints * width
    fields: dict[str, FloatArray] = {}
    for i, name in enumerate(names):
        if not mask >> i & 1:
            continue
        if at + size > len(data):
            raise InvalidInputError("telemetry: a joint block ends inside its values")
        raw = np.frombuffer(data, np.uint8, size, at).reshape(width, -1).T
        cols = np.ascontiguousarray(raw).view(dtype).reshape(joints, n)
        fields[name] = cols.T.astype(float)
        at += size
    return Block(kind, t, fields, fresh)
