"""The ``kinematic`` and ``dynamic`` levels of the validation ladder.

Both plan every skill in order against the predicted belief (:meth:`Cell.predict`), with no
backend. ``kinematic``: every IK target of every step is reachable within the joint limits
(failures name the step, the arm and the residual). ``dynamic``: every planned trajectory stays
within the position, velocity, acceleration, jerk and peak-torque limits with the payload each
arm carries (RNEA), the worst margin named by step, joint and time. Both exit 3 (infeasible).
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

from yori.engine.checks import CheckContext, register_level
from yori.exceptions import EXIT_INFEASIBLE
from yori.schemas.diagnostics import Diagnostic

__all__ = ["dynamic", "kinematic"]


@lru_cache(maxsize=8)
def _predicted(path: str, mtime: float) -> tuple:  # type: ignore[type-arg]
    from yori.engine.session import Cell

    cell = Cell.from_recipe(path)
    return cell, tuple(cell.predict())


def _steps(ctx: CheckContext) -> tuple:  # type: ignore[type-arg]
    if ctx.plan.kind != "recipe":
        return None, ()
    p = Path(ctx.path)
    return _predicted(str(p), p.stat().st_mtime)


def kinematic(ctx: CheckContext) -> Iterable[Diagnostic]:
    _cell, steps = _steps(ctx)
    for step in steps:
        if step.error is not None:
            yield Diagnostic(
                "K001",
                f"step {step.call.label!r} ({step.call.skill}, arm {'/'.join(step.call.arms) or '-'}): {step.error}",
                step.call.pos,
                via=step.call.via,
                exit_code=EXIT_INFEASIBLE,
            )


def dynamic(ctx: CheckContext) -> Iterable[Diagnostic]:
    cell, steps = _steps(ctx)
    if cell is None:
        return
    for step in steps:
        if step.plan is None:
            continue
        for seg in step.plan.segments:
            if seg.trajectory is None:
                continue
            model = cell.robot
            for arm, mass in seg.payloads.items():
                if mass > 0:
                    model = model.with_payload(arm, mass)
            report = seg.trajectory.check_limits(cell.limits, model)
            for kind, margin in report.margins.items():
                if margin.margin < 0:
                    yield Diagnostic(
                        "D001",
                        f"step {step.call.label!r} ({step.call.skill}), segment {seg.label!r}: "
                        f"{kind} of {margin.joint} reaches {margin.value:+.3g} at t={margin.time:.2f} s, "
                        f"limit {margin.limit:.3g} (margin {margin.margin:+.3g})",
                        step.call.pos,
                        via=step.call.via,
                        exit_code=EXIT_INFEASIBLE,
                    )


register_level("kinematic", kinematic, replace=True)
register_level("dynamic", dynamic, replace=True)
