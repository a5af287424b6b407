"""Read a run log back: :func:`read_log` (typed) and :class:`LogScanner` (raw messages).

The reader walks the file's records in order (``mcap.stream_reader.StreamReader``) instead of
seeking through the summary, so it reads a finished log and a log whose writer was killed alike:
for the latter it stops at the first incomplete record, keeps everything before it and says so
(``LogData.complete`` False, ``LogData.error`` the reason). Foxglove and the ``mcap`` CLI read
finished logs through the summary; ``mcap recover`` also repairs a killed one.
"""

from __future__ import annotations

import json
import struct
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np

from yori._optional import require
from yori.exceptions import InvalidInputError
from yori.telemetry.blocks import BLOCK_ENCODING, decode_block
from yori.telemetry.indexed import IndexedScan, read_indexed
from yori.telemetry.records import (
    ApplianceRecord,
    EventRecord,
    FaultRecord,
    JointSeries,
    LogData,
    LogMessage,
    PoseSeries,
)
from yori.telemetry.schemas import OBJECT_POSE_PATTERN, EventKind
from yori.telemetry.steps import segment_steps

__all__ = ["LogReadError", "LogScanner", "read_log"]


class LogReadError(InvalidInputError):
    """The file is not a readable MCAP run log."""


class LogScanner:
    """Iterate over the decoded messages of a log, in file order.

    After iteration ``complete`` says whether the footer was reached and ``error`` why reading
    stopped early (None otherwise). Messages on channels whose encoding is not JSON are skipped.
    """

    def __init__(self, path: str | Path, topics: Iterable[str] | None = None) -> None:
        self.path = Path(path)
        self.topics = None if topics is None else frozenset(topics)
        self.complete = False
        self.error: str | None = None
        self.metadata: dict[str, dict[str, str]] = {}
        self.counts: dict[str, int] = {}
        """Samples per topic (a joint block counts its ticks), every topic, read or not."""
        self.times: dict[str, tuple[int, int]] = {}
        """First and last MCAP log time (ns) per topic."""

    def _count(self, topic: str, encoding: str, record: Any) -> None:
        n = 1
        if encoding == BLOCK_ENCODING and len(record.data) >= 10:
            n = int.from_bytes(record.data[6:8], "little")
        self.counts[topic] = self.counts.get(topic, 0) + n
        lo, hi = self.times.get(topic, (record.log_time, record.log_time))
        self.times[topic] = (min(lo, record.log_time), max(hi, record.log_time))

    def _message(self, channels: dict[int, tuple[str, str]], record: Any) -> LogMessage | None:
        """The message of one MCAP message record (counted), or None when it is on an unknown
        channel, a topic not asked for, or not JSON/blocks (e.g. the protobuf 3D channels)."""
        found = channels.get(record.channel_id)
        if found is None:
            return None
        topic, encoding = found
        self._count(topic, encoding, record)
        if self.topics is not None and topic not in self.topics:
            return None
        if encoding == BLOCK_ENCODING:
            return LogMessage(topic, record.log_time, {}, record.data)
        if encoding != "json":
            return None
        try:
            data = json.loads(record.data)
        except ValueError:
            return None
        return LogMessage(topic, record.log_time, data)

    def __iter__(self) -> Iterator[LogMessage]:
        require("mcap")
        from mcap import records as rec
        from mcap.exceptions import InvalidMagic, McapError
        from mcap.stream_reader import StreamReader

        recoverable: tuple[type[BaseException], ...] = (
            McapError,
            struct.error,
            ValueError,
            EOFError,
            RuntimeError,
            *_decompression_errors(),
        )
        check_regular(self.path)
        try:
            stream: IO[bytes] = open(self.path, "rb")  # noqa: SIM115 (closed below)
        except OSError as exc:
            raise LogReadError(f"cannot read the run log {self.path}: {exc}") from exc
        channels: dict[int, tuple[str, str]] = {}
        seen_any = footer_seen = False
        with stream:
            records = StreamReader(stream, validate_crcs=True).records
            while True:
                try:
                    record = next(records)
                except StopIteration:
                    self.complete = footer_seen
                    break
                except InvalidMagic as exc:
                    raise LogReadError(f"{self.path} is not an MCAP file: {exc}") from exc
                except recoverable as exc:
                    if not seen_any:
                        raise LogReadError(
                            f"{self.path} is not a readable MCAP file: {exc!r}"
                        ) from exc
                    why = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
                    self.error = f"log ends early (truncated or corrupt): {why}"
                    return
                seen_any = True
                if isinstance(record, rec.Channel):
                    channels[record.id] = (record.topic, record.message_encoding)
                elif isinstance(record, rec.Message):
                    message = self._message(channels, record)
                    if message is not None:
                        yield message
                elif isinstance(record, rec.Metadata):
                    self.metadata[record.name] = dict(record.metadata)
                elif isinstance(record, rec.Footer):
                    footer_seen = True


