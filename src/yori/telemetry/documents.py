"""The once-per-run channels of a run log: ``/run`` (and its metadata record), ``/plan``,
``/report``. A base of :class:`~yori.telemetry.writer.RunLog`, which provides the writes."""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError
from yori.telemetry import messages as msg

__all__ = ["DocumentChannels"]


class DocumentChannels:
    """``plan``, ``report`` and ``metadata`` of a ``RunLog`` (never downsampled; flushed)."""

    # provided by RunLog
    joint_names: tuple[str, ...]
    _t: float
    _out: Any
    _write: Callable[[str, float, Mapping[str, Any]], bool]
    flush: Callable[[], None]
    _stamp: Callable[[float], dict[str, int]]
    _require_start: Callable[[], int]

    def plan(self, plan: Any, t: float | None = None) -> None:
        """Log the compiled plan tree (anything :func:`messages.to_jsonable` understands)."""
        self._document("/plan", "plan", plan, t)

    def report(self, report: Any, t: float | None = None) -> None:
        """Log the final report."""
        self._document("/report", "report", report, t)

    def _document(self, topic: str, key: str, obj: Any, t: float | None) -> None:
        value = msg.to_jsonable(obj)
        if not isinstance(value, dict):
            raise InvalidInputError(
                f"telemetry: the {key} must be a JSON object, got {value!r:.60}"
            )
        t = self._t if t is None else t
        self._write(topic, t, {"timestamp": self._stamp(t), "t": t, key: value})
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
        self._out.guarded(lambda: self._out.writer.add_metadata("yori.run", flat))
        self.flush()
