"""The kinematic level's check of ``parallel`` blocks in time: the two branches move at once.

Prediction plans a block's branches one after the other (their joints are disjoint) and each
branch checks its own arm against the cell and itself; whether the arms meet depends on where
each one is *at the same moment*. This check replays both branches (or the one branch and the idle arm) on the block's clock (from
the end of the waist turn, each step's planned segments in order, an arm that has finished
holding its last pose) every :data:`SAMPLE` s and reports the first sample at which one arm or
what it holds touches the other arm or what that one holds (``K003``, naming both steps and
both geoms). A block in which a step failed is left to that step's own diagnostic.

K003 is a warning, not yet an error: the planner does not yet move a waiting arm out of the
other branch's way (docs/limitations.md item 4), and the shipped steak frites has one such
contact (the left arm's pre-grasp of the pan's handle into the forearm of the right arm
waiting at ``ready`` with the squeegee, 7 mm). In a one-branch block the idle arm is already
an obstacle of the branch's own motions and goals (:attr:`PlanContext.other_idle`), so this
replay finds nothing there unless an arm starts the block inside the other.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from yori.engine.compiler.plan import Parallel, PlanNode, Sequence, SkillCall
from yori.exceptions import EXIT_INFEASIBLE
from yori.schemas.diagnostics import Diagnostic, Severity
from yori.skills.base import ActionKind

__all__ = ["SAMPLE", "parallel_crossings"]

SAMPLE = 0.02
"""Seconds between the samples of a block's clock at which the two arms are checked."""


@dataclass(frozen=True)
class _Piece:
    """One planned segment of a branch on the block's clock."""

    t0: float
    t1: float
    trajectory: Any
    state: Any
    """The belief whose ``held`` says what the arm carries during this piece."""
    call: SkillCall
    label: str
    still: bool = False
    """A segment without a trajectory (a wait): the arm stays where ``trajectory`` ends."""


def _calls(node: PlanNode) -> Iterator[SkillCall | None]:
    """A branch's skill calls in execution order (``None`` for a nested block)."""
    if isinstance(node, SkillCall):
        yield node
    elif isinstance(node, Sequence):
        for child in node.steps:
            yield from _calls(child)
    else:
        yield None


def _lane(seq: Sequence, by_key: dict[Any, Any], start: Any) -> list[_Piece] | None:
    """The pieces of one branch, or None when a step has no plan (failed or skipped)."""
    pieces: list[_Piece] = []
    t, before, last = 0.0, start, None
    for call in _calls(seq):
        step = by_key.get(id(call)) if call is not None else None
        if call is None or step is None or step.plan is None or step.after is None:
            return None
        state = before
        for seg in step.plan.segments:
            if any(a.kind in (ActionKind.ATTACH, ActionKind.DETACH) for a in seg.start):
                state = step.after
            traj = seg.trajectory if seg.trajectory is not None else last
            still = seg.trajectory is None
            pieces.append(_Piece(t, t + seg.duration, traj, state, call, seg.label, still))
            last = traj
            if any(a.kind in (ActionKind.ATTACH, ActionKind.DETACH) for a in seg.end):
                state = step.after
            t += seg.duration
        before = step.after
    return pieces


def _still(piece: _Piece) -> bool:
    """Whether the arm does not move during ``piece`` (a wait or a hold)."""
    return piece.still or piece.trajectory is None or piece.trajectory.is_hold


def _carried(ctx: Any, arm: str, state: Any, q: np.ndarray) -> dict[str, np.ndarray]:
    held = state.held.get(arm)
    if held is None:
        return {}
    T = ctx.tcp(arm, q) @ held.tcp_T_object
    out = {held.name: T}
    for name in state.contents(held.name):
        out[name] = T @ state.inside[name][1]
    return out


def parallel_crossings(cell: Any, steps: tuple[Any, ...]) -> Iterator[Diagnostic]:
    """K003 for every block whose arms touch at some moment (module docstring); in a block
    with one branch the other arm is idle, where the block found it."""
    checker = cell.collisions()
    if checker is None:
        return
    by_key = {s.key: s for s in steps}
    for block in cell.plan.root.walk():
        if not isinstance(block, Parallel) or not block.branches:
            continue
        turn = by_key.get(("turn", id(block)))
        if turn is None or turn.after is None:
            continue
        lanes = {arm: _lane(seq, by_key, turn.after) for arm, seq in block.branches}
        if any(lane is None for lane in lanes.values()):
            continue
        hit = _first_crossing(cell, checker, turn.after, lanes)  # type: ignore[arg-type]
        if hit is not None:
            yield _diagnostic(block, *hit)