def check_regular(path: Path) -> None:
    """Refuse what is not a regular file before opening it (a FIFO would block, a device
    would never end); a missing log whose killed writer left ``<log>.part`` says so."""
    import os
    import stat

    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        part = path.with_name(path.name + ".part")
        hint = f" (a run that did not finish left {part}: read that)" if part.is_file() else ""
        raise LogReadError(f"cannot read the run log {path}: no such file{hint}") from None
    except OSError as exc:
        raise LogReadError(f"cannot read the run log {path}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        what = "a folder" if stat.S_ISDIR(mode) else "a pipe or device"
        raise LogReadError(f"{path} is {what}, not a run log; give the .mcap file of a run")


def _decompression_errors() -> tuple[type[BaseException], ...]:
    out: list[type[BaseException]] = []
    try:
        import zstandard

        out.append(zstandard.ZstdError)
    except ImportError:  # pragma: no cover - mcap ships with zstandard
        pass
    return tuple(out)


class _Rows:
    """Accumulates equal-length rows into numpy blocks (a 1 kHz log has 10^5..10^6 rows)."""

    BLOCK = 4096

    def __init__(self, width: int) -> None:
        self.width = width
        self._rows: list[list[float | None]] = []
        self._blocks: list[np.ndarray] = []

    def add(self, row: list[float | None] | None) -> None:
        if row is None or len(row) != self.width:
            row = [None] * self.width
        self._rows.append(row)
        if len(self._rows) >= self.BLOCK:
            self._seal()

    def _seal(self) -> None:
        if self._rows:
            self._blocks.append(np.array(self._rows, dtype=float).reshape(-1, self.width))
            self._rows = []

    def array(self) -> np.ndarray:
        self._seal()
        if not self._blocks:
            return np.zeros((0, self.width))
        return np.concatenate(self._blocks, axis=0)


class _Poses:
    def __init__(self, frame_id: str) -> None:
        self.frame_id = frame_id
        self.t: list[float] = []
        self.rows = _Rows(7)

    def add(self, m: dict[str, Any]) -> None:
        p, o = m["pose"]["position"], m["pose"]["orientation"]
        self.t.append(float(m["t"]))
        self.rows.add([p["x"], p["y"], p["z"], o["x"], o["y"], o["z"], o["w"]])

    def series(self) -> PoseSeries:
        a = self.rows.array()
        return PoseSeries(self.frame_id, np.array(self.t, dtype=float), a[:, :3], a[:, 3:])


def read_log(path: str | Path, topics: Iterable[str] | None = None) -> LogData:
    """Read a run log into typed values (see :class:`LogData`).

    ``topics``: decode only these (``yori-cli log info`` skips the poses and appliances);
    ``counts`` and ``spans`` still cover every topic (from the records' log times)."""
    path = Path(path)
    if topics is not None:  # a finished log: through its summary and indexes
        check_regular(path)
        found = read_indexed(path, topics)
        if found is not None:
            stream, indexed = found
            with stream:
                out = _Collector()
                for m in indexed:
                    out.add(m)
                return out.finish(path, indexed)
    scan = LogScanner(path, topics)
    out = _Collector()
    for m in scan:
        out.add(m)
    return out.finish(path, scan)


class _Collector:
    """The values of one pass over a log, one small handler per channel."""

    def __init__(self) -> None:
        self.run: dict[str, Any] | None = None
        self.plan: Any = None
        self.report: Any = None
        self.names: tuple[str, ...] | None = None
        self.js_t: list[float] = []
        self.js: dict[str, _Rows] = {}
        self.cmd_t: list[float] = []
        self.cmd: dict[str, _Rows] = {}
        self.blocks: dict[int, list[Any]] = {0: [], 1: []}
        self.poses: dict[str, _Poses] = {}
        self.events: list[EventRecord] = []
        self.faults: list[FaultRecord] = []
        self.appliances: list[ApplianceRecord] = []

    def add(self, m: LogMessage) -> None:
        topic, d = m.topic, m.data
        if m.raw is not None:
            block = decode_block(m.raw)
            self.blocks[block.kind].append(block)
        elif topic == "/joint_states":
            self._joint_state(d)
        elif topic == "/joint_commands":
            self._joint_command(d)
        elif topic.endswith("/tool_pose") or OBJECT_POSE_PATTERN.match(topic):
            self.poses.setdefault(topic, _Poses(str(d.get("frame_id", "")))).add(d)
        elif topic == "/events":
            self.events.append(_event(d))
        elif topic == "/faults":
            self.faults.append(
                FaultRecord(float(d["t"]), d.get("joint"), d["code"], d["reason"], d["details"])
            )
        elif topic == "/appliances":
            self.appliances.append(
                ApplianceRecord(float(d["t"]), d["appliance"], d["type"], d["status"])
            )
        elif topic == "/run":
            self.run = d
            if self.names is None:
                self.names = tuple(d.get("joint_names", ()))
        elif topic == "/plan":
            self.plan = d.get("plan")
        elif topic == "/report":
            self.report = d.get("report")

    def _joint_state(self, d: dict[str, Any]) -> None:
        if self.names is None:
            self.names = tuple(d["names"])
        if not self.js:
            self.js = {k: _Rows(len(self.names)) for k in ("q", "dq", "tau")}
        self.js_t.append(float(d["t"]))
        for k, rows in self.js.items():
            rows.add(d.get(k))

    def _joint_command(self, d: dict[str, Any]) -> None:
        if not self.cmd:
            n = len(self.names or ()) or len(d["tau_ff"])
            self.cmd = {k: _Rows(n) for k in ("tau_ff", "tau_applied")}
        self.cmd_t.append(float(d["t"]))
        for k, rows in self.cmd.items():
            rows.add(d.get(k))

    def _joints(self, names: tuple[str, ...]) -> JointSeries:
        states = self.blocks[0]
        if states:
            n = len(names)
            t = np.concatenate([b.t for b in states])
            cols = {k: _stack(states, k, n) for k in ("q", "dq", "tau")}
            return JointSeries(names, t, cols["q"], cols["dq"], cols["tau"])
        if self.js:
            js = self.js
            return JointSeries(
                names, np.array(self.js_t), js["q"].array(), js["dq"].array(), js["tau"].array()
            )
        return JointSeries.empty(names)

    def _commands(self, n: int) -> dict[str, np.ndarray]:
        commands = self.blocks[1]
        if commands:
            t = np.concatenate([b.t for b in commands])
            return {"t": t, **{k: _stack(commands, k, n) for k in ("tau_ff", "tau_applied")}}
        return {
            "t": np.array(self.cmd_t, dtype=float),
            **{k: r.array() for k, r in self.cmd.items()},
        }

    def finish(self, path: Path, scan: LogScanner | IndexedScan) -> LogData:
        names = self.names or ()
        start_ns = None
        if self.run is not None:
            ts = self.run["timestamp"]
            start_ns = int(ts["sec"]) * 1_000_000_000 + int(ts["nsec"])
        origin = start_ns if start_ns is not None else 0
        spans = {
            k: ((lo - origin) * 1e-9, (hi - origin) * 1e-9) for k, (lo, hi) in scan.times.items()
        }
        joints = self._joints(names)
        if len(joints) and "/joint_states/block" in spans:  # a block is stamped at its first tick
            spans["/joint_states/block"] = (float(joints.t[0]), float(joints.t[-1]))
        commands = self._commands(len(names))
        if len(commands["t"]) and "/joint_commands/block" in spans:
            spans["/joint_commands/block"] = (float(commands["t"][0]), float(commands["t"][-1]))
        timed = [v for k, v in spans.items() if k not in ("/run", "/scene")]
        return LogData(
            path=path,
            complete=scan.complete,
            error=scan.error,
            run=self.run,
            plan=self.plan,
            report=self.report,
            joints=joints,
            commands=commands,
            poses={k: v.series() for k, v in self.poses.items()},
            events=tuple(self.events),
            faults=tuple(self.faults),
            appliances=tuple(self.appliances),
            steps=segment_steps(self.events),
            counts=dict(scan.counts),
            spans=spans,
            start_ns=start_ns,
            t_range=(min(v[0] for v in timed), max(v[1] for v in timed)) if timed else None,
        )


def _stack(blocks: list[Any], key: str, n: int) -> np.ndarray:
    """One field of consecutive blocks as (N, n); NaN where a block lacks the field."""
    parts = [b.fields.get(key, np.full((len(b.t), n), np.nan)) for b in blocks]
    return np.concatenate(parts, axis=0) if parts else np.zeros((0, n))


def _event(d: dict[str, Any]) -> EventRecord:
    return EventRecord(
        t=float(d["t"]),
        kind=EventKind(d["kind"]),
        step_id=d.get("step_id"),
        step_name=d.get("step_name"),
        source=d.get("source"),
        arms=tuple(d.get("arms", ())),
        message=d.get("message", ""),
        details=d.get("details", {}),
    )
