"""`RunLog`: the MCAP log every run writes (see :mod:`yori.telemetry.schemas` for channels).

Decisions (docs/telemetry.md has the long version):

- *Crash safety.* Leaving the ``with`` block always finishes the file, also on an exception,
  ``KeyboardInterrupt`` or ``SystemExit``, recording ``interrupted`` / ``run_finished`` events
  unless already written. SIGINT/SIGTERM during a write wait for it (:mod:`.signals`).
- *Killed process.* Chunks go to the OS every ``flush_interval`` s, at ``chunk_size`` bytes and
  after every event and fault; :func:`~yori.telemetry.reader.read_log` reads such a prefix.
- *Writer thread.* ``queue_size=N`` moves compression and file writes off the control loop
  (``yori-cli execute`` uses 8192 on real hardware); flushes reach the OS once the queue is
  written.
- *Ownership.* A run locks its path and writes ``<log>.part``, renamed onto ``<log>`` on close
  (the previous ``<log>.1``); a second live run on it is refused (:mod:`.ownership`).
- *Rates.* ``joint_rate`` / ``command_rate`` (1 kHz), ``pose_rate`` (100 Hz), ``appliance_rate``
  (10 Hz, and at once on a non-numeric change), by the message's own ``t``; None: every sample.
- *Blocks.* Joint states and commands go in binary blocks of ``block_ticks`` samples
  (:mod:`.blocks`; float32 for ``digits`` <= 9, the default, float64 above), and as JSON at
  ``plot_rate`` (50 Hz) for Foxglove's plots. ``scene``: ``/scene`` and ``/tf`` (:mod:`.scene`).
- *Clock.* ``t`` is seconds since the backend connected; MCAP log times and ``timestamp`` are
  ``start_ns`` (wall clock at :meth:`open`, or given) plus ``t``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any

from numpy.typing import ArrayLike

from yori.exceptions import InvalidInputError
from yori.hardware.backend import BackendFault, JointCommand, JointState
from yori.telemetry import messages as msg
from yori.telemetry.abort import record_abort
from yori.telemetry.blocks import BLOCK_ENCODING, BlockBuffer
from yori.telemetry.documents import DocumentChannels
from yori.telemetry.downsample import downsamplers
from yori.telemetry.ownership import LogClaim
from yori.telemetry.scene_log import SceneChannels
from yori.telemetry.schemas import EventKind, object_pose_topic, tool_pose_topic
from yori.telemetry.signals import SignalHold
from yori.telemetry.stream import COMPRESSION, McapStream, RunLogError

if TYPE_CHECKING:
    from yori.telemetry.scene import CellScene

__all__ = ["RunLog", "RunLogError"]


class RunLog(DocumentChannels):
    """A context manager writing one run's MCAP log. Construction does no I/O.

    Not thread-safe: call it from the control loop's thread (the executor ticks both arms on one
    loop). Each channel method returns whether the sample was written (downsampling, or a full
    queue). ``queue_size`` > 0: the file is written by a writer thread behind a queue of that
    many messages, so the control tick only encodes; a full queue drops samples (joint states,
    commands, poses; counted in :attr:`dropped`), never events, faults or documents.
    """

    records_motion = True  # it keeps joint states, commands and poses (LogSink)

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
        digits: int = 9,
        plot_rate: float | None = 50.0,
        block_ticks: int = 50,
        chunk_size: int = 256 * 1024,
        flush_interval: float = 1.0,
        compression: str = "zstd",
        defer_signals: bool = True,
        claim: LogClaim | None = None,
        queue_size: int = 0,
        scene: CellScene | None = None,
        tf_rate: float = 30.0,
        live: Any = None,
    ) -> None:
        if compression not in COMPRESSION:
            raise InvalidInputError(f"compression {compression!r}: choose one of {COMPRESSION}")
        self.path = Path(path)
        self.claim = claim if claim is not None else LogClaim(self.path)
        """The lock and ``.part`` file of this path (:mod:`.ownership`); may be taken early."""
        self.joint_names = tuple(joint_names)
        self.start_ns = start_ns
        self._down = downsamplers(
            joint=joint_rate,
            command=command_rate,
            pose=pose_rate,
            appliance=appliance_rate,
            plot=plot_rate,
        )
        self._enc = msg.FastEncoder(self.joint_names, digits)
        self._plot = plot_rate is not None
        width = 8 if digits > 9 else 4
        n = len(self.joint_names)
        self._blocks = (
            BlockBuffer(0, n, block_ticks, width),
            BlockBuffer(1, n, block_ticks, width),
        )
        self._hold = SignalHold(defer_signals)
        self._out = McapStream(
            self.claim,
            chunk_size=chunk_size,
            flush_interval=flush_interval,
            compression=compression,
            hold=self._hold,
            queue_size=int(queue_size),
        )
        self._out.live = live  # a LiveView (execute --live): a copy of every message
        self._fields = msg.DiscreteFields()
        self._t = 0.0
        self._finished_run = False
        self._scene = SceneChannels(scene, tf_rate) if scene is not None else None
        self._interrupted = False

    @property
    def is_open(self) -> bool:
        return self._out.writer is not None

    @property
    def _writer(self) -> Any:
        """The ``mcap`` writer (None when closed)."""
        return self._out.writer

    @property
    def dropped(self) -> int:
        """Samples not logged because the writer thread's queue was full (``queue_size``)."""
        worker = self._out.worker
        return worker.dropped if worker is not None else self._out.dropped

    @property
    def t(self) -> float:
        """The latest ``t`` written (s)."""
        return self._t

    @property
    def interrupted(self) -> bool:
        """Whether an ``interrupted`` event was written."""
        return self._interrupted

    @property
    def finished_run(self) -> bool:
        """Whether a ``run_finished`` event was written."""
        return self._finished_run

    @property
    def counts(self) -> Mapping[str, int]:
        """Messages written so far per topic."""
        return dict(self._out.counts)

    def open(self) -> RunLog:
        """Create the file and start the MCAP stream."""
        if self.is_open:
            return self
        if self.start_ns is None:
            self.start_ns = time.time_ns()
        self.claim.acquire()
        self._out.open()
        self._hold.install()
        for topic in _BLOCK_TOPICS:
            self._out.declare(topic, ("", "", b"", BLOCK_ENCODING))
        if self._scene is not None:
            self._scene.start(self._out, self._put, self._ns(0.0))
        return self

    def __enter__(self) -> RunLog:
        return self.open()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._hold.closing = True  # hold signals until the file is finished
        try:
            if exc is not None and self.is_open and not self._out.broken:
                record_abort(self, exc)
        finally:
            self.close()

    def close(self) -> None:
        """Finish the MCAP (summary, indexes, footer) and close the file. Idempotent.

        If a write itself failed half-way the writer's state cannot be trusted; then the file is
        closed without a summary and stays readable up to the last flushed chunk.
        """
        if not self.is_open:
            return
        hold = self._hold
        hold.closing = True  # hold signals while finishing
        try:
            if not self._out.broken:
                self._flush_blocks()
            self._out.close()
        finally:
            try:
                self._commit()
            finally:
                previous = hold.restore()
                hold.closing = False
                if hold.pending:
                    hold.release(previous)

    def _commit(self) -> None:
        """Move the finished ``.part`` file onto the log path and drop the lock."""
        try:
            self.claim.commit()
        except OSError as exc:
            raise RunLogError(
                f"cannot move the run log into place ({self.claim.part_path} -> {self.path}): {exc}"
            ) from exc
        finally:
            self.claim.release()

    def flush(self) -> None:
        """Close the current chunk and hand everything to the OS (a killed process keeps it)."""
        self._flush_blocks()
        self._out.flush()

    # ------------------------------------------------------------ channels

    def joint_state(self, state: JointState) -> bool:
        """Log a measured state (downsampled to ``joint_rate``) into the current block (and, at
        ``plot_rate``, as JSON for plots); True if it was taken."""
        t = state.t
        if not self._down["joint"].due("/joint_states", t):
            return False
        ns = self._ns(t)
        if self._scene is not None:
            self._scene.joint_state(state, ns, self._put)
        if self._plot and self._down["plot"].due("/joint_states", t):
            self._put("/joint_states", t, ns, self._enc.joint_state(state, ns))
        block = self._blocks[0]
        row = (state.q, state.dq, state.tau, state.temperature)
        return self._sample(block, "/joint_states/block", t, block.add(t, row, state.fresh))

    def joint_command(
        self, t: float, command: JointCommand, applied: ArrayLike | None = None
    ) -> bool:
        """Log a command and the torque it applied (downsampled to ``command_rate``)."""
        if not self._down["command"].due("/joint_commands", t):
            return False
        if self._plot and self._down["plot"].due("/joint_commands", t):
            ns = self._ns(t)
            self._put("/joint_commands", t, ns, self._enc.joint_command(t, command, applied, ns))
        c = command
        block = self._blocks[1]
        full = block.add(t, (c.tau_ff, c.q, c.dq, c.kp, c.kd, applied))
        return self._sample(block, "/joint_commands/block", t, full)

    def _sample(self, block: BlockBuffer, topic: str, t: float, full: bool) -> bool:
        if not self.is_open:
            self._require_start()
        if t > self._t:
            self._t = t
        return self._put_block(block, topic) if full else True

    def _put_block(self, block: BlockBuffer, topic: str) -> bool:
        t0 = block.t0
        return self._put(topic, t0, self._ns(t0), block.encode())

    def _flush_blocks(self) -> None:
        """Write the partly filled blocks (before a flush, an event, the end of the log)."""
        for block, topic in zip(self._blocks, _BLOCK_TOPICS, strict=True):
            if block.n:
                self._put_block(block, topic)

    def tool_pose(self, arm: str, t: float, T: ArrayLike, frame_id: str = "body") -> bool:
        """Log an arm's tool pose, a 4x4 homogeneous transform (downsampled to ``pose_rate``)."""
        topic = tool_pose_topic(arm)
        if not self._down["pose"].due(topic, t):
            return False
        return self._write(topic, t, msg.pose_message(t, T, frame_id, self._stamp(t)))

    def object_pose(self, name: str, t: float, T: ArrayLike, frame_id: str = "world") -> bool:
        """Log an object's pose (simulation), downsampled to ``pose_rate``."""
        topic = object_pose_topic(name)
        if not self._down["pose"].due(topic, t):
            return False
        m = msg.pose_message(t, T, frame_id, self._stamp(t))
        if self._scene is not None:
            self._scene.object_pose(name, m)
        return self._write(topic, t, m)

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
        discrete = self._fields.of(appliance, status)
        changed = self._fields.logged.get(appliance) != discrete
        if not self._down["appliance"].due(topic, t) and not changed:
            return False
        self._down["appliance"].keep(topic, t)  # a discrete change restarts the rate clock
        self._fields.logged[appliance] = discrete
        self._write(
            "/appliances", t, msg.appliance_message(t, appliance, type_name, status, self._stamp(t))
        )
        return True

    # ------------------------------------------------------------ internals

    def _require_start(self) -> int:
        if not self.is_open or self.start_ns is None:
            raise RunLogError(f"the run log {self.path} is not open (use it as a context manager)")
        return self.start_ns

    def _ns(self, t: float) -> int:
        start = self._require_start()
        if not math.isfinite(t):
            raise InvalidInputError(f"telemetry: time must be finite, got {t}")
        return max(0, start + round(t * 1e9))

    def _stamp(self, t: float) -> dict[str, int]:
        return msg.stamp(self._ns(t))

    def _write(self, topic: str, t: float, message: Mapping[str, Any]) -> bool:
        ns = self._ns(t)
        return self._put(topic, t, ns, msg.dumps(message))

    def _put(self, topic: str, t: float, ns: int, data: bytes) -> bool:
        """Add one encoded message (the hot path: keep it lean)."""
        if not self.is_open:
            self._require_start()
        droppable = topic in _SAMPLED or topic.endswith("/pose")
        if not self._out.put(topic, ns, data, droppable):
            return False
        if t > self._t:
            self._t = t
        return True

    def _guarded(self, fn: Any, droppable: bool = False) -> bool:
        """One writer mutation through the stream (signals held, or the writer thread)."""
        return self._out.guarded(fn, droppable)


_BLOCK_TOPICS = ("/joint_states/block", "/joint_commands/block")
_SAMPLED = frozenset({"/joint_states", "/joint_commands", *_BLOCK_TOPICS})
"""Topics whose messages a full writer queue may drop (and every ``.../pose``); appliance
statuses carry discrete changes and are never dropped."""
