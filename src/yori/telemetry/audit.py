"""Audit how a run ended: its log, the report beside it, and the stop of every BEAR bus.

:func:`audit_run` is what the fault drills check after each run (``benchmarks/fault_drills.py``,
``tests/commands/test_fault_drills.py``) and what an operator can call on any run:

- the log reads back (finished by its writer) with a status and, unless completed, a reason;
- ``<log>.report.json`` exists and agrees with the log (status, reason, and the ``/report``
  message the log holds is the same report);
- for a BEAR run that did not complete, every bus went to damping and then torque off
  (its status trail ends ``damping``, ``disabled``; emulated nodes read back torque off), and a
  ``safe_stop`` event precedes ``run_finished``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from yori.telemetry.reader import read_log

__all__ = ["RunAudit", "audit_run"]


@dataclass(frozen=True)
class RunAudit:
    """What :func:`audit_run` found; ``problems`` empty means the run ended as it must."""

    status: str
    reason: str
    buses: dict[str, Any] = field(default_factory=dict)
    problems: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return not self.problems


def audit_run(log_path: str | Path) -> RunAudit:
    """Check the log at ``log_path`` and its report (see the module docstring)."""
    path = Path(log_path)
    problems: list[str] = []
    data = read_log(path)
    if not data.complete:
        problems.append(f"log not finished by its writer: {data.error}")
    status, reason = data.status, data.reason
    if status in ("incomplete", "finished"):
        problems.append(f"log has no final status (got {status!r})")
    if status != "completed" and not reason:
        problems.append(f"log says {status!r} without a reason")
    report_path = path.with_suffix(".report.json")
    report: dict[str, Any] = {}
    if not report_path.is_file():
        problems.append(f"no report beside the log ({report_path})")
    else:
        report = json.loads(report_path.read_text(encoding="utf-8"))
        if report.get("status") != status:
            problems.append(f"report status {report.get('status')!r} != log status {status!r}")
        if (report.get("reason") or "") != reason:
            problems.append(f"report reason {report.get('reason')!r} != log reason {reason!r}")
        if data.report is not None and dict(data.report) != report:
            problems.append("the report file differs from the /report message in the log")
    buses = dict(report.get("buses") or {})
    if buses and status != "completed":
        problems += _bus_problems(buses)
        kinds = [e.kind.value for e in data.events]
        if "safe_stop" not in kinds or kinds.index("safe_stop") > kinds.index("run_finished"):
            problems.append("no safe_stop event before run_finished")
    return RunAudit(status, reason, buses, tuple(problems))


def _bus_problems(buses: dict[str, Any]) -> list[str]:
    out = []
    for name, bus in buses.items():
        trail = list(bus.get("trail", ()))
        if trail[-2:] != ["damping", "disabled"]:
            out.append(f"bus {name}: status trail {trail} does not end damping -> disabled")
        on = [i for i, te in (bus.get("torque_enable") or {}).items() if te != "off"]
        if on:
            out.append(f"bus {name}: nodes {on} did not read back torque off")
    return out
