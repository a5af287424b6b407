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
        channels: dict[int, str] = {}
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
                    if record.message_encoding == "json":
                        channels[record.id] = record.topic
                elif isinstance(record, rec.Message):
                    topic = channels.get(record.channel_id)
                    if topic is None or (self.topics is not None and topic not in self.topics):
                        continue
                    try:
                        data = json.loads(record.data)
                    except ValueError:
                        continue
                    yield LogMessage(topic, record.log_time, data)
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


def read_log(path: str | Path) -> LogData:
    """Read a whole run log into typed values (see :class:`LogData`).

    Long because it is one pass over the file, one short branch per channel."""
    scan = LogScanner(path)
    counts: dict[str, int] = {}
    spans: dict[str, tuple[float, float]] = {}
    run: dict[str, Any] | None = None
    plan: Any = None
    report: Any = None
    names: tuple[str, ...] | None = None
    js_t: list[float] = []
    js: dict[str, _Rows] = {}
    cmd_t: list[float] = []
    cmd: dict[str, _Rows] = {}
    poses: dict[str, _Poses] = {}
    events: list[EventRecord] = []
    faults: list[FaultRecord] = []
    appliances: list[ApplianceRecord] = []
    t_lo, t_hi = np.inf, -np.inf

    def width() -> int:
        return len(names or ())

    for m in scan:
        topic, d = m.topic, m.data
        counts[topic] = counts.get(topic, 0) + 1
        t = d.get("t")
        if isinstance(t, int | float):
            t = float(t)
            t_lo, t_hi = min(t_lo, t), max(t_hi, t)
            lo, hi = spans.get(topic, (t, t))
            spans[topic] = (min(lo, t), max(hi, t))
        if topic == "/joint_states":
            if names is None:
                names = tuple(d["names"])
            if not js:
                js = {k: _Rows(width()) for k in ("q", "dq", "tau")}
            js_t.append(float(d["t"]))
            for k, rows in js.items():
                rows.add(d.get(k))
        elif topic == "/joint_commands":
            if names is None and run is not None:
                names = tuple(run["joint_names"])
            if not cmd:
                n = width() or len(d["tau_ff"])
                cmd = {k: _Rows(n) for k in ("tau_ff", "tau_applied")}
            cmd_t.append(float(d["t"]))
            for k, rows in cmd.items():
                rows.add(d.get(k))
        elif topic.endswith("/tool_pose") or OBJECT_POSE_PATTERN.match(topic):
            poses.setdefault(topic, _Poses(str(d.get("frame_id", "")))).add(d)
        elif topic == "/events":
            events.append(_event(d))
        elif topic == "/faults":
            faults.append(
                FaultRecord(float(d["t"]), d.get("joint"), d["code"], d["reason"], d["details"])
            )
        elif topic == "/appliances":
            appliances.append(
                ApplianceRecord(float(d["t"]), d["appliance"], d["type"], d["status"])
            )
        elif topic == "/run":
            run = d
            if names is None:
                names = tuple(d.get("joint_names", ()))
        elif topic == "/plan":
            plan = d.get("plan")
        elif topic == "/report":
            report = d.get("report")

    names = names or ()
    if js:
        joints = JointSeries(
            names, np.array(js_t), js["q"].array(), js["dq"].array(), js["tau"].array()
        )
    else:
        joints = JointSeries.empty(names)
    commands = {"t": np.array(cmd_t, dtype=float), **{k: r.array() for k, r in cmd.items()}}
    start_ns = None
    if run is not None:
        ts = run["timestamp"]
        start_ns = int(ts["sec"]) * 1_000_000_000 + int(ts["nsec"])
    return LogData(
        path=Path(path),
        complete=scan.complete,
        error=scan.error,
        run=run,
        plan=plan,
        report=report,
        joints=joints,
        commands=commands,
        poses={k: v.series() for k, v in poses.items()},
        events=tuple(events),
        faults=tuple(faults),
        appliances=tuple(appliances),
        steps=segment_steps(events),
        counts=counts,
        spans=spans,
        start_ns=start_ns,
        t_range=None if t_lo > t_hi else (float(t_lo), float(t_hi)),
    )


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
