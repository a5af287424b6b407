"""JSON Schema of every file kind, generated from the pydantic models and the skill registry.

``yori-cli schema export DIR`` writes ``recipe``, ``motion``, ``robot`` and ``kitchen``
``.schema.json`` files; copies ship in ``yori/schemas/json/`` (a test keeps them in sync) and
the shipped recipes point at them with a ``# yaml-language-server: $schema=...`` modeline, so
any editor with yaml-language-server completes keys and checks values while typing.

A step is ``oneOf`` one object per step key (each skill, ``sequence``, ``parallel``, ``use``);
every skill parameter and step modifier also accepts a ``${name}`` placeholder string.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

from yori.schemas.files import MotionFile, RecipeFile, RobotFile, StepPolicy
from yori.skills.registry import REGISTRY, SkillRegistry

__all__ = ["SCHEMA_KINDS", "export_schemas", "file_schema", "schema_text"]

SCHEMA_KINDS: tuple[str, ...] = ("recipe", "motion", "robot", "kitchen")
_BASE = "https://yori.dev/schemas/"
_SUB = {"$ref": "#/$defs/Placeholder"}
_PLACEHOLDER = {
    "type": "string",
    "pattern": r"\$\{[A-Za-z_][A-Za-z0-9_]*\}",
    "description": "A ${name} parameter reference (recipe params or motion with:).",
}


def _lift_defs(schema: dict[str, Any], defs: dict[str, Any]) -> dict[str, Any]:
    defs.update(schema.pop("$defs", {}))
    return schema


def _tolerant(schema: dict[str, Any]) -> dict[str, Any]:
    """Each property of ``schema`` also accepts a ``${name}`` placeholder."""
    out = copy.deepcopy(schema)
    for name, prop in out.get("properties", {}).items():
        out["properties"][name] = {"anyOf": [prop, _SUB]}
    extra = out.get("additionalProperties")
    if isinstance(extra, dict):
        out["additionalProperties"] = {"anyOf": [extra, _SUB]}
    return out


def _modifiers(defs: dict[str, Any]) -> dict[str, Any]:
    policy = _lift_defs(StepPolicy.model_json_schema(), defs)
    props = dict(policy["properties"])
    props["on_failure"] = {
        "type": "array",
        "items": {"$ref": "#/$defs/Step"},
        "description": StepPolicy.model_fields["on_failure"].description,
    }
    for key in ("name", "retry", "timeout", "after", "hold_max"):
        props[key] = {"anyOf": [props[key], _SUB]}
    return props


def _step_defs(registry: SkillRegistry) -> dict[str, Any]:
    defs: dict[str, Any] = {"Placeholder": _PLACEHOLDER}
    modifiers = _modifiers(defs)
    variants: list[dict[str, Any]] = []

    def variant(key: str, body: dict[str, Any], extra: dict[str, Any] | None = None) -> None:
        variants.append(
            {
                "type": "object",
                "title": key,
                "properties": {key: body, **modifiers, **(extra or {})},
                "required": [key],
                "additionalProperties": False,
            }
        )

    for spec in registry:
        maker = getattr(spec.params, "file_json_schema", None)
        raw = maker() if maker is not None else spec.params.model_json_schema()
        name = spec.params.__name__
        defs[name] = _tolerant(_lift_defs(raw, defs))
        variant(spec.name, {"$ref": f"#/$defs/{name}", "description": spec.summary})
    steps = {"type": "array", "items": {"$ref": "#/$defs/Step"}}
    variant("sequence", {**steps, "description": "Steps run in order."})
    variant(
        "parallel",
        {
            "type": "object",
            "description": "One list of steps per arm, run at the same time; all must succeed.",
            "properties": {
                "left": steps,
                "right": steps,
                "waist": {
                    "anyOf": [
                        {"enum": ["keep"]},
                        {"type": "string", "pattern": r"^-?[0-9.]+\s*(deg|rad)$"},
                        {"type": "number"},
                    ],
                    "description": "keep: work from the waist angle the block starts at; an "
                    "angle ('60 deg'): turn there (default: the planner chooses the angle "
                    "from which every branch reaches its first places).",
                },
            },
            "additionalProperties": False,
            "minProperties": 1,
        },
    )
    variant(
        "use",
        {"type": "string", "description": "Motion file (search path), e.g. motions/pick.yaml."},
        {"with": {"type": "object", "description": "Motion parameters."}},
    )
    defs["Step"] = {"oneOf": variants, "description": "One skill call or control construct."}
    return defs


def file_schema(kind: str, registry: SkillRegistry = REGISTRY) -> dict[str, Any]:
    """The JSON Schema of file kind ``kind`` (one of :data:`SCHEMA_KINDS`)."""
    if kind == "kitchen":
        from yori.kitchen import KitchenLayout

        schema = KitchenLayout.model_json_schema(by_alias=True)
    elif kind == "robot":
        schema = RobotFile.model_json_schema()
    elif kind in ("recipe", "motion"):
        model = RecipeFile if kind == "recipe" else MotionFile
        schema = model.model_json_schema()
        defs = schema.setdefault("$defs", {})
        defs.update(_step_defs(registry))
        schema["properties"]["steps"] = {
            "type": "array",
            "minItems": 1,
            "items": {"$ref": "#/$defs/Step"},
            "description": "The behaviour sequence.",
        }
    else:
        from yori.exceptions import UnknownNameError

        raise UnknownNameError("file kind", kind, SCHEMA_KINDS)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"{_BASE}{kind}.schema.json",
        **schema,
    }


def schema_text(kind: str, registry: SkillRegistry = REGISTRY) -> str:
    """``file_schema(kind)`` as stable, pretty JSON text (what is written and shipped)."""
    return (
        json.dumps(file_schema(kind, registry), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    )


def export_schemas(directory: Path, registry: SkillRegistry = REGISTRY) -> list[Path]:
    """Write ``<kind>.schema.json`` for every kind into ``directory``; returns the paths."""
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for kind in SCHEMA_KINDS:
        path = directory / f"{kind}.schema.json"
        path.write_text(schema_text(kind, registry), encoding="utf-8")
        written.append(path)
    return written
