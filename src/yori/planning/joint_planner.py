"""The executor's motion primitive: reach a kitchen frame, then move there smoothly.

``reach`` solves IK for an arm's tool point (``<arm>_tcp``) at a target position with the tool
axis along a target direction (5 constraints: the roll about the tool axis is left free, which
is what a 5-DoF arm with a tool changer can always honour). It runs the seed's WDLS
(:func:`yori.planning.ik.wdls.wdls_solve`, joint-limit weight eq. 2.32) on a stacked
position + axis task over the joints the step owns (the arm's five, plus the waist when the step
is not inside a ``parallel`` block), from several seeds, and verifies the answer by FK.

``segment`` makes the joint motion between two configurations under the planner's timing law
(:mod:`yori.planning.timing_law`: TOPP-RA by default, minimum jerk or the seed's jerk/time
optimisation), with the shortest duration within the limits unless one is given.
"""

from __future__ import annotations

import copy
import zlib
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.ik.wdls import WDLSParams, WDLSResult, wdls_solve
from yori.planning.limits import JointLimits
from yori.planning.reach_kinematics import cross3, refine_axis, rotvec
from yori.planning.reach_kinematics import kinematics as frame_kinematics
from yori.planning.timing_law import DEFAULT_LAW, Timer, check_law
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

if TYPE_CHECKING:
    from yori.planning.paths.result import PathResult

__all__ = ["JointPlanner", "Reach", "ToolTarget", "Unreachable"]

FloatArray = NDArray[np.float64]

LIMIT_MARGIN = 0.0
"""How far (rad) IK solutions keep inside the joint limits (0: the dishes are fitted to the full
range; the safety guard allows 0.02 rad of tracking overshoot)."""
REACH_MEMO = 4096
"""IK answers a planner remembers (the oldest are forgotten first)."""
FAR = 0.08
"""A residual (m) that no further restart will close: the target is out of reach."""
STALL = 25
"""A WDLS start whose error fell less than 5 % over this many iterations is abandoned (as the
IK backends do): on the shipped dishes every start that converges does so without such a
plateau (at most 27 iterations, or steadily), while a start that fails used to spend all 200
iterations at its local minimum, 80 % of the planning time."""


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


def _bytes(a: FloatArray | None) -> bytes | None:
    return None if a is None else np.asarray(a, dtype=float).tobytes()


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


class _Solve:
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


