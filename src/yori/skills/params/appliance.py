"""``appliance``: send one command to a kitchen module, checked against the appliance catalog.

Written flat: ``appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}``. Keys other
than ``device`` and ``command`` are the command's parameters; :meth:`ApplianceParams.bind`
checks them against ``yori.hardware.appliances.catalog`` (names, units, ranges, choices) and
returns the params with every argument in SI and defaults filled in (``args``).
"""

from __future__ import annotations

from typing import Any

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from yori.exceptions import UnknownNameError
from yori.schemas.units import QUANTITY_PATTERN, Dimension, parse_quantity
from yori.schemas.world import WorldIndex
from yori.skills.params.base import ApplianceRef, Problem, SkillParams

__all__ = ["ApplianceParams", "check_command"]

_NUMERIC = {d.value for d in Dimension}


class ApplianceParams(SkillParams):
    """Command ``command`` of appliance ``device`` with its parameters."""

    skill_name = "appliance"

    device: ApplianceRef = Field(description="Appliance id in the kitchen (e.g. deep_fryer).")
    command: str = Field(description="Command of the appliance's type (e.g. heat, lower_basket).")
    args: dict[str, float | str | bool] = Field(
        default_factory=dict, description="Command parameters (written flat next to 'command')."
    )

    @model_validator(mode="before")
    @classmethod
    def _gather_args(cls, data: Any) -> Any:
        if isinstance(data, dict) and "args" not in data:
            fixed = {k: v for k, v in data.items() if k in ("device", "command")}
            extra = {k: v for k, v in data.items() if k not in ("device", "command")}
            return {**fixed, "args": extra}
        return data

    @classmethod
    def file_json_schema(cls) -> dict[str, Any]:
        quantity = {"anyOf": [{"type": "number"}, {"type": "string"}, {"type": "boolean"}]}
        return {
            "title": "ApplianceParams",
            "type": "object",
            "description": cls.__doc__,
            "properties": {
                "device": {"type": "string", "description": "Appliance id in the kitchen."},
                "command": {"type": "string", "description": "Command of the appliance's type."},
            },
            "required": ["device", "command"],
            "additionalProperties": quantity,
            "x-quantity-pattern": QUANTITY_PATTERN,
        }

    def bind(self, world: WorldIndex) -> tuple[SkillParams, list[Problem]]:
        params, problems = super().bind(world)
        if problems:
            return params, problems
        resolved, problems = check_command(world, self.device, self.command, self.args)
        if problems:
            return params, problems
        return self.model_copy(update={"args": resolved}), []

    def appliance_command(self) -> tuple[str, str, dict[str, Any]] | None:
        return self.device, self.command, dict(self.args)


def check_command(
    world: WorldIndex, device: str, command: str, raw: dict[str, Any], field_prefix: tuple = ()
) -> tuple[dict[str, float | str | bool], list[Problem]]:
    """Convert ``raw`` args of ``device.command`` to SI and validate them against the catalog."""
    kind = world.appliance_type(device)
    if kind is None:
        return {}, [Problem(("device",), "R004", f"appliance {device!r} has no known type")]
    try:
        spec = kind.command(command)
    except UnknownNameError as exc:
        return {}, [Problem(("command",), "R011", f"{device} ({kind.name}): {exc}")]
    values: dict[str, Any] = {}
    problems: list[Problem] = []
    for name, value in raw.items():
        param = spec.params.get(name)
        if param is None:
            unknown = UnknownNameError(f"parameter of {kind.name}.{command}", name, spec.params)
            problems.append(Problem((*field_prefix, name), "S001", str(unknown)))
            continue
        if param.dimension.value in _NUMERIC:
            try:
                values[name] = parse_quantity(value, Dimension(param.dimension.value))
            except PydanticCustomError as err:
                code = "U002" if err.type == "unit_dimension" else "U001"
                problems.append(Problem((*field_prefix, name), code, f"{name}: {err.message()}"))
        else:
            values[name] = value
    if problems:
        return {}, problems
    try:
        resolved = spec.validate(values, where=f"{device}.{command}")
    except UnknownNameError as exc:
        return {}, [Problem((*field_prefix, exc.kind.rsplit(" ", 1)[-1]), "R012", str(exc))]
    except Exception as exc:  # ApplianceCommandError: missing or out of range
        bad = next((n for n in values if f" {n} " in f" {exc} "), None)
        path = (*field_prefix, bad) if bad else ("command",)
        return {}, [Problem(path, "R012", str(exc))]
    return resolved, []
