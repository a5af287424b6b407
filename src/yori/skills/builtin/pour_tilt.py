"""Tipping a held container, for ``pour``: the wrist turn that tips it to an angle
(:func:`tip`), where along the tipping path its food starts to slide out (:func:`spill_at`,
:func:`spilling`), how slowly to tip so that the rim does not fling it (:func:`tilt_time`).

Each function reads the planning context's kinematics and belief and changes neither.
"""

from __future__ import annotations

import numpy as np

from yori.skills.context import PlanContext
from yori.world.food import spill_angle, spill_point

__all__ = [
    "POUR_RIM_SPEED",
    "SPILL_SAMPLES",
    "TIP_SAMPLES",
    "lowest",
    "spill_at",
    "spilling",
    "tilt_of",
    "tilt_time",
    "tip",
]

SPILL_SAMPLES = 25
"""Samples of the tipping motion searched for the moment the food starts to slide out."""
TIP_SAMPLES = 73
"""Wrist-roll samples (2.5 deg apart over half a turn) searched for the asked tilt."""
POUR_RIM_SPEED = 0.15
"""Fastest (m/s) the rim moves as the food leaves over it (:func:`tilt_time`). In MuJoCo the
fried chicken tipped out of its basket with that rim at 0.14 m/s (a 3 s tilt) lands 3.5 cm from
where the landing model has it, at 0.42 m/s (1 s) 13 cm off, beside the plate."""


def tilt_of(T: np.ndarray) -> float:
    """Tilt (rad) of a world pose's z axis (a container's up axis) from vertical."""
    return float(np.arccos(np.clip(T[2, 2], -1.0, 1.0)))


def tip(
    ctx: PlanContext, arm: str, q_aim: np.ndarray, joint: str, sign: float, angle: float
) -> np.ndarray:
    """The configuration that tips the held container to ``angle`` from vertical by turning
    the wrist ``joint`` from ``q_aim`` in the ``sign`` direction (the roll turns about the
    tool axis, which a 5-DoF arm cannot always hold level, the pitch about a horizontal axis
    across it: the turn is solved for, in :data:`TIP_SAMPLES` steps up to half a turn or the
    joint limit); the most tipped one when the joint cannot reach ``angle``."""
    held = ctx.state.held[arm]
    index = ctx.robot.description.joint_index(f"{arm}_{joint}")
    desc = ctx.robot.description.joint(f"{arm}_{joint}")
    room = (desc.upper - q_aim[index]) if sign > 0 else (q_aim[index] - desc.lower)
    best, most = q_aim, -1.0
    for turn in np.linspace(0.0, min(max(room, 0.0), np.pi), TIP_SAMPLES)[1:]:
        q = q_aim.copy()
        q[index] += sign * turn
        tilt = tilt_of(ctx.tcp(arm, q) @ held.tcp_T_object)
        if tilt >= angle:
            return q
        if tilt > most:
            best, most = q, tilt
    return best


def spilling(ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray) -> np.ndarray:
    """World pose of the held container when, tipping from ``q_up`` to ``q_tip``, its opening
    first passes its :func:`~yori.world.food.spill_angle` (food slides out then, over the rim
    lowest at that moment); the fully tipped pose if it never does."""
    held = ctx.state.held[arm]
    return ctx.tcp(arm, _path(q_up, q_tip, spill_at(ctx, arm, q_up, q_tip))) @ held.tcp_T_object


def _path(q_up: np.ndarray, q_tip: np.ndarray, s: float) -> np.ndarray:
    return q_up + s * (q_tip - q_up)


def spill_at(
    ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray, exact: bool = False
) -> float:
    """Where along the tipping path (0: upright, 1: tipped; the segment's joint motion is the
    straight line between them) the opening first passes the spill angle, at the first of
    :data:`SPILL_SAMPLES` samples past it (``exact``: the crossing itself, by bisection); 1 if
    it never does."""
    held = ctx.state.held[arm]
    spill = np.cos(spill_angle(ctx.layout, ctx.state, held.name))

    def past(s: float) -> bool:
        return float((ctx.tcp(arm, _path(q_up, q_tip, s)) @ held.tcp_T_object)[2, 2]) <= spill

    samples = np.linspace(0.0, 1.0, SPILL_SAMPLES)
    for i, s in enumerate(samples):
        if past(float(s)):
            if not exact or i == 0:
                return float(s)
            lo, hi = float(samples[i - 1]), float(s)
            for _ in range(20):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if past(mid) else (mid, hi)
            return hi
    return 1.0


def tilt_time(ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray) -> float:
    """Shortest duration (s) of the min-jerk tipping motion for which the rim the food leaves
    over moves at most :data:`POUR_RIM_SPEED` when it does: a rim swinging faster flings what
    leaves it past where :func:`~yori.world.food.landing` (which counts the slide, not the
    container's own motion) has it land."""
    held = ctx.state.held[arm]
    s = spill_at(ctx, arm, q_up, q_tip, exact=True)
    T = ctx.tcp(arm, _path(q_up, q_tip, s)) @ held.tcp_T_object
    lip = np.append(spill_point(ctx.layout, held.name, T), 1.0)
    body_lip = np.linalg.solve(T, lip)  # the rim point, fixed in the container
    h = 1e-3
    a, b = max(0.0, s - h), min(1.0, s + h)
    pa = ctx.tcp(arm, _path(q_up, q_tip, a)) @ held.tcp_T_object @ body_lip
    pb = ctx.tcp(arm, _path(q_up, q_tip, b)) @ held.tcp_T_object @ body_lip
    ds = float(np.linalg.norm(pb[:3] - pa[:3])) / (b - a)  # m of rim travel per unit of path
    # min-jerk: s(u) = 10u^3 - 15u^4 + 6u^5 over u = t / T, ds/du = 30 u^2 (1 - u)^2
    lo_u, hi_u = 0.0, 1.0
    for _ in range(40):
        u = 0.5 * (lo_u + hi_u)
        if u**3 * (10.0 - 15.0 * u + 6.0 * u * u) < s:
            lo_u = u
        else:
            hi_u = u
    u = 0.5 * (lo_u + hi_u)
    return ds * 30.0 * u * u * (1.0 - u) ** 2 / POUR_RIM_SPEED


def lowest(ctx: PlanContext, name: str, T: np.ndarray) -> float:
    """Lowest world height of ``name``'s bounding box at world pose ``T``."""
    spec = ctx.layout.body(name)
    if spec is None:
        return float(T[2, 3])
    sx, sy, sz = (float(v) for v in spec.size)
    corners = np.array(
        [[x, y, z, 1.0] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (0.0, sz)]
    )
    return float(np.min((T @ corners.T)[2]))
