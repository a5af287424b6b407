"""What ``yori-cli execute`` shows while a run goes: a progress bar, plain lines or JSON lines.

- stdout a terminal: a rich progress bar (simulated time against the planned duration, the
  current step, time left);
- stdout piped: the executor's plain event lines, as before;
- ``--json``: every run-log event as one JSON object per line (``kind``, ``t``, ``step_id``,
  ``step_name``, ``arms``, ``message``, ``details``), and a last ``{"kind": "summary", ...}``;
- ``--quiet``: nothing until the summary.

The bar and the JSON lines read the run's events where the executor writes them, through
:class:`EventTee`, a :class:`~yori.engine.runtime.log_sink.LogSink` in front of the run log.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["EventTee", "Progress", "choose_mode"]


def choose_mode(quiet: bool, as_json: bool, tty: bool | None = None) -> str:
    """``json``, ``quiet``, ``bar`` (a terminal) or ``lines`` (piped)."""
    if as_json:
        return "json"
    if quiet:
        return "quiet"
    tty = sys.stdout.isatty() if tty is None else tty
    return "bar" if tty else "lines"


class Progress:
    """The display of one run in the chosen ``mode`` (see the module doc)."""

    def __init__(self, mode: str, estimate: float | None, steps: int) -> None:
        self.mode = mode
        self.estimate = estimate
        self._bar: Any = None
        self._task: Any = None
        if mode == "bar":
            from rich.progress import BarColumn, Progress, TextColumn

            self._bar = Progress(
                TextColumn("[bold]{task.fields[step]}"),
                BarColumn(),
                TextColumn("{task.completed:6.1f} / {task.total:.0f} s simulated"),
                TextColumn("{task.fields[left]}"),
                transient=True,
            )
            self._task = self._bar.add_task(
                "run", total=max(estimate or 1.0, 1e-3), step=f"0/{steps} steps", left=""
            )
            self._bar.start()

    @property
    def lines(self) -> Callable[[str], None] | None:
        """The executor's plain progress callback (piped output only)."""
        return _print_line if self.mode == "lines" else None

    def event(self, kind: str, t: float, fields: Mapping[str, Any]) -> None:
        if self.mode == "json":
            record = {"kind": kind, "t": t, **{k: v for k, v in fields.items() if v is not None}}
            print(json.dumps(record, default=str), flush=True)
        elif self._bar is not None:
            update: dict[str, Any] = {"completed": t}
            if kind == "step_started" and fields.get("step_name"):
                update["step"] = f"{fields.get('step_id', '')} {fields['step_name']}"
            if self.estimate:
                update["left"] = f"~{max(self.estimate - t, 0.0):.0f} s left"
            self._bar.update(self._task, **update)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None

    def summary(self, record: Mapping[str, Any]) -> None:
        if self.mode == "json":
            print(json.dumps({"kind": "summary", **record}, default=str), flush=True)


def _print_line(line: str) -> None:
    from yori.telemetry.text import shown

    print(shown(line), flush=True)


class EventTee:
    """A run-log sink that passes every record to ``log`` and shows the events."""

    def __init__(self, log: Any, progress: Progress) -> None:
        self.log = log
        self.progress = progress

    @property
    def records_motion(self) -> bool:
        return bool(self.log.records_motion)

    def joint_state(self, state: Any) -> bool:
        return bool(self.log.joint_state(state))

    def joint_command(self, t: float, command: Any, applied: Any = None) -> bool:
        return bool(self.log.joint_command(t, command, applied))

    def tool_pose(self, arm: str, t: float, T: Any, frame_id: str = "body") -> bool:
        return bool(self.log.tool_pose(arm, t, T, frame_id))

    def object_pose(self, name: str, t: float, T: Any, frame_id: str = "world") -> bool:
        return bool(self.log.object_pose(name, t, T, frame_id))

    def event(self, kind: Any, t: float | None = None, **fields: Any) -> None:
        self.log.event(kind, t, **fields)
        self.progress.event(
            str(getattr(kind, "value", kind)), self.log.t if t is None else t, fields
        )

    def fault(self, t: float, fault: Any, *, as_event: bool = True) -> None:
        self.log.fault(t, fault, as_event=as_event)
        self.progress.event("fault", t, {"message": fault.reason, "joint": fault.joint})

    def appliance(
        self, t: float, appliance: str, type_name: str, status: Mapping[str, Any]
    ) -> bool:
        return bool(self.log.appliance(t, appliance, type_name, status))

    def __getattr__(self, name: str) -> Any:  # t, path, finished_run, ... of the run log
        return getattr(self.log, name)
