"""`RunLog`: the MCAP log every run writes (see :mod:`yori.telemetry.schemas` for channels).

Usage::

    with RunLog("runs/steak.mcap", backend.joint_names) as log:
        log.metadata(recipe="recipes/steak_frites.yaml", backend="sim")
        log.plan(plan)
        log.event("run_started", t=0.0)
        ...                                  # every control tick:
        log.joint_state(state)
        log.joint_command(state.t, command, applied=command.effort(state.q, state.dq))
        log.tool_pose("left", state.t, T_left)

Decisions:

- *Crash safety.* Leaving the ``with`` block always finishes the file (summary, indexes,
  footer), also on an exception, ``KeyboardInterrupt`` or ``SystemExit``; on such an exit the
  log records an ``interrupted`` event (KeyboardInterrupt/SystemExit) and a ``run_finished``
  event with ``details.status`` ``interrupted`` or ``error`` unless one was already written.
  While the log is open in the main thread, SIGINT/SIGTERM arriving *during* a write are held
  until the write is complete (then the previous handler runs), so an interrupt never leaves a
  half-built chunk behind.
- *Killed process.* Chunks are closed and flushed to the OS every ``flush_interval`` seconds of
  wall time, whenever a chunk reaches ``chunk_size`` bytes, and after every event and fault, so a
  process killed with SIGKILL leaves a file that :func:`yori.telemetry.reader.read_log` reads up
  to the last flushed chunk (it reads records in order and needs no summary).
- *Rates.* High-rate channels are downsampled by their own ``t``: joint states at ``joint_rate``
  and commands at ``command_rate`` (1 kHz default: every tick of the 1 kHz loop), tool and
  object poses at
  ``pose_rate`` (100 Hz), appliance status at ``appliance_rate`` (10 Hz, and at once whenever a
  non-numeric status field changes). ``None`` writes every sample.
- *Numbers.* Joint arrays are written with ``digits`` significant digits: 17 (default) is
  exact for float64; 9 (float32-exact) halves the file. Non-finite numbers become null.
- *Clock.* ``t`` is seconds since the backend connected; MCAP log times and the Foxglove
  ``timestamp`` are ``start_ns`` (wall clock at :meth:`open`, or given) plus ``t``.
"""

from __future__ import annotations

import json
import math
import signal
import threading
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import FrameType, TracebackType
from typing import IO, Any

from numpy.typing import ArrayLike

import yori
from yori._optional import require
from yori.exceptions import InvalidInputError, YoriError
from yori.hardware.backend import BackendFault, JointCommand, JointState
from yori.telemetry import messages as msg
from yori.telemetry.schemas import (
    MESSAGE_ENCODING,
    SCHEMA_ENCODING,
    EventKind,
    channel_for_topic,
    object_pose_topic,
    schema_bytes,
    tool_pose_topic,
)

__all__ = ["RunLog", "RunLogError"]

_COMPRESSION = ("zstd", "lz4", "none")
_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class RunLogError(YoriError):
    """The log file cannot be written (closed, or the disk refused)."""


