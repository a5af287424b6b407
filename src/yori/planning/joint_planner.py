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
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.ik.wdls import WDLSParams
from yori.planning.limits import JointLimits
from yori.planning.reach_kinematics import rotvec
from yori.planning.reach_solve import Reach, ReachSolve, ToolTarget, Unreachable
from yori.planning.timing_law import DEFAULT_LAW, Timer, check_law
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

if TYPE_CHECKING:
    from yori.planning.clear_goal import GoalCheck
    from yori.planning.ik.analytic import AnalyticSolution
    from yori.planning.paths.result import PathResult

__all__ = ["JointPlanner", "Reach", "ToolTarget", "Unreachable"]

FloatArray = NDArray[np.float64]

LIMIT_MARGIN = 0.0
"""How far (rad) IK solutions keep inside the joint limits (0: the dishes are fitted to the full
range; the safety guard allows 0.02 rad of tracking overshoot)."""
REACH_MEMO = 4096
"""IK answers a planner remembers (the oldest are forgotten first)."""
STALL = 25
"""A WDLS start whose error fell less than 5 % over this many iterations is abandoned (as the
IK backends do): on the shipped dishes every start that converges does so without such a
plateau (at most 27 iterations, or steadily), while a start that fails used to spend all 200
iterations at its local minimum, 80 % of the planning time."""
WAIST_STEP = np.radians(10.0)
"""Grid of the waist angles a whole-body reach tries with the arm alone when its joint WDLS
fails (:meth:`JointPlanner._turned`)."""
TURNED_STARTS = 3
"""WDLS starts per waist angle there (the arm's own, then two restarts)."""


