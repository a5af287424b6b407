"""Inverse kinematics: closed form (all branches), WDLS, mink and placo behind one interface.

>>> import numpy as np
>>> from yori.planning.ik import IKTarget, make_solver
>>> T = np.eye(4); T[:3, 3] = (0.5, 0.3, -0.3)
>>> result = make_solver("wdls").solve(IKTarget.at_position("left", T[:3, 3]))
>>> result.success
True
"""

from __future__ import annotations

from yori.planning.ik.analytic import (
    AnalyticSolution,
    IKBranch,
    UnreachablePose,
    solve_analytic,
    to_convention,
)
from yori.planning.ik.analytic_position import solve_analytic_position
from yori.planning.ik.base import (
    IKAttempt,
    IKFailed,
    IKOptions,
    IKResult,
    IKSolver,
    IKStatus,
    IKTarget,
    TargetReport,
    backend_names,
    make_solver,
    register_backend,
)
from yori.planning.ik.kinematics import DHKinematics, Kinematics
from yori.planning.ik.limits import JOINT_NAMES, JointLimits, default_limits
from yori.planning.ik.wdls import WDLSParams, WDLSResult, joint_limit_weight, wdls_pose, wdls_solve

__all__ = [
    "JOINT_NAMES",
    "AnalyticSolution",
    "DHKinematics",
    "IKAttempt",
    "IKBranch",
    "IKFailed",
    "IKOptions",
    "IKResult",
    "IKSolver",
    "IKStatus",
    "IKTarget",
    "JointLimits",
    "Kinematics",
    "TargetReport",
    "UnreachablePose",
    "WDLSParams",
    "WDLSResult",
    "backend_names",
    "default_limits",
    "joint_limit_weight",
    "make_solver",
    "register_backend",
    "solve_analytic",
    "solve_analytic_position",
    "to_convention",
    "wdls_pose",
    "wdls_solve",
]
