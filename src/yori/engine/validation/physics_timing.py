"""The physics level's tracking findings (``P005``) and timing notes (``P100``, ``P101``) over
a simulated run's executed leaves (pairs of :class:`~.physics_probe.ProbeStep` and the step's
prediction)."""

from __future__ import annotations

from typing import Any

import numpy as np

from yori.engine.validation.physics_findings import diag, who
from yori.schemas.diagnostics import Diagnostic, Severity

__all__ = ["SETTLE_BOUND", "TRACKING_BOUND", "timing_notes", "tracking_findings"]

TRACKING_BOUND = 0.05
"""Largest joint tracking error (rad) allowed during the run."""
SETTLE_BOUND = 0.02
"""Largest joint error (rad) of a step's arm against its planned final configuration."""


def tracking_findings(cell: Any, result: Any, leaves: list[tuple[Any, Any]]) -> list[Diagnostic]:
    """``P005``: the run's largest tracking error, and each step's arm against its plan's end."""
    out = []
    if result.max_tracking_error > TRACKING_BOUND:
        out.append(
            diag(
                "P005",
                cell.plan.root,
                f"largest joint tracking error {result.max_tracking_error:.3f} rad, bound {TRACKING_BOUND:g} rad",
            )
        )
    planner = cell.planner
    for s, p in leaves:
        if p.plan is None or s.q_end is None or s.kind != "step_succeeded":
            continue
        idx = (
            [0]
            if p.call.skill == "waist_turn"
            else sorted({j for a in p.call.arms for j in planner.owned(a, False)})
        )
        if not idx:
            continue
        planned = p.plan.q_end if s.q_ref_end is None else s.q_ref_end
        err = np.abs(s.q_end[idx] - planned[idx])
        j = int(np.argmax(err))
        if err[j] > SETTLE_BOUND:
            joint = cell.robot.joint_names[idx[j]]
            out.append(
                diag(
                    "P005",
                    p.call,
                    f"{who(p.call)}: {joint} ended {err[j]:.3f} rad from its planned position (bound {SETTLE_BOUND:g} rad)",
                )
            )
    return out


def timing_notes(
    cell: Any, predicted: list[Any], result: Any, leaves: list[tuple[Any, Any]]
) -> list[Diagnostic]:
    """``P100`` per executed step (planned vs simulated), ``P101`` for the dish."""
    from yori.engine.compiler.render_tree import estimate

    times = estimate(cell.plan, predicted)
    out = []
    for s, p in leaves:
        planned = sum(g.duration for g in p.plan.segments) if p.plan is not None else float("nan")
        ran = (s.finished if s.finished is not None else result.duration) - s.started
        out.append(
            diag(
                "P100",
                p.call,
                f"{who(p.call)}: planned {planned:.2f} s, simulated {ran:.2f} s",
                severity=Severity.NOTE,
            )
        )
    speed = result.duration / max(result.wall_time, 1e-9)
    out.append(
        diag(
            "P101",
            cell.plan.root,
            f"dish {cell.plan.name!r}: planned {times.seconds(cell.plan.root):.2f} s, simulated {result.duration:.2f} s ({result.status}) in {result.wall_time:.1f} s wall ({speed:.1f}x real time)",
            severity=Severity.NOTE,
        )
    )
    return out
