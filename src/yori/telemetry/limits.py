"""Did every joint stay within its limits? :func:`check_joint_limits` on a logged run.

Checked from ``/joint_states`` against the robot description: position (``lower``/``upper``),
velocity (``|dq| <= velocity_limit``) and torque (``|tau| <=`` the actuator's peak torque, or
its continuous torque with ``torque="continuous"``). Consecutive samples over the same limit
form one :class:`LimitViolation` (start, end, and the worst sample), tagged with the step that
was running then. ``tolerance`` forgives small excursions (per kind, in the kind's unit).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from yori.planning.limits import LimitKind
from yori.robot.description import RobotDescription
from yori.telemetry.records import LogData
from yori.telemetry.steps import step_at

__all__ = ["LimitViolation", "check_joint_limits"]


@dataclass(frozen=True)
class LimitViolation:
    """One excursion of one joint over one limit."""

    joint: str
    kind: LimitKind
    t_start: float
    t_end: float
    t_peak: float
    value: float
    """The worst logged value (signed)."""
    limit: float
    """The bound it crossed (signed: the upper or the lower bound)."""
    step_id: str | None

    @property
    def excess(self) -> float:
        return abs(self.value - self.limit)

    def __str__(self) -> str:
        where = f" in step {self.step_id}" if self.step_id else ""
        return (
            f"{self.joint}: {self.kind.value} {self.value:.4g} beyond {self.limit:.4g} "
            f"at t={self.t_peak:.3f} s ({self.t_start:.3f}..{self.t_end:.3f} s){where}"
        )


def check_joint_limits(
    log: LogData,
    description: RobotDescription,
    *,
    tolerance: float | Mapping[str, float] = 0.0,
    torque: Literal["peak", "continuous"] = "peak",
) -> list[LimitViolation]:
    """Every limit excursion in the log's joint states, ordered by start time.

    Raises :class:`~yori.exceptions.UnknownNameError` for a logged joint the description lacks.
    """
    js = log.joints
    if len(js) == 0:
        return []
    idx = [description.joint_index(n) for n in js.names]
    lower, upper = description.lower[idx], description.upper[idx]
    vmax = description.velocity_limit[idx]
    tmax = (description.effort_limit if torque == "peak" else description.continuous_torque)[idx]

    def tol(kind: LimitKind) -> float:
        if isinstance(tolerance, Mapping):
            return float(tolerance.get(kind.value, 0.0))
        return float(tolerance)

    out: list[LimitViolation] = []
    for j, name in enumerate(js.names):
        checks: list[tuple[LimitKind, NDArray[np.float64], NDArray[np.float64]]] = [
            (LimitKind.POSITION, js.q[:, j] - upper[j], np.full(len(js), upper[j])),
            (LimitKind.POSITION, lower[j] - js.q[:, j], np.full(len(js), lower[j])),
            (LimitKind.VELOCITY, np.abs(js.dq[:, j]) - vmax[j], np.sign(js.dq[:, j]) * vmax[j]),
            (LimitKind.TORQUE, np.abs(js.tau[:, j]) - tmax[j], np.sign(js.tau[:, j]) * tmax[j]),
        ]
        values = {LimitKind.POSITION: js.q, LimitKind.VELOCITY: js.dq, LimitKind.TORQUE: js.tau}
        for kind, over, bound in checks:
            with np.errstate(invalid="ignore"):
                mask = np.nan_to_num(over, nan=-np.inf) > tol(kind)
            for a, b in _runs(mask):
                k = a + int(np.argmax(over[a:b]))
                out.append(
                    LimitViolation(
                        joint=name,
                        kind=kind,
                        t_start=float(js.t[a]),
                        t_end=float(js.t[b - 1]),
                        t_peak=float(js.t[k]),
                        value=float(values[kind][k, j]),
                        limit=float(bound[k]),
                        step_id=_step_id(log, float(js.t[k])),
                    )
                )
    out.sort(key=lambda v: (v.t_start, v.joint, v.kind.value))
    return out


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """Half-open index ranges [a, b) where ``mask`` is True."""
    if not mask.any():
        return []
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    return list(zip(starts.tolist(), ends.tolist(), strict=True))


def _step_id(log: LogData, t: float) -> str | None:
    s = step_at(log.steps, t)
    return None if s is None else s.step_id
