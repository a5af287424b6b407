"""A learned receive policy as a plan: the ``receive`` skill's ``policy: diffusion | lpt``.

The skill's executor runs precomputed segments in its 1 kHz loop, so the policy runs at plan
time in closed loop against the predicted flight (the simulated flight follows it to the
integrator's error) at its own rate, and the segments carry its actions interpolated into a
C2 trajectory (quintic Hermite between the 50 Hz actions). The box's observed state during
execution is not fed back (that needs the executor to call the runner online; see
``docs/receive.md``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import InfeasibleError
from yori.learning.receive.retarget import ArmPlane
from yori.learning.receive.runtime import MotionLimits, Rollout, align, make_runner, rollout
from yori.learning.receive.weights_io import LoadedPolicy, shipped
from yori.planning.trajectory import Trajectory

__all__ = ["PolicyPlan", "motion_limits", "plan_policy", "shipped_policy"]

FloatArray = NDArray[np.float64]
AFTER_LATCH = 0.5
"""How long the policy keeps absorbing after the predicted latch, s."""
SPEED = 0.9
"""Fraction of the joints' velocity, acceleration and jerk limits the policy's motion may use
(the MPC intercept's ``APPROACH_SPEED``)."""
OFF_PLANE = 0.02
"""Largest distance of the catch point from the arm's plane after alignment, m."""


def motion_limits(lim: Any, index: tuple[int, ...]) -> MotionLimits:
    """:data:`SPEED` x the velocity, acceleration and jerk limits of the joints ``index``."""
    idx = list(index)
    return MotionLimits(
        SPEED * np.asarray(lim.velocity, dtype=float)[idx],
        SPEED * np.asarray(lim.acceleration, dtype=float)[idx],
        SPEED * np.asarray(lim.jerk, dtype=float)[idx],
    )


@lru_cache(maxsize=4)
def shipped_policy(kind: str) -> LoadedPolicy:
    return shipped(kind)


@dataclass(frozen=True)
class PolicyPlan:
    q_ready: FloatArray
    times: FloatArray
    """Knot times from the throw, s."""
    q: FloatArray
    """Full configurations at the knots, (N, nq)."""
    latch: float
    rollout: Rollout
    index: tuple[int, ...]
    """The pitch joints' indices in the configuration."""

    def trajectory(self, start: int, stop: int, names: tuple[str, ...]) -> Trajectory:
        """Knots ``start..stop`` as a trajectory of all joints (times from knot ``start``):
        the rollout's own velocities, accelerations and jerks, so the quintic interpolation
        between them is the piecewise-cubic motion the limits were applied to."""
        sl = slice(start, stop + 1)
        derivs = []
        for a in (self.rollout.dq, self.rollout.ddq, self.rollout.jerk):
            full = np.zeros((stop + 1 - start, self.q.shape[1]))
            full[:, list(self.index)] = a[sl]
            derivs.append(full)
        t = self.times[sl] - self.times[start]
        return Trajectory(t, self.q[sl], derivs[0], derivs[1], derivs[2], names)


def plan_policy(
    ctx: Any,
    arm: str,
    kind: str,
    flight: Any,
    q_start: FloatArray,
    box_half: float,
    capture: float,
    seed: int = 0,
    policy: LoadedPolicy | None = None,
) -> PolicyPlan:
    """Align the arm with the flight, then roll the policy out (module docstring)."""
    from yori._optional import require

    require("torch").set_num_threads(1)  # small networks: intra-op threads only add overhead
    pol = policy or shipped_policy(kind)
    lim = ctx.planner.limits
    up = np.array([0.0, 0.0, box_half])
    plane = _aligned_plane(ctx, arm, flight, q_start, up)
    q_ready = plane.full(np.clip(pol.q0, plane.lower, plane.upper))
    horizon = flight.flight_time + 0.3 + AFTER_LATCH
    bounds = motion_limits(lim, plane.index)
    ro = rollout(
        make_runner(pol, seed),
        plane,
        _box_in_plane(ctx, flight, plane, up),
        q_ready[list(plane.index)],
        horizon,
        capture,
        plane.lower,
        plane.upper,
        bounds,
    )
    if ro.latch is None:
        raise InfeasibleError(
            f"the {kind} policy's motion passes {ro.closest:.3f} m from the box at its closest "
            f"(the latch needs {capture} m)"
        )
    end = min(ro.times.size, int(np.ceil((ro.latch + AFTER_LATCH) / ro.times[1])) + 1)
    return PolicyPlan(q_ready, ro.times[:end], plane.full(ro.q[:end]), ro.latch, ro, plane.index)


def _body(ctx: Any, p: FloatArray) -> FloatArray:
    """A world point in the robot's body frame."""
    T = np.eye(4)
    T[:3, 3] = p
    return np.asarray(ctx.to_body(T)[:3, 3], dtype=float)


def _aligned_plane(
    ctx: Any, arm: str, flight: Any, q_start: FloatArray, up: FloatArray
) -> ArmPlane:
    """The arm's plane turned (waist, outside ``parallel``) onto the box's flight at the catch
    point; :class:`InfeasibleError` when it stays more than :data:`OFF_PLANE` off it."""
    lim = ctx.planner.limits
    lo, hi = np.asarray(lim.lower, dtype=float), np.asarray(lim.upper, dtype=float)
    R = np.asarray(ctx.to_body(np.eye(4))[:3, :3], dtype=float)
    catch = _body(ctx, flight.catch_point + up)
    direction = R @ flight.speed_at(flight.flight_time)
    q_al, off = align(ctx.robot, arm, q_start, catch, direction, ctx.with_waist, lo, hi)
    if off > OFF_PLANE:
        raise InfeasibleError(
            f"the {arm} arm's plane cannot be turned onto the box's flight ({off:.3f} m off "
            f"it at the catch point, at most {OFF_PLANE} m; inside 'parallel' the waist is fixed)"
        )
    return ArmPlane.of(ctx.robot, arm, q_al)


def _box_in_plane(
    ctx: Any, flight: Any, plane: ArmPlane, up: FloatArray
) -> Callable[[float], tuple[FloatArray, FloatArray]]:
    """The box centre's position and velocity at time ``t`` in the arm's plane (what the policy
    observes)."""
    R = np.asarray(ctx.to_body(np.eye(4))[:3, :3], dtype=float)

    def box(t: float) -> tuple[FloatArray, FloatArray]:
        p = plane.to_plane(_body(ctx, flight.position(t) + up))
        v = R @ flight.speed_at(t)
        return p, np.array([float(v @ plane.u_axis), float(v[2])])

    return box
