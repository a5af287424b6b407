"""What a validation is doing now, for a display (``yori-cli validate``'s progress bar).

The ladder reports a :class:`Stage` when a file's level starts, at each step of the
``kinematic`` level (every skill planned in order) and of the ``physics`` level (every step the
simulated run starts, with the simulated time against the planned duration), and when the
file is done, to the listener :func:`watching` installs in this process; ``--jobs`` workers
forward theirs to the parent (:func:`forward_to`). Without a listener nothing is reported.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

__all__ = ["WEIGHTS", "Stage", "file_fraction", "forward_to", "report", "watching"]

WEIGHTS: dict[str, float] = {"static": 0.05, "kinematic": 0.4, "dynamic": 0.1, "physics": 0.45}
"""Each level's share of a file's validation time (about what the shipped dishes take: planning
every step and the simulated run dominate), for the bar's time left."""


@dataclass(frozen=True)
class Stage:
    """One progress report of the validation of ``path``."""

    path: str
    kind: str
    """``level`` (``level`` starts), ``step`` (a step of ``level``), ``file`` (the file is done)."""
    level: str = ""
    step: str = ""
    """The step's label (``step``) or name."""
    done: float = 0.0
    """The share of ``level`` done, 0..1 (1 for ``file``)."""
    ok: bool = True
    """``file``: whether the file passed."""

    def to_json(self) -> dict[str, Any]:
        record: dict[str, Any] = {"kind": self.kind, "file": self.path}
        if self.kind == "file":
            record["ok"] = self.ok
        else:
            record["level"] = self.level
            if self.kind == "step":
                record.update(step=self.step, done=round(self.done, 4))
        return record


def file_fraction(stage: Stage, levels: tuple[str, ...]) -> float:
    """How much of its file's validation (over ``levels``) is done at ``stage``, 0..1."""
    if stage.kind == "file":
        return 1.0
    total = sum(WEIGHTS.get(level, 0.1) for level in levels) or 1.0
    before = levels[: levels.index(stage.level)] if stage.level in levels else ()
    done = sum(WEIGHTS.get(level, 0.1) for level in before)
    return min((done + WEIGHTS.get(stage.level, 0.1) * stage.done) / total, 1.0)


_listener: Callable[[Stage], None] | None = None


def report(stage: Stage) -> None:
    """Pass ``stage`` to this process's listener (none: nothing happens)."""
    if _listener is not None:
        _listener(stage)


def listening() -> bool:
    return _listener is not None


@contextmanager
def watching(listener: Callable[[Stage], None] | None) -> Iterator[None]:
    """Report the stages to ``listener`` inside the block."""
    global _listener
    before, _listener = _listener, listener
    try:
        yield
    finally:
        _listener = before


def forward_to(queue: Any) -> None:
    """A ``--jobs`` worker's initializer: its stages go to ``queue`` (the parent shows them)."""
    global _listener
    _listener = queue.put