class JointPlanner:
    """IK + minimum-jerk segments on the robot model (pure: no backend, no I/O)."""

    def __init__(self, robot: RobotModel, limits: JointLimits, speed: float = 0.5) -> None:
        self.robot = robot
        self.limits = limits
        self.speed = speed
        """Fraction of the velocity/acceleration limits used by default (cooking is not a race)."""
        self._memo: dict[tuple[object, ...], Reach | NoSolutionFound] = {}
        self.timer = Timer(robot, limits, speed)
        self.law = DEFAULT_LAW
        """The timing law of :meth:`segment` (set per step by the planning context)."""
        self.dynamics: Callable[[], RobotModel] | None = None
        """The robot model with what the arms carry now (None: the bare robot)."""
        self.loose: Callable[[], Any] | None = None
        """Food lying loose on what the arms hold now, a
        :class:`~yori.planning.toppra_grid.LooseLoad` or None (TOPP-RA bounds its acceleration)."""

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
        """IK for ``<arm>_tcp`` at ``target``; raises :class:`NoSolutionFound` naming the residual.

        A pure function of its arguments (restarts seeded by the target's label), so answers
        are remembered (:data:`REACH_MEMO` of them): planning asks the same IK again and again
        (each aiming step of a pour plans its detour's rise from the same start; a failing IK,
        which burns all its restarts, is asked again by the next skill trying the same pose)."""
        q0 = np.asarray(q_start, dtype=float)
        key = (
            arm,
            _bytes(target.position),
            _bytes(target.axis),
            _bytes(target.rotation),
            target.label,
            float(target.axis_weight),
            q0.tobytes(),
            with_waist,
            float(tolerance),
        )
        memo = self._memo.get(key)
        if memo is None:
            try:
                memo = self._solve(arm, target, q0, with_waist, tolerance)
            except NoSolutionFound as exc:
                memo = exc
            if len(self._memo) >= REACH_MEMO:
                self._memo.pop(next(iter(self._memo)))  # the oldest
            self._memo[key] = memo
        if isinstance(memo, NoSolutionFound):
            raise memo.with_traceback(None)
        return replace(memo, q=memo.q.copy())

    def forget(self) -> None:
        """Drop the remembered IK answers (after changing what :meth:`reach` depends on: the
        module's solver settings, in tests)."""
        self._memo.clear()

    def _solve(
        self,
        arm: str,
        target: ToolTarget,
        q0: FloatArray,
        with_waist: bool,
        tolerance: float,
    ) -> Reach:
        """The closed form for a full pose with the waist, else multi-start WDLS with its stall
        test and axis refinement (:class:`_Solve`)."""
        idx = self.owned(arm, with_waist)
        lo, hi = self.limits.lower[idx] + LIMIT_MARGIN, self.limits.upper[idx] - LIMIT_MARGIN
        goal = np.asarray(target.position, dtype=float)
        if target.rotation is not None and with_waist:  # 6 joints, 6 constraints: closed form
            exact = self._analytic(arm, goal, target.rotation, q0, tolerance)
            if exact is not None:
                return exact
        params = WDLSParams(max_iterations=200, tolerance=tolerance * 0.01, stall_window=STALL)
        # restarts seeded by the target's name: the same plan in every process (hash() is not)
        rng = np.random.default_rng(zlib.crc32(f"{arm}/{target.label}".encode()))
        seeds = [q0[idx]] + [rng.uniform(lo, hi) for _ in range(6)]
        solve = _Solve(self.robot, target, q0, idx, f"{arm}_tcp", lo, hi, tolerance, params)
        best = solve.run(seeds)
        if best is not None:
            return best
        raise Unreachable(
            f"{arm} arm cannot reach {target.label or goal.round(3).tolist()}", solve.detail
        )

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
        aerr = float(np.linalg.norm(rotvec(rotation @ T[:3, :3].T)))
        if perr > tolerance or aerr > 10 * tolerance:
            return None
        margin = float(np.min(np.minimum(branch.q - lo, hi - branch.q)))
        return Reach(q, perr, aerr, margin)

    def duration_for(self, q0: ArrayLike, q1: ArrayLike, minimum: float = 0.3) -> float:
        """Shortest duration of the motion ``q0 -> q1`` under the planner's timing ``law``
        (:mod:`yori.planning.timing_law`; torques with the ``dynamics`` model's payload)."""
        if self.law == "min_jerk":
            return self.timer.min_jerk_duration(q0, q1, minimum)
        loose = self.loose() if self.loose is not None else None
        return max(minimum, self.timer.duration(self.law, q0, q1, self._model(), loose))

    def segment(self, q0: ArrayLike, q1: ArrayLike, duration: float | None = None) -> Trajectory:
        """The motion of all 11 joints from ``q0`` to ``q1`` under the timing ``law``
        (``duration``: uniformly time-scaled to it)."""
        if duration is None:
            duration = self.duration_for(q0, q1)
        loose = self.loose() if self.loose is not None else None
        return self.timer.motion(self.law, q0, q1, duration, self._model(), loose)

    def time_path(self, result: PathResult, limits: JointLimits, label: str) -> Trajectory:
        """A planned path (:mod:`yori.planning.paths`) timed by the planner's ``law`` within
        ``limits`` (minimum jerk: as :func:`~yori.planning.paths.timing.path_trajectory` always
        has, without torque; the others with the torques of what the arms carry)."""
        from yori.planning.paths.timing import path_trajectory

        model = None if self.law == "min_jerk" else self._model()
        return path_trajectory(result, limits, model, label=label, law=self.law)

    def _model(self) -> RobotModel:
        return self.robot if self.dynamics is None else self.dynamics()

    def bind(
        self,
        law: str,
        dynamics: Callable[[], RobotModel] | None,
        loose: Callable[[], Any] | None = None,
    ) -> JointPlanner:
        """This planner (sharing its IK memo and timer) timing by ``law`` with the robot model
        ``dynamics()`` returns (what the arms carry now) and the loose food ``loose()`` returns:
        one per planning context."""
        view = copy.copy(self)
        view.law = check_law(law)
        view.dynamics = dynamics
        view.loose = loose
        return view
