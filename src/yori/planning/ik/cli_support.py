"""What ``yori-cli robot ik`` prints: JSON-able dicts of analytic IK branches.

``yori.commands.robot`` parses the options and calls :func:`ik_command`; this module
does no I/O. The pose is the "ee" frame (DH frame 6, wrist centre) in the body frame, like
``yori-cli robot fk`` prints it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from yori.exceptions import InvalidInputError
from yori.planning.ik.analytic import Convention, check_convention, solve_analytic
from yori.planning.ik.analytic_position import solve_analytic_position
from yori.planning.ik.limits import check_arm

__all__ = ["ik_command"]


def ik_command(
    arm: str,
    position: Sequence[float],
    rotation_or_None: Sequence[Sequence[float]] | Sequence[float] | None,
    all_branches: bool,
    convention: Convention = "model",
) -> list[dict[str, object]]:
    """Analytic IK of ``arm``'s "ee" frame; one dict per branch.

    ``rotation_or_None`` is a 3x3 rotation (nested or 9 numbers row-major); ``None`` solves
    position only, holding the waist and the wrist joints at zero (model convention). Branches
    are sorted in-limit first, then by distance from the zero pose; without ``all_branches`` only
    the first is returned. Each dict: ``q`` (6 numbers: waist, shoulder yaw, shoulder pitch,
    elbow, wrist pitch, wrist roll, in ``convention``), ``convention``, ``within_limits``,
    ``violations`` (joint names), ``wrist``/``shoulder``/``elbow`` (branch signs), ``singular``.
    An unreachable pose raises :class:`~yori.planning.ik.analytic.UnreachablePose` (exit 3).
    """
    check_arm(arm)
    check_convention(convention)
    p = np.asarray(position, dtype=float).reshape(-1)
    if p.shape != (3,):
        raise InvalidInputError(f"--position needs 3 numbers, got {p.size}")
    if rotation_or_None is None:
        hold = np.zeros(6) if convention == "model" else _dh_zero()
        sol = solve_analytic_position(arm, p, hold, 0.0, convention)
    else:
        flat = np.asarray(rotation_or_None, dtype=float).reshape(-1)
        if flat.size != 9:
            raise InvalidInputError(f"--rotation needs 9 numbers (3x3 row-major), got {flat.size}")
        R = flat.reshape(3, 3)
        if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
            raise InvalidInputError("--rotation is not a rotation matrix (R^T R != I or det < 0)")
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, p
        sol = solve_analytic(arm, T, convention)
    sol.raise_if_empty()
    ref = np.zeros(6) if convention == "model" else _dh_zero()
    branches = sorted(
        sol.branches,
        key=lambda b: (not b.within_limits, float(np.linalg.norm(b.q - ref))),
    )
    if not all_branches:
        branches = branches[:1]
    return [
        {
            "q": [float(v) for v in b.q],
            "convention": b.convention,
            "within_limits": b.within_limits,
            "violations": list(b.violations),
            "wrist": b.wrist,
            "shoulder": b.shoulder,
            "elbow": b.elbow,
            "singular": b.singular,
        }
        for b in branches
    ]


def _dh_zero() -> np.ndarray:
    from yori.robot.dh import MODEL_TO_DH

    return np.asarray(MODEL_TO_DH, dtype=float)
