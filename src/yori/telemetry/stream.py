"""`McapStream`: the MCAP file under a :class:`~yori.telemetry.writer.RunLog`.

It holds what the run's channels share: the ``mcap`` writer and its file, schema and channel
registration (JSON Schema channels of :mod:`.schemas` and typed channels with their own schema,
e.g. Foxglove's protobuf ``foxglove.FrameTransforms``), the signal hold around every mutation,
the optional writer thread, periodic flushes and the message counts. ``RunLog`` builds the
messages; this module only stores them.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import IO, Any

import yori
from yori._optional import require
from yori.exceptions import YoriError
from yori.telemetry.ownership import LogClaim
from yori.telemetry.schemas import (
    MESSAGE_ENCODING,
    SCHEMA_ENCODING,
    channel_for_topic,
    schema_bytes,
)
from yori.telemetry.signals import SignalHold
from yori.telemetry.writer_thread import WriterThread

__all__ = ["COMPRESSION", "McapStream", "RunLogError", "TypedChannel"]

COMPRESSION = ("zstd", "lz4", "none")


class RunLogError(YoriError):
    """The log file cannot be written (closed, or the disk refused)."""


TypedChannel = tuple[str, str, bytes, str]
"""A channel outside :mod:`.schemas`: (schema name, schema encoding, schema data, message
encoding); an empty schema name means no schema (MCAP schema id 0)."""


class McapStream:
    """One MCAP file being written: open, register, add, flush, finish. See the module doc."""

    def __init__(
        self,
        claim: LogClaim,
        *,
        chunk_size: int,
        flush_interval: float,
        compression: str,
        hold: SignalHold,
        queue_size: int,
    ) -> None:
        self.claim = claim
        self.path = claim.path
        self.hold = hold
        self._chunk_size = chunk_size
        self._flush_interval = flush_interval
        self._compression = compression
        self._queue_size = queue_size
        self.writer: Any = None
        self._stream: IO[bytes] | None = None
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._typed: dict[str, TypedChannel] = {}
        self.counts: dict[str, int] = {}
        self.broken = False
        self.worker: WriterThread | None = None
        self.dropped = 0
        self._last_flush = 0.0
        self.live: Any = None
        """A :class:`~yori.telemetry.live.LiveView` that gets a copy of every message, or None."""

    def declare(self, topic: str, channel: TypedChannel) -> None:
        """Give ``topic`` its own schema and encoding instead of :mod:`.schemas`' JSON."""
        self._typed[topic] = channel

    def open(self) -> None:
        mcap_writer = require("mcap.writer")
        compression = {
            "zstd": mcap_writer.CompressionType.ZSTD,
            "lz4": mcap_writer.CompressionType.LZ4,
            "none": mcap_writer.CompressionType.NONE,
        }[self._compression]
        try:
            self._stream = open(self.claim.part_path, "wb")  # noqa: SIM115 (closed in close())
        except OSError as exc:
            self.claim.release()
            raise RunLogError(f"cannot write the run log {self.path}: {exc}") from exc
        self.writer = mcap_writer.Writer(
            self._stream, chunk_size=self._chunk_size, compression=compression
        )
        self.writer.start(profile="", library=f"yori/{yori.__version__}")
        self._last_flush = time.monotonic()
        if self._queue_size > 0:
            self.worker = WriterThread(self._queue_size)

    def close(self) -> None:
        """Write what is queued, finish the file (unless a write broke it) and close it."""
        writer, stream = self.writer, self._stream
        try:
            worker, self.worker = self.worker, None
            if worker is not None:
                worker.stop()
                self.dropped = worker.dropped
                self.broken = self.broken or worker.error is not None
            if not self.broken and writer is not None:
                writer.finish()
        finally:
            self.writer = None
            self._stream = None
            if stream is not None:
                stream.close()

    def flush(self) -> None:
        """Close the current chunk and hand everything to the OS (a killed process keeps it)."""
        if self.writer is not None and not self.broken:
            self.guarded(self.writer.flush)
            self._last_flush = time.monotonic()

    def spec(self, topic: str) -> TypedChannel:
        """(schema name, schema encoding, schema data, message encoding) of ``topic``."""
        typed = self._typed.get(topic)
        if typed is not None:
            return typed
        spec = channel_for_topic(topic)
        return spec.schema_name, SCHEMA_ENCODING, schema_bytes(spec.schema_name), MESSAGE_ENCODING

    def _register(self, topic: str) -> int:
        name, encoding, data, message_encoding = self.spec(topic)
        schema_id = self._schemas.get(name, 0) if name else 0
        if name and not schema_id:
            schema_id = self.writer.register_schema(name, encoding, data)
            self._schemas[name] = schema_id
        cid: int = self.writer.register_channel(topic, message_encoding, schema_id)
        self._channels[topic] = cid
        return cid

    def put(self, topic: str, ns: int, data: bytes, droppable: bool) -> bool:
        """Add one encoded message (the hot path: keep it lean); False if dropped."""

        def add() -> None:
            cid = self._channels.get(topic)
            if cid is None:
                cid = self._register(topic)
            self.writer.add_message(cid, ns, data, ns)

        if not self.guarded(add, droppable=droppable):
            return False
        if self.live is not None:
            self.live.publish(topic, self.spec(topic), data, ns)
        self.counts[topic] = self.counts.get(topic, 0) + 1
        if time.monotonic() - self._last_flush >= self._flush_interval:
            self.flush()
        return True

    def guarded(self, fn: Callable[[], Any], droppable: bool = False) -> bool:
        """Run one writer mutation with signals held (or queue it for the writer thread, where
        a full queue drops a ``droppable`` sample); a failure marks the writer broken. Returns
        whether the mutation was taken."""
        if self.broken:
            raise RunLogError(f"the run log {self.path} failed earlier; it is closed as it is")
        worker = self.worker
        if worker is not None:
            if worker.error is not None:
                self.broken = True
                raise RunLogError(f"cannot write the run log {self.path}: {worker.error}")
            return worker.submit(fn, droppable)
        hold = self.hold
        hold.busy = True
        try:
            fn()
        except BaseException as exc:
            self.broken = True
            if isinstance(exc, OSError):
                raise RunLogError(f"cannot write the run log {self.path}: {exc}") from exc
            raise
        finally:
            hold.busy = False
        if hold.pending and not hold.closing:
            hold.release()
        return True
