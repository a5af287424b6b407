"""Step-level compilation: one YAML step mapping -> one :mod:`yori.engine.compiler.plan` node.

A step is a mapping with exactly one *step key* (a registered skill, or ``sequence``,
``parallel``, ``use``) plus optional modifiers ``name``, ``retry``, ``timeout``, ``on_failure``
(and ``with`` next to ``use``). Motions (``use:``) are loaded through the owning
:class:`~yori.engine.compiler.compile.Compiler`, which tracks the include stack for cycle detection.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from yori.engine.compiler.errors_map import locate, validation_diagnostics
from yori.engine.compiler.plan import Parallel, PlanNode, Policy, Sequence, SkillCall
from yori.engine.compiler.substitute import Scope, substitute
from yori.exceptions import UnknownNameError, closest
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.files import StepPolicy
from yori.schemas.source import Node
from yori.schemas.world import ARMS

if TYPE_CHECKING:
    from yori.engine.compiler.compile import Compiler

__all__ = ["MODIFIERS", "StepCompiler"]

MODIFIERS: tuple[str, ...] = ("name", "retry", "timeout", "on_failure", "after", "hold_max")
CONTROL = ("sequence", "parallel", "use")
WAIST_RANGE = (-math.radians(150.0), math.radians(150.0))
"""The waist joint's range (rad, robot description): a block's ``waist:`` angle lies in it."""


def _has_placeholder(node: Node) -> bool:
    return isinstance(node.value, str) and "${" in node.value


class StepCompiler:
    """Compiles steps for one :class:`Compiler` (shares its diagnostics and world)."""

    def __init__(self, owner: Compiler) -> None:
        self.owner = owner
        self.registry = owner.registry

    @property
    def diags(self) -> list[Diagnostic]:
        return self.owner.diagnostics

    def error(self, code: str, message: str, pos: Position, scope: Scope) -> None:
        self.diags.append(Diagnostic(code, message, pos, via=scope.via))

    # -- lists ---------------------------------------------------------------------------------

    def sequence(self, node: Node, scope: Scope, label: str) -> Sequence:
        if not isinstance(node.value, list):
            self.error("S003", f"{label} must be a list of steps", node.pos, scope)
            return Sequence(label=label, pos=node.pos, via=scope.via)
        if not node.value:
            self.error("S004", f"{label} must hold at least one step", node.pos, scope)
        steps = [self.step(child, scope) for child in node.value]
        return Sequence(
            label=label, pos=node.pos, via=scope.via, steps=tuple(s for s in steps if s is not None)
        )

    # -- one step ------------------------------------------------------------------------------

    def step(self, node: Node, scope: Scope) -> PlanNode | None:
        self.owner.count_step(node.pos, scope.via)
        if not isinstance(node.value, dict):
            self.error(
                "S003",
                "a step is a mapping such as '- transport: {arm: left, ...}'"
                f"{', got a list' if isinstance(node.value, list) else f', got {node.value!r}'}",
                node.pos,
                scope,
            )
            return None
        verbs = [k for k in node.value if k in CONTROL or k in self.registry]
        if not self._check_keys(node, verbs, scope):
            return None
        verb = verbs[0]
        policy = self._policy(node, scope)
        if policy is None:
            return None
        label, body = policy[0] or verb, node.value[verb]
        if verb == "sequence":
            seq = self.sequence(body, scope, label)
            return Sequence(
                label=label, pos=node.pos, via=scope.via, policy=policy[1], steps=seq.steps
            )
        if verb == "parallel":
            return self._parallel(node, body, scope, label, policy[1])
        if verb == "use":
            return self.owner.expand_use(node, body, node.get("with"), scope, label, policy[1])
        return self._skill(node, verb, body, scope, label, policy[1])

    def _check_keys(self, node: Node, verbs: list[str], scope: Scope) -> bool:
        allowed = set(MODIFIERS) | ({"with"} if "use" in verbs else set())
        step_keys = [*CONTROL, *self.registry.names()]
        ok = True
        for key, child in node.value.items():
            if key in verbs or key in allowed:
                continue
            ok = False
            pos = child.key_pos or node.pos
            hint = closest(key, step_keys)
            if not verbs and hint is not None:
                self.error(
                    "S005",
                    f"unknown step kind {key!r} (did you mean {hint!r}?); "
                    f"valid: {', '.join(sorted(step_keys))}",
                    pos,
                    scope,
                )
            else:
                hint = closest(key, [*allowed, *step_keys])
                did = f" (did you mean {hint!r}?)" if hint else ""
                what = "skill or modifier" if verbs else "step kind"
                self.error(
                    "S001" if verbs else "S005",
                    f"unknown {what} {key!r}{did}; a step has one of "
                    f"{', '.join(sorted(step_keys))} plus {', '.join(sorted(allowed))}",
                    pos,
                    scope,
                )
        if not verbs and ok:
            self.error(
                "S007",
                f"step has no skill or control key; valid: {', '.join(sorted(step_keys))}",
                node.pos,
                scope,
            )
            return False
        if len(verbs) > 1:
            second = node.value[verbs[1]]
            self.error(
                "S007",
                f"step has several step keys ({', '.join(verbs)}); write one step per skill",
                second.key_pos or node.pos,
                scope,
            )
            return False
        return ok

    def _policy(self, node: Node, scope: Scope) -> tuple[str | None, Policy] | None:
        raw = {k: v for k, v in node.value.items() if k in MODIFIERS and k != "on_failure"}
        if not raw and "on_failure" not in node.value:
            return None, Policy()
        data = {k: substitute(v, scope, self.diags).to_python() for k, v in raw.items()}
        try:
            model = StepPolicy.model_validate(data)
        except ValidationError as exc:
            self.diags.extend(validation_diagnostics(exc, node, StepPolicy, scope.via))
            return None
        recovery = None
        if "on_failure" in node.value:
            recovery = self.sequence(node.value["on_failure"], scope, "on_failure")
        after = (model.after,) if isinstance(model.after, str) else tuple(model.after or ())
        return model.name, Policy(
            retry=model.retry,
            timeout=model.timeout,
            on_failure=recovery,
            after=after,
            hold_max=model.hold_max,
        )

    def _parallel(
        self, node: Node, body: Node, scope: Scope, label: str, policy: Policy
    ) -> Parallel | None:
        if not isinstance(body.value, dict) or not body.value:
            self.error(
                "S003",
                "parallel takes one list of steps per arm: {left: [...], right: [...]}",
                body.pos,
                scope,
            )
            return None
        branches: list[tuple[str, Sequence]] = []
        keep, angle = False, None
        for arm, steps in body.value.items():
            if arm == "waist":
                keep, angle = self._waist(steps, scope)
                continue
            if arm not in ARMS:
                exc = UnknownNameError("parallel branch (arm)", arm, ARMS)
                self.error("R013", str(exc), steps.key_pos or body.pos, scope)
                continue
            branches.append((arm, self.sequence(steps, scope, f"{label}.{arm}")))
        return Parallel(
            label=label,
            pos=node.pos,
            via=scope.via,
            policy=policy,
            branches=tuple(branches),
            keep_waist=keep,
            waist_angle=angle,
        )

    def _waist(self, node: Node, scope: Scope) -> tuple[bool, float | None]:
        """A block's ``waist:``: ``keep`` (no turn) or an angle within the waist's range (the
        block turns there); anything else is S003 at its position."""
        if node.value == "keep":
            return True, None
        from pydantic_core import PydanticCustomError

        from yori.schemas.units import Dimension, parse_quantity

        lower, upper = WAIST_RANGE
        try:
            angle = parse_quantity(node.value, Dimension.ANGLE)
        except PydanticCustomError as exc:
            problem = str(exc)
        else:
            if lower - 1e-9 <= angle <= upper + 1e-9:
                return False, angle
            problem = f"{angle * 180 / math.pi:.4g} deg is outside the waist's range"
        self.error(
            "S003",
            f"parallel 'waist' must be 'keep' (work from the waist angle the block starts at) or "
            f"an angle from {math.degrees(lower):.0f} deg to {math.degrees(upper):.0f} deg "
            f"(e.g. '60 deg'), got {node.value!r}: {problem}",
            node.pos,
            scope,
        )
        return False, None

    def _skill(
        self, node: Node, verb: str, body: Node, scope: Scope, label: str, policy: Policy
    ) -> SkillCall | None:
        spec = self.registry.get(verb)
        if body.value is None:
            body = Node({}, body.pos, body.key_pos)
        if not isinstance(body.value, dict):
            self.error(
                "S003",
                f"{verb} takes a mapping of parameters, e.g. '{verb}: {{...}}'",
                body.pos,
                scope,
            )
            return None
        before = len(self.diags)
        body = substitute(body, scope, self.diags)
        unresolved = {d.position for d in self.diags[before:] if d.code == "R008"}
        try:
            params = spec.params.model_validate(body.to_python())
        except ValidationError as exc:
            found = validation_diagnostics(exc, body, spec.params, scope.via, prefix=verb)
            found = [d for d in found if d.position not in unresolved]
            if scope.lenient:
                found = [d for d in found if not self._is_placeholder_at(body, d)]
            self.diags.extend(found)
            return None
        world = self.owner.world
        if world is not None:
            params, problems = params.bind(world)
            for problem in problems:
                target, _parent, _ok = locate(body, problem.field)
                if scope.lenient and _has_placeholder(target):
                    continue
                self.error(problem.code, f"{verb}: {problem.message}", target.pos, scope)
        field_pos: dict[str, Position] = {k: v.pos for k, v in body.value.items()}
        return SkillCall(
            label=label,
            pos=node.pos,
            via=scope.via,
            policy=policy,
            skill=verb,
            params=params,
            arms=params.arms(),
            claims=params.claims(),
            field_pos=field_pos,
        )

    @staticmethod
    def _is_placeholder_at(body: Node, diag: Diagnostic) -> bool:
        def walk(node: Node) -> Any:
            if node.pos == diag.position and _has_placeholder(node):
                return True
            if isinstance(node.value, dict):
                return any(walk(v) for v in node.value.values())
            if isinstance(node.value, list):
                return any(walk(v) for v in node.value)
            return False

        return bool(walk(body)) or (diag.code == "S004" and "${" in str(body.to_python()))