class RunLog:
    """A context manager writing one run's MCAP log. Construction does no I/O."""

    def __init__(
        self,
        path: str | Path,
        joint_names: Sequence[str],
        *,
        start_ns: int | None = None,
        joint_rate: float | None = 1000.0,
        command_rate: float | None = 1000.0,
        pose_rate: float | None = 100.0,
        appliance_rate: float | None = 10.0,
        digits: int = 17,
        chunk_size: int = 256 * 1024,
        flush_interval: float = 1.0,
        compression: str = "zstd",
        defer_signals: bool = True,
    ) -> None:
        if compression not in _COMPRESSION:
            raise InvalidInputError(f"compression {compression!r}: choose one of {_COMPRESSION}")
        rates = {
            "joint": joint_rate,
            "command": command_rate,
            "pose": pose_rate,
            "appliance": appliance_rate,
        }
        for name, rate in rates.items():
            if rate is not None and not rate > 0:
                raise InvalidInputError(f"{name}_rate must be positive or None, got {rate}")
        self.path = Path(path)
        self.joint_names = tuple(joint_names)
        self.start_ns = start_ns
        self._periods = {k: 1.0 / r if r else 0.0 for k, r in rates.items()}
        self._enc = msg.FastEncoder(self.joint_names, digits)
        self._chunk_size = chunk_size
        self._flush_interval = flush_interval
        self._compression = compression
        self._defer_signals = defer_signals
        self._writer: Any = None
        self._stream: IO[bytes] | None = None
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._last: dict[str, float] = {}
        self._discrete: dict[str, tuple[tuple[str, Any], ...]] = {}
        self._counts: dict[str, int] = {}
        self._t = 0.0
        self._last_flush = 0.0
        self._busy = False
        self._closing = False
        self._broken = False
        self._pending: list[tuple[int, FrameType | None]] = []
        self._previous: dict[int, Any] = {}
        self._finished_run = False
        self._interrupted = False

    # ------------------------------------------------------------ life cycle

    @property
    def is_open(self) -> bool:
        return self._writer is not None

    @property
    def counts(self) -> Mapping[str, int]:
        """Messages written so far per topic."""
        return dict(self._counts)

    def open(self) -> RunLog:
        """Create the file and start the MCAP stream."""
        if self._writer is not None:
            return self
        mcap_writer = require("mcap.writer")
        if self.start_ns is None:
            self.start_ns = time.time_ns()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        compression = {
            "zstd": mcap_writer.CompressionType.ZSTD,
            "lz4": mcap_writer.CompressionType.LZ4,
            "none": mcap_writer.CompressionType.NONE,
        }[self._compression]
        try:
            self._stream = open(self.path, "wb")  # noqa: SIM115 (closed in close())
        except OSError as exc:
            raise RunLogError(f"cannot write the run log {self.path}: {exc}") from exc
        self._writer = mcap_writer.Writer(
            self._stream, chunk_size=self._chunk_size, compression=compression
        )
        self._writer.start(profile="", library=f"yori/{yori.__version__}")
        self._last_flush = time.monotonic()
        self._install_signal_handlers()
        return self

    def __enter__(self) -> RunLog:
        return self.open()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._closing = True  # hold signals until the file is finished
        try:
            if exc is not None and self.is_open and not self._broken:
                self._record_abort(exc)
        finally:
            self.close()

    def _record_abort(self, exc: BaseException) -> None:
        interrupt = isinstance(exc, KeyboardInterrupt) or (
            isinstance(exc, SystemExit) and exc.code not in (0, None)
        )
        text = f"{type(exc).__name__}: {exc}".rstrip(": ")
        if interrupt and not self._interrupted:
            self.event(EventKind.INTERRUPTED, message=text)
        if not self._finished_run:
            status = "interrupted" if interrupt else "error"
            self.event(
                EventKind.RUN_FINISHED, message=f"run aborted: {text}", details={"status": status}
            )

    def close(self) -> None:
        """Finish the MCAP (summary, indexes, footer) and close the file. Idempotent.

        If a write itself failed half-way the writer's state cannot be trusted; then the file is
        closed without a summary and stays readable up to the last flushed chunk.
        """
        writer, stream = self._writer, self._stream
        if writer is None:
            return
        self._busy = True  # hold signals while finishing
        try:
            if not self._broken:
                writer.finish()
        finally:
            self._writer = None
            self._stream = None
            try:
                if stream is not None:
                    stream.close()
            finally:
                previous = self._restore_signal_handlers()
                self._busy = False
                self._closing = False
                if self._pending:
                    self._deliver_pending(previous)

    def flush(self) -> None:
        """Close the current chunk and hand everything to the OS (a killed process keeps it)."""
        if self._writer is not None and not self._broken:
            self._guarded(self._writer.flush)
            self._last_flush = time.monotonic()

    # ------------------------------------------------------------ channels

    def joint_state(self, state: JointState) -> bool:
        """Log a measured state (downsampled to ``joint_rate``); True if it was written."""
        t = state.t
        if not self._due("/joint_states", t, self._periods["joint"]):
            return False
        ns = self._ns(t)
        self._put("/joint_states", t, ns, self._enc.joint_state(state, ns))
        return True

    def joint_command(
        self, t: float, command: JointCommand, applied: ArrayLike | None = None
    ) -> bool:
        """Log a command and the torque it applied (downsampled to ``command_rate``)."""
        if not self._due("/joint_commands", t, self._periods["command"]):
            return False
        ns = self._ns(t)
        self._put("/joint_commands", t, ns, self._enc.joint_command(t, command, applied, ns))
        return True

    def tool_pose(self, arm: str, t: float, T: ArrayLike, frame_id: str = "body") -> bool:
        """Log an arm's tool pose, a 4x4 homogeneous transform (downsampled to ``pose_rate``)."""
        topic = tool_pose_topic(arm)
        if not self._due(topic, t, self._periods["pose"]):
            return False
        self._write(topic, t, msg.pose_message(t, T, frame_id, self._stamp(t)))
        return True

    def object_pose(self, name: str, t: float, T: ArrayLike, frame_id: str = "world") -> bool:
        """Log an object's pose (simulation), downsampled to ``pose_rate``."""
        topic = object_pose_topic(name)
        if not self._due(topic, t, self._periods["pose"]):
            return False
        self._write(topic, t, msg.pose_message(t, T, frame_id, self._stamp(t)))
        return True

    def event(
        self,
        kind: str | EventKind,
        t: float | None = None,
        *,
        step_id: str | None = None,
        step_name: str | None = None,
        source: str | None = None,
        arms: Sequence[str] = (),
        message: str = "",
        details: Mapping[str, Any] | None = None,
    ) -> None:
        """Log a life-cycle event (never downsampled; flushed at once). ``t``: default latest."""
        k = EventKind.parse(kind)
        t = self._t if t is None else t
        m = msg.event_message(
            t,
            k.value,
            self._stamp(t),
            step_id=step_id,
            step_name=step_name,
            source=source,
            arms=arms,
            message=message,
            details=details,
        )
        self._write("/events", t, m)
        if k is EventKind.RUN_FINISHED:
            self._finished_run = True
        elif k is EventKind.INTERRUPTED:
            self._interrupted = True
        self.flush()

    def fault(self, t: float, fault: BackendFault, *, as_event: bool = True) -> None:
        """Log a backend fault on ``/faults`` and (``as_event``) a ``fault`` event; flushed."""
        self._write("/faults", t, msg.fault_message(t, fault, self._stamp(t)))
        if as_event:
            details = {"joint": fault.joint, "code": fault.code, **fault.details}
            self.event(EventKind.FAULT, t, message=fault.reason, details=details)
        else:
            self.flush()

    def appliance(
        self, t: float, appliance: str, type_name: str, status: Mapping[str, Any]
    ) -> bool:
        """Log an appliance's status fields (``appliance_rate``, or at once on a discrete change)."""
        topic = f"/appliances#{appliance}"
        discrete = tuple(sorted((k, v) for k, v in status.items() if not _is_number(v)))
        changed = self._discrete.get(appliance) != discrete
        if not changed and not self._due(topic, t, self._periods["appliance"]):
            return False
        self._discrete[appliance] = discrete
        self._last[topic] = t
        self._write(
            "/appliances", t, msg.appliance_message(t, appliance, type_name, status, self._stamp(t))
        )
        return True

    def plan(self, plan: Any, t: float | None = None) -> None:
        """Log the compiled plan tree (anything :func:`messages.to_jsonable` understands)."""
        t = self._t if t is None else t
        self._write(
            "/plan", t, {"timestamp": self._stamp(t), "t": t, "plan": msg.to_jsonable(plan)}
        )
        self.flush()

    def report(self, report: Any, t: float | None = None) -> None:
        """Log the final report."""
        t = self._t if t is None else t
        self._write(
            "/report", t, {"timestamp": self._stamp(t), "t": t, "report": msg.to_jsonable(report)}
        )
        self.flush()

    def metadata(
        self,
        *,
        backend: str,
        recipe: str | Path | None = None,
        git_sha: str | None = None,
        details: Mapping[str, Any] | None = None,
    ) -> None:
        """Log ``/run`` (and the same as an MCAP metadata record ``yori.run``)."""
        from yori.telemetry.runinfo import run_info

        info = run_info(self._require_start(), self.joint_names, backend, recipe, git_sha, details)
        self._write("/run", 0.0, info)
        flat = {k: v if isinstance(v, str) else json.dumps(v) for k, v in info.items()}
        self._guarded(lambda: self._writer.add_metadata("yori.run", flat))
        self.flush()

    # ------------------------------------------------------------ internals

    def _require_start(self) -> int:
        if self._writer is None or self.start_ns is None:
            raise RunLogError(f"the run log {self.path} is not open (use it as a context manager)")
        return self.start_ns

    def _ns(self, t: float) -> int:
        start = self._require_start()
        if not math.isfinite(t):
            raise InvalidInputError(f"telemetry: time must be finite, got {t}")
        return max(0, start + round(t * 1e9))

    def _stamp(self, t: float) -> dict[str, int]:
        return msg.stamp(self._ns(t))

    def _due(self, key: str, t: float, period: float) -> bool:
        last = self._last.get(key)
        if last is not None and last <= t < last + period * (1.0 - 1e-6):
            return False
        self._last[key] = t
        return True

    def _channel(self, topic: str) -> int:
        spec = channel_for_topic(topic)
        schema_id = self._schemas.get(spec.schema_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                spec.schema_name, SCHEMA_ENCODING, schema_bytes(spec.schema_name)
            )
            self._schemas[spec.schema_name] = schema_id
        cid: int = self._writer.register_channel(topic, MESSAGE_ENCODING, schema_id)
        self._channels[topic] = cid
        return cid

    def _write(self, topic: str, t: float, message: Mapping[str, Any]) -> None:
        ns = self._ns(t)
        self._put(topic, t, ns, msg.dumps(message))

    def _put(self, topic: str, t: float, ns: int, data: bytes) -> None:
        """Add one encoded message (the hot path: keep it lean)."""
        writer = self._writer
        if writer is None or self._broken:
            self._require_start()
            raise RunLogError(f"the run log {self.path} failed earlier; it is closed as it is")
        self._busy = True
        try:
            cid = self._channels.get(topic)
            if cid is None:
                cid = self._channel(topic)
            writer.add_message(cid, ns, data, ns)
        except BaseException as exc:
            self._broken = True
            if isinstance(exc, OSError):
                raise RunLogError(f"cannot write the run log {self.path}: {exc}") from exc
            raise
        finally:
            self._busy = False
        if self._pending and not self._closing:
            self._deliver_pending()
        self._counts[topic] = self._counts.get(topic, 0) + 1
        if t > self._t:
            self._t = t
        if time.monotonic() - self._last_flush >= self._flush_interval:
            self.flush()

    def _guarded(self, fn: Any) -> None:
        """Run one writer mutation with signals held; a failure marks the writer broken."""
        if self._broken:
            raise RunLogError(f"the run log {self.path} failed earlier; it is closed as it is")
        self._busy = True
        try:
            fn()
        except BaseException as exc:
            self._broken = True
            if isinstance(exc, OSError):
                raise RunLogError(f"cannot write the run log {self.path}: {exc}") from exc
            raise
        finally:
            self._busy = False
        if self._pending and not self._closing:
            self._deliver_pending()

    def _install_signal_handlers(self) -> None:
        if not self._defer_signals or threading.current_thread() is not threading.main_thread():
            return
        for sig in _SIGNALS:
            previous = signal.getsignal(sig)
            if callable(previous):
                self._previous[sig] = previous
                signal.signal(sig, self._on_signal)

    def _restore_signal_handlers(self) -> dict[int, Any]:
        previous, self._previous = self._previous, {}
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        return previous

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        handler = self._previous.get(signum)
        if self._busy or self._closing or handler is None:
            self._pending.append((signum, frame))
            return
        handler(signum, frame)

    def _deliver_pending(self, handlers: Mapping[int, Any] | None = None) -> None:
        pending, self._pending = self._pending, []
        table = self._previous if handlers is None else handlers
        for signum, frame in pending:
            handler = table.get(signum)
            if callable(handler):
                handler(signum, frame)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)
