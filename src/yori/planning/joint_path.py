"""Geometric joint paths q(s), s in [0, 1]: joint-space splines and Cartesian paths through IK.

:class:`JointPath` is a C4 quintic B-spline (scipy, not-a-knot ends) through joint waypoints at
path parameters ``ss``. :func:`joint_path_from_poses` samples Cartesian poses (e.g. an
:class:`~yori.planning.spline_se3.SE3QuinticSpline`), solves IK for each with *branch
continuity* (each solution is the one nearest the previous; the first the one nearest the seed)
and fails with :class:`BranchSwitchError` where consecutive solutions jump (a singularity or a
limit forced another branch) rather than return a path that flips the arm.

The default IK is the closed-form solver of :mod:`yori.planning.ik.analytic` on the 6-joint
chain (waist + arm, "ee" frame); any ``ik(T, q_prev) -> q | None`` callable can replace it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, NoSolutionFound
from yori.planning.min_jerk import min_jerk_profile
from yori.planning.trajectory import Trajectory

__all__ = [
    "BranchSwitchError",
    "IKFunction",
    "JointPath",
    "analytic_ik",
    "joint_path_from_poses",
    "tcp_to_ee",
]

FloatArray = NDArray[np.float64]
IKFunction = Callable[[FloatArray, FloatArray], "FloatArray | None"]


class BranchSwitchError(NoSolutionFound):
    """IK along a path failed or jumped between branches; ``index`` is the path sample."""

    def __init__(self, message: str, index: int) -> None:
        super().__init__(message)
        self.index = index


def tcp_to_ee(T_tcp: ArrayLike, tcp_offset: float = 0.15) -> FloatArray:
    """The wrist-centre ("ee") pose for a tool-point ("tcp") pose: back along the tool z."""
    T = np.array(T_tcp, dtype=float)
    T[..., :3, 3] -= tcp_offset * T[..., :3, 2]
    return T


@dataclass(frozen=True)
class JointPath:
    """A quintic spline q(s) through ``q`` (M, n) at increasing ``ss`` (M,) in [0, 1].

    With fewer than 6 points the spline is a natural cubic (a quintic needs six).
    """

    ss: FloatArray
    q: FloatArray
    joint_names: tuple[str, ...]
    held_q: FloatArray | None = None

    def __post_init__(self) -> None:
        ss = np.asarray(self.ss, dtype=float).reshape(-1)
        q = np.asarray(self.q, dtype=float)
        if q.ndim != 2 or q.shape != (ss.size, len(self.joint_names)) or ss.size < 2:
            raise InvalidInputError(
                f"joint path: q must be ({ss.size}, {len(self.joint_names)}), got {q.shape}"
            )
        if np.any(np.diff(ss) <= 0):
            raise InvalidInputError("joint path parameters must be strictly increasing")
        object.__setattr__(self, "ss", (ss - ss[0]) / (ss[-1] - ss[0]))
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "joint_names", tuple(self.joint_names))

    @classmethod
    def through(
        cls,
        waypoints: ArrayLike,
        joint_names: Sequence[str],
        ss: ArrayLike | None = None,
        held_q: ArrayLike | None = None,
    ) -> JointPath:
        """A joint-space spline through ``waypoints``; ``ss`` default: chord-length spacing."""
        wp = np.asarray(waypoints, dtype=float)
        if ss is None:
            d = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(wp, axis=0), axis=1))])
            ss = d / d[-1] if d[-1] > 0 else np.linspace(0.0, 1.0, len(wp))
        hq = None if held_q is None else np.asarray(held_q, dtype=float)
        return cls(np.asarray(ss, dtype=float), wp, tuple(joint_names), hq)

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @cached_property
    def _spline(self) -> Any:
        from scipy.interpolate import make_interp_spline

        if self.ss.size >= 6:
            return make_interp_spline(self.ss, self.q, k=5)
        return make_interp_spline(self.ss, self.q, k=3, bc_type="natural")  # few waypoints

    def __call__(self, s: ArrayLike, order: int = 0) -> FloatArray:
        """q(s) or its ``order``-th derivative with respect to s."""
        sp = self._spline if order == 0 else self._spline.derivative(order)
        return np.asarray(sp(np.clip(np.asarray(s, dtype=float), 0.0, 1.0)), dtype=float)

    def by_arc_length(self, samples: int = 101) -> JointPath:
        """The same curve re-fitted with chord-length parameters (nonzero speed at the ends)."""
        pts = self(np.linspace(0.0, 1.0, samples))
        return JointPath.through(pts, self.joint_names, held_q=self.held_q)

    def as_trajectory(
        self, duration: float, *, profile: str = "min_jerk", dt: float = 0.005, label: str = ""
    ) -> Trajectory:
        """The path timed by ``s(t)``: ``"linear"`` (t/T) or ``"min_jerk"`` (rest to rest)."""
        if duration <= 0.0:
            raise InvalidInputError(f"duration must be positive, got {duration}")
        k = max(2, int(np.ceil(duration / dt - 1e-9)))
        t = np.linspace(0.0, duration, k + 1)
        tau = t / duration
        if profile == "linear":
            s, sd, sdd, sddd = tau, np.full_like(tau, 1.0), 0 * tau, 0 * tau
        elif profile == "min_jerk":
            s, sd, sdd, sddd = min_jerk_profile(tau)
        else:
            from yori.exceptions import UnknownNameError

            raise UnknownNameError("time profile", profile, ("linear", "min_jerk"))
        sd, sdd, sddd = sd / duration, sdd / duration**2, sddd / duration**3
        d1, d2, d3 = (self(s, o) for o in (1, 2, 3))
        q = self(s)
        dq = d1 * sd[:, None]
        ddq = d1 * sdd[:, None] + d2 * (sd**2)[:, None]
        jerk = d1 * sddd[:, None] + 3 * d2 * (sd * sdd)[:, None] + d3 * (sd**3)[:, None]
        return Trajectory(t, q, dq, ddq, jerk, self.joint_names, self.held_q, label)


def analytic_ik(arm: str) -> IKFunction:
    """Closed-form IK of ``arm``'s 6-joint chain: the in-limits branch nearest ``q_prev``."""
    from yori.planning.ik.analytic import solve_analytic

    def ik(T: FloatArray, q_prev: FloatArray) -> FloatArray | None:
        branch = solve_analytic(arm, T).nearest(q_prev)
        return None if branch is None else np.asarray(branch.q_model(), dtype=float)

    return ik


