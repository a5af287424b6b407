"""The writer thread of ``RunLog(queue_size=N)`` (see :mod:`yori.telemetry.writer`)."""

from __future__ import annotations

import queue
import threading
from typing import Any

__all__ = ["WriterThread"]


class WriterThread:
    """The writer thread of a ``RunLog(queue_size=N)``: runs queued writer mutations in order.

    The control loop only encodes and queues; compression and file writes happen here, so a
    slow disk never stalls a tick. A full queue drops samples (counted in ``dropped``), never
    events, faults or documents (those wait for room). Signals reach the main thread only, so
    a mutation here is never cut in half by one.
    """

    def __init__(self, size: int) -> None:
        self._queue: queue.Queue[Any] = queue.Queue(maxsize=size)
        self._full = queue.Full
        self.dropped = 0
        self.error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="yori-runlog", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            fn = self._queue.get()
            if fn is None:
                return
            if self.error is None:
                try:
                    fn()
                except BaseException as exc:  # reported to the control loop at its next write
                    self.error = exc

    def submit(self, fn: Any, droppable: bool) -> bool:
        if droppable:
            try:
                self._queue.put_nowait(fn)
            except self._full:
                self.dropped += 1
                return False
            return True
        self._queue.put(fn)
        return True

    def stop(self) -> None:
        self._queue.put(None)
        self._thread.join()
