"""Reproducible sets of reachable IK targets (for the backend agreement test and benchmark).

Targets are the FK (by the DH closed form) of random in-limit configurations whose tool points
are in front of the robot, so each has at least one exact, in-limit solution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.planning.ik.base import IKTarget
from yori.planning.ik.kinematics import DHKinematics
from yori.planning.ik.limits import JointLimits, default_limits

__all__ = ["TargetCase", "reachable_targets"]


@dataclass(frozen=True)
class TargetCase:
    """One IK problem: its targets and the configuration they were made from."""

    targets: tuple[IKTarget, ...]
    source_q: NDArray[np.float64]


def _in_front(kin: DHKinematics, q: NDArray[np.float64], arms: tuple[str, ...]) -> bool:
    pts = [kin.fk(q, f"{a}_tcp")[:3, 3] for a in arms]
    elbows_clear = all(kin.fk(q, f"{a}_ee")[0, 3] > 0.2 for a in arms)
    ok = all(p[0] > 0.3 and -0.7 < p[2] < 0.3 for p in pts) and elbows_clear
    if len(pts) == 2:
        ok = ok and float(np.linalg.norm(pts[0] - pts[1])) > 0.2 and pts[0][1] > pts[1][1]
    return ok


def reachable_targets(
    n: int = 200,
    seed: int = 0,
    limits: JointLimits | None = None,
    margin: float = 0.1,
    both_arms_every: int = 5,
) -> tuple[TargetCase, ...]:
    """``n`` full-pose tcp cases: alternating left / right, every ``both_arms_every``-th both."""
    lim = limits or default_limits()
    kin = DHKinematics()
    rng = np.random.default_rng(seed)
    cases: list[TargetCase] = []
    while len(cases) < n:
        k = len(cases)
        arms: tuple[str, ...]
        if both_arms_every and k % both_arms_every == both_arms_every - 1:
            arms = ("left", "right")
        else:
            arms = ("left",) if k % 2 == 0 else ("right",)
        q = lim.sample(rng, margin)
        if not _in_front(kin, q, arms):
            continue
        tg = tuple(IKTarget.at_pose(a, kin.fk(q, f"{a}_tcp")) for a in arms)
        cases.append(TargetCase(targets=tg, source_q=q))
    return tuple(cases)
