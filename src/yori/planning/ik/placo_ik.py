"""The placo backend: placo's QP kinematics solver on ``robot.urdf``, floating base masked.

Strict priorities: far from the goal the targets are soft tasks (a damped step that always
exists); once every target is within ``switch_distance`` they become *hard* equality tasks,
above a weak regularisation (placo's two priority levels), which converges in a few Newton
steps. If a hard step is infeasible (a joint limit in the way) that iteration falls back to soft.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.planning.ik.base import IKAttempt, IKSolver, IKTarget, register_backend
from yori.planning.ik.limits import JOINT_NAMES, JointLimits
from yori.planning.ik.se3 import rotation_angle

__all__ = ["PlacoIK"]

FloatArray = NDArray[np.float64]


@register_backend("placo")
@dataclass
class PlacoIK(IKSolver):
    """placo ``KinematicsSolver`` behind the common interface."""

    urdf_path: Path | None = None
    regularization: float = 1e-6
    switch_distance: float = 0.01  # m (and rad): soft -> hard below this error
    stall_window: int = 25  # abandon a start whose error fell < 5 % over this many iterations
    _state: dict[str, Any] = field(default_factory=dict, init=False, repr=False)

    def _setup(self) -> dict[str, Any]:
        if not self._state:
            import warnings

            with warnings.catch_warnings():  # pinocchio 3.8 imports hppfcl, which warns
                warnings.simplefilter("ignore", DeprecationWarning)
                placo = require("placo")
            if self.urdf_path is None:
                from yori.robot.paths import model_dir

                path = model_dir() / "robot.urdf"
            else:
                path = Path(self.urdf_path)
            robot = placo.RobotWrapper(str(path), placo.Flags.ignore_collisions)
            self._state.update(placo=placo, robot=robot)
        return self._state

    def solve_from(
        self, targets: Sequence[IKTarget], q0: FloatArray, limits: JointLimits
    ) -> IKAttempt:
        st = self._setup()
        placo, robot = st["placo"], st["robot"]
        for name, lo, hi, v in zip(JOINT_NAMES, limits.lower, limits.upper, q0, strict=True):
            robot.set_joint_limits(name, lo, hi)
            robot.set_joint(name, float(v))
        robot.update_kinematics()
        solver = placo.KinematicsSolver(robot)
        solver.mask_fbase(True)
        solver.enable_joint_limits(True)
        solver.enable_velocity_limits(False)
        tasks = []
        for t in targets:
            if t.pose is None:
                task = solver.add_position_task(t.frame_name, np.array(t.goal_position))
            else:
                task = solver.add_frame_task(t.frame_name, np.array(t.pose))
            tasks.append((t, task))
        solver.add_regularization_task(self.regularization)
        hard = False
        self._configure(tasks, "soft")
        note = ""
        it = 0
        opt = self.options
        history: list[float] = []
        for it in range(1, opt.max_iterations + 1):  # noqa: B007 (used after)
            errs = [self._errors(robot, t) for t, _ in tasks]
            err = max(
                max(pe / opt.position_tolerance, re / opt.rotation_tolerance) for pe, re in errs
            )
            if err <= 0.5:
                break
            history.append(err)
            if len(history) > self.stall_window and err > 0.95 * history[-1 - self.stall_window]:
                note = f"placo stalled (no progress in {self.stall_window} iterations)"
                break
            want_hard = all(max(pe, re) < self.switch_distance for pe, re in errs)
            if want_hard != hard:
                self._configure(tasks, "hard" if want_hard else "soft")
                hard = want_hard
            try:
                solver.solve(True)
            except RuntimeError as exc:
                if not hard:
                    note = f"placo QP failed: {exc}"
                    break
                self._configure(tasks, "soft")
                hard = False
                solver.solve(True)
            robot.update_kinematics()
        q = np.array([robot.get_joint(n) for n in JOINT_NAMES])
        return IKAttempt(q=q, iterations=it, note=note)

    @staticmethod
    def _configure(tasks: list[tuple[IKTarget, Any]], priority: str) -> None:
        for t, task in tasks:
            if t.pose is None:
                task.configure(t.frame_name, priority, t.position_weight)
            else:
                task.configure(t.frame_name, priority, t.position_weight, t.orientation_weight)

    @staticmethod
    def _errors(robot: Any, t: IKTarget) -> tuple[float, float]:
        T = robot.get_T_world_frame(t.frame_name)
        pe = float(np.linalg.norm(T[:3, 3] - t.goal_position))
        re = 0.0 if t.pose is None else rotation_angle(T[:3, :3].T @ t.pose[:3, :3])
        return pe, re
