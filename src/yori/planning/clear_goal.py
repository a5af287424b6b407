"""IK goals clear of collisions: when the goal :meth:`JointPlanner.reach` would choose is in
contact (an arm folded onto the pedestal, into the other arm, into the cell), the next one.

The planner stays pure: what "in contact" means comes from the caller as a :class:`GoalCheck`
(the skill layer builds it from the plan-time collision checker). :func:`clear_reach` runs only
when the planner's own answer is blocked, so a goal that was clear is the one it always was.
It tries, nearest to the start first within each stage (the sum of the joint motions):

1. every branch of the closed form (a full pose with the waist), and every WDLS restart over
   the owned joints, from the planner's seeds plus the start with the waist turned by each of
   :data:`WAIST_SEEDS`;
2. with the waist, for a target that leaves it free (a position, or a position and a tool
   axis), the arm's own IK with the waist held at each angle of a :data:`WAIST_STEP` grid over
   its range, nearest the start's angle first. The 6-joint IK tends to one waist angle from
   every seed (a 5-DoF arm meets an exact tool axis at few waist angles): where that one is
   blocked, the relaxed target (the axis as close as the arm allows) is met at the angle the
   grid finds, as a ``parallel`` block holding the waist would.

A target the planner finds no answer for is searched too when the caller says so
(:attr:`GoalCheck.thorough`: a stricter form of it found only goals in contact). Only when
every candidate is blocked does the reach fail, with :class:`BlockedGoal` naming the contacts
of the one nearest the start.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable, Hashable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound

if TYPE_CHECKING:
    from yori.planning.joint_planner import JointPlanner, Reach, ToolTarget

__all__ = ["WAIST_SEEDS", "WAIST_STEP", "BlockedGoal", "GoalCheck", "clear_reach"]

FloatArray = NDArray[np.float64]

WAIST_SEEDS = np.radians([30.0, -30.0, 60.0, -60.0, 90.0, -90.0])
"""Waist offsets (rad) from the start of the extra WDLS seeds over the owned joints."""
WAIST_STEP = np.radians(10.0)
"""Spacing (rad) of the waist angles at which the arm alone is solved (stage 2)."""
ARM_RESTARTS = 2
"""Random restarts of the arm's own IK at each waist angle (after the start's arm joints)."""
SAME = 1e-3
"""Candidates closer than this (rad, every joint) are one."""


@dataclass(frozen=True)
class GoalCheck:
    """What an IK goal must be clear of (built by the caller from its collision checker)."""

    blocking: Callable[[FloatArray], tuple[str, ...]]
    """The contacts (``"a into b, 12 mm"``) a goal configuration (all joints) brings about,
    deepest first; empty: clear."""
    key: Callable[[], Hashable]
    """What ``blocking`` depends on besides the goal (the cell's bodies, the loads, the start
    of the motion): the planner remembers the answers it filtered under it."""
    thorough: bool = False
    """Search the candidates also when the planner's own IK finds no answer (set once a
    stricter form of the same target found only goals in contact: its relaxation may be met
    elsewhere, at another waist angle)."""


class BlockedGoal(NoSolutionFound):
    """Every IK goal found for a target is in contact; the message names the contacts of the
    one nearest the start."""


def clear_reach(
    planner: JointPlanner,
    arm: str,
    target: ToolTarget,
    q0: FloatArray,
    with_waist: bool,
    tolerance: float,
    check: GoalCheck,
    blocked: tuple[str, ...] | NoSolutionFound,
    own: FloatArray | None = None,
) -> Reach:
    """The first goal ``check`` finds clear (module docstring); ``blocked``: the contacts of
    the planner's own answer ``own``, or why it found none (raised again when no other
    candidate turns up). Raises :class:`BlockedGoal` naming the contacts of the nearest
    candidate."""
    nearest = () if isinstance(blocked, NoSolutionFound) else blocked
    seen: list[FloatArray] = [] if own is None else [own]
    tried = len(seen)
    for stage in (_first_stage, _waist_stage):
        for cand in stage(planner, arm, target, q0, with_waist, tolerance):
            if any(float(np.abs(cand.q - s).max()) < SAME for s in seen):
                continue
            seen.append(cand.q)
            found = check.blocking(cand.q)
            if not found:
                return cand
            tried += 1
            nearest = nearest or found
    if isinstance(blocked, NoSolutionFound) and not tried:
        raise blocked
    what = target.label or np.asarray(target.position).round(3).tolist()
    raise BlockedGoal(
        f"{arm} arm: every IK goal for {what} collides ({tried} tried; the nearest: "
        f"{'; '.join(nearest[:3])})"
    )


def _nearest(q0: FloatArray, found: list[Reach]) -> list[Reach]:
    """``found`` nearest ``q0`` first (the sum of the joint motions, as the planner's own)."""
    return sorted(found, key=lambda r: float(np.abs(r.q - q0).sum()))


def _first_stage(
    planner: JointPlanner,
    arm: str,
    target: ToolTarget,
    q0: FloatArray,
    with_waist: bool,
    tolerance: float,
) -> Iterator[Reach]:
    """Closed-form branches and WDLS restarts over the owned joints, nearest ``q0`` first."""
    idx = planner.owned(arm, with_waist)
    found: list[Reach] = []
    if target.rotation is not None and with_waist:
        found += planner.branches(arm, target, q0, tolerance)
    solve, seeds = planner.solver(arm, target, q0, idx, tolerance)
    if with_waist:
        lo, hi = solve.lo[0], solve.hi[0]
        for delta in WAIST_SEEDS:
            seed = q0[idx].copy()
            seed[0] = float(np.clip(seed[0] + delta, lo, hi))
            seeds.append(seed)
    found += solve.every(seeds)
    yield from _nearest(q0, found)


def _waist_stage(
    planner: JointPlanner,
    arm: str,
    target: ToolTarget,
    q0: FloatArray,
    with_waist: bool,
    tolerance: float,
) -> Iterator[Reach]:
    """The arm's own IK at each waist angle of the grid, nearest the start's angle first
    (a target with a full orientation is left out: 6 constraints need the waist)."""
    if not with_waist or target.rotation is not None:
        return
    waist = planner.owned(arm, True)[0]
    lo, hi = float(planner.limits.lower[waist]), float(planner.limits.upper[waist])
    start = float(q0[waist])
    steps = np.arange(1, int((hi - lo) / WAIST_STEP) + 2) * WAIST_STEP
    angles = [start] + [a for s in steps for a in (start + s, start - s) if lo <= a <= hi]
    idx = planner.owned(arm, False)
    rng = np.random.default_rng(zlib.crc32(f"{arm}/{target.label}/waist".encode()))
    for angle in angles:
        qw = q0.copy()
        qw[waist] = angle
        solve, _seeds = planner.solver(arm, target, qw, idx, tolerance)
        seeds = [qw[idx]] + [rng.uniform(solve.lo, solve.hi) for _ in range(ARM_RESTARTS)]
        yield from _nearest(q0, solve.every(seeds))
