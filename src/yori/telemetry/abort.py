"""What a run log records when its ``with`` block is left on an exception (see ``RunLog``)."""

from __future__ import annotations

from typing import Any

from yori.exceptions import EXIT_TERMINATED, Terminated
from yori.telemetry.schemas import EventKind

__all__ = ["record_abort"]


def record_abort(log: Any, exc: BaseException) -> None:
    """An ``interrupted`` event (KeyboardInterrupt, SystemExit, SIGTERM) and a ``run_finished``
    with the status (``terminated``, ``interrupted`` or ``error``), unless already written."""
    interrupt, status = _abort_status(exc)
    text = f"{type(exc).__name__}: {exc}".rstrip(": ")
    if interrupt and not log.interrupted:
        log.event(EventKind.INTERRUPTED, message=text)
    if not log.finished_run:
        log.event(
            EventKind.RUN_FINISHED,
            message=f"run aborted: {text}",
            details={"status": status, "reason": f"run aborted: {text}"},
        )


def _abort_status(exc: BaseException) -> tuple[bool, str]:
    """Whether leaving the block on ``exc`` is an interrupt, and the run's status."""
    terminated = isinstance(exc, Terminated) or (
        isinstance(exc, SystemExit) and exc.code == EXIT_TERMINATED
    )
    interrupt = (
        terminated
        or isinstance(exc, KeyboardInterrupt)
        or (isinstance(exc, SystemExit) and exc.code not in (0, None))
    )
    return interrupt, "terminated" if terminated else "interrupted" if interrupt else "error"