def joint_path_from_poses(
    poses: ArrayLike,
    seed_q: ArrayLike,
    joint_names: Sequence[str],
    *,
    ik: IKFunction | None = None,
    arm: str = "left",
    ss: ArrayLike | None = None,
    max_step: float = 0.35,
    held_q: ArrayLike | None = None,
) -> JointPath:
    """Joint path through IK of ``poses`` (M, 4, 4), each solution continuing the previous.

    ``seed_q`` picks the branch at the first pose. ``max_step`` (rad, any joint) between
    consecutive samples flags a branch switch. ``ss`` defaults to uniform spacing.
    """
    P = np.asarray(poses, dtype=float)
    if P.ndim != 3 or P.shape[1:] != (4, 4):
        raise InvalidInputError("poses must be an (M, 4, 4) array")
    solve = ik if ik is not None else analytic_ik(arm)
    prev = np.asarray(seed_q, dtype=float)
    out = []
    for i, T in enumerate(P):
        q = solve(T, prev)
        if q is None:
            raise BranchSwitchError(f"IK failed at path sample {i} of {len(P)}", i)
        if i > 0 and float(np.max(np.abs(q - prev))) > max_step:
            j = int(np.argmax(np.abs(q - prev)))
            raise BranchSwitchError(
                f"IK solution jumps by {abs(q[j] - prev[j]):.3f} rad in {joint_names[j]} at path "
                f"sample {i} (branch switch or singularity); refine the path or move the waypoints",
                i,
            )
        out.append(q)
        prev = q
    grid = np.linspace(0.0, 1.0, len(P)) if ss is None else np.asarray(ss, dtype=float)
    hq = None if held_q is None else np.asarray(held_q, dtype=float)
    return JointPath(grid, np.array(out), tuple(joint_names), hq)
