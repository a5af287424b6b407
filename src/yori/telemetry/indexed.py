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
        return _index_pairs(self._stream, offset)[:, 0]

    def __iter__(self) -> Iterator[LogMessage]:
        import json

        channels = self._summary.channels
        present = {ch.topic for ch in channels.values()}
        # the JSON joint topics of a block log are its 50 Hz plot copies: the blocks hold every
        # sample (the reader prefers them), so the copies are not decoded
        skip = {t for t in ("/joint_states", "/joint_commands") if f"{t}/block" in present}
        wanted = {cid for cid, ch in channels.items() if ch.topic in self.topics - skip}
        blocks: dict[str, int] = {}
        for cid, log_time, data in self._messages(wanted):
            channel = channels[cid]
            if channel.message_encoding == BLOCK_ENCODING:
                n = int.from_bytes(data[6:8], "little")
                blocks[channel.topic] = blocks.get(channel.topic, 0) + n
                yield LogMessage(channel.topic, log_time, {}, bytes(data))
            elif channel.message_encoding == "json":
                yield LogMessage(channel.topic, log_time, json.loads(bytes(data)))
        self.counts.update(blocks)  # a block topic counts its samples, as the scanner does

    def _messages(self, wanted: set[int]) -> Iterator[tuple[int, int, memoryview]]:
        """``(channel id, log time, data)`` of the ``wanted`` channels' messages, in file
        order: each chunk that holds one is decompressed and only the messages its message
        indexes point at are parsed (the mcap reader parses every record of the chunk)."""
        for chunk in self._summary.chunk_indexes:
            cids = sorted(wanted & chunk.message_index_offsets.keys())
            if not cids:
                continue
            records = _chunk_records(self._stream, chunk)
            offsets = np.concatenate(
                [_index_pairs(self._stream, chunk.message_index_offsets[c])[:, 1] for c in cids]
            )
            for offset in np.sort(offsets).tolist():
                _, length, cid, _, log_time, _ = _MESSAGE.unpack_from(records, offset)
                start = offset + _MESSAGE.size
                yield cid, log_time, records[start : offset + 9 + length]


_MESSAGE = struct.Struct("<BQHIQQ")  # opcode, record length, channel, sequence, log/publish time
_CHUNK = struct.Struct("<BQQQQI")  # opcode, record length, start/end time, size, crc


def _index_pairs(stream: IO[bytes], offset: int) -> np.ndarray:
    """The ``(log time, offset in the chunk's records)`` rows of the message index at
    ``offset``."""
    stream.seek(offset)
    _, _, _, size = _INDEX.unpack(stream.read(_INDEX.size))
    return np.frombuffer(stream.read(size), dtype="<u8").reshape(-1, 2)


def _chunk_records(stream: IO[bytes], chunk: Any) -> memoryview:
    """The decompressed records of the chunk that ``chunk`` (a chunk index) points at."""
    stream.seek(chunk.chunk_start_offset)
    raw = memoryview(stream.read(chunk.chunk_length))
    _, _, _, _, size, _ = _CHUNK.unpack_from(raw)
    at = _CHUNK.size
    (name_len,) = struct.unpack_from("<I", raw, at)
    compression = bytes(raw[at + 4 : at + 4 + name_len]).decode()
    at += 4 + name_len
    (data_len,) = struct.unpack_from("<Q", raw, at)
    data = raw[at + 8 : at + 8 + data_len]
    if compression == "zstd":
        import zstandard

        return memoryview(zstandard.decompress(data, max_output_size=size))
    if compression == "lz4":
        import lz4.frame

        return memoryview(lz4.frame.decompress(data))
    if compression:
        from yori.exceptions import InvalidInputError

        raise InvalidInputError(f"run log chunk compressed with {compression!r}: not readable")
    return data


def read_indexed(path: Path, topics: Iterable[str]) -> tuple[IO[bytes], IndexedScan] | None:
    """An :class:`IndexedScan` of a finished log (and its open file, for the caller to close),
    or None when the log has no summary (a killed writer's)."""
    from mcap.reader import make_reader

    stream: IO[bytes] = open(path, "rb")  # noqa: SIM115 (returned to the caller)
    try:
        summary = make_reader(stream).get_summary()
    except Exception:  # no or a broken summary: the caller scans the records instead
        summary = None
    if summary is None or summary.statistics is None or not _indexed(summary):
        stream.close()
        return None
    return stream, IndexedScan(stream, summary, frozenset(topics))


def _indexed(summary: Any) -> bool:
    """Whether every message is in a chunk with message indexes (what :class:`IndexedScan`
    reads; an unchunked or unindexed file is scanned instead)."""
    chunks = summary.chunk_indexes
    if summary.statistics.message_count and not chunks:
        return False
    return all(c.message_index_offsets for c in chunks)  # a chunk holds at least one message
