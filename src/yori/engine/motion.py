"""The executor's motion primitive: reach a kitchen frame, then move there smoothly.

``reach`` solves IK for an arm's tool point (``<arm>_tcp``) at a target position with the tool
axis along a target direction (5 constraints: the roll about the tool axis is left free, which
is what a 5-DoF arm with a tool changer can always honour). It runs the seed's WDLS
(:func:`yori.planning.ik.wdls.wdls_solve`, joint-limit weight eq. 2.32) on a stacked
position + axis task over the joints the step owns (the arm's five, plus the waist when the step
is not inside a ``parallel`` block), from several seeds, and verifies the answer by FK.

``segment`` makes the minimum-jerk (quintic, zero boundary velocity/acceleration) joint motion
between two configurations, with the shortest duration that keeps every joint inside its
velocity, acceleration and jerk limits (peak |dq| = 1.875 dq/T, |ddq| = 5.7735 dq/T^2,
|jerk| = 60 dq/T^3).
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.ik.wdls import WDLSParams, wdls_solve
from yori.planning.limits import JointLimits
from yori.planning.min_jerk import min_jerk
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["MotionPlanner", "Reach", "ToolTarget"]

FloatArray = NDArray[np.float64]

#: Peak |velocity| and |acceleration| of the unit minimum-jerk profile over unit time.
_PEAK_V = 1.875
_PEAK_A = 5.773502691896258
_PEAK_J = 60.0
LIMIT_MARGIN = 0.0
"""How far (rad) IK solutions keep inside the joint limits (0: the dishes are fitted to the full
range; the safety guard allows 0.02 rad of tracking overshoot)."""
FAR = 0.08
"""A residual (m) that no further restart will close: the target is out of reach."""


@dataclass(frozen=True)
class ToolTarget:
    """Where an arm's tool point must be: position (body frame) and tool-axis direction."""

    position: FloatArray
    axis: FloatArray | None = None
    label: str = ""
    rotation: FloatArray | None = None
    """Full orientation (3x3, body frame); when given the IK matches it exactly (6 constraints)."""
    axis_weight: float = 1.0
    """Below 1 the tool axis is a soft goal: best effort, only the position must be met."""


@dataclass(frozen=True)
class Reach:
    """An IK answer: the full 11-joint configuration and how well it meets the target."""

    q: FloatArray
    position_error: float
    axis_error: float
    limit_margin: float
    """Smallest distance (rad) of an owned joint to its limit."""