def _sampled(
    lane: list[_Piece], times: np.ndarray, names: list[str], chain: list[int]
) -> tuple[np.ndarray, np.ndarray]:
    """Which piece of ``lane`` each of ``times`` falls in (the last one after the lane's end) and the arm's ``chain`` joints there, (len(times), len(chain)) (NaN where a
    piece has no trajectory): each piece's trajectory sampled once at all its times."""
    ends = np.array([p.t1 for p in lane])
    which = np.minimum(np.searchsorted(ends, times, side="right"), len(lane) - 1)
    q = np.full((times.size, len(chain)), np.nan)
    for k in np.unique(which):
        piece = lane[int(k)]
        traj = piece.trajectory
        if traj is None:
            continue
        at = np.flatnonzero(which == k)
        local = np.minimum(times[at], piece.t1) - piece.t0 + float(traj.times[0])
        if piece.still:
            local = np.full(at.size, float(traj.times[-1]))
        qa = np.asarray(traj.sample(local)[0], dtype=float).reshape(at.size, -1)
        for j, name in enumerate(traj.joint_names):
            idx = names.index(name)
            if idx in chain:
                q[at, chain.index(idx)] = qa[:, j]
    return which, q


def _first_crossing(
    cell: Any, checker: Any, start: Any, lanes: dict[str, list[_Piece]]
) -> tuple[float, dict[str, _Piece], Any] | None:
    """(time, the piece each arm is in, the contact) of the first sample with the arms in
    contact, or None."""
    ctx = cell.context(start)
    desc = cell.robot.description
    names = list(desc.joint_names)
    chains = {arm: list(desc.chain_indices(arm))[1:] for arm in lanes}
    idle: dict[str, np.ndarray] = {}  # an arm without a branch stays, with what it holds
    idle_arm = ""
    for arm in ("left", "right"):
        if arm not in lanes:
            idle = _carried(ctx, arm, start, np.asarray(start.q, dtype=float))
            idle_arm = arm
    end = max((lane[-1].t1 for lane in lanes.values() if lane), default=0.0)
    times = np.arange(0.0, end + SAMPLE / 2, SAMPLE)
    sampled = {
        arm: _sampled(lane, times, names, chains[arm]) for arm, lane in lanes.items() if lane
    }
    queries: dict[tuple[int, ...], Any] = {}
    previous: tuple[int, ...] = ()
    base = np.array(start.q, dtype=float)
    for i, t in enumerate(times):
        now = {arm: lanes[arm][int(which[i])] for arm, (which, _) in sampled.items()}
        pieces = tuple(id(p) for p in now.values())
        if pieces == previous and all(_still(p) for p in now.values()):
            continue  # nothing moves since the last sample
        previous = pieces
        q = base.copy()
        for arm, (_, qs) in sampled.items():
            row = qs[i]
            set_ = ~np.isnan(row)
            q[np.asarray(chains[arm])[set_]] = row[set_]
        key = tuple(id(p.state) for p in now.values())
        carried: dict[str, np.ndarray] = dict(idle)
        holders: dict[str, str] = dict.fromkeys(idle, idle_arm) if idle else {}
        for arm, piece in now.items():
            loads = _carried(ctx, arm, piece.state, q)
            carried.update(loads)
            holders.update(dict.fromkeys(loads, arm))
        if key not in queries:
            queries[key] = checker.state_query(q, carried, holders)
        found = checker.robot_contacts(q, queries[key], "arms")
        if found:
            return float(t), now, max(found, key=lambda c: c.depth)
    return None


def _diagnostic(block: Parallel, t: float, now: dict[str, _Piece], hit: Any) -> Diagnostic:
    where = "; ".join(
        f"the {arm} arm in step {p.call.label!r} (segment {p.label!r})" for arm, p in now.items()
    )
    if len(now) == 1:
        where += "; the other arm idle where the block found it"
    return Diagnostic(
        "K003",
        f"parallel block {block.label!r}: the arms collide {t:.2f} s into the block "
        f"({hit.robot_geom} into {hit.other_geom}, {hit.depth * 1000:.0f} mm), with {where}; "
        f"move one arm out of the other's way first (a step before the block, or a "
        f"'wait' at the start of one branch), or give the work to one arm",
        block.pos,
        severity=Severity.WARNING,
        via=block.via,
        exit_code=EXIT_INFEASIBLE,
    )
