"""What ``yori-cli validate`` shows while it checks: a progress bar, or JSON lines.

- stdout a terminal: a rich progress bar over the files (each file's share done, by the levels'
  weights, :data:`~yori.engine.validation.progress.WEIGHTS`), the current file, level and step,
  and the time left;
- stdout piped, or ``--quiet``: nothing but the report, as before;
- ``--json``: every :class:`~yori.engine.validation.progress.Stage` as one JSON object per line
  (``kind`` ``level`` / ``step`` / ``file``, ``file``, ``level``, ``step``, ``done``, ``ok``),
  then a last ``{"kind": "summary", ...}`` with the JSON report's fields.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from yori.engine.validation.progress import Stage, file_fraction

__all__ = ["ValidateProgress"]


class ValidateProgress:
    """The display of one ``validate`` in ``mode`` (``bar``, ``json``, ``quiet``, ``lines``)."""

    def __init__(self, mode: str, files: list[Path], levels: tuple[str, ...]) -> None:
        self.mode = mode
        self.levels = levels
        self._done: dict[str, float] = {}
        self._bar: Any = None
        self._task: Any = None
        if mode == "bar":
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self._bar = Progress(
                TextColumn("[bold]{task.fields[now]}"),
                BarColumn(),
                TextColumn("{task.fields[files]}"),
                TimeRemainingColumn(),
                TextColumn("left"),
                transient=True,
            )
            self._task = self._bar.add_task(
                "validate", total=len(files), now="", files=f"0/{len(files)} files"
            )
            self._bar.start()

    @property
    def listener(self) -> Any:
        """The progress listener of this mode (None: nothing to show)."""
        return self.stage if self.mode in ("bar", "json") else None

    def stage(self, stage: Stage) -> None:
        if self.mode == "json":
            print(json.dumps(stage.to_json()), flush=True)
            return
        if self._bar is None:
            return
        self._done[stage.path] = file_fraction(stage, self.levels)
        finished = sum(1 for v in self._done.values() if v >= 1.0)
        now = Path(stage.path).name
        if stage.kind != "file":
            now += f" {stage.level}" + (f" {stage.step}" if stage.step else "")
        self._bar.update(
            self._task,
            completed=sum(self._done.values()),
            now=now,
            files=f"{finished}/{self._bar.tasks[0].total:.0f} files",
        )

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None

    def summary(self, report_json: str) -> None:
        """``--json``: the report as the last line."""
        print(json.dumps({"kind": "summary", **json.loads(report_json)}), flush=True)
