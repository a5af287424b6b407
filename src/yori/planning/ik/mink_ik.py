"""The mink backend (default): differential IK on the simulation's MJCF, QP solved by daqp.

Each iteration solves mink's QP (frame tasks for the targets, a light posture task towards the
start, joint limits as inequalities, and collision avoidance between the two arms and between
each arm and the torso) and integrates the velocity with ``dt``. Targets are in the body frame;
the model's root body ``base`` sits at its world pose (1.25 m up), applied here. Pass a scene
(``model_path``) and ``environment_geoms`` to avoid the kitchen as well.

The robot's geoms are filtered (contype 2 / conaffinity 1) so that the simulation skips self
contacts; the IK keeps its own copy of the model with the filter opened for the arm pairs.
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

__all__ = ["MinkIK"]

FloatArray = NDArray[np.float64]
_TORSO_GEOMS = ("pedestal", "torso")


def _arm_geoms(model: Any, mujoco: Any, arm: str) -> list[int]:
    """Geoms on the bodies of ``arm`` beyond the shoulder-yaw link."""
    out = []
    for g in range(model.ngeom):
        body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, model.geom_bodyid[g]) or ""
        if body.startswith(f"{arm}_link") and body != f"{arm}_link2":
            out.append(g)
    return out


@register_backend("mink")
@dataclass
class MinkIK(IKSolver):
    """mink + daqp on ``robot.xml`` (or a scene that includes it)."""

    model_path: Path | None = None
    solver: str = "daqp"
    dt: float = 1.0
    damping: float = 1e-9
    posture_cost: float = 1e-4
    avoid_collisions: bool = True
    environment_geoms: tuple[str, ...] = ()
    min_distance: float = 0.005  # m, kept between avoided geom pairs
    stall_window: int = 25  # abandon a start whose error fell < 5 % over this many iterations
    _state: dict[str, Any] = field(default_factory=dict, init=False, repr=False)

    def _setup(self) -> dict[str, Any]:
        if self._state:
            return self._state
        mujoco = require("mujoco")
        mink = require("mink")
        if self.model_path is None:
            from yori.robot.paths import model_dir

            path = model_dir() / "robot.xml"
        else:
            path = Path(self.model_path)
        model = mujoco.MjModel.from_xml_path(str(path))
        qadr = np.array([model.jnt_qposadr[model.joint(n).id] for n in JOINT_NAMES])
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        base = model.body("base").id
        T_wb = np.eye(4)
        T_wb[:3, :3] = data.xmat[base].reshape(3, 3)
        T_wb[:3, 3] = data.xpos[base]
        limits: list[Any] = [mink.ConfigurationLimit(model)]
        if self.avoid_collisions:
            left, right = _arm_geoms(model, mujoco, "left"), _arm_geoms(model, mujoco, "right")
            torso = [model.geom(n).id for n in _TORSO_GEOMS]
            env = [model.geom(n).id for n in self.environment_geoms]
            for g in left + right + torso + env:  # open the sim's self-contact filter, here only
                model.geom_contype[g] |= 1
                model.geom_conaffinity[g] |= 1
            pairs = [(left, right), (left, torso), (right, torso)]
            if env:
                pairs.append((left + right, env))
            limits.append(
                mink.CollisionAvoidanceLimit(
                    model,
                    pairs,
                    minimum_distance_from_collisions=self.min_distance,
                    collision_detection_distance=0.05,
                )
            )
        self._state.update(
            mujoco=mujoco,
            mink=mink,
            model=model,
            qadr=qadr,
            T_wb=T_wb,
            T_bw=np.linalg.inv(T_wb),
            config=mink.Configuration(model),
            limits=limits,
        )
        return self._state

    def solve_from(
        self, targets: Sequence[IKTarget], q0: FloatArray, limits: JointLimits
    ) -> IKAttempt:
        st = self._setup()
        mink, cfg, qadr = st["mink"], st["config"], st["qadr"]
        q_full = np.zeros(st["model"].nq)
        q_full[qadr] = q0
        cfg.update(q_full)
        tasks: list[Any] = []
        for t in targets:
            task = mink.FrameTask(
                t.frame_name,
                "site",
                position_cost=t.position_weight,
                orientation_cost=0.0 if t.position_only else t.orientation_weight,
                lm_damping=1e-6,
            )
            goal = np.eye(4)
            if t.pose is not None:
                goal = t.pose.copy()
            goal[:3, 3] = t.goal_position
            task.set_target(mink.SE3.from_matrix(st["T_wb"] @ goal))
            tasks.append(task)
        posture = mink.PostureTask(st["model"], cost=self.posture_cost)
        posture.set_target(q_full)
        tasks.append(posture)
        note = ""
        it = 0
        history: list[float] = []
        for it in range(1, self.options.max_iterations + 1):  # noqa: B007 (used after)
            err = self._error(targets, cfg, st)
            if err <= 0.5:
                break
            history.append(err)
            if len(history) > self.stall_window and err > 0.95 * history[-1 - self.stall_window]:
                note = f"mink stalled (no progress in {self.stall_window} iterations)"
                break
            try:
                v = mink.solve_ik(
                    cfg,
                    tasks,
                    self.dt,
                    self.solver,
                    damping=self.damping,
                    limits=st["limits"],
                )
            except mink.NoSolutionFound as exc:
                note = f"mink QP failed: {exc}"
                break
            cfg.integrate_inplace(v, self.dt)
        return IKAttempt(q=np.array(cfg.q[qadr]), iterations=it, note=note)

    def _error(self, targets: Sequence[IKTarget], cfg: Any, st: dict[str, Any]) -> float:
        """Largest target error in units of the tolerances."""
        opt = self.options
        worst = 0.0
        for t in targets:
            T = st["T_bw"] @ cfg.get_transform_frame_to_world(t.frame_name, "site").as_matrix()
            pe = float(np.linalg.norm(T[:3, 3] - t.goal_position))
            worst = max(worst, pe / opt.position_tolerance)
            if t.pose is not None:
                re = rotation_angle(T[:3, :3].T @ t.pose[:3, :3])
                worst = max(worst, re / opt.rotation_tolerance)
        return float(worst)