def _rotvec(R: FloatArray) -> FloatArray:
    """Rotation vector (axis * angle) of a rotation matrix (closed form; scipy near pi)."""
    cos = float(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    skew = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if cos > 0.999999:  # small angle: log(R) ~ vee(R - R^T) / 2
        return 0.5 * skew
    if cos < -0.99:
        from scipy.spatial.transform import Rotation

        return np.asarray(Rotation.from_matrix(R).as_rotvec())
    angle = float(np.arccos(cos))
    return angle / (2.0 * np.sin(angle)) * skew


class MotionPlanner:
    """IK + minimum-jerk segments on the robot model (pure: no backend, no I/O)."""

    def __init__(self, robot: RobotModel, limits: JointLimits, speed: float = 0.5) -> None:
        self.robot = robot
        self.limits = limits
        self.speed = speed
        """Fraction of the velocity/acceleration limits used by default (cooking is not a race)."""

    def owned(self, arm: str, with_waist: bool) -> list[int]:
        """Joint indices a step of ``arm`` may move."""
        idx = list(self.robot.description.chain_indices(arm))
        return idx if with_waist else idx[1:]

    def reach(
        self,
        arm: str,
        target: ToolTarget,
        q_start: ArrayLike,
        with_waist: bool = True,
        tolerance: float = 1e-3,
    ) -> Reach:
        """IK for ``<arm>_tcp`` at ``target``; raises :class:`NoSolutionFound` naming the residual."""
        q0 = np.asarray(q_start, dtype=float)
        idx = self.owned(arm, with_waist)
        frame = f"{arm}_tcp"
        lo, hi = self.limits.lower[idx] + LIMIT_MARGIN, self.limits.upper[idx] - LIMIT_MARGIN
        goal = np.asarray(target.position, dtype=float)
        axis = None if target.axis is None else np.asarray(target.axis, dtype=float)
        rotation = target.rotation

        def residual(x: FloatArray) -> tuple[FloatArray, FloatArray]:
            q = q0.copy()
            q[idx] = x
            T = self.robot.fk(q, frame)
            J = self.robot.jacobian(q, frame)[:, idx]
            err_p = goal - T[:3, 3]
            if rotation is not None:
                R_err = rotation @ T[:3, :3].T
                angle_axis = _rotvec(R_err)
                return np.concatenate([err_p, angle_axis]), J
            if axis is None:
                return err_p, J[:3]
            z = T[:3, 2]
            err_r = np.cross(z, axis)
            P = np.eye(3) - np.outer(z, z)
            w = target.axis_weight
            return np.concatenate([err_p, w * err_r]), np.vstack([J[:3], w * (P @ J[3:])])

        params = WDLSParams(max_iterations=200, tolerance=tolerance * 0.01)
        # restarts seeded by the target's name: the same plan in every process (hash() is not)
        rng = np.random.default_rng(zlib.crc32(f"{arm}/{target.label}".encode()))
        seeds = [q0[idx]] + [rng.uniform(lo, hi) for _ in range(6)]
        best: Reach | None = None
        worst: Reach | None = None
        if rotation is not None and with_waist:  # 6 joints, 6 constraints: closed form first
            exact = self._analytic(arm, goal, rotation, q0, tolerance)
            if exact is not None:
                return exact
        soft = axis is not None and rotation is None and target.axis_weight < 1.0
        for attempt, seed in enumerate(seeds):
            if best is None and worst is not None and attempt >= 3 and worst.position_error > FAR:
                break  # every start ends far away: out of reach, do not burn the other restarts
            if soft:  # position first, then the axis in the position task's null space
                position_only = ToolTarget(goal, None, target.label)
                result = wdls_solve(
                    self._residual_fn(position_only, q0, idx, frame), seed, lo, hi, params
                )
                x = self._refine_axis(q0, idx, frame, goal, axis, result.q, lo, hi)  # type: ignore[arg-type]
            else:
                x = wdls_solve(residual, seed, lo, hi, params).q
            q = q0.copy()
            q[idx] = x
            T = self.robot.fk(q, frame)
            perr = float(np.linalg.norm(T[:3, 3] - goal))
            if rotation is not None:
                aerr = float(np.linalg.norm(_rotvec(rotation @ T[:3, :3].T)))
            elif axis is not None:
                aerr = float(np.arccos(np.clip(T[:3, 2] @ axis, -1.0, 1.0)))
            else:
                aerr = 0.0
            margin = float(np.min(np.minimum(x - lo, hi - x)))
            cand = Reach(q, perr, aerr, margin)
            ok = perr < tolerance and (target.axis_weight < 1.0 or aerr < 10 * tolerance)

            if ok and (best is None or np.abs(q - q0).sum() < np.abs(best.q - q0).sum()):
                best = cand
                if np.abs(x - q0[idx]).max() < 2.0:
                    break
            elif worst is None or perr < worst.position_error:
                worst = cand
        if best is None:
            detail = (
                f"best residual {worst.position_error * 1000:.1f} mm, axis {np.degrees(worst.axis_error):.1f} deg"
                if worst
                else "no IK iterate"
            )
            raise NoSolutionFound(
                f"{arm} arm cannot reach {target.label or goal.round(3).tolist()}: {detail}"
            )
        return best

    def _analytic(
        self, arm: str, goal: FloatArray, rotation: FloatArray, q0: FloatArray, tolerance: float
    ) -> Reach | None:
        """The branch of the seed's closed-form IK nearest ``q0`` within the limits, if any."""
        from yori.planning.ik.analytic import solve_analytic

        chain = list(self.robot.description.chain_indices(arm))
        T_ee = np.eye(4)
        T_ee[:3, :3] = rotation
        T_ee[:3, 3] = goal - self.robot.description.tcp_offset * rotation[:, 2]
        lo, hi = self.limits.lower[chain] + LIMIT_MARGIN, self.limits.upper[chain] - LIMIT_MARGIN
        branch = solve_analytic(arm, T_ee, "model", lower=lo, upper=hi).nearest(q0[chain])
        if branch is None:
            return None
        q = q0.copy()
        q[chain] = branch.q
        T = self.robot.fk(q, f"{arm}_tcp")  # verify independently of the closed form
        perr = float(np.linalg.norm(T[:3, 3] - goal))
        aerr = float(np.linalg.norm(_rotvec(rotation @ T[:3, :3].T)))
        if perr > tolerance or aerr > 10 * tolerance:
            return None
        margin = float(np.min(np.minimum(branch.q - lo, hi - branch.q)))
        return Reach(q, perr, aerr, margin)

    def _residual_fn(self, target: ToolTarget, q0: FloatArray, idx: list[int], frame: str):  # type: ignore[no-untyped-def]
        goal = np.asarray(target.position, dtype=float)

        def residual(x: FloatArray) -> tuple[FloatArray, FloatArray]:
            q = q0.copy()
            q[idx] = x
            return goal - self.robot.fk(q, frame)[:3, 3], self.robot.jacobian(q, frame)[:3, idx]

        return residual

    def _refine_axis(
        self,
        q0: FloatArray,
        idx: list[int],
        frame: str,
        goal: FloatArray,
        axis: FloatArray,
        x: FloatArray,
        lo: FloatArray,
        hi: FloatArray,
        iterations: int = 100,
        damping: float = 1e-4,
    ) -> FloatArray:
        """Task-priority refinement (Siciliano-Slotine): hold the position, turn the tool axis
        towards ``axis`` as far as the position task's null space allows."""
        x = x.copy()
        for _ in range(iterations):
            q = q0.copy()
            q[idx] = x
            T = self.robot.fk(q, frame)
            J = self.robot.jacobian(q, frame)[:, idx]
            z = T[:3, 2]
            e_p = goal - T[:3, 3]
            e_r = np.cross(z, axis)
            Jp = J[:3]
            Jr = (np.eye(3) - np.outer(z, z)) @ J[3:]
            Jp_pinv = Jp.T @ np.linalg.inv(Jp @ Jp.T + damping * np.eye(3))
            dq1 = Jp_pinv @ e_p
            N = np.eye(len(idx)) - Jp_pinv @ Jp
            JrN = Jr @ N
            dq2 = N @ JrN.T @ np.linalg.solve(JrN @ JrN.T + 1e-3 * np.eye(3), e_r - Jr @ dq1)
            step = dq1 + 0.5 * dq2
            step *= min(1.0, 0.2 / max(float(np.abs(step).max()), 1e-12))
            x = np.clip(x + step, lo, hi)
            if float(np.abs(step).max()) < 1e-7:
                break
        return x

    def duration_for(self, q0: ArrayLike, q1: ArrayLike, minimum: float = 0.3) -> float:
        """Shortest min-jerk duration within ``speed`` x the velocity/acceleration limits."""
        d = np.abs(np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float))
        v = self.speed * self.limits.velocity
        a = self.speed * self.limits.acceleration
        t_v = float(np.max(_PEAK_V * d / v))
        t_a = float(np.max(np.sqrt(_PEAK_A * d / a)))
        t_j = float(np.max(np.cbrt(_PEAK_J * d / (self.speed * self.limits.jerk))))
        return max(minimum, t_v, t_a, t_j)

    def segment(self, q0: ArrayLike, q1: ArrayLike, duration: float | None = None) -> Trajectory:
        """Min-jerk motion of all 11 joints from ``q0`` to ``q1``."""
        T = self.duration_for(q0, q1) if duration is None else float(duration)
        return min_jerk(q0, q1, self.robot.joint_names, T, dt=0.01, label="min_jerk")
