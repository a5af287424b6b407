"""One multi-start WDLS reach of the joint planner (:class:`ReachSolve`), the targets and
answers it works with (:class:`ToolTarget`, :class:`Reach`) and its failure
(:class:`Unreachable`); :mod:`yori.planning.joint_planner` runs it and remembers its answers."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import cast

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.ik.wdls import WDLSParams, WDLSResult, wdls_solve
from yori.planning.reach_kinematics import cross3, refine_axis, rotvec
from yori.planning.reach_kinematics import kinematics as frame_kinematics
from yori.robot.model import RobotModel

__all__ = ["FAR", "Reach", "ReachSolve", "ToolTarget", "Unreachable"]

FloatArray = NDArray[np.float64]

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


class Unreachable(NoSolutionFound):
    """A reach that no start solved. The message names the best residual of the failed starts,
    computed when first read (most failed reaches are caught and retried with a relaxed target,
    and nobody reads theirs): finishing the starts abandoned at a stall costs what they saved."""

    def __init__(self, head: str, detail: Callable[[], str]) -> None:
        super().__init__(head)
        self._head = head
        self._detail: Callable[[], str] | None = detail

    def __str__(self) -> str:
        if self._detail is not None:
            self.args = (f"{self._head}: {self._detail()}",)
            self._detail = None
        return str(self.args[0])

    def __reduce__(self) -> tuple[type, tuple[str]]:  # pickles as the plain error it reads as
        return NoSolutionFound, (str(self),)


class ReachSolve:
    """One multi-start WDLS solve: the target, the owned joints ``idx`` and their bounds,
    shared by its steps (a start, its evaluation, its continuation past a stall)."""

    def __init__(
        self,
        robot: RobotModel,
        target: ToolTarget,
        q0: FloatArray,
        idx: list[int],
        frame: str,
        lo: FloatArray,
        hi: FloatArray,
        tolerance: float,
        params: WDLSParams,
    ) -> None:
        self.robot, self.target, self.q0, self.idx, self.frame = robot, target, q0, idx, frame
        self.lo, self.hi, self.tolerance, self.params = lo, hi, tolerance, params
        self.goal = np.asarray(target.position, dtype=float)
        self.axis = None if target.axis is None else np.asarray(target.axis, dtype=float)
        self.rotation = target.rotation
        self.soft = self.axis is not None and self.rotation is None and target.axis_weight < 1.0
        self.kinematics = frame_kinematics(robot, q0, idx, frame)
        self.eye3 = np.eye(3)
        self.failed: list[tuple[FloatArray, WDLSResult]] = []

    def residual(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The stacked task: position, plus the full orientation or the (weighted) tool axis."""
        R, p, J = self.kinematics(x)
        err_p = self.goal - p
        if self.rotation is not None:
            return np.concatenate([err_p, rotvec(self.rotation @ R.T)]), J
        if self.axis is None:
            return err_p, J[:3]
        z = R[:, 2]
        err_r = cross3(z, self.axis)
        P = self.eye3 - z[:, None] * z  # np.outer(z, z)
        w = self.target.axis_weight
        return np.concatenate([err_p, w * err_r]), np.concatenate([J[:3], w * (P @ J[3:])])

    def position(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The position task alone."""
        _R, p, J = self.kinematics(x)
        return self.goal - p, J[:3]

    def start(self, seed: FloatArray, p: WDLSParams) -> tuple[FloatArray, WDLSResult]:
        """One WDLS start (soft axis: position first, then the axis in its null space)."""
        lo, hi = self.lo, self.hi
        if self.soft:
            result = wdls_solve(self.position, seed, lo, hi, p)
            axis = cast(FloatArray, self.axis)  # soft: an axis is given
            x = refine_axis(
                self.robot, self.q0, self.idx, self.frame, self.goal, axis, result.q, lo, hi
            )
            return x, result
        result = wdls_solve(self.residual, seed, lo, hi, p)
        return result.q, result

    def evaluate(self, x: FloatArray) -> tuple[Reach, bool]:
        """The answer at ``x`` checked by FK, and whether it meets the target."""
        q = self.q0.copy()
        q[self.idx] = x
        T = self.robot.fk(q, self.frame)
        perr = float(np.linalg.norm(T[:3, 3] - self.goal))
        if self.rotation is not None:
            aerr = float(np.linalg.norm(rotvec(self.rotation @ T[:3, :3].T)))
        elif self.axis is not None:
            aerr = float(np.arccos(np.clip(T[:3, 2] @ self.axis, -1.0, 1.0)))
        else:
            aerr = 0.0
        margin = float(np.min(np.minimum(x - self.lo, self.hi - x)))
        tol = self.tolerance
        ok = perr < tol and (self.target.axis_weight < 1.0 or aerr < 10 * tol)
        return Reach(q, perr, aerr, margin), ok

    def finish(self, x: FloatArray, result: WDLSResult) -> FloatArray:
        """Where a start ends without the stall exit: run on from where it stalled for the
        iterations it had left (the very iterates of an uninterrupted start)."""
        params = self.params
        if result.converged or result.iterations >= params.max_iterations:
            return x
        rest = replace(params, max_iterations=params.max_iterations - result.iterations)
        return self.start(result.q, replace(rest, stall_window=0))[0]

    def run(self, seeds: list[FloatArray]) -> Reach | None:
        """The answer nearest ``q0`` over the starts (None: none met the target; the failed
        starts are kept for :meth:`detail`)."""
        best: Reach | None = None
        worst: Reach | None = None
        q0 = self.q0
        for attempt, seed in enumerate(seeds):
            if best is None and worst is not None and attempt >= 3 and worst.position_error > FAR:
                break  # every start ends far away: out of reach, do not burn the other restarts
            x, result = self.start(seed, self.params)
            cand, ok = self.evaluate(x)
            if ok and not result.converged:  # good enough where it stalled: use where it ends
                x = self.finish(x, result)
                cand, ok = self.evaluate(x)
            if ok and (best is None or np.abs(cand.q - q0).sum() < np.abs(best.q - q0).sum()):
                best = cand
                if np.abs(x - q0[self.idx]).max() < 2.0:
                    break
            elif worst is None or cand.position_error < worst.position_error:
                worst = cand
            if not ok:
                self.failed.append((x, result))
        return best

    def every(self, seeds: list[FloatArray]) -> list[Reach]:
        """Every answer that meets the target, one per start that does (as :meth:`run`, without
        stopping at the first near one; abandoned, as there, when three starts and more all end
        :data:`FAR` away)."""
        out: list[Reach] = []
        closest = np.inf
        for attempt, seed in enumerate(seeds):
            if not out and attempt >= 3 and closest > FAR:
                break
            x, result = self.start(seed, self.params)
            cand, ok = self.evaluate(x)
            if ok and not result.converged:
                cand, ok = self.evaluate(self.finish(x, result))
            if ok:
                out.append(cand)
            else:
                closest = min(closest, cand.position_error)
        return out

    def detail(self) -> str:
        """The best residual of the failed starts, each run on where it stalled for the
        iterations it had left (the very iterates a start without the stall exit ends at)."""
        worst: Reach | None = None
        for x, result in self.failed:
            cand = self.evaluate(self.finish(x, result))[0]
            if worst is None or cand.position_error < worst.position_error:
                worst = cand
        if worst is None:
            return "no IK iterate"
        return (
            f"best residual {worst.position_error * 1000:.1f} mm, "
            f"axis {np.degrees(worst.axis_error):.1f} deg"
        )