def _bytes(a: FloatArray | None) -> bytes | None:
    return None if a is None else np.asarray(a, dtype=float).tobytes()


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
        clear: GoalCheck | None = None,
    ) -> Reach:
        """IK for ``<arm>_tcp`` at ``target``; raises :class:`NoSolutionFound` naming the residual.

        A pure function of its arguments (restarts seeded by the target's label), so answers
        are remembered (:data:`REACH_MEMO` of them): planning asks the same IK again and again
        (each aiming step of a pour plans its detour's rise from the same start; a failing IK,
        which burns all its restarts, is asked again by the next skill trying the same pose).

        ``clear``: the goal must be clear of what it names; when the answer is not, the next
        candidate is taken (another branch, restart or waist angle:
        :mod:`~yori.planning.clear_goal`), and a target with none clear raises ``BlockedGoal``."""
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
        memo = self._remembered(key, lambda: self._solve(arm, target, q0, with_waist, tolerance))
        if clear is not None and (clear.thorough or not isinstance(memo, NoSolutionFound)):
            own = memo
            blocked = own if isinstance(own, NoSolutionFound) else clear.blocking(own.q)
            own_q = None if isinstance(own, NoSolutionFound) else own.q
            if blocked:
                from yori.planning.clear_goal import clear_reach

                memo = self._remembered(
                    (*key, clear.key(), clear.thorough),
                    lambda: clear_reach(
                        self, arm, target, q0, with_waist, tolerance, clear, blocked, own_q
                    ),
                )
        if isinstance(memo, NoSolutionFound):
            raise memo.with_traceback(None)
        return replace(memo, q=memo.q.copy())

    def _remembered(
        self, key: tuple[object, ...], solve: Callable[[], Reach]
    ) -> Reach | NoSolutionFound:
        """The memo's answer under ``key``, solved (and remembered) when it has none."""
        memo = self._memo.get(key)
        if memo is None:
            try:
                memo = solve()
            except NoSolutionFound as exc:
                memo = exc
            if len(self._memo) >= REACH_MEMO:
                self._memo.pop(next(iter(self._memo)))  # the oldest
            self._memo[key] = memo
        return memo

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
        test and axis refinement (:class:`~yori.planning.reach_solve.ReachSolve`)."""
        idx = self.owned(arm, with_waist)
        goal = np.asarray(target.position, dtype=float)
        if target.rotation is not None and with_waist:  # 6 joints, 6 constraints: closed form
            exact = self._analytic(arm, goal, target.rotation, q0, tolerance)
            if exact is not None:
                return exact
        solve, seeds = self.solver(arm, target, q0, idx, tolerance)
        best = solve.run(seeds)
        if best is None and with_waist:
            best = self._turned(arm, target, q0, tolerance)
        if best is not None:
            return best
        raise Unreachable(
            f"{arm} arm cannot reach {target.label or goal.round(3).tolist()}", solve.detail
        )

    def _turned(
        self, arm: str, target: ToolTarget, q0: FloatArray, tolerance: float
    ) -> Reach | None:
        """The arm alone with the waist set on a 10 deg grid within 90 deg of the target's
        bearing, nearest it first (what a ``parallel`` block's waist choice does): a whole-body
        WDLS moves the waist too and can end in a local minimum (a new user's right-arm grasp
        of the steak in the pan stalled 36 mm short) that the arm alone, from a waist set
        towards the target, does not have (None: none reaches)."""
        waist = self.robot.description.joint("waist")
        bearing = float(np.arctan2(target.position[1], target.position[0]))
        grid = np.arange(waist.lower, waist.upper + 1e-9, WAIST_STEP)
        near = sorted(grid, key=lambda w: abs(np.angle(np.exp(1j * (w - bearing)))))[:18]
        arm_only = self.owned(arm, False)
        for w in near:
            qw = q0.copy()
            qw[0] = w
            solve, seeds = self.solver(arm, target, qw, arm_only, tolerance)
            best = solve.run(seeds[:TURNED_STARTS])
            if best is not None:
                return best
        return None

    def solver(
        self, arm: str, target: ToolTarget, q0: FloatArray, idx: list[int], tolerance: float
    ) -> tuple[ReachSolve, list[FloatArray]]:
        """The WDLS solve of ``target`` over joints ``idx`` from ``q0`` and its seeds: ``q0``,
        then restarts drawn from a generator seeded by the target's name (the same plan in
        every process: hash() is not)."""
        lo, hi = self.limits.lower[idx] + LIMIT_MARGIN, self.limits.upper[idx] - LIMIT_MARGIN
        params = WDLSParams(max_iterations=200, tolerance=tolerance * 0.01, stall_window=STALL)
        rng = np.random.default_rng(zlib.crc32(f"{arm}/{target.label}".encode()))
        seeds = [q0[idx]] + [rng.uniform(lo, hi) for _ in range(6)]
        solve = ReachSolve(self.robot, target, q0, idx, f"{arm}_tcp", lo, hi, tolerance, params)
        return solve, seeds

    def _analytic(
        self, arm: str, goal: FloatArray, rotation: FloatArray, q0: FloatArray, tolerance: float
    ) -> Reach | None:
        """The branch of the seed's closed-form IK nearest ``q0`` within the limits, if any."""
        branch = self._closed_form(arm, goal, rotation, q0).nearest(q0[self.owned(arm, True)])
        if branch is None:
            return None
        return self._verified(arm, goal, rotation, q0, branch.q, tolerance)

    def branches(
        self, arm: str, target: ToolTarget, q0: FloatArray, tolerance: float
    ) -> list[Reach]:
        """Every branch of the closed form within the limits that FK confirms (``target``'s
        full pose; the other joints as in ``q0``)."""
        goal = np.asarray(target.position, dtype=float)
        rotation = target.rotation
        if rotation is None:
            return []
        out = []
        for branch in self._closed_form(arm, goal, rotation, q0).feasible:
            reach = self._verified(arm, goal, rotation, q0, branch.q, tolerance)
            if reach is not None:
                out.append(reach)
        return out

    def _closed_form(
        self, arm: str, goal: FloatArray, rotation: FloatArray, q0: FloatArray
    ) -> AnalyticSolution:
        from yori.planning.ik.analytic import solve_analytic

        chain = self.owned(arm, True)
        T_ee = np.eye(4)
        T_ee[:3, :3] = rotation
        T_ee[:3, 3] = goal - self.robot.description.tcp_offset * rotation[:, 2]
        lo, hi = self.limits.lower[chain] + LIMIT_MARGIN, self.limits.upper[chain] - LIMIT_MARGIN
        return solve_analytic(arm, T_ee, "model", lower=lo, upper=hi)

    def _verified(
        self,
        arm: str,
        goal: FloatArray,
        rotation: FloatArray,
        q0: FloatArray,
        chain_q: FloatArray,
        tolerance: float = 1e-3,
    ) -> Reach | None:
        """The closed form's ``chain_q`` as an answer, if FK confirms it (within ``tolerance``)."""
        chain = self.owned(arm, True)
        q = q0.copy()
        q[chain] = chain_q
        T = self.robot.fk(q, f"{arm}_tcp")  # verify independently of the closed form
        perr = float(np.linalg.norm(T[:3, 3] - goal))
        aerr = float(np.linalg.norm(rotvec(rotation @ T[:3, :3].T)))
        if perr > tolerance or aerr > 10 * tolerance:
            return None
        lo, hi = self.limits.lower[chain] + LIMIT_MARGIN, self.limits.upper[chain] - LIMIT_MARGIN
        margin = float(np.min(np.minimum(chain_q - lo, hi - chain_q)))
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
