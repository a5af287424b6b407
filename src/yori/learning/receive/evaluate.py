"""Scoring a policy on demonstrations it was not trained on (other seeds of the human model).

For each held-out demonstration the box's recorded flight before the catch (ballistic, so it is
extended as a parabola through its state at the throw) is replayed to the policy in closed loop
from the policy's ready pose, within the joints' motion limits (as in the ``receive`` skill); a
catch is the tool point coming within the latch distance. Also
reported: the policy's one-step action error on the demonstrations (teacher forcing is not
used: the error is of the rollout's first action) and the wall time per action.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.learning.receive.demo import CONTACT_DISTANCE, Demonstration
from yori.learning.receive.retarget import ArmPlane
from yori.learning.receive.runtime import make_runner, rollout
from yori.learning.receive.weights_io import LoadedPolicy

__all__ = ["PolicyScore", "evaluate"]

FloatArray = NDArray[np.float64]
G = np.array([0.0, -9.81])


@dataclass(frozen=True)
class PolicyScore:
    catches: int
    trials: int
    closest: FloatArray
    """Closest tool point -> box distance of each trial, m."""
    act_seconds: float
    """Mean wall time of one action (replan included), s."""


def _flight(d: Demonstration) -> tuple[float, float, FloatArray, FloatArray]:
    """Throw time, and the box's time (from the throw), position and velocity half-way to the
    catch (away from the filter's edges at the throw and the catch)."""
    start = int(np.searchsorted(d.times, 0.1 * np.sqrt(d.scale)))
    k = (start + d.contact) // 2
    t0 = float(d.times[start])
    return t0, float(d.times[k]) - t0, d.box[k], d.box_velocity[k]


def evaluate(
    policy: LoadedPolicy, demos: Sequence[Demonstration], plane: ArmPlane, seed: int = 0
) -> PolicyScore:
    """Closed-loop catches on the demonstrations' throws (module docstring)."""
    from yori.learning.receive.plan import motion_limits
    from yori.planning.limits import JointLimits

    bounds = motion_limits(JointLimits.from_description(), plane.index)
    closest, walls, caught = [], [], 0
    runner = make_runner(policy, seed)
    for d in demos:
        t0, t_ref, p_ref, v_ref = _flight(d)

        def box(
            t: float, p: FloatArray = p_ref, v: FloatArray = v_ref, tr: float = t_ref
        ) -> tuple[FloatArray, FloatArray]:
            dt = t - tr
            return p + v * dt + 0.5 * G * dt * dt, v + G * dt

        horizon = float(d.times[d.contact] - t0) + 0.3
        ro = rollout(
            runner,
            plane,
            box,
            np.clip(policy.q0, plane.lower, plane.upper),
            horizon,
            CONTACT_DISTANCE,
            plane.lower,
            plane.upper,
            bounds,
        )
        caught += ro.latch is not None
        closest.append(ro.closest)
        walls.extend(ro.act_seconds.tolist())
    return PolicyScore(caught, len(demos), np.array(closest), float(np.mean(walls)))
