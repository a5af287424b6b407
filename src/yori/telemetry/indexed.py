"""Read chosen topics of a finished log through its summary section and indexes (no full scan).

``yori-cli log info`` needs the events, faults, report and joint samples, plus every topic's
message count and time span. A finished log's summary holds the counts (statistics) and, per
chunk, where each channel's message index is; the first and last index of a channel give its
first and last log time exactly. Only the chosen topics are decoded. A killed writer's log has
no summary: :func:`read_indexed` returns None and the caller scans the file instead.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np

from yori.telemetry.blocks import BLOCK_ENCODING
from yori.telemetry.records import LogMessage

__all__ = ["IndexedScan", "read_indexed"]

_INDEX = struct.Struct("<BQHI")  # opcode, record length, channel id, records length


class IndexedScan:
    """The chosen topics' messages and every topic's counts and log-time span (a scanner's
    interface: ``complete``, ``error``, ``counts``, ``times``)."""

    def __init__(self, stream: IO[bytes], summary: Any, topics: frozenset[str]) -> None:
        self._stream = stream
        self._summary = summary
        self.topics = topics
        self.complete = True
        self.error: str | None = None
        self.counts: dict[str, int] = {}
        self.times: dict[str, tuple[int, int]] = {}
        channels = summary.channels
        stats = summary.statistics.channel_message_counts
        for cid, n in stats.items():
            topic = channels[cid].topic
            self.counts[topic] = self.counts.get(topic, 0) + n
            span = self._span(cid)
            if span is not None:
                self.times[topic] = span

    def _span(self, cid: int) -> tuple[int, int] | None:
        chunks = [c for c in self._summary.chunk_indexes if cid in c.message_index_offsets]
        if not chunks:
            return None
        first = self._log_times(chunks[0].message_index_offsets[cid])
        last = self._log_times(chunks[-1].message_index_offsets[cid])
        return int(first.min()), int(last.max())

    def _log_times(self, offset: int) -> np.ndarray:
        self._stream.seek(offset)
        head = self._stream.read(_INDEX.size)
        _, _, _, size = _INDEX.unpack(head)
        pairs = np.frombuffer(self._stream.read(size), dtype="<u8").reshape(-1, 2)
        return pairs[:, 0]

    def __iter__(self) -> Iterator[LogMessage]:
        import json

        from mcap.reader import make_reader

        self._stream.seek(0)
        reader = make_reader(self._stream)
        blocks: dict[str, int] = {}
        for _, channel, message in reader.iter_messages(
            topics=sorted(self.topics), log_time_order=False
        ):
            if channel.message_encoding == BLOCK_ENCODING:
                n = int.from_bytes(message.data[6:8], "little")
                blocks[channel.topic] = blocks.get(channel.topic, 0) + n
                yield LogMessage(channel.topic, message.log_time, {}, message.data)
            elif channel.message_encoding == "json":
                yield LogMessage(channel.topic, message.log_time, json.loads(message.data))
        self.counts.update(blocks)  # a block topic counts its samples, as the scanner does


def read_indexed(path: Path, topics: Iterable[str]) -> tuple[IO[bytes], IndexedScan] | None:
    """An :class:`IndexedScan` of a finished log (and its open file, for the caller to close),
    or None when the log has no summary (a killed writer's)."""
    from mcap.reader import make_reader

    stream: IO[bytes] = open(path, "rb")  # noqa: SIM115 (returned to the caller)
    try:
        summary = make_reader(stream).get_summary()
    except Exception:  # no or a broken summary: the caller scans the records instead
        summary = None
    if summary is None or summary.statistics is None:
        stream.close()
        return None
    return stream, IndexedScan(stream, summary, frozenset(topics))
