"""Collision-free joint paths for one arm + waist or both arms + waist (OMPL RRTConnect).

:class:`PathPlanner` answers a query (start, goal, which joints move, what the arms hold) with
a :class:`~yori.planning.paths.result.PathResult`:

1. start and goal inside the joint limits and free of contact (else the failure names the
   contact found there);
2. the straight joint motion, densely checked: when it is clear it is the path;
3. otherwise a seeded RRTConnect search in the moving joints' box (bounds from
   :class:`~yori.planning.limits.JointLimits`; motions checked every ``motion_step`` rad),
   shortcut and simplified (:mod:`yori.planning.paths.search`);
4. a dense re-check of every segment of the simplified path with no joint stepping more than
   ``dense_step`` rad between checked states (0.01 rad: under 1 cm at the tool for the arm's
   reach); a segment that fails is planned again with the motion check at the dense
   resolution and spliced in, and a path that still fails is rejected.

States are checked by :meth:`CollisionChecker.valid` (arm-arm, arm-self, robot and loads
against the cell, loads against the other arm): what is held rides on its arm, the other arm
(and its load) is an obstacle wherever it is in the start configuration.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.planning.limits import JointLimits
from yori.planning.paths.result import Blocker, FailureReason, PathFailure, PathResult
from yori.planning.paths.search import rrt_connect

__all__ = ["DENSE_STEP", "GROUPS", "MOTION_STEP", "PathPlanner"]

FloatArray = NDArray[np.float64]
GROUPS = ("left", "right", "both", "left_arm", "right_arm")
"""Which joints a query moves: the waist and one arm (6), the waist and both arms (11), or one
arm alone (5: inside a ``parallel`` block, where the waist is the block's)."""
MOTION_STEP = 0.04
"""OMPL's motion check resolution (rad, Euclidean in the moving joints)."""
DENSE_STEP = 0.01
"""The dense re-check: the largest step of any joint (rad) between checked states."""
LINE_SAMPLES = 41
"""States of the straight joint motion sampled to name the obstacle of a failed query."""


class PathPlanner:
    """Plans joint paths on one kitchen's collision checker (cheap to build, reusable)."""

    def __init__(
        self,
        checker: Any,
        limits: JointLimits,
        *,
        motion_step: float = MOTION_STEP,
        dense_step: float = DENSE_STEP,
    ) -> None:
        if motion_step <= 0.0 or dense_step <= 0.0:
            raise InvalidInputError("path planner: motion_step and dense_step must be > 0")
        self.checker = checker
        self.limits = limits
        self.motion_step = motion_step
        self.dense_step = dense_step

    def joints(self, group: str) -> tuple[int, ...]:
        """Indices (into ``limits.joint_names``) of the joints ``group`` moves."""
        if group not in GROUPS:
            raise UnknownNameError("joint group", group, GROUPS)
        names = self.limits.joint_names
        if group.endswith("_arm"):
            arm = group.removesuffix("_arm")
            return tuple(i for i, n in enumerate(names) if n.split("_", 1)[0] == arm)
        arms = ("left", "right") if group == "both" else (group,)
        return tuple(i for i, n in enumerate(names) if n == "waist" or n.split("_", 1)[0] in arms)

    def plan(
        self,
        q_start: ArrayLike,
        q_goal: ArrayLike,
        group: str,
        *,
        carried: Mapping[str, FloatArray] | None = None,
        holders: Mapping[str, str] | None = None,
        ignore: Iterable[str] = (),
        poses: Mapping[str, FloatArray] | None = None,
        budget: float = 1.0,
        seed: int = 1,
    ) -> PathResult:
        """A collision-free path from ``q_start`` to ``q_goal`` (both all joints) moving only
        ``group``'s joints (the others stay at ``q_start``'s values).

        ``carried``: held body -> world pose at ``q_start``; ``holders``: held body -> arm;
        ``ignore``: bodies never counted (what the motion is meant to touch); ``poses``: where
        the other free bodies are (placed first); ``budget``: seconds for the whole query."""
        t0 = time.perf_counter()
        idx = self.joints(group)
        a, b = self._vector(q_start, "q_start"), self._vector(q_goal, "q_goal")
        if poses:
            self.checker.place(dict(poses))
        query = self.checker.state_query(a, dict(carried or {}), dict(holders or {}), ignore)
        ctx = _Query(self, query, a, idx, seed)
        failure = self._endpoints(ctx, a, b)
        if failure is not None:
            return ctx.result([a], t0, failure)
        line = ctx.first_invalid(a, b)
        if line is None:
            return ctx.result([a, b], t0)
        states, raw = ctx.search(a, b, budget - (time.perf_counter() - t0), self.motion_step)
        if states is None:
            detail = f"{budget:.2f} s"
            failure = PathFailure(FailureReason.TIMEOUT, ctx.blocker_on_line(a, b), detail)
            return ctx.result([a], t0, failure)
        return ctx.dense(states, raw, t0, budget)

    def _vector(self, q: ArrayLike, what: str) -> FloatArray:
        v = np.asarray(q, dtype=float).reshape(-1)
        if v.shape != (self.limits.n,) or not np.all(np.isfinite(v)):
            raise InvalidInputError(
                f"path planner: {what} must be {self.limits.n} finite joint values "
                f"({', '.join(self.limits.joint_names)}), got shape {np.shape(q)}"
            )
        return v

    def _endpoints(self, ctx: _Query, a: FloatArray, b: FloatArray) -> PathFailure | None:
        lim = self.limits
        for q, what in ((a, "start"), (b, "goal")):
            out = [
                lim.joint_names[i]
                for i in ctx.idx
                if not lim.lower[i] - 1e-9 <= q[i] <= lim.upper[i] + 1e-9
            ]
            if out:
                return PathFailure(FailureReason.OUT_OF_LIMITS, None, f"{what}: {', '.join(out)}")
        for q, what, reason in (
            (a, "start", FailureReason.INVALID_START),
            (b, "goal", FailureReason.INVALID_GOAL),
        ):
            if not ctx.valid_full(q):
                return PathFailure(reason, ctx.blocker([q], what))
        return None


class _Query:
    """The state of one query: the prepared check, the fixed joints, the seed."""

    def __init__(
        self, planner: PathPlanner, query: Any, base: FloatArray, idx: tuple[int, ...], seed: int
    ) -> None:
        self.planner, self.query, self.base, self.idx, self.seed = planner, query, base, idx, seed
        self.cols = list(idx)
        self.repaired = 0

    def full(self, x: FloatArray) -> FloatArray:
        q = self.base.copy()
        q[self.cols] = x
        return q

    def valid_full(self, q: FloatArray) -> bool:
        return bool(self.planner.checker.valid(q, self.query))

    def valid(self, x: FloatArray) -> bool:
        return self.valid_full(self.full(x))

    def search(
        self, a: FloatArray, b: FloatArray, budget: float, step: float
    ) -> tuple[list[FloatArray] | None, int]:
        lim = self.planner.limits
        states, raw = rrt_connect(
            lim.lower[self.cols],
            lim.upper[self.cols],
            self.valid,
            a[self.cols],
            b[self.cols],
            budget=budget,
            seed=self.seed,
            motion_step=step,
        )
        return (None if states is None else [self.full(x) for x in states]), raw

    def samples(self, a: FloatArray, b: FloatArray) -> FloatArray:
        """States of the straight motion a -> b, no joint stepping more than dense_step."""
        k = max(1, int(np.ceil(np.max(np.abs(b - a)) / self.planner.dense_step - 1e-12)))
        return a + np.linspace(0.0, 1.0, k + 1)[:, None] * (b - a)

    def first_invalid(self, a: FloatArray, b: FloatArray) -> FloatArray | None:
        for q in self.samples(a, b)[1:]:
            if not self.valid_full(q):
                return q
        return None

    def dense(self, states: list[FloatArray], raw: int, t0: float, budget: float) -> PathResult:
        """Re-check every segment densely; re-plan a failing one at the dense resolution.

        A vertex the simplifier left in contact (its partial shortcuts check the motions they
        make, at the coarse resolution) is dropped first: its neighbours' segment is then
        checked, and re-planned when it fails, like any other."""
        clear = [q for q in states[1:-1] if self.valid_full(q)]
        states = [states[0], *clear, states[-1]]
        out = [states[0]]
        for a, b in zip(states[:-1], states[1:], strict=True):
            bad = self.first_invalid(a, b)
            if bad is None:
                out.append(b)
                continue
            left = budget - (time.perf_counter() - t0)
            piece, _ = self.search(a, b, left, self.planner.dense_step)
            if piece is None or any(
                self.first_invalid(p, r) is not None for p, r in zip(piece, piece[1:], strict=False)
            ):
                blocker = self.blocker([bad], "path")
                return self.result(out, t0, PathFailure(FailureReason.DENSE_CHECK, blocker), raw)
            self.repaired += 1
            out.extend(piece[1:])
        return self.result(out, t0, None, raw)

    def blocker(self, qs: Sequence[FloatArray], where: str) -> Blocker | None:
        """The most frequent counting contact over ``qs`` (None when all are clear)."""
        seen: Counter[tuple[str, str]] = Counter()
        depth: dict[tuple[str, str], float] = {}
        for q in qs:
            for c in {(c.robot_geom, c.other_geom): c for c in self._contacts(q)}.values():
                key = (c.robot_geom, c.other_geom)
                seen[key] += 1
                depth[key] = max(depth.get(key, 0.0), c.depth)
        if not seen:
            return None
        (robot, other), count = seen.most_common(1)[0]
        return Blocker(robot, other, where, count, len(qs), depth[(robot, other)])

    def _contacts(self, q: FloatArray) -> list[Any]:
        return list(self.planner.checker.state_contacts(q, self.query))

    def blocker_on_line(self, a: FloatArray, b: FloatArray) -> Blocker | None:
        qs = a + np.linspace(0.0, 1.0, LINE_SAMPLES)[:, None] * (b - a)
        return self.blocker(list(qs), "line")

    def result(
        self,
        states: list[FloatArray],
        t0: float,
        failure: PathFailure | None = None,
        raw: int = 0,
    ) -> PathResult:
        names = self.planner.limits.joint_names
        return PathResult(
            waypoints=np.array(states, dtype=float),
            joint_names=tuple(names[i] for i in self.idx),
            indices=self.idx,
            planning_time=time.perf_counter() - t0,
            failure=failure,
            raw_states=raw,
            repaired=self.repaired,
            dense_step=self.planner.dense_step,
            seed=self.seed,
        )
