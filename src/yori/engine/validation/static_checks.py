"""Static checks on a compiled plan: parallel resource conflicts and tool state.

* **Resources** (C001/C003): the branches of a ``parallel`` step run at the same time, so they
  may not claim the same tool, appliance or object, and a branch may only drive its own arm.
* **Tool state** (C002): walking the plan in execution order from empty hands, every skill's
  :meth:`~yori.skills.params.base.SkillParams.apply` must accept what the arms hold (an arm
  wearing the tongs cannot grasp a plate with the bare gripper; a transport needs the object
  in hand). Parallel branches start from the same state and each keeps its own arm's result;
  ``on_failure`` steps are checked from the state before the failed step; ``retry`` does not
  change the state.
* **Waits** (C004): a ``wait: {until: <appliance>.<condition>}`` whose condition nothing
  earlier in the plan can make true -- ``at_temperature`` / ``boiling`` with no ``heat`` or
  ``hold`` of that appliance before it (or an ``off`` since), ``timer_done`` with no
  ``start_timer`` -- would only run into its timeout. A parallel step's branches count each
  other's commands; a skill other than ``appliance`` that claims the appliance counts as
  possibly making anything true.
"""

from __future__ import annotations

from collections.abc import Iterator

from yori.engine.compiler.plan import Parallel, Plan, PlanNode, Sequence, SkillCall
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.world import WorldIndex
from yori.skills.params.base import StateError
from yori.skills.params.hands import Hands

__all__ = ["check_resources", "check_tool_state", "check_waits", "static_checks"]

MAKES: dict[str, dict[str, bool]] = {
    "heat": {"at_temperature": True, "boiling": True},
    "hold": {"at_temperature": True},
    "off": {"at_temperature": False, "boiling": False},
    "start_timer": {"timer_done": True},
}
"""What an appliance command does to the conditions :func:`check_waits` follows."""
_FOLLOWED = frozenset(c for effects in MAKES.values() for c in effects)
_ANY = "*"


def static_checks(plan: Plan) -> list[Diagnostic]:
    """Every resource and tool-state problem of ``plan``."""
    found = list(check_resources(plan.root))
    if not found and plan.kind == "recipe":  # a motion alone has no known starting state
        found += check_tool_state(plan)
        found += check_waits(plan)
    return found


def check_waits(plan: Plan) -> list[Diagnostic]:
    """C004 for every ``wait until`` no earlier step can make true (see module docstring)."""
    out: list[Diagnostic] = []
    _waits(plan.root, {}, out)
    return out


def _effects(node: PlanNode, state: dict[str, set[str]]) -> None:
    """Apply every appliance command under ``node`` to ``state`` (device -> true conditions)."""
    for call in node.skill_calls():
        if call.skill == "appliance":
            device, command = (
                getattr(call.params, "device", ""),
                getattr(call.params, "command", ""),
            )
            true = state.setdefault(device, set())
            for cond, made in MAKES.get(command, {}).items():
                if made:
                    true.add(cond)
                else:
                    true.discard(cond)
        elif call.skill != "wait":
            for kind, name in call.claims.items():
                if kind == "appliance":
                    state.setdefault(name, set()).add(_ANY)


def _waits(node: PlanNode, state: dict[str, set[str]], out: list[Diagnostic]) -> None:
    if isinstance(node, SkillCall):
        cond = getattr(node.params, "condition", None) if node.skill == "wait" else None
        if cond is not None and cond[1] in _FOLLOWED:
            device, name = cond
            true = state.get(device, set())
            if name not in true and _ANY not in true:
                need = sorted(c for c, eff in MAKES.items() if eff.get(name))
                out.append(
                    Diagnostic(
                        "C004",
                        f"wait until {device}.{name}: no step before it makes that true "
                        f"(it needs an appliance '{' or '.join(need)}' command of {device} "
                        "first), so the wait would only run into its timeout",
                        node.position_of("until"),
                        via=node.via,
                    )
                )
        _effects(node, state)
    elif isinstance(node, Parallel):
        together = {k: set(v) for k, v in state.items()}
        _effects(node, together)  # branches run at once: each may rely on the others
        for _arm, branch in node.branches:
            _waits(branch, {k: set(v) for k, v in together.items()}, out)
        state.clear()
        state.update(together)
    elif isinstance(node, Sequence):
        for child in node.steps:
            _waits(child, state, out)


def _claimers(node: PlanNode) -> Iterator[tuple[str, str, SkillCall]]:
    for call in node.skill_calls():
        for kind, name in call.claims.items():
            if kind != "arm":
                yield kind, name, call


def check_resources(root: PlanNode) -> Iterator[Diagnostic]:
    """C003 for a branch step using another arm, C001 for a resource claimed by two branches."""
    for node in root.walk():
        if not isinstance(node, Parallel):
            continue
        owners: dict[tuple[str, str], tuple[str, SkillCall]] = {}
        for arm, branch in node.branches:
            for call in branch.skill_calls():
                foreign = [a for a in call.arms if a != arm]
                if foreign:
                    yield Diagnostic(
                        "C003",
                        f"{call.skill} in the {arm!r} branch drives the {', '.join(foreign)} arm; "
                        f"move it to that arm's branch or out of the parallel step",
                        call.position_of("arm" if "arm" in call.field_pos else None),
                        via=call.via,
                    )
            seen: set[tuple[str, str]] = set()
            for kind, name, call in _claimers(branch):
                key = (kind, name)
                if key in seen:
                    continue
                seen.add(key)
                if key in owners and owners[key][0] != arm:
                    other_arm, other = owners[key]
                    yield Diagnostic(
                        "C001",
                        f"parallel branches {other_arm!r} and {arm!r} both use {kind} {name!r} "
                        f"(also at {other.pos}); run these steps one after the other",
                        _field_of(call, name),
                        via=call.via,
                    )
                else:
                    owners.setdefault(key, (arm, call))


def _field_of(call: SkillCall, name: str) -> Position:
    for key, value in call.params:
        if value == name and key in call.field_pos:
            return call.field_pos[key]
    return call.pos


def check_tool_state(plan: Plan) -> list[Diagnostic]:
    """C002 for every skill whose preconditions on held tools/objects fail."""
    out: list[Diagnostic] = []
    _walk(plan.root, Hands(), plan.world, out)
    return out


def _walk(node: PlanNode, hands: Hands, world: WorldIndex, out: list[Diagnostic]) -> Hands:
    before = hands
    if isinstance(node, SkillCall):
        try:
            hands = node.params.apply(hands, world)
        except StateError as exc:
            key = exc.field[0] if exc.field else None
            out.append(
                Diagnostic("C002", f"{node.skill}: {exc}", node.position_of(key), via=node.via)
            )
    elif isinstance(node, Parallel):
        result = hands
        for arm, branch in node.branches:
            end = _walk(branch, hands, world, out)
            result = result.set(arm, end.of(arm))
        hands = result
    elif isinstance(node, Sequence):
        for child in node.steps:
            hands = _walk(child, hands, world, out)
    if node.policy.on_failure is not None:
        _walk(node.policy.on_failure, before, world, out)
    return hands
