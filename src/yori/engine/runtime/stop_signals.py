"""How a run ends on a signal: SIGINT, SIGTERM and SIGHUP all take the executor's safe stop.

SIGTERM and SIGHUP arrive as :class:`yori.exceptions.Terminated` (a ``KeyboardInterrupt``)
so they follow the Ctrl-C path; while the damping stop runs, all three are ignored so that a
second signal cannot cut it short.
"""

from __future__ import annotations

import signal
import threading
from typing import Any

__all__ = ["STOP_SIGNALS", "ignore_stop_signals", "interrupt_reason", "restore_signals"]

STOP_SIGNALS = ("SIGINT", "SIGTERM", "SIGHUP")


def interrupt_reason(exc: BaseException) -> tuple[bool, str]:
    """``(terminated, reason)`` of an interrupt: terminated for SIGTERM/SIGHUP, else SIGINT."""
    signum = getattr(exc, "signum", None)
    if signum is None:
        return False, "interrupted by SIGINT"
    return True, f"terminated by {signal.Signals(signum).name}"


def ignore_stop_signals() -> dict[int, Any]:
    """Ignore the stop signals (main thread only) while damping; returns the handlers."""
    if threading.current_thread() is not threading.main_thread():
        return {}
    previous: dict[int, Any] = {}
    for name in STOP_SIGNALS:
        if hasattr(signal, name):
            sig = getattr(signal, name)
            previous[sig] = signal.signal(sig, signal.SIG_IGN)
    return previous


def restore_signals(previous: dict[int, Any]) -> None:
    for sig, handler in previous.items():
        signal.signal(sig, handler if handler is not None else signal.SIG_DFL)
