"""Composite runners over the compiled plan: sequences, parallel blocks (one branch per arm on
the same control tick; the waist turns once before the block), and a node's policy (timeout per
attempt, retry, on_failure recovery). :func:`make_runner` builds the tree of a plan node.
"""

from __future__ import annotations

from collections.abc import Callable

from yori.engine.compiler.plan import Parallel, PlanNode, Sequence, SkillCall
from yori.engine.runtime.runners import Runner, SkillFactory, SkillRunner, all_joints
from yori.skills.base import Outcome, Status
from yori.skills.context import Runtime
from yori.skills.params.base import SkillParams

__all__ = [
    "ParallelRunner",
    "PolicyRunner",
    "SequenceRunner",
    "WaistTurnParams",
    "make_runner",
    "turn_call",
]


class SequenceRunner(Runner):
    def __init__(self, node: Sequence, step_id: str, children: list[Runner]) -> None:
        super().__init__(node, step_id)
        self.children = children
        self.index = 0

    def update(self, rt: Runtime) -> tuple[Status, str]:
        while self.index < len(self.children):
            child = self.children[self.index]
            status = child.tick(rt)
            if status is Status.RUNNING:
                return Status.RUNNING, ""
            if status is Status.FAILURE:
                return Status.FAILURE, child.outcome.reason if child.outcome else "failed"
            self.index += 1
        return Status.SUCCESS, ""

    def cancel(self, rt: Runtime, reason: str) -> None:
        for child in self.children:
            child.cancel(rt, reason)
        super().cancel(rt, reason)

    def idle_for(self, rt: Runtime) -> float:
        if self.status is not Status.RUNNING or self.index >= len(self.children):
            return 0.0
        return self.children[self.index].idle_for(rt)

    def outcomes(self) -> list[tuple[str, PlanNode, Outcome]]:
        out = super().outcomes()
        for child in self.children:
            out += child.outcomes()
        return out

    def running(self) -> list[Runner]:
        inner = [leaf for child in self.children for leaf in child.running()]
        return inner or super().running()


class ParallelRunner(SequenceRunner):
    def idle_for(self, rt: Runtime) -> float:
        running = [c for c in self.children if c.status is Status.RUNNING]
        return min((c.idle_for(rt) for c in running), default=0.0)

    def update(self, rt: Runtime) -> tuple[Status, str]:
        running = False
        for child in self.children:
            status = child.tick(rt)
            if status is Status.FAILURE:
                reason = child.outcome.reason if child.outcome else "failed"
                for other in self.children:
                    other.cancel(rt, f"sibling branch failed: {reason}")
                return Status.FAILURE, reason
            running |= status is Status.RUNNING
        return (Status.RUNNING, "") if running else (Status.SUCCESS, "")


class PolicyRunner(Runner):
    """Timeout per attempt, retries, then on_failure recovery (the failure still propagates)."""

    def __init__(
        self, node: PlanNode, step_id: str, build: Callable[[], Runner], recovery: Runner | None
    ) -> None:
        super().__init__(node, step_id)
        self.build = build
        self.inner = build()
        self.attempt = 0
        self.attempt_start = 0.0
        self.recovery = recovery
        self.failure = ""

    def initialise(self, rt: Runtime) -> None:
        self.attempt_start = rt.t

    def update(self, rt: Runtime) -> tuple[Status, str]:
        policy = self.node.policy
        if self.failure and self.recovery is not None:
            status = self.recovery.tick(rt)
            return (
                (Status.RUNNING, "") if status is Status.RUNNING else (Status.FAILURE, self.failure)
            )
        status = self.inner.tick(rt)
        if (
            status is Status.RUNNING
            and policy.timeout is not None
            and rt.t - self.attempt_start > policy.timeout
        ):
            self.inner.cancel(rt, f"timeout after {policy.timeout:g} s")
            status = Status.FAILURE
        if status is Status.SUCCESS:
            return Status.SUCCESS, ""
        if status is Status.RUNNING:
            return Status.RUNNING, ""
        reason = self.inner.outcome.reason if self.inner.outcome else "failed"
        if self.attempt < policy.retry:
            self.attempt += 1
            rt.emit(
                "retry",
                step=self.step_id,
                name=self.node.label,
                message=f"attempt {self.attempt + 1}: {reason}",
            )
            self.inner = self.build()
            self.attempt_start = rt.t
            return Status.RUNNING, ""
        if self.recovery is not None:
            self.failure = reason
            return Status.RUNNING, ""
        return Status.FAILURE, reason

    def idle_for(self, rt: Runtime) -> float:
        if self.failure and self.recovery is not None:
            return self.recovery.idle_for(rt)
        idle = self.inner.idle_for(rt)
        if self.node.policy.timeout is not None:  # wake up in time to time out
            idle = min(idle, max(self.node.policy.timeout - (rt.t - self.attempt_start), 0.0))
        return idle

    def outcomes(self) -> list[tuple[str, PlanNode, Outcome]]:
        return self.inner.outcomes() + (self.recovery.outcomes() if self.recovery else [])

    def running(self) -> list[Runner]:
        current = self.recovery if self.failure and self.recovery is not None else self.inner
        return current.running() or super().running()


def make_runner(
    node: PlanNode,
    factory: SkillFactory,
    step_id: str = "1",
    in_parallel: bool = False,
    alone: bool = True,
) -> Runner:
    """The runner tree of a plan node (``alone``: the other arm holds still meanwhile)."""
    policy = node.policy

    def build() -> Runner:
        if isinstance(node, SkillCall):
            return SkillRunner(
                node, step_id, factory(node), with_waist=not in_parallel, other_idle=alone
            )
        if isinstance(node, Parallel):
            from yori.engine.runtime.waist_turn import WaistTurn

            branches = [
                make_runner(seq, factory, f"{step_id}.{arm}", True, len(node.branches) == 1)
                for arm, seq in node.branches
            ]
            turn = SkillRunner(
                turn_call(node),
                f"{step_id}.waist",
                WaistTurn(node),
                with_waist=True,
                extra=all_joints(),  # the turn may tuck both arms in first
            )
            turn.key = ("turn", id(node))
            block = ParallelRunner(node, step_id, branches)  # type: ignore[arg-type]
            return SequenceRunner(node, f"{step_id}.seq", [turn, block])  # type: ignore[arg-type]
        if isinstance(node, Sequence):
            kids = [
                make_runner(c, factory, f"{step_id}.{i + 1}", in_parallel, alone)
                for i, c in enumerate(node.steps)
            ]
            return SequenceRunner(node, step_id, kids)
        raise TypeError(f"unknown plan node {type(node).__name__}")

    if policy.retry or policy.timeout is not None or policy.on_failure is not None:
        recovery = None
        if policy.on_failure is not None:
            recovery = make_runner(
                policy.on_failure, factory, f"{step_id}.on_failure", in_parallel, alone
            )
        return PolicyRunner(node, step_id, build, recovery)
    return build()


class WaistTurnParams(SkillParams):
    """The waist turn the executor adds before a parallel block (not written in recipes)."""

    skill_name = "waist_turn"

    def summary(self) -> str:
        return "waist_turn"


def turn_call(block: Parallel) -> SkillCall:
    """A synthetic plan node for the waist turn before ``block`` (for events and reports)."""
    from yori.skills.params.base import Claims

    return SkillCall(
        label=f"turn waist for {block.label}",
        pos=block.pos,
        via=block.via,
        skill="waist_turn",
        params=WaistTurnParams(),
        arms=(),
        claims=Claims(),
    )
