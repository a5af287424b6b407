"""`SignalHold`: SIGINT/SIGTERM/SIGHUP wait while a log write is half done, then go to their handler.

Python runs signal handlers between bytecodes, so a Ctrl-C can raise ``KeyboardInterrupt`` in
the middle of the MCAP writer's bookkeeping and leave a half-built chunk that would corrupt the
file's finish. While installed (main thread only), the hold replaces the current SIGINT,
SIGTERM and SIGHUP handlers -- where they are Python callables, e.g. ``default_int_handler`` or yori-cli's
SIGTERM -> ``SystemExit(143)`` -- by one that calls them at once when nothing is held and
otherwise queues the signal; :meth:`release` delivers the queue. A signal whose disposition is
the OS default (SIG_DFL) is left alone: the process dies, the log keeps its flushed prefix.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Mapping
from types import FrameType
from typing import Any

__all__ = ["SignalHold"]

_SIGNALS = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)
)


class SignalHold:
    """Hold signals while ``busy`` (one write) or ``closing`` (finishing the file) is set."""

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled
        self.busy = False
        self.closing = False
        self.pending: list[tuple[int, FrameType | None]] = []
        self._previous: dict[int, Any] = {}

    def install(self) -> None:
        if not self.enabled or threading.current_thread() is not threading.main_thread():
            return
        for sig in _SIGNALS:
            previous = signal.getsignal(sig)
            if callable(previous):
                self._previous[sig] = previous
                signal.signal(sig, self._on_signal)

    def restore(self) -> dict[int, Any]:
        """Put the previous handlers back; returns them (for delivering what is still held)."""
        previous, self._previous = self._previous, {}
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        return previous

    def release(self, handlers: Mapping[int, Any] | None = None) -> None:
        """Deliver the held signals to their handlers (may raise KeyboardInterrupt, ...)."""
        pending, self.pending = self.pending, []
        table = self._previous if handlers is None else handlers
        for signum, frame in pending:
            handler = table.get(signum)
            if callable(handler):
                handler(signum, frame)

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        handler = self._previous.get(signum)
        if self.busy or self.closing or handler is None:
            self.pending.append((signum, frame))
            return
        handler(signum, frame)
