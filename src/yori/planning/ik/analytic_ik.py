"""The analytic IK backend: closed-form branches, the one nearest the seed within the limits.

Full-pose targets use :func:`~yori.planning.ik.analytic.solve_analytic` (restarts cannot change
the answer, so none are run). Position-only targets hold the waist and the wrist joints at the
start values and solve the shoulder and elbow in closed form
(:func:`~yori.planning.ik.analytic_position.solve_analytic_position`); restarts then vary the
held joints. With full poses on both arms, the two chains each fix the shared waist: that
succeeds only where they agree (generically they do not: 12 equations, 11 joints).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import InvalidInputError
from yori.planning.ik.analytic import IKBranch, solve_analytic
from yori.planning.ik.analytic_position import solve_analytic_position
from yori.planning.ik.base import IKAttempt, IKSolver, IKTarget, register_backend
from yori.planning.ik.limits import TCP_OFFSET, JointLimits, chain_indices

__all__ = ["AnalyticIK"]

FloatArray = NDArray[np.float64]
_WAIST_TOL = 1e-9


def _tool(target: IKTarget) -> float:
    return TCP_OFFSET if target.frame == "tcp" else 0.0


def _ee_pose(target: IKTarget) -> FloatArray:
    if target.pose is None:
        raise InvalidInputError("a full-pose target is needed here")
    T = target.pose.copy()
    T[:3, 3] -= _tool(target) * T[:3, 2]
    return T


def _by_distance(branches: Sequence[IKBranch], ref: FloatArray) -> list[IKBranch]:
    return sorted(branches, key=lambda b: float(np.linalg.norm(b.q - ref)))


@register_backend("analytic")
@dataclass
class AnalyticIK(IKSolver):
    """Closed-form IK (seed eq. 2.12-2.31, derived anew) behind the common interface."""

    def solve_from(
        self, targets: Sequence[IKTarget], q0: FloatArray, limits: JointLimits
    ) -> IKAttempt:
        """The closed-form branches for ``target`` as an ``IKResult``, the one nearest ``q0`` first.

        Long because it handles the backend protocol's every case in one place (full pose,
        position + axis, each arm, both arms with a shared waist)."""
        arms = [t.arm for t in targets]
        if len(set(arms)) != len(arms):
            raise InvalidInputError("the analytic IK backend takes at most one target per arm")
        q = q0.copy()
        notes: list[str] = []
        pose_targets = [t for t in targets if not t.position_only]
        chosen: dict[str, list[IKBranch]] = {}
        for t in pose_targets:
            lo, hi = limits.chain(t.arm)
            idx = list(chain_indices(t.arm))
            sol = solve_analytic(
                t.arm, _ee_pose(t), "model", lower=lo, upper=hi, singular_t6=float(q0[idx[5]])
            )
            if not sol.feasible:
                if sol.branches:
                    bad = sorted({v for b in sol.branches for v in b.violations})
                    notes.append(
                        f"{t.arm}: all {len(sol)} branches violate the joint limits "
                        f"({', '.join(bad)})"
                    )
                else:
                    notes.append(f"{t.arm}: out of reach ({sol.reason})")
                return IKAttempt(
                    q=q, iterations=1, note="; ".join(notes), final=True, unreachable=True
                )
            chosen[t.arm] = _by_distance(sol.feasible, q0[idx])
        if len(chosen) == 2:
            pairs = [(bl, br) for bl in chosen["left"] for br in chosen["right"]]
            agree = [p for p in pairs if abs(p[0].q[0] - p[1].q[0]) < _WAIST_TOL]
            if not agree:
                bl, br = min(pairs, key=lambda p: abs(p[0].q[0] - p[1].q[0]))
                notes.append(
                    f"both poses fix the shared waist: left needs {bl.q[0]:.4f} rad, "
                    f"right needs {br.q[0]:.4f} rad"
                )
                q[list(chain_indices("left"))] = bl.q
                q[list(chain_indices("right"))[1:]] = br.q[1:]
                return IKAttempt(
                    q=q, iterations=1, note="; ".join(notes), final=True, unreachable=True
                )
            chosen = {"left": [agree[0][0]], "right": [agree[0][1]]}
        for arm, branches in chosen.items():
            q[list(chain_indices(arm))] = branches[0].q
        for t in targets:
            if not t.position_only:
                continue
            lo, hi = limits.chain(t.arm)
            idx = list(chain_indices(t.arm))
            psol = solve_analytic_position(
                t.arm, t.goal_position, q[idx], _tool(t), lower=lo, upper=hi
            )
            if not psol.feasible:
                notes.append(
                    f"{t.arm}: no in-limit shoulder/elbow solution with the waist and wrist held"
                    + (f" ({psol.reason})" if psol.reason else "")
                )
                continue
            q[idx] = _by_distance(psol.feasible, q[idx])[0].q
        return IKAttempt(
            q=q,
            iterations=1,
            note="; ".join(notes),
            final=not any(t.position_only for t in targets),
        )
